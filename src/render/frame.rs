//! `build_frame`: the ONLY place passes are wired, top to bottom. Passes that the settings do
//! not need are simply not added; passes whose outputs nothing reads are culled by the graph.
#![deny(unsafe_code)]
use super::extract::FrameData;
use super::frame_buffers::FrameBuffers;
use super::passes::debug_image::DebugImagePass;
use super::passes::debug_view::{DebugViewInputs, DebugViewPass};
use super::passes::xray_split::{XraySplitInputs, XraySplitPass};
use super::passes::fxaa::FxaaPass;
use super::passes::shadow::ShadowPass;
use super::passes::shadow_preview::{self, ShadowPreviewInputs, ShadowPreviewPass};
use super::passes::ssao::{SsaoInputs, SsaoPass};
use super::passes::gbuffer::{GbufferInputs, GbufferPass};
use super::passes::lighting::{LightingInputs, LightingPass};
use super::passes::light_cull::LightCullPass;
use super::passes::tonemap::{TonemapInputs, TonemapPass};
use super::passes::bloom::BloomPass;
use super::passes::exposure::{ExposureInput, ExposurePass};
use super::passes::sky::{SkyInputs, SkyPass};
use super::passes::ibl::{lighting_push, IblInputs};
use super::passes::gi_trace::GiTraceInputs;
use super::passes::gi_voxel_view::GiVoxelViewInputs;
use super::passes::taa::{TaaFrame, TaaInputs};
use super::post_assets::{sampled_import, PostImages};
use super::scene_gpu::SceneGpu;
use super::passes::volume_accum::{VolumeAccumInputs, VolumeAccumPass};
use super::passes::volume_build::{VolumeBuildInputs, VolumeBuildPass};
use super::passes::volume_march::{VolumeMarchInputs, VolumeMarchPass};
use super::passes::voxel_raster::{VoxelRasterInputs, VoxelRasterPass};
use super::passes::point_shadow::PointShadowPass;
use super::passes::point_splat::{PointSplatInputs, PointSplatPass};
use super::passes::voxel_shadow::{VoxelShadowInputs, VoxelShadowPass};
use super::passes::terrain_draw::TerrainDrawInputs;
use super::terrain_stream::{FramePlan, TerrainStream};
use super::volume_gpu::{VolumeGpu, VolumeHandles, VolumesGpu};
use crate::settings::{ScalarMode, VoxelRenderMode, VoxelRenderSettings};
use crate::graph::{Graph, Handle, Image, ImageDesc, SizeClass};
use crate::settings::{DebugChannel, RenderSettings, View};
use crate::vk::Access;
use super::gpu_voxels::GpuVoxelSource;
use super::passes::voxel_convert::{VoxelConvertInputs, VoxelConvertPass};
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
    pub xray_split: XraySplitPass,
    pub bloom: BloomPass,
    pub exposure: ExposurePass,
    pub sky: SkyPass,
    pub light_cull: LightCullPass,
    pub ibl: super::passes::ibl::IblPass,
    pub taa: super::passes::taa::TaaPass,
    /// Created the first time a scene has voxels (volumes, a terrain, or GPU voxelization of
    /// its meshes): a mesh-only scene creates none of their pipelines (`Renderer::ensure_passes`).
    pub voxel: Option<VoxelPasses>,
    /// Created the first time a scene has point clouds.
    pub points: Option<PointPasses>,
    /// Created the first time the ShadowMap tool asks for its preview.
    pub shadow_preview: Option<ShadowPreviewPass>,
}

