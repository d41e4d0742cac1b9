//! The 3-D particle chain and its step: x along the span, y vertical (gravity along −y), z lateral
//! (along the wind). Used only when a scene needs it (`span.gravity` or `span.dimensions = 3`);
//! a plane scene runs the 2-D kernel of `integrator.rs`.
//!
//! Structure-of-arrays. The vertical and lateral coordinates are stored as displacements from
//! the static equilibrium (found by `relax.rs`), with the static bar offsets kept per bar, so the
//! wind models, the dampers, the probes and the envelope see the dynamic displacement exactly as
//! in 2-D. With no static load the offsets are zero and the arithmetic is the 2-D kernel's,
//! operation for operation (a test checks the two paths agree).

use crate::kernel::chain::{Chain, BAR_0, PARTICLE_1};
use crate::kernel::coef::{Coef, PowerSums};
use crate::kernel::line_vec::LineVec;
use crate::kernel::loads::{WindForce, WindStep};
use crate::kernel::step::Stepped;

/// The 3-D chain. Its arrays are [`LineVec`]s on 64-byte lines as the 2-D chain's
/// (`kernel/chain.rs`): particle 1 of the per-particle ones, bar 0 of the per-bar ones.
#[derive(Clone, Debug)]
pub struct Chain3 {
    /// x, y (displacements from the static state: x − x_s, y − y_s; with no static load x is the
    /// absolute position and y from the static state), their previous step, the
    /// x and y bar-force scratch, the station spacing and the particle mass: a 2-D [`Chain`], so
    /// dampers (which act vertically), probes and envelopes use it unchanged.
    pub c: Chain,
    /// Lateral displacement from the static state at steps n and n−1, m.
    pub z: LineVec,
    /// (the n−1 one)
    pub zp: LineVec,
    /// z components of the bar forces N·e (scratch of pass 1).
    pub fz: LineVec,
    /// Static bar vectors: `x_s[j+1] − x_s[j]` (0 when x holds absolute positions),
    /// `ys[j+1] − ys[j]`, `zs[j+1] − zs[j]`, m. Keeping x, y, z as small displacements from them keeps the
    /// round-off of the coordinates far below the bar forces' scale.
    pub dxs: LineVec,
    pub dys: LineVec,
    pub dzs: LineVec,
    /// Static vertical and lateral positions of every particle, m.
    pub ys: LineVec,
    pub zs: LineVec,
    /// Bar law `N = max(0, t_r + k (l − l_r))` (paper eq. 18 in total form, docs/physics.md §2; a
    /// slack bar carries nothing): reference tension, N.
    pub t_r_n: f64,
    /// Bar stiffness k, N/m.
    pub k_n_per_m: f64,
    /// Reference length l_r, m.
    pub l_r_m: f64,
    /// Constant load on every interior particle along y (gravity, −M g), N.
    pub load_y_n: f64,
    /// Load on every interior particle along z at rest (the drag of eq. 21 × tributary length), N.
    pub load_z_n: f64,
    /// The wind speed U the drag is of, m/s (0: no drag).
    pub drag_u_mps: f64,
    /// 1 where the drag acts on the velocity relative to the wind (`quasi-steady`,
    /// docs/physics.md §3.3): `load_z_n·(1 − ż/U)|1 − ż/U|`; 0 where it is the constant
    /// `load_z_n` (`constant`, bit for bit the force without the term).
    pub drag_relative: f64,
}

impl Chain3 {
    /// The 3-D chain of a straight 2-D chain (z = 0, no static offsets, no loads): its bar law
    /// is the 2-D one, N = T0 + (EA/Δx)(l − Δx).
    pub fn from_chain(c: Chain) -> Chain3 {
        let np = c.particles();
        let ne = c.elements();
        Chain3 {
            t_r_n: c.tension_n,
            k_n_per_m: c.k_n_per_m,
            l_r_m: c.l0_m,
            z: LineVec::zeros(PARTICLE_1, np),
            zp: LineVec::zeros(PARTICLE_1, np),
            fz: LineVec::zeros(BAR_0, ne),
            dxs: LineVec::zeros(BAR_0, ne),
            dys: LineVec::zeros(BAR_0, ne),
            dzs: LineVec::zeros(BAR_0, ne),
            ys: LineVec::zeros(PARTICLE_1, np),
            zs: LineVec::zeros(PARTICLE_1, np),
            load_y_n: 0.0,
            load_z_n: 0.0,
            drag_u_mps: 0.0,
            drag_relative: 0.0,
            c,
        }
    }

