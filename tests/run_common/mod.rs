//! Helpers shared by the `aeolian run` tests (cli_run.rs, cli_run_errors.rs).
#![allow(dead_code)]

pub use serde_json::Value;
pub use std::ffi::OsStr;
pub use std::path::{Path, PathBuf};
use std::process::Command;

/// The paper's conductor (Table I): D, m, EA inputs, RTS.
pub const D_M: f64 = 0.025;
pub const MASS_KG_PER_M: f64 = 1.688;
pub const E_PA: f64 = 6.3e10;
pub const AREA_M2: f64 = 531.68e-6;
pub const RTS_N: f64 = 128_100.0;

/// A small scene: 30 m span, 1 m elements, half a second of 2 m/s wind, tension given in N
/// (so that `span.tension_n` can be overridden alone), no `[output]` table.
pub const SMALL: &str = "\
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

pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    pub fn json(&self) -> Value {
        serde_json::from_str(&self.stdout).unwrap_or_else(|e| {
            panic!(
                "stdout is not one JSON object ({e}):\n{}\nstderr:\n{}",
                self.stdout, self.stderr
            )
        })
    }
}

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn example() -> PathBuf {
    root().join("examples/paper.toml")
}

/// Runs `aeolian run ARGS...` from the repository root.
pub fn run<I, S>(args: I) -> Run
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
pub fn with_sets(scene: &Path, sets: &[&str], extra: &[&OsStr]) -> Vec<std::ffi::OsString> {
    let mut v = vec![scene.as_os_str().to_owned()];
    for s in sets {
        v.push("--set".into());
        v.push((*s).into());
    }
    v.extend(extra.iter().map(|s| s.to_os_string()));
    v
}

/// Writes `text` as `name` in `dir` and returns its path.
pub fn write_scene(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

pub fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

/// Every number written in `s` (tokens of digits, `.`, `e`, signs).
pub fn numbers_in(s: &str) -> Vec<f64> {
    s.split(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+')))
        .filter_map(|t| {
            t.trim_matches(|c| c == '.' || c == '-' || c == '+')
                .parse::<f64>()
                .ok()
        })
        .collect()
}

pub fn has_number_near(s: &str, want: f64, rel: f64) -> bool {
    numbers_in(s)
        .iter()
        .any(|&x| (x - want).abs() <= rel * want.abs())
}

/// Runs a bad scene with `--json --out DIR` and checks it is refused: exit 2, one `error:` line
/// on stderr naming `key` (in backticks) and each of `needles`, nothing on stdout, DIR not made.
pub fn assert_refused(scene: &Path, sets: &[&str], key: &str, needles: &[&str]) -> String {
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

pub fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` should be a number in {v:#}"))
}

pub fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

/// The summary without the two timing fields, which legitimately differ between runs.
pub fn without_timing(mut v: Value) -> Value {
    let o = v.as_object_mut().expect("the summary is an object");
    o.remove("wall_s");
    o.remove("particle_steps_per_s");
    v
}

// ------------------------------------------------------------------ the happy path ---------
