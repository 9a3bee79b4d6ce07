//! Panel section for scalar volumes: projection mode, colour map, window / level, shading,
//! pre-integration and the clip box / plane (all `VoxelRenderSettings`).
#![deny(unsafe_code)]
use crate::scene::transfer::{Colormap, Window};
use crate::settings::{ScalarMode, VoxelRenderSettings};

pub fn scalar_volumes(ui: &mut egui::Ui, v: &mut VoxelRenderSettings) {
    ui.horizontal_wrapped(|ui| {
        ui.label("scalar volumes");
        for m in ScalarMode::ALL {
            ui.radio_value(&mut v.scalar, m, m.name());
        }
    });
    let label = v.colormap.map(|m| m.name()).unwrap_or("preset ramp");
    egui::ComboBox::from_label("colour map").selected_text(label).show_ui(ui, |ui| {
        ui.selectable_value(&mut v.colormap, None, "preset ramp");
        for m in Colormap::ALL {
            ui.selectable_value(&mut v.colormap, Some(m), m.name());
        }
    });
    let mut windowed = v.window.is_some();
    ui.checkbox(&mut windowed, "window / level");
    match (windowed, v.window.as_mut()) {
        (true, Some(w)) => {
            ui.add(egui::Slider::new(&mut w.width, 0.001..=1.0).logarithmic(true).text("window width"));
            ui.add(egui::Slider::new(&mut w.level, 0.0..=1.0).text("window level"));
        }
        (true, None) => v.window = Some(Window { width: 1.0, level: 0.5 }),
        (false, _) => v.window = None,
    }
    ui.checkbox(&mut v.shading, "gradient shading (composite)");
    ui.checkbox(&mut v.preintegrated, "pre-integrated transfer function (composite)");
    ui.label("clip box (kept, 0..1 per axis)");
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut v.clip.box_min[k], 0.0..=1.0).text(format!("{axis} min")));
            ui.add(egui::Slider::new(&mut v.clip.box_max[k], 0.0..=1.0).text(format!("{axis} max")));
        });
        v.clip.box_max[k] = v.clip.box_max[k].max(v.clip.box_min[k] + 1e-3);
    }
    let mut plane = v.clip.plane.is_some();
    ui.checkbox(&mut plane, "clip plane (keeps n·p >= d)");
    match (plane, v.clip.plane.as_mut()) {
        (true, Some(p)) => {
            ui.horizontal(|ui| {
                for (k, n) in ["nx", "ny", "nz", "d"].iter().enumerate() {
                    ui.add(egui::DragValue::new(&mut p[k]).speed(0.01).prefix(format!("{n} ")));
                }
            });
        }
        (true, None) => v.clip.plane = Some([1.0, 0.0, 0.0, 0.5]),
        (false, _) => v.clip.plane = None,
    }
}
