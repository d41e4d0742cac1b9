//! The scene: one TOML file describes one run. Parsing (unknown keys are errors), `--set`
//! overrides by dotted path, the defaults (each model owns its own), and validation with errors
//! that name the file, the key and the allowed range (docs/scenes.md).
//!
//! Each table is resolved by its owner: `[conductor]`, `[wind]` and `[self_damping]` by their
//! models, `[[dampers]]` by the damper spec, `[initial]` and `[ebm]` here in `config/`, and the
//! span, mesh, time, output and 3-D keys by [`super::sections`].

use super::axial::{self, ModelSettings, RawModel};
use super::ebm_settings::{self, EbmSettings, RawEbm};
use super::initial::{self, Initial, RawInitial};
use super::sections::{self, RawMesh, RawOutput, RawRelaxation, RawSpan, RawTime};
pub use super::sections::{DragModel, DragStart, Mesh, Output, Span, ThreeD, Time};
use super::set::{parse_value, set_path};
use crate::check::{first_line, Check, InputError};
use crate::model::conductor::{self, Conductor, RawConductor};
use crate::model::damper::{spec as damper_spec, DamperSpec, RawDamper};
use crate::model::self_damping::{self, SelfDamping};
use crate::model::wind::{self, Wind};
use serde::{Deserialize, Serialize};

/// A scene as written: each table in its owner's raw form (`[wind]` and `[self_damping]` stay
/// tables until their model is known).
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawScene {
    #[serde(default)]
    conductor: RawConductor,
    span: Option<RawSpan>,
    #[serde(default)]
    mesh: RawMesh,
    time: Option<RawTime>,
    #[serde(default)]
    wind: toml::Table,
    #[serde(default)]
    self_damping: toml::Table,
    #[serde(default)]
    initial: RawInitial,
    #[serde(default)]
    output: RawOutput,
    #[serde(default)]
    dampers: Vec<RawDamper>,
    #[serde(default)]
    ebm: RawEbm,
    #[serde(default)]
    relaxation: RawRelaxation,
    #[serde(default)]
    model: RawModel,
    /// `[site]`: the site's wind for the life (`aeolian ebm`); the run ignores it.
    site: Option<toml::Table>,
}

/// A fully resolved, validated scene: every default filled in. Its JSON form is canonical
/// (fixed field order), so a hash of it identifies a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    pub conductor: Conductor,
    pub span: Span,
    pub mesh: Mesh,
    pub time: Time,
    pub wind: Wind,
    pub self_damping: SelfDamping,
    pub initial: Initial,
    pub output: Output,
    pub dampers: Vec<DamperSpec>,
    /// Settings of the energy balance method (`aeolian ebm`, docs/physics.md §5); the time-domain run
    /// ignores them. Left out of the canonical JSON when all default, so run ids do not change.
    #[serde(default, skip_serializing_if = "EbmSettings::is_default")]
    pub ebm: EbmSettings,
    /// The 3-D model's settings; `None` for a plane (2-D) scene, which runs the 2-D path and
    /// whose canonical JSON (and so its run id) is what it was before the 3-D path existed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub three_d: Option<ThreeD>,
    /// `[model]`: the axial model (`model.axial`, config/axial.rs). Left out of the canonical JSON
    /// when default (auto, resolved to dynamic), so run ids of earlier scenes do not change.
    #[serde(default, skip_serializing_if = "ModelSettings::is_default")]
    pub model: ModelSettings,
    /// `[site]` (docs/physics.md §7.1): the site's wind and S–N law for the fatigue life of
    /// `aeolian ebm`. Not part of the run: left out of the canonical JSON, so it moves no run id.
    #[serde(skip)]
    pub site: Option<crate::model::site::Site>,
}

impl Scene {
    /// The `stand_ins` lines of the scene's dampers (see [`super::stand_ins()`]).
    pub fn damper_stand_ins(&self) -> Vec<String> {
        super::stand_ins::damper_stand_ins(self)
    }

    /// Parses a scene from TOML text, applies `--set` overrides, resolves and validates it.
    /// `file` names the source in errors.
    pub fn from_toml_str(
        text: &str,
        file: &str,
        sets: &[(String, String)],
    ) -> Result<Scene, InputError> {
        Scene::from_text(text, file, sets, false)
    }

