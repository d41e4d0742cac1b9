//! The time loop, in the order of argmin's executor: step the body to the next sampling point,
//! let the observers record, then ask the stopping rules whether to end and why. Nothing in it
//! allocates; the observers run on their sampling strides, outside the vectorised step.

use crate::config::{stand_ins, Initial, Scene};
use crate::kernel::body::Body;
use crate::kernel::chain::Chain;
use crate::kernel::coef::{Coef, PowerSums};
use crate::kernel::isa::Isa;
use crate::kernel::loads::{PointLoads, WindForce};
use crate::model::fatigue;
use crate::model::self_damping;
use crate::run::modes::{modal_content, Snapshot, MODES_LISTED};
use crate::run::observers::{
    EnergyBooks, FrequencyRing, Histories, PointEnvelope, Sampling, SpanEnvelope,
};
use crate::run::outcome::{
    DamperReport, Outcome, Status, StopReason, MIXTURE_RATIO, TD_EBM_TOLERANCE,
};
use crate::run::start::StartPlan;
use crate::run::stop::{
    relaxation_windows, Cancel, DecayDetector, Divergence, Settled, SteadyDetector,
};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// Run-time options that are not part of the physics.
#[derive(Default, Clone, Copy)]
pub struct RunOptions<'a> {
    /// Checked once per envelope window; set it to abandon the run.
    pub cancel: Option<&'a AtomicBool>,
    /// Force an instruction set (default: the best available).
    pub isa: Option<Isa>,
}

/// The static state a 3-D run started from (all zero for a plane run).
#[derive(Clone, Copy, Debug, Default)]
pub struct StaticInfo {
    /// Whether the run is on the 3-D path.
    pub three_d: bool,
    /// Static mid-span sag, m.
    pub sag_m: f64,
    /// Static lateral mid-span displacement, m.
    pub blowout_m: f64,
    /// Larger static support tension, N.
    pub support_tension_n: f64,
    /// Horizontal tension of the static state, N.
    pub horizontal_tension_n: f64,
    /// Relaxation steps and final residual, if a static load was relaxed.
    pub relaxation: Option<(u64, f64)>,
}

impl StaticInfo {
    /// Its section of the outcome: the static state (3-D runs), null for a plane run.
    fn report(&self, o: &mut Outcome) {
        o.sag_m = self.three_d.then_some(self.sag_m);
        o.blowout_m = self.three_d.then_some(self.blowout_m);
        o.support_tension_n = self.three_d.then_some(self.support_tension_n);
        o.horizontal_tension_n = self.three_d.then_some(self.horizontal_tension_n);
        o.relaxation_steps = self.relaxation.map(|r| r.0);
        o.relaxation_residual = self.relaxation.map(|r| r.1);
    }
}

/// The self-damping rate μ and the step coefficients it sets; an amplitude-dependent law is
/// updated from the running antinode amplitude once per window (docs/physics.md §4.2, §4.3).
struct Damping<'a> {
    scene: &'a Scene,
    f_ref_hz: f64,
    mu_per_s: f64,
}

impl Damping<'_> {
    /// μ at the start: the law at f_ref (for an amplitude-dependent law, at the start
    /// amplitude, or 0.1 D for the impulse).
    fn initial<'a>(scene: &'a Scene, f_ref_hz: f64, start: &StartPlan) -> Damping<'a> {
        let y0 = match scene.initial {
            Initial::Impulse { .. } => 0.1 * scene.conductor.diameter_m,
            _ => start.amplitude_m,
        };
        let mut d = Damping {
            scene,
            f_ref_hz,
            mu_per_s: 0.0,
        };
        d.mu_per_s = d.rate(y0);
        d
    }
    fn rate(&self, y_m: f64) -> f64 {
        self_damping::mass_proportional_rate(
            &self.scene.self_damping,
            y_m,
            self.f_ref_hz,
            self.scene.span.tension_n,
            self.scene.conductor.mass_kg_per_m,
        )
    }
    /// The new μ after a window of antinode amplitude `amp_m`, if the law depends on it.
    fn update(&mut self, amp_m: f64) -> Option<f64> {
        if !self_damping::amplitude_dependent(&self.scene.self_damping) {
            return None;
        }
        self.mu_per_s = self.rate(amp_m.max(1e-3 * self.scene.conductor.diameter_m));
        Some(self.mu_per_s)
    }
}

