//! What the step adds to the bare chain: a distributed wind load (a [`WindForce`]) and point
//! loads applied after each step (a [`PointLoads`]). The no-op types ([`NoWind`], [`NoLoads`])
//! let the loop be generic with nothing to skip at run time.

use crate::kernel::chain::Chain;
use crate::kernel::coef::{Coef, PowerSums};

/// A distributed wind load, lumped on the interior particles by tributary length.
pub trait WindForce {
    /// False for "no wind": the step then skips the wind pass entirely.
    const ACTIVE: bool;
    /// Writes the wind force on each interior particle at step n (N) into `out`, from the
    /// transverse displacements at steps n (`y`) and n−1 (`yp`). Velocity terms use the lagged
    /// velocity (d_n − d_{n−1})/Δt (docs/physics.md §2).
    fn forces(&mut self, t_s: f64, y: &[f64], yp: &[f64], out: &mut [f64]);
}

/// No wind.
pub struct NoWind;

impl WindForce for NoWind {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn forces(&mut self, _t_s: f64, _y: &[f64], _yp: &[f64], _out: &mut [f64]) {}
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
