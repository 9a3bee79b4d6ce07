//! Ground truth for the accumulation pass (`volume_accum.comp`): scalar volumes in a projection
//! mode integrated along the ray to convergence instead of marched at `step_size`.
//!
//! Composite: the emission-absorption integral C = ∫ T(s) κ(x(s)) c(x(s)) ds, T(s) = exp(-∫₀ˢ κ),
//! with s in voxels of travel and κ(x) = -ln(1 - min(tf.a(x) · max_opacity, 0.999)) — the
//! extinction whose one-voxel opacity is the engine's per-voxel opacity, so the engine's
//! `1 - (1 - α)^step` is this integral's exact value for a constant segment. The field is the
//! engine's trilinear filter (texel centres at v + ½, clamped at the edges), evaluated every
//! 1/16 voxel with each segment's exact exponential (midpoint κ); with the engine's opacity
//! cut-off at 0.99 left out. MIP / MinIP / average: the maximum, minimum and mean of the same
//! field along the ray, through the transfer function. The ray ends where the pixel's primary
//! hit is (meshes, solid voxels), as the engine's depth test. Gradient shading is the engine's
//! (same light, terms and gradient blend); pre-integration is not a separate case: it is an
//! approximation of this same integral. The clip box and the clip plane are honoured (as the march's `clipped_interval`).
#![deny(unsafe_code)]
use crate::gpu_types::GpuLight;
use crate::render::passes::volume_accum::shading_light;
use crate::render::volume_tf::{effective_tf, effective_window};
use crate::scene::transfer::{TfTable, Window};
use crate::scene::volume::{SceneVolume, VolumeData};
use crate::scene::Scene;
use crate::settings::{RenderSettings, ScalarMode, VoxelRenderMode};
use glam::{DVec3, Mat3, Vec3};

/// Integration steps per voxel of travel.
pub const STEPS_PER_VOXEL: f32 = 16.0;

struct Projected<'s> {
    dims: [u32; 3],
    data: &'s [u16],
    origin: Vec3,
    voxel_size: Vec3,
    rot: Mat3,
    clip: ([f32; 3], [f32; 3]),
    /// The clip plane (n, w): kept where dot(n, p / dims) >= w (p in voxels), as the march's
    /// `clipped_interval`.
    plane: Option<[f32; 4]>,
}

impl Projected<'_> {
    fn texel(&self, p: [i64; 3]) -> f32 {
        super::volumes::clamped_scalar(self.dims, self.data, p)
    }

    /// The trilinear filter at volume-space point `p` (voxel v covers [v, v+1]).
    fn sample(&self, p: Vec3) -> f32 {
        let q = p - Vec3::splat(0.5);
        let f = q.floor();
        let w = q - f;
        let b = [f.x as i64, f.y as i64, f.z as i64];
        let mut v = 0.0;
        for corner in 0..8 {
            let o = [corner & 1, (corner >> 1) & 1, (corner >> 2) & 1];
            let wt = (0..3).map(|k| if o[k] == 1 { w[k] } else { 1.0 - w[k] }).product::<f32>();
            if wt > 0.0 {
                v += wt * self.texel([b[0] + o[0] as i64, b[1] + o[1] as i64, b[2] + o[2] as i64]);
            }
        }
        v
    }

    /// World-space gradient per unit length (the engine's: half central differences one voxel
    /// apart, divided by the voxel size), and its per-voxel magnitude.
    fn gradient(&self, p: Vec3) -> (Vec3, f32) {
        let mut g = Vec3::ZERO;
        for k in 0..3 {
            let mut e = Vec3::ZERO;
            e[k] = 1.0;
            g[k] = 0.5 * (self.sample(p + e) - self.sample(p - e));
        }
        ((self.rot * (g / self.voxel_size)), g.length())
    }
}

/// The scene's projection volumes (those `volume_accum` draws), relative to the camera.
pub struct RefProjections<'s> {
    list: Vec<Projected<'s>>,
    mode: ScalarMode,
    table: TfTable,
    window: Window,
    max_opacity: f32,
    /// Gradient shading by this light (the main directional light, else the first one).
    light: Option<GpuLight>,
}

