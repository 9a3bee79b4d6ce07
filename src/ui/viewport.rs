//! The 3D view under the tool windows: a click on the scene (not on a window, panel or menu)
//! picks the node whose mesh is under the cursor (`scene::pick`), the selected node gets a
//! translate gizmo (`ui::gizmo`), and its world bounds are outlined over the image (projected with the camera the frame uses, clipped at the
//! eye so a box around the camera draws no wrap-around lines). The image fills the whole window,
//! so screen positions map to the camera's NDC through the window rectangle.
#![deny(unsafe_code)]
use super::gizmo::Gizmo;
use super::model::ToolModel;
use crate::scene::pick::{camera_ray, node_bounds, pick, Pick};
use crate::scene::{Aabb, Camera};
use egui::{Pos2, Rect};
use glam::{Vec2, Vec4};

/// NDC (Vulkan: y down) of a screen position in `screen`.
pub fn ndc(screen: Rect, p: Pos2) -> Vec2 {
    Vec2::new((p.x - screen.left()) / screen.width().max(1.0) * 2.0 - 1.0, (p.y - screen.top()) / screen.height().max(1.0) * 2.0 - 1.0)
}

/// Screen position of a clip-space point in front of the eye (`w > 0`), in a view filling `screen`.
pub fn clip_to_screen(screen: Rect, c: Vec4) -> Pos2 {
    let n = Vec2::new(c.x, c.y) / c.w;
    Pos2::new(screen.left() + (n.x + 1.0) * 0.5 * screen.width(), screen.top() + (n.y + 1.0) * 0.5 * screen.height())
}

/// The mesh under screen position `p` of a view filling `screen`.
pub fn pick_at(camera: &Camera, scene: &crate::scene::Scene, screen: Rect, p: Pos2) -> Option<Pick> {
    let (o, d) = camera_ray(camera, screen.width() / screen.height().max(1.0), ndc(screen, p))?;
    pick(scene, o, d)
}

/// The twelve edges of `b` (world), each as its two corners.
pub fn box_edges(b: &Aabb) -> Vec<[glam::DVec3; 2]> {
    if b.is_empty() {
        return Vec::new();
    }
    let corner = |i: usize| glam::DVec3::new(if i & 1 == 0 { b.min.x } else { b.max.x }, if i & 2 == 0 { b.min.y } else { b.max.y }, if i & 4 == 0 { b.min.z } else { b.max.z });
    let mut out = Vec::with_capacity(12);
    for a in 0..8usize {
        for bit in [1usize, 2, 4] {
            if a & bit == 0 {
                out.push([corner(a), corner(a | bit)]);
            }
        }
    }
    out
}

/// World segments on screen, each clipped to the part in front of the eye (segments wholly
/// behind it are left out).
pub fn segments_on_screen(camera: &Camera, screen: Rect, segments: &[[glam::DVec3; 2]]) -> Vec<[Pos2; 2]> {
    let vp = camera.view_proj_relative(screen.width() / screen.height().max(1.0));
    let clip = |w: glam::DVec3| vp * camera.relative(w).extend(1.0);
    const EPS: f32 = 1e-4;
    let mut out = Vec::new();
    for [a, b] in segments {
        let (mut c0, mut c1) = (clip(*a), clip(*b));
        if c0.w < EPS && c1.w < EPS {
            continue;
        }
        // Clip the edge at w = EPS (just in front of the eye).
        if c0.w < EPS {
            c0 = c0 + (c1 - c0) * ((EPS - c0.w) / (c1.w - c0.w));
        } else if c1.w < EPS {
            c1 = c1 + (c0 - c1) * ((EPS - c1.w) / (c0.w - c1.w));
        }
        let (p0, p1) = (clip_to_screen(screen, c0), clip_to_screen(screen, c1));
        if p0.is_finite() && p1.is_finite() {
            out.push([p0, p1]);
        }
    }
    out
}

