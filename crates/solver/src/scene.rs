//! The scene: one TOML file describes one run. Parsing (unknown keys are errors), `--set`
//! overrides by dotted path, defaults from physics.md, and validation with errors that name
//! the file, the key and the allowed range.

use crate::conductor::{self, Conductor};
use crate::damper_spec::{self, DamperSpec, RawDamper};
use crate::ebm::{DamperPowerForm, EbmSettings, WindPowerSource};
use serde::{Deserialize, Serialize};
use std::fmt;

/// A bad scene: which file, which key, what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file (or `--set`) the value came from.
    pub file: String,
    /// Dotted key, e.g. `wind.speed_mps`.
    pub key: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: `{}`: {}", self.file, self.key, self.message)
    }
}
impl std::error::Error for SceneError {}

// ---------------------------------------------------------------- raw (as written) ----------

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
    wind: RawWind,
    #[serde(default)]
    self_damping: RawSelfDamping,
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
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawRelaxation {
    tolerance: Option<f64>,
    max_steps: Option<i64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawConductor {
    preset: Option<String>,
    diameter_m: Option<f64>,
    mass_kg_per_m: Option<f64>,
    elastic_modulus_pa: Option<f64>,
    area_m2: Option<f64>,
    rated_strength_n: Option<f64>,
    outer_wire_diameter_m: Option<f64>,
    outer_wire_modulus_pa: Option<f64>,
    ei_min_n_m2: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpan {
    length_m: Option<f64>,
    tension_pct_rts: Option<f64>,
    tension_n: Option<f64>,
    gravity: Option<bool>,
    dimensions: Option<i64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    element_length_m: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTime {
    duration_s: Option<f64>,
    step_s: Option<f64>,
    #[serde(default)]
    stop_when_steady: bool,
    divergence_bound_diameters: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawWind {
    model: Option<String>,
    speed_mps: Option<f64>,
    strouhal: Option<f64>,
    air_density_kg_m3: Option<f64>,
    y1: Option<f64>,
    epsilon: Option<f64>,
    y2: Option<f64>,
    lift_coefficient: Option<f64>,
    lift_phase_rad: Option<f64>,
    band_q: Option<f64>,
    parameters: Option<String>,
    wake_epsilon: Option<f64>,
    coupling_a: Option<f64>,
    gamma: Option<f64>,
    wake_q_amplitude: Option<f64>,
    wake_seed: Option<i64>,
    drag_coefficient: Option<f64>,
    drag_start: Option<String>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSelfDamping {
    law: Option<String>,
    h_c: Option<f64>,
    k: Option<f64>,
    l: Option<f64>,
    m: Option<f64>,
    n: Option<f64>,
    x0_per_m: Option<f64>,
    ei_max_n_m2: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawEbm {
    wind_power: Option<String>,
    damper_power: Option<String>,
    turbulence_intensity: Option<f64>,
    frequency_hz: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    kind: Option<String>,
    force_n: Option<f64>,
    duration_s: Option<f64>,
    mode: Option<i64>,
    amplitude_m: Option<f64>,
    seed: Option<i64>,
    position_m: Option<f64>,
    width_m: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    probes_m: Option<Vec<f64>>,
    history_rate_hz: Option<f64>,
}

// ---------------------------------------------------------------- resolved ------------------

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
    /// Settings of the energy balance method (`aeolian ebm`, physics.md §5); the time-domain run
    /// ignores them. Left out of the canonical JSON when all default, so run ids do not change.
    #[serde(default, skip_serializing_if = "EbmSettings::is_default")]
    pub ebm: EbmSettings,
    /// The 3-D model's settings; `None` for a plane (2-D) scene, which runs the 2-D path and
    /// whose canonical JSON (and so its run id) is what it was before the 3-D path existed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub three_d: Option<ThreeD>,
}

/// Settings of the 3-D path (x along the span, y vertical with gravity along −y, z lateral
/// along the wind). Chosen when `span.gravity = true` or `span.dimensions = 3`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThreeD {
    /// Self-weight on (`span.gravity`). With it `span.tension_*` is the horizontal tension H of
    /// the static equilibrium (the everyday-stress convention).
    pub gravity: bool,
    /// Standard gravity g, m/s².
    pub gravity_mps2: f64,
    /// Drag coefficient C_D of the lateral drag F_z = ½ρU²D·C_D per length (paper eq. 21,
    /// physics.md §3.3); 0 without wind.
    pub drag_coefficient: f64,
    /// Whether the drag is in the static equilibrium the run starts from (`static`) or applied
    /// suddenly at t = 0 to the span at rest under its weight (`step`, the paper's start).
    pub drag_start: DragStart,
    /// Dynamic relaxation stops when the largest residual force on a particle is below this
    /// fraction of the largest static load on a particle.
    pub relaxation_tolerance: f64,
    /// Dynamic relaxation gives up (a failed run) after this many steps, all solves together.
    pub relaxation_max_steps: u64,
}

/// When the lateral drag starts acting (physics.md §3.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DragStart {
    /// Part of the static equilibrium: the run starts blown out, at rest.
    Static,
    /// A step at t = 0 on the span at rest under gravity only (what the paper's Example 3 does).
    Step,
}

impl ThreeD {
    /// Lateral drag per unit length of conductor, ½ρU²D·C_D (paper eq. 21), N/m.
    pub fn drag_n_per_m(&self, wind: &Wind, diameter_m: f64) -> f64 {
        match wind {
            Wind::Scanlan(p) => {
                0.5 * p.air_density_kg_m3
                    * p.speed_mps
                    * p.speed_mps
                    * diameter_m
                    * self.drag_coefficient
            }
            Wind::WakeOscillator(p) => {
                0.5 * p.air_density_kg_m3
                    * p.speed_mps
                    * p.speed_mps
                    * diameter_m
                    * self.drag_coefficient
            }
            Wind::None => 0.0,
        }
    }
}

/// The span between two pinned clamps at equal height.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Span {
    /// Span length L, m.
    pub length_m: f64,
    /// Conductor tension T, N.
    pub tension_n: f64,
    /// The same tension as % of the rated tensile strength.
    pub tension_pct_rts: f64,
}

/// The particle chain: `elements` equal bars of `element_length_m` (= L / elements).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    pub element_length_m: f64,
    pub elements: usize,
}

/// Time integration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Time {
    /// Simulated time, s.
    pub duration_s: f64,
    /// Time step Δt, s.
    pub step_s: f64,
    /// Explicit stability limit Δx/√(EA/m), s (physics.md §2).
    pub step_limit_s: f64,
    /// End the run once the amplitude is steady.
    pub stop_when_steady: bool,
    /// A run whose amplitude passes this many diameters is declared diverged.
    pub divergence_bound_diameters: f64,
}

