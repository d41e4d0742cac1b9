//! The consistency test between the two methods (physics.md §5): with the same wind power and the
//! same self-damping law, the FPM's steady span-max amplitude agrees with the energy balance
//! method's, within 10 % on a bare span at three wind speeds and within 25 % with one damper at
//! each end. Run in release mode (`make test`).
//!
//! Choices, so that the two methods answer the same question:
//! * The EBM balances one standing wave at f_st; the FPM locks to a span mode. Each wind speed is
//!   chosen so that f_st sits exactly on a mode of the discrete chain, U = f_n·D/St with
//!   f_n = (c/πΔx) sin(nπΔx/2L) (physics.md §2), so both are at the same frequency and the wind's
//!   band-pass has unit gain there.
//! * The FPM starts on that mode (`initial.kind = "mode"`), at an amplitude away from the answer,
//!   and runs until the solver's own steady test passes (`stop_when_steady`).
//! * The EBM uses the scene's wind model (`ebm.wind_power = "scene"`): the standing-wave input of
//!   the band-limited Scanlan force, physics.md §3.1.
//! * The axial modulus is the sagged span's effective one, E/(1 + λ²/12) = 9.52e9 Pa, with
//!   Irvine's λ² = (mgL/H)²·EA/H = 67.4 for the paper's 300 m span at 18 % RTS. The 2-D chain has
//!   no sag, so with the real EA the vibration's stretch raises its tension as if the span were
//!   a taut bar (at 20 mm on these wavelengths ≈ 5 %, the frequency ≈ 4 %), moving the response
//!   off the centre of the Q = 7 wind band; a real span's sag takes up most of that stretch. The
//!   EBM's linear string has neither. Measured with the real EA (same cases): +2.5 %, −4.7 %,
//!   −18.8 % at modes 8, 10, 13, the FPM at f_st + 3.8–4.1 %; with the sagged span's EA the FPM
//!   is at f_st + 0.55–0.92 % (hence the 2 % frequency check) and the amplitudes agree to ≈ 2 %.

use aeolian_solver::ebm::{self, Balance};
use aeolian_solver::{simulate, Scene, Status};
use std::f64::consts::PI;

const M: f64 = 1.688;
const D: f64 = 0.025;
const ST: f64 = 0.2;
const T18: f64 = 0.18 * 128_100.0;

/// The wind speed that puts f_st on mode `n` of a chain of `ne` elements over `l` m.
fn speed_on_mode(n: usize, ne: usize, l: f64) -> f64 {
    let c = (T18 / M).sqrt();
    let dx = l / ne as f64;
    let f_n = c / (PI * dx) * (n as f64 * PI * dx / (2.0 * l)).sin();
    f_n * D / ST
}

struct Case {
    scene: Scene,
    fpm: aeolian_solver::Outcome,
    ebm: ebm::EbmResult,
}

/// Mode `n` of a 30 m span of `ne` elements with f_st on it, the sagged span's effective E; `wind` and `extra` are more
/// scene text (in `[wind]`, and after `[ebm]`). The FPM starts on the mode at `y0_m`.
fn run(n: usize, ne: usize, wind: &str, extra: &str, y0_m: f64) -> Case {
    let l = 30.0;
    let u = speed_on_mode(n, ne, l);
    let text = format!(
        "[conductor]\nelastic_modulus_pa = 9.52e9\n\
         [span]\nlength_m = {l}\ntension_pct_rts = 18.0\n[mesh]\nelement_length_m = {dx}\n\
         [time]\nduration_s = 400.0\nstop_when_steady = true\n\
         [wind]\nspeed_mps = {u}\n{wind}\
         [initial]\nkind = \"mode\"\nmode = {n}\namplitude_m = {y0_m}\n\
         [ebm]\nwind_power = \"scene\"\n{extra}",
        dx = l / ne as f64
    );
    let scene =
        Scene::from_toml_str(&text, "consistency.toml", &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.mesh.elements, ne);
    let ebm = ebm::solve_scene(&scene).unwrap();
    let fpm = simulate(&scene);
    eprintln!(
        "n = {n}, U = {u:.4} m/s, f_st = {:.4} Hz: FPM {:.3} mm at {:?} Hz (steady {:?} at {:?} s, wind {:.4e} W, self {:.4e} W, dampers {:.4e} W), EBM {:.3} mm (wind {:.4e} W, self {:.4e} W, dampers {:.4e} W), wall {:.1} s",
        ebm.frequency_hz,
        fpm.amplitude_max_m * 1e3,
        fpm.frequency_hz,
        fpm.steady,
        fpm.steady_time_s,
        fpm.wind_power_w,
        fpm.self_damping_power_w,
        fpm.damper_power_w,
        ebm.amplitude_max_m * 1e3,
        ebm.wind_power_w,
        ebm.self_damping_power_w,
        ebm.damper_power_w,
        fpm.wall_s
    );
    Case { scene, fpm, ebm }
}

fn rel(c: &Case) -> f64 {
    (c.fpm.amplitude_max_m - c.ebm.amplitude_max_m) / c.ebm.amplitude_max_m
}

