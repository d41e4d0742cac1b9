//! Stockbridge damper: parameters, catalogue, frequency response and time-domain coupling
//! (physics.md §6; the paper's §IV, eqs. 7–10).
//!
//! Each side is a rigid hammer (mass `m`, centroidal inertia `J`) on a massless messenger cantilever
//! (length `L`, bending stiffness `EI`). Its DOFs `x = (y, φ)` are the messenger-tip deflection and
//! rotation relative to the clamp; the hammer centroid sits at `y − Gφ`, i.e. at `dᵀx` with
//! `d = (1, −G)`. With the clamp displacement `u`, Lagrange's equations give the symmetric form
//! (eq. 7 with the paper's second row replaced by row 2 + G·row 1, which is what makes it symmetric):
//!
//! ```text
//! M ẍ + C ẋ + K x = −b ü,   b = m d = (m, −mG)ᵀ
//! M = [[m, −mG], [−mG, J + mG²]],   K = (EI/L³) [[12, −6L], [−6L, 4L²]]
//! ```
//!
//! # Sign conventions
//! * `u`, `y` and every force are positive in the same transverse direction.
//! * [`DamperParams::impedance`] is `Z = F_c / u̇`, with `F_c` the force **from the conductor on the
//!   damper**; the damper absorbs the mean power `½ Re Z |u̇|²`, so passivity is `Re Z ≥ 0`.
//! * Every force the time stepper returns ([`DamperStepper::force_affine`],
//!   [`DamperStepper::advance`]) is the force **on the conductor**, `F = −F_c`, ready to be added to
//!   the clamp particle's force sum: `F = Σ_sides S − m_clamp ü`, `S = −m(ü + ÿ − Gφ̈)`
//!   (physics.md §6, correction 1). In harmonic motion `F = −Z u̇`.
//!
//! # A correction to the harmonic right-hand side
//! physics.md §6 writes `(Y, Φ)ᵀ = (−ω²M + K(1 + iη))⁻¹ [mω²U, 0]ᵀ`. The right-hand side `[mω²U, 0]` is
//! the paper's (eq. 10), which belongs to the paper's *asymmetric* matrices (`M₂₁ = 0`, `M₂₂ = J`); with
//! the symmetric `M` and `K` above, the same physics needs `ω²U (m, −mG)ᵀ` (the row operation also acts
//! on the load). The two agree only for `G = 0`. This module uses the symmetric pair with
//! `ω²U (m, −mG)ᵀ`; the tests check it against the paper's asymmetric eq. 10 written out directly.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Most sides a damper may have (a Stockbridge damper has two; one models a half damper), physics.md §6.
pub const MAX_SIDES: usize = 2;

/// One side of a Stockbridge damper: rigid hammer on a massless messenger cantilever (physics.md §6,
/// paper Fig. 1 and eq. 7).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperSide {
    /// Hammer mass m, kg.
    pub mass_kg: f64,
    /// Hammer inertia J about its own centroid, kg·m².
    pub inertia_kg_m2: f64,
    /// Offset G of the hammer centroid inboard of the messenger tip, m. Any finite value: a negative
    /// G (centroid outboard of the tip) keeps `M` positive definite, since `det M = mJ`.
    pub offset_m: f64,
    /// Messenger cantilever length L from the clamp to the hammer's inner attachment, m.
    pub messenger_length_m: f64,
    /// Messenger bending stiffness EI, N·m².
    pub messenger_ei_n_m2: f64,
    /// Hysteretic loss factor η = 2D of the messenger (paper eq. 8: `C = (2D/ω) K`), in [0, 1).
    pub loss_factor: f64,
}

/// A Stockbridge damper: a rigid clamp with one or two sides (physics.md §6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperParams {
    /// Catalogue or user name, for reports.
    pub name: String,
    /// True where the numbers are stand-ins for data we do not have; outputs must say so (physics.md §6).
    pub surrogate: bool,
    /// Clamp mass, kg: moves rigidly with the conductor.
    pub clamp_mass_kg: f64,
    /// The sides, 1 or 2 ([`MAX_SIDES`]).
    pub sides: Vec<DamperSide>,
}

/// Names accepted by [`catalogue`].
pub const CATALOGUE_NAMES: &[&str] = &["FR-3", "FR-4"];

/// Looks up a catalogue damper. No public hammer data exists for FR-3 or FR-4, so both are
/// surrogates from physics.md §6: FR-3 ← the light ("Z5") set, FR-4 ← the heavy ("sdm") set; the
/// table gives one loss factor per damper, applied to both sides.
pub fn catalogue(name: &str) -> Option<DamperParams> {
    let side = |m, j, g, l, ei, eta| DamperSide {
        mass_kg: m,
        inertia_kg_m2: j,
        offset_m: g,
        messenger_length_m: l,
        messenger_ei_n_m2: ei,
        loss_factor: eta,
    };
    let (clamp_mass_kg, sides) = match name {
        "FR-3" => (
            0.3532,
            vec![
                side(0.8633, 1.815e-3, 0.020, 0.157, 4.903, 0.133),
                side(0.7652, 9.614e-4, 0.010, 0.113, 4.903, 0.133),
            ],
        ),
        "FR-4" => (
            0.835,
            vec![
                side(2.65, 8.41e-3, 0.0163, 0.150, 7.7945, 0.077),
                side(3.115, 1.65e-2, 0.0222, 0.197, 7.7945, 0.077),
            ],
        ),
        _ => return None,
    };
    Some(DamperParams {
        name: name.to_string(),
        surrogate: true,
        clamp_mass_kg,
        sides,
    })
}

/// A complex number, just enough for the damper's frequency response (physics.md §6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// The imaginary unit i.
    pub const I: Complex = Complex { re: 0.0, im: 1.0 };

    /// `re + i·im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
    /// Complex conjugate.
    pub fn conj(self) -> Self {
        Complex::new(self.re, -self.im)
    }
    /// Modulus |z|.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    /// Argument in (−π, π].
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }
    /// `e^{iθ}`.
    pub fn cis(theta: f64) -> Self {
        Complex::new(theta.cos(), theta.sin())
    }
    /// Scales both parts by a real factor.
    pub fn scale(self, k: f64) -> Self {
        Complex::new(self.re * k, self.im * k)
    }
}

