//! Volume: how voxel volumes are drawn (cubes / ray march), the scalar-volume modes, transfer
//! function (with the editor: opacity points dragged over the first scalar volume's value
//! histogram, `ui::tf_editor`), window / level, clipping and the march's step settings.
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::settings::{TfPreset, VoxelRenderMode};
use crate::ui::widgets::knob;

#[derive(Default)]
pub struct Volume {
    /// The edited transfer function (from the settings' colour map / ramp when first shown).
    edited: Option<crate::scene::transfer::TransferFunction>,
    /// (volume name and size, histogram) of the volume the histogram was counted for.
    histogram: Option<(String, Vec<u32>)>,
}

impl Tool for Volume {
    fn name(&self) -> &'static str {
        "Volume"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        // First (the window scrolls): the editor of the first scalar volume's transfer function.
        if let Some(vol) = m.scene.volumes.iter().find(|v| v.is_scalar()) {
            let key = format!("{} {:?}", vol.name, vol.dims);
            if self.histogram.as_ref().is_none_or(|(k, _)| *k != key) {
                self.histogram = crate::ui::tf_editor::histogram(vol).map(|h| (key, h));
            }
            ui.collapsing("transfer function editor", |ui| {
                let tf = self.edited.get_or_insert_with(|| crate::render::volume_tf::effective_tf(&m.settings.voxel, None));
                let bins = self.histogram.as_ref().map(|(_, h)| h.as_slice()).unwrap_or(&[]);
                if crate::ui::tf_editor::tf_editor(ui, tf, bins) {
                    m.actions.retain(|a| !matches!(a, crate::ui::model::UiAction::SetTransferFunction(_)));
                    m.actions.push(crate::ui::model::UiAction::SetTransferFunction(tf.clone()));
                }
            });
        }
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
            for t in TfPreset::ALL {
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
