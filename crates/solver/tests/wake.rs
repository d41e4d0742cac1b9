//! Tests of the wake-oscillator wind (docs/physics.md §3.2), each against an independent reference:
//! the harmonic balance of the coupled equations and the linear coupled-mode flutter band (both
//! derived below), the exact discrete-chain mode frequencies (docs/physics.md §2), and the energy
//! balance. Run in release mode.
//!
//! Facchinetti, de Langre & Biolley (J. Fluids Struct. 19, 2004), §4.2 (their Figs. 5–7): St =
//! 0.2, ε = 0.3, A = 12, γ = 0.8, C_L0 = 0.3, structural damping ξ = 3.1e-3 and mass ratio
//! μ = m/(ρD²) ≈ 250 (their M = C_L0/(16π²St²μ) ≈ 0.05/μ = 2e-4). These values were read from a
//! public reproduction of the paper's figures (a MATLAB script, "Parameters from the paper
//! (Section 4.2)"), not from the paper itself; the paper's own peak amplitude and lock-in band
//! could not be found in the stored sources, so the assertions below are against the analysis,
//! and against the lock-in band the issue quotes for this case (U_r ≈ 4.8–5.4).

use aeolian_solver::kernel::coef::Coef;
use aeolian_solver::kernel::loads::WindForce;
use aeolian_solver::model::wind::WakeOscillator;
use aeolian_solver::model::wind::{WakeParams, WakeSet};
use aeolian_solver::{simulate, Scene, Status};
use std::f64::consts::PI;

const RHO: f64 = 1.225;
const D: f64 = 0.025;
/// Natural frequency of the rigid cylinder on its spring (any value: the tests are in U_r).
const F_S: f64 = 16.0;
/// Facchinetti et al. (2004) §4.2: mass ratio and structural damping ratio.
const MU: f64 = 250.0;
const XI: f64 = 3.1e-3;

/// The dimensionless groups of the literature set with the mass ratio μ: (M, λ(δ)/δ-free part).
/// Structure, with y in diameters and time in 1/Ω_f: ÿ + λẏ + δ²y = M q, λ = 2ξδ + γ/μ,
/// M = C_L0/(16π²St²μ); wake: q̈ + ε(q² − 1)q̇ + q = A ÿ; δ = f_s/f_st = 1/(St·U_r).
fn groups(mu: f64) -> (f64, f64, f64, f64, f64) {
    let (st, eps, a, gamma, cl0) = WakeSet::Literature.coefficients();
    let m = cl0 / (16.0 * PI * PI * st * st * mu);
    (st, eps, a, gamma, m)
}

/// Harmonic balance of the coupled system at reduced velocity U_r, on the branch locked to the
/// structure (ω nearest δ): returns (ω, y0/D) or None when no locked solution exists.
///
/// Derivation. Put y = Re(Y e^{iωτ}), q = Re(Q e^{iωτ}) and keep the first harmonic of the van
/// der Pol term: (q² − 1)q̇ → (q0²/4 − 1)q̇ for q = q0 cos ωτ. With Z = δ² − ω² + iλω the
/// structure gives Y = M Q / Z, and the wake [1 − ω² + iεω(q0²/4 − 1)] Q = −Aω² Y = −AMω² Q/Z.
/// Real part: g(ω) = (1 − ω²)|Z|² + AMω²(δ² − ω²) = 0 (the frequency); imaginary part:
/// q0² = 4 [1 + AMλω²/(ε|Z|²)]; then y0 = M q0 / |Z|. At perfect tuning (δ = 1) ω = 1 solves
/// g exactly and y0 = (M/λ)·2√(1 + AM/(ελ)).
fn harmonic_balance(ur: f64, mu: f64, xi: f64) -> Option<(f64, f64)> {
    let (st, eps, a, gamma, m) = groups(mu);
    let am = a * m;
    let delta = 1.0 / (st * ur);
    let lam = 2.0 * xi * delta + gamma / mu;
    let z2 = |w: f64| (delta * delta - w * w).powi(2) + (lam * w).powi(2);
    let g = |w: f64| (1.0 - w * w) * z2(w) + am * w * w * (delta * delta - w * w);
    let mut best: Option<f64> = None;
    let n = 20_000;
    for i in 0..n {
        let (mut lo, mut hi) = (
            0.7 + 0.6 * i as f64 / n as f64,
            0.7 + 0.6 * (i + 1) as f64 / n as f64,
        );
        if g(lo) * g(hi) > 0.0 {
            continue;
        }
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if g(lo) * g(mid) <= 0.0 {
                hi = mid
            } else {
                lo = mid
            }
        }
        let w = 0.5 * (lo + hi);
        if best.is_none_or(|b| (w - delta).abs() < (b - delta).abs()) {
            best = Some(w);
        }
    }
    let w = best?;
    // Locked: the oscillation follows the structure (within 1 % of δ), not the wake's own ω = 1.
    if (w / delta - 1.0).abs() > 0.01 {
        return None;
    }
    let q0 = 2.0 * (1.0 + am * lam * w * w / (eps * z2(w))).sqrt();
    Some((w, m * q0 / z2(w).sqrt()))
}