impl Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}
impl Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}
impl Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl Mul<f64> for Complex {
    type Output = Complex;
    fn mul(self, k: f64) -> Complex {
        self.scale(k)
    }
}
impl Div for Complex {
    type Output = Complex;
    fn div(self, o: Complex) -> Complex {
        // Smith's algorithm: avoids overflow in |o|² for large or tiny denominators.
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let den = o.re + o.im * r;
            Complex::new((self.re + self.im * r) / den, (self.im - self.re * r) / den)
        } else {
            let r = o.re / o.im;
            let den = o.re * r + o.im;
            Complex::new((self.re * r + self.im) / den, (self.im * r - self.re) / den)
        }
    }
}
impl Neg for Complex {
    type Output = Complex;
    fn neg(self) -> Complex {
        Complex::new(-self.re, -self.im)
    }
}

type Mat2 = [[f64; 2]; 2];

#[inline(always)]
fn mat_vec(a: &Mat2, x: &[f64; 2]) -> [f64; 2] {
    [
        a[0][0] * x[0] + a[0][1] * x[1],
        a[1][0] * x[0] + a[1][1] * x[1],
    ]
}

fn mat_inv(a: &Mat2) -> Mat2 {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    [
        [a[1][1] / det, -a[0][1] / det],
        [-a[1][0] / det, a[0][0] / det],
    ]
}

fn mat_mul(a: &Mat2, b: &Mat2) -> Mat2 {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

#[inline(always)]
fn dot(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn check_finite(
    field: &'static str,
    v: f64,
    positive: bool,
    unit: &str,
) -> Result<(), (&'static str, String)> {
    let ok = v.is_finite() && (!positive || v > 0.0);
    if ok {
        Ok(())
    } else if positive {
        Err((
            field,
            format!("must be a finite number > 0 {unit}, got {v}"),
        ))
    } else {
        Err((field, format!("must be a finite number {unit}, got {v}")))
    }
}

impl DamperSide {
    /// Mass matrix `M = [[m, −mG], [−mG, J + mG²]]` of the side's (y, φ) DOFs (physics.md §6, the
    /// symmetric form of the paper's eq. 7).
    pub fn mass_matrix(&self) -> [[f64; 2]; 2] {
        let (m, g) = (self.mass_kg, self.offset_m);
        [[m, -m * g], [-m * g, self.inertia_kg_m2 + m * g * g]]
    }

    /// Cantilever stiffness `K = EI/L³ [[12, −6L], [−6L, 4L²]]` at the messenger tip (physics.md §6).
    pub fn stiffness_matrix(&self) -> [[f64; 2]; 2] {
        let l = self.messenger_length_m;
        let k = self.messenger_ei_n_m2 / (l * l * l);
        [[12.0 * k, -6.0 * l * k], [-6.0 * l * k, 4.0 * l * l * k]]
    }

    /// Load vector `b = (m, −mG)ᵀ`: the side's equations are `M ẍ + C ẋ + K x = −b ü` (physics.md §6).
    pub fn base_load_vector(&self) -> [f64; 2] {
        [self.mass_kg, -self.mass_kg * self.offset_m]
    }

    /// Clamp-held eigenfrequencies (Hz), ascending: the roots of `det(K − ω²M) = 0` (physics.md §8).
    pub fn eigenfrequencies_hz(&self) -> [f64; 2] {
        let m = self.mass_matrix();
        let k = self.stiffness_matrix();
        // det(K − λM) = a λ² − b λ + c with a = det M, c = det K (both > 0 for a valid side).
        let a = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let b = k[0][0] * m[1][1] + k[1][1] * m[0][0] - 2.0 * k[0][1] * m[0][1];
        let c = k[0][0] * k[1][1] - k[0][1] * k[1][0];
        // Non-negative in exact arithmetic for a positive-definite pair; clamp the rounding.
        let s = (b * b - 4.0 * a * c).max(0.0).sqrt();
        // The cancellation-free pair of quadratic roots.
        let hi = (b + s) / (2.0 * a);
        let lo = 2.0 * c / (b + s);
        [lo.sqrt() / (2.0 * PI), hi.sqrt() / (2.0 * PI)]
    }

    /// Checks the side's fields: m, J, L, EI finite and > 0; G finite (any sign, 0 allowed); η in
    /// [0, 1) (a hysteretic loss factor of 1 or more is not a messenger cable). Returns the field name
    /// and a message with the allowed range (physics.md §6).
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        check_finite("mass_kg", self.mass_kg, true, "kg")?;
        check_finite("inertia_kg_m2", self.inertia_kg_m2, true, "kg·m²")?;
        check_finite("offset_m", self.offset_m, false, "m (any sign, 0 allowed)")?;
        check_finite("messenger_length_m", self.messenger_length_m, true, "m")?;
        check_finite("messenger_ei_n_m2", self.messenger_ei_n_m2, true, "N·m²")?;
        let eta = self.loss_factor;
        if !(eta.is_finite() && (0.0..1.0).contains(&eta)) {
            return Err((
                "loss_factor",
                format!("must be in [0, 1) (hysteretic loss factor η = 2D), got {eta}"),
            ));
        }
        Ok(())
    }

    /// Steady relative response `(Y, Φ)` per unit clamp displacement U at `freq_hz` ≥ 0, with
    /// hysteretic damping: `(K(1 + iη) − ω²M) X = ω² b` (eqs. 9–10 in the symmetric form).
    pub fn response_per_clamp_displacement(&self, freq_hz: f64) -> [Complex; 2] {
        let w2 = (2.0 * PI * freq_hz).powi(2);
        let m = self.mass_matrix();
        let k = self.stiffness_matrix();
        let b = self.base_load_vector();
        let a =
            |i: usize, j: usize| Complex::new(k[i][j] - w2 * m[i][j], k[i][j] * self.loss_factor);
        let (a00, a01, a10, a11) = (a(0, 0), a(0, 1), a(1, 0), a(1, 1));
        let (r0, r1) = (Complex::new(w2 * b[0], 0.0), Complex::new(w2 * b[1], 0.0));
        let det = a00 * a11 - a01 * a10;
        [(r0 * a11 - a01 * r1) / det, (a00 * r1 - a10 * r0) / det]
    }
}

impl DamperParams {
    /// Impedance `Z(ω) = F_c / u̇` (N·s/m), `F_c` the force from the conductor on the damper, at
    /// `freq_hz` ≥ 0 (physics.md §6): `Z = iω [m_clamp + Σ m (1 + (Y − GΦ)/U)]`, with `(Y, Φ)` from
    /// [`DamperSide::response_per_clamp_displacement`]. Non-finite at an undamped (η = 0) resonance.
    pub fn impedance(&self, freq_hz: f64) -> Complex {
        let w = 2.0 * PI * freq_hz;
        let mut mass = Complex::new(self.clamp_mass_kg, 0.0);
        for side in &self.sides {
            let [y, phi] = side.response_per_clamp_displacement(freq_hz);
            let centroid = Complex::new(1.0, 0.0) + y - phi.scale(side.offset_m);
            mass = mass + centroid.scale(side.mass_kg);
        }
        Complex::new(0.0, w) * mass
    }

    /// Mean dissipated power per squared clamp velocity amplitude, `½ Re Z` (W per (m/s)²), physics.md
    /// §6; times `ω² U²` it is the power of the energy balance method (physics.md §5).
    pub fn power_per_velocity_sq(&self, freq_hz: f64) -> f64 {
        0.5 * self.impedance(freq_hz).re
    }

    /// The paper's impedance coupling (physics.md §6, "keep as an option"): the spring k (N/m) and
    /// dashpot c (N·s/m) that reproduce `Z` at `freq_hz` > 0 in harmonic motion. The force on the
    /// conductor is `F = −(k u + c u̇)`, from `F = −Z u̇` with `u̇ = iωu`: `c = Re Z`, `k = −ω Im Z`
    /// (so `Z = c − i k/ω`); a mass-like damper has k < 0 (`k = −ω² m` for a rigid mass m).
    pub fn equivalent_spring_dashpot(&self, freq_hz: f64) -> (f64, f64) {
        let z = self.impedance(freq_hz);
        let w = 2.0 * PI * freq_hz;
        (-w * z.im, z.re)
    }

    /// Total mass, clamp plus hammers, kg: the rigid-body (ω → 0) limit of `Z/(iω)`.
    pub fn total_mass_kg(&self) -> f64 {
        self.clamp_mass_kg + self.sides.iter().map(|s| s.mass_kg).sum::<f64>()
    }

    /// All sides' clamp-held eigenfrequencies (Hz), ascending (physics.md §8).
    pub fn resonances_hz(&self) -> Vec<f64> {
        let mut f: Vec<f64> = self
            .sides
            .iter()
            .flat_map(|s| s.eigenfrequencies_hz())
            .collect();
        f.sort_by(f64::total_cmp);
        f
    }

    /// Highest clamp-held eigenfrequency (Hz): it bounds the damper's explicit time step.
    pub fn max_resonance_hz(&self) -> f64 {
        self.sides
            .iter()
            .map(|s| s.eigenfrequencies_hz()[1])
            .fold(0.0, f64::max)
    }

    /// Time-step limit (s) of the explicit central difference on the sides' DOFs with
    /// stiffness-proportional damping β: `(2/ω_max)(√(1+ξ²) − ξ)`, `ξ = βω_max/2`. That is the limit
    /// of the lagged-velocity variant; [`DamperStepper`] centres the damping velocity, which is stable
    /// up to `2/ω_max` whatever β, so this value is conservative for it.
    pub fn stable_step_limit_s(&self, beta_s: f64) -> f64 {
        let w = 2.0 * PI * self.max_resonance_hz();
        let xi = 0.5 * beta_s * w;
        (2.0 / w) * ((1.0 + xi * xi).sqrt() - xi)
    }

    /// Checks the damper: 1 or 2 sides, clamp mass finite and ≥ 0, each side per
    /// [`DamperSide::validate`]. Errors give a key (`"sides"`, `"clamp_mass_kg"`,
    /// `"sides[1].mass_kg"`, sides indexed from 0) and a message naming the allowed range.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let n = self.sides.len();
        if n == 0 || n > MAX_SIDES {
            return Err((
                "sides".to_string(),
                format!("must have 1 or {MAX_SIDES} sides, got {n}"),
            ));
        }
        let mc = self.clamp_mass_kg;
        if !(mc.is_finite() && mc >= 0.0) {
            return Err((
                "clamp_mass_kg".to_string(),
                format!("must be a finite number ≥ 0 kg, got {mc}"),
            ));
        }
        for (i, side) in self.sides.iter().enumerate() {
            side.validate()
                .map_err(|(field, msg)| (format!("sides[{i}].{field}"), msg))?;
        }
        Ok(())
    }
}

