//! Wind force models. Each variant of [`crate::scene::Wind`] maps to one [`WindForce`] type that
//! owns its per-particle state; the time loop is generic over it, so a new model touches this
//! module and the enum only.
//!
//! Models (`wind.model`): `none`; `scanlan`, the paper's eq. 1 (band-limited by default, or
//! literal with `band_q = 0`, physics.md §3.1); `wake-oscillator`, a van der Pol wake per
//! particle coupled by the conductor's acceleration (Facchinetti et al. 2004, physics.md §3.2),
//! with the `literature` or `cigre-calibrated` coefficient set.

use crate::scene::{ScanlanParams, WakeParams};

/// A distributed wind load, lumped on the interior particles by tributary length.
pub trait WindForce {
    /// False for "no wind": the step then skips the wind pass entirely.
    const ACTIVE: bool;
    /// Writes the wind force on each interior particle at step n (N) into `out`, from the
    /// transverse displacements at steps n (`y`) and n−1 (`yp`). Velocity terms use the lagged
    /// velocity (d_n − d_{n−1})/Δt (physics.md §2).
    fn forces(&mut self, t_s: f64, y: &[f64], yp: &[f64], out: &mut [f64]);
}

/// No wind.
pub struct NoWind;

impl WindForce for NoWind {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn forces(&mut self, _t_s: f64, _y: &[f64], _yp: &[f64], _out: &mut [f64]) {}
}

/// Coefficients of eq. 1 (physics.md §3.1) on one particle of tributary length ℓ:
/// `F = c1 (1 − ε y²/D²) ẏ + c2 y + c3 sin(ω_st t + φ)`, with c1 = ½ρU²D·Y1/U·ℓ,
/// c2 = ½ρU²D·Y2/D·ℓ, c3 = ½ρU²D·½C_L·ℓ.
#[derive(Clone, Copy, Debug)]
struct ScanlanCoef {
    c1: f64,
    eps_over_d2: f64,
    c2: f64,
    c3: f64,
    omega: f64,
    phase: f64,
    inv_dt: f64,
}

impl ScanlanCoef {
    fn new(p: &ScanlanParams, diameter_m: f64, tributary_m: f64, dt_s: f64) -> Self {
        let q = 0.5 * p.air_density_kg_m3 * p.speed_mps * p.speed_mps * diameter_m * tributary_m;
        ScanlanCoef {
            c1: q * p.y1 / p.speed_mps,
            eps_over_d2: p.epsilon / (diameter_m * diameter_m),
            c2: q * p.y2 / diameter_m,
            c3: q * 0.5 * p.lift_coefficient,
            omega: 2.0 * std::f64::consts::PI * p.strouhal_frequency_hz(diameter_m),
            phase: p.lift_phase_rad,
            inv_dt: 1.0 / dt_s,
        }
    }
    #[inline(always)]
    fn lift(&self, t_s: f64) -> f64 {
        if self.c3 == 0.0 {
            0.0
        } else {
            self.c3 * (self.omega * t_s + self.phase).sin()
        }
    }
}

/// The paper's eq. 1 read literally (`band_q = 0`): negative damping at every frequency. Kept to
/// show its defect: it drives the low span modes (physics.md §3.1).
pub struct ScanlanLiteral {
    k: ScanlanCoef,
}

impl ScanlanLiteral {
    pub fn new(p: &ScanlanParams, diameter_m: f64, tributary_m: f64, dt_s: f64) -> Self {
        ScanlanLiteral {
            k: ScanlanCoef::new(p, diameter_m, tributary_m, dt_s),
        }
    }
}

impl WindForce for ScanlanLiteral {
    const ACTIVE: bool = true;
    #[inline(always)]
    fn forces(&mut self, t_s: f64, y: &[f64], yp: &[f64], out: &mut [f64]) {
        let k = self.k;
        let lift = k.lift(t_s);
        let n = out.len();
        let (y, yp) = (&y[..n], &yp[..n]);
        for i in 0..n {
            let v = (y[i] - yp[i]) * k.inv_dt;
            out[i] = k.c1 * (1.0 - k.eps_over_d2 * y[i] * y[i]) * v + k.c2 * y[i] + lift;
        }
    }
}

/// The band-limited Scanlan force (our default, physics.md §3.1 [D]): the Y1 and ε terms act on
/// `y_f`, the displacement passed through a resonator at ω_st with quality factor Q, so only
/// motion near f_st is fed energy and lock-in happens there. The resonator is the bilinear-
/// transform band-pass with unit gain and zero phase exactly at ω_st (RBJ form).
pub struct ScanlanBand {
    k: ScanlanCoef,
    b0: f64,
    a1: f64,
    a2: f64,
    /// y_f at steps n−1 and n−2, and y at n−2, per interior particle.
    yf1: Vec<f64>,
    yf2: Vec<f64>,
    ym2: Vec<f64>,
}

