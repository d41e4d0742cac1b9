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
///
/// `FMA = false` is the square-root-and-divide step (the baseline without FMA). `FMA = true`
/// (AVX2/AVX-512, where `mul_add` is one instruction) takes 1/l by [`NEWTON`] Newton iterations
/// warm-started from the last step's 1/l (`ch.rinv`), which reach round-off, and fuses every
/// a·b + c: no square root and no division in the loop.
#[inline(always)]
pub fn step<W: WindForce, const MEASURE: bool, const FMA: bool>(
    ch: &mut Chain,
    wind: &mut W,
    fw: &mut [f64],
    co: &Coef,
    t_s: f64,
    sums: &mut PowerSums,
) {
    if FMA {
        fused_forces(ch);
    } else {
        chain_forces(
            &ch.x,
            &ch.y,
            &mut ch.fx,
            &mut ch.fy,
            ch.tension_n,
            ch.k_n_per_m,
            ch.l0_m,
        );
    }
    let ne = ch.elements();
    let n = ne - 1;
    if W::ACTIVE {
        wind.forces(t_s, &ch.y[1..ne], &ch.yp[1..ne], &mut fw[..n]);
    }
    let (fxl, fxr, fyl, fyr) = (&ch.fx[..n], &ch.fx[1..ne], &ch.fy[..n], &ch.fy[1..ne]);
    let (x, y) = (&ch.x[1..ne], &ch.y[1..ne]);
    let (xp, yp) = (&mut ch.xp[1..ne], &mut ch.yp[1..ne]);
    let (pw, pd) =
        update::<MEASURE, FMA>(W::ACTIVE, [fxl, fxr, fyl, fyr, x, y, &fw[..n]], xp, yp, co);
    if MEASURE {
        sums.wind_w += pw;
        sums.self_damping_w += pd * co.mu_per_s * co.mass_kg;
        sums.samples += 1;
    }
    std::mem::swap(&mut ch.x, &mut ch.xp);
    std::mem::swap(&mut ch.y, &mut ch.yp);
}

/// Pass 1 of the fused step: N·e of every bar with 1/l by three warm-started Newton iterations
/// r ← r + r(½ − ½l²r²), all a·b + c fused. The bar law is the one of `element::bar_force`,
/// N = T0 + (EA/l0)(l − l0) with l = l²·r.
#[inline(always)]
fn fused_forces(ch: &mut Chain) {
    let n = ch.fx.len();
    fused_bars(
        [&ch.x[..n], &ch.x[1..n + 1], &ch.y[..n], &ch.y[1..n + 1]],
        &mut ch.fx[..n],
        &mut ch.fy[..n],
        &mut ch.rinv[..n],
        (ch.tension_n, ch.k_n_per_m, ch.l0_m),
    );
}

/// Newton iterations of the fused step's 1/l: from a warm start within ε of 1/l they leave
/// 1.5·ε² after one, ≈ 3.4·ε⁴ after two and ≈ 17·ε⁸ after three. A bar's length changes by far
/// less than ε = 1e-3 of itself in a step (the violent random starts of the tests included), so
/// three iterations reach round-off for every step.
const NEWTON: usize = 3;

/// The loop of [`fused_forces`] on slices, so the compiler knows they do not overlap.
#[inline(always)]
fn fused_bars(
    [xa, xb, ya, yb]: [&[f64]; 4],
    fx: &mut [f64],
    fy: &mut [f64],
    rinv: &mut [f64],
    (t0, k, l0): (f64, f64, f64),
) {
    let n = fx.len();
    let (xa, xb, ya, yb, fy, rinv) = (
        &xa[..n],
        &xb[..n],
        &ya[..n],
        &yb[..n],
        &mut fy[..n],
        &mut rinv[..n],
    );
    for j in 0..n {
        let dx = xb[j] - xa[j];
        let dy = yb[j] - ya[j];
        let h = 0.5 * dx.mul_add(dx, dy * dy);
        let mut r = rinv[j];
        for _ in 0..NEWTON {
            let e = (-h * r).mul_add(r, 0.5);
            r = r.mul_add(e, r);
        }
        rinv[j] = r;
        let l = (h + h) * r;
        let s = k.mul_add(l - l0, t0) * r;
        fx[j] = s * dx;
        fy[j] = s * dy;
    }
}

