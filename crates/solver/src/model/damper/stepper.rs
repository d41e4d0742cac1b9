//! The time-domain stepper of a Stockbridge damper (docs/physics.md §6, default coupling): each
//! side's two DOFs integrated by the central difference with a centred damping velocity,
//! base-excited by the clamp. The 2×2 constants are made once with nalgebra; the step itself is
//! a few inlined products on fixed-size arrays, so it never allocates.

use super::stockbridge::{DamperParams, MAX_SIDES};
use nalgebra::Matrix2;
use std::f64::consts::PI;

type Mat2 = [[f64; 2]; 2];

#[inline(always)]
fn mat_vec(a: &Mat2, x: &[f64; 2]) -> [f64; 2] {
    [
        a[0][0] * x[0] + a[0][1] * x[1],
        a[1][0] * x[0] + a[1][1] * x[1],
    ]
}

#[inline(always)]
fn dot(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn to_rows(a: &Matrix2<f64>) -> Mat2 {
    [[a[(0, 0)], a[(0, 1)]], [a[(1, 0)], a[(1, 1)]]]
}

/// Time-domain state of a damper's sides: `x_n`, `x_{n−1}` and the last centred velocity per side
/// (docs/physics.md §6, default coupling). Fixed-size, so stepping never allocates.
#[derive(Clone, Debug, PartialEq)]
pub struct DamperState {
    n_sides: usize,
    x: [[f64; 2]; MAX_SIDES],
    x_prev: [[f64; 2]; MAX_SIDES],
    v: [[f64; 2]; MAX_SIDES],
    /// Predictor x_{n+1}(ü = 0) and force offset f0 for the coming step, prepared at the end of
    /// the previous one (see [`DamperStepper::advance_coupled_with`]).
    next_q: [[f64; 2]; MAX_SIDES],
    next_f0: f64,
}

impl DamperState {
    /// The damper at rest relative to its clamp. Panics if `params` has more than [`MAX_SIDES`] sides.
    pub fn new(params: &DamperParams) -> Self {
        assert!(
            params.sides.len() <= MAX_SIDES,
            "a damper has at most {MAX_SIDES} sides"
        );
        DamperState {
            n_sides: params.sides.len(),
            x: [[0.0; 2]; MAX_SIDES],
            x_prev: [[0.0; 2]; MAX_SIDES],
            v: [[0.0; 2]; MAX_SIDES],
            next_q: [[0.0; 2]; MAX_SIDES],
            next_f0: 0.0,
        }
    }
    /// Number of sides.
    pub fn n_sides(&self) -> usize {
        self.n_sides
    }
    /// `(y, φ)` of `side` at the current step n (m, rad), relative to the clamp.
    pub fn displacement(&self, side: usize) -> [f64; 2] {
        self.x[side]
    }
    /// `(y, φ)` of `side` at step n − 1.
    pub fn previous_displacement(&self, side: usize) -> [f64; 2] {
        self.x_prev[side]
    }
    /// Centred velocity `(x_{n+1} − x_{n−1})/(2Δt)` of `side` at the step the last
    /// [`DamperStepper::advance`] completed; zero before the first.
    pub fn velocity(&self, side: usize) -> [f64; 2] {
        self.v[side]
    }
    /// Sets `side`'s `x_n` and `x_{n−1}` (for restarts, or to start on a steady solution).
    pub fn set_side(&mut self, side: usize, x_n: [f64; 2], x_prev: [f64; 2]) {
        self.x[side] = x_n;
        self.x_prev[side] = x_prev;
    }
}

/// Per-side constants of the stepper.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SideStep {
    /// `A⁻¹ b`: `x_{n+1}` falls by this per unit ü_n.
    p: [f64; 2],
    /// First rows of K and C: the messenger shear is `S = K₁·x + C₁·ẋ`.
    k_row: [f64; 2],
    c_row: [f64; 2],
    /// Full C, for the dissipated power.
    c: Mat2,
    /// ∂S/∂ü_n = −C₁·p/(2Δt).
    ds_du: f64,
    /// A⁻¹·R_cur and A⁻¹·R_prev: the predictor in two products.
    q_cur: Mat2,
    q_prev: Mat2,
}

/// Per-run constants for stepping a damper with a fixed Δt and stiffness-proportional damping
/// `C = βK` (docs/physics.md §6, default coupling).
///
/// Scheme: central difference with the damping velocity centred, `ẋ_n = (x_{n+1} − x_{n−1})/(2Δt)`,
/// solved implicitly through the precomputed 2×2 `(M/Δt² + C/(2Δt))⁻¹`. It is second order (the
/// lagged `(x_n − x_{n−1})/Δt` is only first order in the damping) and, because `C ∝ K` keeps the
/// modes uncoupled, stable for `Δt < 2/ω_max` whatever β.
///
/// The shear is evaluated as `S_n = K₁·x_n + C₁·ẋ_n` (row 1 of the equation of motion), identical
/// in the discrete equations to `−m(ü_n + ÿ_n − Gφ̈_n)` but free of the `x_{n+1} − 2x_n + x_{n−1}`
/// cancellation.
#[derive(Clone, Debug, PartialEq)]
pub struct DamperStepper {
    n_sides: usize,
    /// f1 of `force_affine`, a constant.
    f1_kg: f64,
    clamp_mass_kg: f64,
    dt_s: f64,
    /// 1/(2Δt), for the centred velocities (a division kept out of the step).
    half_inv_dt: f64,
    sides: [SideStep; MAX_SIDES],
}

