//! Wind force models. Each variant of [`crate::scene::Wind`] maps to one [`WindForce`] type that
//! owns its per-particle state; the time loop is generic over it, so a new model touches this
//! module and the enum only.

use crate::scene::ScanlanParams;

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
    }
}