impl ScanlanBand {
    /// `y0` is the initial interior displacement (the filter starts at rest on it).
    pub fn new(
        p: &ScanlanParams,
        diameter_m: f64,
        tributary_m: f64,
        dt_s: f64,
        y_init: &[f64],
    ) -> Self {
        let k = ScanlanCoef::new(p, diameter_m, tributary_m, dt_s);
        let w0 = k.omega * dt_s;
        let alpha = w0.sin() / (2.0 * p.band_q);
        let a0 = 1.0 + alpha;
        ScanlanBand {
            k,
            b0: alpha / a0,
            a1: -2.0 * w0.cos() / a0,
            a2: (1.0 - alpha) / a0,
            yf1: vec![0.0; y_init.len()],
            yf2: vec![0.0; y_init.len()],
            ym2: y_init.to_vec(),
        }
    }
}

impl WindForce for ScanlanBand {
    const ACTIVE: bool = true;
    #[inline(always)]
    fn forces(&mut self, t_s: f64, y: &[f64], yp: &[f64], out: &mut [f64]) {
        let k = self.k;
        let (b0, a1, a2) = (self.b0, self.a1, self.a2);
        let lift = k.lift(t_s);
        let n = out.len();
        let (y, yp) = (&y[..n], &yp[..n]);
        let (yf1, yf2, ym2) = (&mut self.yf1[..n], &mut self.yf2[..n], &mut self.ym2[..n]);
        for i in 0..n {
            let yf = b0 * (y[i] - ym2[i]) - a1 * yf1[i] - a2 * yf2[i];
            let vf = (yf - yf1[i]) * k.inv_dt;
            out[i] = k.c1 * (1.0 - k.eps_over_d2 * yf * yf) * vf + k.c2 * y[i] + lift;
            yf2[i] = yf1[i];
            yf1[i] = yf;
            ym2[i] = yp[i];
        }
    }
}

