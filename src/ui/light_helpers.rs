//! Light helpers over the 3D view while the Lights tool is open: an icon per enabled light
//! (a disc in its diffuse colour at point and spot lights, with the spot's direction as a
//! line; directional lights as an arrow along their direction through the scene's centre), and
//! the gizmo on the selected light (`ui::gizmo`): its translate arrows move a point or spot
//! light's world position (or, for a light that follows the camera, its offset from the
//! camera); its rotation rings (`ui::gizmo_rotate`) turn a directional light's direction (rings
//! at the head of its arrow, the scene's centre) and, in rotate mode, a spot light's.
#![deny(unsafe_code)]
use super::gizmo::{project, Gizmo, GizmoMode};
use super::gizmo_rotate::rotate_direction;
use crate::scene::{Camera, Light, LightKind, Scene};
use egui::{Color32, Stroke};
use glam::DVec3;

/// Where a light is in the world (None: directional).
pub fn light_position(light: &Light, camera: &Camera) -> Option<DVec3> {
    match light.kind {
        LightKind::Point { position, camera_relative: true } => Some(camera.position + position),
        LightKind::Point { position, .. } | LightKind::Spot { position, .. } => Some(position),
        LightKind::Directional { .. } => None,
    }
}

fn color(l: &Light) -> Color32 {
    let c = (l.diffuse / l.diffuse.max_element().max(1.0)).clamp(glam::Vec3::ZERO, glam::Vec3::ONE) * 255.0;
    Color32::from_rgb(c.x as u8, c.y as u8, c.z as u8)
}

/// Icon radius in points.
pub const ICON: f32 = 6.0;

/// Draws every enabled light's icon.
pub fn draw_icons(ctx: &egui::Context, camera: &Camera, scene: &Scene) {
    let screen = ctx.viewport_rect();
    let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::new("voxen.lights")));
    let outline = Stroke::new(1.5, Color32::from_gray(20));
    let centre = scene.bounds().center();
    for l in scene.lights.iter().filter(|l| l.enabled) {
        let len = |o: DVec3| 0.15 * (o - camera.position).length().max(1e-6);
        match (l.kind, light_position(l, camera)) {
            (LightKind::Directional { direction }, _) => {
                let d = direction.as_dvec3();
                if let (Some(a), Some(b)) = (project(camera, screen, centre - d * len(centre)), project(camera, screen, centre)) {
                    painter.circle(a, ICON, color(l), outline);
                    painter.arrow(a, b - a, Stroke::new(2.0, color(l)));
                }
            }
            (kind, Some(p)) => {
                let Some(a) = project(camera, screen, p) else { continue };
                if let LightKind::Spot { direction, .. } = kind {
                    if let Some(b) = project(camera, screen, p + direction.as_dvec3() * len(p)) {
                        painter.line_segment([a, b], Stroke::new(2.0, color(l)));
                    }
                }
                painter.circle(a, ICON, color(l), outline);
            }
            _ => {}
        }
    }
}

/// Where light `i`'s gizmo is: a point or spot light's position, a directional light's arrow
/// head (the scene's centre).
pub fn gizmo_anchor(light: &Light, camera: &Camera, scene: &Scene) -> DVec3 {
    light_position(light, camera).unwrap_or_else(|| scene.bounds().center())
}

/// Whether light `l`'s gizmo in `mode` turns its direction (rings) rather than moving it.
pub fn turns(l: &Light, mode: GizmoMode) -> bool {
    match l.kind {
        LightKind::Directional { .. } => true,
        LightKind::Spot { .. } => mode == GizmoMode::Rotate,
        LightKind::Point { .. } => false,
    }
}

/// The gizmo on light `i`; returns whether the pointer is on it (the press is not a pick).
pub fn interact(ctx: &egui::Context, camera: &Camera, scene: &mut Scene, i: usize, gizmo: &mut Gizmo) -> bool {
    let Some(light) = scene.lights.get(i) else { return false };
    let at = gizmo_anchor(light, camera, scene);
    if turns(light, gizmo.mode) {
        let direction = match light.kind {
            LightKind::Directional { direction } | LightKind::Spot { direction, .. } => direction,
            LightKind::Point { .. } => return false,
        };
        let r = gizmo.rotate(ctx, camera, at, direction.as_dvec3().extend(0.0));
        if let Some((start, axis, angle)) = r.rotated {
            if let LightKind::Directional { direction } | LightKind::Spot { direction, .. } = &mut scene.lights[i].kind {
                *direction = rotate_direction(start.truncate().as_vec3(), axis, angle);
            }
        }
        return r.active;
    }
    let value = match light.kind {
        LightKind::Point { position, .. } | LightKind::Spot { position, .. } => position,
        LightKind::Directional { .. } => return false,
    };
    let r = gizmo.drag(ctx, camera, at, value);
    if let Some((start, offset)) = r.moved {
        if let LightKind::Point { position, .. } | LightKind::Spot { position, .. } = &mut scene.lights[i].kind {
            *position = start + offset;
        }
    }
    r.active
}
