//! What the time loop records, each a separate type called on its own sampling stride (never on
//! every step): the sampling plan, the span envelope, the point envelopes, the frequency ring,
//! the probe histories and the energy books (docs/physics.md §2, "How amplitude, frequency and
//! steady are measured").

use crate::config::{AxialModel, Scene};
use crate::kernel::body::Body;
use crate::kernel::chain::Chain;
use crate::kernel::coef::PowerSums;
use crate::kernel::isa::Isa;
use crate::run::outcome::{Outcome, ProbeHistory};
use crate::run::probe::{Envelope, Peaks, Ring, Spectrum};
use crate::run::start::StartPlan;

/// Stations (fractions of the span) sampled for the frequency estimate besides the probes:
/// irrational-looking, so no standing wave has a node at all of them.
const FREQ_STATIONS: [f64; 7] = [0.0731, 0.1597, 0.2711, 0.3833, 0.5279, 0.6561, 0.8123];

/// Envelope and power-sum samples a period of f_ref on the cheap tiers, at least (docs/physics.md
/// §2.4). A window holds ≥ 20 periods, so the extremes see the wave at many phases and the means
/// of y_f² and of the powers do not depend on the rate; at 24 (the rate before) the FR-3 runs of
/// the overnight sweep above 5.2 m/s sampled every step (docs/performance.md, "Sixteen samples a
/// period").
pub const CHEAP_TIER_SAMPLES_PER_PERIOD: f64 = 16.0;

/// When the loop samples (docs/physics.md §2.4): the envelope and the power sums every
/// `envelope_stride` steps, the frequency ring on every `freq_every`-th of those; windows of
/// ≥ 20 periods of f_ref and at least one wave round trip 2L/c (a standing wave needs that long to
/// form). Every filter, window and ring is set from the envelope's own rate, 1/(stride·Δt).
///
/// The dynamic tier samples ≥ 64 times a period, the ring every fourth sample. The string tier's
/// default step is a 48th of a period, where that would be every step: the cheap tiers sample
/// ≥ [`CHEAP_TIER_SAMPLES_PER_PERIOD`] times a period (every third step there), and never below
/// 2(f_top + f_ref), f_top the highest frequency its mesh carries, so that the power sums cannot
/// alias the mesh's highest modes to a mean; its ring keeps the chain's ~16 samples a period
/// (docs/performance.md, "The string tier against the dynamic tier").
#[derive(Clone, Copy, Debug)]
pub struct Sampling {
    /// Steps of the whole run.
    pub steps: u64,
    /// Steps between envelope samples.
    pub envelope_stride: u64,
    /// Envelope samples between frequency samples.
    pub freq_every: u64,
    /// Envelope sampling rate, Hz.
    pub envelope_rate_hz: f64,
    /// Lower edge of the measured band (f_ref/10), Hz.
    pub band_low_hz: f64,
    /// Envelope samples per window.
    pub window_samples: u64,
    /// Window length, s.
    pub window_s: f64,
    /// Samples the frequency ring holds.
    pub ring_capacity: usize,
    /// Steps between history samples.
    pub history_stride: u64,
}