/// Wind force model (an enum: one variant per model, each in `wind.rs`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum Wind {
    /// No wind: no wind code runs.
    None,
    /// Scanlan–Ehsan vortex-shedding force, paper eq. 1 as corrected in physics.md §3.1.
    Scanlan(ScanlanParams),
    /// Van der Pol wake oscillator coupled by the conductor's acceleration (Facchinetti, de Langre
    /// & Biolley 2004), physics.md §3.2.
    WakeOscillator(WakeParams),
}

impl Wind {
    /// Mean wind speed U if the model has one, m/s.
    pub fn speed_mps(&self) -> Option<f64> {
        match self {
            Wind::None => None,
            Wind::Scanlan(p) => Some(p.speed_mps),
            Wind::WakeOscillator(p) => Some(p.speed_mps),
        }
    }
    /// Strouhal frequency f_st = St·U/D if the model has wind, Hz (physics.md §0).
    pub fn strouhal_frequency_hz(&self, diameter_m: f64) -> Option<f64> {
        match self {
            Wind::None => None,
            Wind::Scanlan(p) => Some(p.strouhal_frequency_hz(diameter_m)),
            Wind::WakeOscillator(p) => Some(p.strouhal_frequency_hz(diameter_m)),
        }
    }
}

/// Named coefficient sets of the wake oscillator (physics.md §3.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeSet {
    /// Facchinetti et al. (2004): St = 0.2, ε = 0.3, A = 12, γ = 0.8, C_L0 = 0.3 (fitted mostly on
    /// water tests).
    Literature,
    /// The same with C_L0 = 0.84, our fit of the net power to the CIGRE wind-power curve
    /// (physics.md §3.2 [C]): a stand-in, not measured.
    CigreCalibrated,
}

impl WakeSet {
    /// The scene's spelling.
    pub fn name(self) -> &'static str {
        match self {
            WakeSet::Literature => "literature",
            WakeSet::CigreCalibrated => "cigre-calibrated",
        }
    }
    /// (St, ε, A, γ, C_L0) of the set (physics.md §3.2).
    pub fn coefficients(self) -> (f64, f64, f64, f64, f64) {
        match self {
            WakeSet::Literature => (0.2, 0.3, 12.0, 0.8, 0.3),
            WakeSet::CigreCalibrated => (0.2, 0.3, 12.0, 0.8, CIGRE_LIFT_COEFFICIENT),
        }
    }
}

/// C_L0 of the `cigre-calibrated` set: fitted so that the wake oscillator's net power matches the
/// CIGRE wind-power curve with γ = 0.8 (physics.md §3.2 [C]). A stand-in fit.
pub const CIGRE_LIFT_COEFFICIENT: f64 = 0.84;

/// Parameters of the wake oscillator, physics.md §3.2:
/// structure `m ÿ + (c_s + c_f) ẏ − T y'' = ¼ρU²D·C_L0·q`, c_f = γΩ_fρD²;
/// wake `q̈ + ε Ω_f (q² − 1) q̇ + Ω_f² q = (A/D) ÿ`, Ω_f = 2π St U/D.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WakeParams {
    /// Mean wind speed U, m/s.
    pub speed_mps: f64,
    /// Air density ρ, kg/m³.
    pub air_density_kg_m3: f64,
    /// The named set the coefficients below started from.
    pub parameters: WakeSet,
    /// Strouhal number St (Ω_f = 2π St U/D).
    pub strouhal: f64,
    /// Lift coefficient amplitude C_L0 of the fixed cylinder (the lift coefficient is ½C_L0·q).
    pub lift_coefficient: f64,
    /// Van der Pol coefficient ε of the wake equation.
    pub wake_epsilon: f64,
    /// Acceleration coupling coefficient A of the wake equation.
    pub coupling_a: f64,
    /// Fluid added-damping coefficient γ = C_D/(4π St): c_f = γ Ω_f ρ D².
    pub gamma: f64,
    /// Bound of the uniform random initial wake variable, |q| ≤ this.
    pub wake_q_amplitude: f64,
    /// Seed of the initial q (splitmix64, the generator of `initial.kind = "random"`).
    pub wake_seed: u64,
}

impl WakeParams {
    /// Strouhal frequency f_st = St·U/D, Hz.
    pub fn strouhal_frequency_hz(&self, diameter_m: f64) -> f64 {
        self.strouhal * self.speed_mps / diameter_m
    }
    /// The wake's own angular frequency Ω_f = 2π St U/D, rad/s.
    pub fn omega_f_rad_s(&self, diameter_m: f64) -> f64 {
        2.0 * std::f64::consts::PI * self.strouhal_frequency_hz(diameter_m)
    }
    /// The literature or CIGRE-calibrated set at wind speed U, ρ = 1.225 kg/m³, q within ±0.1, seed 7.
    pub fn from_set(set: WakeSet, speed_mps: f64) -> WakeParams {
        let (strouhal, wake_epsilon, coupling_a, gamma, lift_coefficient) = set.coefficients();
        WakeParams {
            speed_mps,
            air_density_kg_m3: 1.225,
            parameters: set,
            strouhal,
            lift_coefficient,
            wake_epsilon,
            coupling_a,
            gamma,
            wake_q_amplitude: 0.1,
            wake_seed: 7,
        }
    }
}

