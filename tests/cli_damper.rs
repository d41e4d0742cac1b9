//! End-to-end tests of `aeolian damper` and of `[[dampers]]` scene validation.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_aeolian");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

#[test]
fn damper_json_reports_sorted_resonances_and_surrogate_flag() {
    for name in ["FR-3", "FR-4"] {
        let o = run(&["damper", name, "--json", "--points", "50"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["surrogate"], true);
        let r: Vec<f64> = v["resonances_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(r.len(), 4);
        assert!(r.windows(2).all(|w| w[0] <= w[1]), "{r:?}");
        let table = v["impedance"].as_array().unwrap();
        assert_eq!(table.len(), 50);
        // Passive: Re Z ≥ 0, and the power column is ½ Re Z.
        for row in table {
            let re = row["z_re_n_s_per_m"].as_f64().unwrap();
            assert!(re >= 0.0);
            assert!(
                (row["power_per_velocity_sq_w_s2_per_m2"].as_f64().unwrap() - 0.5 * re).abs()
                    <= 1e-12 * re.max(1.0)
            );
        }
    }
}

#[test]
fn damper_out_writes_csv_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let o = run(&["damper", "FR-3", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("impedance.csv")).unwrap();
    assert!(csv.starts_with("damper,freq_hz,z_re_n_s_per_m"));
    assert_eq!(csv.lines().count(), 201);
    let png = std::fs::read(out.join("power.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn unknown_damper_names_the_known_ones() {
    let o = run(&["damper", "FR-9"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("FR-3, FR-4"));
}

fn scene_with(dampers: &str) -> tempfile::NamedTempFile {
    let f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    std::fs::write(
        f.path(),
        format!("[span]\nlength_m = 30.0\ntension_pct_rts = 18.0\n[mesh]\nelement_length_m = 1.0\n[time]\nduration_s = 0.2\n[wind]\nspeed_mps = 2.0\n{dampers}"),
    )
    .unwrap();
    f
}

const SIDE: &str = "mass_kg = 0.8\ninertia_kg_m2 = 1.8e-3\noffset_m = 0.02\nmessenger_length_m = 0.15\nmessenger_ei_n_m2 = 4.9\nloss_factor = 0.1\n";

#[test]
fn a_scene_with_dampers_runs_and_reports_them() {
    let f = scene_with(&format!("[[dampers]]\ntype = \"custom\"\nposition_m = 1.5\nmirror = true\nclamp_mass_kg = 0.4\n[[dampers.sides]]\n{SIDE}[[dampers.sides]]\n{}", SIDE.replace("0.8", "0.6")));
    let o = run(&["run", f.path().to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["amplitude_at_dampers_m"].as_array().unwrap().len(), 2);
    assert_eq!(v["dampers"][1]["position_m"].as_f64().unwrap(), 28.5);
    let o = run(&[
        "run",
        f.path().to_str().unwrap(),
        "--set",
        "dampers.type=\"FR-4\"",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "custom sides on a catalogue damper are refused"
    );
    let f = scene_with("[[dampers]]\ntype = \"FR-4\"\nposition_m = 1.0\n");
    let o = run(&["run", f.path().to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["dampers"][0]["surrogate"], true);
    assert!(v["stand_ins"]
        .as_array()
        .unwrap()
        .iter()
        .any(|s| s.as_str().unwrap().contains("surrogate")));
}

#[test]
fn bad_dampers_are_clear_errors_naming_the_key() {
    let custom = |side: &str| {
        format!("[[dampers]]\ntype = \"custom\"\nposition_m = 1.0\nclamp_mass_kg = 0.3\n[[dampers.sides]]\n{side}")
    };
    let cases: Vec<(String, &str)> = vec![
        (custom(&SIDE.replace("mass_kg = 0.8\n", "")), "mass_kg"),
        (
            custom(&SIDE.replace("mass_kg = 0.8", "mass_kg = 0.0")),
            "sides[0].mass_kg",
        ),
        (
            custom(&SIDE.replace("inertia_kg_m2 = 1.8e-3", "inertia_kg_m2 = -1.0")),
            "sides[0].inertia_kg_m2",
        ),
        (
            custom(&SIDE.replace("messenger_length_m = 0.15", "messenger_length_m = 0.0")),
            "sides[0].messenger_length_m",
        ),
        (
            custom(&SIDE.replace("messenger_ei_n_m2 = 4.9", "messenger_ei_n_m2 = 0.0")),
            "sides[0].messenger_ei_n_m2",
        ),
        (
            custom(&SIDE.replace("loss_factor = 0.1", "loss_factor = 1.0")),
            "sides[0].loss_factor",
        ),
        (
            "[[dampers]]\ntype = \"FR-3\"\nposition_m = 31.0\n".into(),
            "dampers[0].position_m",
        ),
        (
            "[[dampers]]\ntype = \"FR-3\"\nposition_m = 0.0\n".into(),
            "dampers[0].position_m",
        ),
        (
            "[[dampers]]\ntype = \"FR-7\"\nposition_m = 1.0\n".into(),
            "FR-3, FR-4",
        ),
        (
            "[[dampers]]\ntype = \"FR-3\"\nposition_m = 1.0\ncoupling = \"magic\"\n".into(),
            "dampers[0].coupling",
        ),
    ];
    for (text, needle) in cases {
        let f = scene_with(&text);
        let o = run(&["run", f.path().to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {err}");
        assert!(
            err.contains(needle),
            "{text}: expected `{needle}` in: {err}"
        );
    }
    // A damper stiff enough that its own modes outrun the conductor's step: a given step is
    // refused, naming it.
    let stiff = scene_with("[[dampers]]\ntype = \"custom\"\nposition_m = 1.0\nclamp_mass_kg = 0.3\n[[dampers.sides]]\nmass_kg = 0.01\ninertia_kg_m2 = 1e-6\noffset_m = 0.0\nmessenger_length_m = 0.02\nmessenger_ei_n_m2 = 1e5\nloss_factor = 0.1\n");
    let o = run(&[
        "run",
        stiff.path().to_str().unwrap(),
        "--set",
        "time.step_s=1e-4",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("stability limit") && err.contains("time.step_s"),
        "{err}"
    );
    // (Its default step, 5e-11 s here, is taken, not refused: tests/cli_edges.rs runs one.)
}
