//! The gizmo of the selected node (and of the selected light, `ui::light_helpers`), a constant
//! size on screen, in one of four modes (`GizmoMode`; keys 1 / 2 / 3 / 4, since W, E, A, S, D, Q
//! move the camera):
//! - translate (this file): three world-axis arrows (X red, Y green, Z blue). Dragging an arrow
//!   moves the target along that world axis: it follows the point of the axis line closest to
//!   the mouse ray (so the handle stays under the cursor however the axis is foreshortened);
//! - rotate (`gizmo_rotate`): three rings about the world axes;
//! - scale (`gizmo_scale`): a handle per local axis and a uniform one at the centre;
//! - scale along the world axes (key 4): the same handles along world X, Y, Z.
//!
//! On a node, the drag is written into its local transform (decomposed translation, rotation,
//! scale, recomposed; a world-axis scale of a rotated node is a general affine local transform,
//! sheared in the node's own axes, as the world matrix it makes), live. Hand-drawn with the egui painter: transform-gizmo-egui 0.9 targets
//! egui 0.34, and its releases for egui 0.36 need rustc 1.96 (this toolchain is 1.95).
#![deny(unsafe_code)]
use super::viewport::{clip_to_screen, ndc};
use crate::scene::pick::{camera_ray, node_world};
use crate::scene::{Camera, Scene};
use egui::{Color32, Pos2, Rect};
use glam::{DAffine3, DMat4, DVec3, DVec4};

/// Arrow length (and ring radius) as a fraction of the target's distance from the eye.
pub const SIZE: f64 = 0.15;
/// How close (points) the pointer must press to a handle to grab it.
pub const GRAB: f32 = 8.0;
pub const AXES: [(DVec3, Color32); 3] =
    [(DVec3::X, Color32::from_rgb(230, 60, 60)), (DVec3::Y, Color32::from_rgb(60, 200, 60)), (DVec3::Z, Color32::from_rgb(70, 110, 240))];

/// What a drag on the gizmo changes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GizmoMode {
    #[default]
    Translate,
    Rotate,
    Scale,
    /// Scale along the world axes instead of the node's own.
    ScaleWorld,
}

impl GizmoMode {
    pub const ALL: [GizmoMode; 4] = [GizmoMode::Translate, GizmoMode::Rotate, GizmoMode::Scale, GizmoMode::ScaleWorld];

    pub fn name(self) -> &'static str {
        match self {
            GizmoMode::Translate => "translate (1)",
            GizmoMode::Rotate => "rotate (2)",
            GizmoMode::Scale => "scale (3)",
            GizmoMode::ScaleWorld => "scale, world axes (4)",
        }
    }

    /// The mode a key selects (1, 2, 3).
    pub fn from_key(k: egui::Key) -> Option<Self> {
        match k {
            egui::Key::Num1 => Some(GizmoMode::Translate),
            egui::Key::Num2 => Some(GizmoMode::Rotate),
            egui::Key::Num3 => Some(GizmoMode::Scale),
            egui::Key::Num4 => Some(GizmoMode::ScaleWorld),
            _ => None,
        }
    }
}

/// A handle being dragged, with the target and the caller's value when the drag started.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Drag {
    /// Translate arrow `axis`, grabbed at `start_t` along it.
    Arrow { axis: usize, start_t: f64, origin: DVec3, value: DVec3 },
    /// Rotation ring about world axis `axis`, grabbed where the pointer's ray met its plane
    /// (`start`, relative to the centre); `value` is opaque to the gizmo (a quaternion, a
    /// direction).
    Ring { axis: usize, start: DVec3, origin: DVec3, value: DVec4, angle: f64 },
    /// Scale handle `axis` (0..3 along `dir`, 3 uniform) grabbed at `start_t` along its line
    /// or at screen point `press`.
    Scale { axis: usize, dir: DVec3, start_t: f64, press: Pos2, origin: DVec3, value: DVec3 },
}

#[derive(Default, Debug)]
pub struct Gizmo {
    pub(super) drag: Option<Drag>,
    pub mode: GizmoMode,
    /// The node's local transform when the current world-axis scale drag started.
    scale_start: Option<DAffine3>,
}

