//! The text of `aeolian run` and `aeolian ebm`.

use aeolian_solver::{Balance, DamperPowerForm, EbmResult, Outcome, Scene};
use std::fmt;

/// Metres as millimetres with three decimals.
fn mm(v: f64) -> String {
    format!("{:.3} mm", v * 1e3)
}

/// A run's summary: status, amplitudes, frequency, energy, clamp bending, mesh and speed.
pub struct RunSummary<'a> {
    pub scene: &'a Scene,
    pub outcome: &'a Outcome,
}

impl fmt::Display for RunSummary<'_> {
    fn fmt(&self, w: &mut fmt::Formatter) -> fmt::Result {
        let (scene, o) = (self.scene, self.outcome);
        writeln!(
            w,
            "status            {:?}{}",
            o.status,
            o.error
                .as_ref()
                .map(|e| format!(": {e}"))
                .unwrap_or_default()
        )?;
        if let Some(f) = o.strouhal_frequency_hz {
            writeln!(w, "strouhal freq.    {f:.3} Hz")?;
        }
        writeln!(w, "stop reason       {}", o.stop_reason.name())?;
        writeln!(
            w,
            "amplitude         {} (energy-equivalent antinode 2·√⟨y²⟩ over the span, above {:.2} Hz)",
            mm(o.amplitude_m),
            o.band_low_hz
        )?;
        if let (Some(true), Some([lo, hi])) = (o.amplitude_below_wind_data, o.amplitude_band_m) {
            writeln!(
                w,
                "amplitude band    {} to {} over the wind curve's admissible tails (below its data, docs/physics.md §5.1){}",
                mm(lo),
                mm(hi),
                match (o.bending_strain_pp_band, o.endurance_verdict_holds_across_band) {
                    (Some([a, b]), Some(holds)) => format!(
                        "; strain {:.1}–{:.1} µε pp, the 150 µε verdict {}",
                        a * 1e6,
                        b * 1e6,
                        if holds { "holds across it" } else { "CHANGES within it" }
                    ),
                    _ => String::new(),
                }
            )?;
        }
        writeln!(
            w,
            "amplitude max     {} at {:.2} m (zero-to-peak, above {:.2} Hz)",
            mm(o.amplitude_max_m),
            o.amplitude_max_position_m,
            o.band_low_hz
        )?;
        writeln!(w, "amplitude mid     {}", mm(o.amplitude_midspan_m))?;
        if let (Some(n), Some(a), Some(f)) =
            (o.start_mode, o.start_amplitude_m, o.start_frequency_hz)
        {
            writeln!(
                w,
                "started on        mode {n} at {} ({f:.3} Hz at that amplitude)",
                mm(a)
            )?;
        }
        for warning in &o.warnings {
            writeln!(w, "warning           {warning}")?;
        }
        for (p, a) in scene.output.probes_m.iter().zip(&o.amplitude_probes_m) {
            writeln!(w, "  probe {p:>8.2} m {}", mm(*a))?;
        }
        match o.frequency_hz {
            Some(f) => writeln!(
                w,
                "frequency         {f:.3} Hz (record bin {:.3} Hz)",
                o.frequency_resolution_hz.unwrap_or(0.0)
            )?,
            None => writeln!(w, "frequency         -")?,
        }
        writeln!(
            w,
            "steady            {}{}",
            o.steady,
            o.steady_time_s
                .map(|t| format!(" since {t:.1} s"))
                .unwrap_or_default()
        )?;
        writeln!(
            w,
            "energy            wind {:.4e} W, self-damping {:.4e} W",
            o.wind_power_w, o.self_damping_power_w
        )?;
        let fa = &o.fatigue;
        writeln!(
        w,
        "clamp bending     Y_b {:.3} mm pp at 89 mm, σ_a {:.2} MPa, ε {:.0} µε pp ({} the 150 µε limit); from f·y_max: {:.2} MPa",
        fa.bending_amplitude_pp_m * 1e3,
        fa.bending_stress_pa * 1e-6,
        fa.bending_strain_pp * 1e6,
        match fa.within_endurance_limit {
            Some(true) => "within",
            Some(false) => "OVER",
            None => "no verdict on",
        },
        fa.bending_stress_antinode_pa * 1e-6
    )?;
        if let Some([lo, hi]) = o.bending_strain_pp_range {
            writeln!(
                w,
                "strain range      {:.1}–{:.1} µε pp over the windows the steady test judged{}",
                lo * 1e6,
                hi * 1e6,
                if o.stop_reason == aeolian_solver::StopReason::Wandering {
                    " (wandering: the clamp never settled; the strain is the greatest)"
                } else {
                    ""
                }
            )?;
        }
        if let (Some(a), Some(r)) = (o.ebm_amplitude_m, o.td_over_ebm) {
            writeln!(
                w,
                "energy balance    {} on the same scene: time domain / EBM = {r:.3}{}{}",
                mm(a),
                if o.td_ebm_differ == Some(true) {
                    " (MORE than 10 % apart, docs/physics.md §5.2)"
                } else {
                    ""
                },
                if o.mixture == Some(true) {
                    "; a MIXTURE of modes (span max > 1.5 a_eq): read the strain, not a_eq"
                } else {
                    ""
                }
            )?;
        }
        if !o.modes.is_empty() {
            let list: Vec<String> = o
                .modes
                .iter()
                .take(3)
                .map(|m| {
                    format!(
                        "{} ({:.3} Hz, {}, {:.0} %)",
                        m.mode,
                        m.frequency_hz,
                        mm(m.amplitude_m),
                        100.0 * m.energy_share
                    )
                })
                .collect();
            writeln!(
                w,
                "modes             {}{}",
                list.join(", "),
                o.wind_input_vs_curve
                    .map(|r| format!(
                        "; wind input / the curve's for these modes one by one = {r:.3}"
                    ))
                    .unwrap_or_default()
            )?;
        }
        if let (Some(n), Some(h)) = (fa.safe_border_line_cycles, fa.safe_border_line_hours) {
            writeln!(
                w,
                "CIGRE safe border {n:.3e} cycles = {h:.3e} h of this vibration"
            )?;
        }
        if scene.three_d.is_some() {
            writeln!(
                w,
                "3-D               lateral amplitude {} (energy-equivalent, as above), span max {} (broadband)",
                mm(o.amplitude_lateral_m.unwrap_or(f64::NAN)),
                mm(o.amplitude_lateral_max_broadband_m.unwrap_or(f64::NAN))
            )?;
            writeln!(
        w,
            "static            sag {:.4} m, blow-out {:.4} m, H {:.1} N, support tension {:.1} N{}",
            o.sag_m.unwrap_or(f64::NAN),
            o.blowout_m.unwrap_or(f64::NAN),
            o.horizontal_tension_n.unwrap_or(f64::NAN),
            o.support_tension_n.unwrap_or(f64::NAN),
            match (o.relaxation_steps, o.relaxation_residual) {
                (Some(n), Some(r)) => format!(" (dynamic relaxation: {n} steps, residual {r:.1e})"),
                _ => " (straight: no static load)".into(),
            }
        )?;
        }
        writeln!(
            w,
            "mesh              {} particles, dx = {:.4} m, dt = {:.3e} s ({:.2} of the limit)",
            o.particles,
            o.element_length_m,
            o.dt_s,
            o.dt_s / o.step_limit_s
        )?;
        writeln!(
            w,
            "run               {} steps in {:.2} s, {:.3e} particle-steps/s ({}, axial model {})",
            o.steps, o.wall_s, o.particle_steps_per_s, o.isa, o.axial_model
        )?;
        let sc = self.scene;
        let safe = aeolian_solver::model::fatigue::SafeDesign::of(
            &sc.conductor,
            sc.span.tension_n,
            sc.span.length_m,
        );
        writeln!(w, "safe design       {}", safe.line())?;
        for s in &o.stand_ins {
            writeln!(w, "stand-in          {s}")?;
        }

        Ok(())
    }
}