/// Runs `scene` on `body` (set on `start`) with `wind` and `loads` to its end: the duration,
/// steadiness or decay (with `time.stop_when_steady`), divergence or cancellation.
pub fn run_loop<B: Body, W: WindForce, P: PointLoads>(
    scene: &Scene,
    mut body: B,
    mut wind: W,
    mut loads: P,
    opts: RunOptions,
    info: StaticInfo,
    start: &StartPlan,
) -> Outcome {
    let isa = opts
        .isa
        .filter(|i| i.available())
        .unwrap_or_else(Isa::detect);
    let dt = scene.time.step_s;
    let f_ref = scene.reference_frequency_hz();
    let plan = Sampling::new(scene, f_ref);
    let ne = body.chain().elements();

    let mut damping = Damping::initial(scene, f_ref, start);
    let mut coef = Coef::new(dt, damping.mu_per_s, body.chain().mass_kg);
    loads.set_coef(&coef);
    let mut fw = vec![0.0; ne - 1];
    let mut sums = PowerSums::default();

    // Observers.
    let mut span = SpanEnvelope::new(&body, &plan, start, dt);
    let mut points = PointEnvelope::new(scene, body.chain(), &plan, start);
    let mut freq = FrequencyRing::new(scene, body.chain(), &plan);
    let mut histories = Histories::new::<B>(scene, body.chain(), &plan);
    histories.record(&body, 0.0);
    let mut books = EnergyBooks::default();

    // Stopping rules.
    let d = scene.conductor.diameter_m;
    let divergence = Divergence {
        bound_m: scene.time.divergence_bound_diameters * d,
        bound_diameters: scene.time.divergence_bound_diameters,
        gross_bound_m: scene.span.length_m / 20.0,
    };
    let mut steady = SteadyDetector::default();
    let mut decay = DecayDetector::new(scene.time.decay_floor_diameters * d);
    let cancel = Cancel(opts.cancel);

    // The paper's start-up impulse: a point load on every particle for its first steps.
    let (impulse_steps, impulse_n) = match scene.initial {
        Initial::Impulse {
            force_n,
            duration_s,
        } => (((duration_s / dt).round() as u64).max(1), force_n),
        _ => (0, 0.0),
    };

    let mut step: u64 = 0;
    let (mut next_envelope, mut next_history) = (plan.envelope_stride, plan.history_stride);
    let mut in_window: u64 = 0;
    let mut closed_any = false;
    let started = Instant::now();

    let (stop_reason, error) = loop {
        if step >= plan.steps {
            break (StopReason::Duration, None);
        }
        // Step to the next sampling point (one step at a time during the impulse).
        let mut next = next_envelope.min(next_history).min(plan.steps);
        if step < impulse_steps {
            next = step + 1;
        }
        let measure = next == next_envelope;
        let k = (next - step) as usize;
        body.advance(
            isa,
            &mut wind,
            &mut loads,
            &mut fw,
            &coef,
            step as f64 * dt,
            k,
            measure,
            &mut sums,
        );
        step = next;
        if step <= impulse_steps {
            // Eq. 20 is linear in F: the impulse adds a·F to every particle.
            let dy = coef.a * impulse_n;
            body.chain_mut().y[1..ne].iter_mut().for_each(|y| *y += dy);
        }
        let t = step as f64 * dt;

        // Observe.
        if step == next_history {
            histories.record(&body, t);
            next_history += plan.history_stride;
        }
        if step != next_envelope {
            continue;
        }
        next_envelope += plan.envelope_stride;
        let peak = span.sample(isa, &body);
        points.sample(isa, body.chain());
        freq.sample(body.chain());

        // Decide.
        if let Some(cause) = divergence.check(peak, t, step) {
            break (StopReason::Diverged, Some(cause));
        }
        in_window += 1;
        if in_window < plan.window_samples {
            continue;
        }
        in_window = 0;
        // A sample the span envelope held back is filtered now, and checked, before the window
        // closes on it.
        if let Some(cause) = divergence.check(span.flush(isa), t, step) {
            break (StopReason::Diverged, Some(cause));
        }
        span.close_window(isa);
        points.close_window();
        closed_any = true;
        books = EnergyBooks::of(&sums);
        sums = PowerSums::default();
        let amp = span.amplitude_eq_m();
        let relax = relaxation_windows(
            amp,
            f_ref,
            scene.conductor.mass_kg_per_m,
            scene.span.length_m,
            books.dissipated_w,
            plan.window_s,
        );
        let settled = steady.close_window(
            amp,
            points.next_to_clamps_m(),
            span.amplitude_lateral_eq_m(),
            &books,
            t,
            relax,
        );
        let decayed = decay.close_window(amp);
        if let Some(mu) = damping.update(amp) {
            coef = Coef::new(dt, mu, body.chain().mass_kg);
            loads.set_coef(&coef);
        }
        if cancel.requested() {
            break (
                StopReason::Cancelled,
                Some(format!("cancelled at t = {t:.4} s")),
            );
        }
        if scene.time.stop_when_steady {
            match settled {
                Settled::Steady => break (StopReason::Steady, None),
                Settled::Wandering => break (StopReason::Wandering, None),
                Settled::No => {}
            }
        }
        if scene.time.stop_when_steady && decayed {
            break (StopReason::Decayed, None);
        }
    };
    let wall_s = started.elapsed().as_secs_f64();
    if !closed_any {
        span.close_window(isa);
        points.close_window();
        books = EnergyBooks::of(&sums);
    }
    let status = stop_reason.status();
    let mut warnings: Vec<String> = start.note.iter().cloned().collect();
    if !closed_any && status == Status::Ok {
        warnings.push(format!(
            "the run ({:.4} s) is shorter than one measuring window ({:.4} s: 20 periods of f_ref and one wave round trip 2L/c): its amplitudes are over the whole run and cannot show whether it is steady; run at least {:.4} s for one window, three (and the span's relaxation time) for the steady test",
            step as f64 * dt,
            plan.window_s,
            plan.window_s
        ));
    }

    // The outcome, each measurer filling its own section.
    let ch = body.chain();
    let particles = ch.particles();
    let mut o = Outcome {
        status,
        stop_reason,
        error,
        time_s: step as f64 * dt,
        band_low_hz: plan.band_low_hz,
        window_s: plan.window_s,
        particles,
        steps: step,
        wall_s,
        particle_steps_per_s: particles as f64 * step as f64 / wall_s.max(1e-12),
        self_damping_mu_per_s: damping.mu_per_s,
        isa: isa.name(),
        warnings,
        ..Outcome::unmeasured(scene)
    };
    span.report(&mut o, ch, info.three_d);
    points.report(&mut o);
    let f = freq.report(&mut o, plan.band_low_hz).unwrap_or(f_ref);
    books.report(&mut o);
    steady.report(&mut o);
    start.report(&mut o);
    info.report(&mut o);
    histories.report(&mut o);
    // The clamp amplitude the strain is judged on: the last window's, or on a wandering stop the
    // greatest the steady test held (docs/physics.md §2.4); without a closed window, the run's.
    let clamp_m = if closed_any {
        steady.clamp_for_strain_m(stop_reason == StopReason::Wandering)
    } else {
        points.next_to_clamps_m()
    };
    let slope = fatigue::clamp_slope_rad(clamp_m, ch.station_m(1), f, scene.wave_speed_mps());
    o.fatigue = fatigue::indicators(
        &scene.conductor,
        scene.span.tension_n,
        f,
        o.amplitude_max_m,
        slope,
    );
    // Strain is linear in the clamp amplitude: the windows' spread scales the figure.
    if closed_any && clamp_m > 0.0 {
        let (lo, hi) = steady
            .clamp_windows_m(stop_reason == StopReason::Wandering)
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), a| {
                (lo.min(a), hi.max(a))
            });
        let e = o.fatigue.bending_strain_pp;
        o.bending_strain_pp_range = Some([e * lo / clamp_m, e * hi / clamp_m]);
    }
    // Below the curve's data the force runs on the extrapolated tail (docs/physics.md §3.4).
    let (below, below_line) = scene
        .wind
        .model()
        .below_wind_data(o.amplitude_m, scene.conductor.diameter_m);
    o.amplitude_below_wind_data = below;
    o.stand_ins = stand_ins(scene);
    o.stand_ins
        .extend(crate::config::stand_ins::mesh_stand_in(scene));
    o.stand_ins.extend(below_line);
    // The band over the curve's admissible tails, by the energy balance (docs/physics.md §5.1);
    // a scene the balance cannot take has none.
    // Only where the force follows a curve (the flag's curve): the wake oscillator has none.
    if scene.wind.model().force_curve().is_some() {
        crate::ebm::band::fill_outcome(scene, &mut o);
    }
    compare_with_ebm(scene, &mut o);
    modal_books(scene, ch, dt, f, plan.band_low_hz, &mut o);
    o.dampers = scene
        .dampers
        .iter()
        .map(|d| DamperReport {
            kind: d.kind.clone(),
            position_m: d.position_m,
            surrogate: d.params.surrogate,
        })
        .collect();
    o
}

