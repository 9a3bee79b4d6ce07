//! Before a frame with GI clipmaps (`GiLayout::Clipmap`): the clipmap made or remade as the
//! settings and the scene ask, its levels marked for voxelization when the meshes, the scene's
//! volumes or the terrain changed, and this frame's plan (`gi::clipmap::GiClipmap::plan`).
#![deny(unsafe_code)]
use super::gi::clipmap::{ClipFrame, GiClipmap};
use super::{extract, gi, gpu_voxels, Renderer};
use crate::scene::Scene;
use crate::settings::{GiLayout, RenderSettings};

/// What a clipmap is made for: resolution, levels, finest voxel (bits), as `GiClipmap::new`
/// takes them.
pub(super) type ClipShape = (u32, u32, u64);

fn shape(s: &crate::settings::GiSettings) -> ClipShape {
    (GiClipmap::resolution_for(s.resolution), s.clip_level_count(), GiClipmap::voxel_for(s.clip_voxel as f64).to_bits())
}

/// The scene's meshes uploaded for the voxelizer; None when it has none (the terrain alone:
/// the levels then hold the volumes only).
fn upload_meshes(gpu: &crate::vk::Gpu, voxelizer: &crate::render::passes::voxelize_gpu::VoxelizeGpuPass, inputs: &[crate::voxel::input::VoxelizeInput]) -> crate::vk::GfxResult<Option<crate::render::voxel_volume::VoxelizeGeometry>> {
    if inputs.iter().any(|i| !i.indices.is_empty()) {
        voxelizer.upload(gpu, inputs).map(Some)
    } else {
        Ok(None)
    }
}

impl Renderer {
    /// The clipmap's plan for this frame; None: no clipmap GI this frame (off, the bounded
    /// layout, or the clipmap could not be made: logged once per shape).
    pub(super) fn prepare_gi_clip(&mut self, scene: &Scene, settings: &RenderSettings) -> Option<ClipFrame> {
        let s = &settings.gi;
        if !self.gi_wanted(settings, GiLayout::Clipmap) {
            return None;
        }
        let vp = self.passes.voxel.as_ref()?;
        let voxelizer = vp.voxelize_gpu.as_ref().filter(|_| vp.gi.is_some())?;
        let want = shape(s);
        let material_key = gi::material_key(scene);
        let scene_key = gpu_voxels::scene_key(scene);
        let stale = |c: &GiClipmap| (c.resolution, c.levels.len() as u32, c.voxel.to_bits()) != want || c.material_key != material_key;
        let failed = self.gi_clip_error.as_ref().is_some_and(|(w, _)| *w == want);
        if !failed && self.gi_clip.as_ref().is_none_or(stale) {
            let geometry = upload_meshes(&self.gpu, voxelizer, &crate::voxel::input::from_scene(scene));
            match geometry.and_then(|g| GiClipmap::new(&self.gpu, g, want.0, want.1, s.clip_voxel as f64)) {
                Ok(mut c) => {
                    c.material_key = material_key;
                    c.scene_key = scene_key;
                    self.gi_clip = Some(c);
                    self.gi_clip_error = None;
                }
                Err(e) => {
                    log::error!("GI clipmap: {e}");
                    self.gi_clip_error = Some((want, e.to_string()));
                }
            }
        }
        let terrain = self.terrain.as_ref().map(|t| (t.stats.chunks_uploaded, t.stats.shifts, t.window()));
        let light_key = self.gi_light_key(scene, settings);
        let c = self.gi_clip.as_mut()?;
        if scene_key != c.scene_key {
            let inputs = crate::voxel::input::from_scene(scene);
            let same = match c.geometry.as_mut() {
                Some(g) => g.update_vertices(&self.gpu, &inputs).unwrap_or(false),
                None => false,
            };
            if !same {
                match upload_meshes(&self.gpu, voxelizer, &inputs) {
                    Ok(Some(g)) => c.geometry = Some(g),
                    Ok(None) => {}
                    Err(e) => log::error!("GI clipmap geometry: {e}"),
                }
            }
            c.scene_key = scene_key;
            c.mark_dirty();
        }
        let volumes_key = {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            (gi::volumes_key(scene), terrain).hash(&mut h);
            h.finish()
        };
        if volumes_key != c.volumes_key {
            c.volumes_key = volumes_key;
            c.mark_dirty();
        }
        let inject = c.light_key != Some(light_key);
        c.light_key = Some(light_key);
        let frame = c.plan(extract::camera_of(scene).position, inject);
        self.gi_voxelize_count += !frame.updates.is_empty() as u64;
        self.gi_inject_count += (frame.inject_all || !frame.updates.is_empty()) as u64;
        Some(frame)
    }

    /// Whether the GI clipmap still has levels to voxelize (`voxen render` waits for them).
    pub fn gi_clip_pending(&self) -> bool {
        self.gi_clip.as_ref().is_some_and(GiClipmap::pending)
    }

    /// The GI clipmap (None without one).
    pub fn gi_clipmap(&self) -> Option<&GiClipmap> {
        self.gi_clip.as_ref()
    }
}
