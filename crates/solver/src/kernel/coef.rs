//! The coefficients of the damped central difference (paper eq. 20, docs/physics.md §2) and the
//! power sums its measuring steps accumulate.

/// Coefficients of eq. 20: `d_{n+1} = a·F + b·d_n − c·d_{n−1}` with
/// a = 2Δt²/((2+μΔt)M), b = 4/(2+μΔt), c = (2−μΔt)/(2+μΔt).
#[derive(Clone, Copy, Debug)]
pub struct Coef {
    /// 2Δt²/((2+μΔt)M), m/N.
    pub a: f64,
    /// 4/(2+μΔt).
    pub b: f64,
    /// (2−μΔt)/(2+μΔt).
    pub c: f64,
    /// Δt, s.
    pub dt_s: f64,
    /// μ, 1/s.
    pub mu_per_s: f64,
    /// Particle mass M, kg.
    pub mass_kg: f64,
    /// Whether the fused 2-D step runs as one pass (set by `kernel::step::advance` for
    /// AVX-512, where it is faster; both forms give the same bits).
    pub one_pass: bool,
}

impl Coef {
    /// The coefficients for step Δt, rate μ and particle mass M.
    pub fn new(dt_s: f64, mu_per_s: f64, mass_kg: f64) -> Coef {
        let d = 2.0 + mu_per_s * dt_s;
        Coef {
            a: 2.0 * dt_s * dt_s / (d * mass_kg),
            b: 4.0 / d,
            c: (2.0 - mu_per_s * dt_s) / d,
            dt_s,
            mu_per_s,
            mass_kg,
            one_pass: false,
        }
    }
}

/// Power sums sampled on measuring steps, with the central velocity (d_{n+1} − d_{n−1})/(2Δt)
/// the scheme itself uses for its damping term, so the bookkeeping is the scheme's own.
#[derive(Clone, Copy, Debug, Default)]
pub struct PowerSums {
    /// Σ_steps Σ_i F_wind,i · v_i, W.
    pub wind_w: f64,
    /// Σ_steps Σ_i μ M |v_i|², W.
    pub self_damping_w: f64,
    /// Σ_steps power taken out of the conductor by point loads (dampers), W.
    pub damper_w: f64,
    /// Number of measuring steps summed.
    pub samples: u64,
}

impl PowerSums {
    /// Books one measuring step: the wind's power `wind_w` (W) and Σ|v|² of the particles
    /// `v2_sum` (m²/s²), whose self-damping is μ·M·Σ|v|².
    #[inline(always)]
    pub fn book(&mut self, wind_w: f64, v2_sum: f64, co: &Coef) {
        self.wind_w += wind_w;
        self.self_damping_w += v2_sum * co.mu_per_s * co.mass_kg;
        self.samples += 1;
    }
}

/// Lanes of [`lane_sum`]: fixed, so the order of the additions (and so the result) is the same on
/// every instruction set, while the sum vectorises.
pub const LANES: usize = 8;

/// Σ_i f(a_i, b_i) in [`LANES`] fixed lanes, added pairwise at the end: the same order (and so
/// the same result) on every instruction set, and it vectorises.
#[inline(always)]
pub fn lane_sum(a: &[f64], b: &[f64], f: impl Fn(f64, f64) -> f64) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; LANES];
    for (ca, cb) in a.chunks_exact(LANES).zip(b.chunks_exact(LANES)) {
        for l in 0..LANES {
            acc[l] += f(ca[l], cb[l]);
        }
    }
    let tail = n - n % LANES;
    for (l, (&x, &y)) in a[tail..].iter().zip(&b[tail..]).enumerate() {
        acc[l] += f(x, y);
    }
    let mut w = LANES;
    while w > 1 {
        w /= 2;
        for l in 0..w {
            acc[l] += acc[l + w];
        }
    }
    acc[0]
}
