//! `aeolian`: the command line. Thin: parsing arguments, reading files, printing and writing
//! results; the physics is in `aeolian-solver`, sweeps in `aeolian-sweep`.

use aeolian_solver::{simulate, Outcome, Scene, Status};
// The store's atomic write (temporary name, fsync, rename) serves the CLI's outputs too.
use aeolian_sweep::store::write_atomic;
use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "aeolian",
    version,
    about = "Aeolian vibration of overhead conductors and Stockbridge dampers (finite particle method)"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run one scene file.
    Run {
        /// The scene (TOML).
        scene: PathBuf,
        /// Override a scene key by dotted path, e.g. `--set wind.speed_mps=3`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
        /// Write the probe histories (CSV) and the summary (JSON) into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The energy balance method (physics.md §5) on a scene file: the steady antinode amplitude
    /// of one standing wave at f_st, with the wind power, self-damping and damper powers at the
    /// balance. The `[ebm]` table (or `--set ebm.…`) picks the wind power (`cigre`, default, or
    /// `scene`), the damper formula (`wave`, default, or `simple`), `turbulence_intensity` and
    /// `frequency_hz`.
    Ebm {
        /// The scene (TOML), as for `aeolian run`.
        scene: PathBuf,
        /// Override a scene key by dotted path, e.g. `--set ebm.wind_power=scene`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Print the result as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Run a sweep: a grid of scenes in parallel into a Parquet dataset (resumable, shardable).
    Sweep {
        /// The sweep file (TOML).
        sweep: PathBuf,
        /// Dataset directory (default results/<name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only shard K of N (default from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT).
        #[arg(long, value_name = "K/N", value_parser = aeolian_sweep::parse_shard)]
        shard: Option<(usize, usize)>,
        /// Stop at the first failed run.
        #[arg(long)]
        fail_fast: bool,
        /// Resume into a directory made by a different sweep file.
        #[arg(long)]
        force: bool,
    },
    /// Plot a dataset: amplitude against wind speed per damper, and one run's history.
    Plot {
        /// The dataset directory.
        dir: PathBuf,
        /// The PNG to write.
        #[arg(long, default_value = "plot.png")]
        out: PathBuf,
        /// The run whose history to plot (default: the largest amplitude).
        #[arg(long)]
        run: Option<String>,
    },
    /// A Stockbridge damper's frequency response with its clamp shaken harmonically: impedance,
    /// dissipated power, clamp-held eigenfrequencies (a catalogue name, or a scene's dampers).
    Damper {
        /// A catalogue name (FR-3, FR-4) or a scene file with [[dampers]].
        damper: String,
        #[arg(long, default_value_t = 3.0)]
        freq_min_hz: f64,
        #[arg(long, default_value_t = 150.0)]
        freq_max_hz: f64,
        /// Number of log-spaced frequencies.
        #[arg(long, default_value_t = 200)]
        points: usize,
        #[arg(long)]
        json: bool,
        /// Write impedance.csv and power.png (the damper characteristic) into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Print the paper's Tables III and IV from a dataset of `sweeps/paper.toml`, ours beside theirs.
    Tables {
        /// The dataset directory.
        dir: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.cmd {
        Cmd::Run {
            scene,
            sets,
            json,
            out,
        } => cmd_run(&scene, &sets, json, out.as_deref()),
        Cmd::Ebm { scene, sets, json } => cmd_ebm(&scene, &sets, json),
        Cmd::Sweep {
            sweep,
            out,
            jobs,
            shard,
            fail_fast,
            force,
        } => {
            let opts = aeolian_sweep::SweepOptions {
                out,
                jobs,
                shard,
                fail_fast,
                force,
            };
            aeolian_sweep::run_sweep(&sweep, &opts).map(|report| {
                eprintln!("{report}");
                ExitCode::from(report.exit_code())
            })
        }
        Cmd::Plot { dir, out, run } => aeolian_sweep::plot(&dir, &out, run.as_deref()).map(|()| {
            eprintln!("wrote {}", out.display());
            ExitCode::SUCCESS
        }),
        Cmd::Tables { dir } => cmd_tables(&dir),
        Cmd::Damper {
            damper,
            freq_min_hz,
            freq_max_hz,
            points,
            json,
            out,
        } => cmd_damper(
            &damper,
            freq_min_hz,
            freq_max_hz,
            points,
            json,
            out.as_deref(),
        ),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// Splits `KEY=VALUE` arguments.
fn parse_sets(sets: &[String]) -> Result<Vec<(String, String)>> {
    sets.iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => {
                Ok((k.trim().to_string(), v.trim().to_string()))
            }
            _ => bail!("--set `{s}`: expected KEY=VALUE, e.g. --set wind.speed_mps=3"),
        })
        .collect()
}

/// Reads and resolves a scene file with overrides.
fn load_scene(path: &Path, sets: &[String]) -> Result<Scene> {
    let sets = parse_sets(sets)?;
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read scene file {}", path.display()))?;
    Ok(Scene::from_toml_str(
        &text,
        &path.display().to_string(),
        &sets,
    )?)
}

fn cmd_run(path: &Path, sets: &[String], json: bool, out: Option<&Path>) -> Result<ExitCode> {
    let scene = load_scene(path, sets)?;
    let outcome = simulate(&scene);
    let summary = serde_json::to_string_pretty(&outcome)?;
    if let Some(dir) = out {
        write_run_dir(dir, &scene, &outcome, &summary)?;
    }
    if json {
        println!("{summary}");
    } else {
        print_human(&scene, &outcome);
    }
    Ok(if outcome.status == Status::Ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn cmd_ebm(path: &Path, sets: &[String], json: bool) -> Result<ExitCode> {
    let scene = load_scene(path, sets)?;
    let from = if sets.is_empty() {
        path.display().to_string()
    } else {
        format!("{} (with --set)", path.display())
    };
    let r = aeolian_solver::ebm::solve_scene(&scene).map_err(|e| anyhow::anyhow!("{from}: {e}"))?;
    if json {
        println!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(ExitCode::SUCCESS);
    }
    let balance = match r.balance {
        aeolian_solver::ebm::Balance::Found => String::new(),
        aeolian_solver::ebm::Balance::NoVibration => {
            " (no vibration: dissipation exceeds the wind input at every amplitude)".into()
        }
        aeolian_solver::ebm::Balance::AboveBound => {
            " (wind input still exceeds dissipation at 5 D: a bound, not a balance)".into()
        }
    };
    println!("method            energy balance (physics.md §5)");
    println!(
        "amplitude max     {} (zero-to-peak antinode, y/D = {:.4}){balance}",
        mm(r.amplitude_max_m),
        r.amplitude_over_diameter
    );
    println!(
        "frequency         {:.3} Hz (λ = {:.3} m)",
        r.frequency_hz, r.wavelength_m
    );
    let source = match r.wind_power_source {
        aeolian_solver::ebm::WindPowerSource::Cigre => "cigre",
        aeolian_solver::ebm::WindPowerSource::Scene => "scene",
    };
    println!(
        "wind power        {:.4e} W (ebm.wind_power = {source})",
        r.wind_power_w
    );
    println!(
        "self-damping      {:.4e} W ({} law)",
        r.self_damping_power_w, r.self_damping_law
    );
    if !r.dampers.is_empty() {
        let form = match r.damper_power_form {
            aeolian_solver::ebm::DamperPowerForm::Wave => "wave",
            aeolian_solver::ebm::DamperPowerForm::Simple => "simple",
        };
        println!(
            "dampers           {:.4e} W (ebm.damper_power = {form})",
            r.damper_power_w
        );
        for d in &r.dampers {
            println!(
                "  {:<6} {:>7.2} m  {:.4e} W  Z = {:.1}{:+.1}i N·s/m  E = {:.4}{}",
                d.kind,
                d.position_m,
                d.power_w,
                d.impedance_re_n_s_per_m,
                d.impedance_im_n_s_per_m,
                d.absorbed_fraction,
                if d.surrogate { "  (surrogate)" } else { "" }
            );
        }
    }
    println!("assumptions       {}", r.assumptions);
    for s in &r.stand_ins {
        println!("stand-in          {s}");
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes `trajectory.png` (3-D runs), `history.csv`, `scene.json` and `summary.json` (last)
/// into `dir`, each through a temporary name and a rename, so a reader never sees a
/// half-written file.
fn write_run_dir(dir: &Path, scene: &Scene, o: &Outcome, summary: &str) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let three_d = scene.three_d.is_some();
    // The plot first: it is the one part that can fail on the data, and then nothing is written.
    if three_d && o.status == Status::Ok {
        // The trajectory of each probe in the cross-section: vertical against lateral
        // displacement from the static state, mm (the paper's Figs. 16–17).
        let series: Vec<(String, Vec<(f64, f64)>)> = o
            .histories
            .iter()
            .map(|h| {
                (
                    format!("x = {:.2} m", h.position_m),
                    h.z_m
                        .iter()
                        .zip(&h.y_m)
                        .map(|(z, y)| (z * 1e3, y * 1e3))
                        .collect(),
                )
            })
            .collect();
        aeolian_sweep::plot::orbit_plot(
            &dir.join("trajectory.png"),
            &format!(
                "Trajectory in the cross-section, {:.0} s (static sag {:.3} m, blow-out {:.3} m removed)",
                o.time_s,
                o.sag_m.unwrap_or(0.0),
                o.blowout_m.unwrap_or(0.0)
            ),
            "lateral displacement z (mm, along the wind)",
            "vertical displacement y (mm)",
            &series,
        )?;
    }
    let mut csv = String::from(if three_d {
        "probe,position_m,t_s,y_m,z_m\n"
    } else {
        "probe,position_m,t_s,y_m\n"
    });
    for (k, h) in o.histories.iter().enumerate() {
        for (i, (t, y)) in h.t_s.iter().zip(&h.y_m).enumerate() {
            if three_d {
                let z = h.z_m.get(i).copied().unwrap_or(f64::NAN);
                csv.push_str(&format!("{k},{},{t},{y:e},{z:e}\n", h.position_m));
            } else {
                csv.push_str(&format!("{k},{},{t},{y:e}\n", h.position_m));
            }
        }
    }
    write_atomic(&dir.join("history.csv"), &csv)?;
    write_atomic(
        &dir.join("scene.json"),
        &serde_json::to_string_pretty(scene)?,
    )?;
    write_atomic(&dir.join("summary.json"), summary)?;
    Ok(())
}

fn mm(v: f64) -> String {
    format!("{:.3} mm", v * 1e3)
}

fn print_human(scene: &Scene, o: &Outcome) {
    println!(
        "status            {:?}{}",
        o.status,
        o.error
            .as_ref()
            .map(|e| format!(": {e}"))
            .unwrap_or_default()
    );
    if let Some(f) = o.strouhal_frequency_hz {
        println!("strouhal freq.    {f:.3} Hz");
    }
    println!(
        "amplitude max     {} at {:.2} m (zero-to-peak, above {:.2} Hz)",
        mm(o.amplitude_max_m),
        o.amplitude_max_position_m,
        o.band_low_hz
    );
    println!("amplitude mid     {}", mm(o.amplitude_midspan_m));
    for (p, a) in scene.output.probes_m.iter().zip(&o.amplitude_probes_m) {
        println!("  probe {p:>8.2} m {}", mm(*a));
    }
    match o.frequency_hz {
        Some(f) => println!(
            "frequency         {f:.3} Hz (record bin {:.3} Hz)",
            o.frequency_resolution_hz.unwrap_or(0.0)
        ),
        None => println!("frequency         -"),
    }
    println!(
        "steady            {}{}",
        o.steady,
        o.steady_time_s
            .map(|t| format!(" since {t:.1} s"))
            .unwrap_or_default()
    );
    println!(
        "energy            wind {:.4e} W, self-damping {:.4e} W",
        o.wind_power_w, o.self_damping_power_w
    );
    let fa = &o.fatigue;
    println!(
        "clamp bending     Y_b {:.3} mm pp at 89 mm, σ_a {:.2} MPa, ε {:.0} µε pp ({} the 150 µε limit); from f·y_max: {:.2} MPa",
        fa.bending_amplitude_pp_m * 1e3,
        fa.bending_stress_pa * 1e-6,
        fa.bending_strain_pp * 1e6,
        match fa.within_endurance_limit {
            Some(true) => "within",
            Some(false) => "OVER",
            None => "no verdict on",
        },
        fa.bending_stress_antinode_pa * 1e-6
    );
    if let (Some(n), Some(h)) = (fa.safe_border_line_cycles, fa.safe_border_line_hours) {
        println!("CIGRE safe border {n:.3e} cycles = {h:.3e} h of this vibration");
    }
    if scene.three_d.is_some() {
        println!(
            "3-D               lateral amplitude {} (broadband, span max)",
            mm(o.amplitude_lateral_m.unwrap_or(f64::NAN))
        );
        println!(
            "static            sag {:.4} m, blow-out {:.4} m, H {:.1} N, support tension {:.1} N{}",
            o.sag_m.unwrap_or(f64::NAN),
            o.blowout_m.unwrap_or(f64::NAN),
            o.horizontal_tension_n.unwrap_or(f64::NAN),
            o.support_tension_n.unwrap_or(f64::NAN),
            match (o.relaxation_steps, o.relaxation_residual) {
                (Some(n), Some(r)) => format!(" (dynamic relaxation: {n} steps, residual {r:.1e})"),
                _ => " (straight: no static load)".into(),
            }
        );
    }
    println!(
        "mesh              {} particles, dx = {:.4} m, dt = {:.3e} s ({:.2} of the limit)",
        o.particles,
        o.element_length_m,
        o.dt_s,
        o.dt_s / o.step_limit_s
    );
    println!(
        "run               {} steps in {:.2} s, {:.3e} particle-steps/s ({})",
        o.steps, o.wall_s, o.particle_steps_per_s, o.isa
    );
    for s in &o.stand_ins {
        println!("stand-in          {s}");
    }
}

/// The paper's published amplitudes (Xie et al. 2017), mm: Table III by wind speed, Table IV by
/// (damper, position).
const PAPER_TABLE_III: [(f64, f64); 6] = [
    (2.0, 8.5),
    (2.5, 9.3),
    (3.0, 10.8),
    (3.5, 13.5),
    (4.0, 18.5),
    (4.5, 22.6),
];
const PAPER_TABLE_IV: [(&str, f64, f64); 4] = [
    ("FR-3", 1.0, 3.9),
    ("FR-3", 2.0, 3.2),
    ("FR-4", 1.0, 6.5),
    ("FR-4", 2.0, 4.8),
];

fn cmd_tables(dir: &Path) -> Result<ExitCode> {
    let runs = aeolian_sweep::read_runs(dir)?;
    let num =
        |r: &serde_json::Map<String, serde_json::Value>, k: &str| r.get(k).and_then(|v| v.as_f64());
    let text = |r: &serde_json::Map<String, serde_json::Value>, k: &str| {
        r.get(k).and_then(|v| v.as_str()).unwrap_or("").to_string()
    };
    let mm = |v: Option<f64>| {
        v.map(|v| format!("{:.2}", v * 1e3))
            .unwrap_or_else(|| "-".into())
    };
    let steady = |r: &serde_json::Map<String, serde_json::Value>| match (
        r.get("steady").and_then(|v| v.as_bool()),
        num(r, "steady_time_s"),
    ) {
        (Some(true), Some(t)) => format!("{t:.0}"),
        _ => "no".into(),
    };
    // The energy balance method on each run's own scene (CIGRE wind power, the scene's damping
    // law and dampers, the wave form), physics.md §5.
    let ebm_mm = |r: &serde_json::Map<String, serde_json::Value>| -> String {
        let scene = r
            .get("scene_json")
            .and_then(|v| v.as_str())
            .and_then(|j| Scene::from_canonical_json(j).ok());
        let Some(scene) = scene else {
            return "-".into();
        };
        let opts = aeolian_solver::ebm::EbmSettings {
            wind_power: aeolian_solver::ebm::WindPowerSource::Cigre,
            ..scene.ebm.clone()
        };
        aeolian_solver::ebm::solve(&scene, &opts)
            .map(|e| format!("{:.2}", e.amplitude_max_m * 1e3))
            .unwrap_or_else(|_| "-".into())
    };
    // Bending strain at the clamp (peak-to-peak, µε) and its verdict against 150 µε (physics.md §7).
    let strain = |r: &serde_json::Map<String, serde_json::Value>| match (
        num(r, "bending_strain_pp"),
        r.get("within_endurance_limit").and_then(|v| v.as_bool()),
    ) {
        (Some(e), Some(ok)) => format!("{:.0} {}", e * 1e6, if ok { "ok" } else { "OVER" }),
        _ => "-".into(),
    };
    println!(
        "Table III (no damper): zero-to-peak amplitudes in mm; ours the span maximum (antinode)."
    );
    println!("EBM: the energy balance method (physics.md §5) on the same scene, CIGRE wind power.");
    println!(
        "{:>6} {:>8} {:>9} {:>9} {:>8} {:>9} {:>7} {:>6} {:>6} {:>10}",
        "U m/s",
        "f_st Hz",
        "span max",
        "mid-span",
        "f Hz",
        "steady s",
        "wall s",
        "EBM",
        "paper",
        "clamp µε"
    );
    for (u, paper) in PAPER_TABLE_III {
        let r = runs.iter().find(|r| {
            text(r, "damper_type") == "none"
                && num(r, "wind_speed_mps").is_some_and(|v| (v - u).abs() < 1e-9)
        });
        match r {
            Some(r) => println!(
                "{u:>6.1} {:>8.2} {:>9} {:>9} {:>8} {:>9} {:>7.1} {:>6} {paper:>6.1} {:>10}",
                num(r, "strouhal_frequency_hz").unwrap_or(f64::NAN),
                mm(num(r, "amplitude_max_m")),
                mm(num(r, "amplitude_midspan_m")),
                num(r, "frequency_hz")
                    .map(|f| format!("{f:.3}"))
                    .unwrap_or_else(|| "-".into()),
                steady(r),
                num(r, "wall_s").unwrap_or(f64::NAN),
                ebm_mm(r),
                strain(r),
            ),
            None => println!("{u:>6.1} (not in the dataset)"),
        }
    }
    println!();
    println!("Table IV (U = 2 m/s, one damper x_d from each clamp). FR-3/FR-4 are SURROGATE parameter sets (physics.md §6).");
    println!(
        "{:>6} {:>6} {:>9} {:>9} {:>11} {:>9} {:>6} {:>6} {:>10}",
        "damper",
        "x_d m",
        "span max",
        "at damper",
        "damper W",
        "steady s",
        "EBM",
        "paper",
        "clamp µε"
    );
    for (kind, x, paper) in PAPER_TABLE_IV {
        let r = runs.iter().find(|r| {
            text(r, "damper_type") == kind
                && num(r, "damper_position_m").is_some_and(|v| (v - x).abs() < 1e-9)
        });
        match r {
            Some(r) => println!(
                "{kind:>6} {x:>6.1} {:>9} {:>9} {:>11.3e} {:>9} {:>6} {paper:>6.1} {:>10}",
                mm(num(r, "amplitude_max_m")),
                r.get("amplitude_at_dampers_m")
                    .and_then(|v| v.as_array())
                    .and_then(|a| a.first())
                    .and_then(|v| v.as_f64())
                    .map(|v| format!("{:.3}", v * 1e3))
                    .unwrap_or_else(|| "-".into()),
                num(r, "damper_power_w").unwrap_or(f64::NAN),
                steady(r),
                ebm_mm(r),
                strain(r),
            ),
            None => println!("{kind:>6} {x:>6.1} (not in the dataset)"),
        }
    }
    // What these numbers (ours, the EBM's and the strains) rest on, from the runs themselves.
    let mut stand_ins: Vec<&str> = Vec::new();
    for r in &runs {
        for v in r
            .get("stand_ins")
            .and_then(|v| v.as_array())
            .into_iter()
            .flatten()
        {
            if let Some(t) = v.as_str() {
                if !stand_ins.contains(&t) {
                    stand_ins.push(t);
                }
            }
        }
    }
    if !stand_ins.is_empty() {
        println!();
        println!("Stand-ins these runs rest on (the EBM column uses the same scenes):");
        for t in stand_ins {
            println!("  {t}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The dampers `arg` names: a catalogue entry, or the (unmirrored) dampers of a scene file.
fn dampers_of(arg: &str) -> Result<Vec<aeolian_solver::model::damper::DamperParams>> {
    if let Some(p) = aeolian_solver::model::damper::catalogue(arg) {
        return Ok(vec![p]);
    }
    let path = Path::new(arg);
    if !path.exists() {
        bail!(
            "`{arg}` is neither a catalogue damper ({}) nor a scene file",
            aeolian_solver::model::damper::CATALOGUE_NAMES.join(", ")
        );
    }
    let scene = load_scene(path, &[])?;
    let v: Vec<_> = scene
        .dampers
        .iter()
        .filter(|d| !d.mirrored)
        .map(|d| d.params.clone())
        .collect();
    if v.is_empty() {
        bail!("{arg}: the scene has no [[dampers]]");
    }
    Ok(v)
}

fn cmd_damper(
    arg: &str,
    f_min: f64,
    f_max: f64,
    points: usize,
    json: bool,
    out: Option<&Path>,
) -> Result<ExitCode> {
    if !(f_min > 0.0 && f_max > f_min && f_max.is_finite()) {
        bail!("--freq-min-hz {f_min} / --freq-max-hz {f_max}: allowed 0 < min < max");
    }
    if points < 2 {
        bail!("--points {points}: allowed ≥ 2");
    }
    let dampers = dampers_of(arg)?;
    let freqs: Vec<f64> = (0..points)
        .map(|k| f_min * (f_max / f_min).powf(k as f64 / (points - 1) as f64))
        .collect();
    let mut reports = Vec::new();
    for d in &dampers {
        let table: Vec<serde_json::Value> = freqs
            .iter()
            .map(|&f| {
                let z = d.impedance(f);
                serde_json::json!({
                    "freq_hz": f, "z_re_n_s_per_m": z.re, "z_im_n_s_per_m": z.im, "z_abs_n_s_per_m": z.norm(),
                    "z_phase_deg": z.arg().to_degrees(), "power_per_velocity_sq_w_s2_per_m2": d.power_per_velocity_sq(f),
                })
            })
            .collect();
        let sides: Vec<[f64; 2]> = d.sides.iter().map(|s| s.eigenfrequencies_hz()).collect();
        reports.push(serde_json::json!({
            "name": d.name, "surrogate": d.surrogate, "clamp_mass_kg": d.clamp_mass_kg, "total_mass_kg": d.total_mass_kg(),
            "resonances_hz": d.resonances_hz(), "side_eigenfrequencies_hz": sides, "impedance": table,
        }));
    }
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let mut csv = String::from("damper,freq_hz,z_re_n_s_per_m,z_im_n_s_per_m,z_abs_n_s_per_m,z_phase_deg,power_per_velocity_sq_w_s2_per_m2,surrogate\n");
        let mut series = Vec::new();
        for (d, r) in dampers.iter().zip(&reports) {
            let mut pts = Vec::new();
            for row in r["impedance"].as_array().unwrap() {
                let g = |k: &str| row[k].as_f64().unwrap();
                csv.push_str(&format!(
                    "{},{},{},{},{},{},{},{}\n",
                    d.name,
                    g("freq_hz"),
                    g("z_re_n_s_per_m"),
                    g("z_im_n_s_per_m"),
                    g("z_abs_n_s_per_m"),
                    g("z_phase_deg"),
                    g("power_per_velocity_sq_w_s2_per_m2"),
                    d.surrogate
                ));
                pts.push((g("freq_hz"), g("power_per_velocity_sq_w_s2_per_m2")));
            }
            let label = if d.surrogate {
                format!("{} (surrogate)", d.name)
            } else {
                d.name.clone()
            };
            series.push((label, pts));
        }
        write_atomic(&dir.join("impedance.csv"), &csv)?;
        aeolian_sweep::line_plot(
            &dir.join("power.png"),
            "Damper power characteristic: mean power per (clamp velocity amplitude)^2",
            "frequency (Hz)",
            "P / V^2 = Re Z / 2 (W s^2/m^2)",
            &series,
        )?;
    }
    if json {
        let v = if reports.len() == 1 {
            reports.remove(0)
        } else {
            serde_json::Value::Array(reports)
        };
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        for d in &dampers {
            println!(
                "damper {}{}: clamp {:.3} kg, total {:.3} kg",
                d.name,
                if d.surrogate {
                    " (SURROGATE parameter set, physics.md §6)"
                } else {
                    ""
                },
                d.clamp_mass_kg,
                d.total_mass_kg()
            );
            println!(
                "  clamp-held eigenfrequencies: {}",
                d.resonances_hz()
                    .iter()
                    .map(|f| format!("{f:.2} Hz"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            println!(
                "  {:>8} {:>12} {:>12} {:>10}",
                "f Hz", "Re Z N·s/m", "Im Z N·s/m", "P/V² W·s²/m²"
            );
            for &f in freqs.iter().step_by((points / 12).max(1)) {
                let z = d.impedance(f);
                println!(
                    "  {f:>8.2} {:>12.2} {:>12.2} {:>10.2}",
                    z.re,
                    z.im,
                    d.power_per_velocity_sq(f)
                );
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
