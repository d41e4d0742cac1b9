//! The string tier (`model.axial = "quasi-static"`, docs/physics.md §2.5): the transverse degrees
//! of freedom only, with one tension along the span updated every step from the current stretched
//! length (Kirchhoff–Carrier),
//!
//! `H(t) = H0 + (EA_eff/L)·(ℓ − L)`,  `F_i = H(t)·(y_{i+1} − 2y_i + y_{i−1})/Δx`,
//!
//! where ℓ is the arc length of the chain on its fixed stations and EA_eff is EA on a taut span
//! (EA/(1 + λ²/12) with Irvine's λ² where the span sags). The axial motion is taken as
//! quasi-static: it follows the stretch at once, so the axial waves, which bound the step of the
//! full particle chain, are gone, and the step is bounded by the transverse wave,
//! Δt ≤ Δx/√(H/m) ([`string_step_limit_s`]).
//!
//! The state is a plane [`Chain`] whose x stays on the stations (x = xp), so the dampers, the wind
//! models, the probes and the envelopes use it exactly as on the particle chain.

use crate::kernel::body::Body;
use crate::kernel::chain::Chain;
use crate::kernel::coef::{lane_sum, lane_sums, Coef, PowerSums};
use crate::kernel::loads::{WindForce, WindStep};
use crate::kernel::step::Stepped;

/// The string-tier body.
#[derive(Clone, Debug)]
pub struct StringChain {
    /// Positions (x on the stations, never moved), y at steps n and n−1, mass, spacing.
    pub c: Chain,
    /// Static horizontal tension H0, N.
    pub h0_n: f64,
    /// EA_eff / L, N/m.
    pub k_span_n_per_m: f64,
    /// The tension of the last step, H(t), N.
    pub tension_n: f64,
}

impl StringChain {
    /// The string tier on the stations of `c` (its y, yp are the start), static tension
    /// `c.tension_n`, effective axial stiffness `ea_eff_n`.
    pub fn new(c: Chain, ea_eff_n: f64) -> StringChain {
        let span = c.l0_m * c.elements() as f64;
        let mut s = StringChain {
            h0_n: c.tension_n,
            k_span_n_per_m: ea_eff_n / span,
            tension_n: c.tension_n,
            c,
        };
        s.tension_n = s.tension_at_n();
        s
    }

    /// Stretch ℓ − L of the chain at step n, m: Σ (√(Δx² + Δy²) − Δx) (see [`stretch`]).
    pub fn stretch_m(&self) -> f64 {
        stretch(&self.c.y, self.c.l0_m)
    }

    /// H(t) = H0 + (EA_eff/L)(ℓ − L) at step n, N.
    pub fn tension_at_n(&self) -> f64 {
        self.h0_n + self.k_span_n_per_m * self.stretch_m()
    }

    /// Energy: kinetic (velocity (y_n − y_{n−1})/Δt), plus the string's potential
    /// H0 (ℓ − L) + ½ (EA_eff/L)(ℓ − L)², the mean of the two levels, J.
    pub fn energy_j(&self, dt_s: f64) -> f64 {
        let ne = self.c.elements();
        let mut e = 0.0;
        for i in 1..ne {
            let v = (self.c.y[i] - self.c.yp[i]) / dt_s;
            e += 0.5 * self.c.mass_kg * v * v;
        }
        let pot = |s: f64| self.h0_n * s + 0.5 * self.k_span_n_per_m * s * s;
        e + 0.5 * (pot(stretch(&self.c.y, self.c.l0_m)) + pot(stretch(&self.c.yp, self.c.l0_m)))
    }
}

/// Σ_j (√(Δx² + Δy_j²) − Δx) over the bars of `y`, in fixed lanes ([`lane_sum`]), by the series
/// Δx (s²/2 − s⁴/8 + s⁶/16) in the slope s = Δy/Δx: its first neglected term, 5s⁸/128, is below
/// 4e-10 of the sum for slopes up to 0.1 (aeolian slopes are below 0.01), and it needs no square
/// root or division.
fn stretch(y: &[f64], dx: f64) -> f64 {
    let ne = y.len() - 1;
    let inv_dx2 = 1.0 / (dx * dx);
    lane_sum(&y[..ne], &y[1..ne + 1], |a, b| stretch_term(b - a, inv_dx2)) * dx
}

/// One bar's term of [`stretch`] over Δx, from its Δy and 1/Δx².
#[inline(always)]
pub(crate) fn stretch_term(d: f64, inv_dx2: f64) -> f64 {
    let s2 = d * d * inv_dx2;
    s2 * (0.5 - s2 * (0.125 - s2 * 0.0625))
}

/// [`stretch`], leaving every bar's Δy_j = y_{j+1} − y_j in `dy`: the step's pass 1, whose lane
/// sum then reads one array (reading y twice, offset by one, vectorises badly) and whose Δy the
/// update reuses; the same operations, so the same bits, as from y.
#[inline(always)]
fn stretch_into(y: &[f64], dy: &mut [f64], dx: f64) -> f64 {
    let ne = y.len() - 1;
    let (a, b, dy) = (&y[..ne], &y[1..ne + 1], &mut dy[..ne]);
    for j in 0..ne {
        dy[j] = b[j] - a[j];
    }
    let inv_dx2 = 1.0 / (dx * dx);
    lane_sum(dy, dy, |d, _| stretch_term(d, inv_dx2)) * dx
}