/// Parameters of the Scanlan-type force (½ρU²D convention), physics.md §3.1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScanlanParams {
    /// Mean wind speed U, m/s.
    pub speed_mps: f64,
    /// Strouhal number St (f_st = St·U/D).
    pub strouhal: f64,
    /// Air density ρ, kg/m³.
    pub air_density_kg_m3: f64,
    /// Aerodynamic (negative) damping coefficient Y1. Fitted to the CIGRE curve (physics.md §3.1).
    pub y1: f64,
    /// Self-limiting coefficient ε.
    pub epsilon: f64,
    /// Aerodynamic stiffness coefficient Y2 (usually 0).
    pub y2: f64,
    /// Lift coefficient C_L of the forced term (usually 0).
    pub lift_coefficient: f64,
    /// Phase φ of the forced term, rad.
    pub lift_phase_rad: f64,
    /// Quality factor of the band-pass the Y1 term acts on; 0 = the paper's literal form.
    pub band_q: f64,
}

/// Y1 and ε of the band-limited Scanlan force fitted to the CIGRE wind-power curve in the ½ρU²D
/// convention (physics.md §3.1 [C]): the defaults, and a stand-in fit.
pub const SCANLAN_FITTED_Y1: f64 = 2.26;
pub const SCANLAN_FITTED_EPSILON: f64 = 5.45;

impl ScanlanParams {
    /// Strouhal frequency f_st = St·U/D, Hz.
    pub fn strouhal_frequency_hz(&self, diameter_m: f64) -> f64 {
        self.strouhal * self.speed_mps / diameter_m
    }
    /// The `stand_ins` line when Y1 and ε are the fitted defaults.
    pub fn stand_in(&self) -> Option<String> {
        (self.y1 == SCANLAN_FITTED_Y1 && self.epsilon == SCANLAN_FITTED_EPSILON).then(|| {
            "wind.y1, wind.epsilon: fitted to the CIGRE wind-power curve, not measured (physics.md §3.1)"
                .to_string()
        })
    }
}

/// Conductor self-damping law (physics.md §4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "kebab-case")]
pub enum SelfDamping {
    None,
    /// The paper's law P = (π/2) H_c y0² f⁴ T^−1.5 m^1.5 (eq. 2), in its span-consistent form §4.1.
    Paper {
        h_c: f64,
    },
    /// Power law P = k·y^l·f^m/(T/1 kN)^n, W/m (§4.2).
    Power {
        k: f64,
        l: f64,
        m: f64,
        n: f64,
    },
    /// Foti & Martinelli 2018, micro- and gross-slip (§4.3): `x0_per_m` the slip-onset curvature
    /// (1/m), `ei_max_n_m2` the full-stick bending stiffness EImax (N·m²).
    Foti {
        x0_per_m: f64,
        ei_max_n_m2: f64,
    },
}

/// How the chain is set in motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Initial {
    /// The paper's: `force_n` on every particle for `duration_s` (physics.md §2).
    Impulse { force_n: f64, duration_s: f64 },
    /// Sine mode shape n with zero-to-peak `amplitude_m`, at rest.
    Mode { mode: usize, amplitude_m: f64 },
    /// Uniform random displacements in ±`amplitude_m`, at rest; deterministic in `seed`.
    Random { amplitude_m: f64, seed: u64 },
    /// A Gaussian bump of 1/e half-width `width_m` centred at `position_m`, travelling toward +x.
    Pulse {
        position_m: f64,
        width_m: f64,
        amplitude_m: f64,
    },
}

/// What is recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Output {
    /// Positions along the span of the recorded histories, m.
    pub probes_m: Vec<f64>,
    /// Sample rate of the recorded histories, Hz.
    pub history_rate_hz: f64,
}

impl Scene {
    /// The `stand_ins` lines of the scene's dampers: one per surrogate parameter set placed
    /// (a mirrored copy is not listed again), physics.md §6.
    pub fn damper_stand_ins(&self) -> Vec<String> {
        self.dampers
            .iter()
            .filter(|d| d.params.surrogate && !d.mirrored)
            .map(|d| {
                format!(
                    "dampers {}: surrogate parameter set, not the manufacturer's data (physics.md §6)",
                    d.kind
                )
            })
            .collect()
    }

    /// Parses a scene from TOML text, applies `--set` overrides, resolves and validates it.
    /// `file` names the source in errors.
    pub fn from_toml_str(
        text: &str,
        file: &str,
        sets: &[(String, String)],
    ) -> Result<Scene, SceneError> {
        let mut doc: toml::Table = text.parse().map_err(|e: toml::de::Error| SceneError {
            file: file.into(),
            key: "(file)".into(),
            message: format!("not valid TOML: {}", e.message()),
        })?;
        for (path, value) in sets {
            set_path(&mut doc, path, parse_value(value)).map_err(|message| SceneError {
                file: "--set".into(),
                key: path.clone(),
                message,
            })?;
        }
        let from = if sets.is_empty() {
            file.to_string()
        } else {
            format!("{file} (with --set)")
        };
        Scene::from_table(doc, &from)
    }