/// What a frame of the translate gizmo did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GizmoResult {
    /// While dragging: the caller's value when the drag started and the world offset since.
    pub moved: Option<(DVec3, DVec3)>,
    /// The pointer is on a handle or dragging one (the press is not a pick).
    pub active: bool,
}

/// This frame's pointer as the gizmo sees it.
pub(super) struct Pointer {
    pub pressed: bool,
    pub down: bool,
    pub pos: Option<Pos2>,
    pub press: Option<Pos2>,
    pub over_ui: bool,
}

impl Pointer {
    pub fn read(ctx: &egui::Context) -> Self {
        let (pressed, down, pos, press) = ctx.input(|i| (i.pointer.primary_pressed(), i.pointer.primary_down(), i.pointer.latest_pos(), i.pointer.press_origin()));
        Self { pressed, down, pos, press, over_ui: ctx.is_pointer_over_egui() }
    }
}

/// Screen position of world point `w` (None behind the eye).
pub fn project(camera: &Camera, screen: Rect, w: DVec3) -> Option<Pos2> {
    let c = camera.view_proj_relative(screen.width() / screen.height().max(1.0)) * camera.relative(w).extend(1.0);
    (c.w > 1e-4).then(|| clip_to_screen(screen, c))
}

/// The camera ray through screen point `p`.
pub fn screen_ray(camera: &Camera, screen: Rect, p: Pos2) -> Option<(DVec3, DVec3)> {
    camera_ray(camera, screen.width() / screen.height().max(1.0), ndc(screen, p))
}

/// Handle size in world units at `o` (a constant size on screen).
pub fn handle_length(camera: &Camera, o: DVec3) -> f64 {
    SIZE * (o - camera.position).length().max(1e-6)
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

pub(super) fn dist_to_segment(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    (a + ab * t - p).length()
}

/// The painter the gizmos draw with (under the tool windows).
pub(super) fn painter(ctx: &egui::Context) -> egui::Painter {
    ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::new("voxen.gizmo")))
}

/// The transform of node `n`'s parent space in the world (world = parent * local).
pub fn parent_world(scene: &Scene, n: usize) -> Option<DMat4> {
    let world = node_world(scene, n)?;
    Some(world * DMat4::from(scene.nodes[n].local).inverse())
}

/// `local` with its translation moved by `world_offset` (taken into the parent's space).
pub fn translate_local(local: DAffine3, parent: DMat4, start: DVec3, world_offset: DVec3) -> Option<DAffine3> {
    let delta = parent.inverse().transform_vector3(world_offset);
    delta.is_finite().then(|| DAffine3 { translation: start + delta, ..local })
}

impl Gizmo {
    /// The arrows' screen segments at world point `o`: (axis, start, end).
    pub fn handles_at(camera: &Camera, screen: Rect, o: DVec3) -> Vec<(usize, Pos2, Pos2)> {
        let len = handle_length(camera, o);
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
        let ptr = Pointer::read(ctx);
        let near = |p: Pos2| handles.iter().map(|&(k, a, b)| (k, dist_to_segment(p, a, b))).filter(|(_, d)| *d <= GRAB).min_by(|a, b| a.1.total_cmp(&b.1)).map(|(k, _)| k);
        let ray = |p: Pos2| screen_ray(camera, screen, p);
        if ptr.pressed && !ptr.over_ui && self.drag.is_none() {
            if let (Some(k), Some(p)) = (ptr.press.and_then(near), ptr.press) {
                if let Some(t) = ray(p).and_then(|(ro, rd)| closest_on_axis(origin, AXES[k].0, ro, rd)) {
                    self.drag = Some(Drag::Arrow { axis: k, start_t: t, origin, value });
                }
            }
        }
        let mut result = GizmoResult::default();
        // Where the arrows are drawn: where this frame's drag puts the target.
        let mut at = origin;
        let mut active_axis = None;
        if let Some(Drag::Arrow { axis, start_t, origin: o, value: v }) = self.drag {
            active_axis = Some(axis);
            if let Some(t) = ptr.pos.and_then(ray).and_then(|(ro, rd)| closest_on_axis(o, AXES[axis].0, ro, rd)) {
                let offset = AXES[axis].0 * (t - start_t);
                if offset.is_finite() {
                    result.moved = Some((v, offset));
                    at = o + offset;
                }
            }
        }
        if !ptr.down {
            self.drag = None;
        }
        let hover = ptr.pos.filter(|_| !ptr.over_ui).and_then(near);
        let painter = painter(ctx);
        for (k, a, b) in Self::handles_at(camera, screen, at) {
            let lit = active_axis == Some(k) || hover == Some(k);
            painter.arrow(a, b - a, egui::Stroke::new(if lit { 4.0 } else { 2.5 }, AXES[k].1));
        }
        result.active = self.drag.is_some() || hover.is_some() || active_axis.is_some();
        result
    }

