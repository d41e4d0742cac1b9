//! The damped central-difference step (paper eq. 20, docs/physics.md §2), its stability limit,
//! and [`advance`], the inner loop of a run through the run-time instruction-set dispatch.

use crate::kernel::chain::Chain;
use crate::kernel::coef::{lane_sum, lane_sums, Coef, PowerSums};
use crate::kernel::element::chain_forces;
use crate::kernel::isa::Isa;
use crate::kernel::loads::{PointLoads, WindForce, WindStep};

/// Explicit stability limit Δt_crit = Δx/√(EA/m) (docs/physics.md §2): the highest axial chain mode
/// has ω = 2c_ax/Δx and the central difference needs ω·Δt ≤ 2.
pub fn stability_limit_s(element_length_m: f64, axial_wave_speed_mps: f64) -> f64 {
    element_length_m / axial_wave_speed_mps
}

/// One time step of the chain. Point loads (dampers, the impulse) are added afterwards by the
/// caller as `a·P`, since the update is linear in the force. Nothing allocates.
///
/// `FMA = false` is the square-root-and-divide step (the baseline without FMA) in two passes: bar
/// forces, then the update of every interior particle with its wind force (computed there per
/// particle and never stored; `fw` holds a measuring step's wind power terms). `FMA = true`
/// (AVX2/AVX-512, where `mul_add` is one instruction) is [`fused_step`]: one pass, 1/l by
/// warm-started Newton iterations, every a·b + c fused, no square root and no division.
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
        fused_step::<W, MEASURE>(ch, wind, fw, co, t_s, sums);
        return;
    }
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
    let mut ws = wind.begin(t_s, 1.0, &ch.y[1..ne], &ch.yp[1..ne]);
    let (fxl, fxr, fyl, fyr) = (&ch.fx[..n], &ch.fx[1..ne], &ch.fy[..n], &ch.fy[1..ne]);
    let (x, y) = (&ch.x[1..ne], &ch.y[1..ne]);
    let (xp, yp) = (&mut ch.xp[1..ne], &mut ch.yp[1..ne]);
    let (pd_terms, pw_terms) = (&mut ch.power[..n], &mut fw[..n]);
    let args = ([fxl, fxr, fyl, fyr, x, y], [xp, yp], [pd_terms, pw_terms]);
    update::<_, MEASURE>(W::ACTIVE, &mut ws, args, co);
    drop(ws);
    wind.end();
    if MEASURE {
        let pd = lane_sum(&ch.power[..n], &ch.power[..n], |v2, _| v2);
        let pw = if W::ACTIVE {
            lane_sum(&fw[..n], &fw[..n], |p, _| p)
        } else {
            0.0
        };
        sums.book(pw, pd, co);
    }
    std::mem::swap(&mut ch.x, &mut ch.xp);
    std::mem::swap(&mut ch.y, &mut ch.yp);
}

/// Newton iterations of every bar's 1/l in a step: from a warm start within δ of 1/l one leaves
/// 1.5δ², two ≈ 3.4δ⁴. The last iteration's residual e ≈ −δ of its input is checked for every
/// bar: where |e| exceeds [`NEWTON_TOL`] (a violent start), that bar is iterated on until it does
/// not, so every bar ends at round-off (1.5·NEWTON_TOL² ≈ 6e-18). The check is exact (an integer
/// maximum of |e|'s bit pattern, then each bar's own |e|), so the choice is the same on every
/// instruction set.
pub const NEWTON: usize = 2;
/// See [`NEWTON`].
pub const NEWTON_TOL: f64 = 2e-9;
/// Most extra iterations of one bar in a step (a NaN never passes the check).
const NEWTON_EXTRA: usize = 8;
/// Steps after a fix-up that the fused step takes with [`NEWTON`] + 1 iterations in its pass. A
/// mode set as a displacement at rest rings the bars axially for the whole run, so that two
/// iterations fail the check on most steps (89 % on a 400 m span of 0.25 m bars started on its
/// Strouhal mode at 14 mm), and the scalar fix-up, several times the pass's cost, would run on
/// each; with the third iteration the pass passes the same check, which the fix-up still backs.
pub const NEWTON_HARD_STEPS: u32 = 64;

