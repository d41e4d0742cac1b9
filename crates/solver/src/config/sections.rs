//! The span, mesh, time, output and 3-D keys (docs/scenes.md): their raw forms and resolution,
//! in the order the scene needs them (the step needs the mesh, the mesh the reference frequency).

use super::initial::Initial;
use crate::check::{Check, InputError};
use crate::model::conductor::Conductor;
use crate::model::damper::DamperSpec;
use crate::model::wind::Wind;
use serde::{Deserialize, Serialize};

/// Settings of the 3-D path (x along the span, y vertical with gravity along −y, z lateral
/// along the wind). Chosen when `span.gravity = true` or `span.dimensions = 3`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThreeD {
    /// Self-weight on (`span.gravity`). With it `span.tension_*` is the horizontal tension H of
    /// the static equilibrium (the everyday-stress convention).
    pub gravity: bool,
    /// Standard gravity g, m/s².
    pub gravity_mps2: f64,
    /// Drag coefficient C_D of the lateral drag F_z = ½ρU²D·C_D per length (paper eq. 21,
    /// docs/physics.md §3.3); 0 without wind.
    pub drag_coefficient: f64,
    /// Whether the drag is in the static equilibrium the run starts from (`static`) or applied
    /// suddenly at t = 0 to the span at rest under its weight (`step`, the paper's start).
    pub drag_start: DragStart,
    /// How the drag sees the conductor's motion (docs/physics.md §3.3): `quasi-steady` (default)
    /// on the velocity relative to the wind, which damps the lateral motion; `constant`, the
    /// paper's eq. 21 as written, a fixed force.
    pub drag_model: DragModel,
    /// Dynamic relaxation stops when the largest residual force on a particle is below this
    /// fraction of the largest static load on a particle.
    pub relaxation_tolerance: f64,
    /// Dynamic relaxation gives up (a failed run) after this many steps, all solves together.
    pub relaxation_max_steps: u64,
}

/// When the lateral drag starts acting (docs/physics.md §3.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DragStart {
    /// Part of the static equilibrium: the run starts blown out, at rest.
    Static,
    /// A step at t = 0 on the span at rest under gravity only (what the paper's Example 3 does).
    Step,
}

/// How the lateral drag depends on the conductor's motion (docs/physics.md §3.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DragModel {
    /// `½ρD·C_D·|U − ż|(U − ż)` per length: the velocity relative to the wind, which for ż ≪ U is
    /// the constant drag less an aerodynamic damping ρU·D·C_D·ż.
    QuasiSteady,
    /// `½ρU²D·C_D`, whatever the conductor does (the paper's eq. 21).
    Constant,
}

impl ThreeD {
    /// Lateral drag per unit length of conductor, ½ρU²D·C_D (paper eq. 21), N/m.
    pub fn drag_n_per_m(&self, wind: &Wind, diameter_m: f64) -> f64 {
        match (wind.speed_mps(), wind.air_density_kg_m3()) {
            (Some(u), Some(rho)) => 0.5 * rho * u * u * diameter_m * self.drag_coefficient,
            _ => 0.0,
        }
    }
}

/// The span between two pinned clamps at equal height.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Span {
    /// Span length L, m.
    pub length_m: f64,
    /// Conductor tension T, N.
    pub tension_n: f64,
    /// The same tension as % of the rated tensile strength.
    pub tension_pct_rts: f64,
}

/// The particle chain: `elements` equal bars of `element_length_m` (= L / elements).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    pub element_length_m: f64,
    pub elements: usize,
}

/// Time integration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Time {
    /// Simulated time, s.
    pub duration_s: f64,
    /// Time step Δt, s.
    pub step_s: f64,
    /// Explicit stability limit of the axial tier that runs, s: Δx/√(EA/m) (dynamic) or
    /// Δx/√(T/m) (string tier) (docs/physics.md §2).
    pub step_limit_s: f64,
    /// End the run once the amplitude is steady.
    pub stop_when_steady: bool,
    /// A run whose band-passed motion passes this many diameters is declared diverged.
    pub divergence_bound_diameters: f64,
    /// With `stop_when_steady`, a run whose energy-equivalent amplitude falls window after
    /// window below this many diameters ends as `decayed` (default 1e-4).
    pub decay_floor_diameters: f64,
}

