//! Tests of the 3-D path (gravity, sag, lateral drag, dynamic relaxation), each against an
//! independent reference: the elastic catenary, the blow-out angle, Irvine's out-of-plane
//! frequency, the exact discrete-chain frequency and the 2-D path. Run in release mode.

use aeolian_solver::kernel::chain::Chain;
use aeolian_solver::kernel::chain3::{step3, Chain3};
use aeolian_solver::kernel::coef::{Coef, PowerSums};
use aeolian_solver::kernel::isa::Isa;
use aeolian_solver::kernel::loads::NoWind;
use aeolian_solver::kernel::relax::{relax, StaticLoad};
use aeolian_solver::{simulate, simulate_with, Outcome, RunOptions, Scene, Status};
use std::f64::consts::PI;

const M: f64 = 1.688;
const EA: f64 = 6.3e10 * 531.68e-6;
const RTS: f64 = 128_100.0;
const G: f64 = 9.80665;

fn scene(text: &str) -> Scene {
    let text = format!("[conductor]\npreset = \"LGJ-500/45-paper\"\n{text}");
    Scene::from_toml_str(&text, "test.toml", &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// A short run of a span with gravity (and whatever `extra` adds): only its static state matters.
fn sagged(length_m: f64, pct_rts: f64, dx_m: f64, extra: &str) -> Outcome {
    let s = scene(&format!(
        "[span]\nlength_m = {length_m}\ntension_pct_rts = {pct_rts}\ngravity = true\n[mesh]\nelement_length_m = {dx_m}\n[time]\nduration_s = 0.01\n[self_damping]\nlaw = \"none\"\n[initial]\nkind = \"mode\"\nmode = 1\namplitude_m = 1e-9\n{extra}"
    ));
    simulate(&s)
}

/// The elastic catenary (Irvine 1981, §2.2) between supports at equal height, span `l`, with
/// horizontal tension `h`, weight `w` per unit *stretched* length (the model's convention: m is
/// per length as strung) and axial stiffness `ea`, written out from its Lagrangian form:
/// unstretched length L0, total weight W, V = W/2 at the support,
///   span   l = H L0/EA + (2 H L0/W) asinh(W/2H)
///   stretched length S = L0 + (L0/(W EA)) (V T_s + H² asinh(V/H)),  T_s = √(H² + V²)
///   sag    d = W L0/(8 EA) + (H L0/W) (√(1 + (W/2H)²) − 1)
/// with W = w S solved by fixed point. Returns (sag, support tension T_s).
fn elastic_catenary(l: f64, h: f64, w: f64, ea: f64) -> (f64, f64) {
    let mut s = l;
    let (mut l0, mut wt) = (l, w * l);
    for _ in 0..200 {
        wt = w * s;
        l0 = l / (h / ea + 2.0 * h / wt * (wt / (2.0 * h)).asinh());
        let v = 0.5 * wt;
        let ts = (h * h + v * v).sqrt();
        s = l0 + l0 / (wt * ea) * (v * ts + h * h * (v / h).asinh());
    }
    let sag = wt * l0 / (8.0 * ea) + h * l0 / wt * ((1.0 + (wt / (2.0 * h)).powi(2)).sqrt() - 1.0);
    (sag, (h * h + 0.25 * wt * wt).sqrt())
}

#[test]
fn static_sag_and_support_tension_match_the_elastic_catenary() {
    // 300 m at 18 % RTS (H = 23 058 N): sag ≈ 8.08 m (docs/physics.md §1).
    let o = sagged(300.0, 18.0, 1.0, "");
    assert_eq!(o.status, Status::Ok, "{:?}", o.error);
    let h = 0.18 * RTS;
    let (sag, ts) = elastic_catenary(300.0, h, M * G, EA);
    let (ms, mt) = (o.sag_m.unwrap(), o.support_tension_n.unwrap());
    let hh = o.horizontal_tension_n.unwrap();
    eprintln!("sag {ms} m vs catenary {sag} m; support {mt} N vs {ts} N; H {hh} N vs {h} N");
    assert!((ms / sag - 1.0).abs() < 1e-3, "sag {ms} vs {sag}");
    assert!((mt / ts - 1.0).abs() < 1e-3, "support tension {mt} vs {ts}");
    assert!((hh / h - 1.0).abs() < 1e-5, "H {hh} vs {h}");
    // The parabola w L²/8H is within 0.1 % too at this shallow sag (a sanity check on units).
    assert!((ms / (M * G * 300.0 * 300.0 / (8.0 * h)) - 1.0).abs() < 2e-3);
    assert_eq!(o.blowout_m, Some(0.0));
}

#[test]
fn dynamic_relaxation_converges_on_a_deep_catenary_and_matches_it() {
    // 1000 m at 5 % RTS: H/w = 387 m, sag ≈ 370 m (37 % of the span), arc length ≈ 1290 m.
    let o = sagged(1000.0, 5.0, 10.0, "");
    assert_eq!(o.status, Status::Ok, "{:?}", o.error);
    let h = 0.05 * RTS;
    let (sag, ts) = elastic_catenary(1000.0, h, M * G, EA);
    let (ms, mt) = (o.sag_m.unwrap(), o.support_tension_n.unwrap());
    eprintln!(
        "deep: sag {ms} m vs {sag} m, support {mt} N vs {ts} N, {} relaxation steps, residual {:e}",
        o.relaxation_steps.unwrap(),
        o.relaxation_residual.unwrap()
    );
    assert!(o.relaxation_residual.unwrap() <= 1e-6);
    assert!((o.horizontal_tension_n.unwrap() / h - 1.0).abs() <= 1e-6);
    assert!((ms / sag - 1.0).abs() < 1e-3, "sag {ms} vs {sag}");
    assert!((mt / ts - 1.0).abs() < 1e-3, "support tension {mt} vs {ts}");
}

#[test]
fn dynamic_relaxation_reports_when_it_does_not_converge() {
    let o = sagged(1000.0, 5.0, 10.0, "[relaxation]\nmax_steps = 100\n");
    assert_eq!(o.status, Status::Failed);
    let e = o.error.unwrap();
    assert!(
        e.contains("did not converge after 100 steps") && e.contains("residual"),
        "{e}"
    );
}

#[test]
fn blow_out_angle_is_drag_over_weight() {
    // U = 4 m/s, C_D = 1: F_z = ½ρU²D C_D = 0.245 N/m against m g = 16.55 N/m.
    let o = sagged(
        300.0,
        18.0,
        1.0,
        "[wind]\nspeed_mps = 4.0\ndrag_coefficient = 1.0\n",
    );
    assert_eq!(o.status, Status::Ok, "{:?}", o.error);
    let fz = 0.5 * 1.225 * 16.0 * 0.025 * 1.0;
    let expect = fz / (M * G);
    let tan = o.blowout_m.unwrap() / o.sag_m.unwrap();
    eprintln!(
        "blow-out {} m, sag {} m: tan θ = {tan} vs F_z/mg = {expect}",
        o.blowout_m.unwrap(),
        o.sag_m.unwrap()
    );
    assert!((tan / expect - 1.0).abs() < 5e-3, "{tan} vs {expect}");
    // The whole loaded plane: the sag along the resultant load is the catenary's under √(w²+F_z²).
    let (sag, _) = elastic_catenary(300.0, 0.18 * RTS, (M * G).hypot(fz), EA);
    let along = o.blowout_m.unwrap().hypot(o.sag_m.unwrap());
    assert!((along / sag - 1.0).abs() < 1e-3, "{along} vs {sag}");
}

/// Frequency from the upward zero crossings of a sampled signal (linear interpolation).
fn crossing_frequency(v: &[f64], dt: f64) -> f64 {
    let ups: Vec<f64> = (1..v.len())
        .filter(|&k| v[k - 1] < 0.0 && v[k] >= 0.0)
        .map(|k| (k - 1) as f64 + v[k - 1] / (v[k - 1] - v[k]))
        .collect();
    assert!(ups.len() >= 3, "too few crossings");
    (ups.len() - 1) as f64 / ((ups[ups.len() - 1] - ups[0]) * dt)
}

/// Runs `b` undamped from rest with its current displacements, returns the lateral and vertical
/// mid-span histories.
fn free_run(b: &mut Chain3, dt: f64, steps: usize) -> (Vec<f64>, Vec<f64>) {
    let ne = b.c.elements();
    let mid = ne / 2;
    let co = Coef::new(dt, 0.0, b.c.mass_kg);
    let mut sums = PowerSums::default();
    let (mut z, mut y) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    for _ in 0..steps {
        step3::<NoWind, false, false>(b, &mut NoWind, &co, 0.0, &mut sums);
        z.push(b.z[mid]);
        y.push(b.c.y[mid]);
    }
    (z, y)
}

#[test]
fn first_swing_frequency_of_the_sagged_span_is_irvines() {
    // "Swing" = the first out-of-plane (lateral, pendulum-like) mode of the sagged span. For a
    // shallow cable (sag/span ≤ 1/8) Irvine (1981, §3.3) shows that the out-of-plane modes do
    // not stretch the cable to first order and are those of a taut string under the horizontal
    // tension H: f_n = (n/2L)√(H/m), whatever the sag parameter λ². (The first *in-plane*
    // symmetric mode depends on λ² and is not the swing; here λ² ≈ 200 ≫ 4π², well past the
    // crossover.) 300 m at 18 % RTS: sag/span = 0.027.
    let (l, ne) = (300.0, 150usize);
    let h = 0.18 * RTS;
    let mut b = Chain3::from_chain(Chain::new(l, ne, h, EA, M));
    let r = relax(
        &mut b,
        &StaticLoad {
            weight_n_per_m: M * G,
            drag_n_per_m: 0.0,
            mass_kg_per_m: M,
            ea_n: EA,
            horizontal_tension_n: h,
            tolerance: 1e-6,
            max_steps: 5_000_000,
        },
    )
    .unwrap();
    for i in 1..ne {
        b.z[i] = 0.01 * (PI * i as f64 / ne as f64).sin();
    }
    b.zp.copy_from_slice(&b.z);
    let dt = 0.8 * b.step_limit_s();
    let f_irvine = (h / M).sqrt() / (2.0 * l);
    let steps = (6.0 / f_irvine / dt) as usize;
    let (z, _) = free_run(&mut b, dt, steps);
    let f = crossing_frequency(&z, dt);
    eprintln!(
        "swing: {f} Hz vs Irvine {f_irvine} Hz ({:+.3} %), relaxation {} steps",
        100.0 * (f / f_irvine - 1.0),
        r.steps
    );
    assert!((f / f_irvine - 1.0).abs() < 0.02, "{f} vs {f_irvine}");
}

/// The quasi-steady drag damps the lateral motion (docs/physics.md §3.3): a taut 100 m span blown
/// out by a 4 m/s wind, given a first lateral mode of 5 mm about that state and let go with no
/// other damping, decays as exp(−c·t/(2m)) with the linearised aerodynamic damping per length
/// c = ∂/∂ż [½ρD·C_D(U − ż)²] = ρU·D·C_D (the drag's slope at ż = 0). The rate is the slope of
/// ln|peak| over the swings' peaks, 60 s (about 36 swings); with the constant drag the swing
/// does not decay.
#[test]
fn lateral_free_decay_follows_the_linearised_aerodynamic_damping() {
    let (l, ne, t) = (100.0, 100usize, 0.18 * RTS);
    let (rho, u, d, cd) = (1.225, 4.0, 0.03, 1.0);
    let q = 0.5 * rho * u * u * d * cd;
    let rate = |relative: f64| {
        let mut b = Chain3::from_chain(Chain::new(l, ne, t, EA, M));
        relax(
            &mut b,
            &StaticLoad {
                weight_n_per_m: 0.0,
                drag_n_per_m: q,
                mass_kg_per_m: M,
                ea_n: EA,
                horizontal_tension_n: t,
                tolerance: 1e-6,
                max_steps: 5_000_000,
            },
        )
        .unwrap();
        b.drag_u_mps = u;
        b.drag_relative = relative;
        for i in 1..ne {
            b.z[i] = 0.005 * (PI * i as f64 / ne as f64).sin();
        }
        b.zp.copy_from_slice(&b.z);
        let dt = 0.8 * b.step_limit_s();
        let (z, y) = free_run(&mut b, dt, (60.0 / dt) as usize);
        assert!(
            y.iter().all(|v| v.abs() < 1e-9),
            "the vertical stays at rest"
        );
        // The swings' peaks: local maxima of |z|, with their times.
        let peaks: Vec<(f64, f64)> = (1..z.len() - 1)
            .filter(|&k| z[k].abs() > z[k - 1].abs() && z[k].abs() >= z[k + 1].abs())
            .map(|k| (k as f64 * dt, z[k].abs().ln()))
            .collect();
        assert!(peaks.len() > 40, "{} peaks", peaks.len());
        // Least-squares slope of ln|peak| against t.
        let n = peaks.len() as f64;
        let (st, sv) = peaks
            .iter()
            .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
        let (mt, mv) = (st / n, sv / n);
        let (num, den) = peaks.iter().fold((0.0, 0.0), |(a, b), p| {
            (a + (p.0 - mt) * (p.1 - mv), b + (p.0 - mt) * (p.0 - mt))
        });
        -num / den
    };
    let want = rho * u * d * cd / (2.0 * M);
    let got = rate(1.0);
    eprintln!("lateral decay rate {got:.5} 1/s against ρUDC_D/(2m) = {want:.5} 1/s");
    assert!((got / want - 1.0).abs() < 0.05, "{got} vs {want}");
    let constant = rate(0.0);
    assert!(constant.abs() < 0.02 * want, "constant drag: {constant}");
}

/// Exact frequency of mode n of the discrete chain (docs/physics.md §2).
fn chain_freq(n: usize, dx: f64, l: f64, t: f64) -> f64 {
    let c = (t / M).sqrt();
    c / (PI * dx) * (n as f64 * PI * dx / (2.0 * l)).sin()
}

#[test]
fn without_gravity_3d_chain_frequencies_equal_the_2d_ones() {
    let t = 0.18 * RTS;
    for (mode, dx) in [(1usize, 5.0), (7, 2.0)] {
        let exact = chain_freq(mode, dx, 300.0, t);
        let text = format!("[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n[mesh]\nelement_length_m = {dx}\n[time]\nduration_s = {}\n[self_damping]\nlaw = \"none\"\n[initial]\nkind = \"mode\"\nmode = {mode}\namplitude_m = 1e-3\n", 25.0 / exact);
        // The 3-D step without static load is the 2-D step of the baseline instruction set
        // operation for operation (the fused FMA step agrees with it to round-off, checked in
        // tests/physics.rs, which can move the spectral peak's last bits).
        let baseline = RunOptions {
            isa: Some(Isa::Baseline),
            ..Default::default()
        };
        let two = simulate_with(&scene(&text), baseline);
        let three = simulate(&scene(&format!("{text}\n")).clone_with_3d());
        let (f2, f3) = (two.frequency_hz.unwrap(), three.frequency_hz.unwrap());
        assert_eq!(f2, f3, "vertical mode {mode}: 2-D {f2} Hz, 3-D {f3} Hz");
        assert!((f2 / exact - 1.0).abs() < 1e-4);
        // The same mode swung laterally: the straight span is isotropic about its axis.
        let ne = (300.0 / dx) as usize;
        let mut b = Chain3::from_chain(Chain::new(300.0, ne, t, EA, M));
        for i in 1..ne {
            b.z[i] = 1e-3 * (mode as f64 * PI * i as f64 / ne as f64).sin();
        }
        b.zp.copy_from_slice(&b.z);
        let dt = 0.8 * dx / (EA / M).sqrt();
        let (z, _) = free_run(&mut b, dt, (20.0 / exact / dt) as usize);
        let fz = crossing_frequency(&z, dt);
        eprintln!(
            "mode {mode}: 2-D {f2} Hz, 3-D vertical {f3} Hz, 3-D lateral {fz} Hz, exact {exact} Hz"
        );
        assert!((fz / exact - 1.0).abs() < 1e-3, "lateral {fz} vs {exact}");
    }
}

trait With3d {
    fn clone_with_3d(&self) -> Scene;
}
impl With3d for Scene {
    /// The same scene on the 3-D path (dimensions = 3, no gravity, no drag).
    fn clone_with_3d(&self) -> Scene {
        let mut s = self.clone();
        s.three_d = Some(aeolian_solver::config::ThreeD {
            gravity: false,
            gravity_mps2: G,
            drag_coefficient: 0.0,
            drag_start: aeolian_solver::config::DragStart::Static,
            drag_model: aeolian_solver::config::DragModel::QuasiSteady,
            relaxation_tolerance: 1e-6,
            relaxation_max_steps: 1000,
        });
        s
    }
}

#[test]
fn the_3d_path_with_no_lateral_load_matches_the_2d_path() {
    // The paper's case with its wind, impulse start and damping, 3 s: the 3-D path with gravity
    // off and C_D = 0 against the 2-D path, to 1e-9 relative.
    let base = "[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n[mesh]\nelement_length_m = 1.0\n[time]\nduration_s = 3.0\nstep_s = 1e-4\n[wind]\nspeed_mps = 2.0\n[initial]\nkind = \"impulse\"\n[output]\nprobes_m = [150.0, 77.3]\n";
    let two = simulate(&scene(base));
    let three = simulate(&scene(
        &base
            .replace("[wind]\n", "[wind]\ndrag_coefficient = 0.0\n")
            .replace(
                "tension_pct_rts = 18.0\n",
                "tension_pct_rts = 18.0\ndimensions = 3\n",
            ),
    ));
    assert!(two.sag_m.is_none() && three.sag_m == Some(0.0));
    assert_eq!(three.amplitude_lateral_m, Some(0.0));
    let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs()).max(1e-300);
    let scale = two.histories[0]
        .y_m
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let mut worst: f64 = 0.0;
    for (h2, h3) in two.histories.iter().zip(&three.histories) {
        assert_eq!(h2.y_m.len(), h3.y_m.len());
        for (a, b) in h2.y_m.iter().zip(&h3.y_m) {
            worst = worst.max((a - b).abs() / scale);
        }
        assert!(h3.z_m.iter().all(|&z| z == 0.0));
    }
    eprintln!(
        "worst history difference {worst:e} of the peak; amplitude {} vs {}",
        two.amplitude_max_m, three.amplitude_max_m
    );
    assert!(worst <= 1e-9);
    assert!(rel(two.amplitude_max_m, three.amplitude_max_m) <= 1e-9);
    assert!(rel(two.wind_power_w, three.wind_power_w) <= 1e-9);
    assert!(rel(two.self_damping_power_w, three.self_damping_power_w) <= 1e-9);
}

#[test]
fn scene_keys_of_the_3d_path_are_checked() {
    let bad = |extra: &str| {
        Scene::from_toml_str(
            &format!("[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n{extra}[time]\nduration_s = 1.0\n"),
            "bad.toml",
            &[],
        )
        .unwrap_err()
    };
    let e = bad("gravity = true\ndimensions = 2\n");
    assert_eq!(e.key, "span.dimensions");
    let e = bad("dimensions = 4\n");
    assert!(e.key == "span.dimensions" && e.message.contains("2"), "{e}");
    let e = bad("[wind]\nspeed_mps = 2.0\ndrag_coefficient = 1.2\n");
    assert_eq!(e.key, "wind.drag_coefficient");
    assert!(e.message.contains("span.dimensions = 3"), "{e}");
    let e = bad("dimensions = 3\n[wind]\nspeed_mps = 2.0\ndrag_coefficient = -1\n");
    assert_eq!(e.key, "wind.drag_coefficient");
    let e = bad("dimensions = 3\n[wind]\nspeed_mps = 2.0\ndrag_start = \"later\"\n");
    assert_eq!(e.key, "wind.drag_start");
    let e = bad("gravity = true\n[relaxation]\ntolerance = 0\n");
    assert_eq!(e.key, "relaxation.tolerance");
    // A plane scene's canonical JSON has no 3-D part (its run id is unchanged).
    let s = scene("[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n[time]\nduration_s = 1.0\n");
    assert!(!s.canonical_json().contains("three_d"));
}

#[test]
fn dampers_on_the_3d_path_act_as_on_the_2d_path() {
    // Two FR-3 dampers (mirrored at 1 m, dynamic coupling) on the paper's case, 1 s: the 3-D path
    // with no lateral load gives the 2-D result to 1e-9, dampers' power included. Both on the
    // particle chain (a plane span with dampers would run the axial-grid tier by default).
    let base = "[model]\naxial = \"dynamic\"\n[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n[mesh]\nelement_length_m = 1.0\n[time]\nduration_s = 1.0\nstep_s = 1e-4\n[wind]\nspeed_mps = 2.0\n[initial]\nkind = \"impulse\"\n[[dampers]]\ntype = \"FR-3\"\nposition_m = 1.0\nmirror = true\n";
    let two = simulate(&scene(base));
    let three = simulate(&scene(
        &base
            .replace(
                "tension_pct_rts = 18.0\n",
                "tension_pct_rts = 18.0\ndimensions = 3\n",
            )
            .replace("[wind]\n", "[wind]\ndrag_coefficient = 0.0\n"),
    ));
    assert_eq!(three.status, Status::Ok);
    let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs()).max(1e-300);
    assert!(rel(two.amplitude_max_m, three.amplitude_max_m) <= 1e-9);
    assert!(rel(two.damper_power_w, three.damper_power_w) <= 1e-9);
    for (a, b) in two
        .amplitude_at_dampers_m
        .iter()
        .zip(&three.amplitude_at_dampers_m)
    {
        assert!(rel(*a, *b) <= 1e-9);
    }
    // With gravity and the blown-out static state the dampers still run and stay bounded.
    let sag = simulate(&scene(&base.replace(
        "tension_pct_rts = 18.0\n",
        "tension_pct_rts = 18.0\ngravity = true\n",
    )));
    assert_eq!(sag.status, Status::Ok, "{:?}", sag.error);
    assert!(sag.amplitude_max_broadband_m < 0.1 && sag.blowout_m.unwrap() > 0.0);
}
