//! The runs table's schema is the one datasets were written with before the columns became one
//! table (`aeolian_engine::columns`): same names, order, types and nullability, and the same file
//! metadata, so existing datasets still resume.

mod common;

use aeolian_engine::columns::runs_schema;
use aeolian_engine::plan::{AxisColumn, AxisKind};
use aeolian_engine::row::STANDARD_COLUMNS;
use aeolian_engine::store::{parts, read_part};
use arrow::datatypes::{DataType, Field};
use common::*;
use std::sync::Arc;

#[derive(Clone, Copy)]
enum T {
    F64,
    I64,
    Bool,
    Str,
    F64List,
    StrList,
}

/// The standard columns as the store wrote them before: (name, type, nullable).
const OLD_STANDARD: &[(&str, T, bool)] = &[
    ("run_id", T::Str, false),
    ("status", T::Str, false),
    ("error", T::Str, true),
    ("grid", T::Str, true),
    ("wind_speed_mps", T::F64, true),
    ("strouhal_frequency_hz", T::F64, true),
    ("span_length_m", T::F64, true),
    ("tension_pct_rts", T::F64, true),
    ("tension_n", T::F64, true),
    ("damper_type", T::Str, true),
    ("damper_position_m", T::F64, true),
    ("damper_count", T::I64, true),
    ("damper_mirror", T::Bool, true),
    ("surrogate", T::Bool, true),
    ("amplitude_m", T::F64, true),
    ("amplitude_max_m", T::F64, true),
    ("amplitude_max_position_m", T::F64, true),
    ("amplitude_midspan_m", T::F64, true),
    ("amplitude_max_broadband_m", T::F64, true),
    ("amplitude_probes_m", T::F64List, true),
    ("amplitude_at_dampers_m", T::F64List, true),
    ("frequency_hz", T::F64, true),
    ("steady", T::Bool, true),
    ("steady_time_s", T::F64, true),
    ("stop_reason", T::Str, true),
    ("start_mode", T::I64, true),
    ("start_amplitude_m", T::F64, true),
    ("time_s", T::F64, true),
    ("dt_s", T::F64, true),
    ("element_length_m", T::F64, true),
    ("elements", T::I64, true),
    ("particles", T::I64, true),
    ("steps", T::I64, true),
    ("wind_power_w", T::F64, true),
    ("self_damping_power_w", T::F64, true),
    ("damper_power_w", T::F64, true),
    ("energy_balance_error", T::F64, true),
    ("bending_amplitude_pp_m", T::F64, true),
    ("bending_strain_pp", T::F64, true),
    ("bending_stress_pa", T::F64, true),
    ("within_endurance_limit", T::Bool, true),
    ("cycles_to_limit", T::F64, true),
    ("amplitude_lateral_m", T::F64, true),
    ("amplitude_lateral_max_broadband_m", T::F64, true),
    ("sag_m", T::F64, true),
    ("blowout_m", T::F64, true),
    ("support_tension_n", T::F64, true),
    ("stand_ins", T::StrList, true),
    ("warnings", T::StrList, true),
    ("amplitude_below_wind_data", T::Bool, true),
    ("amplitude_band_low_m", T::F64, true),
    ("amplitude_band_high_m", T::F64, true),
    ("bending_strain_pp_band_low", T::F64, true),
    ("bending_strain_pp_band_high", T::F64, true),
    ("endurance_verdict_holds_across_band", T::Bool, true),
    ("bending_strain_pp_range_low", T::F64, true),
    ("bending_strain_pp_range_high", T::F64, true),
    ("ebm_amplitude_m", T::F64, true),
    ("td_over_ebm", T::F64, true),
    ("td_ebm_differ", T::Bool, true),
    ("mixture", T::Bool, true),
    ("dominant_mode", T::I64, true),
    ("dominant_mode_share", T::F64, true),
    ("wind_input_vs_curve", T::F64, true),
    ("axial_model", T::Str, true),
    ("wall_s", T::F64, false),
];

