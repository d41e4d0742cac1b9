//! The paper's Tables III and IV (Xie et al. 2017) beside a dataset of `sweeps/paper.toml`:
//! our amplitudes, the energy balance method's on the same scenes, and the clamp strain.

use aeolian_engine::read::read_records_of;
use aeolian_solver::{solve_ebm, Scene};
use anyhow::Result;
use std::fmt;
use std::path::Path;

/// A row of the paper's Table III: no damper.
#[derive(Clone, Copy, Debug)]
pub struct TableIiiEntry {
    pub wind_speed_mps: f64,
    /// The paper's zero-to-peak amplitude, mm.
    pub amplitude_mm: f64,
}

/// A row of the paper's Table IV: U = 2 m/s, one damper at `position_m` from each clamp.
#[derive(Clone, Copy, Debug)]
pub struct TableIvEntry {
    pub damper_type: &'static str,
    pub position_m: f64,
    /// The paper's zero-to-peak amplitude, mm.
    pub amplitude_mm: f64,
}

/// The paper's Table III.
pub const PAPER_TABLE_III: [TableIiiEntry; 6] = [
    iii(2.0, 8.5),
    iii(2.5, 9.3),
    iii(3.0, 10.8),
    iii(3.5, 13.5),
    iii(4.0, 18.5),
    iii(4.5, 22.6),
];

/// The paper's Table IV.
pub const PAPER_TABLE_IV: [TableIvEntry; 4] = [
    iv("FR-3", 1.0, 3.9),
    iv("FR-3", 2.0, 3.2),
    iv("FR-4", 1.0, 6.5),
    iv("FR-4", 2.0, 4.8),
];

const fn iii(wind_speed_mps: f64, amplitude_mm: f64) -> TableIiiEntry {
    TableIiiEntry {
        wind_speed_mps,
        amplitude_mm,
    }
}

const fn iv(damper_type: &'static str, position_m: f64, amplitude_mm: f64) -> TableIvEntry {
    TableIvEntry {
        damper_type,
        position_m,
        amplitude_mm,
    }
}

/// The runs columns the tables read (see `aeolian_engine::columns`); `None` is a null, a non-finite
/// value, or a column the dataset lacks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PaperRow {
    pub run_id: String,
    pub damper_type: Option<String>,
    pub damper_position_m: Option<f64>,
    pub wind_speed_mps: Option<f64>,
    pub strouhal_frequency_hz: Option<f64>,
    /// The primary, energy-equivalent amplitude (docs/physics.md §2.4).
    pub amplitude_m: Option<f64>,
    pub amplitude_max_m: Option<f64>,
    pub amplitude_midspan_m: Option<f64>,
    /// The first damper's clamp amplitude, m.
    pub amplitude_at_first_damper_m: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub steady: Option<bool>,
    pub steady_time_s: Option<f64>,
    pub stop_reason: Option<String>,
    /// A mixture of modes (span maximum above 1.5 a_eq, docs/physics.md §5.2).
    pub mixture: Option<bool>,
    pub damper_power_w: Option<f64>,
    pub bending_strain_pp: Option<f64>,
    pub within_endurance_limit: Option<bool>,
    pub stand_ins: Vec<String>,
    pub wall_s: Option<f64>,
    pub scene_json: Option<String>,
    pub damper_count: Option<i64>,
}

const PAPER_COLUMNS: &[&str] = &[
    "run_id",
    "damper_type",
    "damper_position_m",
    "wind_speed_mps",
    "strouhal_frequency_hz",
    "amplitude_m",
    "amplitude_max_m",
    "amplitude_midspan_m",
    "amplitude_at_dampers_m",
    "frequency_hz",
    "steady",
    "steady_time_s",
    "stop_reason",
    "mixture",
    "damper_power_w",
    "bending_strain_pp",
    "within_endurance_limit",
    "stand_ins",
    "wall_s",
    "scene_json",
    "damper_count",
];

/// Reads the [`PaperRow`] of every run in a dataset, sorted by run id (a run stored twice
/// once).
pub fn read_paper_rows(dir: &Path) -> Result<Vec<PaperRow>> {
    Ok(read_records_of(dir, Some(PAPER_COLUMNS))?
        .iter()
        .map(|r| PaperRow {
            run_id: r.run_id.clone(),
            damper_type: r.str("damper_type").map(String::from),
            damper_position_m: r.f64("damper_position_m"),
            wind_speed_mps: r.f64("wind_speed_mps"),
            strouhal_frequency_hz: r.f64("strouhal_frequency_hz"),
            amplitude_m: r.f64("amplitude_m"),
            amplitude_max_m: r.f64("amplitude_max_m"),
            amplitude_midspan_m: r.f64("amplitude_midspan_m"),
            amplitude_at_first_damper_m: r
                .f64_list("amplitude_at_dampers_m")
                .and_then(|a| a.first().copied().flatten()),
            frequency_hz: r.f64("frequency_hz"),
            steady: r.bool("steady"),
            steady_time_s: r.f64("steady_time_s"),
            stop_reason: r.str("stop_reason").map(String::from),
            mixture: r.bool("mixture"),
            damper_power_w: r.f64("damper_power_w"),
            bending_strain_pp: r.f64("bending_strain_pp"),
            within_endurance_limit: r.bool("within_endurance_limit"),
            stand_ins: r.str_list("stand_ins").unwrap_or_default(),
            wall_s: r.f64("wall_s"),
            scene_json: r.str("scene_json").map(String::from),
            damper_count: r.i64("damper_count"),
        })
        .collect())
}

