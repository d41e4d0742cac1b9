//! The `[ebm]` table: settings of the energy balance method (`aeolian ebm`, docs/physics.md §5);
//! the time-domain run ignores them.

use crate::check::{Check, SceneError};
use serde::{Deserialize, Serialize};

/// Where the EBM's wind power comes from (scene key `ebm.wind_power`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WindPowerSource {
    /// The CIGRE curve with the turbulence reduction (docs/physics.md §5): the industry baseline.
    #[default]
    Cigre,
    /// The scene's own wind model, as its standing-wave energy input (docs/physics.md §3.1): the same
    /// wind power as the time-domain solver's, for comparing the two methods.
    Scene,
}

/// Which damper power formula the EBM uses (scene key `ebm.damper_power`, docs/physics.md §5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DamperPowerForm {
    /// Semi-infinite string with a point impedance: the absorbed fraction E of the incident wave.
    #[default]
    Wave,
    /// `½ Re Z ω² y_max² sin²(k x_d)`: the damper does not disturb the standing wave.
    Simple,
}

/// The `[ebm]` table of a scene: settings of `aeolian ebm`, ignored by `aeolian run`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EbmSettings {
    /// `ebm.wind_power`: CIGRE (default) or the scene's model.
    pub wind_power: WindPowerSource,
    /// `ebm.damper_power`: the wave form (default) or the simple form.
    pub damper_power: DamperPowerForm,
    /// Longitudinal turbulence intensity I_v (0–1) of the CIGRE wind power's reduction
    /// 1/√(1 + (I_v/0.09)²) (docs/physics.md §5, Foti & Martinelli). Not used with `wind_power = scene`.
    pub turbulence_intensity: f64,
    /// Frequency at which to balance, Hz; default the Strouhal frequency f_st.
    pub frequency_hz: Option<f64>,
}

impl EbmSettings {
    /// True when every setting is its default (then the scene's canonical JSON leaves them out).
    pub fn is_default(&self) -> bool {
        *self == EbmSettings::default()
    }
}

/// `[ebm]` as written.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawEbm {
    wind_power: Option<String>,
    damper_power: Option<String>,
    turbulence_intensity: Option<f64>,
    frequency_hz: Option<f64>,
}

/// Resolves `[ebm]`: every key has a default.
pub fn resolve(ck: &Check, r: RawEbm) -> Result<EbmSettings, SceneError> {
    let wind_power = match r.wind_power.as_deref().unwrap_or("cigre") {
        "cigre" => WindPowerSource::Cigre,
        "scene" => WindPowerSource::Scene,
        other => {
            return Err(ck.err(
                "ebm.wind_power",
                format!("unknown source \"{other}\"; known: cigre, scene"),
            ))
        }
    };
    let damper_power = match r.damper_power.as_deref().unwrap_or("wave") {
        "wave" => DamperPowerForm::Wave,
        "simple" => DamperPowerForm::Simple,
        other => {
            return Err(ck.err(
                "ebm.damper_power",
                format!("unknown form \"{other}\"; known: wave, simple"),
            ))
        }
    };
    let turbulence_intensity = r.turbulence_intensity.unwrap_or(0.0);
    if !(turbulence_intensity.is_finite() && (0.0..=1.0).contains(&turbulence_intensity)) {
        return Err(ck.err(
            "ebm.turbulence_intensity",
            format!("{turbulence_intensity} is out of range: allowed 0 ≤ turbulence_intensity ≤ 1"),
        ));
    }
    let frequency_hz = match r.frequency_hz {
        Some(f) => Some(ck.positive("ebm.frequency_hz", f)?),
        None => None,
    };
    Ok(EbmSettings {
        wind_power,
        damper_power,
        turbulence_intensity,
        frequency_hz,
    })
}