fn data_type(t: T) -> DataType {
    let list = |t| DataType::List(Arc::new(Field::new("item", t, true)));
    match t {
        T::F64 => DataType::Float64,
        T::I64 => DataType::Int64,
        T::Bool => DataType::Boolean,
        T::Str => DataType::Utf8,
        T::F64List => list(DataType::Float64),
        T::StrList => list(DataType::Utf8),
    }
}

/// The old schema's fields for `axes`: standard columns, axes (nullable), the two JSON columns.
fn old_fields(axes: &[(&str, DataType)]) -> Vec<Field> {
    let mut v: Vec<Field> = OLD_STANDARD
        .iter()
        .map(|&(n, t, null)| Field::new(n, data_type(t), null))
        .collect();
    v.extend(axes.iter().map(|(n, t)| Field::new(*n, t.clone(), true)));
    v.push(Field::new("scene_json", DataType::Utf8, true));
    v.push(Field::new("outcome_json", DataType::Utf8, true));
    v
}

#[test]
fn standard_columns_are_the_old_list() {
    let mut old: Vec<&str> = OLD_STANDARD.iter().map(|c| c.0).collect();
    // Then the scene keys of the axes that standard columns hold.
    old.extend([
        "wind.speed_mps",
        "span.length_m",
        "span.tension_pct_rts",
        "dampers.type",
    ]);
    assert_eq!(STANDARD_COLUMNS, old.as_slice());
}

#[test]
fn runs_schema_is_the_old_one_for_every_axis_kind() {
    let axes: Vec<AxisColumn> = [
        ("a_int", AxisKind::Int),
        ("b_float", AxisKind::Float),
        ("c_bool", AxisKind::Bool),
        ("d_str", AxisKind::Str),
        ("e_text", AxisKind::Text),
    ]
    .iter()
    .map(|&(n, kind)| AxisColumn {
        path: n.replace('_', "."),
        name: n.into(),
        kind,
    })
    .collect();
    let schema = runs_schema(&axes);
    let want = old_fields(&[
        ("a_int", DataType::Int64),
        ("b_float", DataType::Float64),
        ("c_bool", DataType::Boolean),
        ("d_str", DataType::Utf8),
        ("e_text", DataType::Utf8),
    ]);
    let got: Vec<Field> = schema.fields().iter().map(|f| f.as_ref().clone()).collect();
    assert_eq!(got, want);
    assert!(schema.metadata().is_empty());
}

#[test]
fn a_written_part_has_the_old_schema_and_metadata() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = write_sweep(
        dir.path(),
        "s",
        &format!("[axes]\n\"wind.speed_mps\" = [1.0, 2.0]\n\"span.tension_pct_rts\" = [20, 22.5]\n\"output.probes_m\" = [[5.0]]\n\"time.stop_when_steady\" = [false]\n{TINY_SCENE}"),
    );
    let out = dir.path().join("out");
    run(&sweep, &out, 2);
    let runs = parts(&out.join("runs")).unwrap();
    assert!(!runs.is_empty());
    // A list value is stored as its TOML text; `span.tension_pct_rts` is the standard column
    // `tension_pct_rts` (an axis is stored once).
    let want = old_fields(&[
        ("output_probes_m", DataType::Utf8),
        ("time_stop_when_steady", DataType::Boolean),
    ]);
    for p in runs {
        let (schema, _) = read_part(&p, None).unwrap();
        let got: Vec<Field> = schema.fields().iter().map(|f| f.as_ref().clone()).collect();
        assert_eq!(got, want, "{}", p.display());
        let mut keys: Vec<&str> = schema
            .metadata()
            .keys()
            .map(|k| k.as_str())
            .filter(|k| *k != "aeolian.git_commit")
            .collect();
        keys.sort();
        assert_eq!(
            keys,
            [
                "aeolian.command_line",
                "aeolian.created_utc",
                "aeolian.host",
                "aeolian.shard",
                "aeolian.sweep_hash",
                "aeolian.sweep_name",
                "aeolian.version"
            ],
            "{}",
            p.display()
        );
    }
}
