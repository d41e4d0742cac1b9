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
//! Nothing allocates in the step; every sum is in a fixed order (each cell's stretch sum in bar
//! order, [`stretch_sums`]) and no multiply-add is fused in the chain's arithmetic, so the results
//! are the same bits on every instruction set (the wind's own multiply-adds are fused where
//! `FMA`, as on the string tier).

use crate::kernel::body::Body;
use crate::kernel::chain::Chain;
use crate::kernel::coef::{Coef, PowerSums};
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
    /// Every bar's s_i/Δx at the last step (scratch of the cell sums).
    pub bar_stretch: Vec<f64>,
    /// Every node's u averaged over the last step's sub-step levels, m (the transverse update's
    /// tension reads it).
    pub u_mean: Vec<f64>,
    /// T_J of every cell at the last step (with the step's mean u), N.
    pub tension_n: Vec<f64>,
    /// EA_eff·e_J of every cell at the current sub-step (scratch of the sub-steps), N.
    pub force_n: Vec<f64>,
    /// T_J/Δx of every cell at the last step (scratch of the bars' scaling), N/m.
    pub cell_scale_n_per_m: Vec<f64>,
    /// Every node's (Δu)²/(1/m_J) at the current sub-step (scratch of a measuring step's sum
    /// Σ m v², which is then added in node order), kg·m².
    pub node_mdu2: Vec<f64>,
    /// Axial sub-steps per transverse step (≥ 2).
    pub sub_steps: usize,
}

impl AxialGridChain {
    /// The tier on the stations of `c` (its y, yp are the start; the axial grid at rest, u = 0),
    /// static tension `c.tension_n`, axial stiffness `ea_eff_n`, about `cells` axial cells (1 ≤
    /// cells ≤ bars; the grid of [`cell_bounds`]), and the sub-steps (at least 2)
    /// that keep the axial grid within half its own stability limit at the transverse step
    /// `dt_s` with axial wave speed `c_ax_mps`.
    pub fn new(c: Chain, ea_eff_n: f64, cells: usize, dt_s: f64, c_ax_mps: f64) -> AxialGridChain {
        let ne = c.elements();
        let (m, bounds) = cell_bounds(ne, cells);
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
            bar_stretch: vec![0.0; ne],
            tension_n: vec![0.0; m],
            force_n: vec![0.0; m],
            cell_scale_n_per_m: vec![0.0; m],
            node_mdu2: vec![0.0; m + 1],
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
        stretch_sums(
            &self.c.y,
            [&mut self.c.fx, &mut self.bar_stretch],
            &self.bounds,
            &mut self.cell_stretch_m,
            self.c.l0_m,
        );
        for j in 0..self.cells() {
            self.tension_n[j] = self.h0_n
                + cell_force(
                    self.ea_n,
                    self.u[j],
                    self.u[j + 1],
                    self.cell_stretch_m[j],
                    self.inv_cell_m[j],
                );
        }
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
            let (mut dy, mut st) = (vec![0.0; ne], vec![0.0; ne]);
            stretch_sums(y, [&mut dy, &mut st], &self.bounds, &mut sums, self.c.l0_m);
            for (j, s) in sums.iter().enumerate() {
                let len = 1.0 / self.inv_cell_m[j];
                let strain = (um[j + 1] - um[j] + s) / len;
                pot += 0.5 * len * (self.h0_n * strain + 0.5 * self.ea_n * strain * strain);
            }
        }
        e + pot
    }
}

/// The cells of a grid of about `cells` cells on `ne` bars: q = ⌊N/M⌋ bars each (the shortest
/// cell of the limit [`crate::config::axial::axial_cells_limit`]), so ⌊N/q⌋ ≥ M cells, the
/// remainder N mod q split between the first and the last. One cell length keeps the per-cell
/// loops of the step at one trip count, which the branch predictor learns (docs/physics.md §2.6).
/// Returns the cell count and the M + 1 bounds (first bar of every cell, then N).
pub fn cell_bounds(ne: usize, cells: usize) -> (usize, Vec<usize>) {
    let q = (ne / cells.clamp(1, ne)).max(1);
    let m = ne / q;
    let head = (ne - m * q) / 2;
    let bounds = (0..=m)
        .map(|j| match j {
            0 => 0,
            j if j == m => ne,
            j => j * q + head,
        })
        .collect();
    (m, bounds)
}

/// EA_eff·e_J = EA_eff·(u_{J+1} − u_J + Σ_{i∈J} s_i)/Δa_J of one cell, N: the one formula of the
/// cell force, in one order of operations wherever it is taken.
#[inline(always)]
fn cell_force(ea_n: f64, u0: f64, u1: f64, stretch_m: f64, inv_cell_m: f64) -> f64 {
    ea_n * ((u1 - u0 + stretch_m) * inv_cell_m)
}

