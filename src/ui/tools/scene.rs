//! Scene: path + LOAD (asynchronous loading, as the original), Clear, the loading status, and
//! the model / node tree with each model's base transform and each node's local transform
//! editable (translation, rotation as yaw / pitch / roll degrees, scale), live.
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};
use crate::scene::Scene;
use crate::ui::widgets::vec3;
use glam::{DAffine3, DQuat, DVec3, EulerRot};
use std::path::PathBuf;

#[derive(Default)]
pub struct SceneTool {
    pub selected: Option<usize>,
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
        for mi in 0..s.models.len() {
            let title = format!("model {mi}: {}", s.models[mi].name);
            egui::CollapsingHeader::new(title).id_salt(("voxen.model", mi)).default_open(s.models.len() == 1).show(ui, |ui| {
                ui.label("base transform");
                transform_ui(ui, &mut s.models[mi].base);
                for r in s.models[mi].roots.clone() {
                    node_tree(ui, s, r, 0, &mut self.selected);
                }
            });
        }
        if let Some(n) = self.selected.filter(|&n| n < s.nodes.len()) {
            ui.separator();
            ui.label(format!("node {n}: {} (local transform)", s.nodes[n].name));
            transform_ui(ui, &mut s.nodes[n].local);
        }
    }
}
