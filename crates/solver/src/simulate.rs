//! Scene → Outcome: builds the model (only the parts the scene needs), runs the time loop,
//! measures the steady amplitude and frequency, and detects divergence.

use crate::chain3::Chain3;
use crate::coupling::{Dampers, NoLoads, PointLoads};
use crate::damping;
use crate::fatigue::{self, Fatigue};
use crate::integrator::{advance, Coef, Isa, PowerSums, Stepped};
use crate::mesh::Chain;
use crate::probe::{dominant_frequency, Envelope, Ring};
use crate::relax::{relax, StaticLoad};
use crate::scene::DragStart;
use crate::scene::{Initial, Scene, WakeSet, Wind};
use crate::wind::{with_model, WindForce, WindVisitor};
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Ok,
    Diverged,
    Cancelled,
    /// The run could not start: the static equilibrium (dynamic relaxation) was not found, or
    /// the sagged chain's step limit is below the scene's step.
    Failed,
}

/// A decimated displacement history at one probe.
#[derive(Clone, Debug, Serialize)]
pub struct ProbeHistory {
    pub position_m: f64,
    pub t_s: Vec<f64>,
    pub y_m: Vec<f64>,
    /// Lateral displacement from the static state (3-D runs; empty for a plane run), m.
    pub z_m: Vec<f64>,
}

/// Everything a run reports. Amplitudes are zero-to-peak over the last envelope window; the
/// `band` values ignore motion below `band_low_hz` (the slow swinging of low span modes), the
/// `broadband` ones do not.
#[derive(Clone, Debug, Serialize)]
pub struct Outcome {
    pub status: Status,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Simulated time reached, s.
    pub time_s: f64,
    /// Span-maximum (antinode) steady amplitude in the band, m.
    pub amplitude_max_m: f64,
    /// Where along the span that maximum is, m.
    pub amplitude_max_position_m: f64,
    /// Mid-span amplitude (the paper's figure; a node for even modes), m.
    pub amplitude_midspan_m: f64,
    /// Amplitude at each probe, m.
    pub amplitude_probes_m: Vec<f64>,
    /// Amplitude at each damper's clamp, m.
    pub amplitude_at_dampers_m: Vec<f64>,
    /// Bending amplitude, stress and strain at the support clamps, and their verdicts
    /// (physics.md §7), at the frequency measured (f_ref if none).
    #[serde(flatten)]
    pub fatigue: Fatigue,
    /// Span-maximum amplitude without the high-pass, m.
    pub amplitude_max_broadband_m: f64,
    /// Dominant frequency of the last window, ignoring motion below `band_low_hz`, Hz.
    pub frequency_hz: Option<f64>,
    /// Dominant frequency over all frequencies, Hz.
    pub frequency_broadband_hz: Option<f64>,
    /// Bin width of the spectrum the frequencies were refined from (1/record length), Hz.
    pub frequency_resolution_hz: Option<f64>,
    /// Lower edge of the band the amplitude and frequency are measured in (f_ref/10), Hz.
    pub band_low_hz: f64,
    pub strouhal_frequency_hz: Option<f64>,
    /// Mode spacing c/2L, Hz.
    pub mode_spacing_hz: f64,
    /// Amplitude within 1 % over three consecutive windows and wind input within 2 % of dissipation.
    pub steady: bool,
    /// Time at which the run became steady, s.
    pub steady_time_s: Option<f64>,
    /// Envelope window length, s.
    pub window_s: f64,
    pub dt_s: f64,
    pub step_limit_s: f64,
    pub element_length_m: f64,
    pub particles: usize,
    pub steps: u64,
    pub wall_s: f64,
    /// Particles × steps / wall time of the time loop.
    pub particle_steps_per_s: f64,
    /// Mean wind input over the last window, W (whole span).
    pub wind_power_w: f64,
    /// Mean self-damping dissipation over the last window, W.
    pub self_damping_power_w: f64,
    /// Mean power the dampers take out of the conductor over the last window, W (all dampers).
    pub damper_power_w: f64,
    /// The dampers on the span; `surrogate` marks stand-in parameter sets.
    pub dampers: Vec<DamperReport>,
    /// (input − dissipation)/max(input, dissipation) over the last window, dissipation being
    /// self-damping plus dampers.
    pub energy_balance_error: f64,
    /// Final self-damping rate μ, 1/s.
    pub self_damping_mu_per_s: f64,
    /// Instruction set of the step.
    pub isa: &'static str,
    /// Inputs that rest on a stand-in or a guessed coefficient.
    pub stand_ins: Vec<String>,
    /// 3-D runs: span maximum of the zero-to-peak lateral (z) envelope over the last window,
    /// broadband (the lateral motion is a low-frequency swing), m. Null for a plane run.
    pub amplitude_lateral_m: Option<f64>,
    /// 3-D runs: static mid-span sag below the clamps' chord (vertical), m. Null for a plane run.
    pub sag_m: Option<f64>,
    /// 3-D runs: static lateral mid-span displacement under the drag, m. Null for a plane run.
    pub blowout_m: Option<f64>,
    /// 3-D runs: the larger static support tension (clamp reaction), N. Null for a plane run.
    pub support_tension_n: Option<f64>,
    /// 3-D runs: horizontal tension H of the static state (= `span.tension_n` within the
    /// relaxation tolerance), N. Null for a plane run.
    pub horizontal_tension_n: Option<f64>,
    /// 3-D runs with a static load: dynamic relaxation steps and final residual (largest net
    /// force on a particle / its static load). Null otherwise.
    pub relaxation_steps: Option<u64>,
    /// The relaxation's final residual (see `relaxation_steps`).
    pub relaxation_residual: Option<f64>,
    #[serde(skip)]
    pub histories: Vec<ProbeHistory>,
}

