//! The damped central-difference step (paper eq. 20, docs/physics.md §2), its stability limit,
//! and [`advance`], the inner loop of a run through the run-time instruction-set dispatch.

use crate::kernel::chain::Chain;
use crate::kernel::coef::{lane_sum, Coef, PowerSums};
use crate::kernel::element::chain_forces;
use crate::kernel::isa::Isa;
use crate::kernel::loads::{PointLoads, WindForce, WindStep};

/// Explicit stability limit Δt_crit = Δx/√(EA/m) (docs/physics.md §2): the highest axial chain mode
/// has ω = 2c_ax/Δx and the central difference needs ω·Δt ≤ 2.
pub fn stability_limit_s(element_length_m: f64, axial_wave_speed_mps: f64) -> f64 {
    element_length_m / axial_wave_speed_mps
}

/// One time step of the chain: bar forces (pass 1), then the update of every interior particle
/// with its wind force (pass 2, the force computed there per particle and never stored; `fw`
/// holds a measuring step's wind power terms). Point loads (dampers, the impulse) are added
/// afterwards by the caller as `a·P`, since the update is linear in the force. Nothing allocates.
///
/// `FMA = false` is the square-root-and-divide step (the baseline without FMA). `FMA = true`
/// (AVX2/AVX-512, where `mul_add` is one instruction) takes 1/l by warm-started Newton
/// iterations ([`newton_forces`]) and fuses every a·b + c: no square root and no division in the
/// loop; its bar forces come out multiplied by a (eq. 20's coefficient of F), which the constants
/// of the bar law absorb.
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
        newton_forces(ch, co);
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
    // With FMA the bar forces are a·N·e and the wind's are scaled alike.
    let scale = if FMA { co.a } else { 1.0 };
    let mut ws = wind.begin(t_s, scale, &ch.y[1..ne], &ch.yp[1..ne]);
    let (fxl, fxr, fyl, fyr) = (&ch.fx[..n], &ch.fx[1..ne], &ch.fy[..n], &ch.fy[1..ne]);
    let (x, y) = (&ch.x[1..ne], &ch.y[1..ne]);
    let (xp, yp) = (&mut ch.xp[1..ne], &mut ch.yp[1..ne]);
    let (pd_terms, pw_terms) = (&mut ch.power[..n], &mut fw[..n]);
    let args = ([fxl, fxr, fyl, fyr, x, y], [xp, yp], [pd_terms, pw_terms]);
    if ws.lean() {
        update::<_, MEASURE, FMA, true>(W::ACTIVE, &mut ws, args, co);
    } else {
        update::<_, MEASURE, FMA, false>(W::ACTIVE, &mut ws, args, co);
    }
    drop(ws);
    wind.end();
    if MEASURE {
        let pd = lane_sum(&ch.power[..n], &ch.power[..n], |v2, _| v2);
        let pw = if W::ACTIVE {
            lane_sum(&fw[..n], &fw[..n], |p, _| p) / scale
        } else {
            0.0
        };
        sums.wind_w += pw;
        sums.self_damping_w += pd * co.mu_per_s * co.mass_kg;
        sums.samples += 1;
    }
    std::mem::swap(&mut ch.x, &mut ch.xp);
    std::mem::swap(&mut ch.y, &mut ch.yp);
}

/// Newton iterations of every bar's 1/l in a step: from a warm start within δ of 1/l one leaves
/// 1.5δ², two ≈ 3.4δ⁴. The last iteration's residual e ≈ −δ of its input is checked for every
/// bar: where the largest |e| exceeds [`NEWTON_TOL`] (a violent start), the pass is run again with
/// one more iteration until it does not, so every step ends at round-off (1.5·NEWTON_TOL² ≈ 6e-18).
/// The check is an exact maximum, so the choice is the same on every instruction set.
pub const NEWTON: usize = 2;
/// See [`NEWTON`].
pub const NEWTON_TOL: f64 = 2e-9;
/// Most extra passes of one iteration in a step (a NaN never passes the check).
const NEWTON_EXTRA: usize = 8;

/// Pass 1 of the fused step: a·N·e of every bar, with N = T0 + (EA/l0)(l − l0) (the law of
/// `element::bar_force`) and 1/l by [`NEWTON`] warm-started Newton iterations, checked.
///
/// With u = 1/(√2 l) (`ch.inv_sqrt2_l`) and h = dx² + dy² = l²: u ← u + u(½ − h u²), and
/// a·N/l = u·(2aEA/l0·h·u + √2·a·(T0 − EA)), two products and a fused multiply-add.
#[inline(always)]
pub fn newton_forces(ch: &mut Chain, co: &Coef) {
    let n = ch.fx.len();
    let k = ch.k_n_per_m;
    let law = (
        2.0 * co.a * k,
        std::f64::consts::SQRT_2 * co.a * (ch.tension_n - k * ch.l0_m),
    );
    let xy = [&ch.x[..n], &ch.x[1..n + 1], &ch.y[..n], &ch.y[1..n + 1]];
    let (fx, fy, u) = (&mut ch.fx[..n], &mut ch.fy[..n], &mut ch.inv_sqrt2_l[..n]);
    let tol = NEWTON_TOL.to_bits();
    if newton_bars::<NEWTON>(xy, fx, fy, u, law) > tol {
        for _ in 0..NEWTON_EXTRA {
            if newton_bars::<1>(xy, fx, fy, u, law) <= tol {
                break;
            }
        }
    }
}

