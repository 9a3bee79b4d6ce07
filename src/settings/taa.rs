//! Temporal anti-aliasing settings (`RenderSettings::taa`) and the anti-aliasing mode the CLI
//! and the quality bench select (`--aa off|fxaa|taa`): TAA replaces FXAA when on; FXAA keeps its
//! own `fxaa.enabled` switch as before. Off by default.
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaaSettings {
    pub enabled: bool,
    /// Weight of the current frame in the exponential history blend (Karis 2014 uses ~0.1).
    pub blend: f32,
    /// Unsharp mask on the resolved image (0 = off .. 1 strong), against the blur that history
    /// resampling adds.
    pub sharpen: f32,
    /// Relative camera-distance mismatch beyond which the history texel is rejected as
    /// disoccluded (a different surface was there in the last frame).
    pub depth_tolerance: f32,
    /// Halton(2,3) jitter sequence length (1..=64).
    pub jitter_samples: u32,
    /// Clamp the history to the current neighbourhood (YCoCg variance box). Off only to
    /// measure what the disocclusion test alone does.
    pub clamp: bool,
    /// Per-object motion vectors: moving instances reproject their history with their own
    /// motion (the G-buffer's motion target, `render::motion`). Off: the camera's motion only
    /// (to compare; a moving object's edges then trail behind it).
    pub motion_vectors: bool,
}

impl Default for TaaSettings {
    fn default() -> Self {
        Self { enabled: false, blend: 0.1, sharpen: 0.0, depth_tolerance: 0.05, jitter_samples: 16, clamp: true, motion_vectors: true }
    }
}

/// Which anti-aliasing a frame uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AaMode {
    Off,
    Fxaa,
    Taa,
}

impl AaMode {
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "off" => Ok(AaMode::Off),
            "fxaa" => Ok(AaMode::Fxaa),
            "taa" => Ok(AaMode::Taa),
            _ => Err(format!("unknown anti-aliasing mode '{s}': expected off, fxaa or taa")),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            AaMode::Off => "off",
            AaMode::Fxaa => "fxaa",
            AaMode::Taa => "taa",
        }
    }
}

/// Element `index` (≥ 1) of the Halton sequence in `base`.
pub fn halton(mut index: u32, base: u32) -> f32 {
    let (mut f, mut r) = (1.0f32, 0.0f32);
    while index > 0 {
        f /= base as f32;
        r += f * (index % base) as f32;
        index /= base;
    }
    r
}

/// Sub-pixel jitter of frame `frame` in pixels, in (-0.5, 0.5)^2: Halton(2, 3) points 1..=n.
pub fn jitter(frame: u64, n: u32) -> (f32, f32) {
    let i = (frame % n.clamp(1, 64) as u64) as u32 + 1;
    (halton(i, 2) - 0.5, halton(i, 3) - 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halton_points_are_the_known_sequence_and_cover_the_pixel() {
        assert_eq!([1, 2, 3, 4].map(|i| halton(i, 2)), [0.5, 0.25, 0.75, 0.125]);
        assert!((halton(1, 3) - 1.0 / 3.0).abs() < 1e-6 && (halton(2, 3) - 2.0 / 3.0).abs() < 1e-6 && (halton(3, 3) - 1.0 / 9.0).abs() < 1e-6);
        // 8 points: centred on the pixel (mean near 0), one in each half along both axes.
        let pts: Vec<(f32, f32)> = (0..8).map(|f| jitter(f, 8)).collect();
        let (mx, my) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / 8.0, b + p.1 / 8.0));
        assert!(mx.abs() < 0.07 && my.abs() < 0.07, "mean ({mx}, {my})");
        assert!(pts.iter().all(|p| p.0.abs() < 0.5 && p.1.abs() < 0.5));
        assert_eq!(jitter(0, 8), jitter(8, 8), "the sequence repeats every n frames");
        assert_eq!(AaMode::parse("taa"), Ok(AaMode::Taa));
        assert!(AaMode::parse("msaa").is_err());
    }
}
