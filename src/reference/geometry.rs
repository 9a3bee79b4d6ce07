//! The scene's triangles for the reference renderer: every mesh instance placed relative to the
//! camera exactly as `render::extract` and `gbuffer.vert` place them (f64 world transform minus
//! the camera position, then f32; normals by the inverse transpose, tangents by the model
//! matrix), in an obvhs compressed wide BVH (CWBVH, Ylitie et al. 2017, built with PLOC).
#![deny(unsafe_code)]
use crate::scene::{AlphaMode, Scene};
use glam::{DMat3, DMat4, DVec3, Vec2, Vec3, Vec3A, Vec4};
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray, RayHit};
use obvhs::triangle::Triangle;

/// Per-triangle shading attributes (camera-relative space).
#[derive(Clone, Copy, Debug)]
pub struct TriAttr {
    pub normal: [Vec3; 3],
    pub tangent: [Vec4; 3],
    pub uv: [Vec2; 3],
    pub material: u32,
}

/// What a ray hit: triangle, distance, barycentrics (of v1, v2).
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub tri: usize,
    pub t: f32,
    pub bary: Vec2,
    /// The ray hit the triangle's back side (counter-clockwise front faces).
    pub back: bool,
}

/// Which faces a ray may hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Faces {
    /// As the G-buffer pass: back faces of single-sided materials are culled.
    CullBack,
    /// As the shadow pass (cull mode NONE) and for occlusion rays.
    Both,
}

pub struct SceneGeometry {
    bvh: CwBvh,
    pub tris: Vec<Triangle>,
    pub attrs: Vec<TriAttr>,
    /// Per material: alpha cutoff (`Mask`), `Blend` (stochastic coverage), double-sided.
    pub(crate) alpha: Vec<(AlphaKind, bool)>,
    /// Camera-relative bounds radius (for ray offsets).
    pub scale: f32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum AlphaKind {
    Opaque,
    Mask(f32),
    Blend,
}

/// obvhs' CWBVH traversal misses everything along a direction with a -0.0 component
/// (measured: straight up as (-0, 1, -0) passed through two planes that (0, 1, 0) hits), and
/// negated directions (`-light.direction`) have them; -0 + 0 = +0.
fn positive_zeros(d: Vec3) -> Vec3 {
    d + Vec3::ZERO
}

/// Möller-Trumbore with barycentrics (u for v1, v for v2); `None` outside [tmin, tmax].
fn intersect(tri: &Triangle, ray: &Ray) -> Option<(f32, Vec2, f32)> {
    let e1 = tri.v1 - tri.v0;
    let e2 = tri.v2 - tri.v0;
    let p = ray.direction.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-20 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - tri.v0;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = ray.direction.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t >= ray.tmin && t <= ray.tmax).then_some((t, Vec2::new(u, v), det))
}

impl SceneGeometry {
    /// Every instance of `scene`, relative to `eye` (the camera in use).
    pub fn build(scene: &Scene, eye: DVec3) -> Self {
        let mut tris = Vec::new();
        let mut attrs = Vec::new();
        for inst in scene.instances() {
            let Some(mesh) = scene.meshes.get(inst.mesh) else { continue };
            let rel = (DMat4::from_translation(-eye) * inst.world).as_mat4();
            let n3 = DMat3::from_mat4(inst.world).inverse().transpose();
            let nm = if n3.is_finite() { n3.as_mat3() } else { glam::Mat3::IDENTITY };
            let m3 = glam::Mat3::from_mat4(rel);
            let material = mesh.material.min(scene.materials.len().saturating_sub(1)) as u32;
            for t in mesh.indices.chunks_exact(3) {
                let vs: Vec<_> = t.iter().filter_map(|&i| mesh.vertices.get(i as usize)).collect();
                if vs.len() != 3 {
                    continue;
                }
                let p: Vec<Vec3A> = vs.iter().map(|v| Vec3A::from(rel.transform_point3(Vec3::from(v.position)))).collect();
                if !p.iter().all(|p| p.is_finite()) {
                    continue;
                }
                tris.push(Triangle { v0: p[0], v1: p[1], v2: p[2] });
                let n = |k: usize| nm * Vec3::from(vs[k].normal);
                let tg = |k: usize| {
                    let t = vs[k].tangent;
                    (m3 * Vec3::new(t[0], t[1], t[2])).extend(t[3])
                };
                attrs.push(TriAttr { normal: [n(0), n(1), n(2)], tangent: [tg(0), tg(1), tg(2)], uv: [vs[0].uv.into(), vs[1].uv.into(), vs[2].uv.into()], material });
            }
        }
        let alpha = scene
            .materials
            .iter()
            .map(|m| {
                let k = match m.alpha_mode {
                    AlphaMode::Opaque => AlphaKind::Opaque,
                    AlphaMode::Mask { cutoff } => AlphaKind::Mask(cutoff),
                    AlphaMode::Blend => AlphaKind::Blend,
                };
                (k, m.double_sided)
            })
            .collect();
        let scale = tris.iter().flat_map(|t| [t.v0, t.v1, t.v2]).map(|p| p.abs().max_element()).fold(1.0f32, f32::max);
        let bvh = if tris.is_empty() {
            CwBvh::default()
        } else {
            obvhs::cwbvh::builder::build_cwbvh_from_tris(&tris, obvhs::BvhBuildParams::medium_build(), &mut std::time::Duration::default())
        };
        Self { bvh, tris, attrs, alpha, scale }
    }

    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Geometric normal (counter-clockwise front face), unnormalised.
    pub fn face_normal(&self, tri: usize) -> Vec3 {
        let t = &self.tris[tri];
        Vec3::from((t.v1 - t.v0).cross(t.v2 - t.v0))
    }

