//! Voxelizer: the GPU voxel source (the scene's meshes voxelized on the GPU inside the frame):
//! on/off, resolution, auto-refresh or Re-Voxelize, voxels only, where the grid is (fitted to
//! the meshes, or the original's cube of a given size in front of the main camera), the "show
//! voxelizer volume" helper (`ui::helpers`), and Export voxels: the scene voxelized on the CPU
//! on the same grid, written to `.vox` or as a cube mesh (`voxel::scene_export`).
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};
use crate::settings::VoxelizerPlacement;
use crate::ui::widgets::knob;
use std::path::Path;

pub struct Voxelizer {
    /// Where Export voxels writes (.vox, .gltf, .glb or .obj).
    pub export_path: String,
}

impl Default for Voxelizer {
    fn default() -> Self {
        Self { export_path: "voxels.vox".into() }
    }
}

/// Exports the scene's voxels on the voxelizer's grid (the renderer's, else the planned one);
/// the status line says what was written or why not.
pub fn export(m: &mut ToolModel, path: &Path) -> Result<String, String> {
    let grid = m
        .voxelizer_grid
        .or_else(|| crate::render::gpu_voxels::planned_mapping(m.scene, &m.settings.gpu_voxels))
        .ok_or_else(|| format!("{}: the scene has no meshes to voxelize", path.display()))?;
    let t = std::time::Instant::now();
    let s = crate::voxel::scene_export::export_scene_voxels(m.scene, &grid, path)?;
    Ok(format!("exported {} voxels ({}x{}x{} grid) to {} in {:.2} s", s.voxels, s.dims[0], s.dims[1], s.dims[2], path.display(), t.elapsed().as_secs_f64()))
}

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
        ui.separator();
        ui.horizontal(|ui| {
            let label = ui.label("export to");
            ui.text_edit_singleline(&mut self.export_path).labelled_by(label.id);
        });
        if ui.button("Export voxels").on_hover_text(".vox (MagicaVoxel) or .gltf / .glb / .obj (cube mesh)").clicked() {
            let path = std::path::PathBuf::from(self.export_path.trim());
            let line = export(m, &path).unwrap_or_else(|e| format!("export failed: {e}"));
            m.status.push(line);
        }
        if let Some(last) = m.status.iter().rev().find(|s| s.starts_with("export")) {
            ui.small(last.as_str());
        }
    }
}
