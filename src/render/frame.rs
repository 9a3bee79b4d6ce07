//! `build_frame`: the ONLY place passes are wired, top to bottom. Passes that the settings do
//! not need are simply not added; passes whose outputs nothing reads are culled by the graph.
#![deny(unsafe_code)]
use super::extract::FrameData;
use super::frame_buffers::FrameBuffers;
use super::passes::debug_image::DebugImagePass;
use super::passes::debug_view::{DebugViewInputs, DebugViewPass};
use super::passes::fxaa::FxaaPass;
use super::passes::shadow::{ShadowInputs, ShadowPass};
use super::passes::ssao::{SsaoInputs, SsaoPass};
use super::passes::gbuffer::{GbufferInputs, GbufferPass};
use super::passes::lighting::{LightingInputs, LightingPass};
use super::passes::light_cull::LightCullPass;
use super::passes::tonemap::{TonemapInputs, TonemapPass};
use super::passes::bloom::BloomPass;
use super::passes::exposure::{ExposureInput, ExposurePass};
use super::passes::sky::{SkyInputs, SkyPass};
use super::post_assets::{sampled_import, PostImages};
use super::scene_gpu::SceneGpu;
use super::passes::volume_accum::VolumeAccumPass;
use super::passes::volume_build::VolumeBuildPass;
use super::passes::volume_march::VolumeMarchPass;
use super::passes::voxel_raster::VoxelRasterPass;
use super::passes::voxel_shadow::VoxelShadowPass;
use super::volume_gpu::{VolumeGpu, VolumesGpu};
use crate::settings::{ScalarMode, VoxelRenderMode, VoxelRenderSettings};
use crate::graph::{Graph, Handle, Image, ImageDesc, ImportedImage, SizeClass};
use crate::settings::{DebugChannel, RenderSettings, View};
use crate::vk::Access;
use super::gpu_voxels::GpuVoxelSource;
use super::passes::voxel_convert::VoxelConvertPass;
use super::passes::voxelize_gpu::{VoxelizeGpuInputs, VoxelizeGpuPass, VoxelizeGpuSettings};

pub struct Passes {
    pub shadow: ShadowPass,
    pub gbuffer: GbufferPass,
    pub ssao: SsaoPass,
    pub lighting: LightingPass,
    pub tonemap: TonemapPass,
    pub fxaa: FxaaPass,
    pub debug_view: DebugViewPass,
    pub debug_image: DebugImagePass,
    pub bloom: BloomPass,
    pub exposure: ExposurePass,
    pub sky: SkyPass,
    pub light_cull: LightCullPass,
    pub volume_build: VolumeBuildPass,
    pub volume_march: VolumeMarchPass,
    pub volume_accum: VolumeAccumPass,
    pub voxel_raster: VoxelRasterPass,
    pub voxel_shadow: VoxelShadowPass,
    pub voxelize_gpu: VoxelizeGpuPass,
    pub voxel_convert: VoxelConvertPass,
}

/// The persistent shadow map this frame, and whether it must be re-rendered.
#[derive(Clone, Copy)]
pub struct ShadowMapInput {
    pub image: ImportedImage,
    pub render: bool,
}

pub struct FrameInputs<'a> {
    pub passes: &'a Passes,
    pub buffers: &'a FrameBuffers,
    pub data: &'a FrameData,
    pub scene: Option<&'a SceneGpu>,
    pub settings: &'a RenderSettings,
    pub shadow_map: Option<ShadowMapInput>,
    /// LUT and sky images of the post chain.
    pub post: &'a PostImages,
    /// The persistent auto-exposure state (when auto exposure is enabled).
    pub exposure: Option<ExposureInput>,
    /// The scene's voxel volumes and the camera position they are placed relative to.
    pub volumes: &'a VolumesGpu,
    pub eye: glam::DVec3,
    /// The GPU-voxelized scene (drawn like a volume) and whether this frame re-voxelizes it.
    pub gpu_voxels: Option<(&'a GpuVoxelSource, bool)>,
}

/// Volumes drawn by the first-hit ray march, by the accumulation, and as cubes this frame.
pub fn voxel_pass_volumes<'v>(volumes: &'v VolumesGpu, s: &VoxelRenderSettings) -> (Vec<&'v VolumeGpu>, Vec<&'v VolumeGpu>, Vec<&'v VolumeGpu>) {
    let all = volumes.volumes.iter();
    match s.mode {
        VoxelRenderMode::Off => (vec![], vec![], vec![]),
        VoxelRenderMode::Cubes => (vec![], vec![], all.collect()),
        VoxelRenderMode::RayMarch => {
            let accum = |v: &&VolumeGpu| v.scalar && s.scalar == ScalarMode::Accumulate;
            (all.clone().filter(|v| !accum(v)).collect(), all.filter(accum).collect(), vec![])
        }
    }
}

