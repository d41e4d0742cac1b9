//! `aeolian`: the command line. Thin: parsing arguments, reading files and printing; the physics
//! is in `aeolian-solver`, sweeps and the paper's tables in `aeolian-sweep`, a run's directory in
//! [`run_dir`], the damper report in [`damper_report`], the text of `run` and `ebm` in
//! [`summary`].

mod damper_report;
mod run_dir;
mod summary;
mod wind_power_report;

use aeolian_solver::{simulate, solve_ebm, DamperParams, Scene, Status};
use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use damper_report::DamperReport;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use summary::{EbmSummary, RunSummary};

/// `aeolian --version`: the version and the git commit it was built from.
fn version() -> &'static str {
    Box::leak(
        format!(
            "{} (commit {})",
            env!("CARGO_PKG_VERSION"),
            aeolian_sweep::store::GIT_COMMIT.unwrap_or("unknown")
        )
        .into_boxed_str(),
    )
}

#[derive(Parser)]
#[command(
    name = "aeolian",
    version = version(),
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
    /// The energy balance method (docs/physics.md §5) on a scene file: the steady antinode amplitude
    /// of one standing wave at f_st, with the wind power, self-damping and damper powers at the
    /// balance. The wind power is the scene's own (`wind.power_curve`, `wind.turbulence_intensity`);
    /// the `[ebm]` table (or `--set ebm.…`) picks the damper formula (`wave`, default, or `simple`)
    /// and `frequency_hz`. No `[time]` table is needed.
    Ebm {
        /// The scene (TOML), as for `aeolian run`.
        scene: PathBuf,
        /// Override a scene key by dotted path, e.g. `--set wind.power_curve=pon-1989`.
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
        /// Do not compact the dataset when every run is stored (`aeolian compact` does it later).
        #[arg(long)]
        no_compact: bool,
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
    /// Verify a dataset: every part against its checksum, run ids stored twice, runs of the
    /// sweep not stored, files that are no part. Exit 0 when whole (failed runs are data), 1 on
    /// a problem.
    Check {
        /// The dataset directory.
        dir: PathBuf,
    },
    /// Merge a dataset's parts into a few large files (atomically; resume, checksums and the
    /// `runs/*.parquet` glob keep working). A finished sweep does it by itself.
    Compact {
        /// The dataset directory.
        dir: PathBuf,
    },
    /// Damper placement (docs/placement.md): for each candidate damper, the distance from the
    /// clamp that keeps the worst case over the study's winds lowest. The energy balance maps and
    /// brackets; the time domain (runs stored in DIR as a dataset, resumable) decides; Brent
    /// refines one damper per end, Nelder–Mead two. Writes DIR/placement.json and
    /// DIR/placement.png.
    Place {
        /// The study file (TOML).
        study: PathBuf,
        /// Dataset directory (default results/<name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads for the runs (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Print placement.json instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Any dataset's configurations (every input that varies, except the wind) ranked by their
    /// worst case over wind speed, lowest first.
    Report {
        /// The dataset directory.
        dir: PathBuf,
        /// The runs column to rank by (its worst over wind speed).
        #[arg(long, default_value = "amplitude_m")]
        by: String,
        /// Print the ranking as JSON.
        #[arg(long, conflicts_with = "csv")]
        json: bool,
        /// Print the ranking as CSV.
        #[arg(long)]
        csv: bool,
    },
    /// Print the paper's Tables III and IV from a dataset of `sweeps/paper.toml`, ours beside theirs.
    Tables {
        /// The dataset directory.
        dir: PathBuf,
    },
    /// The direct test of the scene's wind model: drive the span in one prescribed standing wave
    /// at f_st at amplitudes 0.01–0.8 D and print the power the force takes in against the
    /// scene's wind power curve (docs/physics.md §3.4). No `[time]` table is needed.
    WindPower {
        /// The scene (TOML), as for `aeolian run`.
        scene: PathBuf,
        /// Override a scene key by dotted path, e.g. `--set wind.model=wake-oscillator`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Print the points as JSON.
        #[arg(long)]
        json: bool,
        /// Write wind_power.csv and wind_power.png (log axes) into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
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
            no_compact,
        } => {
            let opts = aeolian_sweep::SweepOptions {
                out,
                jobs,
                shard,
                fail_fast,
                force,
                no_compact,
                quiet: false,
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
        Cmd::WindPower {
            scene,
            sets,
            json,
            out,
        } => load_scene_untimed(&scene, &sets)
            .and_then(|s| wind_power_report::run(&s, json, out.as_deref())),
        Cmd::Check { dir } => aeolian_sweep::check::check(&dir).map(|r| {
            emit(&r);
            ExitCode::from(if r.ok() { 0 } else { 1 })
        }),
        Cmd::Compact { dir } => aeolian_sweep::compact::compact(&dir).map(|r| {
            eprintln!("{r}");
            ExitCode::SUCCESS
        }),
        Cmd::Place {
            study,
            out,
            jobs,
            json,
        } => {
            if jobs == Some(0) {
                Err(anyhow::anyhow!("--jobs 0 is not allowed: at least 1"))
            } else {
                aeolian_sweep::place(&study, &aeolian_sweep::PlaceOptions { out, jobs }).map(|r| {
                    if json {
                        emit(format!("{:#}\n", r.json()));
                    } else {
                        emit(&r);
                    }
                    ExitCode::SUCCESS
                })
            }
        }
        Cmd::Report { dir, by, json, csv } => aeolian_sweep::report::report(&dir, &by).map(|r| {
            if json {
                emit(format!("{:#}\n", r.json()));
            } else if csv {
                emit(r.csv());
            } else {
                emit(&r);
            }
            ExitCode::SUCCESS
        }),
        Cmd::Tables { dir } => aeolian_sweep::paper::Tables::read(&dir).map(|t| {
            emit(&t);
            ExitCode::SUCCESS
        }),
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

/// Writes to stdout. A reader that closed the pipe (`aeolian tables DIR | head`) ends the
/// output quietly with status 0, never a panic.
fn emit(text: impl std::fmt::Display) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    if let Err(e) = write!(o, "{text}").and_then(|()| o.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write the output: {e}");
        std::process::exit(2);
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
    load(path, sets, Scene::from_toml_str)
}

/// A scene for a command that does not integrate in time: `[time]` may be left out.
fn load_scene_untimed(path: &Path, sets: &[String]) -> Result<Scene> {
    load(path, sets, Scene::from_toml_str_untimed)
}

type Resolve = fn(&str, &str, &[(String, String)]) -> Result<Scene, aeolian_solver::SceneError>;

fn load(path: &Path, sets: &[String], resolve: Resolve) -> Result<Scene> {
    let sets = parse_sets(sets)?;
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read scene file {}", path.display()))?;
    Ok(resolve(&text, &path.display().to_string(), &sets)?)
}

fn cmd_run(path: &Path, sets: &[String], json: bool, out: Option<&Path>) -> Result<ExitCode> {
    let scene = load_scene(path, sets)?;
    let outcome = simulate(&scene);
    let summary = serde_json::to_string_pretty(&outcome)?;
    if let Some(dir) = out {
        run_dir::write_run_dir(dir, &scene, &outcome, &summary)?;
    }
    if json {
        emit(format!("{summary}\n"));
    } else {
        emit(RunSummary {
            scene: &scene,
            outcome: &outcome,
        });
    }
    Ok(if outcome.status == Status::Ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn cmd_ebm(path: &Path, sets: &[String], json: bool) -> Result<ExitCode> {
    let scene = load_scene_untimed(path, sets)?;
    let from = if sets.is_empty() {
        path.display().to_string()
    } else {
        format!("{} (with --set)", path.display())
    };
    let r = solve_ebm(&scene, &scene.ebm).map_err(|e| anyhow::anyhow!("{from}: {e}"))?;
    if json {
        emit(format!("{}\n", serde_json::to_string_pretty(&r)?));
    } else {
        emit(EbmSummary(&r));
    }
    Ok(ExitCode::SUCCESS)
}

/// The dampers `arg` names: a catalogue entry, or the (unmirrored) dampers of a scene file.
fn dampers_of(arg: &str) -> Result<Vec<DamperParams>> {
    if let Some(p) = aeolian_solver::catalogue(arg) {
        return Ok(vec![p]);
    }
    let path = Path::new(arg);
    if !path.exists() {
        bail!(
            "`{arg}` is neither a catalogue damper ({}) nor a scene file",
            aeolian_solver::CATALOGUE_NAMES.join(", ")
        );
    }
    let scene = load_scene_untimed(path, &[])?;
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
    f_min_hz: f64,
    f_max_hz: f64,
    points: usize,
    json: bool,
    out: Option<&Path>,
) -> Result<ExitCode> {
    let freqs_hz = damper_report::log_frequencies_hz(f_min_hz, f_max_hz, points)?;
    let reports: Vec<DamperReport> = dampers_of(arg)?
        .iter()
        .map(|d| DamperReport::new(d, &freqs_hz))
        .collect();
    if let Some(dir) = out {
        damper_report::write_dir(dir, &reports)?;
    }
    if json {
        emit(format!("{}\n", damper_report::to_json(&reports)?));
    } else {
        reports.iter().for_each(emit);
    }
    Ok(ExitCode::SUCCESS)
}