/// Time-domain state of a damper's sides: `x_n`, `x_{n−1}` and the last centred velocity per side
/// (physics.md §6, default coupling). Fixed-size, so stepping never allocates.
#[derive(Clone, Debug, PartialEq)]
pub struct DamperState {
    n_sides: usize,
    x: [[f64; 2]; MAX_SIDES],
    x_prev: [[f64; 2]; MAX_SIDES],
    v: [[f64; 2]; MAX_SIDES],
    /// Predictor x_{n+1}(ü = 0) and force offset f0 for the coming step, prepared at the end of
    /// the previous one (see [`DamperStepper::advance_coupled_with`]).
    next_q: [[f64; 2]; MAX_SIDES],
    next_f0: f64,
}

impl DamperState {
    /// The damper at rest relative to its clamp. Panics if `params` has more than [`MAX_SIDES`] sides.
    pub fn new(params: &DamperParams) -> Self {
        assert!(
            params.sides.len() <= MAX_SIDES,
            "a damper has at most {MAX_SIDES} sides"
        );
        DamperState {
            n_sides: params.sides.len(),
            x: [[0.0; 2]; MAX_SIDES],
            x_prev: [[0.0; 2]; MAX_SIDES],
            v: [[0.0; 2]; MAX_SIDES],
            next_q: [[0.0; 2]; MAX_SIDES],
            next_f0: 0.0,
        }
    }
    /// Number of sides.
    pub fn n_sides(&self) -> usize {
        self.n_sides
    }
    /// `(y, φ)` of `side` at the current step n (m, rad), relative to the clamp.
    pub fn displacement(&self, side: usize) -> [f64; 2] {
        self.x[side]
    }
    /// `(y, φ)` of `side` at step n − 1.
    pub fn previous_displacement(&self, side: usize) -> [f64; 2] {
        self.x_prev[side]
    }
    /// Centred velocity `(x_{n+1} − x_{n−1})/(2Δt)` of `side` at the step the last
    /// [`DamperStepper::advance`] completed; zero before the first.
    pub fn velocity(&self, side: usize) -> [f64; 2] {
        self.v[side]
    }
    /// Sets `side`'s `x_n` and `x_{n−1}` (for restarts, or to start on a steady solution).
    pub fn set_side(&mut self, side: usize, x_n: [f64; 2], x_prev: [f64; 2]) {
        self.x[side] = x_n;
        self.x_prev[side] = x_prev;
    }
}

