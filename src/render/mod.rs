//! The renderer: owns the pass objects, the per-frame buffers, the scene's GPU copy and the
//! graph executor, and records one frame at a time.
#![deny(unsafe_code)]
pub mod extract;
pub mod frame;
pub mod frame_buffers;
pub mod frame_driver;
pub mod gbuffer_layout;
pub mod headless;
pub mod motion;
pub mod passes;
pub mod pipeline_cache;
pub mod post_assets;
pub mod scene_gpu;
pub mod voxel_volume;
pub mod terrain_lod;
pub mod terrain_mesh;
pub mod terrain_plan;
pub mod terrain_stream;
pub mod volume_bricks;
pub mod volume_gpu;
pub mod volume_stream;
pub mod volume_tf;
pub mod shadow_setup;
pub mod shadow_rebuild;
pub mod shadow_draw;
pub mod accessors;
pub mod brdf;
pub mod ibl;
pub mod cascade_setup;
pub mod gpu_voxels;
pub mod gi;
pub mod gi_clip_prepare;

use crate::graph::{Compiled, Executor, Graph, Handle, Image, ImportedImage, PassId};
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, GfxResult, Gpu, Recorder, FRAMES_IN_FLIGHT};
use extract::{extract, FrameData};
use frame::{build_frame, FrameInputs, PassNeeds, Passes, PointPasses, ShadowMapInput, VoxelPasses};
use frame_buffers::FrameBuffers;
use passes::{debug_image::DebugImagePass, debug_view::DebugViewPass, fxaa::FxaaPass, gbuffer::GbufferPass, lighting::LightingPass, shadow::ShadowPass, ssao::SsaoPass, tonemap::TonemapPass};
use scene_gpu::SceneGpu;

/// What the last recorded frame did (for the UI, tests and benchmarks).
#[derive(Clone, Debug, Default)]
pub struct FrameStats {
    /// Whether the last frame wrote the shadow preview (`set_shadow_preview`).
    pub shadow_preview: bool,
    pub draws: usize,
    pub total_instances: usize,
    /// Instances inside the main camera's frustum (the rest were culled in `extract`).
    pub visible_instances: usize,
    pub lights: usize,
    pub culled_passes: Vec<PassId>,
    pub live_passes: usize,
    /// Bytes of the transient images the compiled graph allocated (after aliasing).
    pub transient_bytes: u64,
}

pub struct Renderer {
    gpu: Gpu,
    shaders: ShaderLibrary,
    passes: Passes,
    output_format: vk::Format,
    executor: Executor,
    buffers: Vec<FrameBuffers>,
    data: Vec<Option<FrameData>>,
    scene: Option<SceneGpu>,
    stats: FrameStats,
    /// Pipelines rebuilt from this shader generation.
    shader_generation: u64,
    /// Last pipeline rebuild error (the previous pipelines stay in use).
    pipeline_error: Option<String>,
    /// Material sets must be rebuilt against the new pipelines' layout (next `record`).
    rebind_materials: bool,
    /// Key of what the persistent shadow map ("shadow.map", owned by the graph executor) holds
    /// (None: must be re-rendered).
    shadow_key: Option<u64>,
    /// The two static maps' state: which one lights, and a time-sliced rebuild in progress.
    shadow_rebuild: shadow_rebuild::ShadowRebuild,
    /// Key of the sky the persistent IBL maps ("ibl.specular", "ibl.sh") were made from (None:
    /// recompute).
    ibl_key: Option<u64>,
    /// TAA: the last frame's camera (None: TAA was off or the history is unusable).
    taa_previous: Option<passes::taa::TaaFrame>,
    /// The instances' world matrices of the previous frame (TAA's per-object motion).
    motion: motion::MotionHistory,
    /// The previous frame's camera for GI's temporal accumulation (while it is on).
    gi_previous: Option<passes::taa::TaaFrame>,
    /// LUT and sky images (identity LUT, procedural sky until `set_post_assets`).
    post: post_assets::PostImages,
    /// Auto exposure: the time of the frame that last adapted the persistent state image
    /// ("exposure.state", owned by the graph executor).
    exposure_time: Option<f32>,
    /// The scene's voxel volumes on the GPU (uploaded by `set_scene`).
    volumes: volume_gpu::VolumesGpu,
    /// Transfer function of scalar volumes from a file (`set_transfer_function`), overriding
    /// the settings' colour map / preset, and a counter bumped whenever it is set.
    transfer_file: Option<crate::scene::transfer::TransferFunction>,
    transfer_generation: u64,
    /// GPU voxelization of the scene's meshes (settings.gpu_voxels), its pending on-demand
    /// request, how many frames voxelized, and the last creation error (with its resolution:
    /// not retried until the resolution or the scene changes).
    gpu_voxels: Option<gpu_voxels::GpuVoxelSource>,
    revoxelize_requested: bool,
    gpu_voxelize_count: u64,
    gpu_voxel_error: Option<(u32, String)>,
    /// The scene's terrain streamed into `volumes` (its last volume), when it has one.
    terrain: Option<terrain_stream::TerrainStream>,
    /// How large scalar volumes are bricked and streamed (taken by the next `set_scene`).
    brick_options: volume_stream::BrickOptions,
    /// The scene's terrain as meshed chunks (`TerrainSource::meshed`) instead.
    terrain_mesh: Option<terrain_mesh::TerrainMesh>,
    /// Voxel cone-traced GI (settings.gi): the scene voxelization, how many frames voxelized /
    /// injected it, and the last creation error (with its resolution: not retried until the
    /// resolution or the scene changes).
    gi: Option<gi::GiVolume>,
    gi_voxelize_count: u64,
    /// Of those, the voxelizations of the dynamic instances alone.
    gi_dynamic_count: u64,
    gi_inject_count: u64,
    gi_error: Option<(u32, String)>,
    /// The GI clipmap (`GiLayout::Clipmap`), and the shape it last failed to be made for.
    gi_clip: Option<gi::clipmap::GiClipmap>,
    gi_clip_error: Option<(gi_clip_prepare::ClipShape, String)>,
    /// The depth readback a bench or test armed for the next frame (`request_depth_readback`).
    depth_readback: Option<passes::depth_readback::DepthTarget>,
    /// The ShadowMap tool's preview image (made when first asked for).
    shadow_preview: Option<passes::shadow_preview::ShadowPreviewImage>,
}

