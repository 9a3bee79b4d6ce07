//! The scene's voxel volumes for the reference renderer: the exact first hit of the CPU DDA
//! (`voxel::dda::raycast`, Amanatides & Woo 1987) with the solid rule, normals and albedo of
//! `volume_march.frag` — colour volumes: any alpha, the entry face's normal, the voxel's colour;
//! scalar (iso) volumes: value ≥ iso, the central-difference gradient (the flat cut's normal
//! where the ray enters through a clipped face, as the shader) and the transfer function's
//! colour at the iso value; scalar volumes are clipped by the box and plane like the march. Which volumes are
//! solid follows `frame::voxel_pass_lists`: all of them, except scalar volumes in a projection
//! mode (accumulate, MIP, MinIP, average), which the engine composites over the lit image and the
//! reference does not model yet. The ray march's own limit (`max_steps`) is not applied: this is
//! the ground truth it approximates.
#![deny(unsafe_code)]
use super::tonemap::srgb_to_linear;
use crate::render::volume_tf::{effective_tf, effective_window};
use crate::scene::transfer::TfTable;
use crate::scene::volume::{SceneVolume, VolumeData};
use crate::scene::Scene;
use crate::settings::{RenderSettings, VoxelRenderMode};
use crate::voxel::dda::{raycast, Ray};
use crate::voxel::storage::{Voxel, VoxelRead};
use glam::{DVec3, Mat3, Vec3};

/// A first hit on a voxel (camera-relative space, as the triangles).
#[derive(Clone, Copy, Debug)]
pub struct VoxelHit {
    pub t: f32,
    /// Shading normal (the gradient for scalar volumes) and the entry face's normal.
    pub n: Vec3,
    pub ng: Vec3,
    /// Linear albedo.
    pub albedo: Vec3,
    /// The hit volume's voxel edge (its smallest, world units): the unit of the first-hit
    /// depth error (`quality::first_hit`).
    pub voxel: f32,
}

struct RefVolume<'s> {
    v: &'s SceneVolume,
    /// Camera-relative position of voxel (0,0,0)'s corner.
    origin: Vec3,
    voxel_size: Vec3,
    rot: Mat3,
    /// Scalar solid threshold in 16-bit units (value ≥ it), colour: alpha > 0.
    iso16: u32,
    iso_albedo: Vec3,
    /// Scalar volumes (the ones the march clips): the kept box in voxels and the clip plane
    /// (n, w: kept where dot(n, p / dims) >= w), as `clipped_interval` in `volume.glsl`.
    clip: Option<Clip>,
}

#[derive(Clone, Copy)]
struct Clip {
    lo: Vec3,
    hi: Vec3,
    /// Whether the box is clipped on each axis (the march's flat-cut rule).
    clipped: [bool; 3],
    plane: Option<[f32; 4]>,
}

impl VoxelRead for RefVolume<'_> {
    fn dims(&self) -> [u32; 3] {
        self.v.dims
    }

    fn get(&self, p: [u32; 3]) -> Option<Voxel> {
        let i = self.index(p)?;
        match &self.v.data {
            VolumeData::Color(c) => c.get(i).filter(|c| c[3] > 0).map(|&rgba| Voxel { rgba, normal: 0 }),
            VolumeData::Scalar(s) => s.get(i).filter(|&&x| x as u32 >= self.iso16).map(|_| Voxel { rgba: [255; 4], normal: 0 }),
        }
    }

    fn memory_bytes(&self) -> usize {
        0
    }
}

/// The normalised scalar of `data` (a `dims` grid) at `p`, clamped into the grid as the GPU
/// sampler's clamp-to-edge does.
pub(super) fn clamped_scalar(dims: [u32; 3], data: &[u16], p: [i64; 3]) -> f32 {
    let c = |k: usize| p[k].clamp(0, dims[k] as i64 - 1) as usize;
    data.get((c(2) * dims[1] as usize + c(1)) * dims[0] as usize + c(0)).map_or(0.0, |&x| x as f32 / 65535.0)
}