/// What is recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Output {
    /// Positions along the span of the recorded histories, m.
    pub probes_m: Vec<f64>,
    /// Sample rate of the recorded histories, Hz.
    pub history_rate_hz: f64,
}

/// `[span]` as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpan {
    length_m: Option<f64>,
    tension_pct_rts: Option<f64>,
    tension_n: Option<f64>,
    gravity: Option<bool>,
    dimensions: Option<i64>,
}

/// `[mesh]` as written.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawMesh {
    element_length_m: Option<f64>,
    elements_per_wavelength: Option<f64>,
}

/// `[time]` as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTime {
    pub(crate) duration_s: Option<f64>,
    pub(crate) step_s: Option<f64>,
    #[serde(default)]
    stop_when_steady: bool,
    divergence_bound_diameters: Option<f64>,
    decay_floor_diameters: Option<f64>,
    /// The most steps a run may take (a check before the run, not part of the resolved scene).
    pub(crate) max_steps: Option<f64>,
}

/// `[output]` as written.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    probes_m: Option<Vec<f64>>,
    history_rate_hz: Option<f64>,
    /// Memory the recorded histories may take, MB (a check before the run; not part of the
    /// resolved scene, so it does not change run ids).
    history_budget_mb: Option<f64>,
}

/// `[relaxation]` as written (3-D only).
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawRelaxation {
    tolerance: Option<f64>,
    max_steps: Option<i64>,
}

/// The 3-D keys of `[wind]` (the lateral drag, docs/physics.md §3.3).
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawDrag {
    drag_coefficient: Option<f64>,
    drag_start: Option<String>,
    drag_model: Option<String>,
}

/// Whether the scene runs the plane path or the 3-D one, and with gravity.
#[derive(Clone, Copy, Debug)]
pub struct Shape {
    gravity: bool,
    dimensions: i64,
}

/// Resolves `[span]`: its length, exactly one tension, gravity and dimensions.
pub fn span(
    ck: &Check,
    raw: Option<RawSpan>,
    cond: &Conductor,
) -> Result<(Span, Shape), InputError> {
    let rs = ck.required("span", raw, "a [span] table with length_m and a tension")?;
    let length_m = ck.positive(
        "span.length_m",
        ck.required("span.length_m", rs.length_m, "m, > 0")?,
    )?;
    // The longest spans built are about 5 km.
    if length_m > 1e5 {
        return Err(ck.err(
            "span.length_m",
            format!("{length_m} is out of range: allowed > 0 and ≤ 1e5 m"),
        ));
    }
    let rts = cond.rated_strength_n;
    let (tension_n, tension_pct_rts) = match (rs.tension_n, rs.tension_pct_rts) {
        (Some(_), Some(_)) => {
            return Err(ck.err(
                "span.tension_n",
                "give exactly one of `span.tension_n` and `span.tension_pct_rts`, not both",
            ))
        }
        (None, None) => {
            return Err(ck.err(
                "span.tension_pct_rts",
                "is required: give `span.tension_pct_rts` (0 < % ≤ 100) or `span.tension_n`",
            ))
        }
        (Some(t), None) => {
            let t = ck.positive("span.tension_n", t)?;
            if t > rts {
                return Err(ck.err(
                    "span.tension_n",
                    format!(
                        "{t} N is above the rated strength {rts} N: allowed 0 < tension_n ≤ {rts}"
                    ),
                ));
            }
            (t, 100.0 * t / rts)
        }
        (None, Some(p)) => {
            let p = ck.positive("span.tension_pct_rts", p)?;
            if p > 100.0 {
                return Err(ck.err(
                    "span.tension_pct_rts",
                    format!("{p} % is above the rated strength: allowed 0 < tension_pct_rts ≤ 100"),
                ));
            }
            (p / 100.0 * rts, p)
        }
    };

    let gravity = rs.gravity.unwrap_or(false);
    let dimensions = match rs.dimensions {
        None => {
            if gravity {
                3
            } else {
                2
            }
        }
        Some(d @ (2 | 3)) => d,
        Some(d) => {
            return Err(ck.err(
                "span.dimensions",
                format!("{d} is not allowed: 2 (the plane problem) or 3"),
            ))
        }
    };
    if gravity && dimensions == 2 {
        return Err(ck.err(
            "span.dimensions",
            "2 is not allowed with `span.gravity = true`: gravity needs the 3-D path (dimensions = 3)",
        ));
    }
    Ok((
        Span {
            length_m,
            tension_n,
            tension_pct_rts,
        },
        Shape {
            gravity,
            dimensions,
        },
    ))
}

