//! `aeolian-solver`: aeolian vibration of an overhead conductor by the finite particle method
//! (Xie et al. 2017; equations as corrected in `shared/docs/physics.md`). Pure physics: no files,
//! threads or progress bars.

pub mod chain3;
pub mod conductor;
pub mod coupling;
pub mod damper;
pub mod damper_spec;
pub mod damping;
pub mod ebm;
pub mod element;
pub mod fatigue;
pub mod integrator;
pub mod mesh;
pub mod probe;
pub mod reference;
pub mod relax;
pub mod scene;
pub mod simulate;
pub mod wind;

pub use scene::{Scene, SceneError};
pub use simulate::{simulate, simulate_with, Outcome, RunOptions, Status};