/// The undamped linear coupled-mode flutter band (de Langre 2006): with the damping and the van
/// der Pol term dropped, (1 − ω²)(δ² − ω²) = −AMω² has complex roots ω² when (1 − δ)² < AM, i.e.
/// 1 − √(AM) < δ < 1 + √(AM); in U_r = 1/(St δ) that is the returned (low, high).
fn flutter_band(mu: f64) -> (f64, f64) {
    let (st, _, a, _, m) = groups(mu);
    let r = (a * m).sqrt();
    (1.0 / (st * (1.0 + r)), 1.0 / (st * (1.0 - r)))
}

struct Rigid {
    amp_over_d: f64,
    freq_over_fs: f64,
}

/// One rigid cylinder on a spring over 1 m of length, m ÿ + (c_s + c_f) ẏ + k y = ¼ρU²D C_L0 q,
/// integrated by eq. 20 (`Coef`, mass-proportional rate 2ξω_s) with the wind force of the span
/// model itself: `WakeOscillator` on a one-particle "chain" (so its c_f, its wake step and its
/// acceleration coupling are what is tested). Starts at rest with the default random q.
/// Returns the zero-to-peak amplitude and the zero-crossing frequency of the last 10 %.
fn rigid(ur: f64, tau_end: f64) -> Rigid {
    let m = MU * RHO * D * D;
    let ws = 2.0 * PI * F_S;
    let p = WakeParams::from_set(WakeSet::Literature, ur * F_S * D);
    let omega = p.omega_f_rad_s(D);
    let dt = 0.01 / omega.max(ws);
    let co = Coef::new(dt, 2.0 * XI * ws, m);
    let k = m * ws * ws;
    let mut w = WakeOscillator::new(&p, D, 1.0, dt, &[0.0]);
    let (mut y, mut yp) = (0.0f64, 0.0f64);
    let mut f = [0.0];
    let n = (tau_end / (omega * dt)).ceil() as usize;
    let tail = n * 9 / 10;
    let (mut ymax, mut crossings, mut t_first, mut t_last) = (0.0f64, 0usize, 0.0, 0.0);
    for s in 0..n {
        w.forces(s as f64 * dt, &[y], &[yp], &mut f);
        let yn = co.a * (f[0] - k * y) + co.b * y - co.c * yp;
        if s >= tail {
            ymax = ymax.max(yn.abs());
            if y <= 0.0 && yn > 0.0 {
                let t = (s as f64 + y / (y - yn)) * dt;
                if crossings == 0 {
                    t_first = t;
                }
                t_last = t;
                crossings += 1;
            }
        }
        yp = y;
        y = yn;
    }
    Rigid {
        amp_over_d: ymax / D,
        freq_over_fs: (crossings - 1) as f64 / (t_last - t_first) / F_S,
    }
}

/// 3000 wake periods/2π: the slowest locked case is steady by 1000 (checked: 3000, 10 000 and
/// 30 000 give the same amplitudes to 4 digits, as do Ω·Δt = 0.04, 0.01 and 0.0025).
const TAU: f64 = 3000.0;

#[test]
fn rigid_cylinder_amplitude_at_perfect_tuning_matches_the_harmonic_balance() {
    // U_r = 1/St = 5: f_st = f_s.
    let r = rigid(5.0, TAU);
    let (w, y0) = harmonic_balance(5.0, MU, XI).expect("locked at perfect tuning");
    assert!((w - 1.0).abs() < 1e-9, "harmonic balance ω = {w} at δ = 1");
    // Hand check of the closed form: M = 0.3/(16π²·0.04·250) = 1.8998e-4, λ = 2·3.1e-3 + 0.8/250
    // = 9.4e-3, AM/(ελ) = 0.8084, q0 = 2√1.8084 = 2.6895, y0/D = M q0/λ = 0.05436.
    assert!((y0 - 0.05436).abs() < 5e-5, "closed form {y0}");
    // Measured 0.0539 (−0.9 %): the first-harmonic balance of a van der Pol term with ε = 0.3
    // is good to O(ε²/16) ≈ 0.6 %; allow 2 %.
    let rel = r.amp_over_d / y0 - 1.0;
    assert!(
        rel.abs() < 0.02,
        "simulated y0/D = {:.5} against harmonic balance {y0:.5} ({:+.2} %)",
        r.amp_over_d,
        100.0 * rel
    );
    assert!(
        (r.freq_over_fs - 1.0).abs() < 2e-3,
        "f/f_s = {}",
        r.freq_over_fs
    );
}