/// The fused step (AVX2/AVX-512): one pass over the particles ([`fused_pass`]) that takes each
/// particle's right bar by [`NEWTON`] warm-started Newton iterations (one more for
/// [`NEWTON_HARD_STEPS`] steps after a fix-up), carries it as the next
/// particle's left bar and adds the wind force, so no bar force is stored. Step n+1 is written
/// over n−1 and the buffers swapped, as in the baseline step. The pass keeps the largest Newton
/// residual; where it exceeds [`NEWTON_TOL`], the rare [`newton_fix_up`] iterates the bars on to
/// round-off and corrects the particles.
///
/// The bar law N = T0 + (EA/l0)(l − l0) (that of `element::bar_force`) is folded: with
/// u = 1/(√2 l) (`Chain::inv_sqrt2_l`) and h = dx² + dy² = l², u ← u + u(½ − h u²), and
/// a·N/l = u·(2aEA/l0·h·u + √2·a·(T0 − EA)), two products and a fused multiply-add; the bar and
/// wind forces come out times a (eq. 20's coefficient of F), so the update is
/// d_{n+1} = b·d_n + (a·F_bars − c·d_{n−1}), and in y then + a·F_wind, the wind's last
/// multiply-add ([`particle_update`]).
#[inline(always)]
fn fused_step<W: WindForce, const MEASURE: bool>(
    ch: &mut Chain,
    wind: &mut W,
    fw: &mut [f64],
    co: &Coef,
    t_s: f64,
    sums: &mut PowerSums,
) {
    let ne = ch.elements();
    let n = ne - 1;
    let k = ch.k_n_per_m;
    let law = (
        2.0 * co.a * k,
        std::f64::consts::SQRT_2 * co.a * (ch.tension_n - k * ch.l0_m),
    );
    let worst = if ch.newton_hard_steps > 0 {
        fused_passes::<W, MEASURE, { NEWTON + 1 }>(ch, wind, fw, co, t_s, law)
    } else {
        fused_passes::<W, MEASURE, NEWTON>(ch, wind, fw, co, t_s, law)
    };
    wind.end();
    if worst > NEWTON_TOL.to_bits() {
        newton_fix_up::<MEASURE>(ch, co, law);
        ch.newton_hard_steps = NEWTON_HARD_STEPS;
    } else {
        ch.newton_hard_steps = ch.newton_hard_steps.saturating_sub(1);
    }
    if MEASURE {
        // The sums of |v|² and of the wind's power, in fixed lanes, from the velocities.
        // One pass for both where there is wind.
        let (vx, vy) = (&ch.power[..n], &ch.vy[..n]);
        let [pd, pw] = if W::ACTIVE {
            lane_sums(vx, vy, &fw[..n], |vx, vy, f| [vx * vx + vy * vy, f * vy])
        } else {
            [lane_sum(vx, vy, |vx, vy| vx * vx + vy * vy), 0.0]
        };
        sums.book(pw / co.a, pd, co);
    }
    std::mem::swap(&mut ch.x, &mut ch.xp);
    std::mem::swap(&mut ch.y, &mut ch.yp);
}

