//! End-to-end tests of `aeolian run`: the built binary on the example scene and on small
//! scenes written to temporary directories. Every run here is short (a 30 m span or half a
//! second of the paper's case), so the whole file runs in seconds in release.
//!
//! Independent references: the Strouhal frequency f_st = St·U/D (St = 0.2, D = 25 mm for the
//! `LGJ-500/45-paper` preset), the stability limit Δx/√(EA/m) from the preset's Table I values,
//! and the mesh arithmetic (L/Δx + 1 particles, T/Δt steps).

use serde_json::Value;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

// ------------------------------------------------------------------ helpers ----------------

/// The paper's conductor (Table I): D, m, EA inputs, RTS.
const D_M: f64 = 0.025;
const MASS_KG_PER_M: f64 = 1.688;
const E_PA: f64 = 6.3e10;
const AREA_M2: f64 = 531.68e-6;
const RTS_N: f64 = 128_100.0;

/// A small scene: 30 m span, 1 m elements, half a second of 2 m/s wind, tension given in N
/// (so that `span.tension_n` can be overridden alone), no `[output]` table.
const SMALL: &str = "\
[span]
length_m = 30.0
tension_n = 20000.0

[mesh]
element_length_m = 1.0

[time]
duration_s = 0.5

[wind]
speed_mps = 2.0
";

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

