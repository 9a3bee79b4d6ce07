//! Cascaded shadow maps for the main directional light: split distances by the practical split
//! scheme (Zhang et al. 2006, "Parallel-Split Shadow Maps": a `lambda` blend of logarithmic and
//! uniform splits), one orthographic projection per cascade fitted to the bounding sphere of
//! the main camera's frustum slice and snapped to the cascade's texel grid (Valient 2008,
//! "Stable Rendering of Cascaded Shadow Maps", ShaderX6), so that camera motion moves the map
//! by whole texels only and static shadows do not shimmer. The sphere's radius depends only on
//! the slice's shape, so rotating or moving the camera does not change the texel size either.
//! Cascades live side by side in one depth atlas (`resolution * count` x `resolution`).
#![deny(unsafe_code)]
use crate::scene::{Camera, Projection};
use crate::settings::CascadeSettings;
use glam::{DVec3, Mat4, Vec4};

pub const MAX_CASCADES: usize = 4;

/// Far view depth of each cascade (the first starts at `near`).
pub fn split_distances(near: f32, far: f32, count: usize, lambda: f32) -> Vec<f32> {
    let (n, f) = (near.max(1e-4), far.max(near * 1.001 + 1e-4));
    let l = lambda.clamp(0.0, 1.0);
    (1..=count)
        .map(|i| {
            let t = i as f32 / count as f32;
            l * n * (f / n).powf(t) + (1.0 - l) * (n + (f - n) * t)
        })
        .collect()
}

/// Bounding sphere (distance of the centre along the view axis, radius) of the frustum slice
/// between view depths `n` and `f`, from the slice's half-diagonals alone (closed form).
pub fn slice_sphere(n: f32, f: f32, tan_half_fov: f32, aspect: f32) -> (f32, f32) {
    let k2 = tan_half_fov * tan_half_fov * (1.0 + aspect * aspect);
    let (a2, b2) = (n * n * k2, f * f * k2);
    let z = ((n + f) * 0.5 + (b2 - a2) / (2.0 * (f - n)).max(1e-12)).clamp(n, f);
    let r = ((f - z) * (f - z) + b2).sqrt().max(((z - n) * (z - n) + a2).sqrt());
    (z, r)
}

pub struct CascadeFit {
    /// Light view-projection per cascade, applied to positions relative to the shadow origin.
    pub view_proj: Vec<Mat4>,
    /// Far view depth of each cascade (unused entries: 0).
    pub splits: [f32; 4],
    /// World size of one shadow-map texel per cascade.
    pub texel_world: [f32; 4],
}