/// The fused step's pass (one pass, or bar forces then the update) with `ITER` Newton
/// iterations a bar: the largest |e| of the last iteration, as [`fused_pass`] returns it.
#[inline(always)]
fn fused_passes<W: WindForce, const MEASURE: bool, const ITER: usize>(
    ch: &mut Chain,
    wind: &mut W,
    fw: &mut [f64],
    co: &Coef,
    t_s: f64,
    law: (f64, f64),
) -> u64 {
    let ne = ch.elements();
    let n = ne - 1;
    if co.one_pass {
        let mut ws = wind.begin(t_s, co.a, &ch.y[1..ne], &ch.yp[1..ne]);
        let chain = (
            [&ch.x[..], &ch.y[..]],
            [&mut ch.xp[..], &mut ch.yp[..], &mut ch.inv_sqrt2_l[..]],
        );
        // A measuring step's velocities and wind forces, for the sums after (and a fix-up).
        let terms = [&mut ch.power[..n], &mut ch.vy[..n], &mut fw[..n]];
        if ws.lean() {
            fused_pass::<_, MEASURE, true, ITER>(W::ACTIVE, &mut ws, chain, terms, co, law)
        } else {
            fused_pass::<_, MEASURE, false, ITER>(W::ACTIVE, &mut ws, chain, terms, co, law)
        }
    } else {
        // Two passes: every bar's a·N·e into `fx`, `fy`, then the update (as fast as the one
        // pass on AVX2, whose lane shuffles for the carried bar cost more there).
        let xy = [&ch.x[..ne], &ch.x[1..ne + 1], &ch.y[..ne], &ch.y[1..ne + 1]];
        let (fx, fy, u) = (
            &mut ch.fx[..ne],
            &mut ch.fy[..ne],
            &mut ch.inv_sqrt2_l[..ne],
        );
        let worst = newton_bars::<ITER>(xy, fx, fy, u, law);
        let mut ws = wind.begin(t_s, co.a, &ch.y[1..ne], &ch.yp[1..ne]);
        let (fxl, fxr, fyl, fyr) = (&ch.fx[..n], &ch.fx[1..ne], &ch.fy[..n], &ch.fy[1..ne]);
        let (x, y) = (&ch.x[1..ne], &ch.y[1..ne]);
        let (xp, yp) = (&mut ch.xp[1..ne], &mut ch.yp[1..ne]);
        let terms = [&mut ch.power[..n], &mut ch.vy[..n], &mut fw[..n]];
        let args = ([fxl, fxr, fyl, fyr, x, y], [xp, yp], terms);
        if ws.lean() {
            fused_update::<_, MEASURE, true>(W::ACTIVE, &mut ws, args, co);
        } else {
            fused_update::<_, MEASURE, false>(W::ACTIVE, &mut ws, args, co);
        }
        worst
    }
}

/// One bar of the fused step: `ITER` Newton iterations of u = 1/(√2 l) from `u`, the last
/// iteration's residual, and a·N·e.
#[inline(always)]
fn newton_bar<const ITER: usize>(
    dx: f64,
    dy: f64,
    u: f64,
    (k2, t2): (f64, f64),
) -> (f64, f64, f64, f64) {
    let h = dx.mul_add(dx, dy * dy);
    let mut r = u;
    let mut e = 0.0;
    for _ in 0..ITER {
        e = (-h * r).mul_add(r, 0.5);
        r = r.mul_add(e, r);
    }
    let s = r * (k2 * h).mul_add(r, t2);
    (s * dx, s * dy, r, e)
}

/// The one pass of [`fused_step`] on slices: `chain` x, y at step n (all particles), then x, y
/// at step n−1 (interior particles overwritten with step n+1) and every bar's u (overwritten
/// with the new); `terms` a measuring step's x and y velocities and wind force a particle.
/// Returns the largest |e| of the last Newton iteration as its bit pattern (an integer maximum,
/// which vectorises and is exact). `LEAN` as [`WindStep::lean`] said for this step.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn fused_pass<S: WindStep, const MEASURE: bool, const LEAN: bool, const ITER: usize>(
    wind: bool,
    ws: &mut S,
    ([x, y], [xp, yp, u]): ([&[f64]; 2], [&mut [f64]; 3]),
    [vxs, vys, fws]: [&mut [f64]; 3],
    co: &Coef,
    law: (f64, f64),
) -> u64 {
    let ne = u.len();
    let n = ne - 1;
    let (b, c) = (co.b, co.c);
    let half_inv_dt = 0.5 / co.dt_s;
    let (mut lx, mut ly, r0, e0) = newton_bar::<ITER>(x[1] - x[0], y[1] - y[0], u[0], law);
    u[0] = r0;
    // A signed maximum: |e|'s bits are never negative, and AVX2 has no unsigned 64-bit one.
    let mut worst = e0.abs().to_bits() as i64;
    let (xa, xb, ya, yb) = (&x[1..ne], &x[2..=ne], &y[1..ne], &y[2..=ne]);
    let (xp, yp, u) = (&mut xp[1..ne], &mut yp[1..ne], &mut u[1..ne]);
    let (xa, xb, ya, yb) = (&xa[..n], &xb[..n], &ya[..n], &yb[..n]);
    let (xp, yp, u, vxs, vys, fws) = (
        &mut xp[..n],
        &mut yp[..n],
        &mut u[..n],
        &mut vxs[..n],
        &mut vys[..n],
        &mut fws[..n],
    );
    for i in 0..n {
        // Read once: the wind's state stores come between their uses, and the compiler cannot
        // tell that those do not overlap the chain, so each use would be a load again.
        let (xi, yi, xpi, ypi) = (xa[i], ya[i], xp[i], yp[i]);
        let (rx, ry, r, e) = newton_bar::<ITER>(xb[i] - xi, yb[i] - yi, u[i], law);
        u[i] = r;
        worst = worst.max(e.abs().to_bits() as i64);
        let (xn, yn) = particle_update::<S, MEASURE, LEAN>(
            wind,
            ws,
            i,
            (rx - lx, ry - ly),
            (xi, yi, xpi, ypi),
            (b, c, half_inv_dt),
            (&mut *vxs, &mut *vys, &mut *fws),
        );
        xp[i] = xn;
        yp[i] = yn;
        (lx, ly) = (rx, ry);
    }
    worst as u64
}

