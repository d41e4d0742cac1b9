//! The direct test of a wind model: drive the span in one prescribed standing wave at f_st and
//! measure the power the model's force puts in, against the scene's wind power curve
//! (docs/physics.md §3.4, `aeolian wind-power`).

use crate::config::Scene;
use crate::kernel::loads::WindForce;
use crate::model::wind::{with_model, WindVisitor};
use serde::Serialize;
use std::f64::consts::PI;

/// One amplitude of the check.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct WindPowerPoint {
    /// Antinode amplitude of the prescribed wave, in diameters (a = y_max/D).
    pub amplitude_d: f64,
    /// Reduced power the model's force put in, P/(f³D⁴), W·m⁻⁵·Hz⁻³ (P per metre of span).
    pub reduced_power: f64,
    /// What the EBM assumes at the same amplitude: the scene's curve (with its turbulence
    /// factor), or the paper form's standing-wave formula.
    pub curve_reduced_power: Option<f64>,
}

/// The prescribed wave: `y = a·D·sin(nπx/L)·cos(ωt)` at ω = 2π f_st, n the half-wave count
/// nearest f_st on the string; each amplitude runs `settle_periods`, then is measured over
/// `measure_periods`.
#[derive(Clone, Copy, Debug)]
pub struct WindPowerCheck {
    /// Periods to let the model's own state (filter, wake) settle on the motion.
    pub settle_periods: f64,
    /// Periods the power is averaged over.
    pub measure_periods: f64,
}

impl Default for WindPowerCheck {
    /// 200 periods to settle (the wake oscillator needs them), 100 to measure.
    fn default() -> Self {
        WindPowerCheck {
            settle_periods: 200.0,
            measure_periods: 100.0,
        }
    }
}

/// The amplitudes `aeolian wind-power` checks by default: 0.01 to 0.8 D.
pub const DEFAULT_AMPLITUDES_D: [f64; 10] = [0.01, 0.02, 0.03, 0.06, 0.1, 0.2, 0.3, 0.45, 0.6, 0.8];

impl WindPowerCheck {
    /// Measures the scene's wind model at each amplitude (in diameters). Errors when the scene
    /// has no wind.
    pub fn run(&self, scene: &Scene, amplitudes_d: &[f64]) -> Result<Vec<WindPowerPoint>, String> {
        let f = scene
            .strouhal_frequency_hz()
            .ok_or_else(|| "the scene has no wind (`wind.model = \"none\"`)".to_string())?;
        let d = scene.conductor.diameter_m;
        let reference = |a: f64| {
            let p = crate::ebm::wind_power_w_per_m(scene, a * d, f) / (f.powi(3) * d.powi(4));
            p.is_finite().then_some(p)
        };
        Ok(amplitudes_d
            .iter()
            .map(|&a| WindPowerPoint {
                amplitude_d: a,
                reduced_power: self.measure(scene, a * d, f) / (f.powi(3) * d.powi(4)),
                curve_reduced_power: reference(a),
            })
            .collect())
    }

    /// Mean power per metre of span the wind model puts into the prescribed wave of antinode
    /// `y_max_m` at `f_hz`, W/m.
    fn measure(&self, scene: &Scene, y_max_m: f64, f_hz: f64) -> f64 {
        let l = scene.span.length_m;
        let n = scene.mesh.elements;
        let dx = l / n as f64;
        let c = scene.wave_speed_mps();
        let half_waves = ((2.0 * l * f_hz / c).round() as usize).clamp(1, n - 1);
        let shape: Vec<f64> = (1..n)
            .map(|i| (half_waves as f64 * PI * i as f64 / n as f64).sin())
            .collect();
        let dt = scene.time.step_s;
        let y_init = vec![0.0; n - 1];
        with_model(
            &scene.wind,
            scene.conductor.diameter_m,
            dx,
            dt,
            &y_init,
            Drive {
                shape: &shape,
                y_max_m,
                omega: 2.0 * PI * f_hz,
                dt_s: dt,
                settle_steps: (self.settle_periods / (f_hz * dt)).ceil() as usize,
                measure_steps: (self.measure_periods / (f_hz * dt)).ceil().max(1.0) as usize,
                span_m: l,
            },
        )
    }
}

/// The kinematic drive handed to the wind model.
struct Drive<'a> {
    shape: &'a [f64],
    y_max_m: f64,
    omega: f64,
    dt_s: f64,
    settle_steps: usize,
    measure_steps: usize,
    span_m: f64,
}

impl WindVisitor for Drive<'_> {
    type Output = f64;
    fn visit<W: WindForce>(self, mut wind: W) -> f64 {
        let m = self.shape.len();
        let (mut y, mut yp, mut out) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        let at = |k: usize, buf: &mut [f64]| {
            let c = (self.omega * k as f64 * self.dt_s).cos() * self.y_max_m;
            for (b, s) in buf.iter_mut().zip(self.shape) {
                *b = c * s;
            }
        };
        // The motion starts at rest at its maximum: y_{−1} = y_0.
        at(0, &mut yp);
        let mut energy = 0.0;
        for k in 0..self.settle_steps + self.measure_steps {
            at(k, &mut y);
            let t = k as f64 * self.dt_s;
            wind.forces(t, &y, &yp, &mut out);
            if k >= self.settle_steps {
                // The exact velocity of the prescribed motion at t.
                let v = -self.omega * self.y_max_m * (self.omega * t).sin();
                energy += out.iter().zip(self.shape).map(|(f, s)| f * s).sum::<f64>() * v;
            }
            std::mem::swap(&mut y, &mut yp);
        }
        energy / self.measure_steps as f64 / self.span_m
    }
}
