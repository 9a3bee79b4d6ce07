//! Voxelizer: the GPU voxel source (the scene's meshes voxelized on the GPU inside the frame):
//! on/off, resolution, auto-refresh or Re-Voxelize, voxels only, and where the grid is (fitted
//! to the meshes, or the original's cube of a given size in front of the main camera).
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};
use crate::settings::VoxelizerPlacement;
use crate::ui::widgets::knob;

pub struct Voxelizer;

impl Tool for Voxelizer {
    fn name(&self) -> &'static str {
        "Voxelizer"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let g = &mut m.settings.gpu_voxels;
        ui.checkbox(&mut g.enabled, "voxelize the scene's meshes (drawn with the voxel mode)");
        knob(ui, &mut g.resolution, "gpu_voxels.resolution");
        ui.checkbox(&mut g.auto_refresh, "auto-refresh (every frame)");
        ui.checkbox(&mut g.hide_meshes, "voxels only (hide the meshes)");
        ui.horizontal(|ui| {
            ui.radio_value(&mut g.placement, VoxelizerPlacement::FitMeshes, "fit the meshes");
            ui.radio_value(&mut g.placement, VoxelizerPlacement::InFrontOfCamera, "in front of the main camera");
        });
        if g.placement == VoxelizerPlacement::InFrontOfCamera {
            knob(ui, &mut g.volume_size, "gpu_voxels.volume_size");
        }
        if ui.add_enabled(g.enabled && !g.auto_refresh, egui::Button::new("Re-voxelize")).clicked() {
            m.actions.push(UiAction::Revoxelize);
        }
        ui.checkbox(&mut m.settings.voxel.show_normals, "show normals as colour");
        ui.checkbox(&mut m.settings.helpers.voxelizer_volume, "show voxelizer volume");
    }
}