#[test]
fn rigid_cylinder_locks_in_over_the_coupled_mode_flutter_band() {
    let (lo, hi) = flutter_band(MU);
    // Hand check: AM = 12·1.8998e-4 = 2.2797e-3, √(AM) = 0.04775: U_r from 5/1.04775 = 4.772 to
    // 5/0.95225 = 5.251 (the issue quotes ≈ 4.8–5.4 for this case).
    assert!(
        (lo - 4.772).abs() < 1e-3 && (hi - 5.251).abs() < 1e-3,
        "band {lo}–{hi}"
    );
    let mut peak = (0.0f64, 0.0f64);
    let mut locked_urs = Vec::new();
    for i in 0..=22 {
        let ur = 4.5 + 0.05 * i as f64;
        let r = rigid(ur, TAU);
        // Locked: vibrating at the structure's frequency (within 1 %) with a lock-in amplitude
        // (unlocked responses here are 0.001–0.006 D, locked ones 0.04–0.06 D).
        let locked = (r.freq_over_fs - 1.0).abs() < 0.01 && r.amp_over_d > 0.02;
        if locked {
            locked_urs.push(ur);
        }
        if r.amp_over_d > peak.1 {
            peak = (ur, r.amp_over_d);
        }
        // The band edges agree with the linear flutter band within ±0.05 in U_r (1 %, the grid
        // step): damping narrows the band a little, the van der Pol saturation shifts it a little.
        if ur > lo + 0.05 && ur < hi - 0.05 {
            assert!(
                locked,
                "U_r = {ur:.2} inside the flutter band {lo:.3}–{hi:.3} is not locked: y0/D = {:.4}, f/f_s = {:.4}",
                r.amp_over_d, r.freq_over_fs
            );
        }
        if ur < lo - 0.05 || ur > hi + 0.05 {
            assert!(
                !locked,
                "U_r = {ur:.2} outside the flutter band {lo:.3}–{hi:.3} is locked: y0/D = {:.4}",
                r.amp_over_d
            );
        }
    }
    // Measured: locked at 4.80–5.25, peak 0.0574 D at U_r = 5.20.
    let (first, last) = (locked_urs[0], *locked_urs.last().unwrap());
    assert!(
        (first - lo).abs() <= 0.05 && (last - hi).abs() <= 0.05,
        "locked from {first} to {last}, flutter band {lo:.3}–{hi:.3}"
    );
    // The peak against the harmonic balance's largest locked amplitude over the same grid
    // (0.0553 D at U_r = 5.10): within 5 % (measured +3.8 %); off tuning the first-harmonic
    // balance is less exact than at δ = 1, where the test above holds it to 2 %.
    let hb_peak = (0..=22)
        .filter_map(|i| harmonic_balance(4.5 + 0.05 * i as f64, MU, XI))
        .map(|(_, y)| y)
        .fold(0.0, f64::max);
    let rel = peak.1 / hb_peak - 1.0;
    assert!(
        rel.abs() < 0.05,
        "peak {:.4} D at U_r = {:.2} against harmonic balance {hb_peak:.4} ({:+.1} %)",
        peak.1,
        peak.0,
        100.0 * rel
    );
}

