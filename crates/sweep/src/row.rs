//! One row of the runs table, made from a planned run and its outcome.

use crate::plan::{AxisColumn, Planned};
use aeolian_solver::ProbeHistory;
use aeolian_solver::{Outcome, Scene, Status};

/// Names of the standard runs columns, in order (axis columns, `scene_json` and `outcome_json`
/// follow). An axis whose column name is one of these gets no column of its own.
pub const STANDARD_COLUMNS: &[&str] = &[
    "run_id",
    "status",
    "error",
    "grid",
    "wind_speed_mps",
    "strouhal_frequency_hz",
    "span_length_m",
    "tension_pct_rts",
    "tension_n",
    "damper_type",
    "damper_position_m",
    "damper_count",
    "damper_mirror",
    "surrogate",
    "amplitude_max_m",
    "amplitude_max_position_m",
    "amplitude_midspan_m",
    "amplitude_max_broadband_m",
    "amplitude_probes_m",
    "amplitude_at_dampers_m",
    "frequency_hz",
    "steady",
    "steady_time_s",
    "time_s",
    "dt_s",
    "element_length_m",
    "elements",
    "particles",
    "steps",
    "wind_power_w",
    "self_damping_power_w",
    "damper_power_w",
    "energy_balance_error",
    "bending_amplitude_pp_m",
    "bending_strain_pp",
    "bending_stress_pa",
    "within_endurance_limit",
    "amplitude_lateral_m",
    "sag_m",
    "blowout_m",
    "support_tension_n",
    "stand_ins",
    "wall_s",
];

/// Outcome fields left out of `outcome_json` because they differ from one run of the same scene
/// to the next (timings); `wall_s` has its own column.
const TIMING_FIELDS: &[&str] = &["wall_s", "particle_steps_per_s"];

/// A run's row. `None` is a null: an invalid run has no scene, a run has no damper, a field the
/// solver does not report yet.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunRow {
    pub run_id: String,
    /// "ok", "diverged", "invalid" (the grid point is not a valid scene) or "panicked".
    pub status: String,
    pub error: Option<String>,
    pub grid: Option<String>,
    pub wind_speed_mps: Option<f64>,
    pub strouhal_frequency_hz: Option<f64>,
    pub span_length_m: Option<f64>,
    pub tension_pct_rts: Option<f64>,
    pub tension_n: Option<f64>,
    /// Distinct damper types joined by "+" ("none" without dampers).
    pub damper_type: Option<String>,
    /// The first (not mirrored) damper's distance from the left clamp.
    pub damper_position_m: Option<f64>,
    /// Dampers on the span, mirrored copies included.
    pub damper_count: Option<i64>,
    /// True if a damper was mirrored to the far end (`mirror = true`).
    pub damper_mirror: Option<bool>,
    /// True if any damper's parameters are stand-ins (the FR-3 and FR-4 surrogates).
    pub surrogate: Option<bool>,
    pub amplitude_max_m: Option<f64>,
    pub amplitude_max_position_m: Option<f64>,
    pub amplitude_midspan_m: Option<f64>,
    pub amplitude_max_broadband_m: Option<f64>,
    pub amplitude_probes_m: Option<Vec<f64>>,
    pub amplitude_at_dampers_m: Option<Vec<f64>>,
    pub frequency_hz: Option<f64>,
    pub steady: Option<bool>,
    pub steady_time_s: Option<f64>,
    pub time_s: Option<f64>,
    pub dt_s: Option<f64>,
    pub element_length_m: Option<f64>,
    pub elements: Option<i64>,
    pub particles: Option<i64>,
    pub steps: Option<i64>,
    pub wind_power_w: Option<f64>,
    pub self_damping_power_w: Option<f64>,
    pub damper_power_w: Option<f64>,
    pub energy_balance_error: Option<f64>,
    /// Fatigue indicators at the support clamp (physics.md §7; the solver's `fatigue`).
    pub bending_amplitude_pp_m: Option<f64>,
    pub bending_strain_pp: Option<f64>,
    pub bending_stress_pa: Option<f64>,
    pub within_endurance_limit: Option<bool>,
    /// 3-D runs only (null for a plane run): lateral amplitude, static mid-span sag and
    /// blow-out, static support tension.
    pub amplitude_lateral_m: Option<f64>,
    pub sag_m: Option<f64>,
    pub blowout_m: Option<f64>,
    pub support_tension_n: Option<f64>,
    pub stand_ins: Option<Vec<String>>,
    pub wall_s: f64,
    /// One per axis column, in the plan's order.
    pub axes: Vec<Option<toml::Value>>,
    pub scene_json: Option<String>,
    pub outcome_json: Option<String>,
}

/// A finished run: its row and its histories.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub row: RunRow,
    pub histories: Vec<ProbeHistory>,
}

impl RunResult {
    /// Whether the run counts as a failure (anything but "ok").
    pub fn failed(&self) -> bool {
        self.row.status != "ok"
    }
    /// Rows it adds to the histories table.
    pub fn history_rows(&self) -> usize {
        self.histories.iter().map(|h| h.t_s.len()).sum()
    }
}

fn base_row(p: &Planned, axes: &[AxisColumn], grid_label: Option<&str>) -> RunRow {
    RunRow {
        run_id: p.run_id.clone(),
        grid: grid_label.map(String::from),
        axes: axes
            .iter()
            .map(|a| p.point.values.get(&a.path).cloned())
            .collect(),
        ..Default::default()
    }
}

