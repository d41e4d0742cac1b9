//! The static equilibrium of the 3-D chain under its weight and the lateral drag, by dynamic
//! relaxation (the FPM's own static solver: the same bar law and central difference, with
//! mass-proportional μ damping), and the unstretched length that gives the target horizontal
//! tension H (the everyday-stress convention: `span.tension_*` is H of the static state).
//!
//! Model conventions (docs/physics.md §2, §3.3, §8): the conductor's mass per length m is per unit
//! length as strung, so a particle carries M = m·S/n with S the static arc length and n the
//! number of bars; gravity −M g along y and drag F_z·S/n along z act on every interior particle.
//! A bar is linear-elastic about its unstretched length L_u: N = (EA/L_u)(l − L_u), slack below.

use crate::kernel::chain3::{step3, Chain3};
use crate::kernel::coef::{Coef, PowerSums};
use crate::kernel::loads::NoWind;

/// What the static solve did and found.
#[derive(Clone, Debug)]
pub struct Relaxed {
    /// Relaxation steps, all solves together.
    pub steps: u64,
    /// Final residual: largest net force on a particle / largest static load on a particle.
    pub residual: f64,
    /// Solves of the equilibrium (one per unstretched length tried).
    pub solves: u32,
    /// Horizontal tension H reached (mean x component of the bar forces), N.
    pub horizontal_tension_n: f64,
    /// Largest support reaction (bar force plus the half-element load lumped at the clamp), N.
    pub support_tension_n: f64,
    /// Unstretched length of one bar L_u, m.
    pub unstretched_bar_m: f64,
    /// Static arc length S, m.
    pub arc_length_m: f64,
}

/// Inputs of the static solve.
#[derive(Clone, Copy, Debug)]
pub struct StaticLoad {
    /// Weight per unit length m·g along −y, N/m (0 without gravity).
    pub weight_n_per_m: f64,
    /// Drag per unit length along z in the static state, N/m (0 if the drag starts as a step).
    pub drag_n_per_m: f64,
    /// Conductor mass per unit length, kg/m.
    pub mass_kg_per_m: f64,
    /// Axial stiffness EA, N.
    pub ea_n: f64,
    /// Target horizontal tension H, N.
    pub horizontal_tension_n: f64,
    /// Residual tolerance (residual force / static load per particle); also the relative
    /// tolerance on H.
    pub tolerance: f64,
    /// Step budget, all solves together.
    pub max_steps: u64,
}

/// 2 sinh((A+B)/2) sinh((A−B)/2) = cosh A − cosh B without cancellation.
fn cosh_diff(a: f64, b: f64) -> f64 {
    2.0 * (0.5 * (a + b)).sinh() * (0.5 * (a - b)).sinh()
}

/// Sets the bar law for unstretched bar length `lu`, then mass and loads from the current arc
/// length.
fn set_law(b: &mut Chain3, p: &StaticLoad, lu: f64) {
    let ne = b.c.elements();
    b.t_r_n = 0.0;
    b.l_r_m = lu;
    b.k_n_per_m = p.ea_n / lu;
    let s = arc_length(b);
    let trib = s / ne as f64;
    b.c.mass_kg = p.mass_kg_per_m * trib;
    b.load_y_n = -p.weight_n_per_m * trib;
    b.load_z_n = p.drag_n_per_m * trib;
}

fn arc_length(b: &Chain3) -> f64 {
    let (x, y, z) = (&b.c.x, &b.c.y, &b.z);
    (0..b.c.elements())
        .map(|j| {
            let dx = x[j + 1] - x[j] + b.dxs[j];
            let dy = y[j + 1] - y[j] + b.dys[j];
            let dz = z[j + 1] - z[j] + b.dzs[j];
            (dx * dx + dy * dy + dz * dz).sqrt()
        })
        .sum()
}

fn mean_horizontal_tension(b: &Chain3) -> f64 {
    let ne = b.c.elements();
    (0..ne).map(|j| b.bar(j).1[0]).sum::<f64>() / ne as f64
}

/// Unstretched bar length of the continuous inextensible catenary for H under load q, with the
/// mean stretch H/EA: the first guess.
fn guess_lu(h: f64, q: f64, span_m: f64, ea_n: f64, ne: usize) -> f64 {
    let a = h / q;
    let s = 2.0 * a * (span_m / (2.0 * a)).sinh();
    s / ne as f64 / (1.0 + h / ea_n)
}