    /// As [`Scene::from_toml_str`] for the commands that do not integrate in time (`aeolian ebm`,
    /// `aeolian damper SCENE`, `aeolian wind-power`): a missing `[time]` table is not an error
    /// (the scene then gets a placeholder duration of 1 s, which those commands never use).
    pub fn from_toml_str_untimed(
        text: &str,
        file: &str,
        sets: &[(String, String)],
    ) -> Result<Scene, InputError> {
        Scene::from_text(text, file, sets, true)
    }

    fn from_text(
        text: &str,
        file: &str,
        sets: &[(String, String)],
        untimed: bool,
    ) -> Result<Scene, InputError> {
        let mut doc: toml::Table = text.parse().map_err(|e: toml::de::Error| InputError {
            file: file.into(),
            key: "(file)".into(),
            message: format!("not valid TOML{}: {}", toml_place(text, &e), e.message()),
        })?;
        for (path, value) in sets {
            set_path(&mut doc, path, parse_value(value)).map_err(|message| InputError {
                file: "--set".into(),
                key: path.clone(),
                message,
            })?;
        }
        if untimed && !doc.contains_key("time") {
            let mut time = toml::Table::new();
            time.insert("duration_s".into(), toml::Value::Float(1.0));
            doc.insert("time".into(), toml::Value::Table(time));
        }
        let from = if sets.is_empty() {
            file.to_string()
        } else {
            format!("{file} (with --set)")
        };
        Scene::from_table(doc, &from)
    }

    /// Resolves and validates a scene from a TOML table (after any overrides).
    pub fn from_table(doc: toml::Table, file: &str) -> Result<Scene, InputError> {
        let raw: RawScene =
            serde_path_to_error::deserialize(toml::Value::Table(doc)).map_err(|e| {
                let path = e.path().to_string();
                InputError {
                    file: file.into(),
                    key: if path == "." {
                        "(top level)".into()
                    } else {
                        path
                    },
                    message: first_line(&e.into_inner().to_string()),
                }
            })?;
        resolve(raw, file)
    }

    /// The frequency the run is about, Hz: f_st with wind, else the initial mode's, else the
    /// fundamental. It sets the default mesh, the damping law's frequency and the envelope windows.
    pub fn reference_frequency_hz(&self) -> f64 {
        reference_frequency(
            &self.wind,
            &self.initial,
            &self.conductor,
            self.span.tension_n,
            self.span.length_m,
        )
    }

    /// f_st if the scene has wind.
    pub fn strouhal_frequency_hz(&self) -> Option<f64> {
        self.wind.strouhal_frequency_hz(self.conductor.diameter_m)
    }

    /// Transverse wave speed c = √(T/m), m/s.
    pub fn wave_speed_mps(&self) -> f64 {
        (self.span.tension_n / self.conductor.mass_kg_per_m).sqrt()
    }

    /// The canonical JSON of the resolved scene (fixed key order): what a run id hashes.
    pub fn canonical_json(&self) -> String {
        serde_json::to_string(self).expect("a scene always serialises")
    }

    /// Reads back a resolved scene from its canonical JSON (a dataset's `scene_json` column). It is
    /// not validated again: it was validated when it was resolved.
    pub fn from_canonical_json(json: &str) -> Result<Scene, serde_json::Error> {
        serde_json::from_str(json)
    }
}

pub(crate) fn reference_frequency(
    wind: &Wind,
    initial: &Initial,
    c: &Conductor,
    t: f64,
    l: f64,
) -> f64 {
    let f1 = (t / c.mass_kg_per_m).sqrt() / (2.0 * l);
    if let Some(f_st) = wind.strouhal_frequency_hz(c.diameter_m) {
        return f_st;
    }
    match initial {
        Initial::Mode { mode, .. } => *mode as f64 * f1,
        _ => f1,
    }
}

