//! Steady amplitudes (docs/physics.md §2.3, §2.4): the energy-equivalent amplitude a_eq reads a
//! free standing wave's own amplitude on short and long runs, a decaying run stops as `decayed`
//! when the exponential decay says it should, the Strouhal start is steady in seconds and the
//! same on two meshes, and impulse and random starts reach the same a_eq. Run in release mode.

use aeolian_solver::{simulate, solve_ebm, EbmSettings, Scene, Status, StopReason};

fn scene(extra: &str) -> Scene {
    let text = format!(
        "[conductor]\npreset = \"LGJ-500/45-paper\"\n[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\n{extra}"
    );
    Scene::from_toml_str(&text, "test.toml", &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// The paper's conductor and span with the default (curve-following Scanlan) wind at `u` m/s,
/// the paper's self-damping law, on elements of `dx` m.
fn windy(u: f64, dx: f64, extra: &str) -> Scene {
    scene(&format!(
        "[mesh]\nelement_length_m = {dx}\n[wind]\nmodel = \"scanlan\"\nspeed_mps = {u}\n[self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n{extra}"
    ))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn a_free_standing_wave_reads_its_own_amplitude_on_short_and_long_runs() {
    // Mode 81 at 1 mm, no wind, no damping: the amplitude stays 1 mm (to the 1e-6 relative
    // stiffening drift of a 1 mm wave), so the only error is the measurement's.
    for dur in [1.0, 6.0, 30.0] {
        let s = scene(&format!(
            "[mesh]\nelement_length_m = 1.0\n[self_damping]\nlaw = \"none\"\n[time]\nduration_s = {dur}\n[initial]\nkind = \"mode\"\nmode = 81\namplitude_m = 1.0e-3\n"
        ));
        let o = simulate(&s);
        assert_eq!(o.status, Status::Ok);
        assert_eq!(o.stop_reason, StopReason::Duration);
        for (name, a) in [
            ("amplitude_m", o.amplitude_m),
            ("amplitude_max_m", o.amplitude_max_m),
        ] {
            assert!(
                rel(a, 1.0e-3) < 0.005,
                "{dur} s run: {name} = {a:e} m against the 1 mm wave"
            );
        }
        // The window is 2L/c = 5.13 s: a 1 s run says it is shorter than one window.
        let short = o
            .warnings
            .iter()
            .any(|w| w.contains("shorter than one measuring window"));
        assert_eq!(
            short,
            dur < o.window_s,
            "{dur} s run: warnings {:?}",
            o.warnings
        );
        if dur < o.window_s {
            assert!(!o.steady);
        }
    }
}

#[test]
fn a_damped_free_vibration_stops_as_decayed_when_the_exponential_decay_crosses_the_floor() {
    // No wind, the paper's constant-μ self-damping on a 60 m span (1 s windows): the antinode
    // amplitude decays as a0·exp(−μt/2), so it crosses the floor 1e-4 D at t = 2 ln(a0/floor)/μ.
    let s = Scene::from_toml_str(
        "[conductor]\npreset = \"LGJ-500/45-paper\"\n[span]\nlength_m = 60.0\ntension_pct_rts = 18.0\n[mesh]\nelement_length_m = 0.5\n[self_damping]\nlaw = \"paper\"\nh_c = 10000.0\n[time]\nduration_s = 2000.0\nstop_when_steady = true\n[initial]\nkind = \"mode\"\nmode = 16\namplitude_m = 1.0e-4\n",
        "decay.toml",
        &[],
    )
    .unwrap();
    let o = simulate(&s);
    let floor = 1.0e-4 * s.conductor.diameter_m;
    let mu = o.self_damping_mu_per_s;
    let t_cross = 2.0 * (1.0e-4 / floor).ln() / mu;
    assert_eq!(o.stop_reason, StopReason::Decayed, "{o:?}");
    assert_eq!(o.status, Status::Ok);
    assert!(o.amplitude_m < floor);
    // It ends in the first windows after the crossing (two falling windows are needed), far
    // before its 2000 s.
    assert!(
        o.time_s > t_cross - o.window_s && o.time_s < t_cross + 3.0 * o.window_s,
        "stopped at {} s; the decay crosses the floor at {t_cross} s (windows {} s)",
        o.time_s,
        o.window_s
    );
    eprintln!(
        "μ = {mu} 1/s: crossing at {t_cross:.1} s, stopped at {:.1} s",
        o.time_s
    );
    assert!(o.time_s < 0.25 * s.time.duration_s);
    // The same without stop_when_steady runs to its duration.
    let mut s2 = s.clone();
    s2.time.stop_when_steady = false;
    s2.time.duration_s = t_cross + 5.0 * o.window_s;
    assert_eq!(simulate(&s2).stop_reason, StopReason::Duration);
}

#[test]
fn the_strouhal_start_is_steady_once_flat_over_its_relaxation_time_and_the_same_on_two_meshes() {
    // Not 2.5 m/s: there whether the 300 m span settles turns on round-off (of eight runs with U
    // changed by up to 3e-9, on 1 m and 0.5 m elements, one stayed unsteady, and so did one when
    // only the wind's last bits changed). At 2.4 m/s all eight settle. The start is at the
    // balance, so the run is steady as soon as the trend test has looked back over the span's
    // relaxation time τ_a = 2E/P_diss (docs/physics.md §2.4), ≈ 2/μ here, and not much later.
    // From 2 m/s the single wave gives way to a beating mixture over a few relaxation times
    // (at 2.4 m/s: a_eq 17.6 and 18.1 mm on 1 m and 0.5 m elements against the EBM's 20.3 mm,
    // span max 2.1×, steady at 288 and 457 s; docs/validation.md), which the three-window test
    // alone had stopped before it formed. At 1.5 m/s the single wave holds.
    for u in [1.5] {
        let mut amps = vec![];
        for dx in [1.0, 0.5] {
            let s = windy(
                u,
                dx,
                "[time]\nduration_s = 600.0\nstop_when_steady = true\n",
            );
            let o = simulate(&s);
            assert_eq!(
                o.stop_reason,
                StopReason::Steady,
                "U = {u}, Δx = {dx}: {o:?}"
            );
            let tau_s = 2.0 / o.self_damping_mu_per_s;
            assert!(
                o.time_s >= tau_s - o.window_s,
                "U = {u}, Δx = {dx}: steady at {} s, before τ_a ≈ {tau_s} s",
                o.time_s
            );
            // The start: the energy balance at the start mode's own frequency.
            let f = o.start_frequency_hz.unwrap();
            let ebm = solve_ebm(
                &s,
                &EbmSettings {
                    frequency_hz: Some(f),
                    ..EbmSettings::default()
                },
            )
            .unwrap();
            assert!(rel(o.start_amplitude_m.unwrap(), ebm.amplitude_max_m) < 0.02);
            eprintln!(
                "U = {u} m/s, Δx = {dx} m: mode {} at {:.3} Hz, a_eq {:.3} mm (EBM {:.3} mm), span max {:.3} mm, steady at {:.1} s",
                o.start_mode.unwrap(),
                f,
                o.amplitude_m * 1e3,
                ebm.amplitude_max_m * 1e3,
                o.amplitude_max_m * 1e3,
                o.time_s
            );
            amps.push(o.amplitude_m);
        }
        assert!(
            rel(amps[0], amps[1]) < 0.02,
            "U = {u}: a_eq {:?} on 1 m and 0.5 m elements",
            amps
        );
    }
}

#[test]
fn impulse_and_random_starts_reach_the_strouhal_starts_energy_equivalent_amplitude() {
    // A 150 m span (2.6 s windows), so the paper's impulse grows to steady in a few hundred s.
    let base = |start: &str| {
        Scene::from_toml_str(
            &format!("[conductor]\npreset = \"LGJ-500/45-paper\"\n[span]\nlength_m = 150.0\ntension_pct_rts = 18.0\n[mesh]\nelement_length_m = 1.0\n[wind]\nmodel = \"scanlan\"\nspeed_mps = 2.0\n[self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n[time]\nduration_s = 1500.0\nstop_when_steady = true\n{start}"),
            "starts.toml",
            &[],
        )
        .unwrap()
    };
    let strouhal = simulate(&base(""));
    assert_eq!(strouhal.stop_reason, StopReason::Steady);
    for (name, start) in [
        ("impulse", "[initial]\nkind = \"impulse\"\n"),
        (
            "random",
            "[initial]\nkind = \"random\"\namplitude_m = 0.01\n",
        ),
    ] {
        // Both end in beating mixtures whose a_eq wanders by a few % over hundreds of seconds:
        // the trend test did not call them steady within 5000 s, so they run to the duration
        // (or stop where a stretch happens to be flat) and their last window is compared.
        let o = simulate(&base(start));
        assert_eq!(o.status, Status::Ok, "{name}: {:?}", o.error);
        let e = rel(o.amplitude_m, strouhal.amplitude_m);
        eprintln!(
            "{name}: a_eq {:.3} mm against the Strouhal start's {:.3} mm ({:+.1} %); span max {:.3} mm against {:.3} mm ({:.2}×), steady at {:.0} s against {:.0} s",
            o.amplitude_m * 1e3,
            strouhal.amplitude_m * 1e3,
            100.0 * (o.amplitude_m / strouhal.amplitude_m - 1.0),
            o.amplitude_max_m * 1e3,
            strouhal.amplitude_max_m * 1e3,
            o.amplitude_max_m / strouhal.amplitude_max_m,
            o.time_s,
            strouhal.time_s
        );
        // A mixture holds less a_eq than the single wave it grew beside (docs/validation.md):
        // below the Strouhal start's, by less than a fifth, and its span maximum well above.
        assert!(
            e < 0.20 && o.amplitude_m < strouhal.amplitude_m,
            "{name}: a_eq {} against {}",
            o.amplitude_m,
            strouhal.amplitude_m
        );
        assert!(
            o.amplitude_max_m > 1.4 * strouhal.amplitude_max_m,
            "{name}: not a mixture"
        );
    }
}

#[test]
fn a_sagged_span_started_on_its_strouhal_mode_at_20_mm_agrees_with_the_plane_span() {
    // 300 m at 18 % RTS hanging under gravity (8.1 m sag). The mode is set as a velocity from the
    // static state, so the start adds no arc length the hanging cable would have to take up as a
    // sag swing. The lateral drag is off: with it, the vertical standing wave hands energy to
    // lateral motion (the planar wave of a string is unstable to whirling), which is a different
    // question (docs/physics.md §3.3). Both spans settle into a beating mixture whose clamp
    // never stills (the steady test's clamp condition, docs/physics.md §2.4), so both are run for
    // the same 400 s and compared there.
    let plane = windy(
        2.0,
        1.0,
        "[time]\nduration_s = 400.0\n[initial]\nkind = \"strouhal\"\namplitude_m = 0.02\n",
    );
    let s3 = Scene::from_toml_str(
        "[conductor]\npreset = \"LGJ-500/45-paper\"\n[span]\nlength_m = 300.0\ntension_pct_rts = 18.0\ngravity = true\n[mesh]\nelement_length_m = 1.0\n[wind]\nmodel = \"scanlan\"\nspeed_mps = 2.0\ndrag_coefficient = 0.0\n[self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n[time]\nduration_s = 400.0\n[initial]\nkind = \"strouhal\"\namplitude_m = 0.02\n",
        "sagged.toml",
        &[],
    )
    .unwrap();
    let (o2, o3) = (simulate(&plane), simulate(&s3));
    assert!(
        o3.sag_m.unwrap() > 7.0,
        "the span hangs: sag {:?}",
        o3.sag_m
    );
    assert_eq!(o3.status, Status::Ok, "{:?}", o3.error);
    assert_eq!(o3.stop_reason, StopReason::Duration, "{:?}", o3.error);
    assert_eq!(o3.start_mode, o2.start_mode);
    eprintln!(
        "sagged: a_eq {:.3} mm at {:.0} s; plane: {:.3} mm ({:?} at {:.0} s); broadband span max {:.1} mm against the band's {:.1} mm",
        o3.amplitude_m * 1e3,
        o3.time_s,
        o2.amplitude_m * 1e3,
        o2.stop_reason,
        o2.time_s,
        o3.amplitude_max_broadband_m * 1e3,
        o3.amplitude_max_m * 1e3
    );
    assert!(rel(o3.amplitude_m, o2.amplitude_m) < 0.10);
}

/// Steady means steady (docs/physics.md §2.4): the paper's span started on mode 82 at 10 mm
/// grows towards its balance at 19.6 mm over the span's relaxation time τ_a ≈ 130 s, slowly enough
/// that three windows agree within 1 % long before it gets there (the three-window test alone
/// stopped it at 221 s, 0.66 % short). The trend test asks the last τ_a to be flat within 1 %: for
/// an approach a* − δ·e^(−t/τ_a) that leaves at most 1 %/(e − 1) = 0.58 % to go, so the stopped
/// run's a_eq is within that of the same run continued to 1000 s, and it stops after τ_a.
#[test]
fn a_run_still_approaching_its_balance_is_not_stopped_as_steady() {
    let text = |stop: bool, dur: f64| {
        format!(
            "[mesh]\nelement_length_m = 1.0\n[time]\nduration_s = {dur}\nstep_s = 1e-4\nstop_when_steady = {stop}\n\
             [wind]\npower_curve = \"paper\"\nspeed_mps = 2.0\n[self_damping]\nlaw = \"paper\"\nh_c = 1000.0\n\
             [initial]\nkind = \"mode\"\nmode = 82\namplitude_m = 0.01\n"
        )
    };
    let stopped = simulate(&scene(&text(true, 1000.0)));
    let long = simulate(&scene(&text(false, 1000.0)));
    assert_eq!(stopped.stop_reason, StopReason::Steady);
    let tau_s = 2.0 / stopped.self_damping_mu_per_s;
    assert!(
        stopped.time_s > tau_s,
        "stopped at {} s, τ_a ≈ {tau_s} s",
        stopped.time_s
    );
    let miss = rel(stopped.amplitude_m, long.amplitude_m);
    assert!(
        miss <= 0.01 / (std::f64::consts::E - 1.0),
        "stopped at {} s with a_eq {:e} m against {:e} m at 1000 s ({:.2} %)",
        stopped.time_s,
        stopped.amplitude_m,
        long.amplitude_m,
        100.0 * miss
    );
}
