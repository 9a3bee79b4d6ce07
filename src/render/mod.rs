//! The renderer: owns the pass objects, the per-frame buffers, the scene's GPU copy and the
//! graph executor, and records one frame at a time.
#![deny(unsafe_code)]
pub mod extract;
pub mod frame;
pub mod frame_buffers;
pub mod gbuffer_layout;
pub mod headless;
pub mod passes;
pub mod post_assets;
pub mod scene_gpu;
pub mod voxel_volume;
pub mod terrain_stream;
pub mod volume_gpu;
pub mod shadow_setup;
pub mod brdf;
pub mod cascade_setup;
pub mod gpu_voxels;

use crate::graph::{Compiled, Executor, Graph, Handle, Image, ImportedImage};
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, GfxResult, Gpu, ImageInfo, Recorder, FRAMES_IN_FLIGHT};
use passes::shadow::SHADOW_FORMAT;
use extract::{extract, FrameData};
use frame::{build_frame, FrameInputs, Passes, ShadowMapInput};
use frame_buffers::FrameBuffers;
use passes::{debug_image::DebugImagePass, debug_view::DebugViewPass, fxaa::FxaaPass, gbuffer::GbufferPass, lighting::LightingPass, shadow::ShadowPass, ssao::SsaoPass, tonemap::TonemapPass};
use scene_gpu::SceneGpu;

/// What the last recorded frame did (for the UI, tests and benchmarks).
#[derive(Clone, Debug, Default)]
pub struct FrameStats {
    pub draws: usize,
    pub total_instances: usize,
    pub lights: usize,
    pub culled_passes: Vec<String>,
    pub live_passes: usize,
    /// Bytes of the transient images the compiled graph allocated (after aliasing).
    pub transient_bytes: u64,
}

pub struct Renderer {
    pub gpu: Gpu,
    pub shaders: ShaderLibrary,
    passes: Passes,
    pub output_format: vk::Format,
    executor: Executor,
    buffers: Vec<FrameBuffers>,
    data: Vec<Option<FrameData>>,
    pub scene: Option<SceneGpu>,
    pub stats: FrameStats,
    /// Pipelines rebuilt from this shader generation.
    shader_generation: u64,
    /// Last pipeline rebuild error (the previous pipelines stay in use).
    pub pipeline_error: Option<String>,
    /// Material sets must be rebuilt against the new pipelines' layout (next `record`).
    rebind_materials: bool,
    /// The persistent shadow map and the key of what it holds (None: never rendered).
    shadow_map: Option<(crate::vk::Image, Option<u64>)>,
    /// LUT and sky images (identity LUT, procedural sky until `set_post_assets`).
    post: post_assets::PostImages,
    /// Auto exposure: the persistent 1x1 state image, whether it holds a value, and the time of
    /// the frame that wrote it.
    exposure_state: Option<(crate::vk::Image, bool)>,
    exposure_time: Option<f32>,
    /// The scene's voxel volumes on the GPU (uploaded by `set_scene`).
    pub volumes: volume_gpu::VolumesGpu,
    /// GPU voxelization of the scene's meshes (settings.gpu_voxels), its pending on-demand
    /// request, how many frames voxelized, and the last creation error (with its resolution:
    /// not retried until the resolution or the scene changes).
    pub gpu_voxels: Option<gpu_voxels::GpuVoxelSource>,
    revoxelize_requested: bool,
    pub gpu_voxelize_count: u64,
    pub gpu_voxel_error: Option<(u32, String)>,
    /// The scene's terrain streamed into `volumes` (its last volume), when it has one.
    pub terrain: Option<terrain_stream::TerrainStream>,
}

