//! End-to-end tests of the 3-D path through `aeolian run`: the Example 3 scene (shortened), its
//! trajectory outputs, and a failed static solve. Independent references: the parabolic sag
//! mgL²/8H and the support tension √(H² + (mgL/2)²) (within 0.5 %: the run's own tests check the
//! elastic catenary to 0.1 %), and the exit codes of the README.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn aeolian(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_aeolian"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the aeolian binary starts");
    (
        out.status.code().expect("exit code"),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn example3_writes_the_trajectory_as_csv_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ex3");
    let (code, stdout, stderr) = aeolian(&[
        "run",
        "examples/example3-undamped.toml",
        "--set",
        "time.duration_s=3",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    let (h, w, l) = (0.18 * 128_100.0, 1.688 * 9.80665, 300.0);
    let sag = v["sag_m"].as_f64().unwrap();
    assert!(
        (sag / (w * l * l / (8.0 * h)) - 1.0).abs() < 5e-3,
        "sag {sag}"
    );
    let ts = v["support_tension_n"].as_f64().unwrap();
    assert!((ts / (h * h + (0.5 * w * l).powi(2)).sqrt() - 1.0).abs() < 5e-3);
    // The drag is a step at t = 0: the static state is not blown out, the run swings.
    assert_eq!(v["blowout_m"].as_f64(), Some(0.0));
    assert!(v["amplitude_lateral_max_broadband_m"].as_f64().unwrap() > 0.01);
    assert!(v["relaxation_steps"].as_u64().unwrap() > 0);
    let csv = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("probe,position_m,t_s,y_m,z_m"));
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!(last.len(), 5);
    assert!(
        last[4] > 0.0,
        "the span has swung downwind: z = {}",
        last[4]
    );
    let png = std::fs::read(out.join("trajectory.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(out.join("trajectory.txt").exists());
}

#[test]
fn a_failed_static_solve_is_a_failed_run_with_exit_code_1() {
    let (code, stdout, _) = aeolian(&[
        "run",
        "examples/example3.toml",
        "--set",
        "relaxation.max_steps=50",
        "--json",
    ]);
    assert_eq!(code, 1);
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["status"], "failed");
    assert!(v["error"]
        .as_str()
        .unwrap()
        .contains("did not converge after 50 steps"));
}

#[test]
fn a_plane_scene_reports_null_3d_fields_and_keeps_its_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p");
    let (code, stdout, _) = aeolian(&[
        "run",
        "examples/paper.toml",
        "--set",
        "time.duration_s=0.2",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&stdout).unwrap();
    for k in [
        "amplitude_lateral_m",
        "amplitude_lateral_max_broadband_m",
        "sag_m",
        "blowout_m",
        "support_tension_n",
    ] {
        assert!(v[k].is_null(), "{k} = {}", v[k]);
    }
    let csv = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert!(csv.starts_with("probe,position_m,t_s,y_m\n"));
    assert!(!out.join("trajectory.png").exists());
}
