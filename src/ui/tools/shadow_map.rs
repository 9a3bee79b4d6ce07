//! ShadowMap: the main directional light's map (auto refresh, resolution, frustum size, biases,
//! strength, PCF) and the cascades (count, split lambda, distance, resolution, blend, snap).
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::ui::widgets::knob;

pub struct ShadowMap;

impl Tool for ShadowMap {
    fn name(&self) -> &'static str {
        "ShadowMap"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let s = &mut m.settings.shadow;
        ui.checkbox(&mut s.enabled, "shadow map");
        ui.checkbox(&mut s.auto_refresh, "auto refresh (every frame)");
        knob(ui, &mut s.resolution, "shadow.resolution");
        knob(ui, &mut s.frustum_size, "shadow.frustum_size");
        knob(ui, &mut s.bias_constant, "shadow.bias_constant");
        knob(ui, &mut s.bias_slope, "shadow.bias_slope");
        knob(ui, &mut s.strength, "shadow.strength");
        knob(ui, &mut s.pcf_radius, "shadow.pcf_radius");
        ui.checkbox(&mut s.pcf_randomize, "PCF randomize");
        ui.separator();
        let c = &mut m.settings.cascades;
        ui.checkbox(&mut c.enabled, "cascaded shadow maps");
        if c.enabled {
            knob(ui, &mut c.count, "cascades.count");
            knob(ui, &mut c.lambda, "cascades.lambda");
            knob(ui, &mut c.max_distance, "cascades.max_distance");
            knob(ui, &mut c.resolution, "cascades.resolution");
            knob(ui, &mut c.blend, "cascades.blend");
            ui.checkbox(&mut c.snap, "snap to texels");
        }
        ui.small("Xray > shadow_map / cascades shows the map.");
    }
}
