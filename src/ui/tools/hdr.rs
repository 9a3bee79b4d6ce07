//! HDR & Color: exposure (manual, or automatic with its clamps), tone operator, colour-grading
//! LUT on/off and a LUT strip loaded from a path (decoded here, shown as a preview, applied by
//! the viewer through `UiAction::LoadLut`; a bad file's error is shown and the LUT kept), output
//! curve (sRGB or pure gamma), gamma, contrast, brightness.
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};
use crate::render::post_assets::{identity_lut, load_lut, lut_to_strip};
use crate::settings::{ToneOperator, ToneOutput};
use crate::ui::widgets::knob;
use std::path::PathBuf;

#[derive(Default)]
pub struct HdrColor {
    /// The LUT file field.
    lut_path: String,
    /// The LUT in use: its name ("identity" or the file) and its strip as an egui texture.
    preview: Option<(String, egui::TextureHandle)>,
    /// Why the last Load failed (names the file).
    lut_error: Option<String>,
}

fn strip_texture(ctx: &egui::Context, lut: &[u8]) -> egui::TextureHandle {
    let strip = lut_to_strip(lut);
    let image = egui::ColorImage::from_rgba_unmultiplied([strip.width() as usize, strip.height() as usize], strip.as_raw());
    ctx.load_texture("voxen.lut.strip", image, egui::TextureOptions::NEAREST)
}

impl HdrColor {
    fn lut_ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        ui.horizontal(|ui| {
            let label = ui.label("LUT file");
            ui.text_edit_singleline(&mut self.lut_path).labelled_by(label.id);
            if ui.button("Load LUT").clicked() {
                let path = PathBuf::from(self.lut_path.trim());
                match load_lut(&path) {
                    Ok(texels) => {
                        self.preview = Some((path.display().to_string(), strip_texture(ui.ctx(), &texels)));
                        self.lut_error = None;
                        m.settings.tonemap.lut = true;
                        m.actions.push(UiAction::LoadLut { path, texels });
                    }
                    Err(e) => self.lut_error = Some(format!("{e} (previous LUT kept)")),
                }
            }
        });
        if let Some(e) = &self.lut_error {
            ui.colored_label(egui::Color32::RED, e);
        }
        let (name, strip) = self.preview.get_or_insert_with(|| ("identity".into(), strip_texture(ui.ctx(), &identity_lut())));
        ui.add(egui::Image::new(&*strip).fit_to_exact_size(egui::vec2(256.0, 16.0)).alt_text(format!("LUT strip: {name}")));
    }
}

impl Tool for HdrColor {
    fn name(&self) -> &'static str {
        "HDR & Color"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let s = &mut *m.settings;
        knob(ui, &mut s.tonemap.exposure, "tonemap.exposure");
        ui.checkbox(&mut s.auto_exposure.enabled, "auto exposure (exposure above is compensation)");
        if s.auto_exposure.enabled {
            let a = &mut s.auto_exposure;
            knob(ui, &mut a.key, "auto_exposure.key");
            knob(ui, &mut a.speed, "auto_exposure.speed");
            knob(ui, &mut a.min_exposure, "auto_exposure.min_exposure");
            knob(ui, &mut a.max_exposure, "auto_exposure.max_exposure");
        }
        egui::ComboBox::from_label("tone operator").selected_text(format!("{:?}", s.tonemap.operator)).show_ui(ui, |ui| {
            for op in [ToneOperator::Reinhard, ToneOperator::Uncharted2, ToneOperator::Aces, ToneOperator::None] {
                ui.selectable_value(&mut s.tonemap.operator, op, format!("{op:?}"));
            }
        });
        ui.checkbox(&mut s.tonemap.lut, "colour-grading LUT (identity unless loaded)");
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.tonemap.output, ToneOutput::Srgb, "sRGB output");
            ui.radio_value(&mut s.tonemap.output, ToneOutput::Gamma, "pure gamma");
        });
        knob(ui, &mut s.tonemap.gamma, "tonemap.gamma");
        knob(ui, &mut s.tonemap.contrast, "tonemap.contrast");
        knob(ui, &mut s.tonemap.brightness, "tonemap.brightness");
        ui.separator();
        self.lut_ui(ui, m);
    }
}