/// The twelve edges of `b` on screen, each clipped to the part in front of the eye.
pub fn box_outline(camera: &Camera, screen: Rect, b: &Aabb) -> Vec<[Pos2; 2]> {
    segments_on_screen(camera, screen, &box_edges(b))
}

/// Picks on a click in the view and outlines `selected`. Returns whether a click changed the
/// selection (a click on empty space clears it).
/// `busy`: another helper (a light's gizmo) has the pointer.
pub fn interact(ctx: &egui::Context, m: &mut ToolModel, selected: &mut Option<usize>, gizmo: &mut Gizmo, busy: bool) -> bool {
    let screen = ctx.viewport_rect();
    let Some(camera) = m.scene.active_camera().cloned() else { return false };
    let mut changed = false;
    // The selected node's translate gizmo comes first: a press on an arrow is a drag, not a pick.
    let on_gizmo = busy
        || match selected.filter(|&n| n < m.scene.nodes.len()) {
            Some(n) => gizmo.interact(ctx, &camera, m.scene, n),
            None => false,
        };
    let click = ctx.input(|i| i.pointer.primary_clicked().then(|| i.pointer.interact_pos()).flatten());
    if let Some(p) = click.filter(|_| !ctx.is_pointer_over_egui() && !on_gizmo) {
        let hit = pick_at(&camera, m.scene, screen, p);
        let node = hit.map(|h| h.node);
        changed = node != *selected;
        *selected = node;
        match hit {
            Some(h) => {
                let name = m.scene.nodes.get(h.node).map(|n| n.name.as_str()).unwrap_or("?");
                m.status.push(format!("picked node {} '{name}' (mesh {}) at {:.3} m", h.node, h.mesh, h.distance));
            }
            None => m.status.push("picked nothing (selection cleared)".into()),
        }
    }
    if let Some(n) = selected.filter(|&n| n < m.scene.nodes.len()) {
        let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::new("voxen.selection")));
        let stroke = egui::Stroke::new(2.0, egui::Color32::from_rgb(255, 190, 40));
        for [a, b] in box_outline(&camera, screen, &node_bounds(m.scene, n)) {
            painter.line_segment([a, b], stroke);
        }
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn outline_of_a_box_in_view_has_twelve_edges_inside_the_screen() {
        let cam = Camera::look_at("c", DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, 60f32.to_radians());
        let screen = Rect::from_min_size(Pos2::ZERO, egui::vec2(800.0, 600.0));
        let edges = box_outline(&cam, screen, &Aabb::new(DVec3::splat(-1.0), DVec3::splat(1.0)));
        assert_eq!(edges.len(), 12);
        assert!(edges.iter().flatten().all(|p| screen.contains(*p)), "{edges:?}");
        // Symmetric about the screen centre.
        let cx = edges.iter().flatten().map(|p| p.x).sum::<f32>() / 24.0;
        assert!((cx - 400.0).abs() < 0.5, "{cx}");
        // A box around the eye: every edge is clipped in front of it, none is dropped as NaN.
        let around = box_outline(&cam, screen, &Aabb::new(DVec3::new(-1.0, -1.0, 9.0), DVec3::new(1.0, 1.0, 11.0)));
        assert!(!around.is_empty() && around.iter().flatten().all(|p| p.is_finite()));
        // A box behind the camera draws nothing.
        assert!(box_outline(&cam, screen, &Aabb::new(DVec3::new(-1.0, -1.0, 20.0), DVec3::new(1.0, 1.0, 22.0))).is_empty());
    }

    #[test]
    fn screen_positions_map_to_ndc() {
        let screen = Rect::from_min_size(Pos2::new(0.0, 0.0), egui::vec2(200.0, 100.0));
        assert_eq!(ndc(screen, Pos2::new(100.0, 50.0)), Vec2::ZERO);
        assert_eq!(ndc(screen, Pos2::new(0.0, 0.0)), Vec2::new(-1.0, -1.0));
        assert_eq!(ndc(screen, Pos2::new(200.0, 100.0)), Vec2::new(1.0, 1.0));
    }
}