/// A damper as the summary shows it.
#[derive(Clone, Debug, Serialize)]
pub struct DamperReport {
    #[serde(rename = "type")]
    pub kind: String,
    pub position_m: f64,
    pub surrogate: bool,
}

/// Run-time options that are not part of the physics.
#[derive(Default, Clone, Copy)]
pub struct RunOptions<'a> {
    /// Checked once per envelope window; set it to abandon the run.
    pub cancel: Option<&'a AtomicBool>,
    /// Force an instruction set (default: the best available).
    pub isa: Option<Isa>,
}

/// Runs one scene.
pub fn simulate(scene: &Scene) -> Outcome {
    simulate_with(scene, RunOptions::default())
}

/// Runs one scene with options.
pub fn simulate_with(scene: &Scene, opts: RunOptions) -> Outcome {
    if scene.three_d.is_some() {
        return simulate_3d(scene, opts);
    }
    let chain = initial_chain(scene);
    let dt = scene.time.step_s;
    let y_init: Vec<f64> = chain.y[1..chain.elements()].to_vec();
    with_model(
        &scene.wind,
        scene.conductor.diameter_m,
        chain.l0_m,
        dt,
        &y_init,
        Runner {
            scene,
            chain,
            opts,
            info: StaticInfo::default(),
        },
    )
}

/// The static state a 3-D run started from (all `None` for a plane run).
#[derive(Clone, Copy, Debug, Default)]
struct StaticInfo {
    three_d: bool,
    sag_m: f64,
    blowout_m: f64,
    support_tension_n: f64,
    horizontal_tension_n: f64,
    relaxation: Option<(u64, f64)>,
}