/// Per-side constants of the stepper.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SideStep {
    /// `A⁻¹ b`: `x_{n+1}` falls by this per unit ü_n.
    p: [f64; 2],
    /// First rows of K and C: the messenger shear is `S = K₁·x + C₁·ẋ`.
    k_row: [f64; 2],
    c_row: [f64; 2],
    /// Full C, for the dissipated power.
    c: Mat2,
    /// ∂S/∂ü_n = −C₁·p/(2Δt).
    ds_du: f64,
    /// A⁻¹·R_cur and A⁻¹·R_prev: the predictor in two products.
    q_cur: Mat2,
    q_prev: Mat2,
}

/// Per-run constants for stepping a damper with a fixed Δt and stiffness-proportional damping
/// `C = βK` (physics.md §6, default coupling).
///
/// Scheme: central difference with the damping velocity centred, `ẋ_n = (x_{n+1} − x_{n−1})/(2Δt)`,
/// solved implicitly through the precomputed 2×2 `(M/Δt² + C/(2Δt))⁻¹`. It is second order (the
/// lagged `(x_n − x_{n−1})/Δt` is only first order in the damping) and, because `C ∝ K` keeps the
/// modes uncoupled, stable for `Δt < 2/ω_max` whatever β.
///
/// The shear is evaluated as `S_n = K₁·x_n + C₁·ẋ_n` (row 1 of the equation of motion), identical
/// in the discrete equations to `−m(ü_n + ÿ_n − Gφ̈_n)` but free of the `x_{n+1} − 2x_n + x_{n−1}`
/// cancellation.
#[derive(Clone, Debug, PartialEq)]
pub struct DamperStepper {
    n_sides: usize,
    /// f1 of `force_affine`, a constant.
    f1_kg: f64,
    clamp_mass_kg: f64,
    dt_s: f64,
    /// 1/(2Δt), for the centred velocities (a division kept out of the step).
    half_inv_dt: f64,
    sides: [SideStep; MAX_SIDES],
}

impl DamperStepper {
    /// Stepper with one β (s) on every side: `C = βK`, β = η/ω_ref chosen by the caller.
    /// Panics if Δt ≤ 0, β < 0 (or either non-finite) or `params` has more than [`MAX_SIDES`] sides.
    pub fn new(params: &DamperParams, dt_s: f64, beta_s: f64) -> Self {
        let betas = [beta_s; MAX_SIDES];
        Self::with_betas(params, dt_s, &betas[..params.sides.len().min(MAX_SIDES)])
    }

    /// Stepper with each side's β = η_side/ω_ref, ω_ref = 2π·`f_ref_hz`, so each side's viscous
    /// damping equals its hysteretic loss factor at `f_ref_hz` (physics.md §6). Panics as [`Self::new`]
    /// and if `f_ref_hz` ≤ 0.
    pub fn with_reference_frequency(params: &DamperParams, dt_s: f64, f_ref_hz: f64) -> Self {
        assert!(
            f_ref_hz > 0.0,
            "reference frequency must be > 0, got {f_ref_hz}"
        );
        let w_ref = 2.0 * PI * f_ref_hz;
        let mut betas = [0.0; MAX_SIDES];
        for (b, s) in betas.iter_mut().zip(&params.sides) {
            *b = s.loss_factor / w_ref;
        }
        Self::with_betas(params, dt_s, &betas[..params.sides.len().min(MAX_SIDES)])
    }

    fn with_betas(params: &DamperParams, dt_s: f64, betas: &[f64]) -> Self {
        assert!(
            params.sides.len() <= MAX_SIDES,
            "a damper has at most {MAX_SIDES} sides"
        );
        assert!(
            dt_s.is_finite() && dt_s > 0.0,
            "time step must be > 0, got {dt_s}"
        );
        let mut sides = [SideStep::default(); MAX_SIDES];
        for ((st, side), &beta) in sides.iter_mut().zip(&params.sides).zip(betas) {
            assert!(beta.is_finite() && beta >= 0.0, "β must be ≥ 0, got {beta}");
            let m = side.mass_matrix();
            let k = side.stiffness_matrix();
            let c = k.map(|row| row.map(|v| beta * v));
            let (h, h2) = (1.0 / (2.0 * dt_s), 1.0 / (dt_s * dt_s));
            let mut a = [[0.0; 2]; 2];
            let (mut r_cur, mut r_prev) = ([[0.0; 2]; 2], [[0.0; 2]; 2]);
            for i in 0..2 {
                for j in 0..2 {
                    a[i][j] = m[i][j] * h2 + c[i][j] * h;
                    r_cur[i][j] = 2.0 * m[i][j] * h2 - k[i][j];
                    r_prev[i][j] = m[i][j] * h2 - c[i][j] * h;
                }
            }
            // A = M/Δt² + C/(2Δt); x_{n+1} = A⁻¹(R_cur x_n − R_prev x_{n−1}) − A⁻¹b ü_n.
            let a_inv = mat_inv(&a);
            st.q_cur = mat_mul(&a_inv, &r_cur);
            st.q_prev = mat_mul(&a_inv, &r_prev);
            st.p = mat_vec(&a_inv, &side.base_load_vector());
            st.k_row = k[0];
            st.c_row = c[0];
            st.c = c;
            st.ds_du = -dot(&st.c_row, &st.p) * h;
        }
        let f1_kg = sides
            .iter()
            .take(params.sides.len())
            .map(|st| st.ds_du)
            .sum::<f64>()
            - params.clamp_mass_kg;
        DamperStepper {
            n_sides: params.sides.len(),
            f1_kg,
            clamp_mass_kg: params.clamp_mass_kg,
            dt_s,
            half_inv_dt: 1.0 / (2.0 * dt_s),
            sides,
        }
    }

    /// The time step Δt (s) the constants were built for.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// `x_{n+1}` at ü_n = 0.
    #[inline(always)]
    fn predictor(st: &SideStep, x: &[f64; 2], x_prev: &[f64; 2]) -> [f64; 2] {
        let a = mat_vec(&st.q_cur, x);
        let b = mat_vec(&st.q_prev, x_prev);
        [a[0] - b[0], a[1] - b[1]]
    }