/// The passes that draw, build and voxelize voxel volumes.
pub struct VoxelPasses {
    pub volume_build: VolumeBuildPass,
    pub volume_march: VolumeMarchPass,
    pub volume_accum: VolumeAccumPass,
    /// The passes with geometry shaders: absent on a device without them (or without the
    /// voxelizer's fragment-stage atomics), see `vk::device::EnabledFeatures`.
    pub voxel_raster: Option<VoxelRasterPass>,
    pub voxel_shadow: Option<VoxelShadowPass>,
    pub voxelize_gpu: Option<VoxelizeGpuPass>,
    pub voxel_convert: VoxelConvertPass,
    /// The meshed terrain's GPU cull and quad draw.
    pub terrain_cull: super::passes::terrain_cull::TerrainCullPass,
    pub terrain_draw: super::passes::terrain_draw::TerrainDrawPass,
    pub terrain_shadow: super::passes::terrain_shadow::TerrainShadowPass,
    /// GI injection and mips (with the voxelizer only).
    pub gi: Option<super::passes::gi_inject::GiPasses>,
    /// GI tracing and its temporal accumulation (with the voxelizer only).
    pub gi_trace: Option<super::passes::gi_trace::GiTracePass>,
    /// The radiance volume's voxel view (with the voxelizer only).
    pub gi_voxel_view: Option<super::passes::gi_voxel_view::GiVoxelViewPass>,
}

/// The passes that splat point clouds into the G-buffer and the shadow map.
pub struct PointPasses {
    pub point_splat: PointSplatPass,
    pub point_shadow: PointShadowPass,
}

/// Which optional pass groups a renderer has (or a scene needs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PassNeeds {
    pub voxel: bool,
    pub points: bool,
    pub shadow_preview: bool,
}

impl PassNeeds {
    /// What `scene` needs drawn (GPU voxelization of its meshes asks for `voxel` separately).
    pub fn of(scene: &crate::scene::Scene) -> Self {
        Self { voxel: !scene.volumes.is_empty() || scene.terrain.is_some(), points: !scene.point_clouds.is_empty(), shadow_preview: false }
    }
}

