//! The translate gizmo of the selected node: three world-axis arrows (X red, Y green, Z blue)
//! from the node's origin, a constant size on screen. Dragging an arrow moves the node along
//! that world axis: the node follows the point of the axis line closest to the mouse ray (so the
//! handle stays under the cursor however the axis is foreshortened), converted into the parent's
//! space and written to the node's local translation, live. Hand-drawn with the egui painter:
//! transform-gizmo-egui 0.9 targets egui 0.34, and its releases for egui 0.36 need rustc 1.96
//! (this toolchain is 1.95).
#![deny(unsafe_code)]
use super::viewport::{clip_to_screen, ndc};
use crate::scene::pick::{camera_ray, node_world};
use crate::scene::{Camera, Scene};
use egui::{Color32, Pos2, Rect};
use glam::DVec3;

/// Arrow length as a fraction of the node's distance from the eye (a constant screen size).
const SIZE: f64 = 0.15;
/// How close (points) the pointer must press to an arrow to grab it.
const GRAB: f32 = 8.0;
pub const AXES: [(DVec3, Color32); 3] =
    [(DVec3::X, Color32::from_rgb(230, 60, 60)), (DVec3::Y, Color32::from_rgb(60, 200, 60)), (DVec3::Z, Color32::from_rgb(70, 110, 240))];

/// An arrow being dragged: its axis, where along it the drag started, the target's origin and
/// the caller's value (a local translation, a light position) then.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Drag {
    axis: usize,
    start_t: f64,
    start_origin: DVec3,
    start_value: DVec3,
}

#[derive(Default, Debug)]
pub struct Gizmo {
    drag: Option<Drag>,
}

/// What a frame of the gizmo did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GizmoResult {
    /// While dragging: the caller's value when the drag started and the world offset since.
    pub moved: Option<(DVec3, DVec3)>,
    /// The pointer is on an arrow or dragging one (the press is not a pick).
    pub active: bool,
}

/// Screen position of world point `w` (None behind the eye).
pub fn project(camera: &Camera, screen: Rect, w: DVec3) -> Option<Pos2> {
    let c = camera.view_proj_relative(screen.width() / screen.height().max(1.0)) * camera.relative(w).extend(1.0);
    (c.w > 1e-4).then(|| clip_to_screen(screen, c))
}

/// The parameter along `origin + t axis` of the point closest to the ray (None when parallel).
pub fn closest_on_axis(origin: DVec3, axis: DVec3, ray_o: DVec3, ray_d: DVec3) -> Option<f64> {
    // Two lines: minimise |origin + t axis - (ray_o + s ray_d)|.
    let w = origin - ray_o;
    let (a, b, c) = (axis.dot(axis), axis.dot(ray_d), ray_d.dot(ray_d));
    let (d, e) = (axis.dot(w), ray_d.dot(w));
    let den = a * c - b * b;
    (den.abs() > 1e-12 * a * c).then(|| (b * e - c * d) / den)
}

fn dist_to_segment(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    (a + ab * t - p).length()
}

impl Gizmo {
    /// The arrows' screen segments at world point `o`: (axis, start, end).
    pub fn handles_at(camera: &Camera, screen: Rect, o: DVec3) -> Vec<(usize, Pos2, Pos2)> {
        let len = SIZE * (o - camera.position).length().max(1e-6);
        AXES.iter().enumerate().filter_map(|(k, (axis, _))| Some((k, project(camera, screen, o)?, project(camera, screen, o + *axis * len)?))).collect()
    }

    /// The arrows of node `n` (at its world origin).
    pub fn handles(camera: &Camera, scene: &Scene, screen: Rect, n: usize) -> Vec<(usize, Pos2, Pos2)> {
        node_world(scene, n).map(|w| Self::handles_at(camera, screen, w.w_axis.truncate())).unwrap_or_default()
    }

