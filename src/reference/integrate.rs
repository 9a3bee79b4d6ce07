//! The sampling loop: per pixel, stratified sub-pixel positions (the R2 sequence of Roberts
//! 2018 with a per-pixel Cranley-Patterson rotation), one primary ray each against the BVH,
//! then exact visibility rays to the shadowed lights, one cosine-weighted ambient-occlusion
//! ray of the SSAO radius and one cosine-weighted diffuse bounce (next-event estimation at the
//! bounce; a second one from that hit when `Reference::bounces` is 2), accumulated per pixel. Progressive: each call adds one sample to every pixel (rows
//! in parallel with rayon) and can stop between rows, so an interrupted render keeps what it has.
#![deny(unsafe_code)]
use super::geometry::{Faces, SceneGeometry};
use super::shade::{fog_color, fog_factor, shade, sky};
use super::surface::{covered, surface, Surface, Textures};
use super::volume_composite::RefProjections;
use super::volumes::{RefVolumes, VoxelHit};
use crate::gpu_types::{FrameConstants, GpuLight, SkyPush};
use crate::render::extract::extract;
use crate::scene::Scene;
use crate::settings::RenderSettings;
use glam::{Mat4, Vec2, Vec3, Vec4};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// Per-pixel sums.
#[derive(Clone, Copy, Debug, Default)]
pub struct PixelAcc {
    /// Samples taken.
    pub n: u32,
    /// Samples that hit geometry.
    pub geo: u32,
    /// Σ ambient terms (scaled later by the pixel's AO), fog applied.
    pub amb: Vec3,
    /// Σ everything else of the final image (direct, emissive, rim, fog colour, sky).
    pub rest: Vec3,
    /// Σ direct light (exact visibility), no ambient, emissive or fog.
    pub direct: Vec3,
    /// Σ one-bounce diffuse indirect light.
    pub indirect: Vec3,
    /// Σ the second diffuse bounce's light (with `Reference::bounces` 2; zero otherwise).
    pub indirect2: Vec3,
    /// Σ unoccluded AO rays.
    pub ao_vis: f32,
    /// Samples facing the shadow light (n.l > 0) and, of those, the lit ones.
    pub sun_facing: f32,
    pub sun_lit: f32,
}

pub struct Reference<'s> {
    pub scene: &'s Scene,
    pub settings: RenderSettings,
    pub width: u32,
    pub height: u32,
    pub seed: u64,
    /// Diffuse bounces of the indirect light: 1, or 2 when the settings ask the engine for two
    /// (`GiMode::VctTwoBounces`); the second costs two more rays a sample.
    pub bounces: u32,
    pub geo: SceneGeometry,
    /// The solid voxel volumes (exact DDA first hit).
    pub volumes: RefVolumes<'s>,
    /// Scalar volumes the engine accumulates over the lit image (projection modes).
    pub projections: RefProjections<'s>,
    tex: Textures,
    frame: FrameConstants,
    lights: Vec<GpuLight>,
    sun: Option<SkyPush>,
    /// Per light: the shadow strength when the engine shadows it (the shadow light and shadowed
    /// spot lights), else None.
    shadowed: Vec<Option<f32>>,
    /// The shadow (sun) light's index.
    pub sun_light: Option<usize>,
    inv_view_proj: Mat4,
}

fn hash(mut x: u64) -> u64 {
    // splitmix64 finaliser.
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

fn unit(h: u64) -> f32 {
    (h >> 40) as f32 / (1u64 << 24) as f32
}

/// A random number in [0, 1) for (pixel, sample, dimension).
fn rnd(seed: u64, pixel: u64, sample: u32, dim: u32) -> f32 {
    unit(hash(hash(hash(seed ^ pixel.wrapping_mul(0x2545_F491_4F6C_DD1D)) ^ sample as u64) ^ (dim as u64) << 32))
}

/// Cosine-weighted direction about `n` (Malley's method).
fn cosine_dir(n: Vec3, u: Vec2) -> Vec3 {
    let r = u.x.sqrt();
    let phi = std::f32::consts::TAU * u.y;
    let (t, b) = n.any_orthonormal_pair();
    (t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - u.x).max(0.0).sqrt()).normalize_or(n)
}

