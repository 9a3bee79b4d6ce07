//! Shaders: every shader file with its source (built in or reloaded from `--shader-dir`), its
//! status, a Reload per file and an Open (the source in the user's editor, its path shown), the
//! compile errors (file:line as the compiler reports them), and Recompile All.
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
        match &m.shader_dir {
            Some(d) => ui.small(format!("sources: {}", d.display())),
            None => ui.small("built-in shaders only (no source folder; --shader-dir DIR enables reloading)"),
        };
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
                let path = m.shader_dir.as_ref().map(|d| d.join(f));
                if ui.add_enabled(path.is_some(), egui::Button::new("Reload")).on_hover_text(format!("recompile {f}")).clicked() {
                    m.actions.push(UiAction::ReloadShader(f.clone()));
                }
                if let Some(p) = path {
                    if ui.button("Open").on_hover_text(p.display().to_string()).clicked() {
                        m.actions.push(UiAction::OpenShader(p));
                    }
                }
                ui.end_row();
            }
        });
    }
}
