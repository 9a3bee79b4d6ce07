//! Volume: how voxel volumes are drawn (cubes / ray march), the scalar-volume modes, transfer
//! function, window / level, clipping and the march's step settings.
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::settings::{TransferFunction, VoxelRenderMode};
use crate::ui::widgets::knob;

pub struct Volume;

impl Tool for Volume {
    fn name(&self) -> &'static str {
        "Volume"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let v = &mut m.settings.voxel;
        ui.horizontal(|ui| {
            ui.radio_value(&mut v.mode, VoxelRenderMode::Off, "off");
            ui.radio_value(&mut v.mode, VoxelRenderMode::Cubes, "cubes");
            ui.radio_value(&mut v.mode, VoxelRenderMode::RayMarch, "ray march");
        });
        crate::ui::volume_panel::scalar_volumes(ui, v);
        knob(ui, &mut v.max_steps, "voxel.max_steps");
        knob(ui, &mut v.step_size, "voxel.step_size");
        knob(ui, &mut v.iso, "voxel.iso");
        egui::ComboBox::from_label("transfer function").selected_text(format!("{:?}", v.transfer)).show_ui(ui, |ui| {
            for t in TransferFunction::ALL {
                ui.selectable_value(&mut v.transfer, t, format!("{t:?}"));
            }
        });
        knob(ui, &mut v.ramp_start, "voxel.ramp_start");
        knob(ui, &mut v.ramp_end, "voxel.ramp_end");
        knob(ui, &mut v.max_opacity, "voxel.max_opacity");
        knob(ui, &mut v.cube_scale, "voxel.cube_scale");
        ui.checkbox(&mut v.show_normals, "show normals as colour");
    }
}
