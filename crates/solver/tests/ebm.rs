//! The energy balance method (docs/physics.md §5) and the Foti–Martinelli law (§4.3) against values
//! written out here: a bisection of the balance and a hand computation.

use aeolian_solver::ebm::{self, Balance};
use aeolian_solver::model::self_damping::SelfDamping;
use aeolian_solver::model::self_damping::{self as damping, foti_power_w_per_m};
use aeolian_solver::Scene;
use std::f64::consts::PI;

#[test]
fn foti_law_matches_a_hand_computed_value() {
    // LGJ-500/45 at 18 % RTS: T = 0.18 × 128 100 = 23 058 N, m = 1.688 kg/m, EImax = 2000 N·m²,
    // x0 = 0.14 × 0.18 = 0.0252 1/m; a standing wave of y = 10 mm at f = 30 Hz.
    //   c = √(23 058/1.688) = 116.8758 m/s, λ = c/f = 3.895860 m, λ² = 15.177725 m²
    //   r = λ² x0/(4π² y) = 15.177725 × 0.0252/(39.478418 × 0.01) = 0.382479/0.394784 = 0.968830
    //   k_n = asin(0.968830)/(2π) = 1.320453/6.283185 = 0.210158
    //   P_ms = 128π⁵ m³ EI y³ f⁷/(x0 T³)
    //        = 39 170.52 × 4.809693 × 2000 × 1e-6 × 2.187e10/(0.0252 × 1.225928e13)
    //        = 8.240536e12/3.089338e11 = 26.67411 W/m
    //   P_gs = 4π³ m² EI y² f⁵/T² = 124.0251 × 2.849344 × 2000 × 1e-4 × 2.43e7/5.316714e8
    //        = 1.717476e9/5.316714e8 = 3.230334 W/m
    //   G1 = 1/3 − (3/8) cos(2πk_n) + (1/24) cos(6πk_n) = 0.333333 − 0.375 × 0.247727 + (−0.682371)/24
    //      = 0.333333 − 0.092898 − 0.028432 = 0.212003
    //   G2 = π − 4πk_n + sin(4πk_n) = 3.141593 − 2.640913 + 0.480011 = 0.980679
    //   P = 0.212003 × 26.67411 + 0.980679 × 3.230334 = 5.65500 + 3.16792 = 8.82292 W/m
    let p = foti_power_w_per_m(0.01, 30.0, 23_058.0, 1.688, 0.0252, 2000.0);
    assert!((p - 8.82292).abs() < 1e-5 * 8.82292, "{p} W/m");
    // Below the slip onset (r clipped to 1, k_n = 1/4): G1 = 1/3, G2 = 0, P = P_ms/3. At 10 Hz,
    // y = 1 mm: P_ms = 39 170.52 × 4.809693 × 2000 × 1e-9 × 1e7/3.089338e11 = 1.219606e-5 W/m.
    let p = foti_power_w_per_m(0.001, 10.0, 23_058.0, 1.688, 0.0252, 2000.0);
    let hand = 39_170.52 * 4.809693 * 2000.0 * 1e-9 * 1e7 / 3.089338e11 / 3.0;
    assert!((p - hand).abs() < 1e-5 * hand, "{p} against {hand} W/m");
    // The same law through damping.rs's dispatch and its default x0 (a stand-in, so said).
    let law = SelfDamping::Foti {
        x0_per_m: damping::foti_default_x0_per_m(23_058.0, 128_100.0),
        ei_max_n_m2: damping::FOTI_DEFAULT_EI_MAX_N_M2,
    };
    let p = damping::power_w_per_m(&law, 0.01, 30.0, 23_058.0, 1.688);
    assert!((p - 8.82292).abs() < 1e-5 * 8.82292, "{p} W/m");
    assert!(damping::amplitude_dependent(&law));
    assert_eq!(damping::stand_ins(&law, 23_058.0, 128_100.0).len(), 2);
}

