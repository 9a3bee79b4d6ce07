//! ShadowMap: the main directional light's map (auto refresh, resolution, frustum size, biases,
//! strength, PCF) and the cascades (count, split lambda, distance, resolution, blend, snap),
//! and a preview of every cell of the shadow atlas (the map or each cascade, each spot light's).
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::ui::widgets::knob;

pub struct ShadowMap;

/// The tool's window title (the viewer writes its preview while a window of this name is open).
pub const NAME: &str = "ShadowMap";

impl Tool for ShadowMap {
    fn name(&self) -> &'static str {
        NAME
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        preview(ui, m.shadow_preview.as_ref());
        ui.separator();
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
        knob(ui, &mut s.rebuild_quads, "shadow.rebuild_quads");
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
        ui.small("Xray > shadow_map / cascades shows the map in the view.");
    }
}

/// Side of a preview tile on screen (points).
const TILE_POINTS: f32 = 92.0;

/// The atlas cells side by side, each under its label (tile k of the preview texture).
fn preview(ui: &mut egui::Ui, p: Option<&crate::ui::model::ShadowPreviewView>) {
    let Some(p) = p.filter(|p| !p.labels.is_empty()) else {
        ui.small("Preview: no light casts shadows.");
        return;
    };
    if !p.current {
        ui.small("Preview: no shadow map this frame; the last one rendered:");
    }
    ui.horizontal_wrapped(|ui| {
        for (k, label) in p.labels.iter().enumerate() {
            ui.vertical(|ui| {
                ui.small(label);
                let (u0, u1) = (k as f32 / p.tiles as f32, (k + 1) as f32 / p.tiles as f32);
                let uv = egui::Rect::from_min_max(egui::pos2(u0, 0.0), egui::pos2(u1, 1.0));
                ui.add(egui::Image::new(egui::load::SizedTexture::new(p.texture, [TILE_POINTS, TILE_POINTS])).uv(uv));
            });
        }
    });
}
