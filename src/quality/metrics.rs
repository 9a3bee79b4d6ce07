//! Image metrics for the speed/accuracy sweeps: NVIDIA FLIP (nv-flip; Andersson et al. 2020,
//! "FLIP: A Difference Evaluator for Alternating Images") on sRGB8 images, RMSE of a scalar
//! term, and the fraction of pixels whose shadow state differs.
#![deny(unsafe_code)]
use image::{RgbImage, RgbaImage};

/// FLIP statistics (per-pixel error in [0, 1]).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct FlipStats {
    pub mean: f32,
    pub p95: f32,
    pub max: f32,
}

pub fn to_rgb(img: &RgbaImage) -> RgbImage {
    image::DynamicImage::ImageRgba8(img.clone()).into_rgb8()
}

/// FLIP of `test` against `reference` (same size) and the error map (magma colours).
pub fn flip(reference: &RgbImage, test: &RgbImage) -> (FlipStats, RgbImage) {
    let (w, h) = reference.dimensions();
    assert_eq!((w, h), test.dimensions(), "FLIP needs equal sizes");
    let r = nv_flip::FlipImageRgb8::with_data(w, h, reference.as_raw());
    let t = nv_flip::FlipImageRgb8::with_data(w, h, test.as_raw());
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&err);
    let stats = FlipStats { mean: pool.mean(), p95: pool.get_percentile(0.95, false), max: pool.max_value() };
    let vis = err.apply_color_lut(&nv_flip::magma_lut());
    let map = RgbImage::from_raw(vis.width(), vis.height(), vis.to_vec()).unwrap_or_else(|| RgbImage::new(w, h));
    (stats, map)
}

/// The per-pixel FLIP errors of `test` against `reference` (row-major), for statistics over a
/// mask of pixels.
pub fn flip_errors(reference: &RgbImage, test: &RgbImage) -> Vec<f32> {
    let (w, h) = reference.dimensions();
    assert_eq!((w, h), test.dimensions(), "FLIP needs equal sizes");
    let r = nv_flip::FlipImageRgb8::with_data(w, h, reference.as_raw());
    let t = nv_flip::FlipImageRgb8::with_data(w, h, test.as_raw());
    nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
}

/// Mean, nearest-rank 95th percentile and maximum of `values` (zeros when empty).
pub fn stats_of(values: &[f32]) -> FlipStats {
    if values.is_empty() {
        return FlipStats::default();
    }
    let mut v = values.to_vec();
    v.sort_by(f32::total_cmp);
    let p95 = v[((v.len() as f64 * 0.95).ceil() as usize).clamp(1, v.len()) - 1];
    FlipStats { mean: v.iter().sum::<f32>() / v.len() as f32, p95, max: v[v.len() - 1] }
}

/// Root-mean-square difference of two equally long series.
pub fn rmse(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len()).max(1);
    (a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f32>() / n as f32).sqrt()
}

/// The red channel of an sRGB8 xray view, decoded to linear [0, 1] (the value the pass wrote).
pub fn decode_grey(img: &RgbaImage) -> Vec<f32> {
    img.pixels().map(|p| crate::reference::tonemap::srgb_to_linear(p.0[0] as f32 / 255.0)).collect()
}

/// Luminance-ish value of an sRGB8 pixel (for comparing two renders of one view).
fn level(p: &image::Rgba<u8>) -> f32 {
    0.2126 * p.0[0] as f32 + 0.7152 * p.0[1] as f32 + 0.0722 * p.0[2] as f32
}

/// Fraction of pixels whose shadow state differs from ray-traced visibility. Only pixels
/// where the reference says the shadow light reaches the surface (some sample faces it) count.
/// Engine state: "shadowed" where the frame with shadows is darker than the same frame with
/// shadows off by more than `threshold` levels (of 255); reference state: visibility < 0.5.
/// Returns (mismatch fraction, pixels counted).
pub fn shadow_mismatch(with_shadows: &RgbaImage, without_shadows: &RgbaImage, sun_visibility: &[f32], threshold: f32) -> (f32, usize) {
    let mut counted = 0usize;
    let mut differ = 0usize;
    for ((a, b), &v) in with_shadows.pixels().zip(without_shadows.pixels()).zip(sun_visibility) {
        if !v.is_finite() {
            continue;
        }
        // Pixels the shadow light barely brightens cannot show a shadow state either way.
        let delta = level(b) - level(a);
        let engine_shadowed = delta > threshold;
        let reference_shadowed = v < 0.5;
        if !reference_shadowed && !engine_shadowed && level(b) < 1.0 {
            continue;
        }
        counted += 1;
        differ += (engine_shadowed != reference_shadowed) as usize;
    }
    (if counted == 0 { 0.0 } else { differ as f32 / counted as f32 }, counted)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn flip_of_identical_images_is_zero_and_of_different_ones_positive() {
        let a = RgbImage::from_fn(32, 16, |x, y| image::Rgb([(x * 8) as u8, (y * 16) as u8, 128]));
        assert_eq!(flip(&a, &a).0.mean, 0.0);
        let b = RgbImage::from_fn(32, 16, |x, _| image::Rgb([255 - (x * 8) as u8, 0, 0]));
        let s = flip(&a, &b).0;
        assert!(s.mean > 0.1 && s.p95 >= s.mean * 0.5 && s.max >= s.p95, "{s:?}");
    }

    #[test]
    fn rmse_and_shadow_mismatch() {
        assert_eq!(rmse(&[1.0, 1.0], &[1.0, 1.0]), 0.0);
        assert!((rmse(&[0.0, 0.0], &[1.0, 1.0]) - 1.0).abs() < 1e-6);
        let lit = RgbaImage::from_pixel(2, 1, image::Rgba([200, 200, 200, 255]));
        let mut shadowed = lit.clone();
        shadowed.put_pixel(0, 0, image::Rgba([50, 50, 50, 255]));
        // pixel 0 shadowed in the engine; reference: pixel 0 shadowed, pixel 1 lit -> agree
        assert_eq!(shadow_mismatch(&shadowed, &lit, &[0.0, 1.0], 4.0), (0.0, 2));
        // reference says both lit -> pixel 0 differs
        assert_eq!(shadow_mismatch(&shadowed, &lit, &[1.0, 1.0], 4.0), (0.5, 2));
        // NaN (not facing the light) is not counted
        assert_eq!(shadow_mismatch(&shadowed, &lit, &[f32::NAN, 1.0], 4.0), (0.0, 1));
    }
}
