//! Picking: which node's mesh is under a screen position. The ray comes from the camera's own
//! projection (unprojected at two depths, so perspective and orthographic both work); it is
//! tested in f64 world space against each instance's world bounds (slab test) and then against
//! the triangles of the instances it enters (Möller and Trumbore 1997), closest hit wins. No
//! acceleration structure: a click is one ray, and skipping every instance whose bounds the ray
//! misses keeps even Sponza (one ray against ~260k triangles at worst) within a frame.
#![deny(unsafe_code)]
use super::camera::Camera;
use super::mesh::Aabb;
use super::{Instance, Scene};
use glam::{DVec3, Vec2, Vec4};

/// What is under the cursor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pick {
    /// The node that places the mesh (what the Scene tool selects).
    pub node: usize,
    pub mesh: usize,
    /// Distance from the ray origin along the (unit) direction.
    pub distance: f64,
    /// World position of the hit.
    pub position: DVec3,
}

/// The world-space ray through `ndc` (Vulkan convention: x right, y down, both -1..1) of
/// `camera` at `aspect`: origin and unit direction. `None` where the projection cannot be
/// inverted (a degenerate camera).
pub fn camera_ray(camera: &Camera, aspect: f32, ndc: Vec2) -> Option<(DVec3, DVec3)> {
    let inv = camera.view_proj_relative(aspect).inverse();
    // Reverse-Z: depth 1 is the near plane; 0.5 is a finite depth for both projections.
    let at = |z: f32| {
        let p = inv * Vec4::new(ndc.x, ndc.y, z, 1.0);
        (p.w.abs() > 1e-12).then(|| (p.truncate() / p.w).as_dvec3())
    };
    let (near, mid) = (at(1.0)?, at(0.5)?);
    let dir = (mid - near).normalize_or_zero();
    (dir != DVec3::ZERO && near.is_finite()).then(|| (camera.position + near, dir))
}

/// Entry distance of the ray into `b` (0 when it starts inside), `None` when it misses.
fn enter(b: &Aabb, origin: DVec3, dir: DVec3) -> Option<f64> {
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        let inv = 1.0 / dir[k];
        let (a, c) = ((b.min[k] - origin[k]) * inv, (b.max[k] - origin[k]) * inv);
        // A zero direction component gives ±inf (or NaN exactly on a face: treated as inside).
        let (lo, hi) = if a <= c { (a, c) } else { (c, a) };
        if !lo.is_nan() {
            t0 = t0.max(lo);
        }
        if !hi.is_nan() {
            t1 = t1.min(hi);
        }
    }
    (t0 <= t1).then_some(t0)
}

