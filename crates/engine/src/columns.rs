//! The runs table's columns, in one list: each column is its name, whether it may be null, and a
//! typed function that reads its value from a [`RunRow`] (its scene and outcome). The Arrow
//! schema, the record batch of a part and the column-name list all come from [`COLUMNS`], so a
//! new metric is one line there.
//!
//! Order of a runs part: [`COLUMNS`], then one column per axis (the plan's order), then
//! [`JSON_COLUMNS`].

use crate::plan::{AxisColumn, AxisKind};
use crate::row::RunRow;
use anyhow::Result;
use arrow::array::{
    ArrayRef, BooleanBuilder, Float64Array, Float64Builder, Int64Builder, ListBuilder, RecordBatch,
    StringArray, StringBuilder,
};
use arrow::datatypes::{DataType, Field, Schema, SchemaRef};
use std::sync::Arc;

/// A column's reader, by the type it stores; `None` is a null.
#[derive(Clone, Copy)]
pub enum Get {
    /// `Float64`.
    F64(fn(&RunRow) -> Option<f64>),
    /// `Int64`.
    I64(fn(&RunRow) -> Option<i64>),
    /// `Boolean`.
    Bool(fn(&RunRow) -> Option<bool>),
    /// `Utf8`.
    Str(fn(&RunRow) -> Option<String>),
    /// `List<Float64>` (items nullable).
    F64List(fn(&RunRow) -> Option<Vec<f64>>),
    /// `List<Utf8>` (items nullable).
    StrList(fn(&RunRow) -> Option<Vec<String>>),
}

/// One column of the runs table.
#[derive(Clone, Copy)]
pub struct Column {
    pub name: &'static str,
    /// False for the columns every row has (`run_id`, `status`, `wall_s`).
    pub nullable: bool,
    pub get: Get,
    /// The scene key whose sweep axis this column also holds (`dampers.type` for
    /// `damper_type`): such an axis gets no column of its own, and a row without a resolved
    /// scene (an invalid run) takes the axis value here, so no row loses its point.
    pub axis: Option<&'static str>,
}

/// A nullable column.
const fn col(name: &'static str, get: Get) -> Column {
    Column {
        name,
        nullable: true,
        get,
        axis: None,
    }
}

/// A nullable column that also holds the sweep axis of scene key `path`.
const fn axis_col(name: &'static str, path: &'static str, get: Get) -> Column {
    Column {
        name,
        nullable: true,
        get,
        axis: Some(path),
    }
}

/// A column that is never null.
const fn required(name: &'static str, get: Get) -> Column {
    Column {
        name,
        nullable: false,
        get,
        axis: None,
    }
}

/// `Some(v)` for a finite `v`, else a null.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

use Get::*;

