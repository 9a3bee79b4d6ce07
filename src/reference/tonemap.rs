//! CPU mirror of the tonemap pass (`shaders/include/tonemap_main.glsl`) with manual exposure:
//! exposure, tone operator, contrast/brightness, gamma / output curve, then the sRGB encode the
//! engine's sRGB target applies. The colour-grading LUT is not mirrored (the reference output
//! is graded with the identity); bloom and auto exposure are not applied (see DESIGN-NOTES).
#![deny(unsafe_code)]
use crate::settings::{ToneOperator, ToneOutput, TonemapSettings};
use glam::Vec3;

fn uncharted2(x: Vec3) -> Vec3 {
    let (a, b, c, d, e, f) = (0.15, 0.50, 0.10, 0.20, 0.02, 0.30);
    ((x * (a * x + Vec3::splat(c * b)) + Vec3::splat(d * e)) / (x * (a * x + Vec3::splat(b)) + Vec3::splat(d * f))) - Vec3::splat(e / f)
}

fn aces(x: Vec3) -> Vec3 {
    ((x * (2.51 * x + Vec3::splat(0.03))) / (x * (2.43 * x + Vec3::splat(0.59)) + Vec3::splat(0.14))).clamp(Vec3::ZERO, Vec3::ONE)
}

pub fn linear_to_srgb(c: f32) -> f32 {
    if c > 0.0031308 {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    } else {
        c * 12.92
    }
}

pub fn srgb_to_linear(c: f32) -> f32 {
    if c > 0.04045 {
        ((c + 0.055) / 1.055).powf(2.4)
    } else {
        c / 12.92
    }
}

/// Display-linear colour (what the tonemap shader writes before the hardware sRGB encode).
pub fn tonemap_linear(hdr: Vec3, s: &TonemapSettings) -> Vec3 {
    let hdr = if hdr.is_finite() { hdr } else { Vec3::new(finite(hdr.x), finite(hdr.y), finite(hdr.z)) };
    let (operator, exposure) = if s.enabled { (s.operator, s.exposure) } else { (ToneOperator::None, 1.0) };
    let mut c = hdr.max(Vec3::ZERO) * exposure;
    c = match operator {
        ToneOperator::Reinhard => c / (Vec3::ONE + c),
        ToneOperator::Uncharted2 => uncharted2(c * 2.0) / uncharted2(Vec3::splat(11.2)),
        ToneOperator::Aces => aces(c),
        ToneOperator::None => c,
    };
    c = (c * s.contrast + Vec3::splat(s.brightness)).clamp(Vec3::ZERO, Vec3::ONE);
    let gamma = s.gamma.max(0.01);
    match s.output {
        ToneOutput::Gamma => {
            let p = c.powf(1.0 / gamma);
            Vec3::new(srgb_to_linear(p.x), srgb_to_linear(p.y), srgb_to_linear(p.z))
        }
        ToneOutput::Srgb => c.powf(2.2 / gamma),
    }
}

fn finite(x: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// The 8-bit sRGB-encoded pixel the engine's readback would hold for `hdr`.
pub fn tonemap_srgb8(hdr: Vec3, s: &TonemapSettings) -> [u8; 3] {
    let c = tonemap_linear(hdr, s);
    let e = |x: f32| (linear_to_srgb(x.clamp(0.0, 1.0)) * 255.0 + 0.5) as u8;
    [e(c.x), e(c.y), e(c.z)]
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn reinhard_srgb_defaults() {
        let s = TonemapSettings::default();
        assert_eq!(tonemap_srgb8(Vec3::ZERO, &s), [0, 0, 0]);
        // 1 -> 0.5 (Reinhard) -> sRGB 0.7354 -> 188
        assert_eq!(tonemap_srgb8(Vec3::ONE, &s), [188, 188, 188]);
        assert_eq!(tonemap_srgb8(Vec3::splat(f32::NAN), &s), [0, 0, 0]);
        assert_eq!(tonemap_srgb8(Vec3::splat(1e30), &s), [255, 255, 255]);
    }
}