impl DamperStepper {
    /// Stepper with one β (s) on every side: `C = βK`, β = η/ω_ref chosen by the caller.
    /// Panics if Δt ≤ 0, β < 0 (or either non-finite) or `params` has more than [`MAX_SIDES`] sides.
    pub fn new(params: &DamperParams, dt_s: f64, beta_s: f64) -> Self {
        let betas = [beta_s; MAX_SIDES];
        Self::with_betas(params, dt_s, &betas[..params.sides.len().min(MAX_SIDES)])
    }

    /// Stepper with each side's β = η_side/ω_ref, ω_ref = 2π·`f_ref_hz`, so each side's viscous
    /// damping equals its hysteretic loss factor at `f_ref_hz` (docs/physics.md §6). Panics as [`Self::new`]
    /// and if `f_ref_hz` ≤ 0.
    pub fn with_reference_frequency(params: &DamperParams, dt_s: f64, f_ref_hz: f64) -> Self {
        assert!(
            f_ref_hz > 0.0,
            "reference frequency must be > 0, got {f_ref_hz}"
        );
        let w_ref = 2.0 * PI * f_ref_hz;
        let mut betas = [0.0; MAX_SIDES];
        for (b, s) in betas.iter_mut().zip(&params.sides) {
            *b = s.loss_factor / w_ref;
        }
        Self::with_betas(params, dt_s, &betas[..params.sides.len().min(MAX_SIDES)])
    }

    fn with_betas(params: &DamperParams, dt_s: f64, betas: &[f64]) -> Self {
        assert!(
            params.sides.len() <= MAX_SIDES,
            "a damper has at most {MAX_SIDES} sides"
        );
        assert!(
            dt_s.is_finite() && dt_s > 0.0,
            "time step must be > 0, got {dt_s}"
        );
        let mut sides = [SideStep::default(); MAX_SIDES];
        for ((st, side), &beta) in sides.iter_mut().zip(&params.sides).zip(betas) {
            assert!(beta.is_finite() && beta >= 0.0, "β must be ≥ 0, got {beta}");
            let m = side.mass_matrix();
            let k = side.stiffness_matrix();
            let c = k * beta;
            let (h, h2) = (1.0 / (2.0 * dt_s), 1.0 / (dt_s * dt_s));
            // A = M/Δt² + C/(2Δt); x_{n+1} = A⁻¹(R_cur x_n − R_prev x_{n−1}) − A⁻¹b ü_n.
            let a = m * h2 + c * h;
            let r_cur = m * (2.0 * h2) - k;
            let r_prev = m * h2 - c * h;
            let a_inv = a
                .try_inverse()
                .expect("M/Δt² + C/(2Δt) is positive definite");
            st.q_cur = to_rows(&(a_inv * r_cur));
            st.q_prev = to_rows(&(a_inv * r_prev));
            let p = a_inv * side.base_load_vector();
            st.p = [p[0], p[1]];
            let (k, c) = (to_rows(&k), to_rows(&c));
            st.k_row = k[0];
            st.c_row = c[0];
            st.c = c;
            st.ds_du = -dot(&st.c_row, &st.p) * h;
        }
        let f1_kg = sides
            .iter()
            .take(params.sides.len())
            .map(|st| st.ds_du)
            .sum::<f64>()
            - params.clamp_mass_kg;
        DamperStepper {
            n_sides: params.sides.len(),
            f1_kg,
            clamp_mass_kg: params.clamp_mass_kg,
            dt_s,
            half_inv_dt: 1.0 / (2.0 * dt_s),
            sides,
        }
    }

    /// The time step Δt (s) the constants were built for.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// `x_{n+1}` at ü_n = 0.
    #[inline(always)]
    fn predictor(st: &SideStep, x: &[f64; 2], x_prev: &[f64; 2]) -> [f64; 2] {
        let a = mat_vec(&st.q_cur, x);
        let b = mat_vec(&st.q_prev, x_prev);
        [a[0] - b[0], a[1] - b[1]]
    }

    /// The force on the conductor at step n is affine in the clamp acceleration, `F_n = f0 + f1·ü_n`
    /// (docs/physics.md §6, correction 1), with f0, f1 fixed by the state at n and n − 1; returns
    /// `(f0 [N], f1 [kg])` so the solver can solve ü_n together with the conductor. f1 is
    /// `−m_clamp` plus a term of order `βω²Δt·m` (exactly `−m_clamp` for β = 0): the hammers reach
    /// the clamp only through their messengers, so the implicit solve stays well conditioned.
    pub fn force_affine(&self, state: &DamperState) -> (f64, f64) {
        (self.predict(state).1, self.f1_kg)
    }