impl<'s> RefProjections<'s> {
    pub fn new(scene: &'s Scene, settings: &RenderSettings, eye: DVec3, lights: &[GpuLight], main_light: Option<usize>) -> Self {
        let s = &settings.voxel;
        let on = s.mode == VoxelRenderMode::RayMarch && s.scalar.is_projection();
        let list: Vec<Projected> = scene
            .volumes
            .iter()
            .filter(|_| on)
            .filter_map(|v: &'s SceneVolume| match &v.data {
                VolumeData::Scalar(data) => Some(Projected {
                    dims: v.dims,
                    data,
                    origin: (v.origin - eye).as_vec3(),
                    voxel_size: v.voxel_size.as_vec3(),
                    rot: v.rotation.as_mat3(),
                    clip: s.clip.box_bounds(),
                    plane: s.clip.plane.filter(|p| p.iter().all(|x| x.is_finite()) && p[..3].iter().any(|&x| x != 0.0)),
                }),
                VolumeData::Color(_) => None,
            })
            .collect();
        let tf = effective_tf(s, None);
        let light = shading_light(lights, main_light).filter(|_| s.shading).map(|k| lights[k]);
        Self { list, mode: s.scalar, table: TfTable::from_tf(&tf), window: effective_window(s, &tf), max_opacity: s.max_opacity, light }
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    fn transfer(&self, x: f32) -> [f32; 4] {
        self.table.sample(self.window.to_tf(x))
    }

    /// `volume_accum`'s `shade` of colour `c` at `p` seen along `view_dir`.
    fn shade(&self, v: &Projected, c: Vec3, p: Vec3, view_dir: Vec3) -> Vec3 {
        let Some(l) = self.light else { return c };
        let (g, mag) = v.gradient(p);
        if mag < 1e-4 {
            return c;
        }
        let mut n = -g.normalize();
        let view = -view_dir;
        if n.dot(view) < 0.0 {
            n = -n;
        }
        let ld = -Vec3::from_slice(&l.direction[..3]).normalize();
        let intensity = l.direction[3];
        let ndl = n.dot(ld).max(0.0);
        let spec = if ndl > 0.0 { n.dot((ld + view).normalize()).max(0.0).powf(32.0) } else { 0.0 };
        let lit = c * (0.3 + 0.7 * ndl * intensity * Vec3::from_slice(&l.diffuse[..3])) + 0.3 * spec * intensity * Vec3::from_slice(&l.specular[..3]);
        c.lerp(lit, (mag / 0.02).clamp(0.0, 1.0))
    }

    /// The volumes over a background seen along `o + d t` (`d` unit) up to `t_end`: returns
    /// (transmittance, added radiance) so that the pixel is `added + transmittance * background`.
    pub fn composite(&self, o: Vec3, d: Vec3, t_end: f32) -> (f32, Vec3) {
        let (mut trans, mut added) = (1.0f32, Vec3::ZERO);
        for v in &self.list {
            let (a, c) = self.one(v, o, d, t_end);
            // Each volume is drawn over what the previous ones left (the engine's pass order).
            added = c + (1.0 - a) * added;
            trans *= 1.0 - a;
        }
        (trans, added)
    }