/// Takes the drag keys out of `[wind]` (the wind models do not see them).
pub fn take_drag(ck: &Check, wind: &mut toml::Table) -> Result<RawDrag, InputError> {
    let mut t = toml::Table::new();
    for key in ["drag_coefficient", "drag_start", "drag_model"] {
        if let Some(v) = wind.remove(key) {
            t.insert(key.to_string(), v);
        }
    }
    ck.raw("wind", t)
}

/// The 3-D settings when the scene is 3-D; in 2-D the 3-D keys are refused as having no effect.
pub fn three_d(
    ck: &Check,
    shape: Shape,
    drag: RawDrag,
    relaxation: RawRelaxation,
    wind: &Wind,
) -> Result<Option<ThreeD>, InputError> {
    let (drag_coefficient, drag_start) = (drag.drag_coefficient, drag.drag_start);
    let Shape {
        gravity,
        dimensions,
    } = shape;
    let raw_relaxation = relaxation;
    Ok(if dimensions == 3 {
        let drag_coefficient =
            ck.non_negative("wind.drag_coefficient", drag_coefficient.unwrap_or(1.0))?;
        if drag_coefficient > 10.0 {
            return Err(ck.err(
                "wind.drag_coefficient",
                format!("{drag_coefficient} is out of range: allowed 0 ≤ drag_coefficient ≤ 10"),
            ));
        }
        let drag_start = match drag_start.as_deref().unwrap_or("static") {
            "static" => DragStart::Static,
            "step" => DragStart::Step,
            other => {
                return Err(ck.err(
                    "wind.drag_start",
                    format!("unknown value \"{other}\"; known: static, step"),
                ))
            }
        };
        let drag_model = match drag.drag_model.as_deref().unwrap_or("quasi-steady") {
            "quasi-steady" => DragModel::QuasiSteady,
            "constant" => DragModel::Constant,
            other => {
                return Err(ck.err(
                    "wind.drag_model",
                    format!("unknown value \"{other}\"; known: quasi-steady, constant"),
                ))
            }
        };
        let tol = raw_relaxation.tolerance.unwrap_or(1e-6);
        if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
            return Err(ck.err(
                "relaxation.tolerance",
                format!("{tol} is out of range: allowed 0 < tolerance < 1"),
            ));
        }
        let max_steps = raw_relaxation.max_steps.unwrap_or(5_000_000);
        if !(1..=1_000_000_000).contains(&max_steps) {
            return Err(ck.err(
                "relaxation.max_steps",
                format!("{max_steps} is out of range: allowed 1 ≤ max_steps ≤ 1e9"),
            ));
        }
        Some(ThreeD {
            gravity,
            gravity_mps2: 9.80665,
            drag_coefficient: if wind.speed_mps().is_none() {
                0.0
            } else {
                drag_coefficient
            },
            drag_start,
            drag_model,
            relaxation_tolerance: tol,
            relaxation_max_steps: max_steps as u64,
        })
    } else {
        for (key, given) in [
            ("wind.drag_coefficient", drag_coefficient.is_some()),
            ("wind.drag_start", drag_start.is_some()),
            ("wind.drag_model", drag.drag_model.is_some()),
            ("relaxation.tolerance", raw_relaxation.tolerance.is_some()),
            ("relaxation.max_steps", raw_relaxation.max_steps.is_some()),
        ] {
            if given {
                return Err(ck.err(
                    key,
                    "has no effect on a plane (2-D) scene: set `span.dimensions = 3` (or `span.gravity = true`) for the 3-D path",
                ));
            }
        }
        None
    })
}