    /// Lateral displacement at station `s_m`, linear between particles, m.
    pub fn z_at(&self, s_m: f64) -> f64 {
        let (i, w) = self.c.locate(s_m);
        self.z[i] * (1.0 - w) + self.z[i + 1] * w
    }

    /// Static vertical and lateral position at station `s_m`, m.
    pub fn static_at(&self, s_m: f64) -> (f64, f64) {
        let (i, w) = self.c.locate(s_m);
        (
            self.ys[i] * (1.0 - w) + self.ys[i + 1] * w,
            self.zs[i] * (1.0 - w) + self.zs[i + 1] * w,
        )
    }

    /// Axial force of bar j at the current state, and its components (N, N·e).
    pub fn bar(&self, j: usize) -> (f64, [f64; 3]) {
        let (x, y, z) = (&self.c.x, &self.c.y, &self.z);
        let dx = (x[j + 1] - x[j]) + self.dxs[j];
        let dy = (y[j + 1] - y[j]) + self.dys[j];
        let dz = (z[j + 1] - z[j]) + self.dzs[j];
        let l = (dx * dx + dy * dy + dz * dz).sqrt();
        let n = (self.t_r_n + self.k_n_per_m * (l - self.l_r_m)).max(0.0);
        (n, [n * dx / l, n * dy / l, n * dz / l])
    }