    fn one(&self, v: &Projected, o: Vec3, d: Vec3, t_end: f32) -> (f32, Vec3) {
        let inv = v.rot.transpose();
        let lo = inv * (o - v.origin) / v.voxel_size;
        let ld = inv * d / v.voxel_size;
        let dims = Vec3::from(v.dims.map(|x| x as f32));
        // The part of the ray inside the clip box (the whole volume by default).
        let (box_lo, box_hi) = (Vec3::from(v.clip.0) * dims, Vec3::from(v.clip.1) * dims);
        let (mut t0, mut t1) = (0.0f32, t_end);
        for k in 0..3 {
            if ld[k] == 0.0 {
                if lo[k] < box_lo[k] || lo[k] > box_hi[k] {
                    return (0.0, Vec3::ZERO);
                }
                continue;
            }
            let (a, b) = ((box_lo[k] - lo[k]) / ld[k], (box_hi[k] - lo[k]) / ld[k]);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
        if let Some(pl) = v.plane {
            let n = Vec3::new(pl[0], pl[1], pl[2]) / dims;
            let (f0, f1) = (n.dot(lo) - pl[3], n.dot(ld));
            if f1 == 0.0 {
                if f0 < 0.0 {
                    return (0.0, Vec3::ZERO);
                }
            } else if f1 > 0.0 {
                t0 = t0.max(-f0 / f1);
            } else {
                t1 = t1.min(-f0 / f1);
            }
        }
        let t1 = t1.min(t_end);
        let per_t = ld.length();
        if t1 <= t0 || per_t <= 0.0 {
            return (0.0, Vec3::ZERO);
        }
        let dt = 1.0 / (STEPS_PER_VOXEL * per_t);
        let n = (((t1 - t0) / dt).ceil() as usize).max(1);
        let dt = (t1 - t0) / n as f32;
        let step_vox = dt * per_t;
        let (mut a, mut c) = (0.0f32, Vec3::ZERO);
        let (mut vmax, mut vmin, mut vsum) = (f32::NEG_INFINITY, f32::INFINITY, 0.0f32);
        for i in 0..n {
            let p = lo + ld * (t0 + (i as f32 + 0.5) * dt);
            let x = v.sample(p);
            match self.mode {
                ScalarMode::Accumulate | ScalarMode::Iso => {
                    let tf = self.transfer(x);
                    let kappa = -(1.0 - (tf[3] * self.max_opacity).clamp(0.0, 0.999)).ln();
                    let alpha = 1.0 - (-kappa * step_vox).exp();
                    if alpha > 0.0 {
                        let rgb = self.shade(v, Vec3::new(tf[0], tf[1], tf[2]), p, d);
                        c += (1.0 - a) * alpha * rgb;
                        a += (1.0 - a) * alpha;
                    }
                }
                _ => {
                    vmax = vmax.max(x);
                    vmin = vmin.min(x);
                    vsum += x;
                }
            }
        }
        match self.mode {
            ScalarMode::Accumulate | ScalarMode::Iso => (a, c),
            m => {
                let x = match m {
                    ScalarMode::Mip => vmax,
                    ScalarMode::MinIp => vmin,
                    _ => vsum / n as f32,
                };
                let tf = self.transfer(x);
                let a = tf[3].clamp(0.0, 1.0);
                (a, Vec3::new(tf[0], tf[1], tf[2]) * a)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slab(value: u16) -> Scene {
        // 4 voxels deep along z, 2x2 wide, unit voxels from (0, 0, -10).
        let mut scene = Scene::new("slab");
        scene.volumes.push(SceneVolume {
            name: "s".into(),
            dims: [2, 2, 4],
            origin: DVec3::new(0.0, 0.0, -10.0),
            voxel_size: DVec3::ONE,
            data: VolumeData::Scalar(vec![value; 16]),
            value_range: (0.0, 1.0),
            rotation: glam::DMat3::IDENTITY,
        });
        scene
    }

    fn accumulate() -> RenderSettings {
        let mut s = RenderSettings::default();
        s.voxel.scalar = ScalarMode::Accumulate;
        s
    }

    #[test]
    fn a_constant_slab_has_the_closed_form_opacity() {
        let s = accumulate();
        let scene = slab(65535);
        let p = RefProjections::new(&scene, &s, DVec3::ZERO, &[], None);
        let (trans, added) = p.composite(Vec3::new(1.0, 1.0, 0.0), Vec3::NEG_Z, f32::INFINITY);
        // Per-voxel opacity α = tf.a(1) · max_opacity through 4 voxels: T = (1 - α)^4.
        let tf = p.transfer(1.0);
        let alpha = (tf[3] * s.voxel.max_opacity).min(0.999);
        assert!((trans - (1.0 - alpha).powi(4)).abs() < 1e-4, "{trans} vs {}", (1.0 - alpha).powi(4));
        // Constant colour: the added radiance is (1 - T) · colour.
        assert!((added.x - (1.0 - trans) * tf[0]).abs() < 1e-4);
        // A surface half-way through the slab ends the ray there: (1 - α)^2.
        let (half, _) = p.composite(Vec3::new(1.0, 1.0, 0.0), Vec3::NEG_Z, 8.0);
        assert!((half - (1.0 - alpha).powi(2)).abs() < 1e-4, "{half}");
        // A ray beside the volume sees nothing.
        assert_eq!(p.composite(Vec3::new(5.0, 1.0, 0.0), Vec3::NEG_Z, f32::INFINITY), (1.0, Vec3::ZERO));
    }

    #[test]
    fn projections_take_the_extremes_and_the_mean() {
        let mut s = accumulate();
        let scene = slab(32768);
        s.voxel.scalar = ScalarMode::Mip;
        let p = RefProjections::new(&scene, &s, DVec3::ZERO, &[], None);
        let (t, c) = p.composite(Vec3::new(1.0, 1.0, 0.0), Vec3::NEG_Z, f32::INFINITY);
        let tf = p.transfer(32768.0 / 65535.0);
        assert!((1.0 - t - tf[3]).abs() < 1e-5 && (c.x - tf[0] * tf[3]).abs() < 1e-5);
        // Iso (first-hit) mode: nothing to project.
        s.voxel.scalar = ScalarMode::Iso;
        assert!(RefProjections::new(&scene, &s, DVec3::ZERO, &[], None).is_empty());
    }
}