fn reconstruct(inv: &Mat4, uv: Vec2, depth: f32) -> Vec3 {
    let p = *inv * Vec4::new(uv.x * 2.0 - 1.0, uv.y * 2.0 - 1.0, depth, 1.0);
    p.truncate() / p.w
}

impl<'s> Reference<'s> {
    /// Everything the engine would extract for a `width`×`height` frame of `scene` with `settings`.
    pub fn new(scene: &'s Scene, settings: &RenderSettings, width: u32, height: u32, seed: u64) -> Self {
        let data = extract(scene, width, height, settings, 0, 0.0);
        let cam = crate::render::extract::camera_of(scene);
        let geo = SceneGeometry::build(scene, cam.position);
        let volumes = RefVolumes::new(scene, settings, cam.position);
        let tex = Textures::new(scene);
        let mut shadowed = vec![None; data.lights.len()];
        let mut sun_light = None;
        if let Some(sh) = &data.shadow {
            let k = sh.constants.params[0];
            let s = sh.constants.camera_offset[3];
            if s >= 0.0 && (s as usize) < shadowed.len() {
                shadowed[s as usize] = Some(k);
                sun_light = Some(s as usize);
            }
            for &i in &sh.constants.spot_lights {
                if i >= 0.0 && (i as usize) < shadowed.len() {
                    shadowed[i as usize] = Some(k);
                }
            }
        }
        let sun = if settings.sky.enabled { crate::render::passes::sky::sun(&data.lights, sun_light, &settings.sky) } else { None };
        let inv_view_proj = Mat4::from_cols_array_2d(&data.constants.inv_view_proj);
        let projections = RefProjections::new(scene, settings, cam.position, &data.lights, sun_light);
        Self { scene, settings: *settings, width, height, seed, bounces: settings.gi.mode.bounces().clamp(1, 2), geo, volumes, projections, tex, frame: data.constants, lights: data.lights, sun, shadowed, sun_light, inv_view_proj }
    }

    /// The nearest surface along `o + d t` — a triangle (BVH) or a solid voxel (DDA) — and
    /// what the G-buffer would hold there.
    /// `primary`: a camera ray (the only rays the engine's parallax mapping shifts).
    fn trace(&self, o: Vec3, d: Vec3, faces: Faces, cov: &dyn Fn(usize, Vec2) -> bool, primary: bool) -> Option<(f32, Surface)> {
        let tri = self.geo.closest(o, d, 0.0, f32::INFINITY, faces, cov);
        let limit = tri.map_or(f32::INFINITY, |h| h.t);
        if let Some(v) = self.volumes.closest(o, d, 0.0, limit) {
            return Some((v.t, voxel_surface(&v)));
        }
        let p = &self.settings.parallax;
        let parallax = if primary && p.enabled && p.scale.is_finite() { p.scale.max(0.0) } else { 0.0 };
        tri.map(|h| (h.t, surface(self.scene, &self.tex, &self.geo, &h, d, self.settings.gbuffer.use_materials, parallax)))
    }

    /// No triangle and no solid voxel in `[tmin, tmax]`.
    fn unoccluded(&self, o: Vec3, d: Vec3, tmin: f32, tmax: f32, cov: &dyn Fn(usize, Vec2) -> bool) -> bool {
        self.geo.unoccluded(o, d, tmin, tmax, cov) && self.volumes.unoccluded(o, d, tmin, tmax)
    }

    fn ray_eps(&self, p: Vec3) -> f32 {
        (1e-4 * (1.0 + p.abs().max_element())).max(self.geo.scale * 1e-5)
    }

    /// The camera ray through image position `px` (pixels, y down): origin on the near plane.
    pub fn camera_ray(&self, px: Vec2) -> (Vec3, Vec3) {
        let uv = px / Vec2::new(self.width as f32, self.height as f32);
        let o = reconstruct(&self.inv_view_proj, uv, 1.0);
        let far = reconstruct(&self.inv_view_proj, uv, 0.5);
        let d = (far - o).normalize_or(Vec3::NEG_Z);
        (o, d)
    }

