//! The string tier's body for a scene (`model.axial = "quasi-static"`, kernel/string.rs): the
//! plane start chain of [`initial_chain_on`] on its stations, under the span's tension, with the
//! effective axial stiffness EA_eff: EA on a taut span, EA/(1 + λ²/12) (Irvine's λ²) when the scene
//! has gravity (docs/physics.md §2.5).

use crate::config::Scene;
use crate::kernel::axial_grid::AxialGridChain;
use crate::kernel::string::{irvine_lambda2, StringChain};
use crate::run::start::initial_chain_on;
use crate::run::start::StartPlan;

/// EA_eff of the scene, N.
pub fn effective_axial_stiffness_n(scene: &Scene) -> f64 {
    let c = &scene.conductor;
    let ea = c.axial_stiffness_n();
    match &scene.three_d {
        Some(t) if t.gravity => {
            let l2 = irvine_lambda2(
                scene.span.length_m,
                scene.span.tension_n,
                c.mass_kg_per_m * t.gravity_mps2,
                ea,
            );
            ea / (1.0 + l2 / 12.0)
        }
        _ => ea,
    }
}

/// The string-tier body set on the scene's own start ([`crate::run::start::plan`]), and the
/// tributary length of a particle, m.
pub fn string_body(scene: &Scene) -> (StringChain, f64) {
    string_body_on(scene, &crate::run::start::plan(scene))
}

/// The string-tier body set on `plan`, and the tributary length of a particle, m.
pub fn string_body_on(scene: &Scene, plan: &StartPlan) -> (StringChain, f64) {
    let ch = initial_chain_on(scene, plan);
    let trib = ch.l0_m;
    (
        StringChain::new(ch, effective_axial_stiffness_n(scene)),
        trib,
    )
}

/// The axial-grid tier's cells M for `scene`: `model.axial_cells`, else
/// [`crate::config::axial::default_axial_cells`] about the scene's reference frequency.
pub fn axial_cells(scene: &Scene) -> usize {
    scene.model.axial_cells.unwrap_or_else(|| {
        crate::config::axial::default_axial_cells(
            scene.span.length_m,
            scene.conductor.axial_wave_speed_mps(),
            scene.reference_frequency_hz(),
            scene.mesh.elements,
            scene.time.step_s,
        )
    })
}

/// The axial-grid body (`model.axial = "axial-grid"`, kernel/axial_grid.rs) set on the scene's
/// own start, and the tributary length of a particle, m.
pub fn axial_grid_body(scene: &Scene) -> (AxialGridChain, f64) {
    axial_grid_body_on(scene, &crate::run::start::plan(scene))
}

/// The axial-grid body set on `plan` (the string tier's start chain, the axial grid at rest),
/// and the tributary length of a particle, m.
pub fn axial_grid_body_on(scene: &Scene, plan: &StartPlan) -> (AxialGridChain, f64) {
    let ch = initial_chain_on(scene, plan);
    let trib = ch.l0_m;
    (
        AxialGridChain::new(
            ch,
            effective_axial_stiffness_n(scene),
            axial_cells(scene),
            scene.time.step_s,
            scene.conductor.axial_wave_speed_mps(),
        ),
        trib,
    )
}