/// The persistent shadow maps this frame (graph `persistent` images of this size, named
/// `shadow_rebuild::MAP_NAMES`): the one lighting reads, and what is drawn into which (the lit
/// map is also rendered whole when its image is fresh).
#[derive(Clone)]
pub struct ShadowMapInput {
    pub size: (u32, u32),
    pub lit: usize,
    pub draw: Option<super::shadow_rebuild::MapDraw>,
    /// Face-list blocks of a volume (index in `volumes`) added since the map was rendered (a
    /// streamed terrain's new chunks): drawn into the kept map when it is not re-rendered.
    pub added: Option<(usize, Vec<u32>)>,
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
    /// Volumes (index into `volumes`, build constants) whose occupancy and faces this frame builds.
    pub builds: Vec<(usize, crate::gpu_types::VolumePush)>,
    pub eye: glam::DVec3,
    /// The GPU-voxelized scene (drawn like a volume) and whether this frame re-voxelizes it.
    pub gpu_voxels: Option<(&'a GpuVoxelSource, bool)>,
    /// The streamed terrain and this frame's plan for its volume: its passes (uploads, shift,
    /// region rebuilds) import the volume instead of `VolumeGpu::import`.
    pub terrain: Option<(&'a TerrainStream, FramePlan)>,
    /// The streamed window volume's index in `volumes` (with or without a plan this frame).
    pub terrain_volume: Option<usize>,
    /// This frame's brick copies of bricked volumes (volume index, plan): the `volume_stream`
    /// pass replaces the volume's import, before every reader.
    pub streams: Vec<(usize, super::volume_stream::StreamPlan)>,
    /// The meshed terrain and this frame's uploads (drawn into the G-buffer after the volumes).
    pub terrain_mesh: Option<(&'a super::terrain_mesh::TerrainMesh, Option<super::terrain_mesh::MeshPlan>)>,
    /// Image-based lighting: the sky changed since its persistent maps were made.
    pub ibl_recompute: bool,
    /// TAA on: this frame's camera and the previous frame's (None: no usable history).
    pub taa: Option<(TaaFrame, Option<TaaFrame>)>,
    /// Voxel cone-traced GI this frame (settings.gi on and a GI volume): its volume and whether
    /// this frame voxelizes / injects.
    pub gi: Option<super::gi::GiFrameInput<'a>>,
    /// GI clipmaps this frame (`GiLayout::Clipmap`) instead of `gi`.
    pub gi_clip: Option<super::gi::clipmap_passes::GiClipInput<'a>>,
    /// Copy this frame's G-buffer depth into the buffer (`Renderer::request_depth_readback`).
    pub depth_readback: Option<&'a crate::vk::Buffer>,
    /// Write the ShadowMap tool's preview of the shadow atlas into this image.
    pub shadow_preview: Option<crate::graph::ImageImport>,
}

/// What a frame made besides its image.
pub struct FrameProducts {
    /// The shadow preview was written: what each of its tiles shows.
    pub shadow_preview: Option<Vec<String>>,
}

/// Which of `all` (the scene's volumes, then the GPU-voxelized scene at `gpu`, a colour volume)
/// the first-hit ray march, the accumulation and the cubes draw this frame (indices into `all`).
pub fn voxel_pass_lists(all: &[&VolumeGpu], gpu: Option<usize>, s: &VoxelRenderSettings) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    let n = all.len();
    match s.mode {
        VoxelRenderMode::Off => (vec![], vec![], vec![]),
        // Bricked volumes have no face lists: marched (first hit) instead of drawn as cubes.
        VoxelRenderMode::Cubes => ((0..n).filter(|&k| all[k].stream.is_some()).collect(), vec![], (0..n).filter(|&k| all[k].stream.is_none()).collect()),
        VoxelRenderMode::RayMarch => {
            let accum = |k: &usize| Some(*k) != gpu && all[*k].scalar && s.scalar.is_projection();
            ((0..n).filter(|k| !accum(k)).collect(), (0..n).filter(accum).collect(), vec![])
        }
    }
}

/// Re-voxelizes the scene's meshes into `src` inside the graph: clear + voxelize_gpu (packed
/// R32_UINT), voxel_convert (render colour, face count reset) and the occupancy / face build
/// into the render volume's graph handles `h`, published for the voxel passes of this and the
/// later frames (which bind the images outside the graph, in pooled sets).
fn add_gpu_voxelize<'a>(g: &mut Graph<'a>, p: &'a VoxelPasses, src: &'a GpuVoxelSource, h: &mut VolumeHandles, index: u16) {
    // A source exists only where the voxelizer does (`Renderer::set_gpu_voxel_source`).
    let Some(voxelize) = p.voxelize_gpu.as_ref() else { return };
    let (packed, normal) = src.volume.import_discard(g, "gpu_voxels.packed");
    let settings = VoxelizeGpuSettings::default();
    let vox = voxelize.add(g, VoxelizeGpuInputs { geometry: &src.geometry, content: super::passes::voxelize_gpu::VoxelizeContent::Albedo, mapping: src.mapping, color: packed, normal, clear: true, meshes: super::passes::voxelize_gpu::MeshSelection::All }, &settings);
    let conv = p.voxel_convert.add(g, VoxelConvertInputs { packed: &vox.color, color: h.image.clone(), indirect: h.indirect.clone(), dims: src.render.dims });
    (h.image, h.indirect) = (conv.color, conv.indirect);
    let built = p.volume_build.add(g, VolumeBuildInputs { volume: &h.image, targets: h.targets(), index, push: src.build_push(), reset_count: false });
    built.export(g);
    h.built(built);
    g.export(&h.image, Access::AnyRead);
    g.export(&vox.color, Access::StorageRead);
    g.export(&vox.normal, Access::StorageRead);
}

/// The meshed terrain's uploads (`terrain_mesh.upload`, when chunks arrived) and its GPU cull
/// for this frame's camera (`terrain_cull`: the indirect arguments `terrain_draw` reads).
fn prepare_terrain_mesh<'a>(
    g: &mut Graph<'a>,
    vp: &'a VoxelPasses,
    tm: &'a super::terrain_mesh::TerrainMesh,
    plan: Option<super::terrain_mesh::MeshPlan>,
    data: &FrameData,
    eye: glam::DVec3,
) -> super::terrain_mesh::TerrainMeshHandles {
    use super::passes::terrain_cull::{cull_push, TerrainCullInputs};
    let mut h = tm.add_passes(g, plan);
    let slots = tm.slots();
    let view_proj = glam::Mat4::from_cols_array_2d(&data.constants.view_proj);
    let push = cull_push(&view_proj, tm.source.terrain_point(eye), tm.source.voxel_size, tm.source.chunk_size(), slots, true);
    vp.terrain_cull.add(g, TerrainCullInputs { table: &h.table, indirect: &mut h.indirect, slots, push });
    g.export(&h.indirect, Access::AnyRead);
    h
}