    /// The force on the conductor at step n is affine in the clamp acceleration, `F_n = f0 + f1·ü_n`
    /// (physics.md §6, correction 1), with f0, f1 fixed by the state at n and n − 1; returns
    /// `(f0 [N], f1 [kg])` so the solver can solve ü_n together with the conductor. f1 is
    /// `−m_clamp` plus a term of order `βω²Δt·m` (exactly `−m_clamp` for β = 0): the hammers reach
    /// the clamp only through their messengers, so the implicit solve stays well conditioned.
    pub fn force_affine(&self, state: &DamperState) -> (f64, f64) {
        (self.predict(state).1, self.f1_kg)
    }

    /// Each side's predictor x_{n+1}(ü = 0) and the force offset f0 of [`Self::force_affine`].
    #[inline(always)]
    fn predict(&self, state: &DamperState) -> ([[f64; 2]; MAX_SIDES], f64) {
        let h = self.half_inv_dt;
        let mut q = [[0.0; 2]; MAX_SIDES];
        let mut f0 = 0.0;
        for (i, st) in self.sides.iter().enumerate().take(self.n_sides) {
            let (x, xp) = (&state.x[i], &state.x_prev[i]);
            q[i] = Self::predictor(st, x, xp);
            let v0 = [(q[i][0] - xp[0]) * h, (q[i][1] - xp[1]) * h];
            f0 += dot(&st.k_row, x) + dot(&st.c_row, &v0);
        }
        (q, f0)
    }

    /// Given the clamp acceleration ü_n (m/s²), advances the state from n to n + 1 and returns the
    /// force on the conductor at step n, `F_n = Σ S − m_clamp ü_n` (N), equal to `force_affine`'s
    /// `f0 + f1·ü_n` (physics.md §6).
    pub fn advance(&self, state: &mut DamperState, clamp_accel_mps2: f64) -> f64 {
        let (q, f0) = self.predict(state);
        self.finish(state, &q, clamp_accel_mps2);
        f0 + self.f1_kg * clamp_accel_mps2
    }

    /// Moves the state to n + 1 from the predictor `q` and the clamp acceleration ü_n.
    #[inline(always)]
    fn finish(&self, state: &mut DamperState, q: &[[f64; 2]; MAX_SIDES], clamp_accel_mps2: f64) {
        let h = self.half_inv_dt;
        for (i, st) in self.sides.iter().enumerate().take(self.n_sides) {
            let xp = state.x_prev[i];
            let next = [
                q[i][0] - st.p[0] * clamp_accel_mps2,
                q[i][1] - st.p[1] * clamp_accel_mps2,
            ];
            state.v[i] = [(next[0] - xp[0]) * h, (next[1] - xp[1]) * h];
            state.x_prev[i] = state.x[i];
            state.x[i] = next;
        }
    }

    /// One coupled step: the clamp acceleration is `ü = base + g·F` (the conductor's response to
    /// the damper's own force F), and F is affine in ü ([`Self::force_affine`]); solves both, advances
    /// the state to n + 1 and returns F_n on the conductor. The same as `force_affine` followed by
    /// `advance`, with the predictor computed once per side.
    pub fn advance_coupled(
        &self,
        state: &mut DamperState,
        base_accel_mps2: f64,
        g_per_kg: f64,
    ) -> f64 {
        self.prepare(state);
        let inv = 1.0 / (1.0 - self.affine_slope_kg() * g_per_kg);
        self.advance_coupled_with(state, base_accel_mps2, g_per_kg, inv)
    }

    /// f1 of [`Self::force_affine`]: a constant of the stepper, kg.
    pub fn affine_slope_kg(&self) -> f64 {
        self.f1_kg
    }

    /// Prepares the predictor and force offset of the coming step from the state at n, n − 1
    /// (a state at rest needs none; call it after [`DamperState::set_side`]).
    #[inline(always)]
    pub fn prepare(&self, state: &mut DamperState) {
        (state.next_q, state.next_f0) = self.predict(state);
    }

    /// [`Self::advance_coupled`] with `inv = 1/(1 − f1·g)` precomputed by the caller (it is fixed
    /// for a damper at a fixed place). The part of the next step that does not depend on the
    /// conductor is prepared at the end, so that the CPU overlaps it with the conductor's step:
    /// what stays between two conductor steps is a short chain of a few products.
    #[inline(always)]
    pub fn advance_coupled_with(
        &self,
        state: &mut DamperState,
        base_accel_mps2: f64,
        g_per_kg: f64,
        inv: f64,
    ) -> f64 {
        let force = (state.next_f0 + self.f1_kg * base_accel_mps2) * inv;
        let q = state.next_q;
        self.finish(state, &q, base_accel_mps2 + g_per_kg * force);
        self.prepare(state);
        force
    }

