//! Xray: what the output shows (the final image or one G-buffer channel / intermediate), the
//! linear-depth range, the light-tile heat map's maximum, and the original's split screen (the
//! final image left of a draggable split, the channel right of it) with its "animate": the
//! split sweeps across the view and back (`DebugSettings::animated_split`, applied every frame
//! by `animate` whether the window is open or not).
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::settings::{DebugChannel, RenderSettings, View};
use crate::ui::widgets::knob;

pub struct Xray;

/// Moves the split to where the animation has it at `time` seconds (while animate and the
/// split screen are on); returns whether it did.
pub fn animate(s: &mut RenderSettings, time: f64) -> bool {
    if s.debug.animate && s.debug.split_enabled {
        s.debug.split = s.debug.animated_split(time);
        return true;
    }
    false
}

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
        if s.view == View::Xray(DebugChannel::GiVoxels) {
            knob(ui, &mut s.debug.gi_mip, "debug.gi_mip");
        }
        ui.checkbox(&mut s.debug.split_enabled, "split screen (final | channel)");
        if s.debug.split_enabled {
            ui.add_enabled_ui(!s.debug.animate, |ui| knob(ui, &mut s.debug.split, "debug.split"));
            ui.checkbox(&mut s.debug.animate, "animate (sweep the split)");
            if s.debug.animate {
                knob(ui, &mut s.debug.animate_period_s, "debug.animate_period_s");
            }
        }
        knob(ui, &mut s.light_culling.heat_max, "light_culling.heat_max");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_animated_split_sweeps_there_and_back_over_a_period() {
        let mut s = RenderSettings::default();
        s.debug.animate_period_s = 4.0;
        let at = |t: f64| s.debug.animated_split(t);
        for (t, want) in [(0.0, 0.0), (1.0, 0.5), (2.0, 1.0), (3.0, 0.5), (4.0, 0.0), (5.0, 0.5), (-1.0, 0.5)] {
            assert!((at(t) - want).abs() < 1e-6, "t = {t}: {} (want {want})", at(t));
        }
        // Off (or without the split screen) the split stays where the user put it.
        s.debug.split = 0.3;
        assert!(!animate(&mut s, 2.0));
        s.debug.animate = true;
        assert!(!animate(&mut s, 2.0), "no split screen");
        assert_eq!(s.debug.split, 0.3);
        s.debug.split_enabled = true;
        assert!(animate(&mut s, 1.0));
        assert!((s.debug.split - 0.5).abs() < 1e-6);
    }
}