fn build_passes(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format) -> GfxResult<Passes> {
    Ok(Passes {
        shadow: ShadowPass::new(gpu, shaders)?,
        gbuffer: GbufferPass::new(gpu, shaders)?,
        ssao: SsaoPass::new(gpu, shaders)?,
        lighting: LightingPass::new(gpu, shaders)?,
        tonemap: TonemapPass::new(gpu, shaders, output)?,
        fxaa: FxaaPass::new(gpu, shaders, output)?,
        debug_view: DebugViewPass::new(gpu, shaders, output)?,
        debug_image: DebugImagePass::new(gpu, shaders, output)?,
        bloom: passes::bloom::BloomPass::new(gpu, shaders)?,
        exposure: passes::exposure::ExposurePass::new(gpu, shaders)?,
        sky: passes::sky::SkyPass::new(gpu, shaders)?,
        light_cull: passes::light_cull::LightCullPass::new(gpu, shaders, output)?,
        volume_build: passes::volume_build::VolumeBuildPass::new(gpu, shaders)?,
        volume_march: passes::volume_march::VolumeMarchPass::new(gpu, shaders)?,
        volume_accum: passes::volume_accum::VolumeAccumPass::new(gpu, shaders)?,
        voxel_raster: passes::voxel_raster::VoxelRasterPass::new(gpu, shaders)?,
        voxel_shadow: passes::voxel_shadow::VoxelShadowPass::new(gpu, shaders)?,
        voxelize_gpu: passes::voxelize_gpu::VoxelizeGpuPass::new(gpu, shaders)?,
        voxel_convert: passes::voxel_convert::VoxelConvertPass::new(gpu, shaders)?,
    })
}

impl Renderer {
    pub fn new(gpu: &Gpu, output_format: vk::Format) -> GfxResult<Self> {
        let shaders = ShaderLibrary::builtin()?;
        let passes = build_passes(gpu, &shaders, output_format)?;
        let buffers = (0..FRAMES_IN_FLIGHT).map(|i| FrameBuffers::new(gpu, i)).collect::<GfxResult<Vec<_>>>()?;
        Ok(Self {
            gpu: gpu.clone(),
            shaders,
            passes,
            output_format,
            executor: Executor::new(gpu, FRAMES_IN_FLIGHT)?,
            buffers,
            data: (0..FRAMES_IN_FLIGHT).map(|_| None).collect(),
            scene: None,
            stats: FrameStats::default(),
            shader_generation: 0,
            pipeline_error: None,
            rebind_materials: false,
            shadow_map: None,
            post: post_assets::PostImages::new(gpu)?,
            exposure_state: None,
            exposure_time: None,
            volumes: volume_gpu::VolumesGpu::empty(),
            gpu_voxels: None,
            revoxelize_requested: false,
            gpu_voxelize_count: 0,
            gpu_voxel_error: None,
            terrain: None,
        })
    }

    /// Uploads `scene` (replacing the previous GPU copy only once the new one is complete).
    pub fn set_scene(&mut self, scene: &Scene, settings: &RenderSettings) -> GfxResult<()> {
        let gpu_scene = SceneGpu::new(&self.gpu, scene, settings.gbuffer.use_materials, self.passes.gbuffer.material_layout())?;
        let layouts = volume_gpu::VolumeLayouts {
            march: self.passes.volume_march.volume_layout(),
            accum: self.passes.volume_accum.volume_layout(),
            raster: self.passes.voxel_raster.volume_layout(),
        };
        self.volumes = volume_gpu::VolumesGpu::new(&self.gpu, scene, &self.passes.volume_build, layouts, &settings.voxel)?;
        self.terrain = None;
        if let Some(src) = &scene.terrain {
            let eye = extract::camera_of(scene).position;
            let (mut t, v) = terrain_stream::TerrainStream::new(&self.gpu, src, eye, &self.passes.volume_build, layouts, &settings.voxel)?;
            t.volume_index = self.volumes.volumes.len();
            self.volumes.volumes.push(v);
            self.terrain = Some(t);
        }
        self.scene = Some(gpu_scene);
        self.invalidate_shadow_map();
        // The GPU voxel source follows the new scene (recreated by the next frame that wants it).
        if self.gpu_voxels.is_some() {
            self.gpu.wait_idle()?;
            self.gpu_voxels = None;
        }
        self.gpu_voxel_error = None;
        Ok(())
    }

    /// Re-voxelizes the scene's meshes (GPU voxel source) in the next recorded frame.
    pub fn request_revoxelize(&mut self) {
        self.revoxelize_requested = true;
    }

