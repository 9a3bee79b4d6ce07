//! Rendering: every on/off toggle of the frame (geometry, materials, wireframe, shadows, SSAO,
//! lighting and shading model, light culling, sky, tone mapping, FXAA, bloom, voxels, GPU voxels)
//! and the view's helpers (voxelizer volume, main camera frustum: `ui::helpers`).
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::settings::{LightCulling, Shading, VoxelRenderMode};
use crate::ui::widgets::knob;

pub struct Rendering;

impl Tool for Rendering {
    fn name(&self) -> &'static str {
        "Rendering"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let s = &mut *m.settings;
        ui.checkbox(&mut s.gbuffer.enabled, "draw geometry");
        ui.checkbox(&mut s.gbuffer.use_materials, "use material maps (reload scene)");
        ui.checkbox(&mut s.gbuffer.force_wireframe, "force wireframe");
        ui.checkbox(&mut s.shadow.enabled, "shadows");
        ui.checkbox(&mut s.ssao.enabled, "SSAO");
        ui.checkbox(&mut s.lighting.enabled, "lighting");
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.lighting.shading, Shading::BlinnPhong, "Blinn-Phong");
            ui.radio_value(&mut s.lighting.shading, Shading::Phong, "Phong");
            ui.radio_value(&mut s.lighting.shading, Shading::Pbr, "PBR");
        });
        crate::ui::widgets::color(ui, &mut s.lighting.background, "lighting.background");
        ui.horizontal(|ui| {
            ui.label("light culling");
            ui.radio_value(&mut s.light_culling.mode, LightCulling::Auto, "auto");
            ui.radio_value(&mut s.light_culling.mode, LightCulling::Tiled, "tiled");
            ui.radio_value(&mut s.light_culling.mode, LightCulling::Off, "off");
        });
        knob(ui, &mut s.light_culling.auto_threshold, "light_culling.auto_threshold");
        knob(ui, &mut s.light_culling.cutoff, "light_culling.cutoff");
        ui.checkbox(&mut s.sky.enabled, "sky (procedural unless an image was loaded)");
        if s.sky.enabled {
            knob(ui, &mut s.sky.sun_size_deg, "sky.sun_size_deg");
            knob(ui, &mut s.sky.sun_intensity, "sky.sun_intensity");
            knob(ui, &mut s.sky.texture_intensity, "sky.texture_intensity");
            knob(ui, &mut s.sky.rotation_deg, "sky.rotation_deg");
        }
        ui.checkbox(&mut s.tonemap.enabled, "tone mapping");
        ui.checkbox(&mut s.fxaa.enabled, "FXAA");
        ui.checkbox(&mut s.bloom.enabled, "bloom");
        ui.horizontal(|ui| {
            ui.label("voxels");
            ui.radio_value(&mut s.voxel.mode, VoxelRenderMode::Off, "off");
            ui.radio_value(&mut s.voxel.mode, VoxelRenderMode::Cubes, "cubes");
            ui.radio_value(&mut s.voxel.mode, VoxelRenderMode::RayMarch, "ray march");
        });
        ui.checkbox(&mut s.gpu_voxels.enabled, "GPU-voxelize the scene's meshes");
        ui.label("helpers");
        ui.checkbox(&mut s.helpers.voxelizer_volume, "show voxelizer volume");
        ui.checkbox(&mut s.helpers.main_camera_frustum, "main camera frustum (when using another camera)");
    }
}
