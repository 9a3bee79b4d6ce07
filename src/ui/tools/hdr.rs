//! HDR & Color: exposure (manual, or automatic with its clamps), tone operator, colour-grading
//! LUT on/off, output curve (sRGB or pure gamma), gamma, contrast, brightness.
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::settings::{ToneOperator, ToneOutput};
use crate::ui::widgets::knob;

pub struct HdrColor;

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
        ui.checkbox(&mut s.tonemap.lut, "colour-grading LUT (identity unless loaded with --lut)");
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.tonemap.output, ToneOutput::Srgb, "sRGB output");
            ui.radio_value(&mut s.tonemap.output, ToneOutput::Gamma, "pure gamma");
        });
        knob(ui, &mut s.tonemap.gamma, "tonemap.gamma");
        knob(ui, &mut s.tonemap.contrast, "tonemap.contrast");
        knob(ui, &mut s.tonemap.brightness, "tonemap.brightness");
    }
}