    /// Closest hit along `origin + t dir`, t in (tmin, tmax). `coverage(tri, bary)` says whether
    /// an alpha-tested or blended surface is there (called only for such materials).
    pub fn closest(&self, origin: Vec3, dir: Vec3, tmin: f32, tmax: f32, faces: Faces, coverage: &dyn Fn(usize, Vec2) -> bool) -> Option<Hit> {
        if self.tris.is_empty() {
            return None;
        }
        let ray = Ray::new(origin.into(), positive_zeros(dir).into(), tmin, tmax);
        let mut rh = RayHit::none();
        let mut best: Option<Hit> = None;
        self.bvh.ray_traverse(ray, &mut rh, |r, id| {
            let tri = self.bvh.primitive_indices[id] as usize;
            match self.accept(tri, r, faces, coverage) {
                Some(h) => {
                    if best.map(|b| h.t < b.t).unwrap_or(true) {
                        best = Some(h);
                    }
                    h.t
                }
                None => f32::INFINITY,
            }
        });
        best
    }

    /// True when nothing blocks `origin + t dir` for t in (tmin, tmax).
    pub fn unoccluded(&self, origin: Vec3, dir: Vec3, tmin: f32, tmax: f32, coverage: &dyn Fn(usize, Vec2) -> bool) -> bool {
        if self.tris.is_empty() {
            return true;
        }
        let ray = Ray::new(origin.into(), positive_zeros(dir).into(), tmin, tmax);
        self.bvh.ray_traverse_miss(ray, |r, id| {
            let tri = self.bvh.primitive_indices[id] as usize;
            self.accept(tri, r, Faces::Both, coverage).map(|h| h.t).unwrap_or(f32::INFINITY)
        })
    }

    fn accept(&self, tri: usize, ray: &Ray, faces: Faces, coverage: &dyn Fn(usize, Vec2) -> bool) -> Option<Hit> {
        let (t, bary, det) = intersect(&self.tris[tri], ray)?;
        // det = e1 . (dir x e2) = -dir . (e1 x e2): positive when the ray meets the
        // counter-clockwise (front) side.
        let back = det < 0.0;
        let (alpha, double_sided) = self.alpha.get(self.attrs[tri].material as usize).copied().unwrap_or((AlphaKind::Opaque, false));
        if faces == Faces::CullBack && back && !double_sided {
            return None;
        }
        if alpha != AlphaKind::Opaque && !coverage(tri, bary) {
            return None;
        }
        Some(Hit { tri, t, bary, back })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{primitives, Material, Model, Node};
    use glam::DAffine3;

    /// Two 10 x 10 planes at y = 0 and y = 2 (camera at the origin of the world).
    fn stacked() -> SceneGeometry {
        let mut s = Scene::new("t");
        s.materials.push(Material::default());
        s.meshes.push(primitives::plane(10.0, 10.0, 1, 1, 1.0));
        s.nodes.push(Node::new("a", DAffine3::IDENTITY).with_meshes(vec![0]));
        s.nodes.push(Node::new("b", DAffine3::from_translation(DVec3::new(0.0, 2.0, 0.0))).with_meshes(vec![0]));
        s.models.push(Model::new("m", vec![0, 1]));
        SceneGeometry::build(&s, DVec3::ZERO)
    }

    #[test]
    fn axis_parallel_and_slanted_rays_hit_the_nearest_plane() {
        let g = stacked();
        assert_eq!(g.triangle_count(), 4);
        let all = |_: usize, _: Vec2| true;
        for dir in [Vec3::Y, Vec3::new(-0.0, 1.0, -0.0), Vec3::new(0.3, 1.0, -0.2).normalize()] {
            let h = g.closest(Vec3::new(0.5, 1.0, 0.5), dir, 0.0, f32::INFINITY, Faces::Both, &all).expect("hits the upper plane");
            assert!((h.t * dir.y - 1.0).abs() < 1e-5, "{dir}: t {}", h.t);
            assert!(h.back, "the planes face +y: from below is the back");
            assert!(!g.unoccluded(Vec3::new(0.5, 1.0, 0.5), dir, 0.0, f32::INFINITY, &all));
            assert!(g.unoccluded(Vec3::new(0.5, 1.0, 0.5), dir, 0.0, 0.5, &all), "tmax before the plane");
            // Single-sided: the back is culled for primary rays.
            assert!(g.closest(Vec3::new(0.5, 1.0, 0.5), dir, 0.0, f32::INFINITY, Faces::CullBack, &all).is_none());
        }
        let down = g.closest(Vec3::new(0.5, 1.0, 0.5), Vec3::NEG_Y, 0.0, f32::INFINITY, Faces::CullBack, &all).expect("front of the lower plane");
        assert!(!down.back && (down.t - 1.0).abs() < 1e-5);
        assert!(g.unoccluded(Vec3::new(0.5, 1.0, 0.5), Vec3::X, 0.0, f32::INFINITY, &all), "parallel to both planes");
    }
}