/// Default of `mesh.elements_per_wavelength`: Δx ≤ λ(f_ref)/20 (docs/physics.md §2).
pub const ELEMENTS_PER_WAVELENGTH: f64 = 20.0;
/// Default of `mesh.elements_per_wavelength` on a plane span with dampers: Δx ≤ λ(f_ref)/80, with
/// every damper on a particle ([`aligned_elements`]); the damped amplitude's refinement study puts
/// a_eq within 2 % of a λ/160 reference in 15 of its 16 cases (the sixteenth a failing damper's
/// mixture, which settles differently on each mesh), the clamp strain in 11 (docs/validation.md,
/// docs/physics.md §2.7). A 3-D span
/// with dampers, which runs the particle chain, keeps λ/20 (with its dampers on particles): λ/80
/// would cost it sixteen times as much.
pub const ELEMENTS_PER_WAVELENGTH_DAMPED: f64 = 80.0;
/// How far a damper may sit from its nearest particle and still count as on it, m: the
/// lever rule's first-order error, about 5 % of a_eq per cm of offset on the refinement
/// study's spans, is then below 0.25 % (docs/physics.md §2.7).
pub const DAMPER_ON_PARTICLE_M: f64 = 5.0e-4;
/// How many more elements than the target mesh's the search for a mesh with every damper on a
/// particle takes at least, as a fraction of the target's ([`aligned_elements`]).
pub const ALIGNMENT_SEARCH_FRACTION: f64 = 0.25;
/// The most elements a mesh may have.
pub const MAX_ELEMENTS: usize = 1_000_000;

/// The largest distance from a damper at `positions_m` to its nearest particle on `elements`
/// equal elements over `length_m`, m (0 without dampers).
pub fn damper_offset_m(length_m: f64, elements: usize, positions_m: &[f64]) -> f64 {
    let dx = length_m / elements as f64;
    positions_m
        .iter()
        .map(|&p| {
            let u = p / dx;
            (u - u.round()).abs() * dx
        })
        .fold(0.0, f64::max)
}

/// The fewest elements from `target` that put every damper within [`DAMPER_ON_PARTICLE_M`] of a
/// particle, else the count whose worst damper is nearest one, searched up to
/// `target`·(1 + [`ALIGNMENT_SEARCH_FRACTION`]) or `target` + ⌈L/x_min⌉ + 1 counts, whichever is
/// more (N·x/L moves by x/L a count, so it passes an integer within L/x counts), at most twice the
/// target and [`MAX_ELEMENTS`] (docs/physics.md §2.7). A point force between two particles
/// is shared by the lever rule and the clamp reads the chord between them, which leaves out the
/// kink the force makes in the conductor: an error of the first order in the offset, where a
/// damper on a particle leaves the chain's own second-order one.
pub fn aligned_elements(length_m: f64, target: usize, positions_m: &[f64]) -> usize {
    if positions_m.is_empty() {
        return target;
    }
    let x_min = positions_m
        .iter()
        .map(|&p| p.min(length_m - p))
        .fold(f64::INFINITY, f64::min);
    let crossing = (length_m / x_min).ceil().min(target as f64) as usize + 1;
    let last = (target
        + ((target as f64 * ALIGNMENT_SEARCH_FRACTION).ceil() as usize)
            .max(crossing)
            .max(1))
    .min(2 * target)
    .min(MAX_ELEMENTS.max(target));
    let mut best = (f64::INFINITY, target);
    for n in target..=last {
        let off = damper_offset_m(length_m, n, positions_m);
        if off <= DAMPER_ON_PARTICLE_M {
            return n;
        }
        if off < best.0 {
            best = (off, n);
        }
    }
    best.1
}
/// The fewest elements per wavelength `mesh.elements_per_wavelength` allows: below it the
/// discrete string's dispersion, (kΔx)²/24, passes 6 % (docs/physics.md §2).
pub const ELEMENTS_PER_WAVELENGTH_MIN: f64 = 4.0;

