//! What a run reports: [`Outcome`], its [`Status`], the probe histories and the dampers as the
//! summary shows them. `docs/scenes.md` lists every field.

use crate::config::Scene;
use crate::model::fatigue::{self, Fatigue};
use serde::Serialize;

/// How a run ended, derived from its [`StopReason`] ([`StopReason::status`]).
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

/// What ended a run: the `stop_reason` of the summary and the runs table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StopReason {
    /// It ran to `time.duration_s`.
    Duration,
    /// It became steady (with `time.stop_when_steady`).
    Steady,
    /// Its amplitude fell below `time.decay_floor_diameters` (with `time.stop_when_steady`).
    Decayed,
    /// It diverged.
    Diverged,
    /// It could not start (see [`Status::Failed`]).
    Failed,
    /// It was cancelled.
    Cancelled,
    /// Not a time-domain run: the energy balance of a sweep with `method = "ebm"`.
    EnergyBalance,
    /// Its energy became steady but its clamp amplitude kept moving over the steady test's whole
    /// history (a slowly beating mixture of modes, with `time.stop_when_steady`): the strain is the
    /// greatest over that history, `bending_strain_pp_range` its spread (docs/physics.md §2.4).
    Wandering,
}

impl StopReason {
    /// The status it gives the run: `ok` for a run that ran to its end (duration, steady,
    /// decayed), else the failure of the same name.
    pub fn status(self) -> Status {
        match self {
            StopReason::Duration
            | StopReason::Steady
            | StopReason::Decayed
            | StopReason::Wandering
            | StopReason::EnergyBalance => Status::Ok,
            StopReason::Diverged => Status::Diverged,
            StopReason::Failed => Status::Failed,
            StopReason::Cancelled => Status::Cancelled,
        }
    }
    /// The name written in the summary and the runs table.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Duration => "duration",
            StopReason::Steady => "steady",
            StopReason::Decayed => "decayed",
            StopReason::Diverged => "diverged",
            StopReason::Failed => "failed",
            StopReason::Cancelled => "cancelled",
            StopReason::EnergyBalance => "energy-balance",
            StopReason::Wandering => "wandering",
        }
    }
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

/// The span maximum over a_eq above which a run is flagged a mixture (docs/physics.md §5.2): one
/// standing wave reads 1 bare and up to 1.35 with dampers (their travelling part); a mixture of
/// neighbouring modes beats up to 2.
pub const MIXTURE_RATIO: f64 = 1.5;

/// The relative difference between the time domain's a_eq and the energy balance's amplitude
/// above which a run is flagged (docs/physics.md §5.2).
pub const TD_EBM_TOLERANCE: f64 = 0.10;