/// Finds the static equilibrium of `b` (straight, pinned at x = 0 and L, y = z = 0 at the ends)
/// under `p`, with H = `p.horizontal_tension_n`. On success the static state is moved into
/// `b.ys, b.zs` (and the bar offsets), the displacements y, z are zero, x is the static x, and
/// `b.c.mass_kg`, the bar law and the loads are set. Errors say how far it got.
pub fn relax(b: &mut Chain3, p: &StaticLoad) -> Result<Relaxed, String> {
    let ne = b.c.elements();
    let span = b.c.l0_m * ne as f64;
    let (qy, qz) = (-p.weight_n_per_m, p.drag_n_per_m);
    let q = (qy * qy + qz * qz).sqrt();
    if q <= 0.0 {
        return Err("no static load to relax under".into());
    }
    let h_t = p.horizontal_tension_n;
    // First shape: the inextensible catenary for H in the plane of the load, particles at
    // equal arc length.
    let a = h_t / q;
    let s0 = 2.0 * a * (span / (2.0 * a)).sinh();
    for i in 0..=ne {
        let s = i as f64 * s0 / ne as f64;
        let x = if i == 0 {
            0.0
        } else if i == ne {
            span
        } else {
            0.5 * span + a * ((s - 0.5 * s0) / a).asinh()
        };
        let d = if i == 0 || i == ne {
            0.0
        } else {
            a * cosh_diff(span / (2.0 * a), (x - 0.5 * span) / a)
        };
        // The guess goes into the static arrays; x, y, z are displacements from it.
        b.c.x[i] = x;
        b.ys[i] = d * qy / q;
        b.zs[i] = d * qz / q;
    }
    for j in 0..ne {
        b.dxs[j] = b.c.x[j + 1] - b.c.x[j];
        b.dys[j] = b.ys[j + 1] - b.ys[j];
        b.dzs[j] = b.zs[j + 1] - b.zs[j];
    }
    b.c.x.fill(0.0);
    b.c.y.fill(0.0);
    b.z.fill(0.0);
    let omega1 = std::f64::consts::PI / span * (h_t / p.mass_kg_per_m).sqrt();
    // Critical damping of the lowest mode (the swing, a taut string under H): every mode then
    // decays at least as fast as e^{−ω1 t}.
    let mu = 2.0 * omega1;

    let mut lu = guess_lu(h_t, q, span, p.ea_n, ne);
    let mut steps: u64 = 0;
    let mut solves = 0u32;
    let mut hist: Vec<(f64, f64)> = Vec::new();
    let mut residual;
    loop {
        set_law(b, p, lu);
        solves += 1;
        // Inner solve: damped steps until the residual is below tolerance.
        let load_p = q * b.c.mass_kg / p.mass_kg_per_m;
        let dt = 0.9 * b.step_limit_s();
        let co = Coef::new(dt, mu, b.c.mass_kg);
        b.c.xp.copy_from_slice(&b.c.x);
        b.c.yp.copy_from_slice(&b.c.y);
        b.zp.copy_from_slice(&b.z);
        let mut sums = PowerSums::default();
        let check_every = 64u64;
        let mut k = 0u64;
        loop {
            residual = b.residual_n() / load_p;
            if !residual.is_finite() {
                return Err(format!(
                    "dynamic relaxation blew up after {steps} steps (residual not finite)"
                ));
            }
            if residual <= p.tolerance {
                break;
            }
            if steps >= p.max_steps {
                return Err(format!(
                    "dynamic relaxation did not converge after {steps} steps ({solves} solves), residual {residual:.3e} (tolerance {:.1e}, relaxation.max_steps = {})",
                    p.tolerance, p.max_steps
                ));
            }
            let n = check_every.min(p.max_steps - steps);
            for _ in 0..n {
                step3::<NoWind, false, false>(b, &mut NoWind, &co, 0.0, &mut sums);
            }
            steps += n;
            k += 1;
            // Mass and loads follow the arc length now and then (a few % change at most).
            if k.is_multiple_of(64) {
                let s = arc_length(b) / ne as f64;
                if (s * p.mass_kg_per_m / b.c.mass_kg - 1.0).abs() > 1e-4 {
                    break;
                }
            }
        }
        let s = arc_length(b) / ne as f64;
        if (s * p.mass_kg_per_m / b.c.mass_kg - 1.0).abs() > 1e-8 {
            // The arc length moved: reset mass and loads and keep relaxing at this L_u.
            solves -= 1;
            continue;
        }
        let h = mean_horizontal_tension(b);
        if ((h - h_t) / h_t).abs() <= p.tolerance {
            break;
        }
        hist.push((lu, h));
        if solves > 60 {
            return Err(format!(
                "the unstretched length giving H = {h_t} N was not found in {solves} solves (H = {h} N)"
            ));
        }
        // Next L_u: the first correction uses the catenary's slope dL_u/dH, later ones the
        // secant through the last two solves. H falls as L_u grows.
        let next = if hist.len() < 2 {
            let dh = 1e-6 * h_t;
            let slope = (guess_lu(h_t + dh, q, span, p.ea_n, ne)
                - guess_lu(h_t - dh, q, span, p.ea_n, ne))
                / (2.0 * dh);
            lu + slope * (h_t - h)
        } else {
            let (l1, h1) = hist[hist.len() - 2];
            let (l2, h2) = hist[hist.len() - 1];
            if h2 == h1 {
                lu
            } else {
                l2 + (h_t - h2) * (l2 - l1) / (h2 - h1)
            }
        };
        lu = if next > 0.0 { next } else { 0.5 * lu };
    }

    // Support reactions: the end bar's force plus the half-element load at the clamp.
    let (_, f0) = b.bar(0);
    let (_, fl) = b.bar(ne - 1);
    let (hy, hz) = (0.5 * b.load_y_n, 0.5 * b.load_z_n);
    let left = (f0[0] * f0[0] + (f0[1] + hy).powi(2) + (f0[2] + hz).powi(2)).sqrt();
    let right = (fl[0] * fl[0] + (fl[1] - hy).powi(2) + (fl[2] - hz).powi(2)).sqrt();
    let out = Relaxed {
        steps,
        residual,
        solves,
        horizontal_tension_n: mean_horizontal_tension(b),
        support_tension_n: left.max(right),
        unstretched_bar_m: lu,
        arc_length_m: arc_length(b),
    };
    // Fold the displacements into the static state: x, y, z become displacements from it.
    for j in 0..ne {
        b.dxs[j] += b.c.x[j + 1] - b.c.x[j];
        b.dys[j] += b.c.y[j + 1] - b.c.y[j];
        b.dzs[j] += b.z[j + 1] - b.z[j];
    }
    for i in 0..=ne {
        b.ys[i] += b.c.y[i];
        b.zs[i] += b.z[i];
    }
    b.c.x.fill(0.0);
    b.c.y.fill(0.0);
    b.c.yp.fill(0.0);
    b.z.fill(0.0);
    b.zp.fill(0.0);
    b.c.xp.copy_from_slice(&b.c.x);
    Ok(out)
}
