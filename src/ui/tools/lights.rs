//! Lights: the list (select, enable), New Directional / Point (follows the camera) / Point WS /
//! Spot, Delete, and every field of the selected light (colours, intensity, attenuation,
//! direction / position, cone angles, casts shadows). The first enabled shadow-casting
//! directional light drives the shadow map. While the tool is open the view shows light icons
//! and a translate gizmo on the selected point / spot light (`ui::light_helpers`).
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::scene::{Light, LightKind};
use crate::ui::widgets::{vec3, vec3f};
use glam::{DVec3, Vec3};

#[derive(Default)]
pub struct Lights {
    pub selected: usize,
}

fn rgb(ui: &mut egui::Ui, label: &str, c: &mut Vec3) {
    ui.horizontal(|ui| {
        let mut a = c.to_array();
        if ui.color_edit_button_rgb(&mut a).changed() {
            *c = Vec3::from_array(a);
        }
        ui.label(label);
    });
}

impl Tool for Lights {
    fn name(&self) -> &'static str {
        "Lights"
    }

    fn selected_light(&self) -> Option<usize> {
        Some(self.selected)
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let lights = &mut m.scene.lights;
        let at = m.scene.cameras.get(m.scene.active_camera).map(|c| c.position + c.forward().as_dvec3() * 2.0).unwrap_or(DVec3::ZERO);
        ui.horizontal_wrapped(|ui| {
            let n = lights.len();
            let clicked = ["New Directional", "New Point", "New Point WS", "New Spot"].map(|b| ui.button(b).clicked());
            let new: Option<Light> = match clicked.iter().position(|&c| c) {
                Some(0) => Some(Light::directional(format!("directional {n}"), Vec3::new(-0.3, -1.0, -0.2), Vec3::ONE, 1.0)),
                Some(1) => Some(Light::point_camera_relative(format!("point {n}"), DVec3::new(0.0, 0.5, 0.0), Vec3::ONE, 1.0)),
                Some(2) => Some(Light::point(format!("point ws {n}"), at, Vec3::ONE, 1.0)),
                Some(_) => Some(Light::spot(format!("spot {n}"), at + DVec3::Y, Vec3::NEG_Y, 0.3, 0.5, Vec3::ONE, 2.0)),
                None => None,
            };
            if let Some(l) = new {
                lights.push(l);
                self.selected = lights.len() - 1;
            }
            if ui.add_enabled(self.selected < lights.len(), egui::Button::new("Delete")).clicked() {
                lights.remove(self.selected);
                self.selected = self.selected.saturating_sub(1);
            }
        });
        for (i, l) in lights.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                ui.checkbox(&mut l.enabled, "");
                let kind = match l.kind {
                    LightKind::Directional { .. } => "directional",
                    LightKind::Point { camera_relative: true, .. } => "point (camera)",
                    LightKind::Point { .. } => "point ws",
                    LightKind::Spot { .. } => "spot",
                };
                if ui.selectable_label(self.selected == i, format!("{i}: {} ({kind})", l.name)).clicked() {
                    self.selected = i;
                }
            });
        }
        ui.separator();
        let Some(l) = lights.get_mut(self.selected) else { return };
        ui.horizontal(|ui| {
            ui.label("name");
            ui.text_edit_singleline(&mut l.name);
        });
        match &mut l.kind {
            LightKind::Directional { direction } => {
                if vec3f(ui, "direction", direction, 0.01) {
                    *direction = direction.try_normalize().unwrap_or(Vec3::NEG_Y);
                }
            }
            LightKind::Point { position, camera_relative } => {
                let mut p = position.to_array();
                if vec3(ui, if *camera_relative { "offset from camera" } else { "position" }, &mut p, 0.05) {
                    *position = DVec3::from_array(p);
                }
                ui.checkbox(camera_relative, "follows the camera");
            }
            LightKind::Spot { position, direction, inner_cone, outer_cone } => {
                let mut p = position.to_array();
                if vec3(ui, "position", &mut p, 0.05) {
                    *position = DVec3::from_array(p);
                }
                if vec3f(ui, "direction", direction, 0.01) {
                    *direction = direction.try_normalize().unwrap_or(Vec3::NEG_Y);
                }
                let (mut inner, mut outer) = (inner_cone.to_degrees(), outer_cone.to_degrees());
                ui.add(egui::Slider::new(&mut inner, 0.0..=89.0).text("inner cone (deg)"));
                ui.add(egui::Slider::new(&mut outer, 0.0..=89.0).text("outer cone (deg)"));
                *inner_cone = inner.min(outer).to_radians();
                *outer_cone = outer.to_radians();
            }
        }
        rgb(ui, "ambient", &mut l.ambient);
        rgb(ui, "diffuse", &mut l.diffuse);
        rgb(ui, "specular", &mut l.specular);
        ui.add(egui::Slider::new(&mut l.intensity, 0.0..=100.0).logarithmic(true).text("intensity"));
        if !matches!(l.kind, LightKind::Directional { .. }) {
            ui.add(egui::Slider::new(&mut l.linear, 0.0..=2.0).text("linear attenuation"));
            ui.add(egui::Slider::new(&mut l.quadratic, 0.0..=2.0).text("quadratic attenuation"));
        }
        ui.checkbox(&mut l.casts_shadow, "casts shadows");
        ui.checkbox(&mut l.enabled, "enabled");
    }
}