/// Pass 2 on slices (the left and right bar forces, x, y and the wind force of every interior
/// particle; x_{n−1}, y_{n−1}, overwritten with step n+1): returns the wind and damping power
/// sums of a measuring step.
#[inline(always)]
fn update<const MEASURE: bool, const FMA: bool>(
    wind: bool,
    [fxl, fxr, fyl, fyr, x, y, fw]: [&[f64]; 7],
    xp: &mut [f64],
    yp: &mut [f64],
    co: &Coef,
) -> (f64, f64) {
    let n = xp.len();
    let (fxl, fxr, fyl, fyr, x, y, fw, yp) = (
        &fxl[..n],
        &fxr[..n],
        &fyl[..n],
        &fyr[..n],
        &x[..n],
        &y[..n],
        &fw[..n],
        &mut yp[..n],
    );
    let (a, b, c) = (co.a, co.b, co.c);
    let half_inv_dt = 0.5 / co.dt_s;
    let (mut pw, mut pd) = (0.0, 0.0);
    for i in 0..n {
        let fx = fxr[i] - fxl[i];
        let mut fy = fyr[i] - fyl[i];
        if wind {
            fy += fw[i];
        }
        let (xn, yn) = if FMA {
            (
                a.mul_add(fx, b.mul_add(x[i], -c * xp[i])),
                a.mul_add(fy, b.mul_add(y[i], -c * yp[i])),
            )
        } else {
            (a * fx + b * x[i] - c * xp[i], a * fy + b * y[i] - c * yp[i])
        };
        if MEASURE {
            let vx = (xn - xp[i]) * half_inv_dt;
            let vy = (yn - yp[i]) * half_inv_dt;
            if wind {
                pw += fw[i] * vy;
            }
            pd += vx * vx + vy * vy;
        }
        xp[i] = xn;
        yp[i] = yn;
    }
    (pw, pd)
}

/// A chain the damped central difference advances: the plane [`Chain`] or the 3-D
/// [`crate::kernel::chain3::Chain3`]. One [`advance`] (and its instruction-set variants) serves both.
pub trait Stepped {
    /// One step of eq. 20 with the wind (point loads come after, from the caller); `FMA` says
    /// whether the caller's instruction set fuses multiply-adds (a body may ignore it).
    fn step<W: WindForce, const MEASURE: bool, const FMA: bool>(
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
    fn step<W: WindForce, const MEASURE: bool, const FMA: bool>(
        &mut self,
        wind: &mut W,
        fw: &mut [f64],
        co: &Coef,
        t_s: f64,
        sums: &mut PowerSums,
    ) {
        step::<W, MEASURE, FMA>(self, wind, fw, co, t_s, sums)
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
fn advance_body<S: Stepped, W: WindForce, P: PointLoads, const FMA: bool>(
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
        ch.step::<W, false, FMA>(wind, fw, co, t0_s + k as f64 * co.dt_s, sums);
        loads.apply::<false>(ch.plane(), co, sums);
    }
    if measure {
        ch.step::<W, true, FMA>(wind, fw, co, t0_s + plain as f64 * co.dt_s, sums);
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
    isa_dispatch_fma!(isa, advance_body [S: Stepped, W: WindForce, P: PointLoads] (
        ch: &mut S, wind: &mut W, loads: &mut P, fw: &mut [f64], co: &Coef, t0_s: f64,
        steps: usize, measure: bool, sums: &mut PowerSums
    ) -> ())
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn advance_body_unfused<S: Stepped, W: WindForce, P: PointLoads>(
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
    advance_body::<S, W, P, false>(ch, wind, loads, fw, co, t0_s, steps, measure, sums)
}

/// As [`advance`] with the square-root-and-divide step on every instruction set (the kernel
/// before the fused step): the benchmark's yardstick for what the fused step gains.
#[allow(clippy::too_many_arguments)]
pub fn advance_unfused<S: Stepped, W: WindForce, P: PointLoads>(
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
    isa_dispatch!(isa, advance_body_unfused [S: Stepped, W: WindForce, P: PointLoads] (
        ch: &mut S, wind: &mut W, loads: &mut P, fw: &mut [f64], co: &Coef, t0_s: f64,
        steps: usize, measure: bool, sums: &mut PowerSums
    ) -> ())
}