impl Sampling {
    /// The plan for `scene` about the reference frequency `f_ref_hz`.
    pub fn new(scene: &Scene, f_ref_hz: f64) -> Sampling {
        let dt = scene.time.step_s;
        let l = scene.span.length_m;
        let c = scene.wave_speed_mps();
        let every = |rate_hz: f64| (1.0 / (rate_hz * dt)).floor() as u64;
        let (envelope_stride, freq_every) = match scene.model.axial {
            AxialModel::Dynamic => (every(64.0 * f_ref_hz).max(1), 4),
            AxialModel::QuasiStatic | AxialModel::AxialGrid => {
                // The top mode of the discrete string under the central difference.
                let dx = l / scene.mesh.elements as f64;
                let f_top = (c * dt / dx).min(1.0).asin() / (std::f64::consts::PI * dt);
                // A default step of exactly 48 a period must give every third step: a quotient
                // within 1e-9 below an integer (48/24 in floating point) counts as that integer.
                let every_q = |rate_hz: f64| (1.0 / (rate_hz * dt) + 1e-9).floor() as u64;
                let k = every_q(CHEAP_TIER_SAMPLES_PER_PERIOD * f_ref_hz)
                    .min(every_q(2.0 * (f_top + f_ref_hz)))
                    .max(1);
                let samples_per_period = 1.0 / (k as f64 * dt * f_ref_hz);
                (k, ((samples_per_period / 16.0).round() as u64).max(1))
            }
        };
        let fs = 1.0 / (envelope_stride as f64 * dt);
        let window_wanted_s = (20.0 / f_ref_hz).max(2.0 * l / c);
        let window_samples = ((window_wanted_s * fs).ceil() as u64).max(4);
        let window_s = window_samples as f64 / fs;
        let ring_rate = fs / freq_every as f64;
        let freq_span_s = (4.0 * window_s)
            .max(20.0 / f_ref_hz)
            .min(scene.time.duration_s / 2.0);
        Sampling {
            steps: (scene.time.duration_s / dt).round().max(1.0) as u64,
            envelope_stride,
            freq_every,
            envelope_rate_hz: fs,
            band_low_hz: f_ref_hz / 10.0,
            window_samples,
            window_s,
            ring_capacity: ((freq_span_s * ring_rate).ceil() as usize).max(16),
            history_stride: ((1.0 / (scene.output.history_rate_hz * dt)).round() as u64).max(1),
        }
    }
}

/// The envelope of every interior particle's displacement (and, in 3-D, its lateral one), and
/// the energy-equivalent amplitude of the band-passed transverse motion.
pub struct SpanEnvelope {
    /// Transverse (y).
    pub y: Envelope,
    /// Lateral (z); no channels in 2-D.
    pub z: Envelope,
    elements: usize,
}

impl SpanEnvelope {
    /// Starts on the body's current state: on a standing-wave start (`start.frequency_hz`) the
    /// transverse filters start in that wave's steady state.
    pub fn new<B: Body>(body: &B, plan: &Sampling, start: &StartPlan, dt_s: f64) -> SpanEnvelope {
        let ne = body.chain().elements();
        let lateral: &[f64] = if B::LATERAL {
            &body.lateral()[1..ne]
        } else {
            &[]
        };
        let ch = body.chain();
        let mut y = Envelope::new(&ch.y[1..ne], plan.band_low_hz, plan.envelope_rate_hz);
        if let Some(f) = start.frequency_hz {
            y.start_on_wave(&ch.y[1..ne], &ch.yp[1..ne], dt_s, f);
        }
        SpanEnvelope {
            y,
            z: Envelope::new(lateral, plan.band_low_hz, plan.envelope_rate_hz),
            elements: ne,
        }
    }
    /// Samples the body; returns the largest magnitudes of this sample (raw NaN if any
    /// displacement is not finite), transverse and lateral together. The band-passed motion is
    /// filtered two samples at a time ([`Envelope::sample_paired_with`]): its magnitude comes
    /// with every second sample and with [`SpanEnvelope::flush`], so a divergence of the
    /// band-passed motion is seen at most one sample late.
    pub fn sample<B: Body>(&mut self, isa: Isa, body: &B) -> Peaks {
        let ne = body.chain().elements();
        let p = self.y.sample_paired_with(isa, &body.chain().y[1..ne]);
        if !B::LATERAL {
            return p;
        }
        let pz = self.z.sample_paired_with(isa, &body.lateral()[1..ne]);
        joined(p, pz)
    }
    /// Filters a held sample, if any (the window is about to close); returns its largest
    /// magnitudes as [`SpanEnvelope::sample`] does (zero if none was held).
    pub fn flush(&mut self, isa: Isa) -> Peaks {
        let p = self.y.flush_with(isa);
        joined(p, self.z.flush_with(isa))
    }
    /// The energy-equivalent antinode amplitude of the last closed window, a_eq = 2·√⟨y_f²⟩:
    /// the band-passed transverse displacement squared, averaged over the window and over the
    /// span (Σ over the interior particles / elements, the trapezoidal mean with the pinned ends);
    /// for one standing wave its antinode amplitude (docs/physics.md §2.4), m.
    pub fn amplitude_eq_m(&self) -> f64 {
        2.0 * (self.y.band_mean_square_sum / self.elements as f64).sqrt()
    }
    /// The same of the band-passed lateral displacement (3-D; 0 in a plane run: no channels), m.
    pub fn amplitude_lateral_eq_m(&self) -> f64 {
        2.0 * (self.z.band_mean_square_sum / self.elements as f64).sqrt()
    }
    /// Its section of the outcome, from the last closed window: a_eq, the span maximum in the
    /// band and where it is on `chain`, the broadband maximum, and (3-D) the lateral maximum.
    pub fn report(&self, o: &mut Outcome, chain: &Chain, three_d: bool) {
        let (amp, imax) = self.y.band_peak();
        o.amplitude_m = self.amplitude_eq_m();
        o.amplitude_max_m = amp;
        o.amplitude_max_position_m = chain.station_m(imax + 1);
        o.amplitude_max_broadband_m = self.y.raw_peak();
        o.amplitude_lateral_m = three_d.then(|| self.amplitude_lateral_eq_m());
        o.amplitude_lateral_max_broadband_m = three_d.then(|| self.z.raw_peak());
    }
    /// Ends the window (with the sample held back, if any, which [`SpanEnvelope::flush`] has
    /// not taken): the amplitudes of its last closed window are then readable.
    pub fn close_window(&mut self, isa: Isa) {
        self.flush(isa);
        self.y.close_window();
        self.z.close_window();
    }
}