/// The standard columns, in order (the axis columns and [`JSON_COLUMNS`] follow). Scene columns
/// are null for an invalid run (except those that hold a sweep axis: they keep the point's
/// value); the results (amplitudes, frequency, powers, strains, verdicts: [`RunRow::ok`]) are
/// null for every run whose status is not "ok", so no failed run reads as a good one; what the
/// solver did before it stopped (`time_s`, `steps`, `dt_s`) is kept.
#[rustfmt::skip]
pub const COLUMNS: &[Column] = &[
    required("run_id", Str(|r| Some(r.run_id.clone()))),
    // `RunStatus`: "ok", "diverged", "failed", "cancelled", "invalid" or "panicked".
    required("status", Str(|r| Some(r.status.as_str().to_string()))),
    col("error", Str(|r| r.error.clone())),
    col("grid", Str(|r| r.grid.clone())),
    axis_col("wind_speed_mps", "wind.speed_mps", F64(|r| r.scene()?.wind.speed_mps())),
    // The solver's, else the scene's (a panicked run).
    col("strouhal_frequency_hz", F64(|r| r.outcome().and_then(|o| o.strouhal_frequency_hz).or_else(|| r.scene()?.strouhal_frequency_hz()))),
    axis_col("span_length_m", "span.length_m", F64(|r| Some(r.scene()?.span.length_m))),
    axis_col("tension_pct_rts", "span.tension_pct_rts", F64(|r| Some(r.scene()?.span.tension_pct_rts))),
    col("tension_n", F64(|r| Some(r.scene()?.span.tension_n))),
    // Distinct damper types joined by "+" ("none" without dampers).
    axis_col("damper_type", "dampers.type", Str(|r| r.damper_type())),
    // The first (not mirrored) damper's distance from the left clamp.
    col("damper_position_m", F64(|r| r.scene()?.dampers.iter().find(|d| !d.mirrored).map(|d| d.position_m))),
    // Dampers on the span, mirrored copies included.
    col("damper_count", I64(|r| Some(r.scene()?.dampers.len() as i64))),
    col("damper_mirror", Bool(|r| Some(r.scene()?.dampers.iter().any(|d| d.mirrored)))),
    // Any damper's parameters are stand-ins (the FR-3 and FR-4 surrogates).
    col("surrogate", Bool(|r| Some(r.scene()?.dampers.iter().any(|d| d.params.surrogate)))),
    // The primary amplitude: energy-equivalent antinode amplitude 2·√⟨y_f²⟩ (docs/physics.md §2.4).
    col("amplitude_m", F64(|r| finite(r.ok()?.amplitude_m))),
    col("amplitude_max_m", F64(|r| Some(r.ok()?.amplitude_max_m))),
    col("amplitude_max_position_m", F64(|r| Some(r.ok()?.amplitude_max_position_m))),
    col("amplitude_midspan_m", F64(|r| Some(r.ok()?.amplitude_midspan_m))),
    col("amplitude_max_broadband_m", F64(|r| Some(r.ok()?.amplitude_max_broadband_m))),
    col("amplitude_probes_m", F64List(|r| Some(r.ok()?.amplitude_probes_m.clone()))),
    // Non-finite values stored as NaN (as the column was first read from the outcome's JSON).
    col("amplitude_at_dampers_m", F64List(|r| {
        let a = &r.ok()?.amplitude_at_dampers_m;
        Some(a.iter().map(|&x| finite(x).unwrap_or(f64::NAN)).collect())
    })),
    col("frequency_hz", F64(|r| r.ok()?.frequency_hz)),
    col("steady", Bool(|r| Some(r.ok()?.steady))),
    col("steady_time_s", F64(|r| r.ok()?.steady_time_s)),
    // "duration", "steady", "wandering", "decayed", "diverged", "failed" or "cancelled" (any run that ran).
    col("stop_reason", Str(|r| Some(r.outcome()?.stop_reason.name().to_string()))),
    // The Strouhal (or mode) start: its mode number and antinode amplitude.
    col("start_mode", I64(|r| r.outcome()?.start_mode.map(|n| n as i64))),
    col("start_amplitude_m", F64(|r| r.outcome()?.start_amplitude_m)),
    col("time_s", F64(|r| Some(r.outcome()?.time_s))),
    // The outcome's, else the scene's (a panicked run).
    col("dt_s", F64(|r| r.outcome().map(|o| o.dt_s).or_else(|| Some(r.scene()?.time.step_s)))),
    col("element_length_m", F64(|r| r.outcome().map(|o| o.element_length_m).or_else(|| Some(r.scene()?.mesh.element_length_m)))),
    col("elements", I64(|r| Some(r.scene()?.mesh.elements as i64))),
    col("particles", I64(|r| Some(r.outcome()?.particles as i64))),
    col("steps", I64(|r| Some(r.outcome()?.steps as i64))),
    col("wind_power_w", F64(|r| Some(r.ok()?.wind_power_w))),
    col("self_damping_power_w", F64(|r| Some(r.ok()?.self_damping_power_w))),
    col("damper_power_w", F64(|r| finite(r.ok()?.damper_power_w))),
    col("energy_balance_error", F64(|r| Some(r.ok()?.energy_balance_error))),
    // Fatigue indicators at the support clamp (docs/physics.md §7; the solver's `fatigue`).
    col("bending_amplitude_pp_m", F64(|r| finite(r.ok()?.fatigue.bending_amplitude_pp_m))),
    col("bending_strain_pp", F64(|r| finite(r.ok()?.fatigue.bending_strain_pp))),
    col("bending_stress_pa", F64(|r| finite(r.ok()?.fatigue.bending_stress_pa))),
    col("within_endurance_limit", Bool(|r| r.ok()?.fatigue.within_endurance_limit)),
    // Cycles to the CIGRE safe border line (multi-layer ACSR) at bending_stress_pa; null at zero stress.
    col("cycles_to_limit", F64(|r| r.ok()?.fatigue.safe_border_line_cycles)),
    // 3-D runs only (null for a plane run).
    col("amplitude_lateral_m", F64(|r| r.ok()?.amplitude_lateral_m)),
    col("amplitude_lateral_max_broadband_m", F64(|r| r.ok()?.amplitude_lateral_max_broadband_m)),
    col("sag_m", F64(|r| r.ok()?.sag_m)),
    col("blowout_m", F64(|r| r.ok()?.blowout_m)),
    col("support_tension_n", F64(|r| r.ok()?.support_tension_n)),
    col("stand_ins", StrList(|r| Some(r.outcome()?.stand_ins.clone()))),
    // What to read the figures with (a run shorter than one window, the start amplitude's floor).
    col("warnings", StrList(|r| Some(r.outcome()?.warnings.clone()))),
    col("amplitude_below_wind_data", Bool(|r| r.ok()?.amplitude_below_wind_data)),
    // The band over the wind curve's admissible tails (docs/physics.md §5.1): equal ends inside the data.
    col("amplitude_band_low_m", F64(|r| Some(r.ok()?.amplitude_band_m?[0]))),
    col("amplitude_band_high_m", F64(|r| Some(r.ok()?.amplitude_band_m?[1]))),
    col("bending_strain_pp_band_low", F64(|r| Some(r.ok()?.bending_strain_pp_band?[0]))),
    col("bending_strain_pp_band_high", F64(|r| Some(r.ok()?.bending_strain_pp_band?[1]))),
    col("endurance_verdict_holds_across_band", Bool(|r| r.ok()?.endurance_verdict_holds_across_band)),
    // The clamp strain's spread over the windows the steady test judged (docs/physics.md §2.4).
    col("bending_strain_pp_range_low", F64(|r| Some(r.ok()?.bending_strain_pp_range?[0]))),
    col("bending_strain_pp_range_high", F64(|r| Some(r.ok()?.bending_strain_pp_range?[1]))),
    // The energy balance beside the time domain, and the mixture flag (docs/physics.md §5.2).
    col("ebm_amplitude_m", F64(|r| r.ok()?.ebm_amplitude_m)),
    col("td_over_ebm", F64(|r| r.ok()?.td_over_ebm)),
    col("td_ebm_differ", Bool(|r| r.ok()?.td_ebm_differ)),
    col("mixture", Bool(|r| r.ok()?.mixture)),
    // The mode with the largest energy share at the end, its share, and the wind's input against
    // the curve's for every mode at its own amplitude (docs/physics.md §2.4, "Modes").
    col("dominant_mode", I64(|r| Some(r.ok()?.modes.first()?.mode as i64))),
    col("dominant_mode_share", F64(|r| Some(r.ok()?.modes.first()?.energy_share))),
    col("wind_input_vs_curve", F64(|r| r.ok()?.wind_input_vs_curve)),
    // The axial model that ran ("dynamic", "quasi-static" or "axial-grid", `model.axial`): the outcome's, else the scene's.
    col("axial_model", Str(|r| r.outcome().map(|o| o.axial_model.to_string()).or_else(|| Some(r.scene()?.model.axial.name().to_string())))),
    required("wall_s", F64(|r| Some(r.wall_s))),
];

