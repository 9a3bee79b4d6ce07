//! Helpers over the 3D view (egui painter lines under the tool windows), switched by the
//! settings' `helpers` toggles (Rendering and Voxelizer tools):
//! - the GPU voxelizer's volume: the renderer's grid when it has one, else where a source made
//!   now would put it (`render::gpu_voxels::planned_mapping`, cached per scene layout);
//! - the main (culling) camera's frustum while the view uses another camera: its near
//!   rectangle, a far rectangle (`frustum_far`) and the four edges between.
#![deny(unsafe_code)]
use super::model::ToolModel;
use super::viewport::{box_outline, segments_on_screen};
use crate::scene::pick::camera_ray;
use crate::scene::{Aabb, Camera, Projection, Scene};
use crate::voxel::voxelize::GridMapping;
use egui::{Color32, Pos2, Rect, Stroke};
use glam::{DVec3, Vec2};

pub const VOXELIZER_COLOR: Color32 = Color32::from_rgb(80, 220, 220);
pub const FRUSTUM_COLOR: Color32 = Color32::from_rgb(240, 110, 240);

/// World box of a voxel grid.
pub fn grid_box(g: &GridMapping) -> Aabb {
    let (lo, hi) = g.world_box();
    Aabb::new(DVec3::from(lo.map(f64::from)), DVec3::from(hi.map(f64::from)))
}

/// The voxelizer volume's box: the renderer's grid, else the planned one.
pub fn voxelizer_box(ctx: &egui::Context, grid: Option<GridMapping>, scene: &Scene, s: &crate::settings::GpuVoxelSettings) -> Option<Aabb> {
    if let Some(g) = grid {
        return Some(grid_box(&g));
    }
    // Fitting the meshes walks every vertex: done again only when the scene's instances (or
    // the camera, for the cube in front of it) or the settings change.
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    crate::render::gpu_voxels::scene_key(scene).hash(&mut h);
    (s.resolution, s.placement == crate::settings::VoxelizerPlacement::InFrontOfCamera, s.volume_size.to_bits()).hash(&mut h);
    if let Some(c) = scene.main_camera() {
        (c.position.to_array().map(f64::to_bits), c.yaw.to_bits(), c.pitch.to_bits()).hash(&mut h);
    }
    let key = h.finish();
    let id = egui::Id::new("voxen.helpers.voxelizer_plan");
    let cached: Option<(u64, Option<GridMapping>)> = ctx.data(|d| d.get_temp(id));
    let plan = match cached {
        Some((k, plan)) if k == key => plan,
        _ => {
            let plan = crate::render::gpu_voxels::planned_mapping(scene, s);
            ctx.data_mut(|d| d.insert_temp(id, (key, plan)));
            plan
        }
    };
    plan.map(|g| grid_box(&g))
}

/// Distance of the drawn far rectangle of `camera`'s frustum: an orthographic camera's far
/// plane; for a perspective one (infinite far plane) the distance to the farthest corner of
/// `bounds` (10 without bounds), at least ten times the near plane.
pub fn frustum_far(camera: &Camera, bounds: &Aabb) -> f64 {
    match camera.projection {
        Projection::Orthographic { far, .. } => f64::from(far),
        Projection::Perspective { near, .. } => {
            let far = if bounds.is_empty() { 10.0 } else { (0..8).map(|i| corner(bounds, i).distance(camera.position)).fold(0.0, f64::max) };
            far.max(10.0 * f64::from(near))
        }
    }
}

fn corner(b: &Aabb, i: usize) -> DVec3 {
    DVec3::new(if i & 1 == 0 { b.min.x } else { b.max.x }, if i & 2 == 0 { b.min.y } else { b.max.y }, if i & 4 == 0 { b.min.z } else { b.max.z })
}

/// The corners of `camera`'s frustum for a view of `aspect`: near then far (view depth
/// `far`), each in the order of NDC (-1,-1), (1,-1), (1,1), (-1,1). None for a degenerate
/// camera.
pub fn frustum_corners(camera: &Camera, aspect: f32, far: f64) -> Option<[DVec3; 8]> {
    let fwd = camera.forward().as_dvec3();
    let mut out = [DVec3::ZERO; 8];
    for (k, (x, y)) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].into_iter().enumerate() {
        let (o, d) = camera_ray(camera, aspect, Vec2::new(x, y))?;
        let along = d.dot(fwd);
        if along <= 1e-9 {
            return None;
        }
        out[k] = o;
        out[k + 4] = o + d * ((far - (o - camera.position).dot(fwd)) / along);
    }
    out.iter().all(|c| c.is_finite()).then_some(out)
}

/// The twelve edges of a frustum from its corners (`frustum_corners`).
pub fn frustum_edges(c: &[DVec3; 8]) -> Vec<[DVec3; 2]> {
    let mut e = Vec::with_capacity(12);
    for k in 0..4 {
        e.push([c[k], c[(k + 1) % 4]]);
        e.push([c[k + 4], c[(k + 1) % 4 + 4]]);
        e.push([c[k], c[k + 4]]);
    }
    e
}

/// The main camera's frustum on the screen of `view` (None when they are the same camera).
pub fn main_frustum_on_screen(scene: &Scene, view: &Camera, screen: Rect) -> Option<Vec<[Pos2; 2]>> {
    if scene.active_camera == scene.main_camera {
        return None;
    }
    let main = scene.main_camera()?;
    let aspect = screen.width() / screen.height().max(1.0);
    let corners = frustum_corners(main, aspect, frustum_far(main, &scene.bounds()))?;
    Some(segments_on_screen(view, screen, &frustum_edges(&corners)))
}

