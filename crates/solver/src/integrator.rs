//! The damped central-difference step (paper eq. 20), its stability limit, and the run-time
//! choice of vector instructions.

use crate::coupling::PointLoads;
use crate::element::chain_forces;
use crate::mesh::Chain;
use crate::wind::WindForce;

/// Explicit stability limit Δt_crit = Δx/√(EA/m) (physics.md §2): the highest axial chain mode
/// has ω = 2c_ax/Δx and the central difference needs ω·Δt ≤ 2.
pub fn stability_limit_s(element_length_m: f64, axial_wave_speed_mps: f64) -> f64 {
    element_length_m / axial_wave_speed_mps
}

/// Coefficients of eq. 20: `d_{n+1} = a·F + b·d_n − c·d_{n−1}` with
/// a = 2Δt²/((2+μΔt)M), b = 4/(2+μΔt), c = (2−μΔt)/(2+μΔt).
#[derive(Clone, Copy, Debug)]
pub struct Coef {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub dt_s: f64,
    /// μ, 1/s.
    pub mu_per_s: f64,
    pub mass_kg: f64,
}

impl Coef {
    pub fn new(dt_s: f64, mu_per_s: f64, mass_kg: f64) -> Coef {
        let d = 2.0 + mu_per_s * dt_s;
        Coef {
            a: 2.0 * dt_s * dt_s / (d * mass_kg),
            b: 4.0 / d,
            c: (2.0 - mu_per_s * dt_s) / d,
            dt_s,
            mu_per_s,
            mass_kg,
        }
    }
}

/// Power sums sampled on measuring steps, with the central velocity (d_{n+1} − d_{n−1})/(2Δt)
/// the scheme itself uses for its damping term, so the bookkeeping is the scheme's own.
#[derive(Clone, Copy, Debug, Default)]
pub struct PowerSums {
    /// Σ_steps Σ_i F_wind,i · v_i, W.
    pub wind_w: f64,
    /// Σ_steps Σ_i μ M |v_i|², W.
    pub self_damping_w: f64,
    /// Σ_steps power taken out of the conductor by point loads (dampers), W.
    pub damper_w: f64,
    /// Number of measuring steps summed.
    pub samples: u64,
}

/// One time step of the chain: bar forces (pass 1), wind forces, and the update of every interior
/// particle (pass 2). Point loads (dampers, the impulse) are added afterwards by the caller as
/// `a·P`, since the update is linear in the force. Nothing allocates.
#[inline(always)]
pub fn step<W: WindForce, const MEASURE: bool>(
    ch: &mut Chain,
    wind: &mut W,
    fw: &mut [f64],
    co: &Coef,
    t_s: f64,
    sums: &mut PowerSums,
) {
    chain_forces(
        &ch.x,
        &ch.y,
        &mut ch.fx,
        &mut ch.fy,
        ch.tension_n,
        ch.k_n_per_m,
        ch.l0_m,
    );
    let ne = ch.elements();
    let n = ne - 1;
    if W::ACTIVE {
        wind.forces(t_s, &ch.y[1..ne], &ch.yp[1..ne], &mut fw[..n]);
    }
    let (a, b, c) = (co.a, co.b, co.c);
    let (fxl, fxr, fyl, fyr) = (&ch.fx[..n], &ch.fx[1..ne], &ch.fy[..n], &ch.fy[1..ne]);
    let (x, y) = (&ch.x[1..ne], &ch.y[1..ne]);
    let (xp, yp) = (&mut ch.xp[1..ne], &mut ch.yp[1..ne]);
    let fw = &fw[..n];
    let half_inv_dt = 0.5 / co.dt_s;
    let (mut pw, mut pd) = (0.0, 0.0);
    for i in 0..n {
        let fx = fxr[i] - fxl[i];
        let mut fy = fyr[i] - fyl[i];
        if W::ACTIVE {
            fy += fw[i];
        }
        let xn = a * fx + b * x[i] - c * xp[i];
        let yn = a * fy + b * y[i] - c * yp[i];
        if MEASURE {
            let vx = (xn - xp[i]) * half_inv_dt;
            let vy = (yn - yp[i]) * half_inv_dt;
            if W::ACTIVE {
                pw += fw[i] * vy;
            }
            pd += vx * vx + vy * vy;
        }
        xp[i] = xn;
        yp[i] = yn;
    }
    if MEASURE {
        sums.wind_w += pw;
        sums.self_damping_w += pd * co.mu_per_s * co.mass_kg;
        sums.samples += 1;
    }
    std::mem::swap(&mut ch.x, &mut ch.xp);
    std::mem::swap(&mut ch.y, &mut ch.yp);
}

