//! The gizmo's scale modes (`ui::gizmo`): a handle along each of the node's local axes, or
//! along the world axes (a line ending in a square, in the axis colour), and a uniform handle
//! (a white square at the centre).
//! Dragging an axis handle scales along that local axis by the ratio of where the pointer's ray
//! is along the axis line now to where it was grabbed (the grabbed point follows the cursor);
//! dragging the uniform handle scales all three by `1 + (right - up) / UNIFORM_POINTS` of the
//! screen drag. Factors are kept at or above `MIN_FACTOR` (no flips, no zero scale).
#![deny(unsafe_code)]
use super::gizmo::{closest_on_axis, dist_to_segment, handle_length, painter, project, screen_ray, Drag, Gizmo, Pointer, AXES, GRAB};
use crate::scene::Camera;
use egui::{Color32, Pos2, Rect};
use glam::{DAffine3, DVec3};

/// Screen drag (points, right or up) that doubles the uniform scale.
pub const UNIFORM_POINTS: f32 = 100.0;
/// The smallest factor a drag applies.
pub const MIN_FACTOR: f64 = 0.01;
/// Half the side of the handles' squares (points).
pub const SQUARE: f32 = 5.0;

/// The axis handles' screen segments at `o` along the unit world directions `axes`: (axis,
/// start, end).
pub fn handles_at(camera: &Camera, screen: Rect, o: DVec3, axes: [DVec3; 3]) -> Vec<(usize, Pos2, Pos2)> {
    let len = handle_length(camera, o);
    (0..3).filter_map(|k| Some((k, project(camera, screen, o)?, project(camera, screen, o + axes[k] * len)?))).collect()
}

/// The factor of an axis drag grabbed at `start_t` along the axis, now at `t`.
pub fn axis_factor(start_t: f64, t: f64) -> f64 {
    if start_t.abs() < 1e-12 {
        return 1.0;
    }
    (t / start_t).max(MIN_FACTOR)
}

/// The factor of a uniform drag by `delta` points (screen, y down).
pub fn uniform_factor(delta: egui::Vec2) -> f64 {
    (1.0 + f64::from(delta.x - delta.y) / f64::from(UNIFORM_POINTS)).max(MIN_FACTOR)
}

/// `local` with its scale set to `start * factor` (per local axis), rotation and translation
/// kept.
pub fn scale_local(local: DAffine3, start: DVec3, factor: DVec3) -> Option<DAffine3> {
    let (_, r, t) = local.to_scale_rotation_translation();
    let s = start * factor;
    (s.is_finite() && s.min_element().abs() > 0.0).then(|| DAffine3::from_scale_rotation_translation(s, r, t))
}

/// The local transform that scales node world matrix `parent * start` by `factor` along the
/// world axes about the node's origin (world' = T(o) diag(factor) T(-o) world), taken back into
/// the parent's space. For a rotated node this is not a scale of its own axes: the local
/// transform gets shear, exactly as the world matrix has it. None when not invertible.
pub fn scale_world(start: DAffine3, parent: glam::DMat4, factor: DVec3) -> Option<DAffine3> {
    let world = parent * glam::DMat4::from(start);
    let o = world.w_axis.truncate();
    let step = glam::DMat4::from_translation(o) * glam::DMat4::from_scale(factor) * glam::DMat4::from_translation(-o);
    let local = DAffine3::from_mat4(parent.inverse() * step * world);
    (local.is_finite() && local.matrix3.determinant().abs() > 1e-12).then_some(local)
}

/// What a frame of the scale gizmo did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScaleResult {
    /// While dragging: the caller's scale when the drag started and the factor per axis.
    pub scaled: Option<(DVec3, DVec3)>,
    /// The pointer is on a handle or dragging one (the press is not a pick).
    pub active: bool,
}