    /// Draws the arrows at world point `origin` and follows a drag on them; `value` is what the
    /// caller moves (remembered when a drag starts and handed back with the offset).
    pub fn drag(&mut self, ctx: &egui::Context, camera: &Camera, origin: DVec3, value: DVec3) -> GizmoResult {
        let screen = ctx.viewport_rect();
        let handles = Self::handles_at(camera, screen, origin);
        let (pressed, down, pos, press) = ctx.input(|i| (i.pointer.primary_pressed(), i.pointer.primary_down(), i.pointer.latest_pos(), i.pointer.press_origin()));
        let over_ui = ctx.is_pointer_over_egui();
        let near = |p: Pos2| handles.iter().map(|&(k, a, b)| (k, dist_to_segment(p, a, b))).filter(|(_, d)| *d <= GRAB).min_by(|a, b| a.1.total_cmp(&b.1)).map(|(k, _)| k);
        let ray = |p: Pos2| camera_ray(camera, screen.width() / screen.height().max(1.0), ndc(screen, p));
        if pressed && !over_ui && self.drag.is_none() {
            if let (Some(k), Some(p)) = (press.and_then(near), press) {
                if let Some(t) = ray(p).and_then(|(ro, rd)| closest_on_axis(origin, AXES[k].0, ro, rd)) {
                    self.drag = Some(Drag { axis: k, start_t: t, start_origin: origin, start_value: value });
                }
            }
        }
        let mut result = GizmoResult::default();
        // Where the arrows are drawn: where this frame's drag puts the target.
        let mut at = origin;
        if let (Some(d), Some(p)) = (self.drag, pos) {
            if let Some(t) = ray(p).and_then(|(ro, rd)| closest_on_axis(d.start_origin, AXES[d.axis].0, ro, rd)) {
                let offset = AXES[d.axis].0 * (t - d.start_t);
                if offset.is_finite() {
                    result.moved = Some((d.start_value, offset));
                    at = d.start_origin + offset;
                }
            }
        }
        let active_axis = self.drag.map(|d| d.axis);
        if !down {
            self.drag = None;
        }
        let hover = pos.filter(|_| !over_ui).and_then(near);
        let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::new("voxen.gizmo")));
        for (k, a, b) in Self::handles_at(camera, screen, at) {
            let lit = active_axis == Some(k) || hover == Some(k);
            painter.arrow(a, b - a, egui::Stroke::new(if lit { 4.0 } else { 2.5 }, AXES[k].1));
        }
        result.active = self.drag.is_some() || hover.is_some() || active_axis.is_some();
        result
    }

    /// The gizmo on node `n`: a drag moves its local translation (world offset taken into the
    /// parent's space, world = parent * local).
    pub fn interact(&mut self, ctx: &egui::Context, camera: &Camera, scene: &mut Scene, n: usize) -> bool {
        let Some(world) = node_world(scene, n) else { return false };
        let r = self.drag(ctx, camera, world.w_axis.truncate(), scene.nodes[n].local.translation);
        if let Some((start, offset)) = r.moved {
            let parent = world * glam::DMat4::from(scene.nodes[n].local).inverse();
            let delta = parent.inverse().transform_vector3(offset);
            if delta.is_finite() {
                scene.nodes[n].local.translation = start + delta;
            }
        }
        r.active
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_on_an_axis_to_a_ray() {
        // Ray straight down through x = 3 onto the x axis at height 0.
        let t = closest_on_axis(DVec3::ZERO, DVec3::X, DVec3::new(3.0, 5.0, 0.0), DVec3::NEG_Y).unwrap();
        assert!((t - 3.0).abs() < 1e-12);
        // Skew lines: the ray passes above the axis at z = 2.
        let t = closest_on_axis(DVec3::new(1.0, 0.0, 0.0), DVec3::X, DVec3::new(-4.0, 1.0, 2.0), DVec3::new(0.0, 0.0, -1.0)).unwrap();
        assert!((t + 5.0).abs() < 1e-12, "{t}");
        assert_eq!(closest_on_axis(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::X), None, "parallel");
    }
}