/// Resolves every table in the order the later ones need the earlier (the step needs the mesh,
/// the mesh needs the wind).
fn resolve(raw: RawScene, file: &str) -> Result<Scene, InputError> {
    let ck = Check { file };
    let mut wind_table = raw.wind;
    let drag = sections::take_drag(&ck, &mut wind_table)?;
    wind::check_keys(&ck, &wind_table)?;
    self_damping::check_keys(&ck, &raw.self_damping)?;
    let cond = conductor::resolve(&ck, raw.conductor)?;
    let (span, shape) = sections::span(&ck, raw.span, &cond)?;
    let rt = ck.required("time", raw.time, "a [time] table with duration_s")?;
    let duration_s = ck.positive(
        "time.duration_s",
        ck.required("time.duration_s", rt.duration_s, "s, > 0")?,
    )?;
    let wind = wind::resolve(&ck, wind_table)?;
    let three_d = sections::three_d(&ck, shape, drag, raw.relaxation, &wind)?;
    let initial = initial::resolve(&ck, raw.initial, span.length_m, wind.speed_mps().is_some())?;
    let f_ref = reference_frequency(&wind, &initial, &cond, span.tension_n, span.length_m);
    let dampers: Vec<DamperSpec> = raw
        .dampers
        .into_iter()
        .enumerate()
        .map(|(i, d)| damper_spec::resolve(d, i, span.length_m, file))
        .collect::<Result<Vec<_>, _>>()?
        .concat();
    let positions: Vec<f64> = dampers.iter().map(|d| d.position_m).collect();
    let plane = three_d.is_none();
    let mesh = sections::mesh(
        &ck, raw.mesh, &span, &cond, f_ref, &initial, &positions, plane,
    )?;
    let model = axial::resolve(
        &ck,
        raw.model,
        &axial::SceneKind {
            three_d: three_d.is_some(),
            gravity: three_d.as_ref().is_some_and(|t| t.gravity),
            drag_coefficient: three_d.as_ref().map_or(0.0, |t| t.drag_coefficient),
            dampers: !dampers.is_empty(),
            wind: &wind,
            initial: &initial,
        },
        mesh.elements,
    )?;
    let tier = axial::tier_step(
        model.axial,
        mesh.element_length_m,
        &cond,
        span.tension_n,
        f_ref,
        &dampers
            .iter()
            .flat_map(|d| d.params.resonances_hz())
            .collect::<Vec<f64>>(),
    );
    let mut time = sections::time(&ck, &rt, duration_s, &mesh, &cond, &wind, &initial, &tier)?;
    let self_damping =
        self_damping::resolve(&ck, raw.self_damping, span.tension_n, cond.rated_strength_n)?;
    let ebm = ebm_settings::resolve(&ck, raw.ebm)?;
    // A default step is never refused: it also stays inside the dampers' own limits (a damper
    // stiffer than a coarse chain); a given `time.step_s` beyond them is refused below.
    if rt.step_s.is_none() {
        if let Some(limit) = sections::damper_step_limit_s(&dampers, f_ref) {
            if time.step_s >= limit {
                time.step_s = 0.8 * limit;
                sections::check_step_budget(&ck, &rt, duration_s, time.step_s)?;
            }
        }
    }
    sections::check_damper_steps(&ck, &dampers, time.step_s, f_ref)?;
    if let Some(m) = model.axial_cells {
        let most = axial::axial_cells_limit(
            span.length_m,
            cond.axial_wave_speed_mps(),
            mesh.elements,
            time.step_s,
        );
        if m > most {
            return Err(ck.err(
                "model.axial_cells",
                format!("{m} cells are too fine for the step {:e} s (the grid's highest axial mode must be resolved by it, Δa ≥ c_ax·Δt): allowed 1 ≤ axial_cells ≤ {most}", time.step_s),
            ));
        }
    }
    let output = sections::output(
        &ck,
        raw.output,
        &span,
        &time,
        rt.step_s.is_some(),
        three_d.is_some(),
    )?;
    let site = raw
        .site
        .map(|t| crate::model::site::Site::resolve(&ck, t))
        .transpose()?;
    Ok(Scene {
        conductor: cond,
        span,
        mesh,
        time,
        wind,
        self_damping,
        initial,
        output,
        dampers,
        ebm,
        three_d,
        model,
        site,
    })
}

/// Where a TOML syntax error is: ` at line L, column C (`the line`)`, so an error whose
/// message names no key (an integer beyond i64) still shows it.
pub(crate) fn toml_place(text: &str, e: &toml::de::Error) -> String {
    let Some(span) = e.span() else {
        return String::new();
    };
    let start = span.start.min(text.len());
    let before = &text[..start];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..start].chars().count() + 1;
    let src = text[line_start..].lines().next().unwrap_or("").trim();
    format!(" at line {line}, column {column} (`{src}`)")
}