/// A chain the damped central difference advances: the plane [`Chain`] or the 3-D
/// [`crate::chain3::Chain3`]. One [`advance`] (and its instruction-set variants) serves both.
pub trait Stepped {
    /// One step of eq. 20 with the wind (point loads come after, from the caller).
    fn step<W: WindForce, const MEASURE: bool>(
        &mut self,
        wind: &mut W,
        fw: &mut [f64],
        co: &Coef,
        t_s: f64,
        sums: &mut PowerSums,
    );
    /// The x–y chain the point loads (dampers) act on.
    fn plane(&mut self) -> &mut Chain;
}

impl Stepped for Chain {
    #[inline(always)]
    fn step<W: WindForce, const MEASURE: bool>(
        &mut self,
        wind: &mut W,
        fw: &mut [f64],
        co: &Coef,
        t_s: f64,
        sums: &mut PowerSums,
    ) {
        step::<W, MEASURE>(self, wind, fw, co, t_s, sums)
    }
    #[inline(always)]
    fn plane(&mut self) -> &mut Chain {
        self
    }
}

/// `steps` plain steps, then one measuring step if `measure` (the inner loop of a run); point
/// loads are applied after every step.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn advance_body<S: Stepped, W: WindForce, P: PointLoads>(
    ch: &mut S,
    wind: &mut W,
    loads: &mut P,
    fw: &mut [f64],
    co: &Coef,
    t0_s: f64,
    steps: usize,
    measure: bool,
    sums: &mut PowerSums,
) {
    let plain = if measure { steps - 1 } else { steps };
    for k in 0..plain {
        ch.step::<W, false>(wind, fw, co, t0_s + k as f64 * co.dt_s, sums);
        loads.apply::<false>(ch.plane(), co, sums);
    }
    if measure {
        ch.step::<W, true>(wind, fw, co, t0_s + plain as f64 * co.dt_s, sums);
        loads.apply::<true>(ch.plane(), co, sums);
    }
}

/// Vector instruction set used by the step, detected at run time (sweeps run on nodes that may
/// differ from the build machine). Every variant gives bit-identical results: the code is the
/// same and Rust never contracts a·b + c into an FMA on its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    Avx512,
    Avx2,
    Baseline,
}

impl Isa {
    /// The best set this CPU has.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx512dq")
            {
                return Isa::Avx512;
            }
            if std::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }
    /// Whether this CPU can run `self`.
    pub fn available(self) -> bool {
        match self {
            Isa::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                std::is_x86_feature_detected!("avx512f")
                    && std::is_x86_feature_detected!("avx512dq")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Baseline => "baseline",
        }
    }
}

/// Advances a plane or 3-D chain `steps ≥ 1` steps from time `t0_s` with the chosen instruction
/// set; the last one accumulates power sums if `measure`.
#[allow(clippy::too_many_arguments)]
pub fn advance<S: Stepped, W: WindForce, P: PointLoads>(
    isa: Isa,
    ch: &mut S,
    wind: &mut W,
    loads: &mut P,
    fw: &mut [f64],
    co: &Coef,
    t0_s: f64,
    steps: usize,
    measure: bool,
    sums: &mut PowerSums,
) {
    if steps == 0 {
        return;
    }
    isa_dispatch!(isa, advance_body [S: Stepped, W: WindForce, P: PointLoads] (
        ch: &mut S, wind: &mut W, loads: &mut P, fw: &mut [f64], co: &Coef, t0_s: f64,
        steps: usize, measure: bool, sums: &mut PowerSums
    ) -> ())
}