    /// Resolves and validates a scene from a TOML table (after any overrides).
    pub fn from_table(doc: toml::Table, file: &str) -> Result<Scene, SceneError> {
        let raw: RawScene =
            serde_path_to_error::deserialize(toml::Value::Table(doc)).map_err(|e| {
                let path = e.path().to_string();
                SceneError {
                    file: file.into(),
                    key: if path == "." {
                        "(top level)".into()
                    } else {
                        path
                    },
                    // toml appends "in `path`" and a blank line: the key is already named.
                    message: e
                        .into_inner()
                        .to_string()
                        .lines()
                        .next()
                        .unwrap_or_default()
                        .to_string(),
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

fn reference_frequency(wind: &Wind, initial: &Initial, c: &Conductor, t: f64, l: f64) -> f64 {
    let f1 = (t / c.mass_kg_per_m).sqrt() / (2.0 * l);
    if let Some(f_st) = wind.strouhal_frequency_hz(c.diameter_m) {
        return f_st;
    }
    match initial {
        Initial::Mode { mode, .. } => *mode as f64 * f1,
        _ => f1,
    }
}

/// Parses a `--set` value: any TOML value (`3`, `2.5`, `true`, `"FR-3"`, `[1.0, 2.0]`); a bare word
/// that is not TOML is taken as a string.
pub fn parse_value(text: &str) -> toml::Value {
    match format!("v = {text}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.into())),
        Err(_) => toml::Value::String(text.into()),
    }
}

/// Sets a dotted key in a scene document, creating tables on the way. A segment that names an
/// array of tables (`dampers.position_m`) sets the key in every element, creating one element if
/// the array is empty or absent. Whether the key exists is checked when the scene is resolved.
pub fn set_path(doc: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("a key path is dot-separated names, e.g. `wind.speed_mps`".into());
    }
    set_in(doc, &parts, value)
}

fn set_in(t: &mut toml::Table, parts: &[&str], value: toml::Value) -> Result<(), String> {
    let (head, rest) = (parts[0], &parts[1..]);
    if rest.is_empty() {
        t.insert(head.to_string(), value);
        return Ok(());
    }
    let array_key = head == "dampers";
    let entry = t.entry(head.to_string()).or_insert_with(|| {
        if array_key {
            toml::Value::Array(vec![])
        } else {
            toml::Value::Table(toml::Table::new())
        }
    });
    match entry {
        toml::Value::Table(inner) => set_in(inner, rest, value),
        toml::Value::Array(items) => {
            if items.is_empty() {
                items.push(toml::Value::Table(toml::Table::new()));
            }
            for item in items.iter_mut() {
                match item {
                    toml::Value::Table(inner) => set_in(inner, rest, value.clone())?,
                    _ => return Err(format!("`{head}` is not an array of tables")),
                }
            }
            Ok(())
        }
        _ => Err(format!("`{head}` is a value, not a table")),
    }
}

// ---------------------------------------------------------------- validation ----------------

struct Check<'a> {
    file: &'a str,
}

impl Check<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> SceneError {
        SceneError {
            file: self.file.into(),
            key: key.into(),
            message: message.into(),
        }
    }
    fn finite(&self, key: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(key, format!("{v} is not a finite number")))
        }
    }
    fn positive(&self, key: &str, v: f64) -> Result<f64, SceneError> {
        if self.finite(key, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("{v} is not allowed: must be > 0")))
        }
    }
    fn non_negative(&self, key: &str, v: f64) -> Result<f64, SceneError> {
        if self.finite(key, v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("{v} is not allowed: must be ≥ 0")))
        }
    }
    fn range(&self, key: &str, v: f64, lo: f64, hi: f64, what: &str) -> Result<f64, SceneError> {
        if self.finite(key, v)? > lo && v < hi {
            Ok(v)
        } else {
            Err(self.err(key, format!("{v} is out of range: allowed {what}")))
        }
    }
    fn required<T>(&self, key: &str, v: Option<T>, hint: &str) -> Result<T, SceneError> {
        v.ok_or_else(|| self.err(key, format!("is required ({hint})")))
    }
}

