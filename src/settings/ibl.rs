//! Image-based lighting settings (`RenderSettings::ibl`): the sky's prefiltered specular
//! environment (split sum, Karis 2013) and its diffuse irradiance (9 spherical-harmonic
//! coefficients, Ramamoorthi & Hanrahan 2001) replace the flat ambient term. Off by default.
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IblSettings {
    pub enabled: bool,
    /// Scale of the environment light (1 = the sky's radiance as captured).
    pub intensity: f32,
    /// The prefiltered specular reflection (PBR shading).
    pub specular: bool,
    /// The SH diffuse irradiance (PBR and Blinn-Phong / Phong shading).
    pub diffuse: bool,
    /// Re-make the environment maps every frame (to time the precompute; normally they are
    /// made only when the sky changes).
    pub auto_refresh: bool,
}

impl Default for IblSettings {
    fn default() -> Self {
        Self { enabled: false, intensity: 1.0, specular: true, diffuse: true, auto_refresh: false }
    }
}

impl IblSettings {
    /// The lighting pass's factors: (specular scale, diffuse scale), 0 when a term is off;
    /// non-finite or negative intensities become 0.
    pub fn factors(&self) -> (f32, f32) {
        let k = if self.intensity.is_finite() { self.intensity.max(0.0) } else { 0.0 };
        (if self.specular { k } else { 0.0 }, if self.diffuse { k } else { 0.0 })
    }
}