fn build_passes(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format, needs: PassNeeds) -> GfxResult<Passes> {
    Ok(Passes {
        shadow: ShadowPass::new(gpu, shaders)?,
        gbuffer: GbufferPass::new(gpu, shaders)?,
        ssao: SsaoPass::new(gpu, shaders)?,
        lighting: LightingPass::new(gpu, shaders)?,
        tonemap: TonemapPass::new(gpu, shaders, output)?,
        fxaa: FxaaPass::new(gpu, shaders, output)?,
        debug_view: DebugViewPass::new(gpu, shaders, output)?,
        debug_image: DebugImagePass::new(gpu, shaders, output)?,
        xray_split: passes::xray_split::XraySplitPass::new(gpu, shaders, output)?,
        bloom: passes::bloom::BloomPass::new(gpu, shaders)?,
        exposure: passes::exposure::ExposurePass::new(gpu, shaders)?,
        sky: passes::sky::SkyPass::new(gpu, shaders)?,
        light_cull: passes::light_cull::LightCullPass::new(gpu, shaders, output)?,
        ibl: passes::ibl::IblPass::new(gpu, shaders)?,
        taa: passes::taa::TaaPass::new(gpu, shaders)?,
        voxel: needs.voxel.then(|| build_voxel_passes(gpu, shaders)).transpose()?,
        points: needs.points.then(|| build_point_passes(gpu, shaders)).transpose()?,
        shadow_preview: needs.shadow_preview.then(|| passes::shadow_preview::ShadowPreviewPass::new(gpu, shaders)).transpose()?,
    })
}