/// The last two columns: the resolved scene and the whole outcome (less timings), as JSON.
pub const JSON_COLUMNS: &[Column] = &[
    col("scene_json", Str(|r| r.scene_json.clone())),
    col("outcome_json", Str(|r| r.outcome_json.clone())),
];

/// The names of [`COLUMNS`], in order, then the scene keys of the sweep axes some of them hold
/// (`dampers.type` in `damper_type`). An axis whose column name or key is one of these gets no
/// column of its own.
pub const STANDARD_COLUMNS: &[&str] = &names::<{ COLUMNS.len() + held_axes() }>();

/// How many standard columns hold a sweep axis.
const fn held_axes() -> usize {
    let (mut n, mut i) = (0, 0);
    while i < COLUMNS.len() {
        if COLUMNS[i].axis.is_some() {
            n += 1;
        }
        i += 1;
    }
    n
}

const fn names<const N: usize>() -> [&'static str; N] {
    let mut out = [""; N];
    let mut k = COLUMNS.len();
    let mut i = 0;
    while i < COLUMNS.len() {
        out[i] = COLUMNS[i].name;
        if let Some(path) = COLUMNS[i].axis {
            out[k] = path;
            k += 1;
        }
        i += 1;
    }
    out
}

fn list_of(t: DataType) -> DataType {
    DataType::List(Arc::new(Field::new("item", t, true)))
}

impl Get {
    /// The Arrow type the column stores.
    pub fn data_type(&self) -> DataType {
        match self {
            F64(_) => DataType::Float64,
            I64(_) => DataType::Int64,
            Bool(_) => DataType::Boolean,
            Str(_) => DataType::Utf8,
            F64List(_) => list_of(DataType::Float64),
            StrList(_) => list_of(DataType::Utf8),
        }
    }

    /// The column of `rows`.
    fn array(&self, rows: &[&RunRow]) -> ArrayRef {
        match *self {
            F64(f) => f64_array(rows.iter().map(|r| f(r))),
            I64(f) => i64_array(rows.iter().map(|r| f(r))),
            Bool(f) => bool_array(rows.iter().map(|r| f(r))),
            Str(f) => str_array(rows.iter().map(|r| f(r))),
            F64List(f) => {
                let mut b = ListBuilder::new(Float64Builder::new());
                for r in rows {
                    match f(r) {
                        Some(v) => {
                            v.iter().for_each(|x| b.values().append_value(*x));
                            b.append(true);
                        }
                        None => b.append(false),
                    }
                }
                Arc::new(b.finish())
            }
            StrList(f) => {
                let mut b = ListBuilder::new(StringBuilder::new());
                for r in rows {
                    match f(r) {
                        Some(v) => {
                            v.iter().for_each(|x| b.values().append_value(x));
                            b.append(true);
                        }
                        None => b.append(false),
                    }
                }
                Arc::new(b.finish())
            }
        }
    }
}