/// The loop of [`newton_forces`] on slices (so the compiler knows they do not overlap): returns
/// the largest |e| of the last iteration as its bit pattern (an integer maximum, which
/// vectorises and is exact).
#[inline(always)]
fn newton_bars<const ITER: usize>(
    [xa, xb, ya, yb]: [&[f64]; 4],
    fx: &mut [f64],
    fy: &mut [f64],
    u: &mut [f64],
    (k2, t2): (f64, f64),
) -> u64 {
    let n = fx.len();
    let (xa, xb, ya, yb, fy, u) = (
        &xa[..n],
        &xb[..n],
        &ya[..n],
        &yb[..n],
        &mut fy[..n],
        &mut u[..n],
    );
    let mut worst = 0u64;
    for j in 0..n {
        let dx = xb[j] - xa[j];
        let dy = yb[j] - ya[j];
        let h = dx.mul_add(dx, dy * dy);
        let mut r = u[j];
        let mut e = 0.0;
        for _ in 0..ITER {
            e = (-h * r).mul_add(r, 0.5);
            r = r.mul_add(e, r);
        }
        u[j] = r;
        worst = worst.max(e.abs().to_bits());
        let s = r * (k2 * h).mul_add(r, t2);
        fx[j] = s * dx;
        fy[j] = s * dy;
    }
    worst
}

/// Pass 2 on slices (the left and right bar forces, x and y of every interior particle; x_{n−1},
/// y_{n−1}, overwritten with step n+1), the wind force of each particle from `ws`; on a measuring
/// step each particle's |v|² and wind power go into `pd`, `pw` (summed after in fixed lanes, so
/// that the loop vectorises and the sums are the same on every instruction set). With `FMA` the
/// bar and wind forces are times a, the wind's added by [`WindStep::add`] (its power from the
/// sum less the bar force); `LEAN` as [`WindStep::lean`] said for this step.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn update<S: WindStep, const MEASURE: bool, const FMA: bool, const LEAN: bool>(
    wind: bool,
    ws: &mut S,
    ([fxl, fxr, fyl, fyr, x, y], [xp, yp], [pd, pw]): (
        [&[f64]; 6],
        [&mut [f64]; 2],
        [&mut [f64]; 2],
    ),
    co: &Coef,
) {
    let n = xp.len();
    let (fxl, fxr, fyl, fyr, x, y, yp, pd, pw) = (
        &fxl[..n],
        &fxr[..n],
        &fyl[..n],
        &fyr[..n],
        &x[..n],
        &y[..n],
        &mut yp[..n],
        &mut pd[..n],
        &mut pw[..n],
    );
    let (a, b, c) = (co.a, co.b, co.c);
    let half_inv_dt = 0.5 / co.dt_s;
    for i in 0..n {
        let fx = fxr[i] - fxl[i];
        let fb = fyr[i] - fyl[i];
        // Read once: the wind's state stores come between their uses, and the compiler cannot
        // tell that those do not overlap the chain, so each use would be a load again.
        let (xi, yi, xpi, ypi) = (x[i], y[i], xp[i], yp[i]);
        let (xn, yn, fw) = if FMA {
            // fx, fb are a·F already, and so is the wind's: d_{n+1} = a·F − c·d_{n−1} + b·d_n.
            let fy = if wind {
                ws.add::<FMA, LEAN>(i, yi, ypi, fb)
            } else {
                fb
            };
            (
                b.mul_add(xi, c.mul_add(-xpi, fx)),
                b.mul_add(yi, c.mul_add(-ypi, fy)),
                fy - fb,
            )
        } else {
            let f = if wind { ws.at::<FMA>(i, yi, ypi) } else { 0.0 };
            let fy = fb + f;
            (a * fx + b * xi - c * xpi, a * fy + b * yi - c * ypi, f)
        };
        if MEASURE {
            let vx = (xn - xpi) * half_inv_dt;
            let vy = (yn - ypi) * half_inv_dt;
            if wind {
                pw[i] = fw * vy;
            }
            pd[i] = vx * vx + vy * vy;
        }
        xp[i] = xn;
        yp[i] = yn;
    }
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