#[test]
fn ebm_amplitude_matches_a_bisection_written_out() {
    // The paper's span (300 m, 18 % RTS, D = 25 mm) at U = 2 m/s, CIGRE wind with I_v = 5 %, the
    // paper's damping law (H_c = 1000 J), an FR-3 1 m from each clamp, the wave form.
    let scene = Scene::from_toml_str(
        "[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n[time]\nduration_s = 1.0\n\
         [wind]\nspeed_mps = 2.0\npower_curve = \"cigre\"\nturbulence_intensity = 0.05\n\
         [self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n\
         [[dampers]]\ntype = \"FR-3\"\nposition_m = 1.0\nmirror = true\n",
        "ebm.toml",
        &[],
    )
    .unwrap();
    let r = ebm::solve_scene(&scene).unwrap();

    let (l, d, m, t, f): (f64, f64, f64, f64, f64) =
        (300.0, 0.025, 1.688, 0.18 * 128_100.0, 0.2 * 2.0 / 0.025);
    let c = (t / m).sqrt();
    let zc = (t * m).sqrt();
    let w = 2.0 * PI * f;
    let k = w / c;
    let z = scene.dampers[0].params.impedance(f); // damper.rs's Z = F/u̇, N·s/m
    let turb = 1.0 / (1.0 + (0.05f64 / 0.09).powi(2)).sqrt();
    let wind = |y: f64| {
        let a = y / d;
        l * f.powi(3)
            * d.powi(4)
            * (-99.73 * a.powi(3) + 101.62 * a * a + 0.1627 * a + 0.2256)
            * turb
    };
    let selfd = |y: f64| l * 0.5 * PI * 1000.0 * y * y * f.powi(4) * t.powf(-1.5) * m.powf(1.5);
    let damper = |y: f64| {
        let (zr, zi) = (z.re / zc, z.im / zc);
        let (s, co) = (k * 1.0f64).sin_cos();
        let e = 4.0 * zr * s * s / ((1.0 + zr).powi(2) * s * s + (zi * s - co).powi(2));
        let a_inc = y / (1.0 + (1.0 - e).sqrt());
        2.0 * e * 0.5 * zc * w * w * a_inc * a_inc // two dampers, both 1 m from a clamp
    };
    let net = |y: f64| wind(y) - selfd(y) - damper(y);
    // CIGRE's constant term makes net(0) > 0; net(5D) < 0: bisect.
    let (mut lo, mut hi) = (0.0, 5.0 * d);
    assert!(net(lo) > 0.0 && net(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if net(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let y = 0.5 * (lo + hi);
    assert_eq!(r.balance, Balance::Found);
    assert!(
        (r.amplitude_max_m - y).abs() < 1e-9 * y,
        "EBM {} m against the bisection {y} m",
        r.amplitude_max_m
    );
    assert!(y > 0.0);
    assert!((r.wind_power_w - wind(y)).abs() < 1e-6 * wind(y));
    assert!((r.self_damping_power_w - selfd(y)).abs() < 1e-6 * selfd(y));
    assert!((r.damper_power_w - damper(y)).abs() < 1e-6 * damper(y));
    assert!((r.frequency_hz - 16.0).abs() < 1e-12);
}

#[test]
fn scanlan_wind_power_is_the_reduced_power_of_physics_md_at_f_st() {
    // docs/physics.md §3.1: P/(f³D⁴) = (π²ρY1/(2St)) a² (1 − 3εa²/16); at a = 0.5, f = 16 Hz:
    // (π² × 1.225 × 2.26/0.4) × 0.25 × (1 − 3 × 5.45 × 0.25/16) = 68.3088 × 0.25 × 0.744531
    // = 12.71442, times f³D⁴ = 4096 × 3.90625e-7 = 1.6e-3 → 0.0203431 W/m.
    let s = Scene::from_toml_str(
        "[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n[time]\nduration_s = 1.0\n[wind]\nspeed_mps = 2.0\npower_curve = \"paper\"\n",
        "w.toml",
        &[],
    )
    .unwrap();
    let aeolian_solver::model::wind::Wind::Scanlan(p) = &s.wind else {
        panic!()
    };
    let hand = PI * PI * 1.225 * 2.26 / 0.4 * 0.25 * (1.0 - 3.0 * 5.45 * 0.25 / 16.0) * 1.6e-3;
    let got = ebm::scanlan_power_w_per_m(p, 0.025, 0.0125, 16.0);
    assert!((got - hand).abs() < 1e-12 * hand, "{got} against {hand}");
    assert!((hand - 0.0203431).abs() < 1e-6);
}

#[test]
fn no_vibration_when_the_dampers_take_more_than_the_wind_gives() {
    // The scene's (Scanlan) wind has no input at zero amplitude, and two FR-4s 1 m from the clamps
    // absorb more than it gives at every amplitude: the answer is 0, said so.
    let s = Scene::from_toml_str(
        "[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n[time]\nduration_s = 1.0\n[wind]\nspeed_mps = 2.0\npower_curve = \"paper\"\n\
         [[dampers]]\ntype = \"FR-4\"\nposition_m = 1.0\nmirror = true\n",
        "n.toml",
        &[],
    )
    .unwrap();
    let r = ebm::solve_scene(&s).unwrap();
    assert_eq!(r.balance, Balance::NoVibration);
    assert_eq!(r.amplitude_max_m, 0.0);
}

#[test]
fn a_scene_reads_back_from_its_canonical_json_and_default_ebm_settings_leave_it_unchanged() {
    let base = "[span]\nlength_m = 60.0\ntension_pct_rts = 20.0\n[time]\nduration_s = 1.0\n[wind]\nspeed_mps = 3.0\n\
                [self_damping]\nlaw = \"foti\"\n[[dampers]]\ntype = \"FR-4\"\nposition_m = 1.5\nmirror = true\ncoupling = \"impedance\"\n";
    let s = Scene::from_toml_str(base, "j.toml", &[]).unwrap();
    // No [ebm] table: no `ebm` key, so run ids hashed from this JSON are what they were.
    assert!(!s.canonical_json().contains("\"ebm\""));
    assert_eq!(Scene::from_canonical_json(&s.canonical_json()).unwrap(), s);
    let e = Scene::from_toml_str(
        &format!("{base}[ebm]\ndamper_power = \"simple\"\nfrequency_hz = 20.0\n"),
        "j.toml",
        &[],
    )
    .unwrap();
    assert!(e.canonical_json().contains("\"ebm\""));
    assert_eq!(Scene::from_canonical_json(&e.canonical_json()).unwrap(), e);
    assert_eq!(e.ebm.frequency_hz, Some(20.0));
}