/// The energy balance method's result: amplitude, frequency, the powers at the balance.
pub struct EbmSummary<'a>(pub &'a EbmResult);

impl fmt::Display for EbmSummary<'_> {
    fn fmt(&self, w: &mut fmt::Formatter) -> fmt::Result {
        let r = self.0;
        let balance = match r.balance {
            Balance::Found => String::new(),
            Balance::NoVibration => {
                " (no vibration: dissipation exceeds the wind input at every amplitude)".into()
            }
            Balance::AboveBound => {
                " (wind input still exceeds dissipation at 5 D: a bound, not a balance)".into()
            }
        };
        writeln!(w, "method            energy balance (docs/physics.md §5)")?;
        writeln!(
            w,
            "amplitude max     {} (zero-to-peak antinode, y/D = {:.4}){balance}",
            mm(r.amplitude_max_m),
            r.amplitude_over_diameter
        )?;
        if let Some(b) = r.amplitude_band.as_ref().filter(|b| b.below_wind_data) {
            writeln!(
                w,
                "amplitude band    {} to {} over the wind curve's admissible tails (below its data; ends by {} and {}, docs/physics.md §5.1)",
                mm(b.low_m),
                mm(b.high_m),
                b.low_by.as_deref().unwrap_or("the nominal tail"),
                b.high_by.as_deref().unwrap_or("the nominal tail")
            )?;
        }
        writeln!(
            w,
            "frequency         {:.3} Hz (λ = {:.3} m)",
            r.frequency_hz, r.wavelength_m
        )?;
        writeln!(
            w,
            "wind power        {:.4e} W (wind.power_curve = {})",
            r.wind_power_w, r.wind_power_source
        )?;
        writeln!(
            w,
            "self-damping      {:.4e} W ({} law)",
            r.self_damping_power_w, r.self_damping_law
        )?;
        if !r.dampers.is_empty() {
            let form = match r.damper_power_form {
                DamperPowerForm::Wave => "wave",
                DamperPowerForm::Simple => "simple",
            };
            writeln!(
                w,
                "dampers           {:.4e} W (ebm.damper_power = {form})",
                r.damper_power_w
            )?;
            for d in &r.dampers {
                writeln!(
                    w,
                    "  {:<6} {:>7.2} m  {:.4e} W  Z = {:.1}{:+.1}i N·s/m  E = {:.4}  clamp {:.3} m/s{}",
                    d.kind,
                    d.position_m,
                    d.power_w,
                    d.impedance_re_n_s_per_m,
                    d.impedance_im_n_s_per_m,
                    d.absorbed_fraction,
                    d.clamp_velocity_mps,
                    if d.surrogate {
                        "  (surrogate)".to_string()
                    } else if d.impedance_source != "model" {
                        format!("  ({})", d.impedance_source)
                    } else {
                        String::new()
                    }
                )?;
            }
        }
        writeln!(w, "assumptions       {}", r.assumptions)?;
        writeln!(w, "safe design       {}", r.safe_design.line())?;
        for s in &r.stand_ins {
            writeln!(w, "stand-in          {s}")?;
        }
        Ok(())
    }
}