/// Checks one FPM run against its EBM: steady, on f_st, amplitude within `tol`.
fn check(name: &str, c: &Case, tol: f64) {
    let o = &c.fpm;
    assert_eq!(o.status, Status::Ok, "{name}: {:?}", o.error);
    assert!(o.steady, "{name}: not steady by {} s", o.time_s);
    assert_eq!(c.ebm.balance, Balance::Found, "{name}");
    let f = o.frequency_hz.unwrap();
    assert!(
        (f - c.ebm.frequency_hz).abs() < 0.02 * c.ebm.frequency_hz,
        "{name}: FPM at {f} Hz, EBM at {} Hz",
        c.ebm.frequency_hz
    );
    assert!(
        rel(c).abs() < tol,
        "{name}: FPM {} m against EBM {} m ({:+.1} %)",
        o.amplitude_max_m,
        c.ebm.amplitude_max_m,
        100.0 * rel(c)
    );
}

#[test]
fn bare_span_fpm_agrees_with_the_ebm_within_10_percent_at_three_wind_speeds() {
    // Modes 8, 10, 13 of 30 m (U = 1.94, 2.43, 3.16 m/s; f_st = 15.5, 19.4, 25.3 Hz), Δx ≈ λ/25,
    // the paper's damping law, the default (CIGRE-fitted) Scanlan wind; the FPM starts at D/2.
    let paper = "[self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n";
    for (n, ne) in [(8usize, 100usize), (10, 130), (13, 170)] {
        let c = run(n, ne, "", paper, 0.0125);
        check(&format!("mode {n}, paper law"), &c, 0.10);
        // Not a trivial agreement: both well above zero (measured 15.8–19.7 mm).
        assert!(c.ebm.amplitude_max_m > 0.5 * D && c.fpm.amplitude_max_m > 0.5 * D);
    }
    // The amplitude-dependent Foti–Martinelli law (physics.md §4.3), updated slowly from the
    // running antinode amplitude in the FPM: measured 1.83 mm against 1.79 mm.
    let c = run(8, 100, "", "[self_damping]\nlaw = \"foti\"\n", 0.003);
    check("mode 8, Foti law", &c, 0.10);
    assert!(c.ebm.amplitude_max_m > 0.05 * D);
}

#[test]
fn one_damper_at_each_end_fpm_agrees_with_the_ebm_within_25_percent() {
    // The surrogate FR-3 absorbs far more than the CIGRE-level wind gives a 30 m span: with the
    // default Y1 every damper position ≥ 0.1 m leaves nothing (both methods). So the wind is ten
    // times stronger (Y1 = 22.6, the same in both methods) and the damper sits 0.2 m from each
    // clamp (sin²kx_d = 0.026 at λ = 7.5 m), where it takes most of the power but leaves about
    // 0.65 D: a case that can fail. Δx = λ/50 (the damper bookkeeping converges there).
    // Measured: FPM 16.49 mm against EBM 16.11 mm (+2.3 %; it was +3.8 % at E/100, +2.0 % and
    // +1.0 % at λ/100 and λ/200 there); the simple form gives 18.60 mm (FPM −11 % from it). Nearer the threshold the amplitude is
    // ill-conditioned: at x_d = 0.25 m the FPM gives 8.6–10.0 mm (λ/200–λ/50) against 5.7–6.0
    // mm, although the damper power per y² differs by only 7 % (README, "What is left of the difference").
    let wind = "y1 = 22.6\n";
    let damped = "[self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n\
                  [[dampers]]\ntype = \"FR-3\"\nposition_m = 0.2\nmirror = true\n";
    let c = run(8, 200, wind, damped, 0.0125);
    check("mode 8, FR-3 at 0.2 m each end", &c, 0.25);
    assert_eq!(c.ebm.dampers.len(), 2);
    // Clearly damped and clearly non-zero: the dampers take most of the wind's input in both
    // methods, and the amplitude is below the bare span's EBM amplitude but above D/2.
    assert!(c.fpm.damper_power_w > 0.5 * c.fpm.wind_power_w);
    assert!(c.ebm.damper_power_w > 0.5 * c.ebm.wind_power_w);
    let bare = Scene::from_toml_str(
        &format!(
            "[span]\nlength_m = 30.0\ntension_pct_rts = 18.0\n[time]\nduration_s = 1.0\n\
             [wind]\nspeed_mps = {}\n{wind}[self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n\
             [ebm]\nwind_power = \"scene\"\n",
            speed_on_mode(8, 200, 30.0)
        ),
        "bare.toml",
        &[],
    )
    .unwrap();
    let bare = ebm::solve_scene(&bare).unwrap().amplitude_max_m;
    assert!(c.ebm.amplitude_max_m < 0.8 * bare && c.fpm.amplitude_max_m < 0.8 * bare);
    assert!(c.ebm.amplitude_max_m > 0.5 * D && c.fpm.amplitude_max_m > 0.5 * D);
    // The simple form ½ReZ ω²y² sin²kx_d ignores how the damper's reactance reshapes the wave
    // near it; it is reported, not asserted (measured −10 % here).
    let simple = ebm::solve(
        &c.scene,
        &ebm::EbmSettings {
            damper_power: ebm::DamperPowerForm::Simple,
            ..c.scene.ebm.clone()
        },
    )
    .unwrap();
    eprintln!(
        "simple form: EBM {:.3} mm, FPM {:+.1} % from it",
        simple.amplitude_max_m * 1e3,
        100.0 * (c.fpm.amplitude_max_m / simple.amplitude_max_m - 1.0)
    );
}