/// Records the frame's passes; the result is written into `target`.
pub fn build_frame<'a>(g: &mut Graph<'a>, i: FrameInputs<'a>, target: &mut Handle<Image>) -> FrameProducts {
    let p = i.passes;
    let s = i.settings;
    // Every volume's images and buffers in this frame's graph; queued builds (new volumes, a
    // changed iso value) and the GPU voxelization first, so that every reader follows them.
    // (Volumes and a GPU voxel source exist only once the voxel passes do.)
    let vp = p.voxel.as_ref();
    let mut all: Vec<&'a VolumeGpu> = Vec::new();
    let mut handles: Vec<VolumeHandles> = Vec::new();
    let mut gpu_index = None;
    let terrain_volume = i.terrain_volume;
    if let Some(vp) = vp {
        all = i.volumes.volumes.iter().collect();
        let mut terrain = i.terrain;
        let mut streams = i.streams;
        handles = all
            .iter()
            .enumerate()
            .map(|(k, v)| match (terrain.take_if(|(t, _)| t.volume_index == k), streams.iter().position(|(i, _)| *i == k), v.stream.as_ref()) {
                (Some((t, plan)), _, _) => t.add_passes(g, plan, &vp.volume_build, v),
                (None, Some(at), Some(stream)) => {
                    let plan = streams.swap_remove(at).1;
                    super::passes::volume_stream::add(g, super::passes::volume_stream::VolumeStreamInputs { volume: v, stream, plan }).handles
                }
                _ => v.import(g),
            })
            .collect();
        for &(k, push) in &i.builds {
            let Some(h) = handles.get_mut(k) else { continue };
            let built = vp.volume_build.add(g, VolumeBuildInputs { volume: &h.image, targets: h.targets(), index: k as u16, push, reset_count: true });
            built.export(g);
            h.built(built);
        }
        gpu_index = i.gpu_voxels.map(|(src, voxelize)| {
            let mut h = src.render.import(g);
            if voxelize {
                add_gpu_voxelize(g, vp, src, &mut h, all.len() as u16);
            }
            all.push(&src.render);
            handles.push(h);
            all.len() - 1
        });
    }
    let (march, accum, cubes) = voxel_pass_lists(&all, gpu_index, &s.voxel);
    // The meshed terrain's uploads and camera cull, before the shadow map and the G-buffer.
    let mut terrain_mesh = match (i.terrain_mesh, vp) {
        (Some((tm, plan)), Some(vp)) => Some((tm, prepare_terrain_mesh(g, vp, tm, plan, i.data, i.eye))),
        _ => None,
    };
    let voxel_raster = vp.and_then(|v| v.voxel_raster.as_ref());
    let voxel_shadow = vp.and_then(|v| v.voxel_shadow.as_ref());
    // Without geometry shaders there is no cube raster: cubes fall back to the first-hit march.
    let (march, cubes) = if voxel_raster.is_some() { (march, cubes) } else { ([march, cubes].concat(), Vec::new()) };
    let tf = i.volumes.tf_params();
    let shadow = match (i.shadow_map, i.data.shadow.as_ref(), i.scene) {
        (Some(map), Some(frame), Some(scene)) => {
            let desc = ImageDesc::new(super::passes::shadow::SHADOW_FORMAT, SizeClass::Absolute { width: map.size.0, height: map.size.1 });
            let names = super::shadow_rebuild::MAP_NAMES;
            let (mut lit, fresh) = g.persistent(names[map.lit], desc);
            let mut draws: Vec<_> = map.draw.into_iter().collect();
            if fresh && !draws.iter().any(|d| d.map == map.lit && d.first) {
                draws.insert(0, super::shadow_rebuild::MapDraw::whole(map.lit, &frame.cells, frame.origin));
            }
            let drawn_lit = draws.iter().any(|d| d.map == map.lit);
            let sh = super::shadow_draw::ShadowDrawCtx { p, vp, scene, frame, instances: &i.buffers.shadow_instances, march: &march, cubes: &cubes, all: &all, handles: &handles, tf: &tf, s, terrain_volume };
            for d in draws {
                if d.map == map.lit {
                    sh.draw(g, &mut lit, terrain_mesh.as_mut(), &d);
                } else {
                    let (mut next, _) = g.persistent(names[d.map], desc);
                    sh.draw(g, &mut next, terrain_mesh.as_mut(), &d);
                }
            }
            if let (false, Some((tv, blocks))) = (drawn_lit, map.added) {
                // Only new voxels since the map was rendered: drawing them into it is exact.
                for (k, &vi) in march.iter().chain(&cubes).enumerate().filter(|(_, &vi)| vi == tv) {
                    let mut push = all[vi].raster_push(frame.origin, &s.voxel, &tf);
                    push.voxel_size[3] = 1.0;
                    let inputs = VoxelShadowInputs { map: &mut lit, cells: frame.cells.clone(), side: frame.map_size.1, index: k, handles: &handles[vi], volume: all[vi], blocks: Some(blocks.clone()), push };
                    if let Some(vs) = voxel_shadow {
                        vs.add(g, inputs, &s.shadow);
                    }
                }
            }
            Some(lit)
        }
        _ => None,
    };
    // The ShadowMap tool's preview of the atlas (while the tool is open).
    let shadow_preview = match (i.shadow_preview, p.shadow_preview.as_ref(), shadow.as_ref(), i.data.shadow.as_ref()) {
        (Some(img), Some(pass), Some(map), Some(frame)) => {
            pass.add(g, ShadowPreviewInputs { map, cells: frame.cells.len() as u32, side: frame.map_size.1 }, img);
            Some(shadow_preview::cell_labels(frame))
        }
        _ => None,
    };
    let mut gbuffer = p.gbuffer.add(g, GbufferInputs { scene: i.scene, frame: i.buffers, draws: &i.data.draws, parallax: s.parallax.push() }, &s.gbuffer);
    // Voxel volumes into the same G-buffer (none of these passes exists without volumes).
    if let (false, Some(vp)) = (march.is_empty(), vp) {
        let volumes = march.iter().map(|&k| (all[k], &handles[k], all[k].push(i.eye, &s.voxel, &tf, None))).collect();
        vp.volume_march.add(g, VolumeMarchInputs { gbuffer: &mut gbuffer, frame: i.buffers, volumes, near: i.data.constants.camera[0] });
    }
    if let Some(raster) = voxel_raster {
        for (k, &vi) in cubes.iter().enumerate() {
            let v = all[vi];
            raster.add(g, VoxelRasterInputs { gbuffer: &mut gbuffer, frame: i.buffers, index: k, volume: v, handles: &handles[vi], push: v.raster_push(i.eye, &s.voxel, &tf) });
        }
    }
    // The meshed terrain: one multi-draw-indirect of the culled chunks' face ranges.
    if let (Some((tm, h)), Some(vp)) = (terrain_mesh.as_ref(), vp) {
        let push = super::passes::terrain_cull::draw_push(tm.source.terrain_point(i.eye), tm.source.voxel_size, tm.source.lod.tint);
        let inputs = TerrainDrawInputs { gbuffer: &mut gbuffer, frame: i.buffers, quads: &h.quads, table: &h.table, palette: &h.palette, indirect: &h.indirect, slots: tm.slots(), push };
        vp.terrain_draw.add(g, inputs);
    }
    // Point clouds into the same G-buffer (drawn with the meshes: off when the mesh pass is).
    if let (Some(scene), Some(pp)) = (i.scene.filter(|_| s.gbuffer.enabled), p.points.as_ref()) {
        for (k, cloud) in scene.point_clouds.iter().enumerate() {
            pp.point_splat.add(g, PointSplatInputs { gbuffer: &mut gbuffer, frame: i.buffers, constants: &i.data.constants, index: k, cloud, eye: i.eye });
        }
    }
    // The first-hit depth of everything drawn, for the quality metrics (armed frames only).
    if let Some(buffer) = i.depth_readback {
        super::passes::depth_readback::add(g, super::passes::depth_readback::DepthReadbackInputs { depth: &gbuffer.depth, buffer });
    }
    let ssao = s.ssao.enabled.then(|| p.ssao.add(g, SsaoInputs { gbuffer: &gbuffer, frame: i.buffers }, &s.ssao));
    let tiles = s.light_culling.active(i.data.lights.len()).then(|| p.light_cull.add(g, &gbuffer, i.buffers));
    // The loaded sky (for the sky pass and the IBL capture).
    let sky_texture = if s.sky.enabled || s.ibl.enabled { i.post.sky.as_ref().map(|(img, kind)| (g.import("post.sky", sampled_import(img)), *kind)) } else { None };
    let ibl = s.ibl.enabled.then(|| {
        let inputs = IblInputs { frame: i.buffers, texture: sky_texture.as_ref().map(|(h, k)| (h, *k)), recompute: i.ibl_recompute };
        p.ibl.add(g, inputs, &s.sky)
    });
    // The injection may use the sun's map when it covers the whole scene (no cascades).
    let static_map = shadow.as_ref().filter(|_| i.data.shadow.as_ref().is_some_and(|sh| sh.constants.cascade[0] <= 1.0 && sh.constants.camera_offset[3] >= 0.0));
    // The scene's solid colour volumes go into the GI voxelization (not the terrain window or
    // the GPU voxel source: those are not scene objects); listed only on GI frames.
    // The clipmaps take the terrain window too (they follow the camera over it).
    let clip = i.gi_clip.is_some();
    let gi_volumes: Vec<super::gi::voxelize::GiSceneVolume> = all
        .iter()
        .zip(&handles)
        .enumerate()
        .filter(|_| i.gi.is_some() || clip)
        .filter(|(k, (v, _))| (clip || Some(*k) != terrain_volume) && Some(*k) != gpu_index && super::passes::gi_volume_voxels::takes(v))
        .map(|(k, (v, h))| super::gi::voxelize::GiSceneVolume { index: k as u16, volume: v, image: h.image.clone() })
        .collect();
    let gi_temporal = i.gi.map(|gi| gi.temporal).or_else(|| i.gi_clip.as_ref().map(|c| c.temporal));
    let gi_in = super::gi::GiPassInputs { frame: i.buffers, lights: i.data.lights.len(), eye: i.eye, settings: &s.gi, ao_radius: s.ssao.radius, shadow_map: static_map, volumes: &gi_volumes };
    let gi_volume = match (i.gi, i.gi_clip, vp) {
        (_, Some(c), Some(vp)) => super::gi::clipmap_passes::add_passes(g, vp, c, &gi_in),
        (Some(gi), None, Some(vp)) => super::gi::add_passes(g, vp, gi, &gi_in),
        _ => None,
    };
    let gi = match (gi_volume.as_ref(), gi_temporal, vp.and_then(|vp| vp.gi_trace.as_ref())) {
        (Some(volume), Some(temporal), Some(pass)) => Some(pass.add(g, GiTraceInputs { gbuffer: &gbuffer, frame: i.buffers, volume, temporal }, &s.gi)),
        _ => None,
    };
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
            ibl: ibl.as_ref().map(|o| (o, lighting_push(&s.ibl))),
            gi: gi.as_ref(),
        },
    );
    // camera_offset.w: the shadow-casting directional light's index, -1 when only spots cast.
    let main_light = i.data.shadow.as_ref().map(|sh| sh.constants.camera_offset[3]).filter(|&l| l >= 0.0).map(|l| l as usize);
    // The GI xray shows the indirect light only (no sky).
    if s.sky.enabled && !matches!(s.view, View::Xray(DebugChannel::Gi | DebugChannel::GiVoxels)) {
        let inputs = SkyInputs { gbuffer: &gbuffer, frame: i.buffers, lights: &i.data.lights, main_light, texture: sky_texture.as_ref().map(|(h, k)| (h, *k)) };
        p.sky.add(g, inputs, &mut lit.hdr, &s.sky);
    }
    // Accumulated (transfer-function) volumes over the lit image and the sky, before bloom.
    if let (false, Some(vtf), Some(vp)) = (accum.is_empty(), i.volumes.tf.as_ref(), vp) {
        let light = super::passes::volume_accum::shading_light(&i.data.lights, main_light);
        let volumes = accum.iter().map(|&k| (all[k], &handles[k], all[k].push(i.eye, &s.voxel, &tf, light))).collect();
        let table = g.import("volume.tf", sampled_import(&vtf.table_image));
        let preint = match (&vtf.preint_image, s.voxel.preintegrated && s.voxel.scalar == ScalarMode::Accumulate) {
            (Some(img), true) => Some(g.import("volume.tf.preintegrated", sampled_import(img))),
            _ => None,
        };
        vp.volume_accum.add(g, VolumeAccumInputs { hdr: &mut lit.hdr, depth: &gbuffer.depth, frame: i.buffers, volumes, table: &table, preintegrated: preint.as_ref() });
    }
    // TAA on the lit HDR image (sky and accumulated volumes included), before bloom.
    if let Some((now, previous)) = i.taa {
        lit.hdr = p.taa.add(g, TaaInputs { gbuffer: &gbuffer, frame: i.buffers, hdr: &lit.hdr, now, previous }, &s.taa).hdr;
    }
    // The radiance volume's voxels instead of the lit image (then tone mapped as it would be).
    if let (View::Xray(DebugChannel::GiVoxels), Some(volume), Some(pass)) = (s.view, gi_volume.as_ref(), vp.and_then(|vp| vp.gi_voxel_view.as_ref())) {
        lit.hdr = pass.add(g, GiVoxelViewInputs { frame: i.buffers, volume, mip: s.debug.gi_mip }).hdr;
    }
    // Post chain on the HDR image: bloom; the LUT is always bound (identity unless loaded).
    let bloom = s.bloom.enabled.then(|| p.bloom.add(g, &lit.hdr, &s.bloom));
    let lut = g.import("post.lut", sampled_import(&i.post.lut));
    let exposure = match (s.auto_exposure.enabled, i.exposure) {
        (true, Some(e)) => {
            Some(p.exposure.add(g, &lit.hdr, e, &s.auto_exposure))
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
    let light_tiles = s.view == View::Xray(DebugChannel::LightTiles) && tiles.is_some();
    // Whether this frame has the xray's channel (else the view falls back to the lit image).
    let has_channel = intermediate.is_some() || light_tiles || matches!(s.view, View::Xray(c) if c.is_gbuffer());
    let add_channel = |g: &mut Graph<'a>, out: &mut Handle<Image>| match (s.view, intermediate) {
        (_, Some(img)) if rgb_view => p.debug_image.add_rgb(g, img, out),
        (_, _) if light_tiles => {
            if let Some(t) = tiles.as_ref() {
                p.light_cull.add_view(g, t, out, s.light_culling.heat_max);
            }
        }
        (_, Some(img)) => p.debug_image.add(g, img, out),
        (View::Xray(channel), None) => p.debug_view.add(
            g,
            DebugViewInputs { gbuffer: &gbuffer, frame: i.buffers, near: i.data.constants.camera[0], depth_range: s.debug_depth_range.0 },
            channel,
            out,
        ),
        _ => {}
    };
    let add_final = |g: &mut Graph<'a>, tone_in: TonemapInputs<'_>, out: &mut Handle<Image>| {
        if s.aa_mode() == crate::settings::AaMode::Fxaa {
            let format = g.resource(out).format();
            let mut ldr = g.create("tonemap.ldr", ImageDesc::new(format, SizeClass::FULL));
            p.tonemap.add(g, tone_in, &mut ldr, &s.tonemap);
            p.fxaa.add(g, &ldr, out, &s.fxaa);
        } else {
            p.tonemap.add(g, tone_in, out, &s.tonemap);
        }
    };
    match (has_channel, s.debug.split_for(s.view)) {
        // Split screen: the final image | the channel, both full size, composed into the target.
        (true, Some(split)) => {
            let format = g.resource(target).format();
            let mut channel = g.create("xray.channel", ImageDesc::new(format, SizeClass::FULL));
            add_channel(g, &mut channel);
            let mut final_image = g.create("xray.final", ImageDesc::new(format, SizeClass::FULL));
            add_final(g, tone_in, &mut final_image);
            p.xray_split.add(g, XraySplitInputs { final_image: &final_image, channel: &channel, split }, target);
        }
        (true, None) => add_channel(g, target),
        // Final, or an intermediate that this frame does not have: the lit image.
        (false, _) => add_final(g, tone_in, target),
    }
    FrameProducts { shadow_preview }
}