/// Resolves `[mesh]`: Δx = `element_length_m` as given, else Δx ≤ λ(f_ref)/n with n =
/// `elements_per_wavelength` (default 20, or 80 with dampers on a `plane` span; docs/physics.md
/// §2), at least 4 elements, and with dampers at `damper_positions_m` the count that puts them on
/// particles ([`aligned_elements`]; a given `element_length_m` is taken as it is).
#[allow(clippy::too_many_arguments)]
pub fn mesh(
    ck: &Check,
    raw: RawMesh,
    span: &Span,
    cond: &Conductor,
    f_ref: f64,
    initial: &Initial,
    damper_positions_m: &[f64],
    plane: bool,
) -> Result<Mesh, InputError> {
    let (length_m, tension_n) = (span.length_m, span.tension_n);
    let c = (tension_n / cond.mass_kg_per_m).sqrt();
    let per_wavelength = match raw.elements_per_wavelength {
        Some(_) if raw.element_length_m.is_some() => {
            return Err(ck.err(
                "mesh.elements_per_wavelength",
                "give `element_length_m` or `elements_per_wavelength`, not both",
            ))
        }
        Some(n) if !(n.is_finite() && n >= ELEMENTS_PER_WAVELENGTH_MIN) => {
            return Err(ck.err(
                "mesh.elements_per_wavelength",
                format!(
                    "{n} is not allowed: elements_per_wavelength ≥ {ELEMENTS_PER_WAVELENGTH_MIN}"
                ),
            ))
        }
        Some(n) => n,
        None if damper_positions_m.is_empty() || !plane => ELEMENTS_PER_WAVELENGTH,
        None => ELEMENTS_PER_WAVELENGTH_DAMPED,
    };
    let dx_wanted = match raw.element_length_m {
        Some(v) => ck.positive("mesh.element_length_m", v)?,
        None => c / f_ref / per_wavelength,
    };
    let ratio = length_m / dx_wanted;
    if ratio.is_nan() || ratio > MAX_ELEMENTS as f64 {
        return Err(ck.err("mesh.element_length_m", format!("{dx_wanted:e} m gives more than 1e6 elements on {length_m} m: allowed element_length_m ≥ {:e}", length_m / 1.0e6)));
    }
    let elements = if raw.element_length_m.is_some() {
        ratio.round() as usize
    } else {
        aligned_elements(length_m, (ratio.ceil() as usize).max(4), damper_positions_m)
    };
    if elements < 4 {
        return Err(ck.err("mesh.element_length_m", format!("{dx_wanted} m gives {elements} elements on {length_m} m: at least 4 are needed (allowed 0 < element_length_m ≤ {})", length_m / 4.0)));
    }
    let dx = length_m / elements as f64;
    if let Initial::Mode { mode, .. } = *initial {
        if mode >= elements {
            return Err(ck.err(
                "initial.mode",
                format!(
                    "mode {mode} does not exist on {elements} elements: allowed 1 ≤ mode ≤ {}",
                    elements - 1
                ),
            ));
        }
    }
    Ok(Mesh {
        element_length_m: dx,
        elements,
    })
}

/// Default of `time.max_steps`: the most steps a run may take.
pub const MAX_STEPS: f64 = 1.0e11;

/// Refuses a run of more than `time.max_steps` steps before it starts, with the figures and the
/// keys that change them.
pub fn check_step_budget(
    ck: &Check,
    rt: &RawTime,
    duration_s: f64,
    step_s: f64,
) -> Result<(), InputError> {
    let budget = ck.positive("time.max_steps", rt.max_steps.unwrap_or(MAX_STEPS))?;
    let steps = duration_s / step_s;
    if steps > budget {
        // The key at fault is the one given that sets the count; the message names the budget's.
        let key = if rt.step_s.is_some() {
            "time.step_s"
        } else {
            "time.duration_s"
        };
        return Err(ck.err(
            key,
            format!("`time.duration_s` = {duration_s} s at a step of {step_s:e} s is {steps:.3e} steps, above the budget of {budget:e} (`time.max_steps`): shorten the run, lengthen `time.step_s` (or the elements), or raise `time.max_steps`"),
        ));
    }
    Ok(())
}