fn scene_columns(r: &mut RunRow, s: &Scene) {
    r.wind_speed_mps = s.wind.speed_mps();
    r.strouhal_frequency_hz = s.strouhal_frequency_hz();
    r.span_length_m = Some(s.span.length_m);
    r.tension_pct_rts = Some(s.span.tension_pct_rts);
    r.tension_n = Some(s.span.tension_n);
    let mut kinds: Vec<&str> = Vec::new();
    for d in &s.dampers {
        if !kinds.contains(&d.kind.as_str()) {
            kinds.push(&d.kind);
        }
    }
    r.damper_type = Some(if kinds.is_empty() {
        "none".into()
    } else {
        kinds.join("+")
    });
    r.damper_position_m = s.dampers.iter().find(|d| !d.mirrored).map(|d| d.position_m);
    r.damper_count = Some(s.dampers.len() as i64);
    r.damper_mirror = Some(s.dampers.iter().any(|d| d.mirrored));
    r.surrogate = Some(s.dampers.iter().any(|d| d.params.surrogate));
    r.dt_s = Some(s.time.step_s);
    r.element_length_m = Some(s.mesh.element_length_m);
    r.elements = Some(s.mesh.elements as i64);
    r.scene_json = Some(s.canonical_json());
}

/// The row of a grid point that is not a valid scene.
pub fn invalid_row(p: &Planned, axes: &[AxisColumn], grid_label: Option<&str>) -> RunRow {
    let mut r = base_row(p, axes, grid_label);
    r.status = "invalid".into();
    r.error = p.scene.as_ref().err().map(|e| e.to_string());
    r
}

/// The row of a run whose solver panicked (a bug; the sweep goes on).
pub fn panicked_row(
    p: &Planned,
    scene: &Scene,
    axes: &[AxisColumn],
    grid_label: Option<&str>,
    message: String,
    wall_s: f64,
) -> RunRow {
    let mut r = base_row(p, axes, grid_label);
    scene_columns(&mut r, scene);
    r.status = "panicked".into();
    r.error = Some(message);
    r.wall_s = wall_s;
    r
}

/// The row of a finished run. Fields the solver may add later (`damper_power_w`,
/// `amplitude_at_dampers_m`) are read from its serialised outcome, so they fill in when they
/// appear; the whole outcome (less timings) is kept in `outcome_json`.
pub fn outcome_row(
    p: &Planned,
    scene: &Scene,
    o: &Outcome,
    axes: &[AxisColumn],
    grid_label: Option<&str>,
) -> RunRow {
    let mut r = base_row(p, axes, grid_label);
    scene_columns(&mut r, scene);
    r.status = match o.status {
        Status::Ok => "ok",
        Status::Diverged => "diverged",
        Status::Cancelled => "cancelled",
        Status::Failed => "failed",
    }
    .into();
    r.error = o.error.clone();
    r.amplitude_max_m = Some(o.amplitude_max_m);
    r.amplitude_max_position_m = Some(o.amplitude_max_position_m);
    r.amplitude_midspan_m = Some(o.amplitude_midspan_m);
    r.amplitude_max_broadband_m = Some(o.amplitude_max_broadband_m);
    r.amplitude_probes_m = Some(o.amplitude_probes_m.clone());
    r.frequency_hz = o.frequency_hz;
    r.strouhal_frequency_hz = o.strouhal_frequency_hz.or(r.strouhal_frequency_hz);
    r.steady = Some(o.steady);
    r.steady_time_s = o.steady_time_s;
    r.time_s = Some(o.time_s);
    r.dt_s = Some(o.dt_s);
    r.element_length_m = Some(o.element_length_m);
    r.particles = Some(o.particles as i64);
    r.steps = Some(o.steps as i64);
    r.wind_power_w = Some(o.wind_power_w);
    r.self_damping_power_w = Some(o.self_damping_power_w);
    r.energy_balance_error = Some(o.energy_balance_error);
    let finite = |v: f64| v.is_finite().then_some(v);
    r.bending_amplitude_pp_m = finite(o.fatigue.bending_amplitude_pp_m);
    r.bending_strain_pp = finite(o.fatigue.bending_strain_pp);
    r.bending_stress_pa = finite(o.fatigue.bending_stress_pa);
    r.within_endurance_limit = o.fatigue.within_endurance_limit;
    r.amplitude_lateral_m = o.amplitude_lateral_m;
    r.sag_m = o.sag_m;
    r.blowout_m = o.blowout_m;
    r.support_tension_n = o.support_tension_n;
    r.stand_ins = Some(o.stand_ins.clone());
    r.wall_s = o.wall_s;
    let mut json = serde_json::to_value(o).unwrap_or(serde_json::Value::Null);
    if let Some(m) = json.as_object_mut() {
        for k in TIMING_FIELDS {
            m.remove(*k);
        }
        r.damper_power_w = m.get("damper_power_w").and_then(|v| v.as_f64());
        r.amplitude_at_dampers_m = m
            .get("amplitude_at_dampers_m")
            .and_then(|v| v.as_array())
            .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect());
    }
    r.outcome_json = Some(json.to_string());
    r
}
