//! The axial-grid tier (`model.axial = "axial-grid"`, docs/physics.md §2.6): the string tier's
//! transverse degrees of freedom on the fine stations (x fixed), plus axial displacements u_J on a
//! coarse grid of M cells, so that the span's long axial waves (its low axial modes c_ax·j/2L)
//! are kept while the short ones, which bound the particle chain's step, are not.
//!
//! Cell J holds the fine bars `bounds[J]..bounds[J+1]` (length Δa_J); u_0 = u_M = 0. With the
//! bar stretch s_i = √(Δx² + Δy_i²) − Δx (the string tier's series, [`stretch_term`]):
//!
//! `e_J = (u_{J+1} − u_J + Σ_{i∈J} s_i)/Δa_J`,  `T_J = H0 + EA_eff·e_J`,
//!
//! the transverse force on particle i is `T_{J(i)}·Δy_i/Δx − T_{J(i−1)}·Δy_{i−1}/Δx`, and an
//! interior axial node J (mass m·(Δa_{J−1} + Δa_J)/2) feels `T_J − T_{J−1}`. Every transverse
//! step of Δt advances the axial grid by the same damped central difference in `sub_steps`
//! sub-steps (within half its own limit Δa/c_ax) with the cells' stretch sums of the step's y
//! held; the transverse update then takes T_J from the mean of u over the levels those sub-steps
//! took their forces at. That pairing is the one a discrete action gives (the coupling term
//! Σ_J EA·Δu_J·S_J/Δa integrated over the step: held S for u, mean Δu for y), and it conserves the
//! energy to O(Δt²); taking u at one instant instead drifts and goes unstable. The grid's highest
//! axial mode 2c_ax/Δa must still be resolved by Δt (ω·Δt ≤ 2: `config::axial::axial_cells_limit`).
//! With M = 1 there is no axial node and the tier is the string tier (one tension
//! H0 + (EA_eff/L)(ℓ − L)).
//!
//! Nothing allocates in the step; every sum is in a fixed order (the stretch sums in the fixed
//! lanes of [`lane_sum`]) and no multiply-add is fused in the chain's arithmetic, so the results
//! are the same bits on every instruction set (the wind's own multiply-adds are fused where
//! `FMA`, as on the string tier).

use crate::kernel::body::Body;
use crate::kernel::chain::Chain;
use crate::kernel::coef::{lane_sum, Coef, PowerSums};
use crate::kernel::loads::WindForce;
use crate::kernel::step::Stepped;
use crate::kernel::string::{measured_sums, stretch_term, update};

/// The axial-grid body.
#[derive(Clone, Debug)]
pub struct AxialGridChain {
    /// Positions (x on the stations, never moved), y at steps n and n−1, mass, spacing.
    pub c: Chain,
    /// Static horizontal tension H0, N.
    pub h0_n: f64,
    /// EA_eff, N.
    pub ea_n: f64,
    /// First fine bar of every cell, and the bar count at the end (M + 1 entries).
    pub bounds: Vec<usize>,
    /// 1/Δa_J of every cell, 1/m.
    pub inv_cell_m: Vec<f64>,
    /// 1/mass of every axial node (0 at the pinned ends), 1/kg.
    pub inv_node_kg: Vec<f64>,
    /// Axial displacement of every node at the current sub-step level, m.
    pub u: Vec<f64>,
    /// The same one sub-step earlier, m.
    pub up: Vec<f64>,
    /// Σ_{i∈J} s_i of every cell at the last step, m (scratch).
    pub cell_stretch_m: Vec<f64>,
    /// Every node's u averaged over the last step's sub-step levels, m (the transverse update's
    /// tension reads it).
    pub u_mean: Vec<f64>,
    /// T_J of every cell at the last step (with the step's mean u), N.
    pub tension_n: Vec<f64>,
    /// EA_eff·e_J of every cell at the current sub-step (scratch of the sub-steps), N.
    pub force_n: Vec<f64>,
    /// Axial sub-steps per transverse step (≥ 2).
    pub sub_steps: usize,
}

