//! The damped central-difference step (paper eq. 20, docs/physics.md §2), its stability limit,
//! and [`advance`], the inner loop of a run through the run-time instruction-set dispatch.

use crate::kernel::chain::Chain;
use crate::kernel::coef::{Coef, PowerSums};
use crate::kernel::element::chain_forces;
use crate::kernel::isa::Isa;
use crate::kernel::loads::{PointLoads, WindForce};

/// Explicit stability limit Δt_crit = Δx/√(EA/m) (docs/physics.md §2): the highest axial chain mode
/// has ω = 2c_ax/Δx and the central difference needs ω·Δt ≤ 2.
pub fn stability_limit_s(element_length_m: f64, axial_wave_speed_mps: f64) -> f64 {
    element_length_m / axial_wave_speed_mps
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
/// [`crate::kernel::chain3::Chain3`]. One [`advance`] (and its instruction-set variants) serves both.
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