/// One draw of splitmix64 as a uniform number in [0, 1): a fixed, documented generator, so a seed
/// means the same start forever. Used by `initial.kind = "random"` and the wake's initial q.
pub fn splitmix64_unit(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// Coefficients of the wake oscillator (physics.md §3.2) on one particle of tributary length ℓ:
/// force `F = lift·q − damp·ẏ` with lift = ¼ρU²D·C_L0·ℓ and damp = c_f·ℓ = γΩ_fρD²·ℓ; the wake
/// `q̈ + εΩ_f(q² − 1)q̇ + Ω_f²q = (A/D)ÿ` advanced by eq. 20 (mass 1, rate μ_q = εΩ_f(q² − 1)).
#[derive(Clone, Copy, Debug)]
struct WakeCoef {
    lift_n: f64,
    damp_n_s_per_m: f64,
    /// εΩ_f, 1/s.
    eps_omega: f64,
    /// Ω_f², 1/s².
    omega2: f64,
    /// A/D, 1/m.
    a_over_d: f64,
    dt_s: f64,
    inv_dt: f64,
    inv_dt2: f64,
}

impl WakeCoef {
    fn new(p: &WakeParams, diameter_m: f64, tributary_m: f64, dt_s: f64) -> Self {
        let omega = p.omega_f_rad_s(diameter_m);
        let rho = p.air_density_kg_m3;
        WakeCoef {
            lift_n: 0.25
                * rho
                * p.speed_mps
                * p.speed_mps
                * diameter_m
                * p.lift_coefficient
                * tributary_m,
            damp_n_s_per_m: p.gamma * omega * rho * diameter_m * diameter_m * tributary_m,
            eps_omega: p.wake_epsilon * omega,
            omega2: omega * omega,
            a_over_d: p.coupling_a / diameter_m,
            dt_s,
            inv_dt: 1.0 / dt_s,
            inv_dt2: 1.0 / (dt_s * dt_s),
        }
    }

    /// One central-difference step of the wake (eq. 20 with unit mass and the state-dependent
    /// rate μ_q = εΩ_f(q² − 1) at level n−1): q_n from q_{n−1}, q_{n−2} and ÿ_{n−1}.
    #[inline(always)]
    fn wake_step(&self, q1: f64, q2: f64, acc: f64) -> f64 {
        let mu_dt = self.eps_omega * (q1 * q1 - 1.0) * self.dt_s;
        let f = self.a_over_d * acc - self.omega2 * q1;
        let dt2 = self.dt_s * self.dt_s;
        (2.0 * dt2 * f + 4.0 * q1 - (2.0 - mu_dt) * q2) / (2.0 + mu_dt)
    }
}

/// The wake-oscillator wind (Facchinetti, de Langre & Biolley 2004; physics.md §3.2): per
/// particle a van der Pol wake variable q, driven by the particle's acceleration, whose lift
/// ¼ρU²D·C_L0·q acts on the conductor together with the fluid added damping −c_f ẏ (so the
/// power bookkeeping counts the net input). Lock-in to the mode nearest f_st comes out of the
/// coupling itself, with no band-pass.
///
/// The step at level n knows y_n and y_{n−1}; with y_{n−2} kept here, ÿ_{n−1} =
/// (y_n − 2y_{n−1} + y_{n−2})/Δt² advances q from level n−1 to n by the central difference, and
/// the force at n uses q_n: the wake equation itself is integrated without lag.
pub struct WakeOscillator {
    k: WakeCoef,
    /// q at steps n−1 and n−2, y at n−2, per interior particle.
    q1: Vec<f64>,
    q2: Vec<f64>,
    ym2: Vec<f64>,
}

impl WakeOscillator {
    /// `y_init` is the initial interior displacement (the chain starts at rest on it); q starts
    /// at rest, uniform in ±`wake_q_amplitude`, from splitmix64 seeded with `wake_seed`.
    pub fn new(
        p: &WakeParams,
        diameter_m: f64,
        tributary_m: f64,
        dt_s: f64,
        y_init: &[f64],
    ) -> Self {
        let mut state = p.wake_seed;
        let q: Vec<f64> = y_init
            .iter()
            .map(|_| p.wake_q_amplitude * (2.0 * splitmix64_unit(&mut state) - 1.0))
            .collect();
        WakeOscillator {
            k: WakeCoef::new(p, diameter_m, tributary_m, dt_s),
            q2: q.clone(),
            q1: q,
            ym2: y_init.to_vec(),
        }
    }

    /// The wake variable q at the last step, per interior particle.
    pub fn wake_variable(&self) -> &[f64] {
        &self.q1
    }

    /// The wake state (q at the last step, q one step earlier), per interior particle: with
    /// [`WakeOscillator::set_wake_state`], a continuation study carries it from one wind speed to
    /// the next at the same time step.
    pub fn wake_state(&self) -> (&[f64], &[f64]) {
        (&self.q1, &self.q2)
    }

    /// Replaces the wake state (see [`WakeOscillator::wake_state`]); slices of the particle count.
    pub fn set_wake_state(&mut self, q_last: &[f64], q_before: &[f64]) {
        self.q1.copy_from_slice(q_last);
        self.q2.copy_from_slice(q_before);
    }
}

impl WindForce for WakeOscillator {
    const ACTIVE: bool = true;
    #[inline(always)]
    fn forces(&mut self, _t_s: f64, y: &[f64], yp: &[f64], out: &mut [f64]) {
        let k = self.k;
        let n = out.len();
        let (y, yp) = (&y[..n], &yp[..n]);
        let (q1, q2, ym2) = (&mut self.q1[..n], &mut self.q2[..n], &mut self.ym2[..n]);
        for i in 0..n {
            let acc = (y[i] - 2.0 * yp[i] + ym2[i]) * k.inv_dt2;
            let q = k.wake_step(q1[i], q2[i], acc);
            let v = (y[i] - yp[i]) * k.inv_dt;
            out[i] = k.lift_n * q - k.damp_n_s_per_m * v;
            q2[i] = q1[i];
            q1[i] = q;
            ym2[i] = yp[i];
        }
    }
}

/// Something to run with a concrete wind model (the time loop is generic over it).
pub trait WindVisitor {
    type Output;
    fn visit<W: WindForce>(self, wind: W) -> Self::Output;
}

/// Builds the scene's wind model and hands it to `v`: the one place a model is chosen, before
/// the loop. `y_init` is the initial displacement of the interior particles.
pub fn with_model<V: WindVisitor>(
    wind: &crate::scene::Wind,
    diameter_m: f64,
    tributary_m: f64,
    dt_s: f64,
    y_init: &[f64],
    v: V,
) -> V::Output {
    use crate::scene::Wind;
    match wind {
        Wind::None => v.visit(NoWind),
        Wind::Scanlan(p) if p.band_q == 0.0 => {
            v.visit(ScanlanLiteral::new(p, diameter_m, tributary_m, dt_s))
        }
        Wind::Scanlan(p) => v.visit(ScanlanBand::new(p, diameter_m, tributary_m, dt_s, y_init)),
        Wind::WakeOscillator(p) => v.visit(WakeOscillator::new(
            p,
            diameter_m,
            tributary_m,
            dt_s,
            y_init,
        )),
    }
}