    /// Power dissipated by the messengers' damping, `Σ_sides ẋᵀ C ẋ` (W), at the step the last
    /// [`Self::advance`] completed, from the centred velocity; for the energy balance (physics.md §8).
    pub fn dissipated_power_w(&self, state: &DamperState) -> f64 {
        self.sides
            .iter()
            .zip(&state.v)
            .take(self.n_sides)
            .map(|(st, v)| dot(v, &mat_vec(&st.c, v)))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn custom() -> DamperParams {
        DamperParams {
            name: "custom-asym".into(),
            surrogate: false,
            clamp_mass_kg: 0.5,
            sides: vec![
                DamperSide {
                    mass_kg: 1.2,
                    inertia_kg_m2: 3.0e-3,
                    offset_m: 0.03,
                    messenger_length_m: 0.18,
                    messenger_ei_n_m2: 6.0,
                    loss_factor: 0.05,
                },
                DamperSide {
                    mass_kg: 0.5,
                    inertia_kg_m2: 5.0e-4,
                    offset_m: -0.005,
                    messenger_length_m: 0.09,
                    messenger_ei_n_m2: 3.5,
                    loss_factor: 0.2,
                },
            ],
        }
    }

    fn all_dampers() -> Vec<DamperParams> {
        vec![
            catalogue("FR-3").unwrap(),
            catalogue("FR-4").unwrap(),
            custom(),
        ]
    }

    /// det(K_p − λ M_p) with the paper's asymmetric eq. 7 matrices, written from the raw fields.
    /// det of the row-transformed pair equals the symmetric one (the transform has det 1).
    fn paper_det(s: &DamperSide, lambda: f64) -> f64 {
        let (m, j, g, l, ei) = (
            s.mass_kg,
            s.inertia_kg_m2,
            s.offset_m,
            s.messenger_length_m,
            s.messenger_ei_n_m2,
        );
        let k11 = 12.0 * ei / l.powi(3);
        let k12 = -6.0 * ei / l.powi(2);
        let k21 = -6.0 * ei / l.powi(2) + 12.0 * ei * g / l.powi(3);
        let k22 = 4.0 * ei / l - 6.0 * ei * g / l.powi(2);
        let (m11, m12, m21, m22) = (m, -m * g, 0.0, j);
        (k11 - lambda * m11) * (k22 - lambda * m22) - (k12 - lambda * m12) * (k21 - lambda * m21)
    }

    fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
        let flo = f(lo);
        for _ in 0..300 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if (f(mid) > 0.0) == (flo > 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Eigenvalues λ = ω² by bisection: the determinant is positive at 0 and for large λ, negative
    /// between the roots; find a negative point by scanning on a log grid.
    fn reference_eigen_hz(s: &DamperSide) -> [f64; 2] {
        let f = |lam: f64| paper_det(s, lam);
        let mut lam = 1.0;
        while f(lam) > 0.0 {
            lam *= 1.001;
            assert!(lam < 1e14, "no negative determinant found");
        }
        let mut hi = lam;
        while f(hi) < 0.0 {
            hi *= 2.0;
        }
        let l1 = bisect(f, 0.0, lam);
        let l2 = bisect(f, lam, hi);
        [l1.sqrt() / (2.0 * PI), l2.sqrt() / (2.0 * PI)]
    }

    #[test]
    fn eigenfrequencies_match_bisection_on_paper_determinant() {
        for d in all_dampers() {
            for (i, s) in d.sides.iter().enumerate() {
                let got = s.eigenfrequencies_hz();
                let want = reference_eigen_hz(s);
                println!("{} side {i}: {:.6} Hz, {:.6} Hz", d.name, got[0], got[1]);
                for k in 0..2 {
                    let rel = (got[k] - want[k]).abs() / want[k];
                    assert!(
                        rel < 1e-9,
                        "{} side {i} mode {k}: {} vs {}",
                        d.name,
                        got[k],
                        want[k]
                    );
                }
                assert!(got[0] < got[1]);
            }
            let r = d.resonances_hz();
            assert_eq!(r.len(), 2 * d.sides.len());
            assert!(r.windows(2).all(|w| w[0] <= w[1]));
            assert_eq!(d.max_resonance_hz(), *r.last().unwrap());
        }
    }

    /// The paper's eq. 10 with its asymmetric matrices, load (−m a, 0), C = η/ω·K, solved by
    /// Cramer's rule; Z from the hammer's absolute acceleration.
    fn paper_impedance(d: &DamperParams, f: f64) -> Complex {
        let w = 2.0 * PI * f;
        let a = -w * w; // clamp acceleration for U = 1
        let mut fc = Complex::new(d.clamp_mass_kg * a, 0.0);
        for s in &d.sides {
            let (m, j, g, l, ei, eta) = (
                s.mass_kg,
                s.inertia_kg_m2,
                s.offset_m,
                s.messenger_length_m,
                s.messenger_ei_n_m2,
                s.loss_factor,
            );
            let kk = [
                [12.0 * ei / l.powi(3), -6.0 * ei / l.powi(2)],
                [
                    -6.0 * ei / l.powi(2) + 12.0 * ei * g / l.powi(3),
                    4.0 * ei / l - 6.0 * ei * g / l.powi(2),
                ],
            ];
            let mm = [[m, -m * g], [0.0, j]];
            let e = |r: usize, c: usize| Complex::new(kk[r][c] - w * w * mm[r][c], eta * kk[r][c]);
            let rhs0 = Complex::new(-m * a, 0.0);
            let det = e(0, 0) * e(1, 1) - e(0, 1) * e(1, 0);
            let y = rhs0 * e(1, 1) / det;
            let phi = -(e(1, 0) * rhs0) / det;
            // Hammer absolute acceleration: −ω²(U + Y − GΦ).
            let acc = (Complex::new(1.0, 0.0) + y - phi.scale(g)).scale(-w * w);
            fc = fc + acc.scale(m);
        }
        fc / Complex::new(0.0, w)
    }

    /// Z from the messenger shear `S = (K(1 + iη)X)₁` (correction 1 of physics.md §6).
    fn shear_impedance(d: &DamperParams, f: f64) -> Complex {
        let w = 2.0 * PI * f;
        let mut fc = Complex::new(-w * w * d.clamp_mass_kg, 0.0);
        for s in &d.sides {
            let [y, phi] = s.response_per_clamp_displacement(f);
            let k = s.stiffness_matrix();
            let shear = (y.scale(k[0][0]) + phi.scale(k[0][1])) * Complex::new(1.0, s.loss_factor);
            fc = fc - shear;
        }
        fc / Complex::new(0.0, w)
    }

    #[test]
    fn impedance_matches_paper_eq10_and_shear_forms() {
        for d in all_dampers() {
            let mut f = 0.5;
            while f < 300.0 {
                let z = d.impedance(f);
                for (label, r) in [
                    ("paper", paper_impedance(&d, f)),
                    ("shear", shear_impedance(&d, f)),
                ] {
                    let err = (z - r).abs() / r.abs();
                    assert!(err < 1e-9, "{} {label} at {f} Hz: {z:?} vs {r:?}", d.name);
                }
                f *= 1.05;
            }
        }
    }

    #[test]
    fn impedance_is_passive() {
        for d in all_dampers() {
            let mut min = f64::INFINITY;
            for i in 0..=19_900 {
                let f = 1.0 + 0.01 * i as f64;
                let z = d.impedance(f);
                assert!(z.re.is_finite() && z.im.is_finite());
                assert!(z.re >= 0.0, "{} at {f} Hz: Re Z = {}", d.name, z.re);
                assert_eq!(d.power_per_velocity_sq(f), 0.5 * z.re);
                min = min.min(z.re);
            }
            println!("{}: min Re Z over 1–200 Hz = {min:e} N·s/m", d.name);
        }
    }

    #[test]
    fn low_and_high_frequency_limits() {
        for d in all_dampers() {
            let f = 0.01;
            let w = 2.0 * PI * f;
            let m_eff = d.impedance(f) / Complex::new(0.0, w);
            let total = d.total_mass_kg();
            assert!((m_eff - Complex::new(total, 0.0)).abs() / total < 1e-3);
            // Far above the resonances the messengers isolate the hammers: only the clamp is left.
            let f = 1.0e5;
            let m_eff = d.impedance(f) / Complex::new(0.0, 2.0 * PI * f);
            assert!((m_eff - Complex::new(d.clamp_mass_kg, 0.0)).abs() / total < 1e-3);
            assert_eq!(d.impedance(0.0), Complex::new(0.0, 0.0));
        }
    }

    #[test]
    fn equivalent_spring_dashpot_reproduces_minus_z_udot() {
        for d in all_dampers() {
            for f in [7.0, 16.0, 36.0, 90.0] {
                let w = 2.0 * PI * f;
                let (k, c) = d.equivalent_spring_dashpot(f);
                let z = d.impedance(f);
                for t in [0.0, 0.013, 0.021] {
                    // u = Re(e^{iωt}), u̇ = Re(iω e^{iωt}), F = Re(−Z iω e^{iωt}).
                    let e = Complex::cis(w * t);
                    let u = e.re;
                    let ud = (Complex::new(0.0, w) * e).re;
                    let want = (-(z * Complex::new(0.0, w)) * e).re;
                    let got = -(k * u + c * ud);
                    assert!((got - want).abs() <= 1e-9 * (z.abs() * w), "{f} Hz t {t}");
                }
            }
            // Rigid-mass limit: k → −ω² m_total.
            let f = 0.01;
            let (k, _) = d.equivalent_spring_dashpot(f);
            let w = 2.0 * PI * f;
            assert!((k / (-w * w * d.total_mass_kg()) - 1.0).abs() < 1e-3);
        }
    }

    struct Shake {
        power_in: f64,
        power_diss: f64,
        amp: Complex,
    }

    /// Shakes the clamp with u = U sin ωt from the steady hysteretic solution (equal to the viscous
    /// one, β = η/ω, at ω_ref = ω) and measures over whole periods after a settling run.
    fn shake(d: &DamperParams, f: f64, u_amp: f64) -> Shake {
        let w = 2.0 * PI * f;
        let steps_per_period = (1.0 / (f * 1e-5)).round() as usize;
        let dt = 1.0 / (f * steps_per_period as f64);
        let st = DamperStepper::with_reference_frequency(d, dt, f);
        let mut state = DamperState::new(d);
        for (i, s) in d.sides.iter().enumerate() {
            let x = s.response_per_clamp_displacement(f);
            // x(t) = Im(X U e^{iωt}).
            let at = |t: f64| {
                [
                    (x[0] * Complex::cis(w * t)).im * u_amp,
                    (x[1] * Complex::cis(w * t)).im * u_amp,
                ]
            };
            state.set_side(i, at(0.0), at(-dt));
        }
        let (settle, measure) = (10 * steps_per_period, 40 * steps_per_period);
        let (mut p_in, mut p_d, mut a, mut b) = (0.0, 0.0, 0.0, 0.0);
        for n in 0..settle + measure {
            let t = n as f64 * dt;
            let (s, c) = (w * t).sin_cos();
            let acc = -w * w * u_amp * s;
            let vel = w * u_amp * c;
            let (f0, f1) = st.force_affine(&state);
            let force = st.advance(&mut state, acc);
            let scale = f0.abs() + (f1 * acc).abs();
            assert!(
                (force - (f0 + f1 * acc)).abs() <= 1e-12 * scale,
                "{force} vs {}",
                f0 + f1 * acc
            );
            if n >= settle {
                p_in += -force * vel;
                p_d += st.dissipated_power_w(&state);
                a += force * s;
                b += force * c;
            }
        }
        let nm = measure as f64;
        Shake {
            power_in: p_in / nm,
            power_diss: p_d / nm,
            amp: Complex::new(2.0 * a / nm, 2.0 * b / nm),
        }
    }

    #[test]
    fn time_domain_matches_impedance_and_energy_balance() {
        let u_amp = 1e-3;
        for d in all_dampers() {
            for f in [10.0, 25.0, 60.0] {
                let w = 2.0 * PI * f;
                let z = d.impedance(f);
                let p_ref = 0.5 * z.re * w * w * u_amp * u_amp;
                // F = Im(F̂ e^{iωt}) with F̂ = −Z·iωU.
                let f_ref = -(z * Complex::new(0.0, w * u_amp));
                let r = shake(&d, f, u_amp);
                let e_p = (r.power_in - p_ref).abs() / p_ref;
                let e_d = (r.power_diss - r.power_in).abs() / r.power_in;
                let e_a = r.amp.abs() / f_ref.abs() - 1.0;
                let e_ph = (r.amp / f_ref).arg();
                println!(
                    "{} {f} Hz: P = {:.6e} W (ref {:.6e}, err {e_p:.2e}), P_diss err {e_d:.2e}, \
                     |F| err {e_a:.2e}, phase err {e_ph:.2e} rad",
                    d.name, r.power_in, p_ref
                );
                assert!(e_p < 0.01);
                assert!(e_d < 0.01);
                assert!(e_a.abs() < 0.02);
                assert!(e_ph.abs() < 0.02);
            }
        }
    }

    #[test]
    fn cold_start_settles_to_the_impedance_power() {
        // From rest the transient decays at βω_k²/2 per mode: ≈ 2.2 s⁻¹ for FR-3's 11.5 Hz mode.
        let d = catalogue("FR-3").unwrap();
        let (f, u_amp, dt) = (25.0, 1e-3, 2e-5);
        let w = 2.0 * PI * f;
        let st = DamperStepper::new(&d, dt, d.sides[0].loss_factor / w);
        let mut state = DamperState::new(&d);
        let per = (1.0 / (f * dt)).round() as usize;
        let (settle, measure) = (300 * per, 20 * per);
        let mut p_in = 0.0;
        for n in 0..settle + measure {
            let (s, c) = (w * n as f64 * dt).sin_cos();
            let force = st.advance(&mut state, -w * w * u_amp * s);
            if n >= settle {
                p_in -= force * w * u_amp * c;
            }
        }
        let p_ref = 0.5 * d.impedance(f).re * w * w * u_amp * u_amp;
        let err = (p_in / measure as f64 - p_ref).abs() / p_ref;
        println!("cold start FR-3 25 Hz: power err {err:.2e}");
        assert!(err < 0.01);
    }

    #[test]
    fn force_forms_agree_and_f1_is_clamp_mass_without_damping() {
        let d = catalogue("FR-4").unwrap();
        let dt = 5e-5;
        for beta in [0.0, 1e-3] {
            let st = DamperStepper::new(&d, dt, beta);
            let mut s = DamperState::new(&d);
            s.set_side(0, [1e-3, -2e-3], [0.9e-3, -1.9e-3]);
            s.set_side(1, [-5e-4, 3e-3], [-4e-4, 2.9e-3]);
            let (f0, f1) = st.force_affine(&s);
            if beta == 0.0 {
                assert_eq!(f1, -d.clamp_mass_kg);
            } else {
                assert!(f1 < -d.clamp_mass_kg);
            }
            let acc = 37.0;
            let before = s.clone();
            let got = st.advance(&mut s, acc);
            assert!((got - (f0 + f1 * acc)).abs() < 1e-12 * got.abs());
            // Inertial form of the shear: −m(ü + ÿ − Gφ̈) with the central-difference ẍ_n.
            let mut inertial = -d.clamp_mass_kg * acc;
            for (i, side) in d.sides.iter().enumerate() {
                let (xn, xp, x1) = (
                    before.displacement(i),
                    before.previous_displacement(i),
                    s.displacement(i),
                );
                let xdd = [0, 1].map(|k| (x1[k] - 2.0 * xn[k] + xp[k]) / (dt * dt));
                inertial += -side.mass_kg * (acc + xdd[0] - side.offset_m * xdd[1]);
            }
            assert!(
                (got - inertial).abs() < 1e-6 * got.abs(),
                "{got} vs {inertial}"
            );
        }
    }

    #[test]
    fn centred_scheme_stable_up_to_two_over_omega_max() {
        let d = catalogue("FR-3").unwrap();
        let w = 2.0 * PI * d.max_resonance_hz();
        let crit = 2.0 / w;
        assert!((d.stable_step_limit_s(0.0) - crit).abs() < 1e-15);
        let beta = 2e-3;
        let xi = 0.5 * beta * w;
        assert!((d.stable_step_limit_s(beta) - crit * ((1.0 + xi * xi).sqrt() - xi)).abs() < 1e-15);
        let run = |dt: f64, beta: f64| {
            let st = DamperStepper::new(&d, dt, beta);
            let mut s = DamperState::new(&d);
            for i in 0..2 {
                s.set_side(i, [1e-3, 1e-3], [1e-3, 1e-3]);
            }
            let mut peak: f64 = 0.0;
            for _ in 0..20_000 {
                st.advance(&mut s, 0.0);
                peak = peak.max(s.displacement(0)[0].abs() + s.displacement(1)[0].abs());
            }
            peak
        };
        // Bounded just below 2/ω_max even where the lagged-velocity limit is smaller...
        assert!(0.99 * crit > d.stable_step_limit_s(beta));
        assert!(run(0.99 * crit, beta) < 1.0);
        assert!(run(0.99 * crit, 0.0) < 1.0);
        // ...and unbounded just above.
        assert!(run(1.01 * crit, 0.0) > 1.0);
    }

    #[test]
    fn validation_names_the_field() {
        for d in all_dampers() {
            assert_eq!(d.validate(), Ok(()));
        }
        let base = custom();
        type Edit = fn(&mut DamperParams);
        let cases: [(Edit, &str, &str); 10] = [
            (|d| d.sides[0].mass_kg = 0.0, "sides[0].mass_kg", "> 0"),
            (
                |d| d.sides[1].inertia_kg_m2 = -1.0,
                "sides[1].inertia_kg_m2",
                "> 0",
            ),
            (
                |d| d.sides[0].offset_m = f64::NAN,
                "sides[0].offset_m",
                "finite",
            ),
            (
                |d| d.sides[1].messenger_length_m = 0.0,
                "sides[1].messenger_length_m",
                "> 0",
            ),
            (
                |d| d.sides[0].messenger_ei_n_m2 = f64::INFINITY,
                "sides[0].messenger_ei_n_m2",
                "> 0",
            ),
            (
                |d| d.sides[1].loss_factor = 1.0,
                "sides[1].loss_factor",
                "[0, 1)",
            ),
            (
                |d| d.sides[0].loss_factor = -0.01,
                "sides[0].loss_factor",
                "[0, 1)",
            ),
            (|d| d.clamp_mass_kg = -0.1, "clamp_mass_kg", "≥ 0"),
            (|d| d.sides.clear(), "sides", "1 or 2"),
            (|d| d.sides.push(d.sides[0].clone()), "sides", "1 or 2"),
        ];
        for (edit, key, range) in cases {
            let mut d = base.clone();
            edit(&mut d);
            let (k, msg) = d.validate().unwrap_err();
            assert_eq!(k, key);
            assert!(msg.contains(range), "{key}: {msg}");
        }
        // Allowed edge values.
        let mut d = base.clone();
        d.sides[0].offset_m = 0.0;
        d.sides[1].offset_m = -0.02;
        d.sides[0].loss_factor = 0.0;
        d.clamp_mass_kg = 0.0;
        d.sides.truncate(1);
        assert_eq!(d.validate(), Ok(()));
        assert_eq!(d.sides[0].validate(), Ok(()));
        let mut s = base.sides[0].clone();
        s.mass_kg = -1.0;
        assert_eq!(s.validate().unwrap_err().0, "mass_kg");
    }

    #[test]
    fn catalogue_and_serde() {
        for name in CATALOGUE_NAMES {
            let d = catalogue(name).unwrap();
            assert_eq!(d.name, *name);
            assert!(d.surrogate);
            assert_eq!(d.sides.len(), 2);
            assert_eq!(d.sides[0].loss_factor, d.sides[1].loss_factor);
            let json = serde_json::to_string(&d).unwrap();
            let back: DamperParams = serde_json::from_str(&json).unwrap();
            assert_eq!(back, d);
        }
        assert!(catalogue("FR-2").is_none());
        let bad = r#"{"name":"x","surrogate":false,"clamp_mass_kg":1,"sides":[],"colour":"red"}"#;
        assert!(serde_json::from_str::<DamperParams>(bad).is_err());
    }

    #[test]
    fn single_side_damper_steps() {
        let mut d = custom();
        d.sides.truncate(1);
        let st = DamperStepper::new(&d, 1e-5, 1e-4);
        let mut s = DamperState::new(&d);
        assert_eq!(s.n_sides(), 1);
        let (f0, f1) = st.force_affine(&s);
        let f = st.advance(&mut s, 1.0);
        assert!((f - (f0 + f1)).abs() < 1e-12);
        assert!(
            s.displacement(0)[0] < 0.0,
            "hammer lags an upward clamp acceleration"
        );
        assert_eq!(s.displacement(1), [0.0, 0.0]);
    }
}
