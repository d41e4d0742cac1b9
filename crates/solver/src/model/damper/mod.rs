//! Stockbridge dampers (docs/physics.md §6): `[[dampers]]` in the scene ([`spec`]), the damper's
//! parameters, catalogue and frequency response ([`stockbridge`]), its time-domain stepper
//! ([`stepper`]), and its coupling to the chain as point loads ([`coupling`]).

pub mod coupling;
pub mod spec;
pub mod stepper;
pub mod stockbridge;

pub use coupling::Dampers;
pub use spec::{Coupling, DamperSpec, RawDamper};
pub use stepper::{DamperState, DamperStepper};
pub use stockbridge::{catalogue, Complex, DamperParams, DamperSide, CATALOGUE_NAMES, MAX_SIDES};
