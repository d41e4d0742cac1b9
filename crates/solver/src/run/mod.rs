//! Scene → Outcome: [`setup`] builds only the parts the scene needs, [`time_loop`] runs them
//! with the [`observers`] and [`stop`] rules, and [`outcome`] is what comes back.

pub mod modes;
pub mod observers;
pub mod outcome;
pub mod probe;
pub mod setup;
pub mod start;
pub mod stop;
pub mod tier;
pub mod time_loop;
pub mod wind_power;

pub use outcome::{DamperReport, Outcome, ProbeHistory, Status, StopReason};
pub use start::initial_chain;
pub use start::StartPlan;
pub use time_loop::RunOptions;

/// Runs one scene.
pub fn simulate(scene: &crate::config::Scene) -> Outcome {
    simulate_with(scene, RunOptions::default())
}

/// Runs one scene with options.
pub fn simulate_with(scene: &crate::config::Scene, opts: RunOptions) -> Outcome {
    setup::start(scene, opts)
}