impl Run {
    fn json(&self) -> Value {
        serde_json::from_str(&self.stdout).unwrap_or_else(|e| {
            panic!(
                "stdout is not one JSON object ({e}):\n{}\nstderr:\n{}",
                self.stdout, self.stderr
            )
        })
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn example() -> PathBuf {
    root().join("examples/paper.toml")
}

/// Runs `aeolian run ARGS...` from the repository root.
fn run<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let out = Command::new(env!("CARGO_BIN_EXE_aeolian"))
        .arg("run")
        .args(args)
        .current_dir(root())
        .output()
        .expect("the aeolian binary starts");
    Run {
        code: out.status.code().unwrap_or_else(|| {
            panic!(
                "killed by a signal: {:?}\nstderr:\n{}",
                out.status,
                String::from_utf8_lossy(&out.stderr)
            )
        }),
        stdout: String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    }
}

/// `ARGS` with `--set` before each of `sets`.
fn with_sets(scene: &Path, sets: &[&str], extra: &[&OsStr]) -> Vec<std::ffi::OsString> {
    let mut v = vec![scene.as_os_str().to_owned()];
    for s in sets {
        v.push("--set".into());
        v.push((*s).into());
    }
    v.extend(extra.iter().map(|s| s.to_os_string()));
    v
}

/// Writes `text` as `name` in `dir` and returns its path.
fn write_scene(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

/// Every number written in `s` (tokens of digits, `.`, `e`, signs).
fn numbers_in(s: &str) -> Vec<f64> {
    s.split(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+')))
        .filter_map(|t| {
            t.trim_matches(|c| c == '.' || c == '-' || c == '+')
                .parse::<f64>()
                .ok()
        })
        .collect()
}

fn has_number_near(s: &str, want: f64, rel: f64) -> bool {
    numbers_in(s)
        .iter()
        .any(|&x| (x - want).abs() <= rel * want.abs())
}

/// Runs a bad scene with `--json --out DIR` and checks it is refused: exit 2, one `error:` line
/// on stderr naming `key` (in backticks) and each of `needles`, nothing on stdout, DIR not made.
fn assert_refused(scene: &Path, sets: &[&str], key: &str, needles: &[&str]) -> String {
    let t = tmp();
    let out = t.path().join("out");
    let r = run(with_sets(
        scene,
        sets,
        &["--json".as_ref(), "--out".as_ref(), out.as_os_str()],
    ));
    let what = format!("{} {:?}", scene.display(), sets);
    assert_eq!(
        r.code, 2,
        "{what}: exit code\nstdout:\n{}\nstderr:\n{}",
        r.stdout, r.stderr
    );
    assert!(
        r.stderr.starts_with("error: "),
        "{what}: stderr should start with `error: `:\n{}",
        r.stderr
    );
    assert!(
        r.stderr.contains(&format!("`{key}")),
        "{what}: stderr should name `{key}`:\n{}",
        r.stderr
    );
    for n in needles {
        assert!(
            r.stderr.contains(n),
            "{what}: stderr should contain {n:?}:\n{}",
            r.stderr
        );
    }
    assert!(
        !r.stderr.contains("panicked"),
        "{what}: a panic is not a clear error:\n{}",
        r.stderr
    );
    assert!(
        r.stdout.is_empty(),
        "{what}: nothing on stdout when refused, got:\n{}",
        r.stdout
    );
    assert!(
        !out.exists(),
        "{what}: --out {} was created for a refused scene",
        out.display()
    );
    r.stderr
}

fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` should be a number in {v:#}"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

/// The summary without the two timing fields, which legitimately differ between runs.
fn without_timing(mut v: Value) -> Value {
    let o = v.as_object_mut().expect("the summary is an object");
    o.remove("wall_s");
    o.remove("particle_steps_per_s");
    v
}

// ------------------------------------------------------------------ the happy path ---------

#[test]
fn json_summary_of_the_example() {
    let r = run([
        example().as_os_str(),
        "--set".as_ref(),
        "time.duration_s=0.5".as_ref(),
        "--json".as_ref(),
    ]);
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    let v = r.json();
    for key in [
        "status",
        "amplitude_max_m",
        "amplitude_midspan_m",
        "amplitude_probes_m",
        "frequency_hz",
        "strouhal_frequency_hz",
        "steady",
        "steady_time_s",
        "dt_s",
        "element_length_m",
        "particles",
        "steps",
        "wall_s",
        "particle_steps_per_s",
    ] {
        assert!(v.get(key).is_some(), "summary lacks `{key}`: {v:#}");
    }
    assert_eq!(v["status"], "ok");
    assert!(
        v.get("error").is_none() || v["error"].is_null(),
        "no error when ok: {v:#}"
    );
    // f_st = St·U/D = 0.2 · 2 / 0.025.
    assert!(
        close(f(&v, "strouhal_frequency_hz"), 0.2 * 2.0 / D_M, 1e-12),
        "{v:#}"
    );
    assert_eq!(v["particles"], 301, "300 elements of 1 m");
    assert_eq!(v["steps"], 5000, "0.5 s at 1e-4 s");
    assert!(close(f(&v, "dt_s"), 1.0e-4, 1e-12));
    assert!(close(f(&v, "element_length_m"), 1.0, 1e-12));
    let probes = v["amplitude_probes_m"]
        .as_array()
        .expect("amplitude_probes_m is a list");
    assert_eq!(probes.len(), 1, "one probe in the example");
    let amp_max = f(&v, "amplitude_max_m");
    let amp_mid = f(&v, "amplitude_midspan_m");
    // The example's one probe is at mid-span.
    assert!(close(probes[0].as_f64().unwrap(), amp_mid, 1e-9), "{v:#}");
    assert!(
        amp_max.is_finite() && amp_max > 0.0 && amp_mid >= 0.0,
        "{v:#}"
    );
    assert!(
        amp_max >= amp_mid * (1.0 - 1e-9),
        "the span maximum is at least the mid-span value: {v:#}"
    );
    assert!(
        amp_max < 10.0 * D_M,
        "an ok run stays within the divergence bound: {v:#}"
    );
    assert!(v["steady"].is_boolean());
    assert!(v["steady_time_s"].is_null() || v["steady_time_s"].is_number());
    assert!(v["frequency_hz"].is_null() || v["frequency_hz"].as_f64().unwrap() > 0.0);
    assert!(f(&v, "wall_s") > 0.0);
    assert!(f(&v, "particle_steps_per_s") > 0.0);
    assert!(
        r.stderr.is_empty() || !r.stderr.contains("error"),
        "stderr:\n{}",
        r.stderr
    );
}

#[test]
fn human_summary_without_json() {
    let r = run([
        example().as_os_str(),
        "--set".as_ref(),
        "time.duration_s=0.5".as_ref(),
    ]);
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    assert!(
        serde_json::from_str::<Value>(&r.stdout).is_err(),
        "without --json the output is not JSON:\n{}",
        r.stdout
    );
    let text = r.stdout.to_lowercase();
    assert!(text.contains("amplitude"), "{}", r.stdout);
    assert!(
        text.contains("16.0"),
        "the Strouhal frequency 16 Hz is reported:\n{}",
        r.stdout
    );
    let lines = r.stdout.lines().count();
    assert!(
        (3..=40).contains(&lines),
        "a short summary, got {lines} lines:\n{}",
        r.stdout
    );
}

#[test]
fn set_overrides_a_key_in_the_file() {
    let r = run([
        example().as_os_str(),
        "--set".as_ref(),
        "time.duration_s=0.5".as_ref(),
        "--set".as_ref(),
        "span.length_m=30".as_ref(),
        // The example's probe is at 150 m: it must move onto the shorter span.
        "--set".as_ref(),
        "output.probes_m=[15.0]".as_ref(),
        "--set".as_ref(),
        "wind.speed_mps=3".as_ref(),
        "--json".as_ref(),
    ]);
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    let v = r.json();
    assert_eq!(v["status"], "ok");
    assert!(
        close(f(&v, "strouhal_frequency_hz"), 0.2 * 3.0 / D_M, 1e-9),
        "24 Hz at 3 m/s: {v:#}"
    );
    assert_eq!(v["particles"], 31, "span.length_m=30 with 1 m elements");
}

#[test]
fn the_last_set_of_a_key_wins() {
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let r = run(with_sets(
        &s,
        &["wind.speed_mps=3", "wind.speed_mps=4"],
        &["--json".as_ref()],
    ));
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    assert!(close(
        f(&r.json(), "strouhal_frequency_hz"),
        0.2 * 4.0 / D_M,
        1e-9
    ));
}

#[test]
fn set_adds_keys_absent_from_the_file() {
    // SMALL has no [output] table and no wind.band_q.
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let out = t.path().join("out");
    let r = run(with_sets(
        &s,
        &[
            "output.history_rate_hz=100",
            "output.probes_m=[10.0, 20.0]",
            "wind.power_curve=paper",
            "wind.band_q=0",
        ],
        &["--json".as_ref(), "--out".as_ref(), out.as_os_str()],
    ));
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    let v = r.json();
    assert_eq!(v["status"], "ok");
    assert_eq!(
        v["amplitude_probes_m"].as_array().unwrap().len(),
        2,
        "two probes set: {v:#}"
    );

    let scene: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("scene.json")).unwrap()).unwrap();
    assert_eq!(
        scene["output"]["history_rate_hz"].as_f64(),
        Some(100.0),
        "{scene:#}"
    );
    assert_eq!(
        scene["output"]["probes_m"],
        serde_json::json!([10.0, 20.0]),
        "{scene:#}"
    );
    assert_eq!(scene["wind"]["band_q"].as_f64(), Some(0.0), "{scene:#}");

    // The history is sampled near 100 Hz: about 0.5 s × 100 Hz + 1 rows per probe.
    let csv = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let rows = csv.lines().skip(1).filter(|l| !l.trim().is_empty()).count();
    assert!(
        (2 * 40..=2 * 60).contains(&rows),
        "about 51 rows per probe at 100 Hz over 0.5 s, got {rows}"
    );
}

#[test]
fn a_stable_explicit_step_runs() {
    // 0.9 of the limit Δx/√(EA/m) runs (with Δx = 1 m).
    let limit = 1.0 / (E_PA * AREA_M2 / MASS_KG_PER_M).sqrt();
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let step = format!("time.step_s={:e}", 0.9 * limit);
    let r = run(with_sets(&s, &[&step], &["--json".as_ref()]));
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    let v = r.json();
    assert_eq!(v["status"], "ok");
    assert!(close(f(&v, "dt_s"), 0.9 * limit, 1e-12), "{v:#}");
}

// ------------------------------------------------------------------ --out ------------------

#[test]
fn out_writes_history_summary_and_scene() {
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let out = t.path().join("nested").join("run");
    let r = run(with_sets(
        &s,
        &[],
        &["--json".as_ref(), "--out".as_ref(), out.as_os_str()],
    ));
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    let printed = r.json();

    // summary.json: the same object as printed (same run), so the same status.
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json written"),
    )
    .expect("summary.json parses");
    assert_eq!(summary["status"], printed["status"]);
    assert_eq!(summary, printed, "summary.json is the --json object");

    // scene.json: the resolved scene.
    let scene: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("scene.json")).expect("scene.json written"),
    )
    .expect("scene.json parses");
    assert_eq!(scene["span"]["length_m"].as_f64(), Some(30.0), "{scene:#}");
    assert_eq!(
        scene["span"]["tension_n"].as_f64(),
        Some(20000.0),
        "{scene:#}"
    );

    // history.csv: a header, then rows with as many fields, all numbers, time increasing.
    let csv = std::fs::read_to_string(out.join("history.csv")).expect("history.csv written");
    let mut lines = csv.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    assert!(
        header.iter().any(|h| h.starts_with("t")),
        "a time column in {header:?}"
    );
    assert!(
        header.iter().all(|h| h.parse::<f64>().is_err()),
        "the header is names, not numbers: {header:?}"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|x| {
                    x.trim()
                        .parse::<f64>()
                        .unwrap_or_else(|_| panic!("non-numeric field in {l:?}"))
                })
                .collect()
        })
        .collect();
    assert!(
        rows.len() > 100,
        "0.5 s at 500 Hz gives about 250 rows, got {}",
        rows.len()
    );
    assert!(
        rows.iter().all(|r| r.len() == header.len()),
        "every row has {} fields",
        header.len()
    );
    assert!(rows.iter().flatten().all(|x| x.is_finite()));
    let ti = header.iter().position(|h| *h == "t_s").unwrap_or(0);
    assert!(
        rows.windows(2).all(|w| w[1][ti] > w[0][ti]),
        "time increases down one probe's rows"
    );
    let t_last = rows.last().unwrap()[ti];
    assert!(
        (0.45..=0.5 + 1e-9).contains(&t_last),
        "the history reaches the end of the run, last t = {t_last}"
    );

    // No temporary files left behind.
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "left-over temporary file {name}");
    }
}

#[test]
fn out_into_an_existing_directory() {
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let out = t.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let r = run(with_sets(&s, &[], &["--out".as_ref(), out.as_os_str()]));
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    assert!(out.join("summary.json").is_file() && out.join("history.csv").is_file());
    assert!(
        r.stdout.to_lowercase().contains("amplitude"),
        "the human summary is still printed:\n{}",
        r.stdout
    );
}

// ------------------------------------------------------------------ bad input --------------

#[test]
fn step_above_the_stability_limit_names_both_numbers() {
    let limit = 1.0 / (E_PA * AREA_M2 / MASS_KG_PER_M).sqrt(); // Δx = 1 m: 2.2449e-4 s
    let err = assert_refused(
        &example(),
        &["time.step_s=1e-3"],
        "time.step_s",
        &["stability"],
    );
    assert!(
        has_number_near(&err, 1e-3, 1e-9),
        "the given step 1e-3 is named:\n{err}"
    );
    assert!(
        has_number_near(&err, limit, 1e-6),
        "the limit {limit:e} is named:\n{err}"
    );

    // Just above the limit (1.05 ×) is refused too.
    let step = format!("time.step_s={:e}", 1.05 * limit);
    assert_refused(
        &example(),
        &[&step, "time.duration_s=0.5"],
        "time.step_s",
        &[],
    );
}

#[test]
fn non_positive_step_is_refused() {
    assert_refused(&example(), &["time.step_s=0"], "time.step_s", &["> 0"]);
    assert_refused(&example(), &["time.step_s=-1e-4"], "time.step_s", &["> 0"]);
}

#[test]
fn non_positive_span_length_is_refused() {
    assert_refused(&example(), &["span.length_m=0"], "span.length_m", &["> 0"]);
    assert_refused(
        &example(),
        &["span.length_m=-300"],
        "span.length_m",
        &["> 0"],
    );
}

#[test]
fn non_finite_values_are_refused() {
    assert_refused(&example(), &["span.length_m=nan"], "span.length_m", &[]);
    assert_refused(&example(), &["span.length_m=inf"], "span.length_m", &[]);
    assert_refused(&example(), &["wind.speed_mps=nan"], "wind.speed_mps", &[]);
}

#[test]
fn non_positive_tension_is_refused() {
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    assert_refused(&s, &["span.tension_n=0"], "span.tension_n", &["> 0"]);
    assert_refused(&s, &["span.tension_n=-20000"], "span.tension_n", &["> 0"]);
    assert_refused(
        &example(),
        &["span.tension_pct_rts=0"],
        "span.tension_pct_rts",
        &["> 0"],
    );
    assert_refused(
        &example(),
        &["span.tension_pct_rts=-18"],
        "span.tension_pct_rts",
        &["> 0"],
    );
}

#[test]
fn non_positive_mass_is_refused() {
    assert_refused(
        &example(),
        &["conductor.mass_kg_per_m=0"],
        "conductor.mass_kg_per_m",
        &["> 0"],
    );
    assert_refused(
        &example(),
        &["conductor.mass_kg_per_m=-1.688"],
        "conductor.mass_kg_per_m",
        &["> 0"],
    );
}

#[test]
fn tension_above_the_rated_strength_is_refused() {
    let err = assert_refused(
        &example(),
        &["span.tension_pct_rts=120"],
        "span.tension_pct_rts",
        &["100"],
    );
    assert!(err.contains("120"), "the given value is named:\n{err}");

    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let err = assert_refused(
        &s,
        &["span.tension_n=200000"],
        "span.tension_n",
        &["200000"],
    );
    assert!(
        has_number_near(&err, RTS_N, 1e-9),
        "the rated strength {RTS_N} N is named:\n{err}"
    );
    // The rated strength is the conductor's, also when overridden.
    let err = assert_refused(
        &s,
        &["conductor.rated_strength_n=10000"],
        "span.tension_n",
        &[],
    );
    assert!(has_number_near(&err, 10000.0, 1e-9), "{err}");
}

#[test]
fn both_tension_keys_are_refused() {
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let err = assert_refused(
        &s,
        &["span.tension_pct_rts=10"],
        "span.tension",
        &["tension_n", "tension_pct_rts"],
    );
    assert!(err.contains("one"), "says to give exactly one:\n{err}");
    // The same, written in the file.
    let both = SMALL.replace(
        "tension_n = 20000.0",
        "tension_n = 20000.0\ntension_pct_rts = 18.0",
    );
    let s2 = write_scene(t.path(), "both.toml", &both);
    assert_refused(&s2, &[], "span.tension", &["tension_n", "tension_pct_rts"]);
}

#[test]
fn no_tension_is_refused() {
    let t = tmp();
    let none = SMALL.replace("tension_n = 20000.0\n", "");
    let s = write_scene(t.path(), "none.toml", &none);
    assert_refused(&s, &[], "span.tension", &[]);
}

#[test]
fn probe_off_the_span_is_refused() {
    let err = assert_refused(
        &example(),
        &["output.probes_m=[400.0]"],
        "output.probes_m",
        &["400", "300"],
    );
    assert!(err.contains("span"), "{err}");
    assert_refused(
        &example(),
        &["output.probes_m=[-1.0]"],
        "output.probes_m",
        &["300"],
    );
    // The second of two probes is the bad one.
    assert_refused(
        &example(),
        &["output.probes_m=[150.0, 301.0]"],
        "output.probes_m",
        &["301"],
    );
}

#[test]
fn fewer_than_four_elements_is_refused() {
    let err = assert_refused(
        &example(),
        &["mesh.element_length_m=100"],
        "mesh.element_length_m",
        &["4"],
    );
    assert!(
        has_number_near(&err, 75.0, 1e-9),
        "the allowed maximum L/4 = 75 m is named:\n{err}"
    );
    assert_refused(
        &example(),
        &["mesh.element_length_m=0"],
        "mesh.element_length_m",
        &["> 0"],
    );
    assert_refused(
        &example(),
        &["mesh.element_length_m=1000"],
        "mesh.element_length_m",
        &[],
    );
}

#[test]
fn unknown_key_in_the_file_is_refused() {
    let t = tmp();
    let text = SMALL.replace("speed_mps = 2.0", "speedd = 2");
    let s = write_scene(t.path(), "typo.toml", &text);
    let err = assert_refused(&s, &[], "wind.speedd", &["typo.toml"]);
    assert!(
        err.contains("speed_mps"),
        "the known keys are listed:\n{err}"
    );

    // The brief's minimal form: a scene that is only `[wind]\nspeedd = 2`.
    let s = write_scene(t.path(), "only.toml", "[wind]\nspeedd = 2\n");
    assert_refused(&s, &[], "wind.speedd", &[]);
}

#[test]
fn unknown_section_in_the_file_is_refused() {
    let t = tmp();
    let text = format!("{SMALL}\n[windy]\nspeed_mps = 2.0\n");
    let s = write_scene(t.path(), "section.toml", &text);
    let err = assert_refused(&s, &[], "windy", &[]);
    assert!(
        err.contains("wind") && err.contains("span"),
        "the known sections are listed:\n{err}"
    );
}

#[test]
fn invalid_toml_is_refused() {
    let t = tmp();
    let s = write_scene(t.path(), "broken.toml", "[span\nlength_m = 30.0\n");
    let tdir = tmp();
    let out = tdir.path().join("out");
    let r = run([s.as_os_str(), "--out".as_ref(), out.as_os_str()]);
    assert_eq!(r.code, 2, "stderr:\n{}", r.stderr);
    assert!(
        r.stderr.starts_with("error: ") && r.stderr.contains("broken.toml"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());
}

#[test]
fn set_path_that_does_not_exist_is_refused() {
    let err = assert_refused(&example(), &["wind.nope=1"], "wind.nope", &[]);
    assert!(
        err.contains("speed_mps"),
        "the known keys are listed:\n{err}"
    );
    assert_refused(&example(), &["nosuch.key=1"], "nosuch", &[]);
    // A path through a value.
    assert_refused(&example(), &["wind.speed_mps.x=1"], "wind.speed_mps.x", &[]);
}

#[test]
fn set_value_of_the_wrong_type_is_refused() {
    let err = assert_refused(
        &example(),
        &["wind.speed_mps=fast"],
        "wind.speed_mps",
        &["fast"],
    );
    assert!(
        err.to_lowercase().contains("type") || err.contains("number") || err.contains("f64"),
        "{err}"
    );
    assert_refused(&example(), &["output.probes_m=150"], "output.probes_m", &[]);
    assert_refused(
        &example(),
        &["time.stop_when_steady=3"],
        "time.stop_when_steady",
        &[],
    );
    assert_refused(&example(), &["span=3"], "span", &[]);
}

#[test]
fn malformed_set_is_refused() {
    for bad in ["wind.speed_mps", "=3", ""] {
        let t = tmp();
        let out = t.path().join("out");
        let r = run([
            example().as_os_str(),
            "--set".as_ref(),
            bad.as_ref(),
            "--json".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        assert_eq!(r.code, 2, "--set {bad:?}: stderr:\n{}", r.stderr);
        assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
        assert!(
            r.stderr.contains("KEY=VALUE") && r.stderr.contains("--set"),
            "--set {bad:?}: says what is expected:\n{}",
            r.stderr
        );
        assert!(r.stdout.is_empty());
        assert!(!out.exists());
    }
}

#[test]
fn missing_scene_file_is_refused() {
    let t = tmp();
    let missing = t.path().join("no-such-scene.toml");
    let out = t.path().join("out");
    let r = run([
        missing.as_os_str(),
        "--json".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, 2, "stderr:\n{}", r.stderr);
    assert!(
        r.stderr.starts_with("error: ") && r.stderr.contains("no-such-scene.toml"),
        "{}",
        r.stderr
    );
    assert!(r.stdout.is_empty());
    assert!(!out.exists());
}

#[test]
fn unknown_wind_model_lists_the_known_ones() {
    let err = assert_refused(
        &example(),
        &["wind.model=vortex"],
        "wind.model",
        &["vortex", "scanlan", "none"],
    );
    let _ = err;
}

#[test]
fn unknown_conductor_preset_lists_the_known_ones() {
    assert_refused(
        &example(),
        &["conductor.preset=ACSR-Drake"],
        "conductor.preset",
        &["ACSR-Drake", "LGJ-500/45-paper", "LGJ-500/45"],
    );
}

#[test]
fn unknown_damping_law_and_initial_kind_list_the_known_ones() {
    assert_refused(
        &example(),
        &["self_damping.law=magic"],
        "self_damping.law",
        &["paper", "power", "none"],
    );
    assert_refused(
        &example(),
        &["initial.kind=kick"],
        "initial.kind",
        &["impulse", "mode", "random"],
    );
}

#[test]
fn wind_speed_out_of_range_is_refused() {
    assert_refused(&example(), &["wind.speed_mps=0"], "wind.speed_mps", &["40"]);
    assert_refused(
        &example(),
        &["wind.speed_mps=50"],
        "wind.speed_mps",
        &["40"],
    );
}

#[test]
fn initial_mode_beyond_the_mesh_is_refused() {
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    assert_refused(
        &s,
        &["initial.kind=mode", "initial.mode=30"],
        "initial.mode",
        &["29"],
    );
}

#[test]
fn history_rate_above_the_step_rate_is_refused() {
    assert_refused(
        &example(),
        &["output.history_rate_hz=20000"],
        "output.history_rate_hz",
        &[],
    );
    assert_refused(
        &example(),
        &["output.history_rate_hz=0"],
        "output.history_rate_hz",
        &[],
    );
}

/// Sizes that cannot be allocated should be refused as bad input, not crash the process.
/// Known bug at the time of writing: these abort (exit 134, "memory allocation of … bytes
/// failed") or panic (exit 101, "capacity overflow") instead of exiting 2 with a message.
#[test]

fn absurd_sizes_are_refused_not_crashed() {
    // (Only sizes whose allocation fails at once are tried: none of these touches real memory.)
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL); // no time.step_s to refuse first
    assert_refused(
        &s,
        &["mesh.element_length_m=1e-300"],
        "mesh.element_length_m",
        &[],
    );
    assert_refused(&example(), &["time.step_s=1e-300"], "time.step_s", &[]);
    assert_refused(
        &example(),
        &["time.duration_s=1e15"],
        "time.duration_s",
        &[],
    );
}

// ------------------------------------------------------------------ divergence -------------

#[test]
fn a_diverging_run_reports_cause_and_time() {
    let t = tmp();
    let out = t.path().join("out");
    let r = run(with_sets(
        &example(),
        &[
            "time.duration_s=0.5",
            "time.divergence_bound_diameters=1e-9",
            "initial.kind=impulse",
        ],
        &["--json".as_ref(), "--out".as_ref(), out.as_os_str()],
    ));
    assert_eq!(
        r.code, 1,
        "a diverged run exits 1\nstdout:\n{}\nstderr:\n{}",
        r.stdout, r.stderr
    );
    let v = r.json();
    assert_eq!(v["status"], "diverged", "{v:#}");
    let err = v["error"]
        .as_str()
        .unwrap_or_else(|| panic!("a diverged run has an `error`: {v:#}"));
    assert!(
        err.contains("bound") || err.contains("amplitude"),
        "the cause is named: {err}"
    );
    assert!(err.contains("t ="), "the time is named: {err}");
    // The run ended early, at the time the error names.
    let steps = v["steps"].as_u64().unwrap();
    assert!(
        steps < 5000,
        "the run stopped before its end: {steps} steps"
    );
    let t_named = err
        .split("t =")
        .nth(1)
        .and_then(|s| numbers_in(s).first().copied())
        .unwrap_or_else(|| panic!("a time after `t =` in {err}"));
    assert!(
        t_named > 0.0 && t_named < 0.5,
        "time {t_named} within the run: {err}"
    );
    if let Some(ts) = v.get("time_s").and_then(Value::as_f64) {
        assert!(
            (ts - t_named).abs() < 1e-3,
            "time_s {ts} is the time in the error ({t_named})"
        );
    }
    // The outcome of a run that did run is still written.
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "diverged");
}

#[test]
fn a_diverging_run_without_json_exits_1_and_says_so() {
    let r = run(with_sets(
        &example(),
        &[
            "time.duration_s=0.5",
            "time.divergence_bound_diameters=1e-9",
        ],
        &[],
    ));
    assert_eq!(r.code, 1, "stderr:\n{}", r.stderr);
    assert!(r.stdout.to_lowercase().contains("diverged"), "{}", r.stdout);
}

/// Known bug at the time of writing: the error prints both the amplitude and the bound with
/// four decimals in metres, so a small bound reads "amplitude 0.0000 m passed the bound
/// 0.000000001 D = 0.0000 m". The numbers in the message should show that amplitude > bound.
#[test]

fn divergence_message_shows_amplitude_above_bound() {
    let r = run(with_sets(
        &example(),
        &[
            "time.duration_s=0.5",
            "time.divergence_bound_diameters=1e-3",
        ],
        &["--json".as_ref()],
    ));
    assert_eq!(r.code, 1);
    let v = r.json();
    let err = v["error"].as_str().unwrap();
    let bound = 1e-3 * D_M;
    let nums = numbers_in(err);
    assert!(
        nums.iter().any(|&x| close(x, bound, 1e-3)),
        "the bound {bound:e} m is shown: {err}"
    );
    assert!(
        nums.iter().any(|&x| x > bound && x < 10.0 * bound),
        "the amplitude past {bound:e} m is shown: {err}"
    );
}

// ------------------------------------------------------------------ determinism ------------

#[test]
fn the_same_scene_twice_gives_the_same_summary() {
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let a = run(with_sets(&s, &[], &["--json".as_ref()]));
    let b = run(with_sets(&s, &[], &["--json".as_ref()]));
    assert_eq!(a.code, 0, "{}", a.stderr);
    assert_eq!(b.code, 0, "{}", b.stderr);
    assert_eq!(without_timing(a.json()), without_timing(b.json()));

    // Also the paper's case (300 elements), and a random start, which is seeded.
    let sets = [
        "time.duration_s=0.5",
        "initial.kind=random",
        "initial.seed=11",
    ];
    let a = run(with_sets(&example(), &sets, &["--json".as_ref()]));
    let b = run(with_sets(&example(), &sets, &["--json".as_ref()]));
    assert_eq!(a.code, 0, "{}", a.stderr);
    assert_eq!(without_timing(a.json()), without_timing(b.json()));
}

#[test]
fn the_same_scene_twice_gives_the_same_history() {
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let (o1, o2) = (t.path().join("a"), t.path().join("b"));
    assert_eq!(
        run(with_sets(&s, &[], &["--out".as_ref(), o1.as_os_str()])).code,
        0
    );
    assert_eq!(
        run(with_sets(&s, &[], &["--out".as_ref(), o2.as_os_str()])).code,
        0
    );
    let h1 = std::fs::read_to_string(o1.join("history.csv")).unwrap();
    let h2 = std::fs::read_to_string(o2.join("history.csv")).unwrap();
    assert_eq!(h1, h2, "bit-identical histories");
    assert_eq!(
        std::fs::read_to_string(o1.join("scene.json")).unwrap(),
        std::fs::read_to_string(o2.join("scene.json")).unwrap()
    );
}