impl Column {
    /// The column of `rows`: its getter's values; a row without a resolved scene takes the
    /// value of the axis this column holds ([`Column::axis`]), if its point has one.
    fn array(&self, rows: &[&RunRow]) -> ArrayRef {
        let Some(path) = self.axis else {
            return self.get.array(rows);
        };
        fn point<'a>(r: &'a RunRow, path: &str) -> Option<&'a toml::Value> {
            r.scene().is_none().then(|| r.point.get(path)).flatten()
        }
        match self.get {
            F64(f) => f64_array(rows.iter().map(|r| {
                f(r).or_else(|| {
                    point(r, path)
                        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
                })
            })),
            Str(f) => str_array(rows.iter().map(|r| {
                f(r).or_else(|| {
                    point(r, path).map(|v| match v {
                        toml::Value::String(s) => s.clone(),
                        other => other.to_string(),
                    })
                })
            })),
            _ => self.get.array(rows),
        }
    }

    /// The column's Arrow field.
    pub fn field(&self) -> Field {
        Field::new(self.name, self.get.data_type(), self.nullable)
    }
}

fn f64_array(v: impl Iterator<Item = Option<f64>>) -> ArrayRef {
    Arc::new(v.collect::<Float64Array>())
}
fn i64_array(v: impl ExactSizeIterator<Item = Option<i64>>) -> ArrayRef {
    let mut b = Int64Builder::with_capacity(v.len());
    v.for_each(|x| b.append_option(x));
    Arc::new(b.finish())
}
fn bool_array(v: impl ExactSizeIterator<Item = Option<bool>>) -> ArrayRef {
    let mut b = BooleanBuilder::with_capacity(v.len());
    v.for_each(|x| b.append_option(x));
    Arc::new(b.finish())
}
fn str_array(v: impl Iterator<Item = Option<String>>) -> ArrayRef {
    Arc::new(v.collect::<StringArray>())
}

/// The Arrow type of an axis column.
fn axis_data_type(kind: AxisKind) -> DataType {
    match kind {
        AxisKind::Int => DataType::Int64,
        AxisKind::Float => DataType::Float64,
        AxisKind::Bool => DataType::Boolean,
        AxisKind::Str | AxisKind::Text => DataType::Utf8,
    }
}

/// Axis `i` of `rows` as its column stores it (an integer in a float axis as a float; a
/// compound value as its TOML text).
fn axis_array(rows: &[&RunRow], i: usize, kind: AxisKind) -> ArrayRef {
    let v = rows.iter().map(move |r| r.axes[i].as_ref());
    match kind {
        AxisKind::Int => i64_array(v.map(|x| x.and_then(|x| x.as_integer()))),
        AxisKind::Float => f64_array(
            v.map(|x| x.and_then(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))),
        ),
        AxisKind::Bool => bool_array(v.map(|x| x.and_then(|x| x.as_bool()))),
        AxisKind::Str | AxisKind::Text => str_array(v.map(|x| {
            x.map(|x| match x {
                toml::Value::String(s) => s.clone(),
                other => other.to_string(),
            })
        })),
    }
}

/// The runs table's schema: [`COLUMNS`], one column per axis, [`JSON_COLUMNS`]. It depends only
/// on the sweep file, so every part of a dataset has the same one.
pub fn runs_schema(axes: &[AxisColumn]) -> SchemaRef {
    let fields: Vec<Field> = COLUMNS
        .iter()
        .map(Column::field)
        .chain(
            axes.iter()
                .map(|a| Field::new(&a.name, axis_data_type(a.kind), true)),
        )
        .chain(JSON_COLUMNS.iter().map(Column::field))
        .collect();
    Arc::new(Schema::new(fields))
}

/// The runs of a batch as one record batch of `schema` (made by [`runs_schema`] from `axes`).
pub fn runs_batch(
    schema: &SchemaRef,
    axes: &[AxisColumn],
    rows: &[&RunRow],
) -> Result<RecordBatch> {
    let cols: Vec<ArrayRef> = COLUMNS
        .iter()
        .map(|c| c.array(rows))
        .chain(
            axes.iter()
                .enumerate()
                .map(|(i, a)| axis_array(rows, i, a.kind)),
        )
        .chain(JSON_COLUMNS.iter().map(|c| c.get.array(rows)))
        .collect();
    Ok(RecordBatch::try_new(schema.clone(), cols)?)
}