    /// Largest net static force (bars + constant loads) on an interior particle, N: the
    /// dynamic relaxation's residual.
    pub fn residual_n(&self) -> f64 {
        let ne = self.c.elements();
        let mut prev = self.bar(0).1;
        let mut r: f64 = 0.0;
        for j in 1..ne {
            let next = self.bar(j).1;
            let f = [
                next[0] - prev[0],
                next[1] - prev[1] + self.load_y_n,
                next[2] - prev[2] + self.load_z_n,
            ];
            r = r.max((f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt());
            prev = next;
        }
        r
    }

    /// Bar-law stability limit of the central difference, s: √(M/(k + N_max/l)) (axial plus
    /// geometric stiffness of a bar; the 2-D limit Δx/√(EA/m) when N/l ≪ k).
    pub fn step_limit_s(&self) -> f64 {
        let ne = self.c.elements();
        let mut kg: f64 = 0.0;
        for j in 0..ne {
            let (n, _) = self.bar(j);
            kg = kg.max(n / self.l_r_m.max(1e-12));
        }
        (self.c.mass_kg / (self.k_n_per_m + kg)).sqrt()
    }
}

/// One time step of the 3-D chain (paper eq. 20 on x, y and z): bar forces (pass 1), then the
/// update of every interior particle (pass 2) with the loads and the wind's vertical force from
/// the vertical displacement history, computed there per particle (its multiply-adds fused where
/// `FMA`). The quasi-steady drag reads the lateral velocity of the half step before,
/// (z_n − z_{n−1})/Δt (explicit; its damping rate ρU·D·C_D/m is some 1e-6 of 1/Δt); its work
/// beyond the drag at rest counts in the wind's power, the net the air puts in. Point loads (dampers, the impulse) are added by the caller on `b.c`, as in
/// 2-D. Nothing allocates.
#[inline(always)]
pub fn step3<W: WindForce, const MEASURE: bool, const FMA: bool>(
    b: &mut Chain3,
    wind: &mut W,
    co: &Coef,
    t_s: f64,
    sums: &mut PowerSums,
) {
    let ne = b.c.elements();
    let n = ne - 1;
    {
        let (t_r, k, l_r) = (b.t_r_n, b.k_n_per_m, b.l_r_m);
        let (xa, xb) = (&b.c.x[..ne], &b.c.x[1..ne + 1]);
        let (ya, yb) = (&b.c.y[..ne], &b.c.y[1..ne + 1]);
        let (za, zb) = (&b.z[..ne], &b.z[1..ne + 1]);
        let (dxs, dys, dzs) = (&b.dxs[..ne], &b.dys[..ne], &b.dzs[..ne]);
        let (fx, fy, fz) = (&mut b.c.fx[..ne], &mut b.c.fy[..ne], &mut b.fz[..ne]);
        for j in 0..ne {
            let dx = (xb[j] - xa[j]) + dxs[j];
            let dy = (yb[j] - ya[j]) + dys[j];
            let dz = (zb[j] - za[j]) + dzs[j];
            let l = (dx * dx + dy * dy + dz * dz).sqrt();
            let s = (t_r + k * (l - l_r)).max(0.0) / l;
            fx[j] = s * dx;
            fy[j] = s * dy;
            fz[j] = s * dz;
        }
    }
    let mut ws = wind.begin(t_s, 1.0, &b.c.y[1..ne], &b.c.yp[1..ne]);
    let (a, bb, c) = (co.a, co.b, co.c);
    let (ly, lz) = (b.load_y_n, b.load_z_n);
    // F_z = lz·w|w| with w = 1 − s·ż/U (s = drag_relative): lz at rest, the constant when s = 0.
    let (s_rel, inv_u) = (
        b.drag_relative,
        if b.drag_u_mps > 0.0 {
            1.0 / b.drag_u_mps
        } else {
            0.0
        },
    );
    let inv_dt = 1.0 / co.dt_s;
    let ch = &mut b.c;
    let (fxl, fxr, fyl, fyr) = (&ch.fx[..n], &ch.fx[1..ne], &ch.fy[..n], &ch.fy[1..ne]);
    let (fzl, fzr) = (&b.fz[..n], &b.fz[1..ne]);
    let (x, y, z) = (&ch.x[1..ne], &ch.y[1..ne], &b.z[1..ne]);
    let (xp, yp, zp) = (&mut ch.xp[1..ne], &mut ch.yp[1..ne], &mut b.zp[1..ne]);
    let half_inv_dt = 0.5 / co.dt_s;
    let (mut pw, mut pd) = (0.0, 0.0);
    for i in 0..n {
        let fx = fxr[i] - fxl[i];
        let mut fy = (fyr[i] - fyl[i]) + ly;
        let fw = if W::ACTIVE {
            ws.at::<FMA>(i, y[i], yp[i])
        } else {
            0.0
        };
        if W::ACTIVE {
            fy += fw;
        }
        let w = 1.0 - s_rel * (z[i] - zp[i]) * inv_dt * inv_u;
        let fd = lz + s_rel * (lz * w * w.abs() - lz);
        let fz = (fzr[i] - fzl[i]) + fd;
        let xn = a * fx + bb * x[i] - c * xp[i];
        let yn = a * fy + bb * y[i] - c * yp[i];
        let zn = a * fz + bb * z[i] - c * zp[i];
        if MEASURE {
            let vx = (xn - xp[i]) * half_inv_dt;
            let vy = (yn - yp[i]) * half_inv_dt;
            let vz = (zn - zp[i]) * half_inv_dt;
            if W::ACTIVE {
                pw += fw * vy;
            }
            pw += (fd - lz) * vz;
            pd += vx * vx + vy * vy + vz * vz;
        }
        xp[i] = xn;
        yp[i] = yn;
        zp[i] = zn;
    }
    drop(ws);
    wind.end();
    if MEASURE {
        sums.book(pw, pd, co);
    }
    std::mem::swap(&mut ch.x, &mut ch.xp);
    std::mem::swap(&mut ch.y, &mut ch.yp);
    std::mem::swap(&mut b.z, &mut b.zp);
}

impl Stepped for Chain3 {
    #[inline(always)]
    fn step<W: WindForce, const MEASURE: bool, const FMA: bool>(
        &mut self,
        wind: &mut W,
        fw: &mut [f64],
        co: &Coef,
        t_s: f64,
        sums: &mut PowerSums,
    ) {
        let _ = fw; // the wind force is computed per particle
        step3::<W, MEASURE, FMA>(self, wind, co, t_s, sums)
    }
    #[inline(always)]
    fn plane(&mut self) -> &mut Chain {
        &mut self.c
    }
}