    /// The first hit of the ray through the centre of pixel (x, y) (as the engine's ray march
    /// and rasterizer sample it): its distance from the eye and, where it is a voxel (exact
    /// DDA), that volume's voxel edge; None where the ray sees nothing.
    pub fn centre_hit(&self, x: u32, y: u32) -> Option<(f32, Option<f32>)> {
        let (o, d) = self.camera_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
        let cov = |tri: usize, b: Vec2| covered(self.scene, &self.tex, &self.geo, tri, b, 0.5);
        let tri = self.geo.closest(o, d, 0.0, f32::INFINITY, Faces::CullBack, &cov);
        let limit = tri.map_or(f32::INFINITY, |h| h.t);
        match self.volumes.closest(o, d, 0.0, limit) {
            Some(v) => Some(((o + d * v.t).length(), Some(v.voxel))),
            None => tri.map(|h| ((o + d * h.t).length(), None)),
        }
    }

    /// The frame's inverse view-projection (camera-relative), as the engine's.
    pub fn inv_view_proj(&self) -> Mat4 {
        self.inv_view_proj
    }

    /// Sky radiance towards `dir` (for pixels that see no geometry).
    pub fn sky(&self, dir: Vec3) -> Vec3 {
        sky(&self.frame, self.sun.as_ref(), dir)
    }

