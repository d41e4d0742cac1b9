//! The particle chain as structure-of-arrays: positions at steps n and n−1, bar forces.

use crate::kernel::line_vec::LineVec;

/// The entry of the chain's arrays at the start of a 64-byte line: particle 1 of the positions
/// (the vector loops over particles start there), bar 0 of the bar arrays (the bar loop starts
/// there), entry 0 of the per-particle scratch (particle 1's, as in the wind's state).
pub(crate) const PARTICLE_1: usize = 1;
/// See [`PARTICLE_1`].
pub(crate) const BAR_0: usize = 0;
/// See [`PARTICLE_1`].
const INTERIOR_0: usize = 0;

/// Particles `0..=elements` at `x_i = i·Δx`, pinned at both ends; massless bars between them.
///
/// Only the interior particles `1..elements` move. `x, y` hold step n, `xp, yp` step n−1; the
/// update writes step n+1 over n−1 and swaps, so nothing is allocated after construction.
///
/// Every array is a [`LineVec`] with particle 1 of the positions, bar 0 of the bar arrays (the
/// forces, u) and entry 0 (particle 1) of the per-particle scratch at the start of a 64-byte
/// line, as the wind's state: the fused step's loops (`kernel/step.rs`) start there, so most of
/// their AVX-512 loads and stores do not split a line. (Bar 0 rather than bar 1 for u, which the
/// one pass reads from bar 1, measured faster on AVX2, whose two-pass form reads it from bar 0,
/// and no slower on AVX-512.)
#[derive(Clone, Debug)]
pub struct Chain {
    pub x: LineVec,
    pub y: LineVec,
    pub xp: LineVec,
    pub yp: LineVec,
    /// Bar forces N·e, one per element (scratch of pass 1).
    pub fx: LineVec,
    pub fy: LineVec,
    /// 1/(√2·l) of every bar at the last step: the warm start of the fused kernel's Newton
    /// reciprocal square root (`kernel/step.rs`; the √2 saves it a product a bar).
    /// [`Chain::sync_lengths`] sets it exactly.
    pub inv_sqrt2_l: LineVec,
    /// A measuring step's per-particle power terms (scratch of the update, summed in fixed
    /// lanes; the fused step's x velocities).
    pub power: LineVec,
    /// A measuring step's y velocity of every interior particle (scratch of the fused step).
    pub vy: LineVec,
    /// Steps left that the fused step takes with one Newton iteration more, after its fix-up
    /// last ran (`kernel/step.rs`, [`crate::kernel::step::NEWTON_HARD_STEPS`]).
    pub newton_hard_steps: u32,
    /// Rest length of every bar l0 (= Δx: the straight pretensioned span is the reference), m.
    pub l0_m: f64,
    /// Pretension T0, N.
    pub tension_n: f64,
    /// EA/l0, N/m.
    pub k_n_per_m: f64,
    /// Lumped mass of an interior particle (m·Δx, its tributary length), kg.
    pub mass_kg: f64,
}

impl Chain {
    /// A straight chain of `elements` bars over `length_m` under `tension_n`.
    pub fn new(
        length_m: f64,
        elements: usize,
        tension_n: f64,
        ea_n: f64,
        mass_kg_per_m: f64,
    ) -> Chain {
        let dx = length_m / elements as f64;
        let x: Vec<f64> = (0..=elements).map(|i| i as f64 * dx).collect();
        Chain {
            xp: LineVec::from_slice(PARTICLE_1, &x),
            yp: LineVec::zeros(PARTICLE_1, elements + 1),
            x: LineVec::from_slice(PARTICLE_1, &x),
            y: LineVec::zeros(PARTICLE_1, elements + 1),
            fx: LineVec::zeros(BAR_0, elements),
            fy: LineVec::zeros(BAR_0, elements),
            power: LineVec::zeros(INTERIOR_0, elements),
            vy: LineVec::zeros(INTERIOR_0, elements),
            inv_sqrt2_l: LineVec::filled(BAR_0, elements, 1.0 / (std::f64::consts::SQRT_2 * dx)),
            newton_hard_steps: 0,
            l0_m: dx,
            tension_n,
            k_n_per_m: ea_n / dx,
            mass_kg: mass_kg_per_m * dx,
        }
    }

    /// Sets the fused kernel's warm start (1/(√2·l) of every bar) exactly from the positions at
    /// step n: call it after moving particles by more than a step's motion (a start shape).
    pub fn sync_lengths(&mut self) {
        for j in 0..self.elements() {
            let (dx, dy) = (self.x[j + 1] - self.x[j], self.y[j + 1] - self.y[j]);
            self.inv_sqrt2_l[j] = 1.0 / (2.0 * (dx * dx + dy * dy)).sqrt();
        }
    }

    /// Number of bars.
    pub fn elements(&self) -> usize {
        self.fx.len()
    }

    /// Number of particles, pinned ends included.
    pub fn particles(&self) -> usize {
        self.x.len()
    }

    /// Reference position of particle i along the span, m.
    pub fn station_m(&self, i: usize) -> f64 {
        i as f64 * self.l0_m
    }

    /// Total mechanical energy, J: kinetic (velocity (d_n − d_{n−1})/Δt) plus bar strain energy.
    pub fn energy_j(&self, dt_s: f64) -> f64 {
        let mut e = 0.0;
        for i in 1..self.elements() {
            let vx = (self.x[i] - self.xp[i]) / dt_s;
            let vy = (self.y[i] - self.yp[i]) / dt_s;
            e += 0.5 * self.mass_kg * (vx * vx + vy * vy);
        }
        for j in 0..self.elements() {
            // Mean of the two levels: the half-step energy of the leapfrog scheme.
            let s = |x: &[f64], y: &[f64]| {
                crate::kernel::element::bar_energy(
                    x[j + 1] - x[j],
                    y[j + 1] - y[j],
                    self.tension_n,
                    self.k_n_per_m,
                    self.l0_m,
                )
            };
            e += 0.5 * (s(&self.x, &self.y) + s(&self.xp, &self.yp));
        }
        e
    }

    /// Transverse displacement at `s_m` along the span, linear between particles (the lever rule of
    /// paper eqs. 14–15 read backwards).
    pub fn y_at(&self, s_m: f64) -> f64 {
        let (i, w) = self.locate(s_m);
        self.y[i] * (1.0 - w) + self.y[i + 1] * w
    }

    /// Element index and fractional position of a station: s = (i + w)·Δx, 0 ≤ w ≤ 1.
    pub fn locate(&self, s_m: f64) -> (usize, f64) {
        let u = (s_m / self.l0_m).clamp(0.0, self.elements() as f64);
        let i = (u.floor() as usize).min(self.elements() - 1);
        (i, u - i as f64)
    }
}