/// Resolves `[time]`: the step (default and limit from the axial tier, `tier`: 0.8 of the
/// explicit limit for the dynamic one; a given step above the limit is refused with both
/// numbers), the wake oscillator's own step limit and the run's size.
#[allow(clippy::too_many_arguments)]
pub fn time(
    ck: &Check,
    rt: &RawTime,
    duration_s: f64,
    mesh: &Mesh,
    cond: &Conductor,
    wind: &Wind,
    initial: &Initial,
    tier: &super::axial::TierStep,
) -> Result<Time, InputError> {
    let dx = mesh.element_length_m;
    let step_limit_s = tier.limit_s;
    let step_s = match rt.step_s {
        Some(v) => {
            let v = ck.positive("time.step_s", v)?;
            if v > step_limit_s {
                return Err(ck.err("time.step_s", format!("{v:e} s is above the stability limit {} = {step_limit_s:e} s (Δx = {dx} m): allowed 0 < step_s ≤ {step_limit_s:e}", tier.formula)));
            }
            v
        }
        None => tier.default_s,
    };
    if let Err(m) = wind.model().check_step(cond.diameter_m, step_s) {
        // The step given is too long, or the wind makes the default one so.
        let key = if rt.step_s.is_some() {
            "time.step_s"
        } else {
            "wind.speed_mps"
        };
        return Err(ck.err(key, m));
    }
    check_step_budget(ck, rt, duration_s, step_s)?;
    let divergence_bound_diameters = ck.positive(
        "time.divergence_bound_diameters",
        rt.divergence_bound_diameters.unwrap_or(10.0),
    )?;
    let decay_floor_diameters = ck.positive(
        "time.decay_floor_diameters",
        rt.decay_floor_diameters.unwrap_or(1.0e-4),
    )?;
    if let Initial::Impulse { duration_s: d, .. } = *initial {
        if d > duration_s {
            return Err(ck.err(
                "initial.duration_s",
                format!("{d} s is longer than the run ({duration_s} s)"),
            ));
        }
    }
    Ok(Time {
        duration_s,
        step_s,
        step_limit_s,
        stop_when_steady: rt.stop_when_steady,
        divergence_bound_diameters,
        decay_floor_diameters,
    })
}

/// Default memory budget of a run's recorded histories, MB.
pub const HISTORY_BUDGET_MB: f64 = 2000.0;

/// Resolves `[output]`: probes on the span (default mid-span), the history rate, and the memory
/// the histories need against `output.history_budget_mb` (`three_d`: a lateral history too).
/// With the default step (`step_given` false) a rate above 1/Δt records every step: the step was
/// not the user's choice (a cheaper tier or a coarser mesh may take longer steps than the rate
/// was written for), so the rate follows it; with a given step such a rate is refused.
pub fn output(
    ck: &Check,
    raw: RawOutput,
    span: &Span,
    time: &Time,
    step_given: bool,
    three_d: bool,
) -> Result<Output, InputError> {
    let (length_m, step_s, duration_s) = (span.length_m, time.step_s, time.duration_s);
    let probes_m = raw.probes_m.unwrap_or_else(|| vec![length_m / 2.0]);
    for (i, &p) in probes_m.iter().enumerate() {
        if !(p.is_finite() && (0.0..=length_m).contains(&p)) {
            return Err(ck.err(
                &format!("output.probes_m[{i}]"),
                format!("{p} m is off the span: allowed 0 ≤ probe ≤ {length_m}"),
            ));
        }
    }
    let nyquist_rate = 1.0 / step_s;
    let history_rate_hz = match raw.history_rate_hz {
        Some(r) if !step_given && r.is_finite() && r > nyquist_rate => nyquist_rate,
        Some(r) => r,
        None => 500.0f64.min(nyquist_rate),
    };
    if !(history_rate_hz.is_finite() && history_rate_hz > 0.0 && history_rate_hz <= nyquist_rate) {
        return Err(ck.err("output.history_rate_hz", format!("{history_rate_hz} Hz is not allowed: 0 < history_rate_hz ≤ 1/step_s = {nyquist_rate:.1}")));
    }

    let samples = duration_s * history_rate_hz.min(1.0 / step_s);
    if samples > 5.0e7 {
        return Err(ck.err("output.history_rate_hz", format!("{history_rate_hz} Hz over {duration_s} s is {samples:.2e} samples per probe: allowed at most 5e7 (lower the rate)")));
    }
    // The histories are held in memory until the run ends: t and y (and z in 3-D) per sample and
    // probe, 8 bytes each. Refused before the run rather than aborting out of memory in it.
    let budget_mb = ck.positive(
        "output.history_budget_mb",
        raw.history_budget_mb.unwrap_or(HISTORY_BUDGET_MB),
    )?;
    let need_mb =
        probes_m.len() as f64 * (samples + 2.0) * 8.0 * if three_d { 3.0 } else { 2.0 } / 1.0e6;
    if need_mb > budget_mb {
        return Err(ck.err(
            "output.history_budget_mb",
            format!("{} probes × {samples:.3e} samples ({history_rate_hz} Hz over {duration_s} s) need {need_mb:.0} MB of histories, above the budget of {budget_mb} MB: use fewer `output.probes_m`, a lower `output.history_rate_hz` or a shorter run, or raise `output.history_budget_mb`", probes_m.len()),
        ));
    }
    Ok(Output {
        probes_m,
        history_rate_hz,
    })
}

