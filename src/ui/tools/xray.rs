//! Xray: what the output shows (the final image or one G-buffer channel / intermediate), the
//! linear-depth range, the light-tile heat map's maximum, and the original's split screen (the
//! final image left of a draggable split, the channel right of it).
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::settings::{DebugChannel, View};
use crate::ui::widgets::knob;

pub struct Xray;

impl Tool for Xray {
    fn name(&self) -> &'static str {
        "Xray"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let s = &mut *m.settings;
        ui.radio_value(&mut s.view, View::Final, "final");
        for c in DebugChannel::ALL {
            ui.radio_value(&mut s.view, View::Xray(c), c.name());
        }
        knob(ui, &mut s.debug_depth_range.0, "debug_depth_range");
        ui.checkbox(&mut s.debug.split_enabled, "split screen (final | channel)");
        if s.debug.split_enabled {
            knob(ui, &mut s.debug.split, "debug.split");
        }
        knob(ui, &mut s.light_culling.heat_max, "light_culling.heat_max");
    }
}