/// The transverse and lateral magnitudes of one sample together (raw NaN if either is not
/// finite).
fn joined(p: Peaks, pz: Peaks) -> Peaks {
    Peaks {
        raw: if p.raw.is_finite() && pz.raw.is_finite() {
            p.raw.max(pz.raw)
        } else {
            f64::NAN
        },
        band: p.band.max(pz.band),
    }
}

/// Envelopes at fixed points: the probes, mid-span, each damper's clamp, then the first particle
/// from each support clamp (its slope there gives the fatigue indicators).
pub struct PointEnvelope {
    stations: Stations,
    buf: Vec<f64>,
    env: Envelope,
    probes: usize,
    dampers: usize,
}

impl PointEnvelope {
    /// The points of `scene` on `chain`, starting on its current state (on a standing-wave
    /// start, in that wave's steady state).
    pub fn new(scene: &Scene, chain: &Chain, plan: &Sampling, start: &StartPlan) -> PointEnvelope {
        let ne = chain.elements();
        let probes = &scene.output.probes_m;
        let stations_m: Vec<f64> = probes
            .iter()
            .copied()
            .chain(std::iter::once(scene.span.length_m / 2.0))
            .chain(scene.dampers.iter().map(|d| d.position_m))
            .chain([chain.station_m(1), chain.station_m(ne - 1)])
            .collect();
        let stations = Stations::new(chain, &stations_m);
        let mut buf = vec![0.0; stations_m.len()];
        stations.sample(&chain.y, &mut buf);
        let mut env = Envelope::new(&buf, plan.band_low_hz, plan.envelope_rate_hz);
        if let Some(f) = start.frequency_hz {
            let prev: Vec<f64> = stations_m
                .iter()
                .map(|&s| {
                    let (i, w) = chain.locate(s);
                    chain.yp[i] * (1.0 - w) + chain.yp[i + 1] * w
                })
                .collect();
            env.start_on_wave(&buf, &prev, scene.time.step_s, f);
        }
        PointEnvelope {
            env,
            stations,
            buf,
            probes: probes.len(),
            dampers: scene.dampers.len(),
        }
    }
    /// Samples every point, the envelope compiled for `isa`.
    pub fn sample(&mut self, isa: Isa, chain: &Chain) {
        self.stations.sample(&chain.y, &mut self.buf);
        self.env.sample_with(isa, &self.buf);
    }
    /// Ends the window.
    pub fn close_window(&mut self) {
        self.env.close_window();
    }
    /// Band amplitude at each probe over the last closed window, m.
    pub fn probes_m(&self) -> &[f64] {
        &self.env.band_amp[..self.probes]
    }
    /// Band amplitude at mid-span, m.
    pub fn midspan_m(&self) -> f64 {
        self.env.band_amp[self.probes]
    }
    /// Band amplitude at each damper's clamp, m.
    pub fn at_dampers_m(&self) -> &[f64] {
        let k = self.probes + 1;
        &self.env.band_amp[k..k + self.dampers]
    }
    /// Its section of the outcome: the amplitudes at mid-span, the probes and the dampers.
    pub fn report(&self, o: &mut Outcome) {
        o.amplitude_midspan_m = self.midspan_m();
        o.amplitude_probes_m = self.probes_m().to_vec();
        o.amplitude_at_dampers_m = self.at_dampers_m().to_vec();
    }
    /// The larger band amplitude of the two particles next to the support clamps, m.
    pub fn next_to_clamps_m(&self) -> f64 {
        let k = self.probes + 1 + self.dampers;
        self.env.band_amp[k].max(self.env.band_amp[k + 1])
    }
}