    /// Each side's predictor x_{n+1}(ü = 0) and the force offset f0 of [`Self::force_affine`].
    #[inline(always)]
    fn predict(&self, state: &DamperState) -> ([[f64; 2]; MAX_SIDES], f64) {
        let h = self.half_inv_dt;
        let mut q = [[0.0; 2]; MAX_SIDES];
        let mut f0 = 0.0;
        for (i, st) in self.sides.iter().enumerate().take(self.n_sides) {
            let (x, xp) = (&state.x[i], &state.x_prev[i]);
            q[i] = Self::predictor(st, x, xp);
            let v0 = [(q[i][0] - xp[0]) * h, (q[i][1] - xp[1]) * h];
            f0 += dot(&st.k_row, x) + dot(&st.c_row, &v0);
        }
        (q, f0)
    }

    /// Given the clamp acceleration ü_n (m/s²), advances the state from n to n + 1 and returns the
    /// force on the conductor at step n, `F_n = Σ S − m_clamp ü_n` (N), equal to `force_affine`'s
    /// `f0 + f1·ü_n` (docs/physics.md §6).
    pub fn advance(&self, state: &mut DamperState, clamp_accel_mps2: f64) -> f64 {
        let (q, f0) = self.predict(state);
        self.finish(state, &q, clamp_accel_mps2);
        f0 + self.f1_kg * clamp_accel_mps2
    }

    /// Moves the state to n + 1 from the predictor `q` and the clamp acceleration ü_n.
    #[inline(always)]
    fn finish(&self, state: &mut DamperState, q: &[[f64; 2]; MAX_SIDES], clamp_accel_mps2: f64) {
        let h = self.half_inv_dt;
        for (i, st) in self.sides.iter().enumerate().take(self.n_sides) {
            let xp = state.x_prev[i];
            let next = [
                q[i][0] - st.p[0] * clamp_accel_mps2,
                q[i][1] - st.p[1] * clamp_accel_mps2,
            ];
            state.v[i] = [(next[0] - xp[0]) * h, (next[1] - xp[1]) * h];
            state.x_prev[i] = state.x[i];
            state.x[i] = next;
        }
    }

    /// One coupled step: the clamp acceleration is `ü = base + g·F` (the conductor's response to
    /// the damper's own force F), and F is affine in ü ([`Self::force_affine`]); solves both, advances
    /// the state to n + 1 and returns F_n on the conductor. The same as `force_affine` followed by
    /// `advance`, with the predictor computed once per side.
    pub fn advance_coupled(
        &self,
        state: &mut DamperState,
        base_accel_mps2: f64,
        g_per_kg: f64,
    ) -> f64 {
        self.prepare(state);
        let inv = 1.0 / (1.0 - self.affine_slope_kg() * g_per_kg);
        self.advance_coupled_with(state, base_accel_mps2, g_per_kg, inv)
    }

    /// f1 of [`Self::force_affine`]: a constant of the stepper, kg.
    pub fn affine_slope_kg(&self) -> f64 {
        self.f1_kg
    }

    /// Prepares the predictor and force offset of the coming step from the state at n, n − 1
    /// (a state at rest needs none; call it after [`DamperState::set_side`]).
    #[inline(always)]
    pub fn prepare(&self, state: &mut DamperState) {
        (state.next_q, state.next_f0) = self.predict(state);
    }

    /// [`Self::advance_coupled`] with `inv = 1/(1 − f1·g)` precomputed by the caller (it is fixed
    /// for a damper at a fixed place). The part of the next step that does not depend on the
    /// conductor is prepared at the end, so that the CPU overlaps it with the conductor's step:
    /// what stays between two conductor steps is a short chain of a few products.
    #[inline(always)]
    pub fn advance_coupled_with(
        &self,
        state: &mut DamperState,
        base_accel_mps2: f64,
        g_per_kg: f64,
        inv: f64,
    ) -> f64 {
        let force = (state.next_f0 + self.f1_kg * base_accel_mps2) * inv;
        let q = state.next_q;
        self.finish(state, &q, base_accel_mps2 + g_per_kg * force);
        self.prepare(state);
        force
    }

    /// Power dissipated by the messengers' damping, `Σ_sides ẋᵀ C ẋ` (W), at the step the last
    /// [`Self::advance`] completed, from the centred velocity; for the energy balance (docs/physics.md §8).
    pub fn dissipated_power_w(&self, state: &DamperState) -> f64 {
        self.sides
            .iter()
            .zip(&state.v)
            .take(self.n_sides)
            .map(|(st, v)| dot(v, &mat_vec(&st.c, v)))
            .sum()
    }
}
