//! Configuration: the scene file (parsing, `--set` paths, resolution of every table by its
//! owner), the `[ebm]` settings, and the stand-in list every output carries (docs/scenes.md).

pub mod axial;
pub mod ebm_settings;
pub mod initial;
pub mod scene;
pub mod sections;
pub mod set;
pub mod stand_ins;

pub use axial::{AxialModel, AxialRequest, ModelSettings};
pub use ebm_settings::{DamperPowerForm, EbmSettings};
pub use initial::Initial;
pub use scene::{DragModel, DragStart, Mesh, Output, Scene, Span, ThreeD, Time};
pub use set::{parse_value, set_path};
pub use stand_ins::stand_ins;
