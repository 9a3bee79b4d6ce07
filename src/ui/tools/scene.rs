//! Scene: path + LOAD (asynchronous loading, as the original), Clear, the loading status, and
//! the last frame's frustum-culling stats (instances total / drawn / culled), the model / node
//! tree with each model's base transform and each node's local transform editable (translation, rotation as yaw / pitch / roll degrees, scale), live; per model the
//! original's reversible transformations (a translate / rotate / scale step about the model's
//! local origin, the world origin or a custom point, Apply; Clear undoes them all). The selected
//! node's viewport gizmo mode (translate / rotate / scale) is chosen here.
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};
use crate::scene::{Scene, TransformOrigin};
use crate::ui::gizmo::GizmoMode;
use crate::ui::widgets::vec3;
use glam::{DAffine3, DQuat, DVec3, EulerRot};
use std::path::PathBuf;

pub struct SceneTool {
    pub selected: Option<usize>,
    /// What the viewport gizmo on the selected node does (also 1 / 2 / 3 / 4 over the view).
    pub gizmo_mode: GizmoMode,
    /// The reversible step being entered: origin (0 local, 1 world, 2 custom), custom point,
    /// translation, rotation Y X Z degrees, scale.
    pub origin: usize,
    pub custom: [f64; 3],
    pub step_t: [f64; 3],
    pub step_r: [f64; 3],
    pub step_s: [f64; 3],
}

impl Default for SceneTool {
    fn default() -> Self {
        Self { selected: None, gizmo_mode: GizmoMode::Translate, origin: 0, custom: [0.0; 3], step_t: [0.0; 3], step_r: [0.0; 3], step_s: [1.0; 3] }
    }
}

impl SceneTool {
    /// The reversible-transformation block of model `mi`.
    fn reversible(&mut self, ui: &mut egui::Ui, model: &mut crate::scene::Model, mi: usize) {
        ui.label("transformation (reversible)");
        egui::ComboBox::from_id_salt(("voxen.origin", mi)).selected_text(["Local", "World", "Custom"][self.origin.min(2)]).show_ui(ui, |ui| {
            for (k, name) in ["Local", "World", "Custom"].iter().enumerate() {
                ui.selectable_value(&mut self.origin, k, *name);
            }
        });
        if self.origin == 2 {
            vec3(ui, "custom origin", &mut self.custom, 0.05);
        }
        vec3(ui, "move", &mut self.step_t, 0.05);
        vec3(ui, "rotate Y X Z (deg)", &mut self.step_r, 0.5);
        vec3(ui, "scale by", &mut self.step_s, 0.01);
        ui.horizontal(|ui| {
            if ui.button("Apply").clicked() {
                let origin = match self.origin {
                    0 => TransformOrigin::Local,
                    1 => TransformOrigin::World,
                    _ => TransformOrigin::Custom(DVec3::from_array(self.custom)),
                };
                let [y, x, z] = self.step_r.map(f64::to_radians);
                let q = DQuat::from_euler(EulerRot::YXZ, y, x, z);
                if !model.apply_transform(origin, DVec3::from_array(self.step_t), q, DVec3::from_array(self.step_s)) {
                    ui.label("refused: the step is not invertible");
                }
            }
            if ui.add_enabled(model.transform != DAffine3::IDENTITY, egui::Button::new("Clear transformations")).clicked() {
                model.clear_transform();
            }
        });
    }
}

/// Translation / rotation / scale editor of an affine transform; returns whether it changed.
pub fn transform_ui(ui: &mut egui::Ui, t: &mut DAffine3) -> bool {
    let (scale, rot, pos) = t.to_scale_rotation_translation();
    let (y, x, z) = rot.to_euler(EulerRot::YXZ);
    let mut p = pos.to_array();
    let mut r = [y.to_degrees(), x.to_degrees(), z.to_degrees()];
    let mut s = scale.to_array();
    let mut changed = vec3(ui, "translation", &mut p, 0.05);
    changed |= vec3(ui, "rotation Y X Z (deg)", &mut r, 0.5);
    changed |= vec3(ui, "scale", &mut s, 0.01);
    if changed {
        let q = DQuat::from_euler(EulerRot::YXZ, r[0].to_radians(), r[1].to_radians(), r[2].to_radians());
        *t = DAffine3::from_scale_rotation_translation(DVec3::from_array(s), q, DVec3::from_array(p));
    }
    changed
}

/// The frustum-culling line of the last frame: instances in total, drawn and culled.
pub fn culling_stats(total: usize, visible: usize) -> String {
    format!("instances: {total} total, {} drawn, {} culled (main camera frustum)", visible.min(total), total.saturating_sub(visible))
}

fn node_tree(ui: &mut egui::Ui, scene: &Scene, n: usize, depth: usize, selected: &mut Option<usize>) {
    let Some(node) = scene.nodes.get(n) else { return };
    if depth > 64 {
        return;
    }
    ui.horizontal(|ui| {
        ui.add_space(depth as f32 * 12.0);
        let label = format!("{n}: {} ({} meshes)", node.name, node.meshes.len());
        if ui.selectable_label(*selected == Some(n), label).clicked() {
            *selected = Some(n);
        }
    });
    for &c in &node.children {
        if c != n {
            node_tree(ui, scene, c, depth + 1, selected);
        }
    }
}

impl Tool for SceneTool {
    fn name(&self) -> &'static str {
        "Scene"
    }

    fn selected_node(&self) -> Option<usize> {
        self.selected
    }

    fn select_node(&mut self, node: Option<usize>) {
        self.selected = node;
    }

    fn gizmo_mode(&self) -> Option<GizmoMode> {
        Some(self.gizmo_mode)
    }

    fn set_gizmo_mode(&mut self, mode: GizmoMode) {
        self.gizmo_mode = mode;
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        ui.horizontal(|ui| {
            ui.text_edit_singleline(m.scene_path);
            if ui.button("LOAD").clicked() {
                m.actions.push(UiAction::LoadScene(PathBuf::from(m.scene_path.trim())));
            }
            if ui.button("Clear").clicked() {
                m.actions.push(UiAction::ClearScene);
            }
        });
        for s in m.status.iter().rev().take(4) {
            ui.small(s);
        }
        ui.separator();
        let s = &mut *m.scene;
        ui.label(format!("{}: {} models, {} nodes, {} volumes, {} point clouds", s.name, s.models.len(), s.nodes.len(), s.volumes.len(), s.point_clouds.len()));
        ui.label(culling_stats(m.instances, m.visible_instances));
        for mi in 0..s.models.len() {
            let title = format!("model {mi}: {}", s.models[mi].name);
            egui::CollapsingHeader::new(title).id_salt(("voxen.model", mi)).default_open(s.models.len() == 1).show(ui, |ui| {
                ui.label("base transform");
                transform_ui(ui, &mut s.models[mi].base);
                self.reversible(ui, &mut s.models[mi], mi);
                for r in s.models[mi].roots.clone() {
                    node_tree(ui, s, r, 0, &mut self.selected);
                }
            });
        }
        if let Some(n) = self.selected.filter(|&n| n < s.nodes.len()) {
            ui.separator();
            ui.label(format!("node {n}: {} (local transform)", s.nodes[n].name));
            ui.horizontal(|ui| {
                ui.label("gizmo");
                for mode in GizmoMode::ALL {
                    ui.radio_value(&mut self.gizmo_mode, mode, mode.name());
                }
            });
            transform_ui(ui, &mut s.nodes[n].local);
        }
    }
}
