//! End-to-end tests of `aeolian run` on bad input: each is refused with exit code 2, a message
//! naming the file, the key and the allowed range, and nothing written (see cli_run.rs).

mod run_common;
use run_common::*;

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

#[test]
fn runs_past_the_step_or_memory_budget_are_refused_with_the_figures_and_the_key_to_raise() {
    // 100 probes × 1e5 s at 500 Hz: 5e7 samples a probe, 80 GB of histories.
    let probes: Vec<String> = (1..=100).map(|i| format!("{}.0", i * 2)).collect();
    let r = run(with_sets(
        &example(),
        &[
            "time.duration_s=1e5",
            &format!("output.probes_m=[{}]", probes.join(",")),
        ],
        &[],
    ));
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("output.history_budget_mb"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("MB"), "the figures: {}", r.stderr);
    // With the memory budget raised, a lowered step budget refuses the same run and names its key.
    let r = run(with_sets(
        &example(),
        &[
            "time.duration_s=1e5",
            &format!("output.probes_m=[{}]", probes.join(",")),
            "output.history_budget_mb=1e6",
            "time.max_steps=1e6",
        ],
        &[],
    ));
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("time.max_steps"), "{}", r.stderr);
    assert!(
        r.stderr.contains("1.000e9 steps"),
        "the figures: {}",
        r.stderr
    );
}

#[test]
fn elements_per_wavelength_is_refused_below_four_or_beside_an_element_length() {
    assert_refused(
        &example(),
        &["mesh.elements_per_wavelength=10"],
        "mesh.elements_per_wavelength",
        &["not both"],
    );
    let dir = tmp();
    let scene = write_scene(
        dir.path(),
        "no_mesh.toml",
        "[span]\nlength_m = 100.0\ntension_pct_rts = 20.0\n[time]\nduration_s = 0.1\n[wind]\nspeed_mps = 3.0\n",
    );
    assert_refused(
        &scene,
        &["mesh.elements_per_wavelength=3.5"],
        "mesh.elements_per_wavelength",
        &["≥ 4"],
    );
}
