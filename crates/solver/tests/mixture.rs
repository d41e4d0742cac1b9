//! Mixtures read as what they are (docs/physics.md §5.2): on the paper's bare span (300 m, 18 %
//! RTS, Scanlan force on the default curve, the paper's self-damping law), one standing wave at
//! 2 m/s carries no `mixture` flag and its a_eq agrees with the energy balance on the same scene
//! within 1 %; at 4.5 m/s the run settles into a mixture of neighbouring modes, is flagged, its
//! a_eq falls more than 10 % below the balance (`td_ebm_differ`), and its clamp strain — every
//! window of it the steady test judged — is above the strain of the single wave the balance
//! predicts (θ = k·y_max at the balance's amplitude and frequency, docs/physics.md §7). The
//! modal content tells the two apart: one mode at the hardened frequency the run measures, fed as
//! the curve says, against many modes fed less. Run in release mode (`make test`; about 50 s).

use aeolian_solver::model::fatigue;
use aeolian_solver::{ebm, simulate, Scene, Status};
use std::f64::consts::PI;

fn bare(wind_mps: f64) -> Scene {
    let text = format!(
        "[conductor]\npreset = \"LGJ-500/45-paper\"\n[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n\
         [time]\nduration_s = 1500.0\nstop_when_steady = true\n[wind]\nmodel = \"scanlan\"\nspeed_mps = {wind_mps}\n\
         [self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n[initial]\nkind = \"strouhal\"\n"
    );
    Scene::from_toml_str(&text, "mixture.toml", &[]).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_single_wave_agrees_with_the_balance_and_a_mixture_is_flagged_with_a_higher_strain() {
    let one = simulate(&bare(2.0));
    assert_eq!(one.status, Status::Ok, "{:?}", one.error);
    assert!(
        one.steady,
        "2 m/s: {:?} at {} s",
        one.stop_reason, one.time_s
    );
    assert_eq!(one.mixture, Some(false));
    let r = one.td_over_ebm.unwrap();
    assert!((r - 1.0).abs() < 0.01, "2 m/s: TD/EBM = {r}");
    assert_eq!(one.td_ebm_differ, Some(false));
    // Its modal content: one mode carries it, at the frequency the run measures once the
    // Kirchhoff–Carrier hardening of its own amplitude is in (docs/physics.md §2.4, "Modes"), with
    // a_eq's amplitude, and the wind gives it what the curve gives one wave at that amplitude.
    let m = one.modes[0];
    let f = one.frequency_hz.unwrap();
    eprintln!(
        "2 m/s: {m:?}, measured {f} Hz, wind/curve {:?}",
        one.wind_input_vs_curve
    );
    assert!(m.energy_share > 0.99, "{m:?}");
    assert!(
        (m.frequency_hz / f - 1.0).abs() < 0.005,
        "{m:?} against {f} Hz"
    );
    assert!(
        (m.amplitude_m / one.amplitude_m - 1.0).abs() < 0.01,
        "{m:?}"
    );
    let w = one.wind_input_vs_curve.unwrap();
    assert!((w - 1.0).abs() < 0.02, "wind/curve {w}");

    let s = bare(4.5);
    let mix = simulate(&s);
    assert_eq!(mix.status, Status::Ok, "{:?}", mix.error);
    assert_eq!(
        mix.mixture,
        Some(true),
        "span max {} against a_eq {}",
        mix.amplitude_max_m,
        mix.amplitude_m
    );
    assert_eq!(
        mix.td_ebm_differ,
        Some(true),
        "TD/EBM = {:?}",
        mix.td_over_ebm
    );
    let b = ebm::solve(&s, &s.ebm).unwrap();
    let k = 2.0 * PI * b.frequency_hz / s.wave_speed_mps();
    let single = fatigue::indicators(
        &s.conductor,
        s.span.tension_n,
        b.frequency_hz,
        b.amplitude_max_m,
        k * b.amplitude_max_m,
    )
    .bending_strain_pp;
    let [lo, hi] = mix.bending_strain_pp_range.unwrap();
    eprintln!(
        "4.5 m/s: {:?}, a_eq {:.3} mm against the balance's {:.3} mm; strain {:.0} µε (windows {:.0}–{:.0}) against the single wave's {:.0} µε",
        mix.stop_reason,
        mix.amplitude_m * 1e3,
        b.amplitude_max_m * 1e3,
        mix.fatigue.bending_strain_pp * 1e6,
        lo * 1e6,
        hi * 1e6,
        single * 1e6
    );
    assert!(
        mix.amplitude_m < b.amplitude_max_m,
        "a_eq below the balance"
    );
    assert!(
        lo > single,
        "every judged window's strain above the single wave's"
    );
    assert!(mix.fatigue.bending_strain_pp >= lo && mix.fatigue.bending_strain_pp <= hi);
    // Many modes share it, and the wind feeds them less than the curve would each on its own.
    assert!(mix.modes[0].energy_share < 0.5, "{:?}", mix.modes);
    let w = mix.wind_input_vs_curve.unwrap();
    eprintln!("4.5 m/s: modes {:?}, wind/curve {w}", mix.modes);
    assert!(w < 0.9, "wind/curve {w}");
}