fn resolve(raw: RawScene, file: &str) -> Result<Scene, SceneError> {
    let ck = Check { file };

    // Conductor: preset, then explicit overrides.
    let rc = raw.conductor;
    let preset_name = rc.preset.unwrap_or_else(|| "LGJ-500/45-paper".to_string());
    let mut cond = conductor::preset(&preset_name).ok_or_else(|| {
        ck.err(
            "conductor.preset",
            format!(
                "unknown preset \"{preset_name}\"; known: {}",
                conductor::PRESET_NAMES.join(", ")
            ),
        )
    })?;
    if let Some(v) = rc.diameter_m {
        cond.diameter_m = ck.positive("conductor.diameter_m", v)?;
    }
    if let Some(v) = rc.mass_kg_per_m {
        cond.mass_kg_per_m = ck.positive("conductor.mass_kg_per_m", v)?;
    }
    if let Some(v) = rc.elastic_modulus_pa {
        cond.elastic_modulus_pa = ck.positive("conductor.elastic_modulus_pa", v)?;
    }
    if let Some(v) = rc.area_m2 {
        cond.area_m2 = ck.positive("conductor.area_m2", v)?;
    }
    if let Some(v) = rc.rated_strength_n {
        cond.rated_strength_n = ck.positive("conductor.rated_strength_n", v)?;
    }
    if let Some(v) = rc.outer_wire_diameter_m {
        cond.outer_wire_diameter_m = ck.positive("conductor.outer_wire_diameter_m", v)?;
    }
    if let Some(v) = rc.outer_wire_modulus_pa {
        cond.outer_wire_modulus_pa = ck.positive("conductor.outer_wire_modulus_pa", v)?;
    }
    if let Some(v) = rc.ei_min_n_m2 {
        cond.ei_min_n_m2 = ck.positive("conductor.ei_min_n_m2", v)?;
    }

    // Span.
    let rs = ck.required(
        "span",
        raw.span,
        "a [span] table with length_m and a tension",
    )?;
    let length_m = ck.positive(
        "span.length_m",
        ck.required("span.length_m", rs.length_m, "m, > 0")?,
    )?;
    let rts = cond.rated_strength_n;
    let (tension_n, tension_pct_rts) = match (rs.tension_n, rs.tension_pct_rts) {
        (Some(_), Some(_)) => {
            return Err(ck.err(
                "span.tension_n",
                "give exactly one of `span.tension_n` and `span.tension_pct_rts`, not both",
            ))
        }
        (None, None) => {
            return Err(ck.err(
                "span.tension_pct_rts",
                "is required: give `span.tension_pct_rts` (0 < % ≤ 100) or `span.tension_n`",
            ))
        }
        (Some(t), None) => {
            let t = ck.positive("span.tension_n", t)?;
            if t > rts {
                return Err(ck.err(
                    "span.tension_n",
                    format!(
                        "{t} N is above the rated strength {rts} N: allowed 0 < tension_n ≤ {rts}"
                    ),
                ));
            }
            (t, 100.0 * t / rts)
        }
        (None, Some(p)) => {
            let p = ck.positive("span.tension_pct_rts", p)?;
            if p > 100.0 {
                return Err(ck.err(
                    "span.tension_pct_rts",
                    format!("{p} % is above the rated strength: allowed 0 < tension_pct_rts ≤ 100"),
                ));
            }
            (p / 100.0 * rts, p)
        }
    };

    let gravity = rs.gravity.unwrap_or(false);
    let dimensions = match rs.dimensions {
        None => {
            if gravity {
                3
            } else {
                2
            }
        }
        Some(d @ (2 | 3)) => d,
        Some(d) => {
            return Err(ck.err(
                "span.dimensions",
                format!("{d} is not allowed: 2 (the plane problem) or 3"),
            ))
        }
    };
    if gravity && dimensions == 2 {
        return Err(ck.err(
            "span.dimensions",
            "2 is not allowed with `span.gravity = true`: gravity needs the 3-D path (dimensions = 3)",
        ));
    }

    // Time (the step needs the mesh, the mesh needs the wind; parse in that order).
    let rt = ck.required("time", raw.time, "a [time] table with duration_s")?;
    let duration_s = ck.positive(
        "time.duration_s",
        ck.required("time.duration_s", rt.duration_s, "s, > 0")?,
    )?;

    let (drag_coefficient, drag_start) = (raw.wind.drag_coefficient, raw.wind.drag_start.clone());
    let wind = resolve_wind(&ck, raw.wind, &cond)?;
    let three_d = if dimensions == 3 {
        let drag_coefficient =
            ck.non_negative("wind.drag_coefficient", drag_coefficient.unwrap_or(1.0))?;
        if drag_coefficient > 10.0 {
            return Err(ck.err(
                "wind.drag_coefficient",
                format!("{drag_coefficient} is out of range: allowed 0 ≤ drag_coefficient ≤ 10"),
            ));
        }
        let drag_start = match drag_start.as_deref().unwrap_or("static") {
            "static" => DragStart::Static,
            "step" => DragStart::Step,
            other => {
                return Err(ck.err(
                    "wind.drag_start",
                    format!("unknown value \"{other}\"; known: static, step"),
                ))
            }
        };
        let tol = raw.relaxation.tolerance.unwrap_or(1e-6);
        if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
            return Err(ck.err(
                "relaxation.tolerance",
                format!("{tol} is out of range: allowed 0 < tolerance < 1"),
            ));
        }
        let max_steps = raw.relaxation.max_steps.unwrap_or(5_000_000);
        if !(1..=1_000_000_000).contains(&max_steps) {
            return Err(ck.err(
                "relaxation.max_steps",
                format!("{max_steps} is out of range: allowed 1 ≤ max_steps ≤ 1e9"),
            ));
        }
        Some(ThreeD {
            gravity,
            gravity_mps2: 9.80665,
            drag_coefficient: if matches!(wind, Wind::None) {
                0.0
            } else {
                drag_coefficient
            },
            drag_start,
            relaxation_tolerance: tol,
            relaxation_max_steps: max_steps as u64,
        })
    } else {
        for (key, given) in [
            ("wind.drag_coefficient", drag_coefficient.is_some()),
            ("wind.drag_start", drag_start.is_some()),
            ("relaxation.tolerance", raw.relaxation.tolerance.is_some()),
            ("relaxation.max_steps", raw.relaxation.max_steps.is_some()),
        ] {
            if given {
                return Err(ck.err(
                    key,
                    "has no effect on a plane (2-D) scene: set `span.dimensions = 3` (or `span.gravity = true`) for the 3-D path",
                ));
            }
        }
        None
    };
    let initial = resolve_initial(&ck, raw.initial, length_m)?;

    // Mesh: default Δx ≤ λ(f_ref)/20 (physics.md §2).
    let f_ref = reference_frequency(&wind, &initial, &cond, tension_n, length_m);
    let c = (tension_n / cond.mass_kg_per_m).sqrt();
    let dx_wanted = match raw.mesh.element_length_m {
        Some(v) => ck.positive("mesh.element_length_m", v)?,
        None => c / f_ref / 20.0,
    };
    let elements = if raw.mesh.element_length_m.is_some() {
        (length_m / dx_wanted).round() as usize
    } else {
        ((length_m / dx_wanted).ceil() as usize).max(4)
    };
    if (length_m / dx_wanted) > 1.0e6 {
        return Err(ck.err("mesh.element_length_m", format!("{dx_wanted:e} m gives more than 1e6 elements on {length_m} m: allowed element_length_m ≥ {:e}", length_m / 1.0e6)));
    }
    if elements < 4 {
        return Err(ck.err("mesh.element_length_m", format!("{dx_wanted} m gives {elements} elements on {length_m} m: at least 4 are needed (allowed 0 < element_length_m ≤ {})", length_m / 4.0)));
    }
    let dx = length_m / elements as f64;
    if let Initial::Mode { mode, .. } = initial {
        if mode >= elements {
            return Err(ck.err(
                "initial.mode",
                format!(
                    "mode {mode} does not exist on {elements} elements: allowed 1 ≤ mode ≤ {}",
                    elements - 1
                ),
            ));
        }
    }

    let step_limit_s = dx / cond.axial_wave_speed_mps();
    let step_s = match rt.step_s {
        Some(v) => {
            let v = ck.positive("time.step_s", v)?;
            if v > step_limit_s {
                return Err(ck.err("time.step_s", format!("{v:e} s is above the stability limit Δx/√(EA/m) = {step_limit_s:e} s (Δx = {dx} m): allowed 0 < step_s ≤ {step_limit_s:e}")));
            }
            v
        }
        None => 0.8 * step_limit_s,
    };
    if let Wind::WakeOscillator(p) = &wind {
        // The wake equation is integrated by the same explicit central difference: it needs
        // Ω_f·Δt well inside its limit 2, and ε·Ω_f·Δt < 2 for the van der Pol term (physics.md §3.2).
        let w_dt = p.omega_f_rad_s(cond.diameter_m) * step_s * p.wake_epsilon.max(1.0);
        if w_dt > 0.5 {
            let key = if rt.step_s.is_some() {
                "time.step_s"
            } else {
                "wind.speed_mps"
            };
            return Err(ck.err(key, format!("{step_s:e} s is too long for the wake oscillator at Ω_f = {:.1} rad/s: allowed Ω_f·max(1, ε)·Δt ≤ 0.5, i.e. step_s ≤ {:e}", p.omega_f_rad_s(cond.diameter_m), step_s * 0.5 / w_dt)));
        }
    }
    if duration_s / step_s > 1.0e11 {
        let key = if rt.step_s.is_some() {
            "time.step_s"
        } else {
            "time.duration_s"
        };
        return Err(ck.err(key, format!("`time.duration_s` = {duration_s} s at `time.step_s` = {step_s:e} s is more than 1e11 steps: allowed duration_s/step_s ≤ 1e11")));
    }
    let divergence_bound_diameters = ck.positive(
        "time.divergence_bound_diameters",
        rt.divergence_bound_diameters.unwrap_or(10.0),
    )?;
    if let Initial::Impulse { duration_s: d, .. } = initial {
        if d > duration_s {
            return Err(ck.err(
                "initial.duration_s",
                format!("{d} s is longer than the run ({duration_s} s)"),
            ));
        }
    }

    let self_damping = resolve_damping(&ck, raw.self_damping, tension_n, rts)?;
    let ebm = resolve_ebm(&ck, raw.ebm)?;

    // Output.
    let probes_m = raw.output.probes_m.unwrap_or_else(|| vec![length_m / 2.0]);
    for (i, &p) in probes_m.iter().enumerate() {
        if !(p.is_finite() && (0.0..=length_m).contains(&p)) {
            return Err(ck.err(
                &format!("output.probes_m[{i}]"),
                format!("{p} m is off the span: allowed 0 ≤ probe ≤ {length_m}"),
            ));
        }
    }
    let nyquist_rate = 1.0 / step_s;
    let history_rate_hz = raw
        .output
        .history_rate_hz
        .unwrap_or(500.0f64.min(nyquist_rate));
    if !(history_rate_hz.is_finite() && history_rate_hz > 0.0 && history_rate_hz <= nyquist_rate) {
        return Err(ck.err("output.history_rate_hz", format!("{history_rate_hz} Hz is not allowed: 0 < history_rate_hz ≤ 1/step_s = {nyquist_rate:.1}")));
    }

    let samples = duration_s * history_rate_hz.min(1.0 / step_s);
    if samples > 5.0e7 {
        return Err(ck.err("output.history_rate_hz", format!("{history_rate_hz} Hz over {duration_s} s is {samples:.2e} samples per probe: allowed at most 5e7 (lower the rate)")));
    }
    let dampers: Vec<DamperSpec> = raw
        .dampers
        .into_iter()
        .enumerate()
        .map(|(i, d)| damper_spec::resolve(d, i, length_m, file))
        .collect::<Result<Vec<_>, _>>()?
        .concat();

    // A damper whose own modes the step cannot follow is refused before the run.
    for (i, d) in dampers.iter().enumerate() {
        let beta = d
            .params
            .sides
            .iter()
            .map(|s| s.loss_factor)
            .fold(0.0, f64::max)
            / (2.0 * std::f64::consts::PI * f_ref);
        let limit = d.params.stable_step_limit_s(beta);
        if step_s >= limit {
            return Err(ck.err(
                "time.step_s",
                format!("{step_s:e} s is above the stability limit {limit:e} s of damper {i} ({} at {} m; highest clamp-held frequency {:.1} Hz)", d.kind, d.position_m, d.params.max_resonance_hz()),
            ));
        }
    }

    Ok(Scene {
        conductor: cond,
        span: Span {
            length_m,
            tension_n,
            tension_pct_rts,
        },
        mesh: Mesh {
            element_length_m: dx,
            elements,
        },
        time: Time {
            duration_s,
            step_s,
            step_limit_s,
            stop_when_steady: rt.stop_when_steady,
            divergence_bound_diameters,
        },
        wind,
        self_damping,
        initial,
        output: Output {
            probes_m,
            history_rate_hz,
        },
        dampers,
        ebm,
        three_d,
    })
}

