//! `aeolian`: the command line. Thin: parsing arguments, reading files, printing and writing
//! results; the physics is in `aeolian-solver`, sweeps in `aeolian-sweep`.

use aeolian_solver::{simulate, Outcome, Scene, Status};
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

/// Writes `summary.json`, `scene.json` and `history.csv` into `dir`, each through a temporary
/// name and a rename, so a reader never sees a half-written file.
fn write_run_dir(dir: &Path, scene: &Scene, o: &Outcome, summary: &str) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut csv = String::from("probe,position_m,t_s,y_m\n");
    for (k, h) in o.histories.iter().enumerate() {
        for (t, y) in h.t_s.iter().zip(&h.y_m) {
            csv.push_str(&format!("{k},{},{t},{y:e}\n", h.position_m));
        }
    }
    write_atomic(&dir.join("history.csv"), csv.as_bytes())?;
    write_atomic(
        &dir.join("scene.json"),
        serde_json::to_string_pretty(scene)?.as_bytes(),
    )?;
    write_atomic(&dir.join("summary.json"), summary.as_bytes())?;
    Ok(())
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_file_name(format!(
        ".{}.tmp",
        path.file_name().unwrap().to_string_lossy()
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot rename to {}", path.display()))?;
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