/// The modes that carry the vibration at the end of an ok run, and the wind's power against what
/// the wind model gives each of them as one wave at its own amplitude (§5's P_w;
/// docs/physics.md §2.4, "Modes").
fn modal_books(scene: &Scene, ch: &Chain, dt: f64, f_hz: f64, band_low_hz: f64, o: &mut Outcome) {
    if o.status != Status::Ok {
        return;
    }
    let snap = Snapshot {
        y: &ch.y[..=ch.elements()],
        y_prev: &ch.yp[..=ch.elements()],
        dt_s: dt,
        length_m: scene.span.length_m,
        wave_speed_mps: scene.wave_speed_mps(),
        ea_over_t: scene.conductor.axial_stiffness_n() / scene.span.tension_n,
    };
    let all = modal_content(&snap, f_hz, band_low_hz);
    let curve_w: f64 = all
        .iter()
        .map(|m| {
            scene.span.length_m
                * crate::ebm::wind_power_w_per_m(scene, m.amplitude_m, m.frequency_hz)
        })
        .sum();
    o.wind_input_vs_curve =
        (curve_w > 0.0 && o.wind_power_w.is_finite()).then(|| o.wind_power_w / curve_w);
    o.modes = all.into_iter().take(MODES_LISTED).collect();
}

/// The energy balance beside the time domain, and the mixture flag (docs/physics.md §5.2): a run
/// that measured an amplitude gets the balance's amplitude on the same scene (milliseconds), the
/// ratio, and whether they differ by more than 10 %.
fn compare_with_ebm(scene: &Scene, o: &mut Outcome) {
    if o.status != Status::Ok || o.amplitude_m.is_nan() || o.amplitude_m <= 0.0 {
        return;
    }
    o.mixture = Some(o.amplitude_max_m > MIXTURE_RATIO * o.amplitude_m);
    if let Ok(r) = crate::ebm::solve(scene, &scene.ebm) {
        let a = r.amplitude_max_m;
        if a.is_finite() && a > 0.0 {
            let ratio = o.amplitude_m / a;
            o.ebm_amplitude_m = Some(a);
            o.td_over_ebm = Some(ratio);
            o.td_ebm_differ = Some((ratio - 1.0).abs() > TD_EBM_TOLERANCE);
        }
    }
}