/// Every bar's Δy_i into `dy` and s_i/Δx (the series [`stretch_term`]) into `st`, in one pass over
/// the span, then Σ_{i∈J} s_i of every cell into `sums`, added in bar order: the same bits on
/// every instruction set. One long vector pass and short scalar sums of one trip count
/// ([`cell_bounds`]), four cells at a time, cost a fraction of a vector loop per cell, whose
/// set-up and tail dominate on cells of ten bars.
#[inline(always)]
fn stretch_sums(y: &[f64], [dy, st]: [&mut [f64]; 2], bounds: &[usize], sums: &mut [f64], dx: f64) {
    let ne = bounds[bounds.len() - 1];
    let inv_dx2 = 1.0 / (dx * dx);
    let (y0, y1, dy, st) = (&y[..ne], &y[1..ne + 1], &mut dy[..ne], &mut st[..ne]);
    for i in 0..ne {
        let d = y1[i] - y0[i];
        dy[i] = d;
        st[i] = stretch_term(d, inv_dx2);
    }
    let st = &st[..];
    // Four cells at a time, each in its own accumulator and in bar order (the same additions as
    // one cell after the other, so the same bits): four chains of dependent additions overlap
    // where one cell's chain, about ten additions long, left the adder waiting.
    let mut cells = sums.chunks_exact_mut(4);
    let mut j = 0;
    for s4 in &mut cells {
        let b = &bounds[j..j + 5];
        let cell = [
            &st[b[0]..b[1]],
            &st[b[1]..b[2]],
            &st[b[2]..b[3]],
            &st[b[3]..b[4]],
        ];
        let mut acc = [0.0f64; 4];
        // Up to the shortest of the four, then each one's rest.
        for (((&v0, &v1), &v2), &v3) in cell[0].iter().zip(cell[1]).zip(cell[2]).zip(cell[3]) {
            acc[0] += v0;
            acc[1] += v1;
            acc[2] += v2;
            acc[3] += v3;
        }
        let common = cell.iter().map(|c| c.len()).min().unwrap_or(0);
        for k in 0..4 {
            for &v in &cell[k][common..] {
                acc[k] += v;
            }
            s4[k] = acc[k] * dx;
        }
        j += 4;
    }
    for s in cells.into_remainder() {
        let mut acc = 0.0;
        for &v in &st[bounds[j]..bounds[j + 1]] {
            acc += v;
        }
        *s = acc * dx;
        j += 1;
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
    // Local slices of one length: the loops then keep no Vec header in memory to reload after
    // every store, and the bounds checks go (the chain's u, up, u_mean have M + 1 entries).
    let (stretch, inv_cell) = (&s.cell_stretch_m[..m], &s.inv_cell_m[..m]);
    let (force, inv_node) = (&mut s.force_n[..m], &s.inv_node_kg[..m + 1]);
    let (u_mean, mdu2) = (&mut s.u_mean[..m + 1], &mut s.node_mdu2[..m + 1]);
    let ea = s.ea_n;
    u_mean.fill(0.0);
    let mut mv2 = 0.0;
    for _ in 0..s.sub_steps {
        let (u, up) = (&s.u[..m + 1], &mut s.up[..m + 1]);
        // The cell forces EA_eff·e_J (the static part H0 cancels in T_J − T_{J−1}).
        for j in 0..m {
            force[j] = cell_force(ea, u[j], u[j + 1], stretch[j], inv_cell[j]);
        }
        for j in 1..m {
            u_mean[j] += u[j];
            let f = force[j] - force[j - 1];
            let next = ab * inv_node[j] * f + b * u[j] - c * up[j];
            if MEASURE {
                let du = next - up[j];
                mdu2[j] = du * du / inv_node[j];
            }
            up[j] = next;
        }
        if MEASURE {
            // In node order, after the loop: the same additions as inside it, and the loop,
            // free of the chain of additions, vectorises.
            for &v in &mdu2[1..m] {
                mv2 += v;
            }
        }
        std::mem::swap(&mut s.u, &mut s.up);
    }
    let inv = 1.0 / s.sub_steps as f64;
    for v in u_mean.iter_mut() {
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
    let m = s.cells();
    // The bar scratch `fx` holds the bars' Δy, then T_{J(i)}·Δy_i/Δx.
    stretch_sums(
        &s.c.y,
        [&mut s.c.fx, &mut s.bar_stretch],
        &s.bounds,
        &mut s.cell_stretch_m,
        dx,
    );
    let dta = co.dt_s / s.sub_steps as f64;
    let den = 2.0 + co.mu_per_s * dta;
    let sub = (
        2.0 * dta * dta / den,
        4.0 / den,
        (2.0 - co.mu_per_s * dta) / den,
    );
    let axial_mv2 = axial_sub_steps::<MEASURE>(s, sub, dta);
    {
        let (u, stretch, inv_cell) = (
            &s.u_mean[..m + 1],
            &s.cell_stretch_m[..m],
            &s.inv_cell_m[..m],
        );
        let (bounds, tension, fx) = (&s.bounds[..m + 1], &mut s.tension_n[..m], &mut s.c.fx[..ne]);
        let scale = &mut s.cell_scale_n_per_m[..m];
        // Every cell's T_J and T_J/Δx first (the divisions vectorise), then the bars' scaling.
        for j in 0..m {
            // T_J = H0 + EA_eff·e_J with the step's mean u.
            let t = s.h0_n + cell_force(s.ea_n, u[j], u[j + 1], stretch[j], inv_cell[j]);
            tension[j] = t;
            scale[j] = t / dx;
        }
        for j in 0..m {
            let g = scale[j];
            for d in &mut fx[bounds[j]..bounds[j + 1]] {
                *d *= g;
            }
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