/// The 3-D path: the static equilibrium by dynamic relaxation when there is a static load
/// (gravity, or drag with `drag_start = "static"`), then the same time loop on [`Chain3`].
fn simulate_3d(scene: &Scene, opts: RunOptions) -> Outcome {
    let td = scene.three_d.as_ref().expect("3-D scene");
    let c = &scene.conductor;
    let drag = td.drag_n_per_m(&scene.wind, c.diameter_m);
    let weight = if td.gravity {
        c.mass_kg_per_m * td.gravity_mps2
    } else {
        0.0
    };
    let static_drag = if td.drag_start == DragStart::Static {
        drag
    } else {
        0.0
    };
    let start = initial_chain(scene);
    let mut body = Chain3::from_chain(Chain::new(
        scene.span.length_m,
        scene.mesh.elements,
        scene.span.tension_n,
        c.axial_stiffness_n(),
        c.mass_kg_per_m,
    ));
    let l = scene.span.length_m;
    let mut info = StaticInfo {
        three_d: true,
        horizontal_tension_n: scene.span.tension_n,
        support_tension_n: scene.span.tension_n,
        ..Default::default()
    };
    let mut trib = body.c.l0_m;
    if weight > 0.0 || static_drag > 0.0 {
        let p = StaticLoad {
            weight_n_per_m: weight,
            drag_n_per_m: static_drag,
            mass_kg_per_m: c.mass_kg_per_m,
            ea_n: c.axial_stiffness_n(),
            horizontal_tension_n: scene.span.tension_n,
            tolerance: td.relaxation_tolerance,
            max_steps: td.relaxation_max_steps,
        };
        match relax(&mut body, &p) {
            Ok(r) => {
                let (ys, zs) = body.static_at(l / 2.0);
                info.sag_m = -ys;
                info.blowout_m = zs;
                info.support_tension_n = r.support_tension_n;
                info.horizontal_tension_n = r.horizontal_tension_n;
                info.relaxation = Some((r.steps, r.residual));
                trib = r.arc_length_m / scene.mesh.elements as f64;
            }
            Err(e) => return failed_outcome(scene, e),
        }
        let limit = body.step_limit_s();
        if scene.time.step_s > limit {
            return failed_outcome(
                scene,
                format!(
                    "time.step_s = {:e} s is above the sagged chain's stability limit {limit:e} s: allowed 0 < step_s ≤ {limit:e}",
                    scene.time.step_s
                ),
            );
        }
    }
    // The drag acts in the run whether it was in the static state or starts now.
    body.load_z_n = drag * trib;
    // The scene's initial disturbance, as a displacement from the static state.
    body.c.y.copy_from_slice(&start.y);
    body.c.yp.copy_from_slice(&start.yp);
    let ne = body.c.elements();
    let y_init: Vec<f64> = body.c.y[1..ne].to_vec();
    with_model(
        &scene.wind,
        c.diameter_m,
        trib,
        scene.time.step_s,
        &y_init,
        Runner {
            scene,
            chain: body,
            opts,
            info,
        },
    )
}

/// The outcome of a run that could not start.
fn failed_outcome(scene: &Scene, error: String) -> Outcome {
    Outcome {
        status: Status::Failed,
        error: Some(error),
        time_s: 0.0,
        amplitude_max_m: f64::NAN,
        amplitude_max_position_m: f64::NAN,
        amplitude_midspan_m: f64::NAN,
        amplitude_probes_m: vec![],
        amplitude_at_dampers_m: vec![],
        // No motion was computed: every indicator is NaN (null in JSON).
        fatigue: crate::fatigue::indicators(
            &scene.conductor,
            scene.span.tension_n,
            scene.reference_frequency_hz(),
            f64::NAN,
            f64::NAN,
        ),
        amplitude_max_broadband_m: f64::NAN,
        frequency_hz: None,
        frequency_broadband_hz: None,
        frequency_resolution_hz: None,
        band_low_hz: scene.reference_frequency_hz() / 10.0,
        strouhal_frequency_hz: scene.strouhal_frequency_hz(),
        mode_spacing_hz: scene.wave_speed_mps() / (2.0 * scene.span.length_m),
        steady: false,
        steady_time_s: None,
        window_s: 0.0,
        dt_s: scene.time.step_s,
        step_limit_s: scene.time.step_limit_s,
        element_length_m: scene.mesh.element_length_m,
        particles: scene.mesh.elements + 1,
        steps: 0,
        wall_s: 0.0,
        particle_steps_per_s: 0.0,
        wind_power_w: 0.0,
        self_damping_power_w: 0.0,
        damper_power_w: 0.0,
        dampers: vec![],
        energy_balance_error: 0.0,
        self_damping_mu_per_s: 0.0,
        isa: "",
        stand_ins: vec![],
        amplitude_lateral_m: None,
        sag_m: None,
        blowout_m: None,
        support_tension_n: None,
        horizontal_tension_n: None,
        relaxation_steps: None,
        relaxation_residual: None,
        histories: vec![],
    }
}

