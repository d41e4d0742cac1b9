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
    }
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
    matches!(law, SelfDamping::Power { l, .. } if *l != 2.0)
}