impl RefVolume<'_> {
    fn index(&self, p: [u32; 3]) -> Option<usize> {
        let d = self.v.dims;
        (p[0] < d[0] && p[1] < d[1] && p[2] < d[2]).then(|| (p[2] as usize * d[1] as usize + p[1] as usize) * d[0] as usize + p[0] as usize)
    }

    fn scalar(&self, p: [i64; 3]) -> f32 {
        match &self.v.data {
            VolumeData::Scalar(s) => clamped_scalar(self.v.dims, s, p),
            VolumeData::Color(_) => 0.0,
        }
    }

    /// The ray (camera-relative `o + d t`) in volume space (voxel units, same `t`).
    fn local_ray(&self, o: Vec3, d: Vec3) -> Ray {
        let inv = self.rot.transpose();
        let lo = inv * (o - self.origin) / self.voxel_size;
        let ld = inv * d / self.voxel_size;
        Ray { origin: lo.to_array(), dir: ld.to_array() }
    }

    /// `[t0, t1]` of the local ray inside the clip box and on the kept side of the plane, and
    /// the local outward normal of the cut where the ray enters through a clipped face (the
    /// march keeps such a cut flat); `None` when the clip leaves nothing.
    fn clipped(&self, c: &Clip, ray: &Ray, tmin: f32, tmax: f32) -> Option<(f32, f32, Option<Vec3>)> {
        let (o, d) = (Vec3::from(ray.origin), Vec3::from(ray.dir));
        let (mut t0, mut t1, mut cut) = (tmin, tmax, None);
        for k in 0..3 {
            if d[k] == 0.0 {
                if o[k] < c.lo[k] || o[k] > c.hi[k] {
                    return None;
                }
                continue;
            }
            let (a, b) = ((c.lo[k] - o[k]) / d[k], (c.hi[k] - o[k]) / d[k]);
            if a.min(b) > t0 {
                t0 = a.min(b);
                let mut n = Vec3::ZERO;
                n[k] = if d[k] > 0.0 { -1.0 } else { 1.0 };
                cut = c.clipped[k].then_some(n);
            }
            t1 = t1.min(a.max(b));
        }
        if let Some(pl) = c.plane {
            let dims = Vec3::from(self.v.dims.map(|x| x as f32));
            let n = Vec3::new(pl[0], pl[1], pl[2]) / dims;
            let (f0, f1) = (n.dot(o) - pl[3], n.dot(d));
            if f1 == 0.0 {
                if f0 < 0.0 {
                    return None;
                }
            } else if f1 > 0.0 {
                if -f0 / f1 > t0 {
                    t0 = -f0 / f1;
                    cut = Some(-(n / self.voxel_size).normalize_or(Vec3::Y));
                }
            } else {
                t1 = t1.min(-f0 / f1);
            }
        }
        (t0 <= t1).then_some((t0, t1, cut))
    }

    fn hit(&self, o: Vec3, d: Vec3, tmin: f32, tmax: f32) -> Option<VoxelHit> {
        let ray = self.local_ray(o, d);
        let (t0, t1, cut) = match &self.clip {
            Some(c) => self.clipped(c, &ray, tmin, tmax)?,
            None => (tmin, tmax, None),
        };
        let h = raycast(self, &ray, t0, t1)?;
        // Entered through a clipped face and solid right there: the flat cut, as the march.
        if let Some(cn) = cut.filter(|_| (h.t - t0).abs() <= 1e-5 * t0.abs().max(1.0)) {
            let n = (self.rot * cn).normalize_or(Vec3::Y);
            let albedo = if matches!(self.v.data, VolumeData::Scalar(_)) { self.iso_albedo } else { Vec3::ONE };
            return Some(VoxelHit { t: h.t, n, ng: n, albedo, voxel: self.voxel_size.min_element() });
        }
        let face = Vec3::new(h.normal[0] as f32, h.normal[1] as f32, h.normal[2] as f32);
        // A ray starting inside a solid voxel: facing the ray, as the shader.
        let ng = if face == Vec3::ZERO { -d.normalize_or(Vec3::Z) } else { (self.rot * face).normalize_or(Vec3::Y) };
        let p = h.voxel.map(|x| x as i64);
        let (n, albedo) = match &self.v.data {
            VolumeData::Color(_) => {
                let c = self.get(h.voxel).map_or([255; 4], |v| v.rgba);
                let lin = |k: usize| srgb_to_linear(c[k] as f32 / 255.0);
                (ng, Vec3::new(lin(0), lin(1), lin(2)))
            }
            VolumeData::Scalar(_) => {
                let diff = |k: usize| {
                    let (mut a, mut b) = (p, p);
                    a[k] += 1;
                    b[k] -= 1;
                    (self.scalar(a) - self.scalar(b)) / self.voxel_size[k]
                };
                let g = self.rot * Vec3::new(diff(0), diff(1), diff(2));
                (if g.length() > 1e-6 { -g.normalize() } else { ng }, self.iso_albedo)
            }
        };
        Some(VoxelHit { t: h.t, n, ng, albedo, voxel: self.voxel_size.min_element() })
    }
}

/// The solid volumes of a scene, relative to the camera at `eye`.
pub struct RefVolumes<'s> {
    list: Vec<RefVolume<'s>>,
}

