//! The menu bar's Settings menu: save / load the render settings as TOML (`settings::file`)
//! and apply a quality preset.
#![deny(unsafe_code)]
use super::model::ToolModel;
use crate::settings::{file, Quality, RenderSettings};
use std::path::Path;

pub fn show(ui: &mut egui::Ui, path: &mut String, m: &mut ToolModel) {
    ui.horizontal(|ui| {
        ui.label("file");
        ui.text_edit_singleline(path);
    });
    ui.horizontal(|ui| {
        if ui.button("Save").clicked() {
            let msg = match file::save(m.settings, Path::new(path.trim())) {
                Ok(()) => format!("settings saved to {}", path.trim()),
                Err(e) => format!("error: {e}"),
            };
            m.status.push(msg);
        }
        if ui.button("Load").clicked() {
            match file::load(Path::new(path.trim())) {
                Ok(s) => {
                    *m.settings = s;
                    m.status.push(format!("settings loaded from {}", path.trim()));
                }
                Err(e) => m.status.push(format!("error: {e} (settings kept)")),
            }
        }
    });
    ui.separator();
    ui.horizontal(|ui| {
        ui.label("preset");
        for q in Quality::ALL {
            if ui.button(q.name()).clicked() {
                *m.settings = RenderSettings { view: m.settings.view, ..RenderSettings::preset(q) };
            }
        }
    });
    if let Some(last) = m.status.last() {
        ui.small(last.as_str());
    }
}