/// The smallest stable step of the dampers' own modes (docs/physics.md §6), if there are any.
pub fn damper_step_limit_s(dampers: &[DamperSpec], f_ref: f64) -> Option<f64> {
    dampers
        .iter()
        .map(|d| one_damper_step_limit_s(d, f_ref))
        .reduce(f64::min)
}

/// The stable step of one damper's own modes, with its hysteretic loss as a viscous β at f_ref.
fn one_damper_step_limit_s(d: &DamperSpec, f_ref: f64) -> f64 {
    let beta = d
        .params
        .sides
        .iter()
        .map(|s| s.loss_factor)
        .fold(0.0, f64::max)
        / (2.0 * std::f64::consts::PI * f_ref);
    d.params.stable_step_limit_s(beta)
}

/// Refuses a step that a damper's own modes cannot follow (docs/physics.md §6).
pub fn check_damper_steps(
    ck: &Check,
    dampers: &[DamperSpec],
    step_s: f64,
    f_ref: f64,
) -> Result<(), InputError> {
    for (i, d) in dampers.iter().enumerate() {
        let limit = one_damper_step_limit_s(d, f_ref);
        if step_s >= limit {
            return Err(ck.err(
                "time.step_s",
                format!("{step_s:e} s is above the stability limit {limit:e} s of damper {i} ({} at {} m; highest clamp-held frequency {:.1} Hz)", d.kind, d.position_m, d.params.max_resonance_hz()),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The offset written out: 1.05 m on 0.1 m elements is half an element from a particle; on
    /// 0.075 m elements it is particle 14.
    #[test]
    fn the_offset_is_the_distance_to_the_nearest_particle() {
        assert!((damper_offset_m(300.0, 3000, &[1.05]) - 0.05).abs() < 1e-12);
        assert!(damper_offset_m(300.0, 4000, &[1.05]) < 1e-12);
        assert!((damper_offset_m(300.0, 3000, &[1.0, 1.02]) - 0.02).abs() < 1e-12);
        assert_eq!(damper_offset_m(300.0, 3000, &[]), 0.0);
    }

    /// The search takes the fewest elements from the target that put every damper on a particle,
    /// checked against a count by hand; without dampers, and for a damper already on a particle,
    /// it keeps the target; where no count in its range does, the one with the smallest offset.
    #[test]
    fn the_search_takes_the_fewest_elements_that_put_every_damper_on_a_particle() {
        assert_eq!(aligned_elements(300.0, 1539, &[]), 1539);
        assert_eq!(aligned_elements(300.0, 1500, &[1.0, 299.0]), 1500);
        // 1 m on 300 m: N·(1/300) must be an integer within 0.5 mm, so N = 1800 (0.1667 m).
        let n = aligned_elements(300.0, 1539, &[1.0, 299.0]);
        assert_eq!(n, 1800);
        for m in 1539..n {
            assert!(damper_offset_m(300.0, m, &[1.0, 299.0]) > DAMPER_ON_PARTICLE_M);
        }
        // 1.3 m mirrored on 400 m: each count is checked by hand.
        let p = [1.3, 398.7];
        let n = aligned_elements(400.0, 2000, &p);
        let by_hand = (2000..=2500).find(|&m| {
            p.iter().all(|&x| {
                let u = x * m as f64 / 400.0;
                (u - u.round()).abs() * 400.0 / m as f64 <= 5.0e-4
            })
        });
        assert_eq!(Some(n), by_hand);
        // 1.3 m and 2.1 m at one end: no count up to 2500 puts both on particles (two conditions
        // at once are rarely met), so the least worst offset wins, and it is not on a particle.
        let p = [1.3, 2.1];
        let n = aligned_elements(400.0, 2000, &p);
        let off = |m| damper_offset_m(400.0, m, &p);
        assert!((2000..=2500).all(|m| off(n) <= off(m)), "{n}");
        assert!(off(n) > DAMPER_ON_PARTICLE_M);
        // No count in 8..=10 puts 1.37 m of 10 m on a particle: the least offset wins.
        let n = aligned_elements(10.0, 8, &[1.37]);
        let off = |m| damper_offset_m(10.0, m, &[1.37]);
        assert!((8..=10).all(|m| off(n) <= off(m)), "{n}");
        assert!(off(n) > DAMPER_ON_PARTICLE_M);
    }
}
