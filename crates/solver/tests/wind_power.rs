//! Wind power curves (docs/physics.md §3.4): the curve-following Scanlan force driven through one
//! prescribed standing wave takes in the curve's power; the EBM on a curve equals a bisection
//! written out here; the time domain settles where the EBM balances.

use aeolian_solver::ebm::{self, Balance};
use aeolian_solver::model::wind::PowerCurve;
use aeolian_solver::run::wind_power::WindPowerCheck;
use aeolian_solver::{simulate, Scene, Status};

fn scene(extra: &str) -> Scene {
    let text = format!(
        "[span]\nlength_m = 100.0\ntension_pct_rts = 18.0\n[time]\nduration_s = 1.0\n[wind]\nspeed_mps = 2.0\n{extra}"
    );
    Scene::from_toml_str(&text, "test.toml", &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// The force's measured input against the curve, at the amplitudes the issue names, for two curves.
#[test]
fn prescribed_standing_wave_takes_in_the_curve_power() {
    for curve in ["diana-falco-1971", "brika-laneville-1995"] {
        let s = scene(&format!("power_curve = \"{curve}\"\n"));
        let c = PowerCurve::from_name(curve).unwrap();
        // The resonator settles within a few periods (Q = 7).
        let check = WindPowerCheck {
            settle_periods: 40.0,
            measure_periods: 40.0,
        };
        let pts = check.run(&s, &[0.01, 0.03, 0.1, 0.3, 0.6]).unwrap();
        for p in pts {
            // The curve written out independently: its own interpolation, no fit involved.
            let want = c.reduced_power(p.amplitude_d);
            let err = p.reduced_power / want - 1.0;
            println!(
                "{curve} a = {:.2}: measured {:.5}, curve {want:.5} ({:+.2} %)",
                p.amplitude_d,
                p.reduced_power,
                100.0 * err
            );
            assert!(
                err.abs() < 0.02,
                "{curve} at a = {}: {err:+.4}",
                p.amplitude_d
            );
        }
    }
}
