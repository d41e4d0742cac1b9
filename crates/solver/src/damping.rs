//! Conductor self-damping as an equivalent viscous, mass-proportional term (paper eqs. 2–6,
//! physics.md §4).

use crate::scene::SelfDamping;

/// Dissipated power per unit length of a standing wave with antinode amplitude `y_m` at `f_hz`, W/m.
pub fn power_w_per_m(
    law: &SelfDamping,
    y_m: f64,
    f_hz: f64,
    tension_n: f64,
    mass_kg_per_m: f64,
) -> f64 {
    match *law {
        SelfDamping::None => 0.0,
        // Paper eq. 2 with y0 the single amplitude (physics.md §0, §4.1).
        SelfDamping::Paper { h_c } => {
            0.5 * std::f64::consts::PI
                * h_c
                * y_m
                * y_m
                * f_hz.powi(4)
                * tension_n.powf(-1.5)
                * mass_kg_per_m.powf(1.5)
        }
        // §4.2, T in kN.
        SelfDamping::Power { k, l, m, n } => {
            k * y_m.powf(l) * f_hz.powf(m) / (tension_n / 1000.0).powf(n)
        }
        SelfDamping::Foti {
            x0_per_m,
            ei_max_n_m2,
        } => foti_power_w_per_m(y_m, f_hz, tension_n, mass_kg_per_m, x0_per_m, ei_max_n_m2),
    }
}

/// Default slip-onset curvature of the Foti law, x0 = 0.14·T/RTS 1/m (physics.md §4.3). A
/// stand-in, not a measured value: outputs say so.
pub fn foti_default_x0_per_m(tension_n: f64, rated_strength_n: f64) -> f64 {
    0.14 * tension_n / rated_strength_n
}

/// Default EImax of the Foti law, N·m²: the full-stick bending stiffness of LGJ-500/45 computed in
/// physics.md §1 [C] (≈ 2000 N·m²), a computed estimate, not a measured one.
pub const FOTI_DEFAULT_EI_MAX_N_M2: f64 = 2000.0;

/// Foti & Martinelli 2018 self-damping (physics.md §4.3), W/m, for a standing wave of antinode
/// amplitude `y_m` at `f_hz`:
/// `λ = √(T/m)/f`, `r = clip(λ² x0/(4π² y), 0, 1)`, `k_n = asin(r)/(2π)`,
/// `P_ms = 128 π⁵ m³ EImax y³ f⁷/(x0 T³)`, `P_gs = 4 π³ m² EImax y² f⁵/T²`,
/// `G1 = 1/3 − (3/8)cos 2πk_n + (1/24)cos 6πk_n`, `G2 = π − 4πk_n + sin 4πk_n`,
/// `P = G1 P_ms + G2 P_gs`. Below the slip onset (antinode curvature 4π²y/λ² ≤ x0, r = 1) only
/// micro-slip acts: `P = P_ms/3`.
pub fn foti_power_w_per_m(
    y_m: f64,
    f_hz: f64,
    tension_n: f64,
    mass_kg_per_m: f64,
    x0_per_m: f64,
    ei_max_n_m2: f64,
) -> f64 {
    use std::f64::consts::PI;
    if y_m <= 0.0 {
        return 0.0;
    }
    let lambda = (tension_n / mass_kg_per_m).sqrt() / f_hz;
    let r = (lambda * lambda * x0_per_m / (4.0 * PI * PI * y_m)).clamp(0.0, 1.0);
    let k_n = r.asin() / (2.0 * PI);
    let m = mass_kg_per_m;
    let p_ms = 128.0 * PI.powi(5) * m.powi(3) * ei_max_n_m2 * y_m.powi(3) * f_hz.powi(7)
        / (x0_per_m * tension_n.powi(3));
    let p_gs =
        4.0 * PI.powi(3) * m * m * ei_max_n_m2 * y_m * y_m * f_hz.powi(5) / (tension_n * tension_n);
    let g1 = 1.0 / 3.0 - 0.375 * (2.0 * PI * k_n).cos() + (6.0 * PI * k_n).cos() / 24.0;
    let g2 = PI - 4.0 * PI * k_n + (4.0 * PI * k_n).sin();
    g1 * p_ms + g2 * p_gs
}

/// The self-damping inputs that rest on a stand-in coefficient, as lines for `stand_ins`
/// (physics.md §4.1, §4.3).
pub fn stand_ins(law: &SelfDamping, tension_n: f64, rated_strength_n: f64) -> Vec<String> {
    let mut out = Vec::new();
    match *law {
        SelfDamping::Paper { .. } => out.push(
            "self_damping.h_c: no published value for this conductor (physics.md §4.1)".to_string(),
        ),
        SelfDamping::Foti {
            x0_per_m,
            ei_max_n_m2,
        } => {
            if x0_per_m == foti_default_x0_per_m(tension_n, rated_strength_n) {
                out.push("self_damping.x0_per_m: 0.14·T/RTS, a stand-in slip-onset curvature, not measured (physics.md §4.3)".to_string());
            }
            if ei_max_n_m2 == FOTI_DEFAULT_EI_MAX_N_M2 {
                out.push("self_damping.ei_max_n_m2: 2000 N·m², computed for LGJ-500/45, not measured (physics.md §1)".to_string());
            }
        }
        SelfDamping::None | SelfDamping::Power { .. } => {}
    }
    out
}

/// Equivalent viscous coefficient per unit length c' = 4P/(ω²y²), N·s/m² (physics.md §4.1): a
/// uniform dashpot that dissipates P per unit length averaged over a standing wave (⟨sin²kx⟩ = ½).
/// This is twice the paper's eq. 5, which equates the power at one point instead of over the span.
/// `y_m` only matters for laws whose exponent l ≠ 2.
pub fn viscous_n_s_per_m2(
    law: &SelfDamping,
    y_m: f64,
    f_hz: f64,
    tension_n: f64,
    mass_kg_per_m: f64,
) -> f64 {
    if matches!(law, SelfDamping::None) {
        return 0.0;
    }
    let omega = 2.0 * std::f64::consts::PI * f_hz;
    let y = y_m.max(1e-12);
    4.0 * power_w_per_m(law, y, f_hz, tension_n, mass_kg_per_m) / (omega * omega * y * y)
}

/// Mass-proportional damping rate μ = c'/m, 1/s (paper eq. 6): the integrator's μ.
pub fn mass_proportional_rate(
    law: &SelfDamping,
    y_m: f64,
    f_hz: f64,
    tension_n: f64,
    mass_kg_per_m: f64,
) -> f64 {
    viscous_n_s_per_m2(law, y_m, f_hz, tension_n, mass_kg_per_m) / mass_kg_per_m
}

/// Whether μ depends on the amplitude (and so is updated from the running antinode amplitude).
pub fn amplitude_dependent(law: &SelfDamping) -> bool {
    match law {
        SelfDamping::Power { l, .. } => *l != 2.0,
        SelfDamping::Foti { .. } => true,
        SelfDamping::None | SelfDamping::Paper { .. } => false,
    }
}