/// Everything a run reports. Amplitudes are over the last envelope window; the `band` values
/// ignore motion below `band_low_hz` (the slow swinging of low span modes), the `broadband`
/// ones do not. `amplitude_m` is the primary figure (docs/physics.md §2.4).
#[derive(Clone, Debug, Serialize)]
pub struct Outcome {
    pub status: Status,
    /// What ended the run.
    pub stop_reason: StopReason,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Simulated time reached, s.
    pub time_s: f64,
    /// Energy-equivalent antinode amplitude a_eq = 2·√⟨y_f²⟩ over the span and the last window
    /// (band-passed): for one standing wave its antinode amplitude, for a mixture the single
    /// wave with the same energy — what the energy balance predicts (docs/physics.md §2.4), m.
    pub amplitude_m: f64,
    /// Span-maximum zero-to-peak amplitude in the band (the worst point), m.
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
    /// (docs/physics.md §7), at the frequency measured (f_ref if none).
    #[serde(flatten)]
    pub fatigue: Fatigue,
    /// Span-maximum amplitude without the high-pass, m.
    pub amplitude_max_broadband_m: f64,
    /// Whether `amplitude_m` lies below the first measured point of the wind power curve
    /// the force follows, where the curve is extrapolated with its first segment's slope
    /// (docs/physics.md §3.4): a ranking that rests on it says so. Null without a curve.
    pub amplitude_below_wind_data: Option<bool>,
    /// `amplitude_m`'s band over the wind curve's admissible tails (docs/physics.md §5.1): equal
    /// ends inside the data, wider the further below. Null without a curve.
    pub amplitude_band_m: Option<[f64; 2]>,
    /// `bending_strain_pp` over the same band (strain goes with amplitude).
    pub bending_strain_pp_band: Option<[f64; 2]>,
    /// Whether the endurance-limit verdict is the same at both ends of the strain band.
    pub endurance_verdict_holds_across_band: Option<bool>,
    /// The least and greatest `bending_strain_pp` of the windows the steady test looked back
    /// over (every window it held, on a `wandering` stop): how far the clamp strain moved while
    /// it was judged (docs/physics.md §2.4). Null before a window closed.
    pub bending_strain_pp_range: Option<[f64; 2]>,
    /// The energy balance's amplitude on the same scene (docs/physics.md §5), m: what the
    /// industry's method says beside the time domain. Null where the balance cannot take the scene.
    pub ebm_amplitude_m: Option<f64>,
    /// `amplitude_m` over `ebm_amplitude_m`.
    pub td_over_ebm: Option<f64>,
    /// The two differ by more than [`TD_EBM_TOLERANCE`] (docs/physics.md §5.2).
    pub td_ebm_differ: Option<bool>,
    /// The span maximum is more than [`MIXTURE_RATIO`] times a_eq: a mixture of modes, whose
    /// a_eq falls while its clamp strain rises (docs/physics.md §5.2). Null for a failed run.
    pub mixture: Option<bool>,
    /// The modes that carry the vibration at the end of the run, the largest energy share first
    /// (at most five; docs/physics.md §2.4, "Modes"). Empty for a failed run.
    pub modes: Vec<crate::run::modes::ModeShare>,
    /// The wind's power over the last window over the sum, over the modes projected, of what the
    /// wind model gives each as one standing wave at its own amplitude and frequency (the energy
    /// balance's input, docs/physics.md §5): 1 for one clean wave on the curve; below 1 where the
    /// force feeds a mixture less than the curve would its modes one by one. Null without wind.
    pub wind_input_vs_curve: Option<f64>,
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
    /// Amplitude within 1 % over three consecutive windows and over the span's relaxation time,
    /// and wind input within 2 % of dissipation (docs/physics.md §2.4).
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
    /// The axial model that ran: `dynamic`, `quasi-static` (the string tier) or `axial-grid`
    /// (`model.axial`).
    pub axial_model: &'static str,
    /// Inputs that rest on a stand-in or a guessed coefficient.
    pub stand_ins: Vec<String>,
    /// What the figures should be read with: a run shorter than one window, how the start
    /// amplitude was chosen.
    pub warnings: Vec<String>,
    /// The mode the run was started on (Strouhal and mode starts).
    pub start_mode: Option<usize>,
    /// The start's antinode amplitude, m (Strouhal and mode starts).
    pub start_amplitude_m: Option<f64>,
    /// The start mode's free frequency at that amplitude, measured on the chain, Hz.
    pub start_frequency_hz: Option<f64>,
    /// 3-D runs: the energy-equivalent amplitude of the band-passed lateral (z) motion over the
    /// last window, 2·√⟨z_f²⟩, as `amplitude_m` is of the vertical (docs/physics.md §2.4), m. Null
    /// for a plane run.
    pub amplitude_lateral_m: Option<f64>,
    /// 3-D runs: span maximum of the zero-to-peak lateral envelope over the last window,
    /// broadband (with the low-frequency swing), m. Null for a plane run.
    pub amplitude_lateral_max_broadband_m: Option<f64>,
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

impl Outcome {
    /// The figures a scene fixes before any motion is computed, with every measured figure
    /// unmeasured (NaN, null in JSON) and the status `ok`: what a run starts from and what a
    /// run that could not start reports.
    pub fn unmeasured(scene: &Scene) -> Outcome {
        let f_ref = scene.reference_frequency_hz();
        Outcome {
            status: Status::Ok,
            stop_reason: StopReason::Duration,
            error: None,
            time_s: 0.0,
            amplitude_m: f64::NAN,
            amplitude_max_m: f64::NAN,
            amplitude_max_position_m: f64::NAN,
            amplitude_midspan_m: f64::NAN,
            amplitude_probes_m: vec![],
            amplitude_at_dampers_m: vec![],
            // No motion was computed: every indicator is NaN (null in JSON).
            fatigue: fatigue::indicators(
                &scene.conductor,
                scene.span.tension_n,
                f_ref,
                f64::NAN,
                f64::NAN,
            ),
            amplitude_max_broadband_m: f64::NAN,
            amplitude_below_wind_data: None,
            amplitude_band_m: None,
            bending_strain_pp_band: None,
            endurance_verdict_holds_across_band: None,
            bending_strain_pp_range: None,
            ebm_amplitude_m: None,
            td_over_ebm: None,
            td_ebm_differ: None,
            mixture: None,
            modes: Vec::new(),
            wind_input_vs_curve: None,
            frequency_hz: None,
            frequency_broadband_hz: None,
            frequency_resolution_hz: None,
            band_low_hz: f_ref / 10.0,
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
            axial_model: scene.model.axial.name(),
            stand_ins: vec![],
            warnings: vec![],
            start_mode: None,
            start_amplitude_m: None,
            start_frequency_hz: None,
            amplitude_lateral_m: None,
            amplitude_lateral_max_broadband_m: None,
            sag_m: None,
            blowout_m: None,
            support_tension_n: None,
            horizontal_tension_n: None,
            relaxation_steps: None,
            relaxation_residual: None,
            histories: vec![],
        }
    }

    /// The outcome of a run that could not start (`status = "failed"`).
    pub fn failed(scene: &Scene, error: String) -> Outcome {
        Outcome {
            status: Status::Failed,
            stop_reason: StopReason::Failed,
            error: Some(error),
            ..Outcome::unmeasured(scene)
        }
    }
}