/// What the time loop needs from a chain: the 2-D [`Chain`] or the 3-D [`Chain3`]. Chosen
/// before the loop; the loop is generic over it (no dynamic dispatch inside).
pub trait Body: Stepped {
    /// Whether the body has a lateral coordinate (z).
    const LATERAL: bool;
    /// The x–y chain (positions, mass, stations) the recorders and dampers use.
    fn chain(&self) -> &Chain;
    /// The same, to write (the start-up impulse).
    fn chain_mut(&mut self) -> &mut Chain;
    /// Lateral displacement of every particle (empty in 2-D), m.
    fn lateral(&self) -> &[f64];
    /// Lateral displacement at a station (0 in 2-D), m.
    fn z_at(&self, s_m: f64) -> f64;
    /// `steps` steps of the body's kernel (eq. 20).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn advance<W: WindForce, P: PointLoads>(
        &mut self,
        isa: Isa,
        wind: &mut W,
        loads: &mut P,
        fw: &mut [f64],
        co: &Coef,
        t0_s: f64,
        steps: usize,
        measure: bool,
        sums: &mut PowerSums,
    ) where
        Self: Sized,
    {
        advance(isa, self, wind, loads, fw, co, t0_s, steps, measure, sums)
    }
}

impl Body for Chain {
    const LATERAL: bool = false;
    fn chain(&self) -> &Chain {
        self
    }
    fn chain_mut(&mut self) -> &mut Chain {
        self
    }
    fn lateral(&self) -> &[f64] {
        &[]
    }
    fn z_at(&self, _s_m: f64) -> f64 {
        0.0
    }
}

impl Body for Chain3 {
    const LATERAL: bool = true;
    fn chain(&self) -> &Chain {
        &self.c
    }
    fn chain_mut(&mut self) -> &mut Chain {
        &mut self.c
    }
    fn lateral(&self) -> &[f64] {
        &self.z
    }
    fn z_at(&self, s_m: f64) -> f64 {
        Chain3::z_at(self, s_m)
    }
}

/// The straight chain with the scene's initial disturbance applied (at rest, or for a pulse
/// moving at the wave speed).
pub fn initial_chain(scene: &Scene) -> Chain {
    let c = &scene.conductor;
    let mut ch = Chain::new(
        scene.span.length_m,
        scene.mesh.elements,
        scene.span.tension_n,
        c.axial_stiffness_n(),
        c.mass_kg_per_m,
    );
    let n = ch.elements();
    let l = scene.span.length_m;
    let dt = scene.time.step_s;
    match scene.initial {
        Initial::Impulse { .. } => {}
        Initial::Mode { mode, amplitude_m } => {
            for i in 1..n {
                ch.y[i] =
                    amplitude_m * (mode as f64 * std::f64::consts::PI * ch.station_m(i) / l).sin();
            }
        }
        Initial::Random { amplitude_m, seed } => {
            // splitmix64: a fixed, documented generator, so a seed means the same start forever.
            let mut s = seed;
            for i in 1..n {
                let u = crate::wind::splitmix64_unit(&mut s);
                ch.y[i] = amplitude_m * (2.0 * u - 1.0);
            }
        }
        Initial::Pulse {
            position_m,
            width_m,
            amplitude_m,
        } => {
            let cw = scene.wave_speed_mps();
            let g = |s: f64| amplitude_m * (-((s - position_m) / width_m).powi(2)).exp();
            for i in 1..n {
                ch.y[i] = g(ch.station_m(i));
                // One step earlier the bump was c·Δt further left: it travels toward +x.
                ch.yp[i] = g(ch.station_m(i) + cw * dt);
            }
        }
    }
    if !matches!(scene.initial, Initial::Pulse { .. }) {
        ch.yp.copy_from_slice(&ch.y);
    }
    ch
}