    /// (Re)creates the GPU voxel source from `scene`'s meshes at `resolution`. On error (e.g. a
    /// resolution above maxImageDimension3D) the previous source stays and is still drawn.
    pub fn set_gpu_voxel_source(&mut self, scene: &Scene, resolution: u32) -> GfxResult<()> {
        let layouts = volume_gpu::VolumeLayouts {
            march: self.passes.volume_march.volume_layout(),
            accum: self.passes.volume_accum.volume_layout(),
            raster: self.passes.voxel_raster.volume_layout(),
        };
        match gpu_voxels::GpuVoxelSource::new(&self.gpu, &self.passes.voxelize_gpu, scene, resolution, layouts) {
            Ok(src) => {
                // Frames in flight may still read the previous source.
                self.gpu.wait_idle()?;
                self.gpu_voxels = Some(src);
                self.gpu_voxel_error = None;
                self.revoxelize_requested = true;
                Ok(())
            }
            Err(e) => {
                self.gpu_voxel_error = Some((resolution, e.to_string()));
                Err(e)
            }
        }
    }

    /// Before a frame: creates / resizes / re-uploads the GPU voxel source as the settings and
    /// the scene ask, and says whether this frame voxelizes (`should_run`).
    fn prepare_gpu_voxels(&mut self, scene: &Scene, settings: &RenderSettings) -> GfxResult<bool> {
        let s = &settings.gpu_voxels;
        if !s.enabled {
            return Ok(false);
        }
        let failed = self.gpu_voxel_error.as_ref().is_some_and(|(r, _)| *r == s.resolution);
        if !failed && self.gpu_voxels.as_ref().is_none_or(|v| v.resolution != s.resolution) {
            if let Err(e) = self.set_gpu_voxel_source(scene, s.resolution) {
                log::error!("GPU voxelization: {e}");
            }
        }
        let Some(src) = self.gpu_voxels.as_mut() else { return Ok(false) };
        let vs = passes::voxelize_gpu::VoxelizeGpuSettings { enabled: true, resolution: s.resolution, auto_refresh: s.auto_refresh, ..Default::default() };
        let run = vs.should_run(std::mem::take(&mut self.revoxelize_requested) || !src.voxelized);
        if run && gpu_voxels::scene_key(scene) != src.scene_key {
            // The nodes moved: the voxelizer reads world-space vertices.
            self.gpu.wait_idle()?;
            src.update_geometry(&self.gpu, &self.passes.voxelize_gpu, scene)?;
        }
        if run {
            src.voxelized = true;
            self.gpu_voxelize_count += 1;
        }
        Ok(run)
    }

    /// Loads the post chain's files (LUT, sky images); on error nothing changes and the error
    /// names the file (a `LoadError`).
    pub fn set_post_assets(&mut self, assets: &crate::settings::PostAssets) -> anyhow::Result<()> {
        self.post.load(&self.gpu, assets)
    }

    /// The auto-exposure state image for a frame at `time` (created on first use).
    fn exposure_input(&mut self, time: f32) -> GfxResult<passes::exposure::ExposureInput> {
        if self.exposure_state.is_none() {
            let info = ImageInfo::d2(passes::exposure::STATE_FORMAT, 1, 1, vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED);
            self.exposure_state = Some((crate::vk::Image::new(&self.gpu, "exposure.state", info)?, false));
        }
        let Some((img, valid)) = self.exposure_state.as_mut() else { return Err(crate::vk::GfxError::Invalid("exposure state".into())) };
        let reset = !*valid;
        *valid = true;
        let dt = match self.exposure_time {
            Some(t) if time > t && time - t < 1.0 => time - t,
            _ => 1.0 / 60.0,
        };
        self.exposure_time = Some(time);
        Ok(passes::exposure::ExposureInput {
            // The previous frame's adaptation (compute) and tone mapping (fragment).
            state: ImportedImage::owned(
                img,
                if reset { vk::ImageLayout::UNDEFINED } else { vk::ImageLayout::GENERAL },
                vk::PipelineStageFlags2::COMPUTE_SHADER | vk::PipelineStageFlags2::FRAGMENT_SHADER,
                vk::AccessFlags2::SHADER_STORAGE_WRITE,
            ),
            reset,
            dt,
        })
    }