/// Draws the helpers the settings ask for.
pub fn draw(ctx: &egui::Context, m: &ToolModel) {
    let h = m.settings.helpers;
    if !h.voxelizer_volume && !h.main_camera_frustum {
        return;
    }
    let Some(view) = m.scene.active_camera() else { return };
    let screen = ctx.viewport_rect();
    let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::new("voxen.helpers")));
    if h.voxelizer_volume {
        if let Some(b) = voxelizer_box(ctx, m.voxelizer_grid, m.scene, &m.settings.gpu_voxels) {
            for s in box_outline(view, screen, &b) {
                painter.line_segment(s, Stroke::new(1.5, VOXELIZER_COLOR));
            }
        }
    }
    if h.main_camera_frustum {
        for s in main_frustum_on_screen(m.scene, view, screen).unwrap_or_default() {
            painter.line_segment(s, Stroke::new(1.5, FRUSTUM_COLOR));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view() -> (Camera, Rect) {
        (Camera::look_at("v", DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, 60f32.to_radians()), Rect::from_min_size(Pos2::ZERO, egui::vec2(800.0, 600.0)))
    }

    /// A 4^3 grid of 0.5 voxels from (-1,-1,-1) is the box [-1, 1]^3; seen from z = 10 with a
    /// 60 degree field of view its front face (z = 1, 9 away) spans x = 400 +- 400 f / (9 a)
    /// and y = 300 -+ 300 f / 9 (f = 1 / tan 30 degrees, a = 4 / 3).
    #[test]
    fn the_voxelizer_grid_box_projects_where_the_camera_puts_it() {
        let g = GridMapping { origin: [-1.0; 3], voxel_size: [0.5; 3], dims: [4; 3] };
        let b = grid_box(&g);
        assert_eq!((b.min, b.max), (DVec3::splat(-1.0), DVec3::splat(1.0)));
        let (cam, screen) = view();
        let edges = box_outline(&cam, screen, &b);
        assert_eq!(edges.len(), 12);
        let f = 1.0 / 30f32.to_radians().tan();
        let (xmax, ymin) = (400.0 + 400.0 * f / (9.0 * 4.0 / 3.0), 300.0 - 300.0 * f / 9.0);
        let pts: Vec<Pos2> = edges.iter().flatten().copied().collect();
        let max_x = pts.iter().map(|p| p.x).fold(f32::MIN, f32::max);
        let min_y = pts.iter().map(|p| p.y).fold(f32::MAX, f32::min);
        assert!((max_x - xmax).abs() < 0.05 && (min_y - ymin).abs() < 0.05, "{max_x} {min_y} vs {xmax} {ymin}");
        // The back face (11 away) is inside the front one.
        assert!(pts.iter().any(|p| (p.x - (400.0 + 400.0 * f / (11.0 * 4.0 / 3.0))).abs() < 0.05));
    }

    /// The frustum of a camera at the origin looking down -Z (60 degrees, square view), far
    /// rectangle at 10: corners at z = -10, x and y = +-10 tan 30 degrees.
    #[test]
    fn frustum_corners_of_a_known_camera() {
        let main = Camera::look_at("main", DVec3::ZERO, DVec3::NEG_Z, 60f32.to_radians());
        let c = frustum_corners(&main, 1.0, 10.0).unwrap();
        let h = 10.0 * 30f64.to_radians().tan();
        for k in 4..8 {
            assert!((c[k].z + 10.0).abs() < 1e-4 && (c[k].x.abs() - h).abs() < 1e-4 && (c[k].y.abs() - h).abs() < 1e-4, "{}", c[k]);
        }
        for k in 0..4 {
            assert!((c[k].z + 0.1).abs() < 1e-5, "near corner {}", c[k]);
        }
        assert_eq!(frustum_edges(&c).len(), 12);
        // Seen from above (y = 30, looking down at the origin), the four side edges meet near the
        // main camera's projected position.
        let above = Camera::look_at("above", DVec3::new(0.0, 30.0, 0.01), DVec3::ZERO, 60f32.to_radians());
        let screen = Rect::from_min_size(Pos2::ZERO, egui::vec2(800.0, 600.0));
        let apex = crate::ui::gizmo::project(&above, screen, DVec3::ZERO).unwrap();
        let segs = segments_on_screen(&above, screen, &frustum_edges(&c));
        assert_eq!(segs.len(), 12);
        let sides: Vec<_> = segs.iter().skip(2).step_by(3).collect();
        assert!(sides.iter().all(|s| (s[0] - apex).length() < 3.0), "{sides:?} apex {apex:?}");
        assert!(sides.iter().all(|s| (s[1] - apex).length() > 50.0));
        // An orthographic camera's far rectangle is its far plane.
        let ortho = Camera { projection: Projection::Orthographic { half_height: 2.0, near: 0.0, far: 7.0 }, ..main };
        assert_eq!(frustum_far(&ortho, &Aabb::empty()), 7.0);
        let c = frustum_corners(&ortho, 1.0, 7.0).unwrap();
        assert!((c[6] - DVec3::new(2.0, 2.0, -7.0)).length() < 1e-4 || (c[6] - DVec3::new(2.0, -2.0, -7.0)).length() < 1e-4, "{}", c[6]);
    }
}