impl AxialGridChain {
    /// The tier on the stations of `c` (its y, yp are the start; the axial grid at rest, u = 0),
    /// static tension `c.tension_n`, axial stiffness `ea_eff_n`, `cells` axial cells (1 ≤ cells ≤
    /// bars; cell J holds bars round(J·N/M)..round((J+1)·N/M)), and the sub-steps (at least 2)
    /// that keep the axial grid within half its own stability limit at the transverse step
    /// `dt_s` with axial wave speed `c_ax_mps`.
    pub fn new(c: Chain, ea_eff_n: f64, cells: usize, dt_s: f64, c_ax_mps: f64) -> AxialGridChain {
        let ne = c.elements();
        let m = cells.clamp(1, ne);
        let bounds: Vec<usize> = (0..=m)
            .map(|j| ((j as f64 * ne as f64 / m as f64).round() as usize).min(ne))
            .collect();
        let len: Vec<f64> = (0..m)
            .map(|j| (bounds[j + 1] - bounds[j]) as f64 * c.l0_m)
            .collect();
        let mass_per_m = c.mass_kg / c.l0_m;
        let mut inv_node_kg = vec![0.0; m + 1];
        for j in 1..m {
            inv_node_kg[j] = 1.0 / (mass_per_m * 0.5 * (len[j - 1] + len[j]));
        }
        let shortest = len.iter().cloned().fold(f64::INFINITY, f64::min);
        // The grid's highest mode has ω ≤ 2c_ax/Δa_min; the central difference needs ω·Δt ≤ 2.
        let wanted = (dt_s / (0.5 * shortest / c_ax_mps)).ceil() as usize;
        let sub_steps = wanted.max(2);
        let mut s = AxialGridChain {
            h0_n: c.tension_n,
            ea_n: ea_eff_n,
            bounds,
            inv_cell_m: len.iter().map(|l| 1.0 / l).collect(),
            inv_node_kg,
            u: vec![0.0; m + 1],
            up: vec![0.0; m + 1],
            u_mean: vec![0.0; m + 1],
            cell_stretch_m: vec![0.0; m],
            tension_n: vec![0.0; m],
            force_n: vec![0.0; m],
            sub_steps,
            c,
        };
        s.sync_tension();
        s
    }

    /// Number of axial cells M.
    pub fn cells(&self) -> usize {
        self.inv_cell_m.len()
    }

    /// Sets the cell stretch sums and tensions from the current y and u.
    pub fn sync_tension(&mut self) {
        cell_sums(
            &self.c.y,
            &self.bounds,
            &mut self.cell_stretch_m,
            self.c.l0_m,
        );
        for j in 0..self.cells() {
            self.tension_n[j] = self.h0_n + self.cell_force_n(j, &self.u);
        }
    }

    /// EA_eff·e_J of cell `j` with the axial displacements `u` and the stored stretch sums, N.
    #[inline(always)]
    fn cell_force_n(&self, j: usize, u: &[f64]) -> f64 {
        self.ea_n * ((u[j + 1] - u[j] + self.cell_stretch_m[j]) * self.inv_cell_m[j])
    }

    /// The mean cell tension Σ Δa_J T_J / L at the last step, N.
    pub fn mean_tension_n(&self) -> f64 {
        let mut num = 0.0;
        let mut den = 0.0;
        for j in 0..self.cells() {
            num += self.tension_n[j] / self.inv_cell_m[j];
            den += 1.0 / self.inv_cell_m[j];
        }
        num / den
    }

    /// Energy, J: the transverse kinetic energy (velocity (y_n − y_{n−1})/Δt), the axial nodes'
    /// (velocity (u − u_prev)/Δt_a), and the potential Σ_J Δa_J (H0 e_J + ½ EA_eff e_J²) with the
    /// axial grid between its last two levels and the mean over the stretch of y_n and y_{n−1}.
    /// Conserved without wind and damping to the scheme's O(Δt²). Allocates (not for the loop).
    pub fn energy_j(&self, dt_s: f64) -> f64 {
        let ne = self.c.elements();
        let mut e = 0.0;
        for i in 1..ne {
            let v = (self.c.y[i] - self.c.yp[i]) / dt_s;
            e += 0.5 * self.c.mass_kg * v * v;
        }
        let dta = dt_s / self.sub_steps as f64;
        for j in 1..self.cells() {
            let v = (self.u[j] - self.up[j]) / dta;
            e += 0.5 * v * v / self.inv_node_kg[j];
        }
        // The axial grid between its last two levels.
        let um: Vec<f64> = self
            .u
            .iter()
            .zip(&self.up)
            .map(|(a, b)| 0.5 * (a + b))
            .collect();
        let mut pot = 0.0;
        for y in [&self.c.y, &self.c.yp] {
            let mut sums = vec![0.0; self.cells()];
            cell_sums(y, &self.bounds, &mut sums, self.c.l0_m);
            for (j, s) in sums.iter().enumerate() {
                let len = 1.0 / self.inv_cell_m[j];
                let strain = (um[j + 1] - um[j] + s) / len;
                pot += 0.5 * len * (self.h0_n * strain + 0.5 * self.ea_n * strain * strain);
            }
        }
        e + pot
    }
}

/// Σ_{i∈J} s_i of every cell from `y`, each in the fixed lanes of [`lane_sum`].
fn cell_sums(y: &[f64], bounds: &[usize], sums: &mut [f64], dx: f64) {
    let inv_dx2 = 1.0 / (dx * dx);
    for (j, s) in sums.iter_mut().enumerate() {
        let (a, b) = (bounds[j], bounds[j + 1]);
        *s = lane_sum(&y[a..b], &y[a + 1..b + 1], |p, q| {
            stretch_term(q - p, inv_dx2)
        }) * dx;
    }
}

