//! The gizmo's rotate mode (`ui::gizmo`): three rings about the world axes through the target
//! (X red, Y green, Z blue), radius a constant size on screen. Pressing on a ring grabs the
//! point where the pointer's ray meets the ring's plane; while dragging, the rotation is the
//! signed angle about the ring's axis from that point to where the ray meets the plane now, so
//! the grabbed point of the target turns with the cursor. A node gets it in its local rotation
//! (about its own origin), a light in its direction (`ui::light_helpers`).
#![deny(unsafe_code)]
use super::gizmo::{dist_to_segment, handle_length, painter, project, screen_ray, Drag, Gizmo, Pointer, AXES, GRAB};
use crate::scene::Camera;
use egui::{Pos2, Rect};
use glam::{DAffine3, DMat4, DQuat, DVec3, DVec4, Vec3};

/// Line segments per ring.
pub const SEGMENTS: usize = 48;

/// Two unit vectors spanning the plane normal to world axis `k`, with `u x v = axis`.
fn basis(k: usize) -> (DVec3, DVec3) {
    match k {
        0 => (DVec3::Y, DVec3::Z),
        1 => (DVec3::Z, DVec3::X),
        _ => (DVec3::X, DVec3::Y),
    }
}

/// The screen segments of the ring about world axis `k` centred at `o` (segments with an end
/// behind the eye are left out).
pub fn ring_at(camera: &Camera, screen: Rect, o: DVec3, k: usize) -> Vec<[Pos2; 2]> {
    let r = handle_length(camera, o);
    let (u, v) = basis(k);
    let point = |i: usize| {
        let a = i as f64 / SEGMENTS as f64 * std::f64::consts::TAU;
        project(camera, screen, o + (u * a.cos() + v * a.sin()) * r)
    };
    (0..SEGMENTS).filter_map(|i| Some([point(i)?, point(i + 1)?])).collect()
}

/// Where the ray `ro + t rd` (t > 0) meets the plane through `o` with normal `n`.
pub fn ray_plane(o: DVec3, n: DVec3, ro: DVec3, rd: DVec3) -> Option<DVec3> {
    let den = n.dot(rd);
    if den.abs() < 1e-9 {
        return None;
    }
    let t = n.dot(o - ro) / den;
    (t > 0.0 && t.is_finite()).then(|| ro + rd * t)
}

/// Signed angle (radians, right-handed about unit `axis`) from `a` to `b`, both taken into the
/// plane normal to `axis`.
pub fn angle_about(axis: DVec3, a: DVec3, b: DVec3) -> f64 {
    let (a, b) = (a - axis * a.dot(axis), b - axis * b.dot(axis));
    axis.dot(a.cross(b)).atan2(a.dot(b))
}

/// Where the ray through screen point `p` meets the plane of ring `k` centred at `o`, relative
/// to `o` (None when it misses the plane or hits the centre).
pub fn ring_vector(camera: &Camera, screen: Rect, o: DVec3, k: usize, p: Pos2) -> Option<DVec3> {
    let (ro, rd) = screen_ray(camera, screen, p)?;
    let v = ray_plane(o, AXES[k].0, ro, rd)? - o;
    (v.length_squared() > 1e-18).then_some(v)
}

/// `local` rotated by `angle` about world `axis` through the node's origin, starting from
/// local rotation `start`: the axis is taken into the parent's space (exact for parents
/// without shear) and the rotation recomposed with the local scale and translation.
pub fn rotate_local(local: DAffine3, parent: DMat4, start: DQuat, axis: DVec3, angle: f64) -> Option<DAffine3> {
    let axis_p = parent.inverse().transform_vector3(axis).try_normalize()?;
    let (s, _, t) = local.to_scale_rotation_translation();
    let r = (DQuat::from_axis_angle(axis_p, angle) * start).normalize();
    r.is_finite().then(|| DAffine3::from_scale_rotation_translation(s, r, t))
}

/// Direction `start` rotated by `angle` about world `axis` (unit length).
pub fn rotate_direction(start: Vec3, axis: DVec3, angle: f64) -> Vec3 {
    (DQuat::from_axis_angle(axis, angle) * start.as_dvec3()).normalize_or(DVec3::NEG_Y).as_vec3()
}

/// What a frame of the rotate gizmo did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotateResult {
    /// While dragging: the caller's value when the drag started, the world axis and the angle
    /// turned since.
    pub rotated: Option<(DVec4, DVec3, f64)>,
    /// The pointer is on a ring or dragging one (the press is not a pick).
    pub active: bool,
}