/// Pass 1 of the two-pass form of [`fused_step`] on slices (so the compiler knows they do not
/// overlap): every bar's a·N·e into `fx`, `fy` and its new u, as [`fused_pass`] makes them;
/// returns the largest |e| of the last Newton iteration as [`fused_pass`] does.
#[inline(always)]
fn newton_bars<const ITER: usize>(
    [xa, xb, ya, yb]: [&[f64]; 4],
    fx: &mut [f64],
    fy: &mut [f64],
    u: &mut [f64],
    law: (f64, f64),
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
    let mut worst = 0i64;
    for j in 0..n {
        let (gx, gy, r, e) = newton_bar::<ITER>(xb[j] - xa[j], yb[j] - ya[j], u[j], law);
        u[j] = r;
        worst = worst.max(e.abs().to_bits() as i64);
        fx[j] = gx;
        fy[j] = gy;
    }
    worst as u64
}

/// Pass 2 of the two-pass form of [`fused_step`] on slices: the update of [`fused_pass`] from
/// the stored bar forces, operation for operation (so the two forms give the same bits).
#[inline(always)]
#[allow(clippy::type_complexity)]
fn fused_update<S: WindStep, const MEASURE: bool, const LEAN: bool>(
    wind: bool,
    ws: &mut S,
    ([fxl, fxr, fyl, fyr, x, y], [xp, yp], [vxs, vys, fws]): (
        [&[f64]; 6],
        [&mut [f64]; 2],
        [&mut [f64]; 3],
    ),
    co: &Coef,
) {
    let n = xp.len();
    let (fxl, fxr, fyl, fyr, x, y, yp) = (
        &fxl[..n],
        &fxr[..n],
        &fyl[..n],
        &fyr[..n],
        &x[..n],
        &y[..n],
        &mut yp[..n],
    );
    let (vxs, vys, fws) = (&mut vxs[..n], &mut vys[..n], &mut fws[..n]);
    let (b, c) = (co.b, co.c);
    let half_inv_dt = 0.5 / co.dt_s;
    for i in 0..n {
        let (xi, yi, xpi, ypi) = (x[i], y[i], xp[i], yp[i]);
        let (xn, yn) = particle_update::<S, MEASURE, LEAN>(
            wind,
            ws,
            i,
            (fxr[i] - fxl[i], fyr[i] - fyl[i]),
            (xi, yi, xpi, ypi),
            (b, c, half_inv_dt),
            (&mut *vxs, &mut *vys, &mut *fws),
        );
        xp[i] = xn;
        yp[i] = yn;
    }
}

/// The update of particle `i` in both forms of [`fused_step`]: its bar force (a·F_bars, x and
/// y), eq. 20 as d_{n+1} = b·d_n + (a·F_bars − c·d_{n−1}), and the wind's force (times a too) added to
/// y last, in its own last multiply-add ([`WindStep::add`]), so that the chain of dependent
/// operations through the wind's state ends there; a measuring step's velocities and wind force
/// (rounded alone) into `terms`. Returns step n+1.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn particle_update<S: WindStep, const MEASURE: bool, const LEAN: bool>(
    wind: bool,
    ws: &mut S,
    i: usize,
    (fx, fb): (f64, f64),
    (xi, yi, xpi, ypi): (f64, f64, f64, f64),
    (b, c, half_inv_dt): (f64, f64, f64),
    (vxs, vys, fws): (&mut [f64], &mut [f64], &mut [f64]),
) -> (f64, f64) {
    let xn = b.mul_add(xi, c.mul_add(-xpi, fx));
    // The bare update first, the wind's force added onto it last: its chain of dependent
    // operations (resonator, force) then ends in one multiply-add, not three.
    let bare = b.mul_add(yi, c.mul_add(-ypi, fb));
    let (yn, fw) = if wind {
        ws.add::<true, LEAN>(i, yi, ypi, bare)
    } else {
        (bare, 0.0)
    };
    if MEASURE {
        vxs[i] = (xn - xpi) * half_inv_dt;
        vys[i] = (yn - ypi) * half_inv_dt;
        if wind {
            fws[i] = fw;
        }
    }
    (xn, yn)
}

