//! Materials: the list and a live editor of every parameter of the selected material
//! (Blinn-Phong colours and shininess, PBR metallic / roughness, emissive, normal / occlusion /
//! height scales, alpha, double-sided, wireframe) and its maps, each slot with its texture's
//! thumbnail (`ui::thumbnails`). An edit asks the viewer to
//! re-upload the material table (`UiAction::MaterialsChanged`); the scene is not reloaded.
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};
use crate::scene::AlphaMode;

#[derive(Default)]
pub struct Materials {
    pub selected: usize,
}

impl Tool for Materials {
    fn name(&self) -> &'static str {
        "Materials"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let generation = m.scene_generation;
        let crate::scene::Scene { textures, materials: mats, .. } = &mut *m.scene;
        if mats.is_empty() {
            ui.label("no materials (meshes use the default material)");
            return;
        }
        egui::ScrollArea::vertical().id_salt("voxen.materials.list").max_height(160.0).show(ui, |ui| {
            for (i, mat) in mats.iter().enumerate() {
                if ui.selectable_label(self.selected == i, format!("{i}: {}", mat.name)).clicked() {
                    self.selected = i;
                }
            }
        });
        ui.separator();
        let Some(mat) = mats.get_mut(self.selected) else {
            self.selected = 0;
            return;
        };
        let before = mat.clone();
        ui.heading(&mat.name);
        ui.horizontal(|ui| {
            ui.color_edit_button_rgba_unmultiplied(&mut mat.base_color);
            ui.label("base colour");
        });
        ui.add(egui::Slider::new(&mut mat.metallic, 0.0..=1.0).text("metallic"));
        ui.add(egui::Slider::new(&mut mat.roughness, 0.0..=1.0).text("roughness"));
        for (label, c) in [("ambient", &mut mat.ambient), ("diffuse", &mut mat.diffuse), ("specular", &mut mat.specular), ("emissive", &mut mat.emissive)] {
            ui.horizontal(|ui| {
                ui.color_edit_button_rgb(c);
                ui.label(label);
            });
        }
        ui.add(egui::Slider::new(&mut mat.shininess, 1.0..=1024.0).logarithmic(true).text("shininess"));
        ui.add(egui::Slider::new(&mut mat.emissive_strength, 0.0..=100.0).logarithmic(true).text("emissive strength"));
        ui.add(egui::Slider::new(&mut mat.normal_scale, 0.0..=4.0).text("normal scale"));
        ui.add(egui::Slider::new(&mut mat.occlusion_strength, 0.0..=1.0).text("occlusion strength"));
        ui.add(egui::Slider::new(&mut mat.height_scale, 0.0..=0.2).text("height scale"));
        let mut mode = match mat.alpha_mode {
            AlphaMode::Opaque => 0,
            AlphaMode::Mask { .. } => 1,
            AlphaMode::Blend => 2,
        };
        ui.horizontal(|ui| {
            ui.radio_value(&mut mode, 0, "opaque");
            ui.radio_value(&mut mode, 1, "alpha mask");
            ui.radio_value(&mut mode, 2, "blend");
        });
        mat.alpha_mode = match (mode, mat.alpha_mode) {
            (1, AlphaMode::Mask { mut cutoff }) => {
                ui.add(egui::Slider::new(&mut cutoff, 0.0..=1.0).text("alpha cutoff"));
                AlphaMode::Mask { cutoff }
            }
            (1, _) => AlphaMode::Mask { cutoff: 0.5 },
            (2, _) => AlphaMode::Blend,
            _ => AlphaMode::Opaque,
        };
        ui.checkbox(&mut mat.double_sided, "double-sided");
        ui.checkbox(&mut mat.wireframe, "wireframe");
        ui.label("maps");
        for (slot, r) in mat.maps.iter() {
            let tex = textures.get(r.texture).and_then(|t| t.as_ref());
            let what = tex.map(|t| format!("{} {}x{}", t.name, t.width, t.height)).unwrap_or_else(|| "loading".into());
            ui.horizontal(|ui| {
                crate::ui::thumbnails::show(ui, textures, generation, r.texture, 40.0);
                ui.small(format!("{slot}: texture {} ({what}){}", r.texture, if r.srgb { " sRGB" } else { "" }));
            });
        }
        if *mat != before {
            m.actions.push(UiAction::MaterialsChanged);
        }
    }
}
