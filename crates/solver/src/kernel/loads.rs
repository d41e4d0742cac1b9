//! What the step adds to the bare chain: a distributed wind load (a [`WindForce`]) and point
//! loads applied after each step (a [`PointLoads`]). The no-op types ([`NoWind`], [`NoLoads`])
//! let the loop be generic with nothing to skip at run time.

use crate::kernel::chain::Chain;
use crate::kernel::coef::{Coef, PowerSums};

/// A distributed wind load, lumped on the interior particles by tributary length.
///
/// The force is per particle ([`WindStep::at`], [`WindStep::add`]), so the kernels compute it
/// inside their particle updates: y and y_{n−1} are read once and the force is never stored.
/// [`WindForce::forces`] gives the forces as an array, without fused multiply-adds (the
/// wind-power drive, tests).
pub trait WindForce {
    /// False for "no wind": the step then skips the wind entirely.
    const ACTIVE: bool;
    /// One step's view of the model: its constants and per-particle state.
    type Step<'s>: WindStep
    where
        Self: 's;
    /// Starts the step at `t_s` on the interior particles' y at steps n (`y`) and n−1 (`yp`),
    /// its forces multiplied by `scale` (what must see every particle before any force, such as
    /// a table look-up, happens here).
    fn begin(&mut self, t_s: f64, scale: f64, y: &[f64], yp: &[f64]) -> Self::Step<'_>;
    /// Ends the step (after every particle's [`WindStep::at`] or [`WindStep::add`]).
    fn end(&mut self) {}
    /// Writes the wind force on each interior particle at step n (N) into `out`, from the
    /// transverse displacements at steps n (`y`) and n−1 (`yp`); no fused multiply-adds.
    #[inline(always)]
    fn forces(&mut self, t_s: f64, y: &[f64], yp: &[f64], out: &mut [f64]) {
        let n = out.len();
        let (y, yp) = (&y[..n], &yp[..n]);
        let mut s = self.begin(t_s, 1.0, y, yp);
        for i in 0..n {
            out[i] = s.at::<false>(i, y[i], yp[i]);
        }
        drop(s);
        self.end();
    }
}

/// The force of a [`WindForce`] on one particle within a step, times the step's scale.
pub trait WindStep {
    /// The scaled force on interior particle `i` from its y at steps n and n−1; advances its
    /// state. Velocity terms use the lagged velocity (d_n − d_{n−1})/Δt (docs/physics.md §2).
    /// `FMA`: whether a·b + c may be one fused instruction (it is on every ISA that passes `true`).
    fn at<const FMA: bool>(&mut self, i: usize, y: f64, yp: f64) -> f64;
    /// Whether this step's terms that most scenes leave at zero (a displacement term, a forced
    /// term) are zero: the caller then runs [`WindStep::add`] with `LEAN`, which may skip them.
    #[inline(always)]
    fn lean(&self) -> bool {
        false
    }
    /// `acc` plus the scaled force of [`WindStep::at`], and that force alone (a model may fold
    /// the sum into its last multiply-add, and round the force alone once, as `at` does; a caller
    /// that does not use it leaves its operation out).
    #[inline(always)]
    fn add<const FMA: bool, const LEAN: bool>(
        &mut self,
        i: usize,
        y: f64,
        yp: f64,
        acc: f64,
    ) -> (f64, f64) {
        let f = self.at::<FMA>(i, y, yp);
        (acc + f, f)
    }
}

/// No wind.
pub struct NoWind;

impl WindForce for NoWind {
    const ACTIVE: bool = false;
    type Step<'s> = NoWind;
    #[inline(always)]
    fn begin(&mut self, _t_s: f64, _scale: f64, _y: &[f64], _yp: &[f64]) -> NoWind {
        NoWind
    }
    #[inline(always)]
    fn forces(&mut self, _t_s: f64, _y: &[f64], _yp: &[f64], _out: &mut [f64]) {}
}

impl WindStep for NoWind {
    #[inline(always)]
    fn at<const FMA: bool>(&mut self, _i: usize, _y: f64, _yp: f64) -> f64 {
        0.0
    }
}

/// `a·b + c`, one fused multiply-add where `FMA` (one rounding), else a product and a sum (two):
/// the same bits on every instruction set that passes the same `FMA`.
#[inline(always)]
pub fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// Loads applied after each bare step (`ch.y` holds the predicted d_{n+1}, `ch.yp` d_n).
pub trait PointLoads {
    /// Adds the loads' displacement `a·P` to the predicted positions; on measuring steps adds
    /// the power the loads take out of the conductor to `sums.damper_w`.
    fn apply<const MEASURE: bool>(&mut self, ch: &mut Chain, co: &Coef, sums: &mut PowerSums);
    /// Called before the loop and whenever the step coefficients change (an amplitude-dependent
    /// law updating μ), so constants that depend on them are made outside the time step.
    fn set_coef(&mut self, _co: &Coef) {}
}

/// No point loads: the step runs the bare chain.
pub struct NoLoads;

impl PointLoads for NoLoads {
    #[inline(always)]
    fn apply<const MEASURE: bool>(&mut self, _ch: &mut Chain, _co: &Coef, _sums: &mut PowerSums) {}
}