/// `voxel_pass_volumes` plus the GPU-voxelized scene (a colour volume: ray-marched or cubes).
pub fn voxel_pass_volumes_with<'v>(volumes: &'v VolumesGpu, gpu_voxels: Option<&'v GpuVoxelSource>, s: &VoxelRenderSettings) -> (Vec<&'v VolumeGpu>, Vec<&'v VolumeGpu>, Vec<&'v VolumeGpu>) {
    let (mut march, accum, mut cubes) = voxel_pass_volumes(volumes, s);
    match (gpu_voxels, s.mode) {
        (Some(src), VoxelRenderMode::RayMarch) => march.push(&src.render),
        (Some(src), VoxelRenderMode::Cubes) => cubes.push(&src.render),
        _ => {}
    }
    (march, accum, cubes)
}

/// Re-voxelizes the scene's meshes into `src` inside the graph: clear + voxelize_gpu (packed
/// R32_UINT), voxel_convert (render colour, face count reset), the occupancy / face build, and
/// voxel_publish (everything readable by the voxel passes, which bind it outside the graph).
fn add_gpu_voxelize<'a>(g: &mut Graph<'a>, p: &'a Passes, src: &'a GpuVoxelSource) {
    let (packed, normal) = src.volume.import_discard(g, "gpu_voxels.packed");
    let settings = VoxelizeGpuSettings::default();
    let vox = p.voxelize_gpu.add(g, VoxelizeGpuInputs { geometry: &src.geometry, mapping: src.mapping, color: packed, normal }, &settings);
    let r = &src.render;
    let discard = |img: &crate::vk::Image| ImportedImage::owned(img, crate::vk::raw::ImageLayout::UNDEFINED, crate::vk::raw::PipelineStageFlags2::ALL_COMMANDS, crate::vk::raw::AccessFlags2::empty());
    let mut color = g.import("gpu_voxels.color", discard(&r.image));
    let mut bricks = g.import("gpu_voxels.bricks", discard(&r.bricks));
    let mut coarse = g.import("gpu_voxels.coarse", discard(&r.coarse));
    p.voxel_convert.add(g, &vox.color, &mut color, &r.indirect, r.dims);
    p.volume_build.add(g, &color, &mut bricks, &mut coarse, &r.faces, &r.indirect, src.build_push());
    p.voxel_convert.add_publish(g, [&color, &bricks, &coarse]);
    for h in [&color, &bricks, &coarse] {
        g.export(h, Access::Sampled);
    }
    g.export(&vox.color, Access::StorageRead);
    g.export(&vox.normal, Access::StorageRead);
}