impl Gizmo {
    /// Draws the scale handles at `origin` along `axes` (the target's local axes in the world,
    /// unit length) and follows a drag; `value` is the caller's scale.
    pub fn scale(&mut self, ctx: &egui::Context, camera: &Camera, origin: DVec3, axes: [DVec3; 3], value: DVec3) -> ScaleResult {
        let screen = ctx.viewport_rect();
        let handles = handles_at(camera, screen, origin, axes);
        let centre = project(camera, screen, origin);
        let ptr = Pointer::read(ctx);
        // The uniform square first (it sits where the three lines start).
        let near = |p: Pos2| {
            if centre.is_some_and(|c| (p - c).abs().max_elem() <= SQUARE + 2.0) {
                return Some(3);
            }
            handles.iter().map(|&(k, a, b)| (k, dist_to_segment(p, a, b))).filter(|(_, d)| *d <= GRAB).min_by(|a, b| a.1.total_cmp(&b.1)).map(|(k, _)| k)
        };
        if ptr.pressed && !ptr.over_ui && self.drag.is_none() {
            if let (Some(k), Some(p)) = (ptr.press.and_then(near), ptr.press) {
                let dir = if k < 3 { axes[k] } else { DVec3::ZERO };
                let start_t = if k < 3 { screen_ray(camera, screen, p).and_then(|(ro, rd)| closest_on_axis(origin, dir, ro, rd)) } else { Some(0.0) };
                if let Some(start_t) = start_t {
                    self.drag = Some(Drag::Scale { axis: k, dir, start_t, press: p, origin, value });
                }
            }
        }
        let mut result = ScaleResult::default();
        let mut active_axis = None;
        if let (Some(Drag::Scale { axis, dir, start_t, press, origin: o, value: v }), Some(p)) = (self.drag, ptr.pos) {
            active_axis = Some(axis);
            let factor = if axis == 3 {
                Some(DVec3::splat(uniform_factor(p - press)))
            } else {
                screen_ray(camera, screen, p).and_then(|(ro, rd)| closest_on_axis(o, dir, ro, rd)).map(|t| {
                    let mut f = DVec3::ONE;
                    f[axis] = axis_factor(start_t, t);
                    f
                })
            };
            result.scaled = factor.filter(|f| f.is_finite()).map(|f| (v, f));
        }
        if !ptr.down {
            self.drag = None;
        }
        let hover = ptr.pos.filter(|_| !ptr.over_ui).and_then(near);
        let painter = painter(ctx);
        let lit = |k: usize| active_axis == Some(k) || hover == Some(k);
        for &(k, a, b) in &handles {
            let stroke = egui::Stroke::new(if lit(k) { 4.0 } else { 2.5 }, AXES[k].1);
            painter.line_segment([a, b], stroke);
            painter.rect_filled(Rect::from_center_size(b, egui::vec2(2.0 * SQUARE, 2.0 * SQUARE)), 0.0, AXES[k].1);
        }
        if let Some(c) = centre {
            let fill = if lit(3) { Color32::YELLOW } else { Color32::WHITE };
            painter.rect_filled(Rect::from_center_size(c, egui::vec2(2.0 * SQUARE, 2.0 * SQUARE)), 0.0, fill);
        }
        result.active = self.drag.is_some() || hover.is_some() || active_axis.is_some();
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DQuat;

    /// With the camera looking down -Z at the node, the X handle lies flat on the screen: a drag
    /// from its tip outwards by the handle's own screen length doubles the X scale.
    #[test]
    fn dragging_the_x_tip_by_its_length_doubles_the_x_scale() {
        let cam = Camera::look_at("c", DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, 60f32.to_radians());
        let screen = Rect::from_min_size(Pos2::ZERO, egui::vec2(800.0, 600.0));
        let axes = [DVec3::X, DVec3::Y, DVec3::Z];
        let h = handles_at(&cam, screen, DVec3::ZERO, axes);
        let &(_, a, b) = h.iter().find(|(k, _, _)| *k == 0).unwrap();
        let t = |p: Pos2| {
            let (ro, rd) = screen_ray(&cam, screen, p).unwrap();
            closest_on_axis(DVec3::ZERO, DVec3::X, ro, rd).unwrap()
        };
        let f = axis_factor(t(b), t(b + (b - a)));
        assert!((f - 2.0).abs() < 1e-4, "{f}");
        // Back past the centre: clamped, not flipped.
        assert_eq!(axis_factor(t(b), t(a - (b - a))), MIN_FACTOR);
        let local = DAffine3::from_scale_rotation_translation(DVec3::new(1.5, 1.0, 1.0), DQuat::from_rotation_y(0.4), DVec3::new(1.0, 2.0, 3.0));
        let l = scale_local(local, DVec3::new(1.5, 1.0, 1.0), DVec3::new(f, 1.0, 1.0)).unwrap();
        let (s, r, tr) = l.to_scale_rotation_translation();
        assert!((s - DVec3::new(3.0, 1.0, 1.0)).length() < 1e-3, "{s}");
        assert!(r.angle_between(DQuat::from_rotation_y(0.4)) < 1e-6 && (tr - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-9);
    }

    /// A node turned 45° about Y under a parent scaled by 2 and moved: doubling along world X
    /// doubles the world x of every axis of its world matrix, keeps y and z and its origin.
    #[test]
    fn world_axis_scale_of_a_turned_node_under_a_scaled_parent() {
        let parent = glam::DMat4::from_scale_rotation_translation(DVec3::splat(2.0), DQuat::IDENTITY, DVec3::new(5.0, 0.0, 0.0));
        let start = DAffine3::from_scale_rotation_translation(DVec3::new(1.0, 3.0, 1.0), DQuat::from_rotation_y(std::f64::consts::FRAC_PI_4), DVec3::new(1.0, 2.0, 0.0));
        let world0 = parent * glam::DMat4::from(start);
        let l = scale_world(start, parent, DVec3::new(2.0, 1.0, 1.0)).unwrap();
        let world1 = parent * glam::DMat4::from(l);
        for k in 0..3 {
            let (a, b) = (world0.col(k).truncate(), world1.col(k).truncate());
            assert!((b - DVec3::new(2.0 * a.x, a.y, a.z)).length() < 1e-9, "axis {k}: {a} -> {b}");
        }
        assert!((world1.w_axis - world0.w_axis).length() < 1e-9, "the origin stays");
        // Local axes turned 45° in the scaled world direction: no longer orthogonal (sheared).
        assert!(world1.x_axis.truncate().dot(world1.z_axis.truncate()).abs() > 0.1);
        // The local-axis mode of the same node keeps its axes orthogonal.
        let local = scale_local(start, DVec3::new(1.0, 3.0, 1.0), DVec3::new(2.0, 1.0, 1.0)).unwrap();
        let w = parent * glam::DMat4::from(local);
        assert!(w.x_axis.truncate().dot(w.z_axis.truncate()).abs() < 1e-9);
        assert!(scale_world(start, parent, DVec3::new(0.0, 1.0, 1.0)).is_none(), "a zero factor is refused");
    }

    #[test]
    fn uniform_drag_right_or_up_grows() {
        assert_eq!(uniform_factor(egui::vec2(100.0, 0.0)), 2.0);
        assert_eq!(uniform_factor(egui::vec2(0.0, -50.0)), 1.5);
        assert_eq!(uniform_factor(egui::vec2(-50.0, 0.0)), 0.5);
        assert_eq!(uniform_factor(egui::vec2(-500.0, 0.0)), MIN_FACTOR);
    }
}
