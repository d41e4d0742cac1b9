//! The numerical kernel of the finite particle method (docs/physics.md §2): the particle chain in
//! structure-of-arrays form, the bar element, the damped central-difference step with its
//! run-time instruction-set dispatch, the 3-D chain and its static relaxation, and the plain
//! reference step the fast one is checked and benchmarked against. It knows no scene and no model.

#[macro_use]
pub mod isa;
pub mod axial_grid;
pub mod body;
pub mod chain;
pub mod chain3;
pub mod coef;
pub mod element;
pub mod line_vec;
pub mod loads;
pub mod reference;
pub mod relax;
pub mod step;
pub mod string;
