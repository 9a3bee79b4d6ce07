//! Widgets built from the settings' own range table (`settings::ranges`), so a tool names a
//! setting by its settings-file key and gets its range and label from there.
#![deny(unsafe_code)]
use crate::settings::ranges;
use egui::emath::Numeric;

/// A slider for the numeric setting `key` (range, label and log scale from `ranges::KNOBS`).
pub fn knob<N: Numeric>(ui: &mut egui::Ui, v: &mut N, key: &str) -> egui::Response {
    match ranges::knob(key) {
        Some(k) => ui.add(egui::Slider::new(v, N::from_f64(k.min)..=N::from_f64(k.max)).logarithmic(k.log).text(k.label)),
        // Every numeric setting has a knob (a unit test checks it); other numbers get a drag value.
        None => ui.add(egui::DragValue::new(v).prefix(format!("{key} "))),
    }
}

/// A colour button for the RGB setting `key`, labelled from `ranges::KNOBS`.
pub fn color(ui: &mut egui::Ui, v: &mut [f32; 3], key: &str) -> egui::Response {
    ui.horizontal(|ui| {
        let r = ui.color_edit_button_rgb(v);
        ui.label(ranges::knob(key).map(|k| k.label).unwrap_or(key));
        r
    })
    .inner
}

/// Three drag values (x, y, z) for a vector; returns whether any changed.
pub fn vec3(ui: &mut egui::Ui, label: &str, v: &mut [f64; 3], speed: f64) -> bool {
    ui.horizontal(|ui| {
        let mut changed = false;
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            changed |= ui.add(egui::DragValue::new(&mut v[k]).speed(speed).prefix(format!("{axis} "))).changed();
        }
        ui.label(label);
        changed
    })
    .inner
}

/// Same as `vec3` for f32 vectors.
pub fn vec3f(ui: &mut egui::Ui, label: &str, v: &mut glam::Vec3, speed: f64) -> bool {
    let mut d = [v.x as f64, v.y as f64, v.z as f64];
    let changed = vec3(ui, label, &mut d, speed);
    if changed {
        *v = glam::Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32);
    }
    changed
}