/// The paper's Example 1 (Table III condition 1): the conductor preset, span and tension every
/// row of the tables must have.
pub const PAPER_CONDUCTOR: &str = "LGJ-500/45-paper";
pub const PAPER_SPAN_M: f64 = 300.0;
pub const PAPER_TENSION_PCT_RTS: f64 = 18.0;
/// Table IV's wind speed, m/s.
pub const TABLE_IV_WIND_MPS: f64 = 2.0;

impl PaperRow {
    /// True when the run is on the paper's scene (its conductor, span and tension; mesh, step and
    /// start may differ).
    pub fn is_paper_scene(&self) -> bool {
        self.scene_json
            .as_deref()
            .and_then(|j| Scene::from_canonical_json(j).ok())
            .is_some_and(|s| {
                s.conductor.preset.as_deref() == Some(PAPER_CONDUCTOR)
                    && s.span.length_m == PAPER_SPAN_M
                    && s.span.tension_pct_rts == PAPER_TENSION_PCT_RTS
            })
    }

    /// The energy balance method's amplitude on the run's own scene (its wind power curve, damping
    /// law and dampers, the wave form; docs/physics.md §5), m.
    pub fn ebm_amplitude_m(&self) -> Option<f64> {
        let scene = Scene::from_canonical_json(self.scene_json.as_deref()?).ok()?;
        solve_ebm(&scene, &scene.ebm)
            .ok()
            .map(|e| e.amplitude_max_m)
    }
}

/// A dataset's runs beside the paper's tables; its `Display` is `aeolian tables`' text.
pub struct Tables {
    /// The runs on the paper's scene.
    pub rows: Vec<PaperRow>,
    /// Runs of other scenes, left out.
    pub others: usize,
}

impl Tables {
    /// Reads the tables' runs from a dataset directory: only runs on the paper's scene count,
    /// and a dataset with none (not the paper's sweep) is refused.
    pub fn read(dir: &Path) -> Result<Tables> {
        let all = read_paper_rows(dir)?;
        let n = all.len();
        let rows: Vec<PaperRow> = all.into_iter().filter(|r| r.is_paper_scene()).collect();
        if rows.is_empty() {
            anyhow::bail!(
                "{} is not a dataset of the paper's sweep (sweeps/paper.toml): none of its {n} runs is on the paper's scene ({PAPER_CONDUCTOR}, {PAPER_SPAN_M} m at {PAPER_TENSION_PCT_RTS} % RTS). `aeolian report {}` ranks any dataset's configurations.",
                dir.display(),
                dir.display()
            );
        }
        Ok(Tables {
            others: n - rows.len(),
            rows,
        })
    }

    /// The first run (by id) without dampers at `wind_speed_mps`.
    pub fn undamped(&self, wind_speed_mps: f64) -> Option<&PaperRow> {
        self.rows.iter().find(|r| {
            r.damper_type.as_deref() == Some("none")
                && r.wind_speed_mps
                    .is_some_and(|v| (v - wind_speed_mps).abs() < 1e-9)
        })
    }

    /// The first run (by id) at Table IV's wind with one damper `damper_type` at `position_m`
    /// from each clamp (mirrored: two in all).
    pub fn damped(&self, damper_type: &str, position_m: f64) -> Option<&PaperRow> {
        self.rows.iter().find(|r| {
            r.damper_type.as_deref() == Some(damper_type)
                && r.damper_count == Some(2)
                && r.wind_speed_mps
                    .is_some_and(|v| (v - TABLE_IV_WIND_MPS).abs() < 1e-9)
                && r.damper_position_m
                    .is_some_and(|v| (v - position_m).abs() < 1e-9)
        })
    }

    /// The stand-ins the runs rest on, each once, in run-id order.
    pub fn stand_ins(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for t in self.rows.iter().flat_map(|r| &r.stand_ins) {
            if !out.contains(&t.as_str()) {
                out.push(t);
            }
        }
        out
    }
}

/// Metres as millimetres with two decimals, or "-".
fn mm(v: Option<f64>) -> String {
    v.map(|v| format!("{:.2}", v * 1e3))
        .unwrap_or_else(|| "-".into())
}

/// Seconds to steady, "wander" for a run whose energy settled and clamp never did
/// (docs/physics.md §2.4), or "no".
fn steady(r: &PaperRow) -> String {
    match (r.steady, r.steady_time_s) {
        (Some(true), Some(t)) => format!("{t:.0}"),
        _ if r.stop_reason.as_deref() == Some("wandering") => "wander".into(),
        _ => "no".into(),
    }
}

