//! What the time loop needs from a chain: the plane [`Chain`] or the 3-D [`Chain3`], chosen before
//! the loop; the loop is generic over it (no dynamic dispatch inside).

use crate::kernel::chain::Chain;
use crate::kernel::chain3::Chain3;
use crate::kernel::coef::{Coef, PowerSums};
use crate::kernel::isa::Isa;
use crate::kernel::loads::{PointLoads, WindForce};
use crate::kernel::step::{advance, Stepped};

/// What the time loop needs from a chain: the 2-D [`Chain`] or the 3-D [`Chain3`]. Chosen
/// before the loop; the loop is generic over it (no dynamic dispatch inside).
pub trait Body: Stepped {
    /// Whether the body has a lateral coordinate (z).
    const LATERAL: bool;
    /// The x–y chain (positions, mass, stations) the recorders and dampers use.
    fn chain(&self) -> &Chain;
    /// The same, to write (the start-up impulse).
    fn chain_mut(&mut self) -> &mut Chain;
    /// Lateral displacement of every particle (empty in 2-D), m.
    fn lateral(&self) -> &[f64];
    /// Lateral displacement at a station (0 in 2-D), m.
    fn z_at(&self, s_m: f64) -> f64;
    /// `steps` steps of the body's kernel (eq. 20).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn advance<W: WindForce, P: PointLoads>(
        &mut self,
        isa: Isa,
        wind: &mut W,
        loads: &mut P,
        fw: &mut [f64],
        co: &Coef,
        t0_s: f64,
        steps: usize,
        measure: bool,
        sums: &mut PowerSums,
    ) where
        Self: Sized,
    {
        advance(isa, self, wind, loads, fw, co, t0_s, steps, measure, sums)
    }
}

impl Body for Chain {
    const LATERAL: bool = false;
    fn chain(&self) -> &Chain {
        self
    }
    fn chain_mut(&mut self) -> &mut Chain {
        self
    }
    fn lateral(&self) -> &[f64] {
        &[]
    }
    fn z_at(&self, _s_m: f64) -> f64 {
        0.0
    }
}

impl Body for Chain3 {
    const LATERAL: bool = true;
    fn chain(&self) -> &Chain {
        &self.c
    }
    fn chain_mut(&mut self) -> &mut Chain {
        &mut self.c
    }
    fn lateral(&self) -> &[f64] {
        &self.z
    }
    fn z_at(&self, s_m: f64) -> f64 {
        Chain3::z_at(self, s_m)
    }
}
