//! End-to-end tests of `aeolian ebm`: the built binary on the example scene, with `--set`, and on
//! bad input. Every run is instantaneous (no time integration).

use serde_json::Value;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_aeolian");

fn ebm(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN)
        .arg("ebm")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        o.status.code().unwrap(),
        String::from_utf8(o.stdout).unwrap(),
        String::from_utf8(o.stderr).unwrap(),
    )
}

#[test]
fn json_has_the_balance_and_its_powers() {
    let (code, out, err) = ebm(&[
        "examples/paper.toml",
        "--set",
        "wind.power_curve=cigre",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let num = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} missing: {v}"));
    // f_st = St·U/D = 0.2 × 2/0.025 = 16 Hz.
    assert!((num("frequency_hz") - 16.0).abs() < 1e-12);
    assert_eq!(v["wind_power_source"], "cigre");
    assert_eq!(v["balance"], "found");
    assert_eq!(v["self_damping_law"], "paper");
    // At the balance the CIGRE input L f³D⁴(−99.73a³ + 101.62a² + 0.1627a + 0.2256) equals the
    // paper's law L (π/2) H_c y² f⁴ T^−1.5 m^1.5, both written out here.
    let y = num("amplitude_max_m");
    let (l, d, f, t, m) = (300.0f64, 0.025f64, 16.0f64, 0.18 * 128_100.0f64, 1.688f64);
    let a = y / d;
    let wind = l * f.powi(3) * d.powi(4) * (((-99.73 * a + 101.62) * a + 0.1627) * a + 0.2256);
    let selfd =
        l * 0.5 * std::f64::consts::PI * 1000.0 * y * y * f.powi(4) * t.powf(-1.5) * m.powf(1.5);
    assert!(
        (wind - selfd).abs() < 1e-6 * wind,
        "{wind} W against {selfd} W"
    );
    assert!((num("wind_power_w") - wind).abs() < 1e-9 * wind);
    assert!((num("self_damping_power_w") - selfd).abs() < 1e-9 * selfd);
    assert_eq!(num("damper_power_w"), 0.0);
    assert!((num("amplitude_over_diameter") - a).abs() < 1e-12);
    assert!(y > 0.3 * d && y < 1.023 * d, "{y} m");
    assert!(v["assumptions"]
        .as_str()
        .unwrap()
        .contains("one standing wave"));
    assert!(v["stand_ins"]
        .as_array()
        .unwrap()
        .iter()
        .any(|s| s.as_str().unwrap().contains("self_damping.h_c")));
}

#[test]
fn set_chooses_the_scene_wind_and_adds_mirrored_dampers() {
    let (code, out, err) = ebm(&[
        "examples/paper.toml",
        "--set",
        "wind.power_curve=paper",
        "--set",
        "dampers.type=FR-3",
        "--set",
        "dampers.position_m=1.0",
        "--set",
        "dampers.mirror=true",
        "--set",
        "wind.y1=40.0",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["wind_power_source"], "paper");
    assert_eq!(v["damper_power_form"], "wave");
    let d = v["dampers"].as_array().unwrap();
    assert_eq!(d.len(), 2);
    assert_eq!(d[1]["position_m"], 299.0);
    assert_eq!(d[0]["clamp_distance_m"], 1.0);
    assert_eq!(d[1]["clamp_distance_m"], 1.0);
    assert_eq!(d[0]["surrogate"], true);
    let (p0, p1) = (
        d[0]["power_w"].as_f64().unwrap(),
        d[1]["power_w"].as_f64().unwrap(),
    );
    assert!(p0 > 0.0 && (p0 - p1).abs() < 1e-9 * p0);
    assert!((v["damper_power_w"].as_f64().unwrap() - 2.0 * p0).abs() < 1e-9 * p0);
    // The human form says which wind power it used.
    let (code, out, _) = ebm(&["examples/paper.toml", "--set", "wind.power_curve=paper"]);
    assert_eq!(code, 0);
    assert!(out.contains("wind.power_curve = paper"), "{out}");
    assert!(out.contains("assumptions"), "{out}");
}

#[test]
fn bad_input_exits_2_naming_the_file_the_key_and_the_range() {
    for (set, key, needle) in [
        (
            "wind.turbulence_intensity=2",
            "wind.turbulence_intensity",
            "allowed 0 ≤",
        ),
        (
            "wind.power_curve=\"fast\"",
            "wind.power_curve",
            "known curves are cigre, olla, farquharson-1956",
        ),
        (
            "ebm.wind_power=\"scene\"",
            "ebm.wind_power",
            "wind.power_curve",
        ),
        ("ebm.bogus=1", "bogus", "unknown field"),
        ("self_damping.x0_per_m=0.1", "self_damping.x0_per_m", "foti"),
        ("self_damping.law=foti", "", ""),
    ] {
        let (code, out, err) = ebm(&["examples/paper.toml", "--set", set, "--json"]);
        if key.is_empty() {
            assert_eq!(code, 0, "{set}: {err}");
            let v: Value = serde_json::from_str(&out).unwrap();
            assert_eq!(v["self_damping_law"], "foti");
            assert!(v["stand_ins"].to_string().contains("x0_per_m"));
            continue;
        }
        assert_eq!(code, 2, "{set}: {out}");
        assert!(out.is_empty(), "{set}: stdout {out}");
        assert!(err.contains("examples/paper.toml"), "{set}: {err}");
        assert!(err.contains(key) && err.contains(needle), "{set}: {err}");
    }
    // No wind: the balance has no frequency.
    let (code, _, err) = ebm(&["examples/paper.toml", "--set", "wind.model=none"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("`wind.speed_mps`") && err.contains("ebm.frequency_hz"),
        "{err}"
    );
}

#[test]
fn tables_show_the_ebm_amplitude_of_each_runs_scene() {
    // A tiny copy of sweeps/paper.toml (0.02 s per run): the EBM column depends on the scene only.
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sweep = dir.path().join("paper.toml");
    let text = std::fs::read_to_string(root.join("sweeps/paper.toml"))
        .unwrap()
        .replace(
            "scene = \"../examples/paper.toml\"",
            &format!(
                "scene = {:?}",
                root.join("examples/paper.toml").to_str().unwrap()
            ),
        )
        .replace("\"time.duration_s\" = 2500.0", "\"time.duration_s\" = 0.02");
    std::fs::write(&sweep, text).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(BIN)
        .args([
            "sweep",
            sweep.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
        ])
        .output()
        .unwrap();
    assert!(
        o.status.code().unwrap() <= 1,
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = Command::new(BIN)
        .args(["tables", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.contains("EBM"), "{table}");
    // The 2.0 m/s row's EBM value is `aeolian ebm examples/paper.toml`'s amplitude.
    let (_, json, _) = ebm(&["examples/paper.toml", "--json"]);
    let want = serde_json::from_str::<Value>(&json).unwrap()["amplitude_max_m"]
        .as_f64()
        .unwrap();
    let row = table
        .lines()
        .find(|l| l.trim_start().starts_with("2.0 ") && l.contains("16.00"))
        .unwrap_or_else(|| panic!("{table}"));
    // The EBM column sits just before the paper's value (8.5 mm at 2.0 m/s).
    let ebm_before = |line: &str, paper: &str| -> f64 {
        let cols: Vec<&str> = line.split_whitespace().collect();
        let k = cols
            .iter()
            .rposition(|c| *c == paper)
            .unwrap_or_else(|| panic!("{line}"));
        cols[k - 1].parse().unwrap_or_else(|_| panic!("{line}"))
    };
    let got = ebm_before(row, "8.5");
    assert!(
        (got - want * 1e3).abs() < 0.006,
        "{row}: EBM {got} mm, aeolian ebm {} mm",
        want * 1e3
    );
    // Table IV rows have an EBM value too (the dampers of the run's own scene).
    let t4: Vec<&str> = table
        .lines()
        .filter(|l| l.trim_start().starts_with("FR-"))
        .collect();
    assert_eq!(t4.len(), 4, "{table}");
    for (l, paper) in t4.iter().zip(["3.9", "3.2", "6.5", "4.8"]) {
        assert!(ebm_before(l, paper) > 0.0, "{l}");
    }
}

/// `aeolian ebm`, `aeolian damper SCENE` and `aeolian wind-power` do not integrate in time: a
/// scene without `[time]` is accepted by them, and still refused by `aeolian run`.
#[test]
fn commands_that_do_not_integrate_need_no_time_table() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("untimed.toml");
    std::fs::write(
        &scene,
        "[span]\nlength_m = 60.0\ntension_pct_rts = 18.0\n[wind]\nspeed_mps = 2.0\n\
         [[dampers]]\ntype = \"FR-3\"\nposition_m = 1.0\nmirror = true\n",
    )
    .unwrap();
    let s = scene.to_str().unwrap();
    let (code, out, err) = ebm(&[s, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["wind_power_source"], "diana-falco-1971");
    let cmd = |args: &[&str]| {
        Command::new(BIN)
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap()
    };
    let o = cmd(&["damper", s, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = cmd(&["wind-power", s, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let w: Value = serde_json::from_slice(&o.stdout).unwrap();
    // The curve-following force through the prescribed wave takes in the curve's power.
    for p in w["points"].as_array().unwrap() {
        let (got, want) = (
            p["reduced_power"].as_f64().unwrap(),
            p["curve_reduced_power"].as_f64().unwrap(),
        );
        assert!((got / want - 1.0).abs() < 0.02, "{p}");
    }
    let o = cmd(&["run", s]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`time`"));
}