/// Pass 2 on slices (the Δy of the bars left and right of every interior particle, its y), the
/// wind force of each particle from `ws`: y_{n+1} over y_{n−1} (`yp`), and on a measuring step
/// the central velocity into `v` and the wind force into `fw`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn update<S: WindStep, const FMA: bool>(
    g: f64,
    [dl, dr, y]: [&[f64]; 3],
    yp: &mut [f64],
    [v, fw]: [&mut [f64]; 2],
    ws: &mut S,
    co: &Coef,
    wind: bool,
    measure: bool,
) {
    let n = yp.len();
    let (dl, dr, y, fw, v) = (&dl[..n], &dr[..n], &y[..n], &mut fw[..n], &mut v[..n]);
    let (a, b, c) = (co.a, co.b, co.c);
    let half_inv_dt = 0.5 / co.dt_s;
    for i in 0..n {
        let mut f = g * (dr[i] - dl[i]);
        if wind {
            let w = ws.at::<FMA>(i, y[i], yp[i]);
            if measure {
                fw[i] = w;
            }
            f += w;
        }
        let yn = a * f + b * y[i] - c * yp[i];
        if measure {
            v[i] = (yn - yp[i]) * half_inv_dt;
        }
        yp[i] = yn;
    }
}

/// Stability limit of the string tier's central difference, s: the highest chain mode of a string
/// under H has ω < 2√(H/m)/Δx, and the scheme needs ω·Δt ≤ 2, so Δt ≤ Δx/√(H/m).
pub fn string_step_limit_s(element_length_m: f64, transverse_wave_speed_mps: f64) -> f64 {
    element_length_m / transverse_wave_speed_mps
}

/// One step of the string tier: the bars' Δy and the tension from the stretch at step n (pass 1),
/// then the update of every interior particle with its wind force (pass 2; the wind's own
/// multiply-adds fused where `FMA`). Point loads come after, from the caller.
#[inline(always)]
pub fn string_step<W: WindForce, const MEASURE: bool, const FMA: bool>(
    s: &mut StringChain,
    wind: &mut W,
    fw: &mut [f64],
    co: &Coef,
    t_s: f64,
    sums: &mut PowerSums,
) {
    let ch = &mut s.c;
    let ne = ch.elements();
    let n = ne - 1;
    // The bar scratch `fx` (unused by this tier) holds the bars' Δy.
    let tension = s.h0_n + s.k_span_n_per_m * stretch_into(&ch.y, &mut ch.fx, ch.l0_m);
    s.tension_n = tension;
    let mut ws = wind.begin(t_s, 1.0, &ch.y[1..ne], &ch.yp[1..ne]);
    let g = tension / ch.l0_m;
    let (dl, dr) = (&ch.fx[..n], &ch.fx[1..ne]);
    // On a measuring step the central velocity of every particle goes into the bar scratch
    // `fy` (unused by this tier), and the power sums are lane sums over it.
    update::<_, FMA>(
        g,
        [dl, dr, &ch.y[1..ne]],
        &mut ch.yp[1..ne],
        [&mut ch.fy[..n], &mut fw[..n]],
        &mut ws,
        co,
        W::ACTIVE,
        MEASURE,
    );
    drop(ws);
    wind.end();
    if MEASURE {
        measured_sums(W::ACTIVE, &fw[..n], &ch.fy[..n], co, sums);
    }
    std::mem::swap(&mut ch.y, &mut ch.yp);
}

/// A measuring step's power sums from every particle's wind force `fw` (if `wind`) and central
/// velocity `v`, in fixed lanes: the string and axial-grid tiers' books.
#[inline(always)]
pub(crate) fn measured_sums(wind: bool, fw: &[f64], v: &[f64], co: &Coef, sums: &mut PowerSums) {
    debug_assert_eq!(fw.len(), v.len(), "one wind force a velocity");
    // One pass for both where there is wind.
    let [pw, pd] = if wind {
        lane_sums(fw, v, v, |f, v, _| [f * v, v * v])
    } else {
        [0.0, lane_sum(v, v, |v, _| v * v)]
    };
    sums.book(pw, pd, co);
}

impl Stepped for StringChain {
    #[inline(always)]
    fn step<W: WindForce, const MEASURE: bool, const FMA: bool>(
        &mut self,
        wind: &mut W,
        fw: &mut [f64],
        co: &Coef,
        t_s: f64,
        sums: &mut PowerSums,
    ) {
        // The chain's own arithmetic is the same on every instruction set; the wind's
        // multiply-adds are fused where `FMA`.
        string_step::<W, MEASURE, FMA>(self, wind, fw, co, t_s, sums)
    }
    #[inline(always)]
    fn plane(&mut self) -> &mut Chain {
        &mut self.c
    }
}

impl Body for StringChain {
    const LATERAL: bool = false;
    fn chain(&self) -> &Chain {
        &self.c
    }
    fn chain_mut(&mut self) -> &mut Chain {
        &mut self.c
    }
    fn lateral(&self) -> &[f64] {
        &[]
    }
    fn z_at(&self, _s_m: f64) -> f64 {
        0.0
    }
}

/// Irvine's λ² of a span of length `span_m` under horizontal tension `h_n`, weight per length
/// `w_n_per_m` and axial stiffness `ea_n`: (wL/H)² · L/(H L_e/EA) with L_e ≈ L (1 + 8 (d/L)²),
/// d = wL²/(8H) the parabolic sag.
pub fn irvine_lambda2(span_m: f64, h_n: f64, w_n_per_m: f64, ea_n: f64) -> f64 {
    let d = w_n_per_m * span_m * span_m / (8.0 * h_n);
    let le = span_m * (1.0 + 8.0 * (d / span_m).powi(2));
    (w_n_per_m * span_m / h_n).powi(2) * span_m * ea_n / (h_n * le)
}
