//! Voxel edit: the brush (mode add / remove / paint, shape sphere / box, size, colour) the
//! viewer applies where a click on the view picks a voxel of the meshed world
//! (`voxel::edit::pick_cursor`), undo / redo with the edit count, and Save / Load of the world
//! as a multi-model MagicaVoxel `.vox`. The settings, their ranges and labels are
//! `voxel::edit`'s; this file only lays them out. While the tool is open (and there is a world
//! to edit), a primary press on the view (not on a window) starts a brush stroke, not a node
//! pick, and dragging with the button held paints on (one undo entry); the brush's outline is
//! drawn at the voxel under the pointer (`EditorState::preview`, which the viewer picks).
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};
use crate::voxel::edit::{BrushMode, BrushShape, BRUSH_SIZE, COLOUR_LABEL, MODE_LABEL, SHAPE_LABEL, SIZE_LABEL};

/// The tool's name (window title, menu entry, layout key).
pub const NAME: &str = "Voxel edit";

pub struct VoxelEdit;

impl Tool for VoxelEdit {
    fn name(&self) -> &'static str {
        NAME
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let e = &mut *m.voxel_edit;
        match &e.world {
            Some(w) => ui.label(format!("editing {w}")),
            None => ui.colored_label(egui::Color32::YELLOW, "nothing to edit: open a meshed world (voxen view terrain --mode meshed)"),
        };
        ui.label("click or drag on the view to apply the brush (one undo per stroke); with the mouse captured (Escape) left removes, right adds, middle paints at the screen centre; Ctrl+Z / Ctrl+Y undo / redo");
        let b = &mut e.brush;
        ui.horizontal(|ui| {
            ui.label(MODE_LABEL);
            for (mode, label) in BrushMode::ALL {
                ui.radio_value(&mut b.mode, mode, label);
            }
        });
        ui.horizontal(|ui| {
            ui.label(SHAPE_LABEL);
            for (shape, label) in BrushShape::ALL {
                ui.radio_value(&mut b.shape, shape, label);
            }
        });
        ui.add(egui::Slider::new(&mut b.size, BRUSH_SIZE).text(SIZE_LABEL));
        ui.horizontal(|ui| {
            ui.color_edit_button_srgb(&mut b.colour);
            ui.label(COLOUR_LABEL);
        });
        ui.separator();
        ui.horizontal(|ui| {
            if ui.add_enabled(e.edits > 0, egui::Button::new("Undo")).clicked() {
                m.actions.push(UiAction::UndoVoxelEdit);
            }
            if ui.add_enabled(e.redos > 0, egui::Button::new("Redo")).clicked() {
                m.actions.push(UiAction::RedoVoxelEdit);
            }
            ui.label(format!("{} edits, {} to redo", e.edits, e.redos));
        });
        ui.horizontal(|ui| {
            ui.label(".vox file");
            ui.text_edit_singleline(&mut e.path);
        });
        ui.horizontal(|ui| {
            let can = e.world.is_some() && !e.path.trim().is_empty();
            if ui.add_enabled(can, egui::Button::new("Save .vox...")).clicked() {
                m.actions.push(UiAction::SaveVox(e.path.trim().into()));
            }
            if ui.add_enabled(can, egui::Button::new("Load .vox")).clicked() {
                m.actions.push(UiAction::LoadVox(e.path.trim().into()));
            }
        });
    }
}

/// With the tool open and a world to edit: a primary press on the view (not over a window,
/// panel or menu) asks the viewer for a brush stroke at its NDC, and each move with the button
/// held for the stroke to go on there; the pointer's position is the preview's (`hover`), and
/// the preview the viewer picked for it is drawn. Returns whether the tool takes view clicks
/// this frame (then they do not pick nodes).
pub fn interact(ctx: &egui::Context, m: &mut ToolModel) -> bool {
    let e = &mut *m.voxel_edit;
    if e.world.is_none() {
        e.hover = None;
        return false;
    }
    let (pressed, down, pos, moved) = ctx.input(|i| (i.pointer.primary_pressed(), i.pointer.primary_down(), i.pointer.latest_pos(), i.pointer.delta() != egui::Vec2::ZERO));
    let screen = ctx.viewport_rect();
    let over_ui = ctx.is_pointer_over_egui();
    let at = pos.map(|p| crate::ui::viewport::ndc(screen, p)).map(|n| [n.x, n.y]);
    e.hover = at.filter(|_| !over_ui || e.stroking);
    match at {
        Some(ndc) if pressed && !over_ui => {
            e.stroking = true;
            m.actions.push(UiAction::EditVoxels { ndc, drag: false });
        }
        Some(ndc) if e.stroking && down && moved => m.actions.push(UiAction::EditVoxels { ndc, drag: true }),
        _ => {}
    }
    if !down {
        e.stroking = false;
    }
    if let (Some(camera), false) = (m.scene.active_camera(), e.preview.is_empty() || e.hover.is_none()) {
        draw_preview(ctx, camera, &e.preview, screen);
    }
    true
}

/// The brush outline (world segments) over the view.
fn draw_preview(ctx: &egui::Context, camera: &crate::scene::Camera, segments: &[[glam::DVec3; 2]], screen: egui::Rect) {
    let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::new("voxen.brush")));
    let stroke = egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 220, 60));
    for [a, b] in segments {
        if let (Some(a), Some(b)) = (crate::ui::gizmo::project(camera, screen, *a), crate::ui::gizmo::project(camera, screen, *b)) {
            painter.line_segment([a, b], stroke);
        }
    }
}
