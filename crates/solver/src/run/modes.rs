//! The modal content at the end of a run (docs/physics.md §2.4, "Modes"): the last state
//! projected on the chain's string modes sin(nπx/L), so a mixture names the modes that carry its
//! energy, and the wind's power measured over the last window set against what the wind model
//! gives each of those modes as one standing wave at its own amplitude (`wind_input_vs_curve`).
//!
//! Mode n of a uniform chain of N elements has the shape sin(nπi/N) at particle i and the
//! frequency f_n = (c/πΔx)·sin(nπΔx/2L) (docs/physics.md §2). Its coordinate is
//! q_n = (2/N) Σ y_i sin(nπi/N) (the discrete sines are orthogonal with Σ sin² = N/2), and a mode
//! q_n = A cos(ω_n t + φ) has A² = q_n² + (q̇_n/ω_n)² at any instant: one snapshot of y and of the
//! velocity gives each amplitude. The vibration stretches the conductor and hardens every mode:
//! averaged over a period, the Kirchhoff–Carrier string (the tension follows the mean stretch)
//! gives ω_n² = ω_n0²·[1 + EA/(16T)·(3k_n²A_n² + 2Σ_{m≠n} k_m²A_m²)] (its Duffing term, 3/4 of
//! it for the mode's own amplitude, 1/2 for each other mode's), solved with the amplitudes by a
//! few fixed-point sweeps; on the paper's span at 2 m/s it gives 16.02 Hz for mode 79, as the run
//! measures, where the linear chain says 15.33 Hz. Dampers and sag bend the true modes away from
//! the sines and sag takes up part of the stretch, so in those scenes the split is approximate.

use serde::Serialize;

/// How many modes either side of the one nearest f_ref are projected.
pub const MODES_EACH_SIDE: usize = 30;
/// How many modes the outcome lists (the largest shares).
pub const MODES_LISTED: usize = 5;

/// One mode's part of the vibration at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModeShare {
    /// Mode number n (n half-waves on the span).
    pub mode: usize,
    /// The chain's frequency of the mode, Hz.
    pub frequency_hz: f64,
    /// Its antinode amplitude, zero-to-peak, m.
    pub amplitude_m: f64,
    /// Its share of the energy of the modes projected (ω_n² A_n², summed to 1).
    pub energy_share: f64,
}

/// The state the projection reads: displacements at the last two steps and the chain.
pub struct Snapshot<'a> {
    /// Displacements at the last step, one per particle (ends included), m.
    pub y: &'a [f64],
    /// The same one step before, m.
    pub y_prev: &'a [f64],
    /// The step, s.
    pub dt_s: f64,
    /// Span length, m.
    pub length_m: f64,
    /// Transverse wave speed √(T/m), m/s.
    pub wave_speed_mps: f64,
    /// EA over the tension T (the hardening's scale; 0 for none).
    pub ea_over_t: f64,
}