fn build_voxel_passes(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<VoxelPasses> {
    // Passes whose pipelines need device features that may be missing (see
    // `EnabledFeatures::disabled_message`, logged once when the device is created).
    let f = gpu.device().features;
    let raster = f.missing_for_voxel_raster().is_empty();
    let voxelizer = f.missing_for_gpu_voxelizer().is_empty();
    Ok(VoxelPasses {
        volume_build: passes::volume_build::VolumeBuildPass::new(gpu, shaders)?,
        volume_march: passes::volume_march::VolumeMarchPass::new(gpu, shaders)?,
        volume_accum: passes::volume_accum::VolumeAccumPass::new(gpu, shaders)?,
        voxel_raster: raster.then(|| passes::voxel_raster::VoxelRasterPass::new(gpu, shaders)).transpose()?,
        voxel_shadow: raster.then(|| passes::voxel_shadow::VoxelShadowPass::new(gpu, shaders)).transpose()?,
        voxelize_gpu: voxelizer.then(|| passes::voxelize_gpu::VoxelizeGpuPass::new(gpu, shaders)).transpose()?,
        voxel_convert: passes::voxel_convert::VoxelConvertPass::new(gpu, shaders)?,
        gi: voxelizer.then(|| passes::gi_inject::GiPasses::new(gpu, shaders)).transpose()?,
        gi_trace: voxelizer.then(|| passes::gi_trace::GiTracePass::new(gpu, shaders)).transpose()?,
        gi_voxel_view: voxelizer.then(|| passes::gi_voxel_view::GiVoxelViewPass::new(gpu, shaders)).transpose()?,
        terrain_cull: passes::terrain_cull::TerrainCullPass::new(gpu, shaders)?,
        terrain_draw: passes::terrain_draw::TerrainDrawPass::new(gpu, shaders)?,
        terrain_shadow: passes::terrain_shadow::TerrainShadowPass::new(gpu, shaders)?,
    })
}

fn build_point_passes(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<PointPasses> {
    Ok(PointPasses { point_splat: passes::point_splat::PointSplatPass::new(gpu, shaders)?, point_shadow: passes::point_shadow::PointShadowPass::new(gpu, shaders)? })
}

/// The descriptor-set layouts volumes are allocated against (the voxel passes' own).
fn volume_layouts(vp: &VoxelPasses) -> volume_gpu::VolumeLayouts {
    volume_gpu::VolumeLayouts {
        march: vp.volume_march.volume_layout(),
        accum: vp.volume_accum.volume_layout(),
        // The cube raster's, or on a device without it the march layout (same three bindings;
        // such sets are allocated but never bound).
        raster: vp.voxel_raster.as_ref().map_or_else(|| vp.volume_march.volume_layout(), |p| p.volume_layout()),
    }
}

/// What the IBL capture reads: the background colour (the procedural sky), the loaded sky
/// (its generation), its intensity and rotation. The sun disc is not captured (the sun is the
/// directional light), so moving the sun does not recompute the maps.
fn ibl_sky_key(background: [f32; 4], s: &RenderSettings, sky_generation: u64) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (background.map(f32::to_bits), sky_generation, s.sky.texture_intensity.to_bits(), s.sky.rotation_deg.to_bits()).hash(&mut h);
    h.finish()
}

impl Renderer {
    pub fn new(gpu: &Gpu, output_format: vk::Format) -> GfxResult<Self> {
        let shaders = ShaderLibrary::builtin()?;
        let passes = build_passes(gpu, &shaders, output_format, PassNeeds::default())?;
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
            shadow_key: None,
            shadow_rebuild: Default::default(),
            ibl_key: None,
            taa_previous: None,
            motion: motion::MotionHistory::default(),
            gi_previous: None,
            post: post_assets::PostImages::new(gpu)?,
            exposure_time: None,
            volumes: volume_gpu::VolumesGpu::empty(),
            transfer_file: None,
            transfer_generation: 0,
            gpu_voxels: None,
            revoxelize_requested: false,
            gpu_voxelize_count: 0,
            gpu_voxel_error: None,
            terrain: None,
            brick_options: Default::default(),
            terrain_mesh: None,
            gi: None,
            gi_voxelize_count: 0,
            gi_dynamic_count: 0,
            gi_inject_count: 0,
            gi_error: None,
            gi_clip: None,
            gi_clip_error: None,
            depth_readback: None,
            shadow_preview: None,
        })
    }

    /// Creates the optional pass groups `needs` asks for that do not exist yet (their pipelines
    /// are created here, once: a scene without voxels or point clouds never pays for them).
    pub fn ensure_passes(&mut self, needs: PassNeeds) -> GfxResult<()> {
        if needs.voxel && self.passes.voxel.is_none() {
            self.passes.voxel = Some(build_voxel_passes(&self.gpu, &self.shaders)?);
        }
        if needs.points && self.passes.points.is_none() {
            self.passes.points = Some(build_point_passes(&self.gpu, &self.shaders)?);
        }
        if needs.shadow_preview && self.passes.shadow_preview.is_none() {
            self.passes.shadow_preview = Some(passes::shadow_preview::ShadowPreviewPass::new(&self.gpu, &self.shaders)?);
        }
        Ok(())
    }

    /// The optional pass groups this renderer has created.
    pub fn pass_groups(&self) -> PassNeeds {
        PassNeeds { voxel: self.passes.voxel.is_some(), points: self.passes.points.is_some(), shadow_preview: self.passes.shadow_preview.is_some() }
    }

    /// Uploads `scene` (replacing the previous GPU copy only once the new one is complete).
    pub fn set_scene(&mut self, scene: &Scene, settings: &RenderSettings) -> GfxResult<()> {
        let needs = PassNeeds::of(scene);
        self.ensure_passes(needs)?;
        let gpu_scene = SceneGpu::new(&self.gpu, scene, settings.gbuffer.use_materials, self.passes.gbuffer.material_layout())?;
        self.terrain = None;
        self.terrain_mesh = None;
        self.motion.clear();
        match self.passes.voxel.as_ref().filter(|_| needs.voxel) {
            Some(vp) => {
                let layouts = volume_layouts(vp);
                self.volumes = volume_gpu::VolumesGpu::new(&self.gpu, scene, layouts, &settings.voxel, self.transfer_file.as_ref(), self.transfer_generation, &self.brick_options)?;
                if let Some(src) = scene.terrain.as_ref().filter(|s| s.meshed) {
                    let eye = extract::camera_of(scene).position;
                    self.terrain_mesh = Some(terrain_mesh::TerrainMesh::new(&self.gpu, src, eye)?);
                } else if let Some(src) = &scene.terrain {
                    let eye = extract::camera_of(scene).position;
                    let (mut t, v) = terrain_stream::TerrainStream::new(&self.gpu, src, eye, layouts)?;
                    t.volume_index = self.volumes.volumes.len();
                    self.volumes.volumes.push(v);
                    self.terrain = Some(t);
                }
            }
            None => self.volumes = volume_gpu::VolumesGpu::empty(),
        }
        self.scene = Some(gpu_scene);
        self.invalidate_shadow_map();
        // The GPU voxel source follows the new scene (recreated by the next frame that wants it;
        // frames in flight keep the old one alive through the deletion queue).
        self.gpu_voxels = None;
        self.gpu_voxel_error = None;
        self.gi = None;
        self.gi_error = None;
        self.gi_clip = None;
        self.gi_clip_error = None;
        Ok(())
    }

    /// Where the GPU voxel source's grid is (None without one).
    pub fn gpu_voxel_mapping(&self) -> Option<crate::voxel::voxelize::GridMapping> {
        self.gpu_voxels.as_ref().map(|v| v.mapping)
    }

    /// Re-voxelizes the scene's meshes (GPU voxel source) in the next recorded frame.
    pub fn request_revoxelize(&mut self) {
        self.revoxelize_requested = true;
    }

    /// (Re)creates the GPU voxel source from `scene`'s meshes at `resolution`. On error (e.g. a
    /// resolution above maxImageDimension3D) the previous source stays and is still drawn.
    /// `cube`: a placed cubic grid (min corner, side) instead of the meshes' bounds.
    pub fn set_gpu_voxel_source(&mut self, scene: &Scene, resolution: u32, cube: Option<([f32; 3], f32)>) -> GfxResult<()> {
        self.ensure_passes(PassNeeds { voxel: true, ..Default::default() })?;
        let vp = self.passes.voxel.as_ref().ok_or_else(|| crate::vk::GfxError::Invalid("voxel passes missing after ensure_passes".into()))?;
        let layouts = volume_layouts(vp);
        let Some(voxelizer) = vp.voxelize_gpu.as_ref() else {
            let missing = self.gpu.device().features.missing_for_gpu_voxelizer().join(" and ");
            let e = crate::vk::GfxError::Invalid(format!("GPU voxelization needs the device feature {missing}, which '{}' lacks", self.gpu.device().name()));
            self.gpu_voxel_error = Some((resolution, e.to_string()));
            return Err(e);
        };
        match gpu_voxels::GpuVoxelSource::new(&self.gpu, voxelizer, scene, resolution, cube, layouts) {
            Ok(src) => {
                // Frames in flight may still read the previous source: dropping it defers the
                // destruction of its images and buffers to the current frame's fence.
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
        let cube = scene.main_camera().and_then(|c| s.camera_box(c));
        if !failed && self.gpu_voxels.as_ref().is_none_or(|v| v.resolution != s.resolution || v.placed != cube.is_some()) {
            if let Err(e) = self.set_gpu_voxel_source(scene, s.resolution, cube) {
                log::error!("GPU voxelization: {e}");
            }
        }
        let Some(src) = self.gpu_voxels.as_mut() else { return Ok(false) };
        let vs = passes::voxelize_gpu::VoxelizeGpuSettings { enabled: true, resolution: s.resolution, auto_refresh: s.auto_refresh, ..Default::default() };
        let run = vs.should_run(std::mem::take(&mut self.revoxelize_requested) || !src.voxelized);
        if run && gpu_voxels::scene_key(scene) != src.scene_key {
            // The nodes moved: the voxelizer reads world-space vertices (new host-written
            // buffers; the old ones go to the deletion queue).
            if let Some(voxelizer) = self.passes.voxel.as_ref().and_then(|v| v.voxelize_gpu.as_ref()) {
                src.update_geometry(&self.gpu, voxelizer, scene)?;
            }
        }
        if let (true, Some((min, side))) = (run, cube) {
            // In front of the main camera where it is now (the grid's images stay).
            src.place(min, side);
        }
        if run {
            src.voxelized = true;
            self.gpu_voxelize_count += 1;
        }
        Ok(run)
    }

    /// Before a frame: creates the GI volume as the settings and the scene ask (re-created when
    /// the resolution changes, its geometry re-uploaded and re-voxelized when the meshes move)
    /// and says whether this frame voxelizes and injects. None: no GI this frame.
    fn prepare_gi(&mut self, scene: &Scene, settings: &RenderSettings) -> Option<(Option<gi::GiVoxelize>, bool)> {
        let s = &settings.gi;
        if !self.gi_wanted(settings, crate::settings::GiLayout::Bounded) {
            return None;
        }
        let vp = self.passes.voxel.as_ref()?;
        let voxelizer = vp.voxelize_gpu.as_ref().filter(|_| vp.gi.is_some())?;
        let failed = self.gi_error.as_ref().is_some_and(|(r, _)| *r == s.resolution);
        // A material edit (colour, texture, emission) changes what is voxelized, and whether
        // an emission volume is needed: the volume is made again from the scene.
        let stale = |v: &gi::GiVolume| v.resolution != s.resolution || v.material_key != gi::material_key(scene);
        if !failed && self.gi.as_ref().is_none_or(stale) {
            match gi::GiVolume::new(&self.gpu, voxelizer, scene, s.resolution) {
                Ok(v) => {
                    self.gi = Some(v);
                    self.gi_error = None;
                }
                Err(e) => {
                    log::error!("GI volume: {e}");
                    self.gi_error = Some((s.resolution, e.to_string()));
                }
            }
        }
        let v = self.gi.as_mut()?;
        let scene_key = gpu_voxels::scene_key(scene);
        if scene_key != v.scene_key {
            let inputs = crate::voxel::input::from_scene(scene);
            let moved = v.geometry.update_vertices(&self.gpu, &inputs).and_then(|same| if same { Ok(true) } else { voxelizer.upload(&self.gpu, &inputs).map(|g| v.geometry = g).map(|_| false) });
            // Only the instances that moved are voxelized again (over the others' voxels).
            let planned = moved.and_then(|same| v.plan_moves(&self.gpu, gi::voxelize::instance_worlds(scene), same));
            if let Err(e) = planned {
                log::error!("GI geometry: {e}");
                v.plan = gi::GiVoxelize::Whole;
            }
            v.scene_key = scene_key;
            v.voxelized = false;
        }
        let volumes_key = gi::volumes_key(scene);
        if volumes_key != v.volumes_key {
            v.volumes_key = volumes_key;
            v.voxelized = false;
        }
        let voxelize = (!v.voxelized).then_some(v.plan);
        // The static voxels are made once per change of the dynamic set.
        if let gi::GiVoxelize::Dynamic { .. } = v.plan {
            v.plan = gi::GiVoxelize::Dynamic { static_again: false };
        }
        let key = self.gi_light_key(scene, settings);
        let v = self.gi.as_mut()?;
        let inject = voxelize.is_some() || v.light_key != Some(key);
        v.voxelized = true;
        v.light_key = Some(key);
        self.gi_voxelize_count += voxelize.is_some() as u64;
        self.gi_dynamic_count += matches!(voxelize, Some(gi::GiVoxelize::Dynamic { .. })) as u64;
        self.gi_inject_count += inject as u64;
        Some((voxelize, inject))
    }

    /// Whether this frame traces GI in `layout` (on in the settings, and the voxel pass group it
    /// voxelizes with is made: logged when it cannot be).
    pub(super) fn gi_wanted(&mut self, settings: &RenderSettings, layout: crate::settings::GiLayout) -> bool {
        let s = &settings.gi;
        if !s.enabled() || s.layout != layout {
            return false;
        }
        match self.ensure_passes(PassNeeds { voxel: true, ..Default::default() }) {
            Ok(()) => true,
            Err(e) => {
                log::error!("GI: {e}");
                false
            }
        }
    }

    /// What the GI injection and mips depend on: the lights, the opacity rule and the mips'
    /// layout, the injection's shadows (the sun's static map, and what it is rendered with, or
    /// the march) and the second bounce's cones.
    fn gi_light_key(&self, scene: &Scene, settings: &RenderSettings) -> u64 {
        let s = &settings.gi;
        let key = gi::light_key(scene, extract::camera_of(scene).position) ^ (s.opacity_max.to_bits() as u64).rotate_left(29) ^ ((s.mips as u64) << 61);
        let sh = &settings.shadow;
        let map = s.shadow_map && sh.enabled && !settings.cascades.enabled;
        let key = key ^ ((map as u64) << 60) ^ if map { (sh.resolution as u64).rotate_left(40) ^ (sh.strength.to_bits() as u64).rotate_left(13) } else { 0 };
        key ^ if s.mode.bounces() >= 2 { gi::bounce_key(s) } else { 0 }
    }

    /// How many frames voxelized the GI volume and injected light into it.
    pub fn gi_counts(&self) -> (u64, u64) {
        (self.gi_voxelize_count, self.gi_inject_count)
    }

    /// How many of the GI voxelizations drew only the dynamic instances (over the static voxels).
    pub fn gi_dynamic_voxelizations(&self) -> u64 {
        self.gi_dynamic_count
    }

    /// The transfer function of scalar volumes (e.g. from `scene::transfer::load_transfer_function`),
    /// used instead of the settings' colour map / preset; `None` returns to those. Takes effect
    /// in the next frame.
    pub fn set_transfer_function(&mut self, tf: Option<crate::scene::transfer::TransferFunction>) {
        self.transfer_file = tf;
        self.transfer_generation += 1;
    }

    /// How the next `set_scene` bricks large scalar volumes (budget, uploads per frame, force).
    pub fn set_brick_options(&mut self, o: volume_stream::BrickOptions) {
        self.brick_options = o;
    }

    /// (name, counters) of the bricked volumes: bricks visible / resident / over budget,
    /// resident vs total bytes.
    pub fn brick_stats(&self) -> Vec<(String, volume_stream::BrickStats)> {
        self.volumes.brick_stats()
    }

    /// Loads the post chain's files (LUT, sky images); on error nothing changes and the error
    /// names the file (a `LoadError`).
    pub fn set_post_assets(&mut self, assets: &crate::settings::PostAssets) -> anyhow::Result<()> {
        self.post.load(&self.gpu, assets)
    }

    /// Replaces the colour-grading LUT (decoded texels, see `post_assets::load_lut`).
    pub fn set_lut(&mut self, lut: &[u8]) -> anyhow::Result<()> {
        self.post.set_lut(&self.gpu, lut)
    }

    /// The auto-exposure input of a frame at `time` (seconds since the last adaptation).
    fn exposure_input(&mut self, time: f32) -> passes::exposure::ExposureInput {
        let dt = match self.exposure_time {
            Some(t) if time > t && time - t < 1.0 => time - t,
            _ => 1.0 / 60.0,
        };
        self.exposure_time = Some(time);
        passes::exposure::ExposureInput { dt }
    }

    /// Forces the static shadow map to be re-rendered next frame.
    pub fn invalidate_shadow_map(&mut self) {
        self.shadow_key = None;
        self.shadow_rebuild.invalidate();
    }

    /// Whether the static shadow map is being rebuilt over several frames (or a rebuild is
    /// due): the lit map is not yet this frame's (`shadow_rebuild`).
    pub fn shadow_rebuilding(&self) -> bool {
        self.shadow_rebuild.rebuilding()
    }

    /// This frame's shadow maps: the size, the map lighting reads and what is drawn into which
    /// map (`shadow_rebuild`: its key changed or auto-refresh re-renders it; a streamed
    /// terrain's changes of a static map are rebuilt over several frames). `frame`'s constants
    /// become what lighting reads.
    fn shadow_map_input(&mut self, key: u64, frame: &mut shadow_setup::ShadowFrame, settings: &crate::settings::ShadowSettings, eye: glam::DVec3) -> ShadowMapInput {
        let max = self.gpu.limits().max_image_dimension2_d;
        let size = (frame.map_size.0.clamp(16, max), frame.map_size.1.clamp(16, max));
        let render = settings.auto_refresh || self.shadow_key != Some(key);
        self.shadow_key = Some(key);
        let setup = shadow_rebuild::MapSetup { key, size, constants: frame.constants, origin: frame.origin, cells: frame.cells.clone() };
        // Sliced: a streamed terrain and the static map (no cascades), not re-rendered every
        // frame. The meshed terrain's slots by their shadow quads; the window volume's face-list
        // blocks (built on the GPU: their sizes are not known here) in equal ranges.
        let budget = settings.rebuild_quads as u64;
        let sliced = budget > 0 && !settings.auto_refresh && frame.constants.cascade[0] <= 1.0 && (self.terrain_mesh.is_some() || self.terrain.is_some());
        let mesh = self.terrain_mesh.as_ref();
        let volume_blocks = self.terrain.as_ref().and_then(|t| self.volumes.volumes.get(t.volume_index)).map(|v| v.draws.blocks);
        let plan = self.shadow_rebuild.plan(&setup, render, sliced, eye, |s| match (mesh, volume_blocks) {
            (Some(m), _) => m.shadow_slices(&s.cells, s.origin, budget),
            (None, Some(blocks)) => shadow_rebuild::equal_slices(blocks, shadow_rebuild::VOLUME_REBUILD_SLICES),
            _ => Vec::new(),
        });
        frame.constants = plan.constants;
        ShadowMapInput { size, lit: plan.lit, draw: plan.draw, added: None }
    }

    /// Applies edited material parameters of `scene` (the scene given to `set_scene`) without
    /// reloading it: the material table is re-uploaded if it differs. Returns whether it did.
    pub fn update_materials(&mut self, scene: &Scene, settings: &RenderSettings) -> GfxResult<bool> {
        match self.scene.as_mut() {
            Some(s) => s.update_materials(&self.gpu, scene, settings.gbuffer.use_materials),
            None => Ok(false),
        }
    }

    /// Scene texture `index` was removed (unused by every material): see
    /// `SceneGpu::texture_removed`.
    pub fn texture_removed(&mut self, index: usize) {
        if let Some(s) = self.scene.as_mut() {
            s.texture_removed(index);
        }
    }

    pub fn texture_arrived(&mut self, scene: &Scene, index: usize) -> GfxResult<()> {
        match self.scene.as_mut() {
            Some(s) => s.texture_arrived(&self.gpu, scene, index, self.passes.gbuffer.material_layout()),
            None => Ok(()),
        }
    }

    /// Whether frames write the ShadowMap tool's preview of the shadow atlas (while the tool is
    /// open). The first call that turns it on makes its passes and image.
    pub fn set_shadow_preview(&mut self, on: bool) -> GfxResult<()> {
        if on {
            self.ensure_passes(PassNeeds { shadow_preview: true, ..Default::default() })?;
            if self.shadow_preview.is_none() {
                self.shadow_preview = Some(passes::shadow_preview::ShadowPreviewImage::new(&self.gpu)?);
            }
        }
        if let Some(p) = self.shadow_preview.as_mut() {
            p.enabled = on;
        }
        Ok(())
    }

    /// The shadow preview image (once made), with whether a frame wrote it and its tiles' labels.
    pub fn shadow_preview(&self) -> Option<&passes::shadow_preview::ShadowPreviewImage> {
        self.shadow_preview.as_ref()
    }

    /// Recompiles changed shaders and rebuilds the pipelines. On any failure the previous
    /// pipelines stay and the error is kept in `pipeline_error` / `shaders.errors()`.
    pub fn hot_reload(&mut self) -> Vec<String> {
        let changed = self.shaders.poll_changes();
        if self.shaders.generation != self.shader_generation {
            self.shader_generation = self.shaders.generation;
            match build_passes(&self.gpu, &self.shaders, self.output_format, self.pass_groups()) {
                Ok(p) => {
                    // The GPU voxel source's sets came from the old pipelines: rebuilt on demand
                    // (the old one is destroyed after the frames in flight).
                    self.gpu_voxels = None;
                    self.gi = None;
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

    /// Arms a readback of the next recorded frame's G-buffer depth (D32, reverse-Z) at
    /// `extent` (the frame's size); `take_depth` returns it once that frame has finished.
    /// For benches and tests: the copy is a graph pass, the host waits on the frame's fence.
    pub fn request_depth_readback(&mut self, extent: vk::Extent2D) -> GfxResult<()> {
        match self.depth_readback.as_mut() {
            Some(d) if d.extent == extent => (d.armed, d.recorded) = (true, false),
            _ => self.depth_readback = Some(passes::depth_readback::DepthTarget::new(&self.gpu, extent)?),
        }
        Ok(())
    }

    /// The depth of the frame `request_depth_readback` armed (call after that frame finished),
    /// or None when no armed frame was recorded since.
    pub fn take_depth(&mut self) -> GfxResult<Option<Vec<f32>>> {
        match self.depth_readback.as_mut() {
            Some(d) if d.recorded => {
                d.recorded = false;
                d.values().map(Some)
            }
            _ => Ok(None),
        }
    }

    /// Recompiles one shader (the Shaders tool's Reload) and rebuilds the pipelines if it
    /// compiled; on failure the previous pipelines stay and the error is in `shaders().errors()`.
    pub fn recompile_shader(&mut self, file: &str) -> GfxResult<bool> {
        let ok = self.shaders.recompile(file)?;
        self.hot_reload();
        Ok(ok)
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
        // Streamed terrain: follow the camera, take finished chunks (within the budget) and plan
        // this frame's terrain passes (this slot's staging buffer is free: its fence signalled).
        let mut terrain_added = None;
        if let Some(t) = self.terrain.as_mut() {
            let eye = extract::camera_of(scene).position;
            if let Some(v) = self.volumes.volumes.get_mut(t.volume_index) {
                match t.update(eye, v, slot)? {
                    terrain_stream::Change::None => {}
                    // New chunks only: drawn into the kept shadow map (unless it is re-rendered),
                    // or, while it is being rebuilt, left to the next rebuild.
                    terrain_stream::Change::Added(blocks) => terrain_added = Some((t.volume_index, blocks)),
                    // A window shift: the map is rebuilt (over several frames, `shadow_rebuild`).
                    terrain_stream::Change::Replaced => self.shadow_rebuild.mark_dirty(),
                }
            }
        }
        let terrain_plan = self.terrain.as_mut().and_then(|t| t.take_plan());
        // Meshed terrain: follow the camera, take meshed chunks within the budget.
        let mut mesh_changed = false;
        let mesh_plan = match self.terrain_mesh.as_mut() {
            Some(t) => {
                mesh_changed = t.update(extract::camera_of(scene).position, slot)?;
                t.take_plan()
            }
            None => None,
        };
        // New chunks re-render the static shadow map (they cast shadows too), over several
        // frames (`shadow_rebuild`).
        if mesh_changed {
            self.shadow_rebuild.mark_dirty();
        }
        // Cubes and voxel shadows draw the face lists, built for one iso value.
        if settings.voxel.mode != crate::settings::VoxelRenderMode::Off {
            self.volumes.refresh_faces(&self.gpu, scene, &settings.voxel)?;
            self.volumes.update_transfer(&self.gpu, &settings.voxel, self.transfer_file.as_ref(), self.transfer_generation)?;
            // Bricked volumes: residency for this camera and TF, uploads into this slot's
            // staging buffer (free: its fence signalled).
            self.volumes.update_streams(scene, extract::camera_of(scene).position, &settings.voxel, slot)?;
        }
        let streams = self.volumes.take_stream_plans();
        let extent = target.extent;
        let voxelize_now = self.prepare_gpu_voxels(scene, settings)?;
        let gi_now = self.prepare_gi(scene, settings);
        let gi_clip_now = self.prepare_gi_clip(scene, settings);
        if voxelize_now {
            self.invalidate_shadow_map();
        }
        let mut data = extract(scene, extent.width, extent.height, settings, frame_index, time);
        self.motion.apply(&mut data, extract::camera_of(scene).position, settings.taa.enabled && settings.taa.motion_vectors);
        if settings.gpu_voxels.enabled && settings.gpu_voxels.hide_meshes && self.gpu_voxels.is_some() {
            data.draws.clear();
            if let Some(sh) = data.shadow.as_mut() {
                sh.draws.clear();
            }
        }
        let ibl_key = settings.ibl.enabled.then(|| ibl_sky_key(data.constants.background, settings, self.post.generation));
        self.stats.draws = data.draws.len();
        self.stats.total_instances = data.total_instances;
        self.stats.visible_instances = data.instances.len();
        self.stats.lights = data.lights.len();
        // Which volumes cast shadows (and their faces) depends on the voxel settings.
        let voxel_key = {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            let v = &settings.voxel;
            (v.mode as u32, v.scalar as u32, v.iso.to_bits(), self.volumes.volumes.len(), settings.gpu_voxels.enabled && self.gpu_voxels.is_some()).hash(&mut h);
            h.finish()
        };
        // The shadow maps' plan (it sets the constants lighting reads) before the frame's
        // buffers are written.
        let eye = extract::camera_of(scene).position;
        let shadow_map = match (data.shadow.as_mut(), self.scene.is_some()) {
            (Some(frame), true) => {
                let mut input = self.shadow_map_input(frame.key ^ voxel_key, frame, &settings.shadow, eye);
                // New voxels go into the lit map only when it was drawn with this frame's setup.
                if terrain_added.is_some() && self.shadow_rebuild.rebuilding() {
                    self.shadow_rebuild.mark_dirty();
                } else {
                    input.added = terrain_added;
                }
                Some(input)
            }
            _ => None,
        };
        self.buffers[slot].write(&self.gpu, &data)?;
        if let (Some(_), Some(c)) = (&gi_clip_now, &self.gi_clip) {
            self.buffers[slot].gi_clip.write(0, bytemuck::bytes_of(&c.constants(eye)))?;
        }
        self.data[slot] = Some(data);
        let exposure = if settings.auto_exposure.enabled { Some(self.exposure_input(time)) } else { None };
        let gpu_voxels_in = match (&self.gpu_voxels, settings.gpu_voxels.enabled) {
            (Some(src), true) if src.voxelized => Some((src, voxelize_now)),
            _ => None,
        };
        // The queued volume builds are recorded in the first frame that draws voxels.
        let builds = if settings.voxel.mode != crate::settings::VoxelRenderMode::Off { std::mem::take(&mut self.volumes.pending_builds) } else { Vec::new() };
        let camera = {
            let d = self.data[slot].as_ref();
            passes::taa::TaaFrame { view_proj: d.map(|d| d.unjittered_view_proj).unwrap_or_default(), eye, jitter_uv: d.map(|d| d.jitter_uv).unwrap_or_default() }
        };
        let taa = passes::taa::track(&mut self.taa_previous, settings.taa.enabled, camera);
        let gi_temporal = passes::taa::track(&mut self.gi_previous, settings.gi.enabled() && settings.gi.temporal, camera);
        let ibl_recompute = match ibl_key {
            Some(key) => std::mem::replace(&mut self.ibl_key, Some(key)) != Some(key) || settings.ibl.auto_refresh,
            None => false,
        };
        let Self { passes, buffers, data, scene: scene_gpu, executor, stats, post, volumes, terrain, terrain_mesh, gi: gi_volume, gi_clip, depth_readback, shadow_preview, .. } = self;
        let depth_buffer = match depth_readback.as_mut() {
            Some(d) if d.armed && d.extent == extent => {
                (d.armed, d.recorded) = (false, true);
                Some(&d.buffer)
            }
            _ => None,
        };
        let gi_in = gi_volume.as_ref().zip(gi_now).map(|(volume, (voxelize, inject))| gi::GiFrameInput { volume, voxelize, inject, temporal: gi_temporal });
        let gi_clip_in = gi_clip.as_ref().zip(gi_clip_now).map(|(clipmap, frame)| gi::clipmap_passes::GiClipInput { clipmap, frame, temporal: gi_temporal });
        let Some(data) = data[slot].as_ref() else { return Err(crate::vk::GfxError::Invalid("frame data missing".into())) };
        let mut g = executor.graph(extent);
        let mut out = g.import("output", target);
        // The terrain's uploads and rebuilds replace its volume's import (before every reader).
        let terrain_volume = terrain.as_ref().map(|t| t.volume_index);
        let terrain = terrain.as_ref().zip(terrain_plan);
        let inputs = FrameInputs {
            passes,
            buffers: &buffers[slot],
            data,
            scene: scene_gpu.as_ref(),
            settings,
            shadow_map,
            post,
            exposure,
            volumes,
            builds,
            eye,
            gpu_voxels: gpu_voxels_in,
            terrain_volume,
            terrain,
            streams,
            terrain_mesh: terrain_mesh.as_ref().map(|t| (t, mesh_plan)),
            ibl_recompute,
            taa,
            gi: gi_in,
            gi_clip: gi_clip_in,
            depth_readback: depth_buffer,
            shadow_preview: shadow_preview.as_ref().and_then(|p| p.frame_import()),
        };
        let products = build_frame(&mut g, inputs, &mut out);
        extra(&mut g, &mut out);
        g.export(&out, final_access);
        let compiled = executor.execute(g, rec, slot)?;
        stats.shadow_preview = products.shadow_preview.is_some();
        if let (Some(img), Some(labels)) = (shadow_preview.as_mut(), products.shadow_preview) {
            (img.written, img.labels) = (true, labels);
        }
        stats.culled_passes = executor.last_culled.clone();
        stats.live_passes = compiled.passes.len();
        stats.transient_bytes = compiled.transient_bytes();
        Ok(compiled)
    }

    /// The graph `record` would build for the next frame of `scene` with `settings`, compiled
    /// (culling, usage, aliasing, barriers) but not recorded: no GPU work and no change to the
    /// renderer's per-frame state (the terrain stream, the GPU voxel source and the queued
    /// volume builds are taken as they are; a GPU voxel source voxelizes in the report when it
    /// holds no voxelization yet). `target` only gives the output's format and extent.
    pub fn inspect(&self, scene: &Scene, settings: &RenderSettings, target: ImportedImage, final_access: Access, time: f32) -> GfxResult<crate::graph::GraphReport> {
        let extent = target.extent;
        let mut data = extract(scene, extent.width, extent.height, settings, 0, time);
        if settings.gpu_voxels.enabled && settings.gpu_voxels.hide_meshes && self.gpu_voxels.is_some() {
            data.draws.clear();
            if let Some(sh) = data.shadow.as_mut() {
                sh.draws.clear();
            }
        }
        let max = self.gpu.limits().max_image_dimension2_d;
        let shadow_map = match (data.shadow.as_ref(), self.scene.is_some()) {
            (Some(s), true) => {
                let size = (s.map_size.0.clamp(16, max), s.map_size.1.clamp(16, max));
                // The key also hashes the voxel settings (see `record`): unknown here, so the map
                // is shown re-rendered (whole, into the lit map) unless auto-refresh is off and a
                // key is held.
                let (render, lit) = (settings.shadow.auto_refresh || self.shadow_key.is_none(), self.shadow_rebuild.lit());
                let draw = render.then(|| shadow_rebuild::MapDraw::whole(lit, &s.cells, s.origin));
                Some(ShadowMapInput { size, lit, draw, added: None })
            }
            _ => None,
        };
        let exposure = settings.auto_exposure.enabled.then_some(passes::exposure::ExposureInput { dt: 1.0 / 60.0 });
        let gpu_voxels_in = match (&self.gpu_voxels, settings.gpu_voxels.enabled) {
            (Some(src), true) => Some((src, !src.voxelized)),
            _ => None,
        };
        let builds = if settings.voxel.mode != crate::settings::VoxelRenderMode::Off { self.volumes.pending_builds.clone() } else { Vec::new() };
        let eye = extract::camera_of(scene).position;
        let camera = passes::taa::TaaFrame { view_proj: data.unjittered_view_proj, eye, jitter_uv: data.jitter_uv };
        let mut g = self.executor.graph(extent);
        let mut out = g.import("output", target);
        let inputs = FrameInputs {
            passes: &self.passes,
            buffers: &self.buffers[0],
            data: &data,
            scene: self.scene.as_ref(),
            settings,
            shadow_map,
            post: &self.post,
            exposure,
            volumes: &self.volumes,
            builds,
            eye,
            gpu_voxels: gpu_voxels_in.filter(|(src, now)| src.voxelized || *now),
            terrain: None,
            terrain_volume: self.terrain.as_ref().map(|t| t.volume_index),
            streams: Vec::new(),
            terrain_mesh: self.terrain_mesh.as_ref().map(|t| (t, None)),
            ibl_recompute: settings.ibl.enabled && self.ibl_key.is_none(),
            taa: settings.taa.enabled.then_some((camera, self.taa_previous)),
            // The GI volume as it is (voxelized and injected when it holds nothing yet).
            gi: self.gi.as_ref().filter(|_| settings.gi.enabled()).map(|volume| {
                let temporal = settings.gi.temporal.then_some((camera, self.gi_previous));
                gi::GiFrameInput { volume, voxelize: (!volume.voxelized).then_some(volume.plan), inject: volume.light_key.is_none(), temporal }
            }),
            gi_clip: None,
            depth_readback: None,
            shadow_preview: self.shadow_preview.as_ref().and_then(|p| p.frame_import()),
        };
        build_frame(&mut g, inputs, &mut out);
        g.export(&out, final_access);
        let compiled = self.executor.compile(&mut g)?;
        Ok(crate::graph::GraphReport::new(&g, &compiled))
    }

    /// Slot `slot`'s previous frame `frame` has completed on the GPU.
    pub fn frame_finished(&mut self, slot: usize, frame: u64) {
        self.executor.frame_finished(slot, frame);
        self.volumes.note_build_times(&self.executor.timings);
    }

    /// GPU milliseconds per pass of the most recently read-back frame.
    pub fn gpu_timings(&self) -> &[(PassId, f64)] {
        &self.executor.timings
    }

    /// CPU milliseconds per pass spent recording the last frame.
    pub fn cpu_timings(&self) -> &[(PassId, f64)] {
        &self.executor.cpu_timings
    }

    /// Keep a report of every executed frame graph (`last_graph`).
    pub fn capture_graph(&mut self, on: bool) {
        self.executor.capture = on;
        if !on {
            self.executor.last_report = None;
        }
    }

    /// Whether executed frame graphs are being reported (`capture_graph`).
    pub fn capturing_graph(&self) -> bool {
        self.executor.capture
    }

    /// The last executed frame graph (passes, resources, accesses), when `capture_graph` is on.
    pub fn last_graph(&self) -> Option<&crate::graph::GraphReport> {
        self.executor.last_report.as_ref()
    }

    pub fn graph_images_created(&self) -> usize {
        self.executor.images_created()
    }
}