    /// Adds one sample to every pixel (sample index = each pixel's current count), stopping
    /// between rows when `cancel` is set; `row_done` is called after each row.
    pub fn add_sample(&self, acc: &mut [PixelAcc], cancel: &AtomicBool, row_done: &(dyn Fn() + Sync)) {
        let w = self.width as usize;
        acc.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
            if cancel.load(Ordering::Relaxed) {
                return;
            }
            for (x, p) in row.iter_mut().enumerate() {
                self.sample_pixel(x as u32, y as u32, p);
            }
            row_done();
        });
    }

    fn sample_pixel(&self, x: u32, y: u32, acc: &mut PixelAcc) {
        let pixel = y as u64 * self.width as u64 + x as u64;
        let s = acc.n;
        acc.n += 1;
        let r = |dim: u32| rnd(self.seed, pixel, s, dim);
        // R2 (Roberts 2018): a rank-1 lattice with good 2D stratification for any N.
        const A1: f64 = 0.754_877_666_246_692_7;
        const A2: f64 = 0.569_840_290_998_053_2;
        let jx = ((0.5 + A1 * s as f64 + unit(hash(pixel ^ self.seed.rotate_left(17))) as f64).fract()) as f32;
        let jy = ((0.5 + A2 * s as f64 + unit(hash(pixel.wrapping_add(0x51ED) ^ self.seed)) as f64).fract()) as f32;
        let (o, d) = self.camera_ray(Vec2::new(x as f32 + jx, y as f32 + jy));
        let cover_u = r(0);
        let cov = |tri: usize, b: Vec2| covered(self.scene, &self.tex, &self.geo, tri, b, cover_u);
        let Some((t, surf)) = self.trace(o, d, Faces::CullBack, &cov, true) else {
            let (trans, added) = self.projections.composite(o, d, f32::INFINITY);
            acc.rest += trans * self.sky(d) + added;
            return;
        };
        // Accumulated volumes in front of the hit: the pixel is added + trans * surface.
        let (trans, added) = self.projections.composite(o, d, t);
        acc.geo += 1;
        let pos = o + d * t;
        let eps = self.ray_eps(pos);
        let origin = pos + surf.ng * eps;
        let view = (-pos).normalize_or(-d);
        let sun = self.sun_light;
        let (mut facing, mut lit) = (0.0, 0.0);
        let shaded = shade(&self.frame, &self.lights, &surf, pos, view, |i, ld, dist| {
            let Some(k) = self.shadowed.get(i).copied().flatten() else { return 1.0 };
            let front = ld.dot(surf.ng) > 0.0;
            let visible = front && self.unoccluded(origin, ld, 0.0, if dist.is_finite() { dist - 2.0 * eps } else { f32::INFINITY }, &cov);
            // Samples lit from behind their geometric face (a normal map tilts n towards the
            // light) are dark here but not a shadow-map question: not counted in the
            // shadow-state statistics.
            if Some(i) == sun && front {
                facing += 1.0;
                lit += visible as u32 as f32;
            }
            1.0 - k * (1.0 - visible as u32 as f32)
        });
        acc.sun_facing += facing;
        acc.sun_lit += lit;
        let fog = fog_factor(&self.frame, pos);
        let finite = |v: Vec3| if v.is_finite() { v } else { Vec3::ZERO };
        acc.amb += finite(trans * shaded.ambient * (1.0 - fog));
        acc.rest += finite(trans * ((shaded.direct + shaded.emitted) * (1.0 - fog) + fog_color(&self.frame) * fog) + added);
        acc.direct += finite(shaded.direct);
        // Ambient occlusion: a hit within the SSAO radius along a cosine-weighted direction
        // about the G-buffer normal; directions below the geometric surface are occluded.
        let radius = self.settings.ssao.radius.max(1e-4);
        let ad = cosine_dir(surf.n, Vec2::new(r(1), r(2)));
        if ad.dot(surf.ng) > 0.0 && self.unoccluded(origin, ad, 0.0, radius, &cov) {
            acc.ao_vis += 1.0;
        }
        // One diffuse bounce: L = albedo_d * L_o(bounce hit) with cosine sampling (the BRDF's
        // 1/pi cancels the pdf's), L_o = direct light (same visibility rule) + emission.
        let bd = cosine_dir(surf.n, Vec2::new(r(3), r(4)));
        if bd.dot(surf.ng) > 0.0 {
            if let Some((t2, s2)) = self.trace(origin, bd, Faces::Both, &cov, false) {
                let p2 = origin + bd * t2;
                let diffuse = self.diffuse(&surf);
                acc.indirect += finite(diffuse * self.bounce_light(p2, -bd, &s2, &cov));
                // The second bounce: the same again from the first bounce's hit.
                let bd2 = cosine_dir(s2.n, Vec2::new(r(5), r(6)));
                if self.bounces >= 2 && bd2.dot(s2.ng) > 0.0 {
                    let o2 = p2 + s2.ng * self.ray_eps(p2);
                    if let Some((t3, s3)) = self.trace(o2, bd2, Faces::Both, &cov, false) {
                        acc.indirect2 += finite(diffuse * self.diffuse(&s2) * self.bounce_light(o2 + bd2 * t3, -bd2, &s3, &cov));
                    }
                }
            }
        }
    }

    /// The albedo that reflects diffuse light (PBR: the non-metallic part).
    fn diffuse(&self, s: &Surface) -> Vec3 {
        if self.frame.counts[1] == 3 {
            s.albedo * (1.0 - s.metallic)
        } else {
            s.albedo
        }
    }

    /// What a bounce hit `s` at `p` sends back along `view`: its direct light (exact visibility
    /// to the shadowed lights) plus its emission.
    fn bounce_light(&self, p: Vec3, view: Vec3, s: &Surface, cov: &dyn Fn(usize, Vec2) -> bool) -> Vec3 {
        let e = self.ray_eps(p);
        let o = p + s.ng * e;
        let sh = shade(&self.frame, &self.lights, s, p, view, |i, ld, dist| {
            let Some(k) = self.shadowed.get(i).copied().flatten() else { return 1.0 };
            let visible = ld.dot(s.ng) > 0.0 && self.unoccluded(o, ld, 0.0, if dist.is_finite() { dist - 2.0 * e } else { f32::INFINITY }, cov);
            1.0 - k * (1.0 - visible as u32 as f32)
        });
        sh.direct + s.emissive
    }
}

/// What `write_voxel_gbuffer` (shaders/include/volume.glsl) stores for a voxel: diffuse with a
/// little specular (0.1, shininess 16, roughness 0.8), no metal, no occlusion map, no emission.
fn voxel_surface(v: &VoxelHit) -> Surface {
    Surface { albedo: v.albedo.clamp(Vec3::ZERO, Vec3::ONE), spec: 0.1, shininess: 16.0, metallic: 0.0, roughness: 0.8, occlusion: 1.0, emissive: Vec3::ZERO, n: v.n, ng: v.ng }
}