impl Gizmo {
    /// Draws the rings at `origin` and follows a drag on them; `value` is the caller's (handed
    /// back as it was when the drag started).
    pub fn rotate(&mut self, ctx: &egui::Context, camera: &Camera, origin: DVec3, value: DVec4) -> RotateResult {
        let screen = ctx.viewport_rect();
        let rings: Vec<Vec<[Pos2; 2]>> = (0..3).map(|k| ring_at(camera, screen, origin, k)).collect();
        let ptr = Pointer::read(ctx);
        let near = |p: Pos2| {
            let d = |k: usize| rings[k].iter().map(|[a, b]| dist_to_segment(p, *a, *b)).fold(f32::INFINITY, f32::min);
            (0..3).map(|k| (k, d(k))).filter(|(_, d)| *d <= GRAB).min_by(|a, b| a.1.total_cmp(&b.1)).map(|(k, _)| k)
        };
        if ptr.pressed && !ptr.over_ui && self.drag.is_none() {
            if let (Some(k), Some(p)) = (ptr.press.and_then(near), ptr.press) {
                if let Some(start) = ring_vector(camera, screen, origin, k, p) {
                    self.drag = Some(Drag::Ring { axis: k, start, origin, value, angle: 0.0 });
                }
            }
        }
        let mut result = RotateResult::default();
        let mut active_axis = None;
        if let Some(Drag::Ring { axis, start, origin: o, value: v, angle }) = &mut self.drag {
            active_axis = Some(*axis);
            // Edge-on, the ray may miss the plane: the last angle stays.
            if let Some(now) = ptr.pos.and_then(|p| ring_vector(camera, screen, *o, *axis, p)) {
                *angle = angle_about(AXES[*axis].0, *start, now);
            }
            result.rotated = Some((*v, AXES[*axis].0, *angle));
        }
        if !ptr.down {
            self.drag = None;
        }
        let hover = ptr.pos.filter(|_| !ptr.over_ui).and_then(near);
        let painter = painter(ctx);
        for (k, ring) in rings.iter().enumerate() {
            let lit = active_axis == Some(k) || hover == Some(k);
            let stroke = egui::Stroke::new(if lit { 4.0 } else { 2.0 }, AXES[k].1);
            for s in ring {
                painter.line_segment(*s, stroke);
            }
        }
        result.active = self.drag.is_some() || hover.is_some() || active_axis.is_some();
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn setup() -> (Camera, Rect) {
        (Camera::look_at("c", DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, 60f32.to_radians()), Rect::from_min_size(Pos2::ZERO, egui::vec2(800.0, 600.0)))
    }

    #[test]
    fn signed_angles_about_an_axis() {
        assert!((angle_about(DVec3::Z, DVec3::X, DVec3::Y) - FRAC_PI_2).abs() < 1e-12);
        assert!((angle_about(DVec3::Z, DVec3::Y, DVec3::X) + FRAC_PI_2).abs() < 1e-12);
        // Components along the axis do not count.
        assert!((angle_about(DVec3::Y, DVec3::new(1.0, 5.0, 0.0), DVec3::new(0.0, -3.0, -1.0)) - FRAC_PI_2).abs() < 1e-12);
    }

    /// A drag a quarter of the way round the Z ring (facing the camera) from its +X point to its
    /// +Y point on screen turns the node +90 degrees about Z; its scale and translation stay.
    #[test]
    fn a_quarter_turn_on_the_screen_facing_ring_rotates_ninety_degrees() {
        let (cam, screen) = setup();
        let r = handle_length(&cam, DVec3::ZERO);
        let (from, to) = (project(&cam, screen, DVec3::X * r).unwrap(), project(&cam, screen, DVec3::Y * r).unwrap());
        // On screen the +Y point is above the centre (y down) and the +X point right of it.
        assert!(to.y < 300.0 && (to.x - 400.0).abs() < 1e-3 && from.x > 400.0);
        let (a, b) = (ring_vector(&cam, screen, DVec3::ZERO, 2, from).unwrap(), ring_vector(&cam, screen, DVec3::ZERO, 2, to).unwrap());
        let angle = angle_about(DVec3::Z, a, b);
        assert!((angle - FRAC_PI_2).abs() < 1e-5, "{angle}");
        let local = DAffine3::from_scale_rotation_translation(DVec3::new(1.0, 2.0, 3.0), DQuat::IDENTITY, DVec3::new(4.0, 5.0, 6.0));
        let l = rotate_local(local, DMat4::IDENTITY, DQuat::IDENTITY, DVec3::Z, angle).unwrap();
        let (s, q, t) = l.to_scale_rotation_translation();
        assert!(q.angle_between(DQuat::from_rotation_z(FRAC_PI_2)) < 1e-5, "{q}");
        assert!((s - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-9 && (t - DVec3::new(4.0, 5.0, 6.0)).length() < 1e-9);
        // The ring's segments stay on the circle of that radius around the projected centre.
        let ring = ring_at(&cam, screen, DVec3::ZERO, 2);
        assert_eq!(ring.len(), SEGMENTS);
        let rad = (from - Pos2::new(400.0, 300.0)).length();
        assert!(ring.iter().flatten().all(|p| ((*p - Pos2::new(400.0, 300.0)).length() - rad).abs() < 1e-2));
    }

    /// Under a parent turned 90 degrees about Y (and scaled), a rotation about world X turns the
    /// node's world rotation about world X, and its origin stays.
    #[test]
    fn the_world_axis_is_taken_into_the_parents_space() {
        let parent = DMat4::from_rotation_y(FRAC_PI_2) * DMat4::from_scale(DVec3::splat(2.0));
        let local = DAffine3::from_translation(DVec3::X);
        let l = rotate_local(local, parent, DQuat::IDENTITY, DVec3::X, 0.3).unwrap();
        let world = parent * DMat4::from(l);
        let (_, q, _) = world.to_scale_rotation_translation();
        let want = DQuat::from_rotation_x(0.3) * DQuat::from_rotation_y(FRAC_PI_2);
        assert!(q.angle_between(want) < 1e-6, "{q} vs {want}");
        // The origin stays.
        assert!((world.w_axis.truncate() - parent.transform_point3(DVec3::X)).length() < 1e-12);
    }

    #[test]
    fn directions_turn_about_the_axis() {
        let d = rotate_direction(Vec3::NEG_Y, DVec3::X, FRAC_PI_2);
        assert!((d - Vec3::NEG_Z).length() < 1e-6, "{d}");
        assert!(ray_plane(DVec3::ZERO, DVec3::Z, DVec3::new(0.0, 0.0, 5.0), DVec3::X).is_none(), "parallel");
        assert!(ray_plane(DVec3::ZERO, DVec3::Z, DVec3::new(0.0, 0.0, 5.0), DVec3::Z).is_none(), "behind");
    }
}