/// Ray / triangle distance (both faces), `None` when it misses.
fn triangle(origin: DVec3, dir: DVec3, v: [DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let s = origin - v[0];
    let u = s.dot(p) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let w = dir.dot(q) / det;
    if w < 0.0 || u + w > 1.0 {
        return None;
    }
    let t = e2.dot(q) / det;
    (t > 0.0).then_some(t)
}

/// The closest mesh surface along `origin + t * dir` (t > 0, `dir` unit length).
pub fn pick(scene: &Scene, origin: DVec3, dir: DVec3) -> Option<Pick> {
    let mut best: Option<Pick> = None;
    let mut candidates: Vec<(f64, Instance)> =
        scene.instances().into_iter().filter_map(|i| enter(&i.world_bounds, origin, dir).map(|t| (t, i))).collect();
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (entry, inst) in candidates {
        if best.is_some_and(|b| b.distance < entry) {
            break;
        }
        let Some(mesh) = scene.meshes.get(inst.mesh) else { continue };
        let world: Vec<DVec3> = mesh.vertices.iter().map(|v| inst.world.transform_point3(DVec3::from(v.position.map(f64::from)))).collect();
        for t in mesh.indices.chunks_exact(3) {
            let (Some(&a), Some(&b), Some(&c)) = (world.get(t[0] as usize), world.get(t[1] as usize), world.get(t[2] as usize)) else { continue };
            if let Some(d) = triangle(origin, dir, [a, b, c]) {
                if best.is_none_or(|b| d < b.distance) {
                    best = Some(Pick { node: inst.node, mesh: inst.mesh, distance: d, position: origin + dir * d });
                }
            }
        }
    }
    best
}

/// World bounds of everything node `n` and its descendants place (empty when they place nothing).
pub fn node_bounds(scene: &Scene, n: usize) -> Aabb {
    let mut under = vec![false; scene.nodes.len()];
    let mut stack = vec![n];
    while let Some(i) = stack.pop() {
        if i < under.len() && !under[i] {
            under[i] = true;
            stack.extend(scene.nodes[i].children.iter().copied());
        }
    }
    let mut b = Aabb::empty();
    for inst in scene.instances().into_iter().filter(|i| under.get(i.node).copied().unwrap_or(false)) {
        b = b.union(&inst.world_bounds);
    }
    b
}

/// World transform of node `n` (the first place the models' node walk reaches it).
pub fn node_world(scene: &Scene, n: usize) -> Option<glam::DMat4> {
    let mut found = None;
    let mut issues = Vec::new();
    for model in &scene.models {
        super::walk_nodes(
            &scene.nodes,
            &model.roots,
            glam::DMat4::from(model.world()),
            |i, w| {
                if i == n && found.is_none() {
                    found = Some(*w);
                }
            },
            &mut issues,
        );
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::camera::Camera;
    use crate::scene::primitives::cube;
    use crate::scene::{Material, Model, Node};
    use glam::{DAffine3, DQuat};

    /// Two unit cubes: node 1 at x = -2, node 2 at x = +2 rotated 45 degrees about y, under a
    /// root node 0; the camera at z = 10 looking at the origin.
    fn two_cubes() -> Scene {
        let mut s = Scene::new("pick");
        s.materials.push(Material::default());
        s.meshes.push(cube(1.0));
        s.nodes.push(Node::new("root", DAffine3::IDENTITY));
        s.nodes.push(Node::new("left", DAffine3::from_translation(DVec3::new(-2.0, 0.0, 0.0))).with_meshes(vec![0]));
        s.nodes.push(Node::new("right", DAffine3::from_rotation_translation(DQuat::from_rotation_y(0.785398), DVec3::new(2.0, 0.0, 0.0))).with_meshes(vec![0]));
        s.nodes[0].children = vec![1, 2];
        s.models.push(Model::new("m", vec![0]));
        s
    }

    #[test]
    fn rays_hit_the_nearest_node_and_miss_empty_space() {
        let s = two_cubes();
        let half = s.meshes[0].bounds.max.x;
        let hit = pick(&s, DVec3::new(-2.0, 0.0, 10.0), DVec3::NEG_Z).expect("left cube");
        assert_eq!(hit.node, 1);
        assert!((hit.distance - (10.0 - half)).abs() < 1e-9, "{hit:?}");
        // The rotated cube's corner faces the camera: hit at z = half * sqrt(2).
        let hit = pick(&s, DVec3::new(2.0, 0.0, 10.0), DVec3::NEG_Z).expect("right cube");
        assert_eq!(hit.node, 2);
        assert!((hit.position.z - half * 2f64.sqrt()).abs() < 1e-6, "{hit:?}");
        assert_eq!(pick(&s, DVec3::new(0.0, 0.0, 10.0), DVec3::NEG_Z), None, "between the cubes");
        // Along x from the far left: the left cube is in front of the right one.
        assert_eq!(pick(&s, DVec3::new(-10.0, 0.0, 0.0), DVec3::X).map(|p| p.node), Some(1));
        // A ray pointing away hits nothing behind it.
        assert_eq!(pick(&s, DVec3::new(-2.0, 0.0, 10.0), DVec3::Z), None);
    }

    #[test]
    fn the_camera_ray_through_the_centre_is_the_view_direction_and_corners_spread() {
        let cam = Camera::look_at("c", DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, 60f32.to_radians());
        let (o, d) = camera_ray(&cam, 1.5, Vec2::ZERO).unwrap();
        assert!((d - DVec3::NEG_Z).length() < 1e-5 && (o - DVec3::new(0.0, 0.0, 10.0)).length() < 0.2, "{o} {d}");
        // Screen-top (ndc y = -1) looks up by half the vertical field of view.
        let (_, up) = camera_ray(&cam, 1.5, Vec2::new(0.0, -1.0)).unwrap();
        assert!((up.y.atan2(-up.z) - 30f64.to_radians()).abs() < 1e-4, "{up}");
        let (_, right) = camera_ray(&cam, 1.5, Vec2::new(1.0, 0.0)).unwrap();
        assert!(right.x > 0.0 && (right.x / -right.z - 1.5 * 30f64.to_radians().tan()).abs() < 1e-4, "{right}");
        // Through the camera: the centre pixel picks the left cube when it is in front.
        let s = two_cubes();
        let cam = Camera::look_at("c", DVec3::new(-2.0, 0.0, 10.0), DVec3::new(-2.0, 0.0, 0.0), 60f32.to_radians());
        let (o, d) = camera_ray(&cam, 1.0, Vec2::ZERO).unwrap();
        assert_eq!(pick(&s, o, d).map(|p| p.node), Some(1));
    }

    #[test]
    fn node_bounds_cover_the_descendants() {
        let s = two_cubes();
        let all = node_bounds(&s, 0);
        let left = node_bounds(&s, 1);
        assert!(left.max.x < 0.0 && all.min.x <= left.min.x && all.max.x > 2.0, "{all:?} {left:?}");
    }
}