    /// Forces the static shadow map to be re-rendered next frame.
    pub fn invalidate_shadow_map(&mut self) {
        if let Some((_, key)) = self.shadow_map.as_mut() {
            *key = None;
        }
    }

    /// Makes sure the shadow map exists at the requested size; returns the graph import and
    /// whether it must be rendered this frame (and remembers that it will hold `key`).
    fn shadow_map_input(&mut self, key: u64, size: (u32, u32), settings: &crate::settings::ShadowSettings) -> GfxResult<ShadowMapInput> {
        let max = self.gpu.limits().max_image_dimension2_d;
        let (w, h) = (size.0.clamp(16, max), size.1.clamp(16, max));
        if self.shadow_map.as_ref().map(|(img, _)| (img.info.extent.width, img.info.extent.height) != (w, h)).unwrap_or(true) {
            let info = ImageInfo::d2(SHADOW_FORMAT, w, h, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED);
            self.shadow_map = Some((crate::vk::Image::new(&self.gpu, "shadow.map", info)?, None));
        }
        let Some((img, held)) = self.shadow_map.as_mut() else { return Err(crate::vk::GfxError::Invalid("shadow map".into())) };
        let render = settings.auto_refresh || *held != Some(key);
        *held = Some(key);
        Ok(ShadowMapInput {
            // The previous frames' readers (lighting, xray).
            image: ImportedImage::owned(
                img,
                if render { vk::ImageLayout::UNDEFINED } else { vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL },
                vk::PipelineStageFlags2::COMPUTE_SHADER | vk::PipelineStageFlags2::FRAGMENT_SHADER,
                vk::AccessFlags2::empty(),
            ),
            render,
        })
    }

    pub fn texture_arrived(&mut self, scene: &Scene, index: usize) -> GfxResult<()> {
        match self.scene.as_mut() {
            Some(s) => s.texture_arrived(&self.gpu, scene, index, self.passes.gbuffer.material_layout()),
            None => Ok(()),
        }
    }

    /// Recompiles changed shaders and rebuilds the pipelines. On any failure the previous
    /// pipelines stay and the error is kept in `pipeline_error` / `shaders.errors()`.
    pub fn hot_reload(&mut self) -> Vec<String> {
        let changed = self.shaders.poll_changes();
        if self.shaders.generation != self.shader_generation {
            self.shader_generation = self.shaders.generation;
            match build_passes(&self.gpu, &self.shaders, self.output_format) {
                Ok(p) => {
                    // The GPU voxel source's sets came from the old pipelines: rebuilt on demand.
                    if self.gpu_voxels.is_some() {
                        let _ = self.gpu.wait_idle();
                        self.gpu_voxels = None;
                    }
                    self.passes = p;
                    self.pipeline_error = None;
                    self.rebind_materials = true;
                }
                Err(e) => {
                    log::error!("pipeline rebuild failed, keeping the previous pipelines: {e}");
                    self.pipeline_error = Some(e.to_string());
                }
            }
        }
        changed
    }

    pub fn recompile_all_shaders(&mut self) -> Vec<String> {
        let changed = self.shaders.recompile_all();
        self.shader_generation = u64::MAX;
        self.hot_reload();
        changed
    }

