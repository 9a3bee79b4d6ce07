//! The first-hit depth error in voxels (`EffectMetric::FirstHitVoxels`, the `voxel.steps` /
//! `voxel.step` metric): the engine's G-buffer depth (read back at full precision, reverse-Z)
//! turned into the eye distance of each pixel centre with the camera's inverse view-projection,
//! against the reference's exact first hit along the same ray (`reference::first_hit`).
//! Counted pixels: those whose reference first hit is a voxel or nothing (a triangle in front
//! is not the volume's error). Over pixels where both hit: |engine - reference| / voxel edge,
//! mean and p95; the silhouette mismatch is the fraction of counted pixels with a hit on either
//! side where exactly one side hits. The figure the Pareto front ranks by folds both in: the
//! mean over those pixels of the error capped at `CAP_VOXELS`, a one-sided hit counting the cap.
#![deny(unsafe_code)]
use crate::reference::first_hit::FirstHitImage;
use glam::{Mat4, Vec2, Vec4};

/// A one-sided hit (or a larger error) counts this many voxels in the ranked figure.
pub const CAP_VOXELS: f32 = 8.0;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FirstHitStats {
    /// Mean and 95th percentile of |Δ distance| / voxel edge over the pixels both hit.
    pub mean: f32,
    pub p95: f32,
    /// Exactly one side hits, over the counted pixels where either hits.
    pub mismatch: f32,
    /// The ranked figure: capped error over the pixels where either hits.
    pub capped: f32,
    pub both: usize,
    pub covered: usize,
}

/// Eye distance of the surface at image position `uv` (0..1, y down) with reverse-Z `depth`
/// (1 at the near plane; infinite-far perspective or orthographic), through the camera-relative
/// inverse view-projection (the camera's projection, `Camera::view_proj_relative`); None for
/// depth 0 (nothing drawn).
pub fn eye_distance(inv_view_proj: &Mat4, uv: Vec2, depth: f32) -> Option<f32> {
    if depth.is_nan() || depth <= 0.0 {
        return None;
    }
    let p = *inv_view_proj * Vec4::new(uv.x * 2.0 - 1.0, uv.y * 2.0 - 1.0, depth, 1.0);
    let d = (p.truncate() / p.w).length();
    d.is_finite().then_some(d)
}

/// The engine's depth (row-major, the reference's size) as eye distances (infinity: no hit).
pub fn engine_distances(depth: &[f32], r: &FirstHitImage) -> Vec<f32> {
    let (w, h) = (r.width as usize, r.height as usize);
    (0..w * h)
        .map(|i| {
            let uv = Vec2::new(((i % w) as f32 + 0.5) / w as f32, ((i / w) as f32 + 0.5) / h as f32);
            depth.get(i).and_then(|&z| eye_distance(&r.inv_view_proj, uv, z)).unwrap_or(f32::INFINITY)
        })
        .collect()
}

/// The statistics of engine eye distances `engine` against the reference; None when no counted
/// pixel hits on either side (no solid voxels in view: the metric does not apply).
pub fn first_hit_error(engine: &[f32], r: &FirstHitImage) -> Option<FirstHitStats> {
    let mut errs = Vec::new();
    let (mut one_sided, mut covered) = (0usize, 0usize);
    for ((&e, &d), &vox) in engine.iter().zip(&r.distance).zip(&r.voxel) {
        let ref_hit = vox > 0.0;
        if !ref_hit && d.is_finite() {
            continue; // a triangle is the reference's first hit here
        }
        let eng_hit = e.is_finite();
        if !ref_hit && !eng_hit {
            continue;
        }
        covered += 1;
        if ref_hit && eng_hit {
            errs.push((e - d).abs() / vox);
        } else {
            one_sided += 1;
        }
    }
    if covered == 0 {
        return None;
    }
    let capped = (errs.iter().map(|e| e.min(CAP_VOXELS) as f64).sum::<f64>() + one_sided as f64 * CAP_VOXELS as f64) / covered as f64;
    let mean = if errs.is_empty() { 0.0 } else { (errs.iter().map(|&e| e as f64).sum::<f64>() / errs.len() as f64) as f32 };
    let both = errs.len();
    errs.sort_by(|a, b| a.total_cmp(b));
    let p95 = errs.get(((both as f64 * 0.95).ceil() as usize).saturating_sub(1)).copied().unwrap_or(0.0);
    Some(FirstHitStats { mean, p95, mismatch: one_sided as f32 / covered as f32, capped: capped as f32, both, covered })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::camera::Camera;
    use glam::{DVec3, Vec3};

    #[test]
    fn reverse_z_depth_converts_back_to_the_eye_distance() {
        let cam = Camera::look_at("c", DVec3::new(0.0, 1.0, 5.0), DVec3::ZERO, 60f32.to_radians());
        let vp = cam.view_proj_relative(16.0 / 9.0);
        let inv = vp.inverse();
        for p in [Vec3::new(0.3, -0.2, -4.0), Vec3::new(-1.0, 0.5, -40.0), Vec3::new(0.0, 0.0, -0.5)] {
            let c = vp * p.extend(1.0);
            let ndc = c.truncate() / c.w;
            let uv = Vec2::new(ndc.x * 0.5 + 0.5, ndc.y * 0.5 + 0.5);
            let d = eye_distance(&inv, uv, ndc.z).expect("drawn");
            assert!((d - p.length()).abs() < 1e-4 * p.length(), "{p}: {d}");
        }
        assert_eq!(eye_distance(&inv, Vec2::splat(0.5), 0.0), None);
    }

    #[test]
    fn error_in_voxels_and_silhouette_mismatch() {
        let r = FirstHitImage { width: 4, height: 1, distance: vec![10.0, 10.0, f32::INFINITY, 3.0], voxel: vec![0.5, 0.5, 0.0, 0.0], inv_view_proj: Mat4::IDENTITY };
        // pixel 0: 0.25 off = 0.5 voxel; pixel 1: engine misses; pixel 2: engine hits nothing the
        // reference has; pixel 3: a triangle in the reference (not counted).
        let s = first_hit_error(&[10.25, f32::INFINITY, 7.0, 1.0], &r).expect("counted");
        assert_eq!((s.both, s.covered), (1, 3));
        assert!((s.mean - 0.5).abs() < 1e-6 && (s.p95 - 0.5).abs() < 1e-6, "{s:?}");
        assert!((s.mismatch - 2.0 / 3.0).abs() < 1e-6);
        assert!((s.capped - (0.5 + 2.0 * CAP_VOXELS) / 3.0).abs() < 1e-5);
        assert_eq!(first_hit_error(&[f32::INFINITY; 4], &FirstHitImage { voxel: vec![0.0; 4], distance: vec![f32::INFINITY; 4], ..r }), None);
    }
}