/// The rare second half of [`fused_step`], when some bar's last Newton residual exceeded
/// [`NEWTON_TOL`] (a violent start): every bar is iterated on from the pass's u (step n's
/// positions are intact) until its own residual passes, at least once, as the pass with one more
/// iteration would; the change of each bar's force moves its two particles' step n+1 (the update
/// is linear in the force, which is times a already) and a measuring step's velocities.
#[cold]
#[inline(always)]
fn newton_fix_up<const MEASURE: bool>(ch: &mut Chain, co: &Coef, law: (f64, f64)) {
    let ne = ch.elements();
    let tol = NEWTON_TOL.to_bits();
    let half_inv_dt = 0.5 / co.dt_s;
    for j in 0..ne {
        let (dx, dy) = (ch.x[j + 1] - ch.x[j], ch.y[j + 1] - ch.y[j]);
        let mut r = ch.inv_sqrt2_l[j];
        let (gx, gy, _, _) = newton_bar::<0>(dx, dy, r, law);
        for _ in 0..NEWTON_EXTRA {
            let (_, _, r1, e1) = newton_bar::<1>(dx, dy, r, law);
            r = r1;
            if e1.abs().to_bits() <= tol {
                break;
            }
        }
        ch.inv_sqrt2_l[j] = r;
        let (hx, hy, _, _) = newton_bar::<0>(dx, dy, r, law);
        let (ddx, ddy) = (hx - gx, hy - gy);
        // Bar j pulls particle j by +F and particle j + 1 by −F; the ends are pinned. Step n+1
        // is in xp, yp now.
        for (p, sign) in [(j, 1.0), (j + 1, -1.0)] {
            if p >= 1 && p < ne {
                ch.xp[p] += sign * ddx;
                ch.yp[p] += sign * ddy;
                if MEASURE {
                    ch.power[p - 1] += sign * ddx * half_inv_dt;
                    ch.vy[p - 1] += sign * ddy * half_inv_dt;
                }
            }
        }
    }
}

/// Pass 2 of the baseline step on slices (the left and right bar forces, x and y of every
/// interior particle; x_{n−1}, y_{n−1}, overwritten with step n+1), the wind force of each
/// particle from `ws`; on a measuring step each particle's |v|² and wind power go into `pd`, `pw`
/// (summed after in fixed lanes, so that the loop vectorises). The baseline's force is
/// [`WindStep::at`], which needs no lean form.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn update<S: WindStep, const MEASURE: bool>(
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
        let f = if wind {
            ws.at::<false>(i, yi, ypi)
        } else {
            0.0
        };
        let fy = fb + f;
        let (xn, yn, fw) = (a * fx + b * xi - c * xpi, a * fy + b * yi - c * ypi, f);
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
fn advance_body<S: Stepped, W: WindForce, P: PointLoads, const FMA: bool, const WIDE: bool>(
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
    // AVX-512 runs the fused 2-D step as one pass (a constant here, so the branch folds away).
    let co = &Coef {
        one_pass: WIDE,
        ..*co
    };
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
    isa_dispatch_fma_wide!(isa, advance_body [S: Stepped, W: WindForce, P: PointLoads] (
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
    advance_body::<S, W, P, false, false>(ch, wind, loads, fw, co, t0_s, steps, measure, sums)
}

/// As [`advance`] with the square-root-and-divide step on every instruction set (the kernel
/// before the fused step): the benchmark's yardstick for what the fused step gains, and the
/// Strouhal start's frequency measurement (`run/start.rs`), whose ringing start the fused step's
/// Newton iterations do not follow.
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