/// Every mode within [`MODES_EACH_SIDE`] of the one nearest `f_ref_hz` (none below `band_low_hz`,
/// none at or above the chain's cut-off), largest energy share first.
pub fn modal_content(s: &Snapshot, f_ref_hz: f64, band_low_hz: f64) -> Vec<ModeShare> {
    let ne = s.y.len() - 1;
    if ne < 2 || s.dt_s.is_nan() || s.dt_s <= 0.0 {
        return vec![];
    }
    let dx = s.length_m / ne as f64;
    let f_of = |n: usize| {
        s.wave_speed_mps / (std::f64::consts::PI * dx)
            * (n as f64 * std::f64::consts::PI * dx / (2.0 * s.length_m)).sin()
    };
    // The string's mode spacing c/2L puts f_ref near n = 2L f_ref / c.
    let n_ref = (2.0 * s.length_m * f_ref_hz / s.wave_speed_mps)
        .round()
        .max(1.0) as usize;
    let lo = n_ref.saturating_sub(MODES_EACH_SIDE).max(1);
    let hi = (n_ref + MODES_EACH_SIDE).min(ne - 1);
    // Each mode's coordinate at the half step between the snapshots, and its velocity there (the
    // central difference), with its wavenumber.
    let coords: Vec<(usize, f64, f64, f64)> = (lo..=hi)
        .filter(|&n| f_of(n) >= band_low_hz)
        .map(|n| {
            let kd = n as f64 * std::f64::consts::PI / ne as f64;
            let (mut q, mut qp) = (0.0, 0.0);
            for i in 1..ne {
                let w = (kd * i as f64).sin();
                q += s.y[i] * w;
                qp += s.y_prev[i] * w;
            }
            let (q, qp) = (2.0 * q / ne as f64, 2.0 * qp / ne as f64);
            let k = n as f64 * std::f64::consts::PI / s.length_m;
            (n, 0.5 * (q + qp), (q - qp) / s.dt_s, k)
        })
        .collect();
    // Amplitudes and hardened frequencies together (module doc): four sweeps converge far below
    // the figures' digits at the amplitudes aeolian vibration reaches ((kA)² EA/T < 0.1).
    let mut freq: Vec<f64> = coords.iter().map(|c| f_of(c.0)).collect();
    let mut amp = vec![0.0; coords.len()];
    for _ in 0..4 {
        for (j, &(_, q, v, _)) in coords.iter().enumerate() {
            let omega = 2.0 * std::f64::consts::PI * freq[j];
            amp[j] = (q * q + (v / omega).powi(2)).sqrt();
        }
        let stretch: f64 = coords
            .iter()
            .zip(&amp)
            .map(|(c, a)| (c.3 * a).powi(2))
            .sum();
        for (j, c) in coords.iter().enumerate() {
            let own = (c.3 * amp[j]).powi(2);
            let h = 1.0 + s.ea_over_t / 16.0 * (3.0 * own + 2.0 * (stretch - own));
            freq[j] = f_of(c.0) * h.sqrt();
        }
    }
    let mut out: Vec<ModeShare> = coords
        .iter()
        .zip(freq.iter().zip(&amp))
        .map(|(c, (&f, &a))| ModeShare {
            mode: c.0,
            frequency_hz: f,
            amplitude_m: a,
            energy_share: 0.0,
        })
        .collect();
    let energy = |m: &ModeShare| (m.frequency_hz * m.amplitude_m).powi(2);
    let total: f64 = out.iter().map(energy).sum();
    if total > 0.0 {
        for m in &mut out {
            m.energy_share = energy(m) / total;
        }
    }
    out.sort_by(|a, b| {
        b.energy_share
            .total_cmp(&a.energy_share)
            .then(a.mode.cmp(&b.mode))
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Two modes of a 100-element chain, written as A_n cos(ω_n t + φ_n) at two instants one
    /// step apart: the projection gives back each amplitude and their energy shares.
    #[test]
    fn two_modes_are_found_with_their_amplitudes_and_shares() {
        let (ne, l, c, dt) = (100usize, 30.0, 100.0, 1e-5);
        let dx = l / ne as f64;
        let f = |n: usize| c / (PI * dx) * (n as f64 * PI * dx / (2.0 * l)).sin();
        let modes = [(8usize, 2e-3, 0.3), (9usize, 1e-3, 1.1)];
        let state = |t: f64| -> Vec<f64> {
            (0..=ne)
                .map(|i| {
                    modes
                        .iter()
                        .map(|&(n, a, ph)| {
                            a * (n as f64 * PI * i as f64 / ne as f64).sin()
                                * (2.0 * PI * f(n) * t + ph).cos()
                        })
                        .sum()
                })
                .collect()
        };
        // The snapshot's velocity is that of the half step, its displacement their mean: at
        // t = ±dt/2 both are exact to O((ω dt)²).
        let (y, yp) = (state(0.5 * dt), state(-0.5 * dt));
        let s = Snapshot {
            y: &y,
            y_prev: &yp,
            dt_s: dt,
            length_m: l,
            wave_speed_mps: c,
            ea_over_t: 0.0,
        };
        let m = modal_content(&s, f(8), 1.0);
        assert_eq!((m[0].mode, m[1].mode), (8, 9));
        assert!((m[0].amplitude_m / 2e-3 - 1.0).abs() < 1e-4, "{:?}", m[0]);
        assert!((m[1].amplitude_m / 1e-3 - 1.0).abs() < 1e-4, "{:?}", m[1]);
        let e8 = (f(8) * 2e-3f64).powi(2);
        let e9 = (f(9) * 1e-3f64).powi(2);
        assert!((m[0].energy_share - e8 / (e8 + e9)).abs() < 1e-4);
        assert!(m[2].energy_share < 1e-8, "nothing else: {:?}", m[2]);
    }
}
