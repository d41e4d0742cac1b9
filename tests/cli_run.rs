//! End-to-end tests of `aeolian run`: the built binary on the example scene and on small
//! scenes written to temporary directories. Every run here is short (a 30 m span or half a
//! second of the paper's case), so the whole file runs in seconds in release.
//!
//! Independent references: the Strouhal frequency f_st = St·U/D (St = 0.2, D = 25 mm for the
//! `LGJ-500/45-paper` preset), the stability limit Δx/√(EA/m) from the preset's Table I values,
//! and the mesh arithmetic (L/Δx + 1 particles, T/Δt steps).

mod run_common;
use run_common::*;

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

#[test]
fn elements_per_wavelength_meshes_the_run_for_its_strouhal_frequency() {
    // No [mesh]: Δx ≤ λ/n with λ = √(T/m)/f_st, f_st = St·U/D, rounded up to whole elements.
    let t = tmp();
    let text = "[span]\nlength_m = 100.0\ntension_n = 25000.0\n[time]\nduration_s = 0.01\n[wind]\nspeed_mps = 3.0\n";
    let s = write_scene(t.path(), "no_mesh.toml", text);
    let lambda = (25_000.0f64 / MASS_KG_PER_M).sqrt() / (0.2 * 3.0 / D_M);
    for (sets, n) in [
        (&[][..], 20.0),
        (&["mesh.elements_per_wavelength=10"][..], 10.0),
    ] {
        let r = run(with_sets(&s, sets, &["--json".as_ref()]));
        assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
        let v = r.json();
        let elements = (100.0 / (lambda / n)).ceil();
        assert!(
            close(f(&v, "element_length_m"), 100.0 / elements, 1e-12),
            "λ/{n} = {} m: {v:#}",
            lambda / n
        );
    }
}

#[test]
fn a_history_rate_above_a_default_step_rate_records_every_step() {
    // The string tier's default step on this scene is ≈ 1/(48 f_st), far above 1/20000 Hz: the
    // rate follows the step (with a given step the same rate is refused: cli_run_errors.rs).
    let t = tmp();
    let s = write_scene(t.path(), "small.toml", SMALL);
    let out = t.path().join("out");
    let r = run(with_sets(
        &s,
        &["model.axial=quasi-static", "output.history_rate_hz=20000"],
        &["--json".as_ref(), "--out".as_ref(), out.as_os_str()],
    ));
    assert_eq!(r.code, 0, "stderr:\n{}", r.stderr);
    let dt = f(&r.json(), "dt_s");
    assert!(dt > 1.0 / 20000.0, "the tier's step is longer: {dt}");
    let scene: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("scene.json")).unwrap()).unwrap();
    let rate = scene["output"]["history_rate_hz"].as_f64().unwrap();
    assert!(
        close(rate, 1.0 / dt, 1e-12),
        "rate {rate} Hz, 1/Δt {}",
        1.0 / dt
    );
}