/// Bending strain at the clamp (peak-to-peak, µε) and its verdict against 150 µε (docs/physics.md §7).
fn strain(r: &PaperRow) -> String {
    match (r.bending_strain_pp, r.within_endurance_limit) {
        (Some(e), Some(ok)) => format!("{:.0} {}", e * 1e6, if ok { "ok" } else { "OVER" }),
        _ => "-".into(),
    }
}

impl fmt::Display for Tables {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        writeln!(
            f,
            "Table III (no damper): the clamp strain first (what the strands feel), then zero-to-peak amplitudes in mm. Ours: a_eq, the energy-equivalent antinode amplitude (docs/physics.md §2.4), and the span maximum."
        )?;
        writeln!(
            f,
            "EBM: the energy balance method (docs/physics.md §5) on the same scene and wind power curve."
        )?;
        writeln!(
            f,
            "{:>6} {:>8} {:>11} {:>7} {:>9} {:>9} {:>8} {:>9} {:>7} {:>6} {:>6}",
            "U m/s",
            "f_st Hz",
            "clamp µε",
            "a_eq",
            "span max",
            "mid-span",
            "f Hz",
            "steady s",
            "wall s",
            "EBM",
            "paper"
        )?;
        let mut mixtures = Vec::new();
        for e in PAPER_TABLE_III {
            let (u, paper) = (e.wind_speed_mps, e.amplitude_mm);
            match self.undamped(u) {
                Some(r) => writeln!(
                    f,
                    "{u:>6.1} {:>8.2} {:>11} {:>7} {:>9} {:>9} {:>8} {:>9} {:>7.1} {:>6} {paper:>6.1}",
                    r.strouhal_frequency_hz.unwrap_or(f64::NAN),
                    {
                        if r.mixture == Some(true) {
                            mixtures.push(u);
                        }
                        strain(r)
                    },
                    mm(r.amplitude_m),
                    mm(r.amplitude_max_m),
                    mm(r.amplitude_midspan_m),
                    r.frequency_hz
                        .map(|f| format!("{f:.3}"))
                        .unwrap_or_else(|| "-".into()),
                    steady(r),
                    r.wall_s.unwrap_or(f64::NAN),
                    mm(r.ebm_amplitude_m()),
                )?,
                None => writeln!(f, "{u:>6.1} (not in the dataset)")?,
            }
        }
        if !mixtures.is_empty() {
            let list: Vec<String> = mixtures.iter().map(|u| format!("{u}")).collect();
            writeln!(
                f,
                "Mixtures of modes at {} m/s (span max > 1.5 a_eq): a_eq reads low there while the clamp strain rises; read the strain (docs/physics.md §5.2).",
                list.join(", ")
            )?;
        }
        writeln!(f)?;
        writeln!(f, "Table IV (U = 2 m/s, one damper x_d from each clamp). FR-3/FR-4 are SURROGATE parameter sets (docs/physics.md §6).")?;
        writeln!(
            f,
            "{:>6} {:>6} {:>10} {:>7} {:>9} {:>9} {:>11} {:>9} {:>6} {:>6}",
            "damper",
            "x_d m",
            "clamp µε",
            "a_eq",
            "span max",
            "at damper",
            "damper W",
            "steady s",
            "EBM",
            "paper"
        )?;
        for e in PAPER_TABLE_IV {
            let (kind, x, paper) = (e.damper_type, e.position_m, e.amplitude_mm);
            match self.damped(kind, x) {
                Some(r) => writeln!(
                    f,
                    "{kind:>6} {x:>6.1} {:>10} {:>7} {:>9} {:>9} {:>11.3e} {:>9} {:>6} {paper:>6.1}",
                    strain(r),
                    mm(r.amplitude_m),
                    mm(r.amplitude_max_m),
                    r.amplitude_at_first_damper_m
                        .map(|v| format!("{:.3}", v * 1e3))
                        .unwrap_or_else(|| "-".into()),
                    r.damper_power_w.unwrap_or(f64::NAN),
                    steady(r),
                    mm(r.ebm_amplitude_m()),
                )?,
                None => writeln!(f, "{kind:>6} {x:>6.1} (not in the dataset)")?,
            }
        }
        if self.others > 0 {
            writeln!(f)?;
            writeln!(f, "{} runs of the dataset are not on the paper's scene and are left out (`aeolian report` ranks them).", self.others)?;
        }
        // What these numbers (ours, the EBM's and the strains) rest on, from the runs themselves.
        let stand_ins = self.stand_ins();
        if !stand_ins.is_empty() {
            writeln!(f)?;
            writeln!(
                f,
                "Stand-ins these runs rest on (the EBM column uses the same scenes):"
            )?;
            for t in stand_ins {
                writeln!(f, "  {t}")?;
            }
        }
        Ok(())
    }
}