    /// Records one frame into `rec`, writing the final image into `target`. `extra` may add
    /// passes after the frame (UI, readback) that read or write the output.
    #[allow(clippy::too_many_arguments)]
    pub fn record<'s>(
        &'s mut self,
        rec: &mut Recorder,
        slot: usize,
        frame_index: u64,
        scene: &Scene,
        settings: &'s RenderSettings,
        target: ImportedImage,
        final_access: Access,
        time: f32,
        extra: impl FnOnce(&mut Graph<'s>, &mut Handle<Image>),
    ) -> GfxResult<Compiled> {
        if std::mem::take(&mut self.rebind_materials) {
            let layout = self.passes.gbuffer.material_layout();
            if let Some(s) = self.scene.as_mut() {
                s.rebind(&self.gpu, scene, layout)?;
            }
        }
        // Streamed terrain: follow the camera, upload finished chunks (within the budget).
        if let Some(t) = self.terrain.as_mut() {
            let eye = extract::camera_of(scene).position;
            if let Some(v) = self.volumes.volumes.get_mut(t.volume_index) {
                if t.update(&self.gpu, eye, v, &self.passes.volume_build, &settings.voxel)? {
                    self.invalidate_shadow_map();
                }
            }
        }
        // Cubes and voxel shadows draw the face lists, built for one iso value.
        if settings.voxel.mode != crate::settings::VoxelRenderMode::Off {
            self.volumes.refresh_faces(&self.gpu, scene, &self.passes.volume_build, &settings.voxel)?;
        }
        let extent = target.extent;
        let voxelize_now = self.prepare_gpu_voxels(scene, settings)?;
        if voxelize_now {
            self.invalidate_shadow_map();
        }
        let mut data = extract(scene, extent.width, extent.height, settings, frame_index, time);
        if settings.gpu_voxels.enabled && settings.gpu_voxels.hide_meshes && self.gpu_voxels.is_some() {
            data.draws.clear();
            if let Some(sh) = data.shadow.as_mut() {
                sh.draws.clear();
            }
        }
        self.buffers[slot].write(&self.gpu, &data)?;
        self.stats.draws = data.draws.len();
        self.stats.total_instances = data.total_instances;
        self.stats.lights = data.lights.len();
        // Which volumes cast shadows (and their faces) depends on the voxel settings.
        let voxel_key = {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            let v = &settings.voxel;
            (v.mode as u32, v.scalar as u32, v.iso.to_bits(), self.volumes.volumes.len(), settings.gpu_voxels.enabled && self.gpu_voxels.is_some()).hash(&mut h);
            h.finish()
        };
        let shadow_key = data.shadow.as_ref().map(|s| (s.key ^ voxel_key, s.map_size));
        self.data[slot] = Some(data);
        let shadow_map = match (shadow_key, self.scene.is_some()) {
            (Some((key, size)), true) => Some(self.shadow_map_input(key, size, &settings.shadow)?),
            _ => None,
        };
        let exposure = if settings.auto_exposure.enabled { Some(self.exposure_input(time)?) } else { None };
        let eye = extract::camera_of(scene).position;
        let gpu_voxels_in = match (&self.gpu_voxels, settings.gpu_voxels.enabled) {
            (Some(src), true) if src.voxelized => Some((src, voxelize_now)),
            _ => None,
        };
        let Self { passes, buffers, data, scene: scene_gpu, executor, stats, post, volumes, .. } = self;
        let Some(data) = data[slot].as_ref() else { return Err(crate::vk::GfxError::Invalid("frame data missing".into())) };
        let mut g = Graph::new(extent);
        let mut out = g.import("output", target);
        let inputs = FrameInputs { passes, buffers: &buffers[slot], data, scene: scene_gpu.as_ref(), settings, shadow_map, post, exposure, volumes, eye, gpu_voxels: gpu_voxels_in };
        build_frame(&mut g, inputs, &mut out);
        extra(&mut g, &mut out);
        g.export(&out, final_access);
        let compiled = executor.execute(g, rec, slot)?;
        stats.culled_passes = executor.last_culled.clone();
        stats.live_passes = compiled.passes.len();
        stats.transient_bytes = compiled.transient_bytes();
        Ok(compiled)
    }

    /// Slot `slot`'s previous frame `frame` has completed on the GPU.
    pub fn frame_finished(&mut self, slot: usize, frame: u64) {
        self.executor.frame_finished(slot, frame);
    }

    /// GPU milliseconds per pass of the most recently read-back frame.
    pub fn gpu_timings(&self) -> &[(String, f64)] {
        &self.executor.timings
    }

    /// CPU milliseconds per pass spent recording the last frame.
    pub fn cpu_timings(&self) -> &[(String, f64)] {
        &self.executor.cpu_timings
    }

    pub fn graph_images_created(&self) -> usize {
        self.executor.images_created()
    }
}