/// Fixed stations on a chain, each as its element and fraction ([`Chain::locate`]), found once:
/// a sample is then [`Chain::y_at`]'s interpolation, bit for bit, without its division and floor.
struct Stations {
    at: Vec<(usize, f64)>,
}

impl Stations {
    fn new(chain: &Chain, stations_m: &[f64]) -> Stations {
        Stations {
            at: stations_m.iter().map(|&s| chain.locate(s)).collect(),
        }
    }
    /// The values of `v` (one per particle) at the stations, into `out`.
    #[inline]
    fn sample(&self, v: &[f64], out: &mut [f64]) {
        for (o, &(i, w)) in out.iter_mut().zip(&self.at) {
            *o = v[i] * (1.0 - w) + v[i + 1] * w;
        }
    }
}

/// The displacement at the probes and seven fixed stations, kept for the frequency estimate.
pub struct FrequencyRing {
    stations: Stations,
    buf: Vec<f64>,
    ring: Ring,
    capacity: usize,
    every: u64,
    calls: u64,
}

impl FrequencyRing {
    /// The stations of `scene` on `chain`.
    pub fn new(scene: &Scene, chain: &Chain, plan: &Sampling) -> FrequencyRing {
        let l = scene.span.length_m;
        let stations_m: Vec<f64> = scene
            .output
            .probes_m
            .iter()
            .copied()
            .chain(FREQ_STATIONS.iter().map(|f| f * l))
            .collect();
        FrequencyRing {
            buf: vec![0.0; stations_m.len()],
            ring: Ring::new(
                stations_m.len(),
                plan.ring_capacity,
                plan.envelope_rate_hz / plan.freq_every as f64,
            ),
            stations: Stations::new(chain, &stations_m),
            capacity: plan.ring_capacity,
            every: plan.freq_every,
            calls: 0,
        }
    }
    /// Called on every envelope sample; keeps one in [`Sampling::freq_every`].
    pub fn sample(&mut self, chain: &Chain) {
        self.calls += 1;
        if self.calls.is_multiple_of(self.every) {
            self.stations.sample(&chain.y, &mut self.buf);
            self.ring.push(&self.buf);
        }
    }
    /// Its section of the outcome: the dominant frequency above `band_low_hz` and over all
    /// frequencies, and the bin width; returns the first, if any, Hz.
    pub fn report(&self, o: &mut Outcome, band_low_hz: f64) -> Option<f64> {
        let [band, broadband] = self.dominant([band_low_hz, 0.0]);
        o.frequency_hz = band.map(|f| f.0);
        o.frequency_broadband_hz = broadband.map(|f| f.0);
        o.frequency_resolution_hz = band.map(|f| f.1);
        o.frequency_hz
    }
    /// (dominant frequency, bin width) above each of `f_low_hz`, Hz, from one spectrum.
    pub fn dominant<const N: usize>(&self, f_low_hz: [f64; N]) -> [Option<(f64, f64)>; N] {
        let spectrum = Spectrum::of(&self.ring, self.capacity);
        f_low_hz.map(|f| spectrum.as_ref().and_then(|s| s.dominant(f)))
    }
}

