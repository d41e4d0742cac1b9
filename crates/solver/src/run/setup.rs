//! Everything a run needs before its first step: the start chain with the scene's initial
//! disturbance, the static state of a 3-D run (dynamic relaxation), and the choice of the wind and point-load types.

use crate::config::{DragModel, DragStart, Scene};
use crate::kernel::body::Body;
use crate::kernel::chain3::Chain3;
use crate::kernel::loads::{NoLoads, WindForce};
use crate::kernel::relax::{relax, StaticLoad};
use crate::model::damper::Dampers;
use crate::model::wind::{with_model, WindVisitor};
use crate::run::outcome::Outcome;
use crate::run::start::{self, initial_chain_on, straight_chain, StartPlan};
use crate::run::time_loop::{run_loop, RunOptions, StaticInfo};

/// Builds the body and its wind and point loads, then runs `run` with them: the plane chain, or
/// the 3-D chain on its static equilibrium (found by dynamic relaxation when there is a static
/// load: gravity, or drag with `drag_start = "static"`).
pub fn start(scene: &Scene, opts: RunOptions) -> Outcome {
    let plan = start::plan(scene);
    // The string tier (`model.axial = "quasi-static"`, run/tier.rs): transverse motion only.
    if scene.model.axial == crate::config::AxialModel::QuasiStatic {
        let (body, trib) = crate::run::tier::string_body_on(scene, &plan);
        return with_body(scene, body, trib, StaticInfo::default(), opts, plan);
    }
    // The axial-grid tier (`model.axial = "axial-grid"`, run/tier.rs): the string tier's
    // transverse motion with the long axial waves on a coarse grid.
    if scene.model.axial == crate::config::AxialModel::AxialGrid {
        let (body, trib) = crate::run::tier::axial_grid_body_on(scene, &plan);
        return with_body(scene, body, trib, StaticInfo::default(), opts, plan);
    }
    if scene.three_d.is_none() {
        let chain = initial_chain_on(scene, &plan);
        let info = StaticInfo::default();
        let trib = chain.l0_m;
        return with_body(scene, chain, trib, info, opts, plan);
    }
    match static_3d(scene, &plan) {
        Ok((body, trib, info)) => with_body(scene, body, trib, info, opts, plan),
        Err(e) => Outcome::failed(scene, e),
    }
}

/// The 3-D body on its static state, with the scene's initial disturbance as a displacement
/// from it; the tributary length of a particle; the static figures.
fn static_3d(scene: &Scene, plan: &StartPlan) -> Result<(Chain3, f64, StaticInfo), String> {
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
    let start = initial_chain_on(scene, plan);
    let mut body = Chain3::from_chain(straight_chain(scene));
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
            Err(e) => return Err(e),
        }
        let limit = body.step_limit_s();
        if scene.time.step_s > limit {
            return Err(format!(
                "time.step_s = {:e} s is above the sagged chain's stability limit {limit:e} s: allowed 0 < step_s ≤ {limit:e}",
                scene.time.step_s
            ));
        }
    }
    // The drag acts in the run whether it was in the static state or starts now.
    body.load_z_n = drag * trib;
    body.drag_u_mps = if drag > 0.0 {
        scene.wind.speed_mps().unwrap_or(0.0)
    } else {
        0.0
    };
    body.drag_relative = match td.drag_model {
        DragModel::QuasiSteady => 1.0,
        DragModel::Constant => 0.0,
    };
    // The scene's initial disturbance, as a displacement from the static state.
    body.c.y.copy_from_slice(&start.y);
    body.c.yp.copy_from_slice(&start.yp);
    Ok((body, trib, info))
}

fn with_body<B: Body>(
    scene: &Scene,
    body: B,
    tributary_m: f64,
    info: StaticInfo,
    opts: RunOptions,
    plan: StartPlan,
) -> Outcome {
    let ne = body.chain().elements();
    let y_init: Vec<f64> = body.chain().y[1..ne].to_vec();
    with_model(
        &scene.wind,
        scene.conductor.diameter_m,
        tributary_m,
        scene.time.step_s,
        &y_init,
        Runner {
            scene,
            body,
            opts,
            info,
            plan,
        },
    )
}

struct Runner<'a, B: Body> {
    scene: &'a Scene,
    body: B,
    opts: RunOptions<'a>,
    info: StaticInfo,
    plan: StartPlan,
}

impl<B: Body> WindVisitor for Runner<'_, B> {
    type Output = Outcome;
    fn visit<W: WindForce>(self, wind: W) -> Outcome {
        let s = self.scene;
        if s.dampers.is_empty() {
            run_loop(
                s, self.body, wind, NoLoads, self.opts, self.info, &self.plan,
            )
        } else {
            let dampers = Dampers::new(
                &s.dampers,
                self.body.chain(),
                s.time.step_s,
                s.reference_frequency_hz(),
            );
            run_loop(
                s, self.body, wind, dampers, self.opts, self.info, &self.plan,
            )
        }
    }
}
