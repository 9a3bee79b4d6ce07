//! Shaders: every shader file with its source (built in or reloaded from `--shader-dir`), the
//! compile errors, and Recompile All.
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};
use crate::shaders::ShaderSource;

pub struct Shaders;

impl Tool for Shaders {
    fn name(&self) -> &'static str {
        "Shaders"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        if ui.button("Recompile All").clicked() {
            m.actions.push(UiAction::RecompileShaders);
        }
        for (f, e) in &m.shader_errors {
            ui.colored_label(egui::Color32::RED, format!("{f}: {e}"));
        }
        egui::Grid::new("voxen.shaders").striped(true).show(ui, |ui| {
            for (f, src) in &m.shaders {
                ui.monospace(f);
                match src {
                    ShaderSource::BuiltIn => ui.label("built-in"),
                    ShaderSource::Reloaded(_) => ui.label("reloaded"),
                };
                let failed = m.shader_errors.iter().any(|(e, _)| e == f);
                ui.label(if failed { "error" } else { "ok" });
                ui.end_row();
            }
        });
    }
}