/// Records the frame's passes; the result is written into `target`.
pub fn build_frame<'a>(g: &mut Graph<'a>, i: FrameInputs<'a>, target: &mut Handle<Image>) {
    let p = i.passes;
    let s = i.settings;
    if let Some((src, true)) = i.gpu_voxels {
        add_gpu_voxelize(g, p, src);
    }
    let gpu_voxels = i.gpu_voxels.map(|(src, _)| src);
    let shadow = match (i.shadow_map, i.data.shadow.as_ref(), i.scene) {
        (Some(map), Some(frame), Some(scene)) => {
            let mut h = g.import("shadow.map", map.image);
            if map.render {
                p.shadow.add(g, ShadowInputs { scene, frame, instances: &i.buffers.shadow_instances }, &mut h, &s.shadow);
                // Solid voxels (first hit or cubes; not accumulated ones) cast shadows too.
                let (march, _, cubes) = voxel_pass_volumes_with(i.volumes, gpu_voxels, &s.voxel);
                let o = frame.constants.camera_offset;
                let shadow_origin = i.eye - glam::DVec3::new(o[0] as f64, o[1] as f64, o[2] as f64);
                for (k, v) in march.into_iter().chain(cubes).enumerate() {
                    let mut push = v.raster_push(shadow_origin, &s.voxel);
                    push.voxel_size[3] = 1.0;
                    p.voxel_shadow.add(g, &mut h, &frame.cells, frame.map_size.1, k, v, push, &s.shadow);
                }
            }
            // Persistent: leave it readable for the next frames.
            g.export(&h, Access::Sampled);
            Some(h)
        }
        _ => None,
    };
    let mut gbuffer = p.gbuffer.add(g, GbufferInputs { scene: i.scene, frame: i.buffers, draws: &i.data.draws, parallax: s.parallax.push() }, &s.gbuffer);
    // Voxel volumes into the same G-buffer (none of these passes exists without volumes).
    let (march, accum, cubes) = voxel_pass_volumes_with(i.volumes, gpu_voxels, &s.voxel);
    if !march.is_empty() {
        let list = march.into_iter().map(|v| (v, v.push(i.eye, &s.voxel))).collect();
        p.volume_march.add(g, &mut gbuffer, i.buffers, list, i.data.constants.camera[0]);
    }
    for (k, v) in cubes.into_iter().enumerate() {
        p.voxel_raster.add(g, &mut gbuffer, i.buffers, k, v, v.raster_push(i.eye, &s.voxel));
    }
    let ssao = s.ssao.enabled.then(|| p.ssao.add(g, SsaoInputs { gbuffer: &gbuffer, frame: i.buffers }, &s.ssao));
    let tiles = s.light_culling.active(i.data.lights.len()).then(|| p.light_cull.add(g, &gbuffer, i.buffers));
    // Every consumer is declared; the graph culls whichever ones do not reach `target`.
    let mut lit = p.lighting.add(
        g,
        LightingInputs {
            gbuffer: &gbuffer,
            frame: i.buffers,
            shadow_map: shadow.as_ref(),
            // Cascades or spot-light cells (a spot-only frame has one cell, but it is not the static map).
            shadow_atlas: i.data.shadow.as_ref().map(|sh| sh.cells.len() > 1 || sh.constants.spot[0] > 0.0).unwrap_or(false),
            ao: ssao.as_ref().map(|a| &a.ao),
            tiles: tiles.as_ref(),
        },
    );
    if s.sky.enabled {
        let texture = i.post.sky.as_ref().map(|(img, kind)| (g.import("post.sky", sampled_import(img)), *kind));
        // camera_offset.w: the shadow-casting directional light's index, -1 when only spots cast.
        let main_light = i.data.shadow.as_ref().map(|sh| sh.constants.camera_offset[3]).filter(|&l| l >= 0.0).map(|l| l as usize);
        let inputs = SkyInputs { gbuffer: &gbuffer, frame: i.buffers, lights: &i.data.lights, main_light, texture: texture.as_ref().map(|(h, k)| (h, *k)) };
        p.sky.add(g, inputs, &mut lit.hdr, &s.sky);
    }
    // Accumulated (transfer-function) volumes over the lit image and the sky, before bloom.
    if !accum.is_empty() {
        let list = accum.into_iter().map(|v| (v, v.push(i.eye, &s.voxel))).collect();
        p.volume_accum.add(g, &mut lit.hdr, &gbuffer.depth, i.buffers, list);
    }
    // Post chain on the HDR image: bloom; the LUT is always bound (identity unless loaded).
    let bloom = s.bloom.enabled.then(|| p.bloom.add(g, &lit.hdr, &s.bloom));
    let lut = g.import("post.lut", sampled_import(&i.post.lut));
    let exposure = match (s.auto_exposure.enabled, i.exposure) {
        (true, Some(e)) => {
            let state = p.exposure.add(g, &lit.hdr, e, &s.auto_exposure);
            // Persistent: the next frame adapts from it.
            g.export(&state, Access::StorageRead);
            Some(state)
        }
        _ => None,
    };
    let tone_in = TonemapInputs { hdr: &lit.hdr, lut: &lut, bloom: bloom.as_ref().map(|b| (&b.bloom, s.bloom.strength)), exposure: exposure.as_ref() };
    let intermediate = match s.view {
        View::Xray(DebugChannel::ShadowMap) => shadow.as_ref(),
        View::Xray(DebugChannel::Ssao) => ssao.as_ref().map(|a| &a.raw),
        View::Xray(DebugChannel::SsaoBlur) => ssao.as_ref().map(|a| &a.ao),
        View::Xray(DebugChannel::BloomBright) => bloom.as_ref().map(|b| &b.bright),
        View::Xray(DebugChannel::Bloom) => bloom.as_ref().map(|b| &b.bloom),
        _ => None,
    };
    let rgb_view = matches!(s.view, View::Xray(DebugChannel::BloomBright | DebugChannel::Bloom));
    match (s.view, intermediate) {
        (_, Some(img)) if rgb_view => p.debug_image.add_rgb(g, img, target),
        (View::Xray(DebugChannel::LightTiles), _) if tiles.is_some() => {
            if let Some(t) = tiles.as_ref() {
                p.light_cull.add_view(g, t, target, s.light_culling.heat_max);
            }
        }
        (_, Some(img)) => p.debug_image.add(g, img, target),
        (View::Xray(channel), None) if channel.is_gbuffer() => p.debug_view.add(
            g,
            DebugViewInputs { gbuffer: &gbuffer, frame: i.buffers, near: i.data.constants.camera[0], depth_range: s.debug_depth_range.0 },
            channel,
            target,
        ),
        // Final, or an intermediate that this frame does not have: the lit image.
        _ if s.fxaa.enabled => {
            let format = g.resource(target).format();
            let mut ldr = g.create("tonemap.ldr", ImageDesc::new(format, SizeClass::FULL));
            p.tonemap.add(g, tone_in, &mut ldr, &s.tonemap);
            p.fxaa.add(g, &ldr, target, &s.fxaa);
        }
        _ => p.tonemap.add(g, tone_in, target, &s.tonemap),
    }
}