/// Fits `s.count` cascades (clamped to 1..=4) to `cam` (the main camera) for a light
/// travelling along `dir`. `origin` is the shadow origin (positions are relative to it) and
/// `scene_radius` bounds every caster around it (the depth range). `None` for orthographic
/// cameras (one static map covers them).
pub fn fit_cascades(cam: &Camera, aspect: f32, dir: DVec3, origin: DVec3, scene_radius: f64, s: &CascadeSettings) -> Option<CascadeFit> {
    let Projection::Perspective { fov_y, .. } = cam.projection else { return None };
    let count = (s.count as usize).clamp(1, MAX_CASCADES);
    let near = cam.near().max(1e-4);
    // The far side of the scene bounds, rounded up to a power of two: the splits (and so the
    // cascade sizes) must not change continuously with camera position, or texel sizes would.
    let auto_far = (((cam.position - origin).length() + scene_radius).max(1e-3).log2().ceil()).exp2() as f32;
    let far = if s.max_distance > 0.0 { s.max_distance } else { auto_far }.max(near * 2.0);
    let splits = split_distances(near, far, count, s.lambda);
    let tan = (fov_y * 0.5).tan();
    let dir = dir.try_normalize()?;
    let up = if dir.y.abs() > 0.99 { DVec3::Z } else { DVec3::Y };
    let right = dir.cross(up).normalize();
    let up = right.cross(dir);
    let res = s.resolution.max(16) as f64;
    let depth = scene_radius.max(1e-3) * 1.01;
    let fwd = cam.forward().as_dvec3();
    let mut out = CascadeFit { view_proj: Vec::new(), splits: [0.0; 4], texel_world: [0.0; 4] };
    for (i, &f) in splits.iter().enumerate() {
        let n = if i == 0 { near } else { splits[i - 1] };
        let (z, r) = slice_sphere(n, f, tan, aspect);
        let r = r as f64;
        let texel = 2.0 * r / res;
        let c = cam.position + fwd * z as f64 - origin;
        let (mut cx, mut cy) = (right.dot(c), up.dot(c));
        if s.snap {
            cx = (cx / texel).round() * texel;
            cy = (cy / texel).round() * texel;
        }
        // Rows: x = (right.p - cx) / r, y = (up.p - cy) / r, depth = dir.p / (2 depth) + 0.5.
        let row = |v: DVec3, scale: f64, offset: f64| Vec4::new((v.x * scale) as f32, (v.y * scale) as f32, (v.z * scale) as f32, offset as f32);
        let (r0, r1, r2) = (row(right, 1.0 / r, -cx / r), row(up, 1.0 / r, -cy / r), row(dir, 0.5 / depth, 0.5));
        out.view_proj.push(Mat4::from_cols_array_2d(&[[r0.x, r1.x, r2.x, 0.0], [r0.y, r1.y, r2.y, 0.0], [r0.z, r1.z, r2.z, 0.0], [r0.w, r1.w, r2.w, 1.0]]));
        out.splits[i] = f;
        out.texel_world[i] = texel as f32;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn practical_splits_blend_log_and_uniform() {
        let u = split_distances(1.0, 101.0, 4, 0.0);
        assert!((u[0] - 26.0).abs() < 1e-3 && (u[3] - 101.0).abs() < 1e-3, "{u:?}");
        let l = split_distances(1.0, 100.0, 2, 1.0);
        assert!((l[0] - 10.0).abs() < 1e-3 && (l[1] - 100.0).abs() < 1e-2, "{l:?}");
        let p = split_distances(0.1, 50.0, 3, 0.75);
        assert!(p.windows(2).all(|w| w[0] < w[1]) && p[0] > 0.1);
    }

    #[test]
    fn slice_sphere_contains_the_slice_corners() {
        let (tan, aspect) = ((0.5f32).tan(), 16.0 / 9.0);
        for (n, f) in [(0.1f32, 2.0f32), (2.0, 10.0), (10.0, 11.0)] {
            let (z, r) = slice_sphere(n, f, tan, aspect);
            for d in [n, f] {
                let (hx, hy) = (d * tan * aspect, d * tan);
                let dist = ((d - z).powi(2) + hx * hx + hy * hy).sqrt();
                assert!(dist <= r * 1.0001, "corner at {d} outside: {dist} > {r}");
            }
        }
    }

    fn camera_at(p: DVec3) -> Camera {
        Camera::look_at("c", p, p + DVec3::new(-0.6, -0.4, -1.0), 60f32.to_radians())
    }

    #[test]
    fn snapped_cascades_ignore_sub_texel_camera_motion() {
        let s = CascadeSettings { enabled: true, ..Default::default() };
        let dir = DVec3::new(0.55, -1.0, -0.3);
        let fit = |p: DVec3, snap: bool| fit_cascades(&camera_at(p), 16.0 / 9.0, dir, DVec3::ZERO, 12.0, &CascadeSettings { snap, ..s }).expect("fit");
        let a = fit(DVec3::new(4.6, 3.0, 6.8), true);
        assert_eq!(a.view_proj.len(), 4);
        // A texel of cascade 0 projects to 2/res in NDC: whole-texel steps only.
        let step = 0.3 * a.texel_world[0] as f64;
        let b = fit(DVec3::new(4.6, 3.0, 6.8) + DVec3::new(step, 0.0, -step * 0.5), true);
        let world = Vec4::new(1.0, 0.2, -0.7, 1.0);
        for (i, (ma, mb)) in a.view_proj.iter().zip(&b.view_proj).enumerate() {
            let (pa, pb) = (*ma * world, *mb * world);
            let texels = (pa - pb).truncate().truncate() * (s.resolution as f32 * 0.5);
            let frac = (texels - texels.round()).abs().max_element();
            // f32 matrices: a few thousandths of a texel of rounding.
            assert!(frac < 0.01, "cascade {i}: a world point moves by {texels} texels (not whole)");
            assert_eq!(a.texel_world[i], b.texel_world[i], "texel size is motion-invariant");
        }
        let (ua, ub) = (fit(DVec3::new(4.6, 3.0, 6.8), false), fit(DVec3::new(4.6, 3.0, 6.8) + DVec3::new(step, 0.0, -step * 0.5), false));
        let d = (ua.view_proj[0] * world - ub.view_proj[0] * world).truncate().truncate() * (s.resolution as f32 * 0.5);
        assert!((d - d.round()).abs().max_element() > 0.05, "without snapping the grid slides by a fraction: {d}");
    }
}