/// Decimated displacement histories at the probes.
pub struct Histories {
    /// One per probe.
    pub probes: Vec<ProbeHistory>,
    stations: Stations,
    buf: Vec<f64>,
}

impl Histories {
    /// Room for the whole run, so recording never reallocates.
    pub fn new<B: Body>(scene: &Scene, chain: &Chain, plan: &Sampling) -> Histories {
        let len = (plan.steps / plan.history_stride + 2) as usize;
        let probes_m = &scene.output.probes_m;
        Histories {
            stations: Stations::new(chain, probes_m),
            buf: vec![0.0; probes_m.len()],
            probes: scene
                .output
                .probes_m
                .iter()
                .map(|&p| ProbeHistory {
                    position_m: p,
                    t_s: Vec::with_capacity(len),
                    y_m: Vec::with_capacity(len),
                    z_m: Vec::with_capacity(if B::LATERAL { len } else { 0 }),
                })
                .collect(),
        }
    }
    /// Its section of the outcome: the histories themselves.
    pub fn report(self, o: &mut Outcome) {
        o.histories = self.probes;
    }
    /// Records the body at time `t_s`.
    pub fn record<B: Body>(&mut self, body: &B, t_s: f64) {
        self.stations.sample(&body.chain().y, &mut self.buf);
        for (p, &y) in self.probes.iter_mut().zip(&self.buf) {
            p.t_s.push(t_s);
            p.y_m.push(y);
        }
        if B::LATERAL {
            self.stations.sample(body.lateral(), &mut self.buf);
            for (p, &z) in self.probes.iter_mut().zip(&self.buf) {
                p.z_m.push(z);
            }
        }
    }
}

/// Mean powers over a window, from the sums the measuring steps accumulate, W.
#[derive(Clone, Copy, Debug, Default)]
pub struct EnergyBooks {
    /// Wind input.
    pub wind_w: f64,
    /// Self-damping plus dampers.
    pub dissipated_w: f64,
    /// Dampers alone.
    pub damper_w: f64,
}

impl EnergyBooks {
    /// The means of `sums`.
    pub fn of(sums: &PowerSums) -> EnergyBooks {
        let s = sums.samples.max(1) as f64;
        EnergyBooks {
            wind_w: sums.wind_w / s,
            dissipated_w: (sums.self_damping_w + sums.damper_w) / s,
            damper_w: sums.damper_w / s,
        }
    }
    /// Input and dissipation within 2 % (or both nil).
    pub fn balanced(&self) -> bool {
        let (pin, pout) = (self.wind_w, self.dissipated_w);
        (pin - pout).abs() <= 0.02 * pin.max(pout) || pin.max(pout) <= f64::MIN_POSITIVE
    }
    /// Its section of the outcome: the window's mean powers and their balance.
    pub fn report(&self, o: &mut Outcome) {
        o.wind_power_w = self.wind_w;
        o.self_damping_power_w = self.dissipated_w - self.damper_w;
        o.damper_power_w = self.damper_w;
        o.energy_balance_error = self.balance_error();
    }
    /// (input − dissipation)/max(input, dissipation), 0 when both are nil.
    pub fn balance_error(&self) -> f64 {
        let (pin, pout) = (self.wind_w, self.dissipated_w);
        if pin.max(pout) > 0.0 {
            (pin - pout) / pin.max(pout)
        } else {
            0.0
        }
    }
}