impl<'s> RefVolumes<'s> {
    pub fn new(scene: &'s Scene, settings: &RenderSettings, eye: DVec3) -> Self {
        let s = &settings.voxel;
        let tf = effective_tf(s, None);
        let iso_albedo = Vec3::from(TfTable::from_tf(&tf).albedo_at(s.iso, effective_window(s, &tf)));
        let solid = |v: &SceneVolume| match s.mode {
            VoxelRenderMode::Off => false,
            VoxelRenderMode::Cubes => true,
            VoxelRenderMode::RayMarch => !(matches!(v.data, VolumeData::Scalar(_)) && s.scalar.is_projection()),
        };
        let list = scene
            .volumes
            .iter()
            .filter(|v| solid(v))
            .map(|v| RefVolume {
                v,
                origin: (v.origin - eye).as_vec3(),
                voxel_size: v.voxel_size.as_vec3(),
                rot: v.rotation.as_mat3(),
                iso16: (s.iso.clamp(0.0, 1.0) * 65535.0).ceil() as u32,
                iso_albedo,
                clip: matches!(v.data, VolumeData::Scalar(_)).then(|| {
                    let (lo, hi) = s.clip.box_bounds();
                    let dims = Vec3::from(v.dims.map(|x| x as f32));
                    Clip {
                        lo: Vec3::from(lo) * dims,
                        hi: Vec3::from(hi) * dims,
                        clipped: [0, 1, 2].map(|k| lo[k] > 0.0 || hi[k] < 1.0),
                        plane: s.clip.plane.filter(|p| p.iter().all(|x| x.is_finite()) && p[..3].iter().any(|&x| x != 0.0)),
                    }
                }),
            })
            .collect();
        Self { list }
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The nearest voxel hit in `[tmin, tmax]`.
    pub fn closest(&self, o: Vec3, d: Vec3, tmin: f32, tmax: f32) -> Option<VoxelHit> {
        let mut best: Option<VoxelHit> = None;
        for v in &self.list {
            let limit = best.map_or(tmax, |b| b.t);
            if let Some(h) = v.hit(o, d, tmin, limit) {
                best = Some(h);
            }
        }
        best
    }

    pub fn unoccluded(&self, o: Vec3, d: Vec3, tmin: f32, tmax: f32) -> bool {
        // The clipped-away part casts nothing, as it draws nothing.
        self.list.iter().all(|v| v.hit(o, d, tmin, tmax).is_none())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::volume::SceneVolume;

    fn cube_scene() -> Scene {
        // A 4³ colour volume with one red voxel at (1, 2, 3), voxels of 0.5 at (10, 0, 0).
        let mut data = vec![[0u8; 4]; 64];
        data[(3 * 4 + 2) * 4 + 1] = [255, 0, 0, 255];
        let mut scene = Scene::new("t");
        scene.volumes.push(SceneVolume {
            name: "v".into(),
            dims: [4, 4, 4],
            origin: DVec3::new(10.0, 0.0, 0.0),
            voxel_size: DVec3::splat(0.5),
            data: VolumeData::Color(data),
            value_range: (0.0, 1.0),
            rotation: glam::DMat3::IDENTITY,
        });
        scene
    }

    #[test]
    fn first_hit_matches_the_voxel_box() {
        let scene = cube_scene();
        let vols = RefVolumes::new(&scene, &RenderSettings::default(), DVec3::ZERO);
        // The red voxel covers x 10.5..11, y 1..1.5, z 1.5..2. A ray along +x at its centre.
        let h = vols.closest(Vec3::new(0.0, 1.25, 1.75), Vec3::X, 0.0, f32::INFINITY).expect("hit");
        assert!((h.t - 10.5).abs() < 1e-4, "{h:?}");
        assert_eq!(h.ng, Vec3::NEG_X);
        assert!((h.albedo - Vec3::X).length() < 1e-6);
        // Beside it: a miss; and occlusion agrees with the hit.
        assert!(vols.closest(Vec3::new(0.0, 0.25, 1.75), Vec3::X, 0.0, f32::INFINITY).is_none());
        assert!(!vols.unoccluded(Vec3::new(0.0, 1.25, 1.75), Vec3::X, 0.0, 20.0));
        assert!(vols.unoccluded(Vec3::new(0.0, 1.25, 1.75), Vec3::X, 0.0, 10.4));
        // The camera moves: the same world ray from a camera at (5, 0, 0).
        let moved = RefVolumes::new(&scene, &RenderSettings::default(), DVec3::new(5.0, 0.0, 0.0));
        let h2 = moved.closest(Vec3::new(-5.0, 1.25, 1.75), Vec3::X, 0.0, f32::INFINITY).expect("hit");
        assert!((h2.t - 10.5).abs() < 1e-4);
    }

    #[test]
    fn voxels_off_means_no_solid_volume() {
        let scene = cube_scene();
        let mut s = RenderSettings::default();
        s.voxel.mode = VoxelRenderMode::Off;
        assert!(RefVolumes::new(&scene, &s, DVec3::ZERO).is_empty());
    }
}