#[test]
fn rigid_cylinder_with_rising_wind_stays_locked_up_to_the_upper_edge_of_the_issue() {
    // The issue quotes lock-in at U_r ≈ 4.8–5.4 for this case. From rest the band ends at 5.25
    // (test above); lock-in is hysteretic, and with the wind rising in steps of 0.02 from U_r = 5,
    // each step starting from the last one's state (y, ẏ and the wake state, one fixed Δt), the
    // locked branch persists further. Measured: locked up to 5.42, unlocked from 5.44. The
    // harmonic balance's locked branch ends earlier (≈ 5.35): near its fold the first-harmonic
    // balance is least exact. Tolerance ±0.05 on 5.4: half the last digit the issue gives. The
    // protocol (U_r swept upwards, each point continuing from the previous state) is that of
    // Facchinetti et al.'s Fig. 5 as the public reproduction script runs it (U_r up, then down).
    let m = MU * RHO * D * D;
    let ws = 2.0 * PI * F_S;
    let k = m * ws * ws;
    let dt = 0.01 / (1.2 * ws);
    let co = Coef::new(dt, 2.0 * XI * ws, m);
    let (mut y, mut yp) = (0.0f64, 0.0f64);
    let mut state: Option<(Vec<f64>, Vec<f64>)> = None;
    let mut last_locked = 0.0;
    for i in 0..=30 {
        let ur = 5.0 + 0.02 * i as f64;
        let p = WakeParams::from_set(WakeSet::Literature, ur * F_S * D);
        let mut w = WakeOscillator::new(&p, D, 1.0, dt, &[y]);
        if let Some((q1, q2)) = &state {
            w.set_wake_state(q1, q2);
        }
        let n = (TAU / (p.omega_f_rad_s(D) * dt)) as usize;
        let mut f = [0.0];
        let mut ymax = 0.0f64;
        for s in 0..n {
            w.forces(s as f64 * dt, &[y], &[yp], &mut f);
            let yn = co.a * (f[0] - k * y) + co.b * y - co.c * yp;
            if s > n * 9 / 10 {
                ymax = ymax.max(yn.abs());
            }
            yp = y;
            y = yn;
        }
        let (q1, q2) = w.wake_state();
        state = Some((q1.to_vec(), q2.to_vec()));
        if ymax / D > 0.02 {
            last_locked = ur;
        } else {
            break;
        }
    }
    assert!(
        (last_locked - 5.4f64).abs() <= 0.05,
        "rising wind: last locked at U_r = {last_locked:.2}, the issue's upper edge ≈ 5.4"
    );
}

const C_MPS: f64 = 116.880_7; // √(T/m) at 18 % RTS: √(23 058 / 1.688)
const SPAN_M: f64 = 20.0;
const DX_M: f64 = 0.25;

/// Exact frequency of mode n of the discrete chain (docs/physics.md §2).
fn chain_freq(n: usize) -> f64 {
    C_MPS / (PI * DX_M) * (n as f64 * PI * DX_M / (2.0 * SPAN_M)).sin()
}