    /// The gizmo on node `n` in the current mode: a drag changes its local transform (world
    /// changes taken into the parent's space, world = parent * local). Returns whether the
    /// pointer is on it.
    pub fn interact(&mut self, ctx: &egui::Context, camera: &Camera, scene: &mut Scene, n: usize) -> bool {
        let (Some(world), Some(parent)) = (node_world(scene, n), parent_world(scene, n)) else { return false };
        let origin = world.w_axis.truncate();
        let local = scene.nodes[n].local;
        let (scale, rotation, translation) = local.to_scale_rotation_translation();
        let new_local = match self.mode {
            GizmoMode::Translate => {
                let r = self.drag(ctx, camera, origin, translation);
                let moved = r.moved.and_then(|(start, offset)| translate_local(local, parent, start, offset));
                (r.active, moved)
            }
            GizmoMode::Rotate => {
                let r = self.rotate(ctx, camera, origin, rotation.into());
                let turned = r.rotated.and_then(|(start, axis, angle)| super::gizmo_rotate::rotate_local(local, parent, glam::DQuat::from_vec4(start), axis, angle));
                (r.active, turned)
            }
            GizmoMode::Scale => {
                let axes = [world.x_axis, world.y_axis, world.z_axis].map(|a| a.truncate().normalize_or_zero());
                let r = self.scale(ctx, camera, origin, axes, scale);
                let scaled = r.scaled.and_then(|(start, factor)| super::gizmo_scale::scale_local(local, start, factor));
                (r.active, scaled)
            }
            GizmoMode::ScaleWorld => {
                let dragging = self.drag.is_some();
                let r = self.scale(ctx, camera, origin, [DVec3::X, DVec3::Y, DVec3::Z], scale);
                // The factor is relative to where the drag started: keep the local transform then.
                if !dragging && self.drag.is_some() {
                    self.scale_start = Some(local);
                }
                let scaled = r.scaled.zip(self.scale_start).and_then(|((_, factor), start)| super::gizmo_scale::scale_world(start, parent, factor));
                (r.active, scaled)
            }
        };
        if let (_, Some(l)) = new_local {
            scene.nodes[n].local = l;
        }
        new_local.0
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

    #[test]
    fn a_translation_under_a_scaled_parent_is_divided_by_its_scale() {
        let parent = DMat4::from_scale(DVec3::splat(2.0));
        let local = DAffine3::from_scale_rotation_translation(DVec3::splat(3.0), glam::DQuat::from_rotation_y(0.5), DVec3::new(1.0, 0.0, 0.0));
        let l = translate_local(local, parent, DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 4.0, 0.0)).unwrap();
        let (s, r, t) = l.to_scale_rotation_translation();
        assert!((t - DVec3::new(1.0, 2.0, 0.0)).length() < 1e-12, "{t}");
        assert!((s - DVec3::splat(3.0)).length() < 1e-9 && r.angle_between(glam::DQuat::from_rotation_y(0.5)) < 1e-6);
    }

    #[test]
    fn keys_pick_the_mode() {
        assert_eq!(GizmoMode::from_key(egui::Key::Num1), Some(GizmoMode::Translate));
        assert_eq!(GizmoMode::from_key(egui::Key::Num2), Some(GizmoMode::Rotate));
        assert_eq!(GizmoMode::from_key(egui::Key::Num3), Some(GizmoMode::Scale));
        assert_eq!(GizmoMode::from_key(egui::Key::Num4), Some(GizmoMode::ScaleWorld));
        assert_eq!(GizmoMode::from_key(egui::Key::W), None, "W moves the camera");
    }
}