fn resolve_wind(ck: &Check, w: RawWind, cond: &Conductor) -> Result<Wind, SceneError> {
    let model = w.model.as_deref().unwrap_or(if w.speed_mps.is_some() {
        "scanlan"
    } else {
        "none"
    });
    let _ = cond;
    // Keys that belong to one model only: giving them to another is an error, not silently ignored.
    let scanlan_only = [
        ("wind.y1", w.y1.is_some()),
        ("wind.epsilon", w.epsilon.is_some()),
        ("wind.y2", w.y2.is_some()),
        ("wind.lift_phase_rad", w.lift_phase_rad.is_some()),
        ("wind.band_q", w.band_q.is_some()),
    ];
    let wake_only = [
        ("wind.parameters", w.parameters.is_some()),
        ("wind.wake_epsilon", w.wake_epsilon.is_some()),
        ("wind.coupling_a", w.coupling_a.is_some()),
        ("wind.gamma", w.gamma.is_some()),
        ("wind.wake_q_amplitude", w.wake_q_amplitude.is_some()),
        ("wind.wake_seed", w.wake_seed.is_some()),
    ];
    let refuse = |keys: &[(&str, bool)], belongs: &str| -> Result<(), SceneError> {
        match keys.iter().find(|k| k.1) {
            Some((key, _)) => Err(ck.err(
                key,
                format!("applies to `wind.model = \"{belongs}\"` only, not to \"{model}\""),
            )),
            None => Ok(()),
        }
    };
    let speed = |w: &RawWind| -> Result<f64, SceneError> {
        ck.range(
            "wind.speed_mps",
            ck.required("wind.speed_mps", w.speed_mps, "m/s, 0 < U < 40")?,
            0.0,
            40.0,
            "0 < speed_mps < 40 m/s",
        )
    };
    match model {
        "none" => Ok(Wind::None),
        "scanlan" => {
            refuse(&wake_only, "wake-oscillator")?;
            let speed_mps = speed(&w)?;
            let p = ScanlanParams {
                speed_mps,
                strouhal: ck.range(
                    "wind.strouhal",
                    w.strouhal.unwrap_or(0.2),
                    0.0,
                    1.0,
                    "0 < strouhal < 1",
                )?,
                air_density_kg_m3: ck.positive(
                    "wind.air_density_kg_m3",
                    w.air_density_kg_m3.unwrap_or(1.225),
                )?,
                y1: ck.finite("wind.y1", w.y1.unwrap_or(SCANLAN_FITTED_Y1))?,
                epsilon: ck
                    .non_negative("wind.epsilon", w.epsilon.unwrap_or(SCANLAN_FITTED_EPSILON))?,
                y2: ck.finite("wind.y2", w.y2.unwrap_or(0.0))?,
                lift_coefficient: ck
                    .finite("wind.lift_coefficient", w.lift_coefficient.unwrap_or(0.0))?,
                lift_phase_rad: ck
                    .finite("wind.lift_phase_rad", w.lift_phase_rad.unwrap_or(0.0))?,
                band_q: ck.non_negative("wind.band_q", w.band_q.unwrap_or(7.0))?,
            };
            if p.band_q > 0.0 && p.band_q < 0.5 {
                return Err(ck.err(
                    "wind.band_q",
                    format!(
                        "{} is not allowed: 0 (the paper's literal form) or 0.5 ≤ band_q ≤ 1000",
                        p.band_q
                    ),
                ));
            }
            if p.band_q > 1000.0 {
                return Err(ck.err(
                    "wind.band_q",
                    format!(
                        "{} is not allowed: 0 (the paper's literal form) or 0.5 ≤ band_q ≤ 1000",
                        p.band_q
                    ),
                ));
            }
            Ok(Wind::Scanlan(p))
        }
        "wake-oscillator" => {
            refuse(&scanlan_only, "scanlan")?;
            let speed_mps = speed(&w)?;
            let set = match w.parameters.as_deref().unwrap_or("literature") {
                "literature" => WakeSet::Literature,
                "cigre-calibrated" => WakeSet::CigreCalibrated,
                other => {
                    return Err(ck.err(
                        "wind.parameters",
                        format!(
                            "unknown parameter set \"{other}\"; known: literature, cigre-calibrated"
                        ),
                    ))
                }
            };
            let mut p = WakeParams::from_set(set, speed_mps);
            // Each coefficient of the set can be overridden by its own key (physics.md §3.2).
            let within = |key: &str, v: Option<f64>, default: f64, lo: f64, hi: f64| {
                let v = v.unwrap_or(default);
                if ck.finite(key, v)? >= lo && v <= hi {
                    Ok(v)
                } else {
                    Err(ck.err(
                        key,
                        format!("{v} is out of range: allowed {lo} ≤ {} ≤ {hi}", &key[5..]),
                    ))
                }
            };
            p.strouhal = ck.range(
                "wind.strouhal",
                w.strouhal.unwrap_or(p.strouhal),
                0.0,
                1.0,
                "0 < strouhal < 1",
            )?;
            p.air_density_kg_m3 = ck.positive(
                "wind.air_density_kg_m3",
                w.air_density_kg_m3.unwrap_or(p.air_density_kg_m3),
            )?;
            p.lift_coefficient = within(
                "wind.lift_coefficient",
                w.lift_coefficient,
                p.lift_coefficient,
                0.0,
                5.0,
            )?;
            p.wake_epsilon = ck.range(
                "wind.wake_epsilon",
                w.wake_epsilon.unwrap_or(p.wake_epsilon),
                0.0,
                10.0,
                "0 < wake_epsilon < 10 (the van der Pol term must be self-excited)",
            )?;
            p.coupling_a = within("wind.coupling_a", w.coupling_a, p.coupling_a, 0.0, 100.0)?;
            p.gamma = within("wind.gamma", w.gamma, p.gamma, 0.0, 10.0)?;
            p.wake_q_amplitude = ck.range(
                "wind.wake_q_amplitude",
                w.wake_q_amplitude.unwrap_or(p.wake_q_amplitude),
                0.0,
                2.0,
                "0 < wake_q_amplitude < 2",
            )?;
            let seed = w.wake_seed.unwrap_or(p.wake_seed as i64);
            if seed < 0 {
                return Err(ck.err(
                    "wind.wake_seed",
                    format!("{seed} is not allowed: wake_seed ≥ 0"),
                ));
            }
            p.wake_seed = seed as u64;
            Ok(Wind::WakeOscillator(p))
        }
        other => Err(ck.err(
            "wind.model",
            format!("unknown model \"{other}\"; known: scanlan, wake-oscillator, none"),
        )),
    }
}

