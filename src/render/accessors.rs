//! Read access to the renderer for the viewer, the CLI and tests: its fields are private, and
//! its state changes only through its methods.
#![deny(unsafe_code)]
use super::{gpu_voxels, passes, terrain_stream, volume_gpu, FrameStats, Renderer};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Gpu};

impl Renderer {
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    pub fn output_format(&self) -> vk::Format {
        self.output_format
    }

    pub fn shaders(&self) -> &ShaderLibrary {
        &self.shaders
    }

    /// The shader library, e.g. to watch another directory (`set_dir`); changes are picked up
    /// by `hot_reload`.
    pub fn shaders_mut(&mut self) -> &mut ShaderLibrary {
        &mut self.shaders
    }

    /// What the last recorded frame did.
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// The last pipeline rebuild error (the previous pipelines stay in use).
    pub fn pipeline_error(&self) -> Option<&str> {
        self.pipeline_error.as_deref()
    }

    /// The lighting variants whose pipeline exists (created by the frames that used them).
    pub fn lighting_variants(&self) -> Vec<passes::lighting::LightingFeatures> {
        self.passes.lighting.variants_created()
    }

    /// The GI trace variants created so far (bit 0: anisotropic chains; none without the
    /// voxel pass group).
    pub fn gi_trace_variants(&self) -> Vec<u32> {
        self.passes.voxel.as_ref().and_then(|v| v.gi_trace.as_ref()).map(|t| t.variants_created()).unwrap_or_default()
    }

    /// The scene's voxel volumes on the GPU (scene volumes, then the terrain's, if any).
    pub fn volumes(&self) -> &[volume_gpu::VolumeGpu] {
        &self.volumes.volumes
    }

    /// The streamed terrain, when the scene has one.
    pub fn terrain(&self) -> Option<&terrain_stream::TerrainStream> {
        self.terrain.as_ref()
    }

    /// The meshed terrain (`TerrainSource::meshed`), when the scene has one.
    pub fn terrain_mesh(&self) -> Option<&super::terrain_mesh::TerrainMesh> {
        self.terrain_mesh.as_ref()
    }

    /// Mutable access to the meshed terrain (voxel edits).
    pub fn terrain_mesh_mut(&mut self) -> Option<&mut super::terrain_mesh::TerrainMesh> {
        self.terrain_mesh.as_mut()
    }

    /// The terrain's volume (the one it streams into).
    pub fn terrain_volume(&self) -> Option<&volume_gpu::VolumeGpu> {
        self.terrain.as_ref().and_then(|t| self.volumes.volumes.get(t.volume_index))
    }

    /// The GPU voxel source (settings.gpu_voxels), once created.
    pub fn gpu_voxels(&self) -> Option<&gpu_voxels::GpuVoxelSource> {
        self.gpu_voxels.as_ref()
    }

    /// How many frames voxelized the scene on the GPU.
    pub fn gpu_voxelize_count(&self) -> u64 {
        self.gpu_voxelize_count
    }

    /// The last GPU voxel source creation error, with the resolution it was asked for.
    pub fn gpu_voxel_error(&self) -> Option<&(u32, String)> {
        self.gpu_voxel_error.as_ref()
    }
}