struct Runner<'a, B: Body> {
    scene: &'a Scene,
    chain: B,
    opts: RunOptions<'a>,
    info: StaticInfo,
}

impl<B: Body> WindVisitor for Runner<'_, B> {
    type Output = Outcome;
    fn visit<W: WindForce>(self, wind: W) -> Outcome {
        let s = self.scene;
        if s.dampers.is_empty() {
            run_loop(s, self.chain, wind, NoLoads, self.opts, self.info)
        } else {
            let dampers = Dampers::new(
                &s.dampers,
                self.chain.chain(),
                s.time.step_s,
                s.reference_frequency_hz(),
            );
            run_loop(s, self.chain, wind, dampers, self.opts, self.info)
        }
    }
}

/// Stations (fractions of the span) sampled for the frequency estimate besides the probes:
/// irrational-looking, so no standing wave has a node at all of them.
const FREQ_STATIONS: [f64; 7] = [0.0731, 0.1597, 0.2711, 0.3833, 0.5279, 0.6561, 0.8123];

fn run_loop<B: Body, W: WindForce, P: PointLoads>(
    scene: &Scene,
    mut body: B,
    mut wind: W,
    mut loads: P,
    opts: RunOptions,
    info: StaticInfo,
) -> Outcome {
    let isa = opts
        .isa
        .filter(|i| i.available())
        .unwrap_or_else(Isa::detect);
    let dt = scene.time.step_s;
    let l = scene.span.length_m;
    let d = scene.conductor.diameter_m;
    let m = scene.conductor.mass_kg_per_m;
    let t_n = scene.span.tension_n;
    let c = scene.wave_speed_mps();
    let f_ref = scene.reference_frequency_hz();
    let n_total = (scene.time.duration_s / dt).round().max(1.0) as u64;
    let ne = body.chain().elements();
    let interior = ne - 1;

    // Sampling plan: envelope ≥ 64 samples per period of f_ref; windows of ≥ 20 periods and at
    // least one wave round trip 2L/c (a standing wave needs that long to form).
    let stride_e = ((1.0 / (64.0 * f_ref * dt)).floor() as u64).max(1);
    let fs_e = 1.0 / (stride_e as f64 * dt);
    let band_low_hz = f_ref / 10.0;
    let window_s_wanted = (20.0 / f_ref).max(2.0 * l / c);
    let window_samples = ((window_s_wanted * fs_e).ceil() as u64).max(4);
    let window_s = window_samples as f64 / fs_e;
    let freq_every = 4u64;
    let ring_rate = fs_e / freq_every as f64;
    let freq_span_s = (4.0 * window_s)
        .max(20.0 / f_ref)
        .min(scene.time.duration_s / 2.0);
    let ring_cap = ((freq_span_s * ring_rate).ceil() as usize).max(16);
    let stride_h = ((1.0 / (scene.output.history_rate_hz * dt)).round() as u64).max(1);

    let mut mu = initial_mu(scene, f_ref);
    let mut coef = Coef::new(dt, mu, body.chain().mass_kg);
    loads.set_coef(&coef);
    let mut fw = vec![0.0; interior];
    let mut sums = PowerSums::default();

    let probes = &scene.output.probes_m;
    // Envelope points: the probes, mid-span, each damper's clamp, then the first particle from
    // each support clamp (its slope there gives the fatigue indicators).
    let n_probes = probes.len();
    let point_stations: Vec<f64> = probes
        .iter()
        .copied()
        .chain(std::iter::once(l / 2.0))
        .chain(scene.dampers.iter().map(|d| d.position_m))
        .chain([body.chain().station_m(1), body.chain().station_m(ne - 1)])
        .collect();
    let freq_stations: Vec<f64> = probes
        .iter()
        .copied()
        .chain(FREQ_STATIONS.iter().map(|f| f * l))
        .collect();
    let mut point_buf = vec![0.0; point_stations.len()];
    let mut freq_buf = vec![0.0; freq_stations.len()];
    let sample_at = |ch: &Chain, st: &[f64], out: &mut [f64]| {
        for (o, &s) in out.iter_mut().zip(st) {
            *o = ch.y_at(s);
        }
    };
    sample_at(body.chain(), &point_stations, &mut point_buf);
    let mut env = Envelope::new(&body.chain().y[1..ne], band_low_hz, fs_e);
    let lateral_init: &[f64] = if B::LATERAL {
        &body.lateral()[1..ne]
    } else {
        &[]
    };
    let mut env_z = Envelope::new(lateral_init, band_low_hz, fs_e);
    let mut env_pts = Envelope::new(&point_buf, band_low_hz, fs_e);
    let mut ring = Ring::new(freq_stations.len(), ring_cap, ring_rate);
    let hist_len = (n_total / stride_h + 2) as usize;
    let mut histories: Vec<ProbeHistory> = probes
        .iter()
        .map(|&p| ProbeHistory {
            position_m: p,
            t_s: Vec::with_capacity(hist_len),
            y_m: Vec::with_capacity(hist_len),
            z_m: Vec::with_capacity(if B::LATERAL { hist_len } else { 0 }),
        })
        .collect();
    let record = |b: &B, t: f64, h: &mut Vec<ProbeHistory>| {
        for p in h.iter_mut() {
            p.t_s.push(t);
            p.y_m.push(b.chain().y_at(p.position_m));
            if B::LATERAL {
                p.z_m.push(b.z_at(p.position_m));
            }
        }
    };
    record(&body, 0.0, &mut histories);

    let (n_imp, imp_force) = match scene.initial {
        Initial::Impulse {
            force_n,
            duration_s,
        } => (((duration_s / dt).round() as u64).max(1), force_n),
        _ => (0, 0.0),
    };

    let bound = scene.time.divergence_bound_diameters * d;
    let mut status = Status::Ok;
    let mut error = None;
    let mut step: u64 = 0;
    let (mut next_e, mut next_h) = (stride_e, stride_h);
    let mut env_count: u64 = 0;
    let mut in_window: u64 = 0;
    let mut windows: Vec<f64> = Vec::new();
    let mut last_powers = (0.0, 0.0);
    let mut last_damper_w = 0.0;
    let mut steady_since: Option<f64> = None;
    let mut closed_any = false;
    let started = Instant::now();

    while step < n_total {
        let mut next = next_e.min(next_h).min(n_total);
        if step < n_imp {
            next = step + 1;
        }
        let k = (next - step) as usize;
        let measure = next == next_e;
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
        if step <= n_imp {
            // The start-up impulse is a point load on every particle: added as a·F (eq. 20 is linear in F).
            let dy = coef.a * imp_force;
            body.chain_mut().y[1..ne].iter_mut().for_each(|y| *y += dy);
        }
        let t = step as f64 * dt;
        if step == next_h {
            record(&body, t, &mut histories);
            next_h += stride_h;
        }
        if step != next_e {
            continue;
        }
        next_e += stride_e;
        env_count += 1;
        let mut peak = env.sample_with(isa, &body.chain().y[1..ne]);
        if B::LATERAL {
            let pz = env_z.sample_with(isa, &body.lateral()[1..ne]);
            peak = if peak.is_finite() && pz.is_finite() {
                peak.max(pz)
            } else {
                f64::NAN
            };
        }
        sample_at(body.chain(), &point_stations, &mut point_buf);
        env_pts.sample(&point_buf);
        if env_count % freq_every == 0 {
            sample_at(body.chain(), &freq_stations, &mut freq_buf);
            ring.push(&freq_buf);
        }
        if !peak.is_finite() {
            status = Status::Diverged;
            error = Some(format!(
                "non-finite displacement at t = {t:.4} s (step {step})"
            ));
            break;
        }
        if peak > bound {
            status = Status::Diverged;
            error = Some(format!(
                "amplitude {peak:.4e} m passed the bound {} D = {bound:.4e} m at t = {t:.4} s",
                scene.time.divergence_bound_diameters
            ));
            break;
        }
        in_window += 1;
        if in_window < window_samples {
            continue;
        }
        // Close a window.
        in_window = 0;
        env.close_window();
        env_pts.close_window();
        env_z.close_window();
        closed_any = true;
        let amp = env.band_peak().0;
        windows.push(amp);
        let s = sums.samples.max(1) as f64;
        last_powers = (sums.wind_w / s, (sums.self_damping_w + sums.damper_w) / s);
        last_damper_w = sums.damper_w / s;
        sums = PowerSums::default();
        let k = windows.len();
        let within = |a: f64, b: f64| (a - b).abs() <= 0.01 * a.max(b);
        let (pin, pout) = last_powers;
        let balanced =
            (pin - pout).abs() <= 0.02 * pin.max(pout) || pin.max(pout) <= f64::MIN_POSITIVE;
        let steady_now = k >= 3
            && within(windows[k - 1], windows[k - 2])
            && within(windows[k - 2], windows[k - 3])
            && balanced;
        if steady_now {
            steady_since.get_or_insert(t);
        } else {
            steady_since = None;
        }
        if damping::amplitude_dependent(&scene.self_damping) {
            // Slow update of the amplitude-dependent law from the running antinode amplitude (§4.2, §4.3).
            mu = damping::mass_proportional_rate(
                &scene.self_damping,
                amp.max(1e-3 * d),
                f_ref,
                t_n,
                m,
            );
            coef = Coef::new(dt, mu, body.chain().mass_kg);
            loads.set_coef(&coef);
        }
        if opts.cancel.is_some_and(|f| f.load(Ordering::Relaxed)) {
            status = Status::Cancelled;
            error = Some(format!("cancelled at t = {t:.4} s"));
            break;
        }
        if scene.time.stop_when_steady && steady_since.is_some() {
            break;
        }
    }
    let wall_s = started.elapsed().as_secs_f64();
    if !closed_any {
        env.close_window();
        env_pts.close_window();
        env_z.close_window();
        let s = sums.samples.max(1) as f64;
        last_powers = (sums.wind_w / s, (sums.self_damping_w + sums.damper_w) / s);
        last_damper_w = sums.damper_w / s;
    }
    let (amp, imax) = env.band_peak();
    let np = n_probes + 1;
    let nd = scene.dampers.len();
    let freq = dominant_frequency(&ring, ring_cap, band_low_hz);
    let freq_bb = dominant_frequency(&ring, ring_cap, 0.0);
    let (pin, pout) = last_powers;
    let ch = body.chain();
    let particles = ch.particles();
    let mut stand_ins = Vec::new();
    stand_ins.extend(damping::stand_ins(
        &scene.self_damping,
        t_n,
        scene.conductor.rated_strength_n,
    ));
    if let Some(p) = scene
        .conductor
        .preset
        .as_deref()
        .and_then(crate::conductor::preset)
    {
        if p.ei_min_n_m2 == scene.conductor.ei_min_n_m2 {
            stand_ins.push("conductor.ei_min_n_m2: computed from the stranding with handbook wire moduli, not measured (physics.md §1, §7)".to_string());
        }
        if p.outer_wire_modulus_pa == scene.conductor.outer_wire_modulus_pa {
            stand_ins.push("conductor.outer_wire_modulus_pa: a handbook value for hard-drawn aluminium, not measured (physics.md §7)".to_string());
        }
    }
    stand_ins.extend(scene.damper_stand_ins());
    if let Wind::Scanlan(p) = &scene.wind {
        stand_ins.extend(p.stand_in());
    }
    if let Wind::WakeOscillator(p) = &scene.wind {
        if p.parameters == WakeSet::CigreCalibrated
            && p.lift_coefficient == crate::scene::CIGRE_LIFT_COEFFICIENT
        {
            stand_ins.push(format!("wind.lift_coefficient = {} (wind.parameters = \"cigre-calibrated\"): fitted to the CIGRE wind-power curve, not measured (physics.md §3.2)", p.lift_coefficient));
        }
    }
    if let Some(td) = &scene.three_d {
        if td.drag_coefficient > 0.0 && !matches!(scene.wind, Wind::None) {
            stand_ins.push(format!("wind.drag_coefficient = {}: a typical value for a stranded conductor (1.0–1.2), not measured for this one (physics.md §3.3)", td.drag_coefficient));
        }
    }
    Outcome {
        status,
        error,
        time_s: step as f64 * dt,
        amplitude_max_m: amp,
        amplitude_max_position_m: ch.station_m(imax + 1),
        amplitude_midspan_m: env_pts.band_amp[np - 1],
        amplitude_probes_m: env_pts.band_amp[..n_probes].to_vec(),
        amplitude_at_dampers_m: env_pts.band_amp[np..np + nd].to_vec(),
        fatigue: {
            let f = freq.map_or(f_ref, |f| f.0);
            let y1 = env_pts.band_amp[np + nd].max(env_pts.band_amp[np + nd + 1]);
            let slope = fatigue::clamp_slope_rad(y1, ch.station_m(1), f, c);
            fatigue::indicators(&scene.conductor, t_n, f, amp, slope)
        },
        amplitude_max_broadband_m: env.raw_peak(),
        frequency_hz: freq.map(|f| f.0),
        frequency_broadband_hz: freq_bb.map(|f| f.0),
        frequency_resolution_hz: freq.map(|f| f.1),
        band_low_hz,
        strouhal_frequency_hz: scene.strouhal_frequency_hz(),
        mode_spacing_hz: c / (2.0 * l),
        steady: steady_since.is_some(),
        steady_time_s: steady_since,
        window_s,
        dt_s: dt,
        step_limit_s: scene.time.step_limit_s,
        element_length_m: scene.mesh.element_length_m,
        particles,
        steps: step,
        wall_s,
        particle_steps_per_s: particles as f64 * step as f64 / wall_s.max(1e-12),
        wind_power_w: pin,
        self_damping_power_w: pout - last_damper_w,
        damper_power_w: last_damper_w,
        dampers: scene
            .dampers
            .iter()
            .map(|d| DamperReport {
                kind: d.kind.clone(),
                position_m: d.position_m,
                surrogate: d.params.surrogate,
            })
            .collect(),
        energy_balance_error: if pin.max(pout) > 0.0 {
            (pin - pout) / pin.max(pout)
        } else {
            0.0
        },
        self_damping_mu_per_s: mu,
        isa: isa.name(),
        stand_ins,
        amplitude_lateral_m: info.three_d.then(|| env_z.raw_peak()),
        sag_m: info.three_d.then_some(info.sag_m),
        blowout_m: info.three_d.then_some(info.blowout_m),
        support_tension_n: info.three_d.then_some(info.support_tension_n),
        horizontal_tension_n: info.three_d.then_some(info.horizontal_tension_n),
        relaxation_steps: info.relaxation.map(|r| r.0),
        relaxation_residual: info.relaxation.map(|r| r.1),
        histories,
    }
}

/// μ at the start of the run: the law at f_ref (for an amplitude-dependent law, at the initial
/// amplitude or 0.1 D).
fn initial_mu(scene: &Scene, f_ref: f64) -> f64 {
    let y0 = match scene.initial {
        Initial::Mode { amplitude_m, .. }
        | Initial::Random { amplitude_m, .. }
        | Initial::Pulse { amplitude_m, .. } => amplitude_m,
        Initial::Impulse { .. } => 0.1 * scene.conductor.diameter_m,
    };
    damping::mass_proportional_rate(
        &scene.self_damping,
        y0,
        f_ref,
        scene.span.tension_n,
        scene.conductor.mass_kg_per_m,
    )
}