fn resolve_damping(
    ck: &Check,
    d: RawSelfDamping,
    tension_n: f64,
    rated_strength_n: f64,
) -> Result<SelfDamping, SceneError> {
    let law = d.law.as_deref().unwrap_or("paper");
    // The Foti law's keys under another law are an error, not silently ignored.
    for (key, given) in [
        ("self_damping.x0_per_m", d.x0_per_m.is_some()),
        ("self_damping.ei_max_n_m2", d.ei_max_n_m2.is_some()),
    ] {
        if given && law != "foti" {
            return Err(ck.err(key, format!("belongs to law = \"foti\", not \"{law}\"")));
        }
    }
    match law {
        "none" => Ok(SelfDamping::None),
        "paper" => Ok(SelfDamping::Paper {
            h_c: ck.non_negative("self_damping.h_c", d.h_c.unwrap_or(1000.0))?,
        }),
        "power" => {
            // Exponents default to Noiseux 1991 (physics.md §4.2); k is conductor-specific.
            let k = ck.non_negative(
                "self_damping.k",
                ck.required(
                    "self_damping.k",
                    d.k,
                    "W/m, ≥ 0, the conductor's measured coefficient",
                )?,
            )?;
            Ok(SelfDamping::Power {
                k,
                l: ck.range(
                    "self_damping.l",
                    d.l.unwrap_or(2.44),
                    0.0,
                    10.0,
                    "0 < l < 10",
                )?,
                m: ck.range(
                    "self_damping.m",
                    d.m.unwrap_or(5.63),
                    0.0,
                    10.0,
                    "0 < m < 10",
                )?,
                n: ck.range(
                    "self_damping.n",
                    d.n.unwrap_or(2.76),
                    -10.0,
                    10.0,
                    "−10 < n < 10",
                )?,
            })
        }
        "foti" => Ok(SelfDamping::Foti {
            x0_per_m: ck.positive(
                "self_damping.x0_per_m",
                d.x0_per_m.unwrap_or_else(|| {
                    crate::damping::foti_default_x0_per_m(tension_n, rated_strength_n)
                }),
            )?,
            ei_max_n_m2: ck.positive(
                "self_damping.ei_max_n_m2",
                d.ei_max_n_m2
                    .unwrap_or(crate::damping::FOTI_DEFAULT_EI_MAX_N_M2),
            )?,
        }),
        other => Err(ck.err(
            "self_damping.law",
            format!("unknown law \"{other}\"; known: paper, power, foti, none"),
        )),
    }
}

