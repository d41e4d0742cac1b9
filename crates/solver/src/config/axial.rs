//! `[model]`: which axial model runs (docs/scenes.md, docs/physics.md §2.5). `model.axial` is
//! `"dynamic"` (the particle chain with its bars, the reference), `"quasi-static"` (the string tier:
//! transverse motion only, one Kirchhoff–Carrier tension per step, `kernel/string.rs`) or `"auto"`
//! (the default: the string tier where the speed-against-error map of docs/performance.md says it
//! is within 1 % of the reference for that kind of scene, else the dynamic one).
//!
//! The tier sets the step's stability limit and default: Δx/√(EA/m) and 0.8 of it for the dynamic
//! tier; Δx/√(T/m) (the transverse wave) for the string tier, whose default step is the smallest
//! of 0.8 of that limit, a [`STRING_STEPS_PER_PERIOD`]th of the period at the frequency of
//! interest and a [`DAMPER_STEPS_PER_PERIOD`]th at the highest clamp-held frequency of any damper
//! (docs/physics.md §2.5).

use super::initial::Initial;
use crate::check::{Check, SceneError};
use crate::model::conductor::Conductor;
use crate::model::wind::Wind;
use serde::{Deserialize, Serialize};

/// The axial model that runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AxialModel {
    /// The particle chain: bars with axial waves (the reference).
    Dynamic,
    /// The string tier: transverse motion, quasi-static axial stretch.
    QuasiStatic,
}

impl AxialModel {
    /// The name the summary and the runs table report (`axial_model`).
    pub fn name(self) -> &'static str {
        match self {
            AxialModel::Dynamic => "dynamic",
            AxialModel::QuasiStatic => "quasi-static",
        }
    }
}

/// `model.axial` as asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AxialRequest {
    Auto,
    Dynamic,
    QuasiStatic,
}

/// The resolved `[model]` table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModelSettings {
    /// What the scene asked for.
    pub axial_requested: AxialRequest,
    /// What runs.
    pub axial: AxialModel,
}

impl Default for ModelSettings {
    fn default() -> Self {
        ModelSettings {
            axial_requested: AxialRequest::Auto,
            axial: AxialModel::Dynamic,
        }
    }
}

impl ModelSettings {
    /// Whether the settings are the default ones (left out of the canonical JSON, so the run ids
    /// of scenes written before the string tier existed do not change).
    pub fn is_default(&self) -> bool {
        *self == ModelSettings::default()
    }
}

/// `[model]` as written.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawModel {
    axial: Option<String>,
}

/// What the `auto` choice and the refusals look at.
pub struct SceneKind<'a> {
    pub three_d: bool,
    pub gravity: bool,
    pub drag_coefficient: f64,
    pub wind: &'a Wind,
    pub initial: &'a Initial,
}

/// The `auto` choice, from the speed-against-error map (docs/performance.md, `make study`): the
/// string tier only for a kind of scene the map measured within 1 % (amplitude and frequency) of
/// the most complete model. No kind of scene is on that list yet, so `auto` runs the dynamic tier
/// everywhere until the map's rows say otherwise.
fn auto_choice(_kind: &SceneKind) -> AxialModel {
    AxialModel::Dynamic
}

/// Resolves `model.axial`.
pub fn resolve(ck: &Check, raw: RawModel, kind: &SceneKind) -> Result<ModelSettings, SceneError> {
    let requested = match raw.axial.as_deref().unwrap_or("auto") {
        "auto" => AxialRequest::Auto,
        "dynamic" => AxialRequest::Dynamic,
        "quasi-static" => AxialRequest::QuasiStatic,
        other => {
            return Err(ck.err(
                "model.axial",
                format!("unknown value \"{other}\"; known: auto, dynamic, quasi-static"),
            ))
        }
    };
    let axial = match requested {
        AxialRequest::Auto => auto_choice(kind),
        AxialRequest::Dynamic => AxialModel::Dynamic,
        AxialRequest::QuasiStatic => AxialModel::QuasiStatic,
    };
    if axial == AxialModel::QuasiStatic && kind.three_d && kind.drag_coefficient > 0.0 {
        return Err(ck.err(
            "model.axial",
            "\"quasi-static\" runs the string tier in the vertical plane, without the lateral drag of this 3-D scene: set `wind.drag_coefficient = 0` or `model.axial = \"dynamic\"`",
        ));
    }
    Ok(ModelSettings {
        axial_requested: requested,
        axial,
    })
}

/// The step limit of a tier and its default step.
pub struct TierStep {
    /// Stability limit, s.
    pub limit_s: f64,
    /// Default step, s.
    pub default_s: f64,
    /// The limit's formula, for errors.
    pub formula: &'static str,
}

/// Steps a period of f_ref in the string tier's default step: the central difference's own
/// frequency error (πfΔt)²/6 is then 0.071 %, inside the 0.1 % the string tier must keep against
/// the particle chain on the same mesh, and the observers' ≥ 24 samples a period fall on every
/// second step (docs/physics.md §2.5).
pub const STRING_STEPS_PER_PERIOD: f64 = 48.0;

/// Steps a period of the dampers' highest clamp-held frequency in the string tier's default step
/// (the damper's own time stepping and power books need it: docs/physics.md §2.5).
pub const DAMPER_STEPS_PER_PERIOD: f64 = 60.0;

/// The stability limit and default step of `axial` on elements of `dx` m; `damper_max_hz` is the
/// highest clamp-held frequency of the scene's dampers, which the string tier's default step also
/// resolves ([`DAMPER_STEPS_PER_PERIOD`]).
pub fn tier_step(
    axial: AxialModel,
    dx: f64,
    cond: &Conductor,
    tension_n: f64,
    f_ref_hz: f64,
    damper_max_hz: Option<f64>,
) -> TierStep {
    match axial {
        AxialModel::Dynamic => {
            let limit_s = crate::kernel::step::stability_limit_s(dx, cond.axial_wave_speed_mps());
            TierStep {
                limit_s,
                default_s: 0.8 * limit_s,
                formula: "Δx/√(EA/m)",
            }
        }
        AxialModel::QuasiStatic => {
            let c_t = (tension_n / cond.mass_kg_per_m).sqrt();
            let limit_s = crate::kernel::string::string_step_limit_s(dx, c_t);
            TierStep {
                limit_s,
                default_s: (0.8 * limit_s)
                    .min(1.0 / (STRING_STEPS_PER_PERIOD * f_ref_hz))
                    .min(
                        damper_max_hz
                            .map_or(f64::INFINITY, |f| 1.0 / (DAMPER_STEPS_PER_PERIOD * f)),
                    ),
                formula: "Δx/√(T/m) (string tier)",
            }
        }
    }
}