fn span_scene(speed_mps: f64, extra: &str) -> Scene {
    let text = format!(
        "[span]\nlength_m = {SPAN_M}\ntension_pct_rts = 18.0\n[mesh]\nelement_length_m = {DX_M}\n\
         [wind]\nmodel = \"wake-oscillator\"\nparameters = \"literature\"\nspeed_mps = {speed_mps}\n\
         [output]\nprobes_m = [7.1]\n{extra}"
    );
    Scene::from_toml_str(&text, "wake-span.toml", &[]).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn on_a_span_it_locks_to_the_chain_mode_nearest_the_strouhal_frequency() {
    // 20 m span, 80 elements; modes 5 and 6 at 14.587 and 17.494 Hz (2.9 Hz apart). The wind puts
    // f_st 1 % above each, inside the lock-in band of this mass ratio (μ = m/ρD² = 2205: √(AM) =
    // 1.6 %, the flutter band above), from a random start that favours no mode.
    let mut modes = Vec::new();
    for n in [5usize, 6] {
        let f_n = chain_freq(n);
        let speed = 1.01 * f_n * D / 0.2;
        let s = span_scene(
            speed,
            "[time]\nduration_s = 150.0\n[initial]\nkind = \"random\"\namplitude_m = 1e-5\n",
        );
        let o = simulate(&s);
        assert_eq!(o.status, Status::Ok, "{:?}", o.error);
        let f = o.frequency_hz.unwrap();
        let f_st = o.strouhal_frequency_hz.unwrap();
        let nearest = (1..80)
            .min_by(|&a, &b| {
                (chain_freq(a) - f_st)
                    .abs()
                    .total_cmp(&(chain_freq(b) - f_st).abs())
            })
            .unwrap();
        assert_eq!(nearest, n);
        // Measured: 14.610 Hz (+0.16 %) and 17.527 Hz (+0.19 %) at about 4 mm, where the bars'
        // stretching stiffens the chain by ≈ 0.1–0.2 %. Allow 0.4 %: a quarter of the distance to
        // f_st, a fiftieth of the mode spacing.
        let rel = f / f_n - 1.0;
        assert!(
            rel.abs() < 0.004,
            "U = {speed:.4} m/s: {f:.4} Hz, mode {n} at {f_n:.4} Hz ({:+.2} %), f_st {f_st:.4} Hz",
            100.0 * rel
        );
        assert!(
            o.amplitude_max_m > 0.05 * D,
            "no lock-in amplitude: {:.3e} m",
            o.amplitude_max_m
        );
        modes.push(n);
    }
    assert_ne!(modes[0], modes[1]);
}

#[test]
fn steady_wind_input_equals_the_self_damping_dissipation() {
    // Started on mode 5 at 4.5 mm, near its saturated amplitude (4.51 mm), and run 120 s. The
    // approach to the limit cycle is slow: the span stores E ≈ 1.45 J against P ≈ 0.019 W, and the
    // energy converges with a time constant of ≈ 57 s, so from 4.4 mm the input still exceeds the
    // dissipation by 1.9 % after 100 s (measured, and matched by the growth of the chain's energy):
    // that is storage, not a bookkeeping error. The wind power counts the lift and the fluid
    // added damping −c_f ẏ together (the net input).
    let s = span_scene(
        1.01 * chain_freq(5) * D / 0.2,
        "[time]\nduration_s = 120.0\n[initial]\nkind = \"mode\"\nmode = 5\namplitude_m = 4.5e-3\n",
    );
    let o = simulate(&s);
    assert_eq!(o.status, Status::Ok, "{:?}", o.error);
    assert!(o.steady, "not steady by {} s", o.time_s);
    let (pin, pout) = (o.wind_power_w, o.self_damping_power_w);
    assert!(pin > 0.0, "wind input {pin} W");
    // Measured +0.04 % (1.8667e-2 W against 1.8660e-2 W).
    let rel = (pin - pout) / pin;
    assert!(
        rel.abs() < 0.01,
        "wind {pin:.4e} W against self-damping {pout:.4e} W ({:+.2} %)",
        100.0 * rel
    );
}

#[test]
fn the_wake_state_is_deterministic_in_its_seed_and_bounded_at_start() {
    let p = WakeParams::from_set(WakeSet::Literature, 2.0);
    let y0 = vec![0.0; 50];
    let a = WakeOscillator::new(&p, D, 1.0, 1e-4, &y0);
    let b = WakeOscillator::new(&p, D, 1.0, 1e-4, &y0);
    assert_eq!(a.wake_variable(), b.wake_variable());
    assert!(a.wake_variable().iter().all(|q| q.abs() <= 0.1));
    assert!(a.wake_variable().iter().any(|q| q.abs() > 0.05));
    let p2 = WakeParams {
        wake_seed: 8,
        ..p.clone()
    };
    let c = WakeOscillator::new(&p2, D, 1.0, 1e-4, &y0);
    assert_ne!(a.wake_variable(), c.wake_variable());
}

#[test]
fn on_a_fixed_cylinder_the_lift_coefficient_oscillates_at_c_l0_and_the_strouhal_frequency() {
    // y ≡ 0: the wake is a free van der Pol oscillator, whose limit cycle has q0 = 2 + O(ε²) and
    // ω = Ω_f(1 − ε²/16 + O(ε⁴)) (two-timing). The lift ¼ρU²D·C_L0·q then has the amplitude
    // ½ρU²D·C_L0 per length: a lift coefficient of amplitude C_L0, the meaning of C_L0.
    let u = 2.0;
    let p = WakeParams::from_set(WakeSet::Literature, u);
    let omega = p.omega_f_rad_s(D);
    let dt = 1e-4;
    let mut w = WakeOscillator::new(&p, D, 1.0, dt, &[0.0]);
    let mut f = [0.0];
    let n = (400.0 / (omega * dt)) as usize;
    let (mut fmax, mut ups, mut t0, mut t1, mut prev) = (0.0f64, 0usize, 0.0, 0.0, 0.0);
    for s in 0..n {
        w.forces(s as f64 * dt, &[0.0], &[0.0], &mut f);
        if s > n / 2 {
            fmax = fmax.max(f[0].abs());
            if prev <= 0.0 && f[0] > 0.0 {
                let t = s as f64 * dt;
                if ups == 0 {
                    t0 = t;
                }
                t1 = t;
                ups += 1;
            }
        }
        prev = f[0];
    }
    let expected = 0.5 * RHO * u * u * D * p.lift_coefficient;
    assert!(
        (fmax / expected - 1.0).abs() < 0.01,
        "lift amplitude {fmax:.5e} N/m against ½ρU²D·C_L0 = {expected:.5e}"
    );
    let freq = (ups - 1) as f64 / (t1 - t0);
    let f_vdp = p.strouhal_frequency_hz(D) * (1.0 - 0.3f64 * 0.3 / 16.0);
    assert!(
        (freq / f_vdp - 1.0).abs() < 2e-3,
        "{freq:.4} Hz against f_st(1 − ε²/16) = {f_vdp:.4} Hz"
    );
}