/// The step's `sub_steps` central-difference sub-steps of the axial grid with the stored stretch
/// sums held: u over `up` and swap; the mean of every node's u over the levels its forces were
/// taken at goes into `u_mean`. `ab`: 2Δt_a²/(2 + μΔt_a), b, c the scheme's coefficients. With
/// `MEASURE`, returns the step's mean Σ_J m_J v_J² over the sub-steps (v_J the centred velocity
/// (u^{k+1} − u^{k−1})/(2Δt_a), kg·m²/s²): the axial nodes' share of the self-damping μ·M|v|² that
/// the particle chain's books count with each particle's axial velocity; else 0.
#[inline(always)]
fn axial_sub_steps<const MEASURE: bool>(
    s: &mut AxialGridChain,
    (ab, b, c): (f64, f64, f64),
    dta_s: f64,
) -> f64 {
    let m = s.cells();
    for v in s.u_mean.iter_mut() {
        *v = 0.0;
    }
    let mut mv2 = 0.0;
    for _ in 0..s.sub_steps {
        // The cell forces EA_eff·e_J (the static part H0 cancels in T_J − T_{J−1}).
        for j in 0..m {
            let f = s.ea_n * ((s.u[j + 1] - s.u[j] + s.cell_stretch_m[j]) * s.inv_cell_m[j]);
            s.force_n[j] = f;
        }
        for j in 1..m {
            s.u_mean[j] += s.u[j];
            let f = s.force_n[j] - s.force_n[j - 1];
            let next = ab * s.inv_node_kg[j] * f + b * s.u[j] - c * s.up[j];
            if MEASURE {
                let du = next - s.up[j];
                mv2 += du * du / s.inv_node_kg[j];
            }
            s.up[j] = next;
        }
        std::mem::swap(&mut s.u, &mut s.up);
    }
    let inv = 1.0 / s.sub_steps as f64;
    for v in s.u_mean.iter_mut() {
        *v *= inv;
    }
    if MEASURE {
        mv2 * inv / (4.0 * dta_s * dta_s)
    } else {
        0.0
    }
}

/// One step of the axial-grid tier: the bars' Δy and the cells' stretch sums at step n (pass 1);
/// the step's axial sub-steps; the cell tensions from the mean u; every bar's T_{J(i)}·Δy_i/Δx;
/// then the update of every interior particle with its wind force (the string tier's pass 2).
/// Point loads come after, from the caller.
#[inline(always)]
pub fn axial_grid_step<W: WindForce, const MEASURE: bool, const FMA: bool>(
    s: &mut AxialGridChain,
    wind: &mut W,
    fw: &mut [f64],
    co: &Coef,
    t_s: f64,
    sums: &mut PowerSums,
) {
    let ne = s.c.elements();
    let n = ne - 1;
    let dx = s.c.l0_m;
    let inv_dx2 = 1.0 / (dx * dx);
    // The bar scratch `fx` holds the bars' Δy, then T_{J(i)}·Δy_i/Δx.
    {
        let ch = &mut s.c;
        let (a, b, d) = (&ch.y[..ne], &ch.y[1..ne + 1], &mut ch.fx[..ne]);
        for j in 0..ne {
            d[j] = b[j] - a[j];
        }
    }
    for j in 0..s.cells() {
        let (a, b) = (s.bounds[j], s.bounds[j + 1]);
        let d = &s.c.fx[a..b];
        s.cell_stretch_m[j] = lane_sum(d, d, |d, _| stretch_term(d, inv_dx2)) * dx;
    }
    let dta = co.dt_s / s.sub_steps as f64;
    let den = 2.0 + co.mu_per_s * dta;
    let sub = (
        2.0 * dta * dta / den,
        4.0 / den,
        (2.0 - co.mu_per_s * dta) / den,
    );
    let axial_mv2 = axial_sub_steps::<MEASURE>(s, sub, dta);
    for j in 0..s.cells() {
        let t = s.h0_n + s.cell_force_n(j, &s.u_mean);
        s.tension_n[j] = t;
        let g = t / dx;
        let (a, b) = (s.bounds[j], s.bounds[j + 1]);
        for d in &mut s.c.fx[a..b] {
            *d *= g;
        }
    }
    let ch = &mut s.c;
    let mut ws = wind.begin(t_s, 1.0, &ch.y[1..ne], &ch.yp[1..ne]);
    let (dl, dr) = (&ch.fx[..n], &ch.fx[1..ne]);
    update::<_, FMA>(
        1.0,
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
        sums.self_damping_w += co.mu_per_s * axial_mv2;
    }
    std::mem::swap(&mut ch.y, &mut ch.yp);
}

impl Stepped for AxialGridChain {
    #[inline(always)]
    fn step<W: WindForce, const MEASURE: bool, const FMA: bool>(
        &mut self,
        wind: &mut W,
        fw: &mut [f64],
        co: &Coef,
        t_s: f64,
        sums: &mut PowerSums,
    ) {
        axial_grid_step::<W, MEASURE, FMA>(self, wind, fw, co, t_s, sums)
    }
    #[inline(always)]
    fn plane(&mut self) -> &mut Chain {
        &mut self.c
    }
}

impl Body for AxialGridChain {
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