fn resolve_ebm(ck: &Check, r: RawEbm) -> Result<EbmSettings, SceneError> {
    let wind_power = match r.wind_power.as_deref().unwrap_or("cigre") {
        "cigre" => WindPowerSource::Cigre,
        "scene" => WindPowerSource::Scene,
        other => {
            return Err(ck.err(
                "ebm.wind_power",
                format!("unknown source \"{other}\"; known: cigre, scene"),
            ))
        }
    };
    let damper_power = match r.damper_power.as_deref().unwrap_or("wave") {
        "wave" => DamperPowerForm::Wave,
        "simple" => DamperPowerForm::Simple,
        other => {
            return Err(ck.err(
                "ebm.damper_power",
                format!("unknown form \"{other}\"; known: wave, simple"),
            ))
        }
    };
    let turbulence_intensity = r.turbulence_intensity.unwrap_or(0.0);
    if !(turbulence_intensity.is_finite() && (0.0..=1.0).contains(&turbulence_intensity)) {
        return Err(ck.err(
            "ebm.turbulence_intensity",
            format!("{turbulence_intensity} is out of range: allowed 0 ≤ turbulence_intensity ≤ 1"),
        ));
    }
    let frequency_hz = match r.frequency_hz {
        Some(f) => Some(ck.positive("ebm.frequency_hz", f)?),
        None => None,
    };
    Ok(EbmSettings {
        wind_power,
        damper_power,
        turbulence_intensity,
        frequency_hz,
    })
}

fn resolve_initial(ck: &Check, r: RawInitial, length_m: f64) -> Result<Initial, SceneError> {
    match r.kind.as_deref().unwrap_or("impulse") {
        "impulse" => Ok(Initial::Impulse {
            force_n: ck.finite("initial.force_n", r.force_n.unwrap_or(100.0))?,
            duration_s: ck.positive("initial.duration_s", r.duration_s.unwrap_or(1.0e-4))?,
        }),
        "mode" => {
            let mode = ck.required("initial.mode", r.mode, "mode number ≥ 1")?;
            if mode < 1 {
                return Err(ck.err("initial.mode", format!("{mode} is not allowed: mode ≥ 1")));
            }
            Ok(Initial::Mode {
                mode: mode as usize,
                amplitude_m: ck.positive("initial.amplitude_m", r.amplitude_m.unwrap_or(1.0e-3))?,
            })
        }
        "random" => {
            let seed = r.seed.unwrap_or(7);
            if seed < 0 {
                return Err(ck.err("initial.seed", format!("{seed} is not allowed: seed ≥ 0")));
            }
            Ok(Initial::Random {
                amplitude_m: ck.positive("initial.amplitude_m", r.amplitude_m.unwrap_or(1.0e-3))?,
                seed: seed as u64,
            })
        }
        "pulse" => {
            let position_m = ck.required("initial.position_m", r.position_m, "m along the span")?;
            if !(position_m > 0.0 && position_m < length_m) {
                return Err(ck.err(
                    "initial.position_m",
                    format!("{position_m} m is off the span: allowed 0 < position_m < {length_m}"),
                ));
            }
            Ok(Initial::Pulse {
                position_m,
                width_m: ck.positive("initial.width_m", r.width_m.unwrap_or(length_m / 30.0))?,
                amplitude_m: ck.positive("initial.amplitude_m", r.amplitude_m.unwrap_or(1.0e-3))?,
            })
        }
        other => Err(ck.err(
            "initial.kind",
            format!("unknown kind \"{other}\"; known: impulse, mode, random, pulse"),
        )),
    }
}
