//! Global illumination by voxel cone tracing (issue #12; Crassin et al., "Interactive Indirect
//! Illumination Using Voxel Cone Tracing", 2011), bounded-scene layout:
//!
//! 1. The scene's static meshes are voxelized once by the GPU voxelizer (`voxelize_gpu`: packed
//!    R32_UINT colour + normal, owned by `GiVolume`) into a grid fitted to their bounds.
//! 2. `gi.inject` writes direct diffuse light (every light, shadowed by a ray march through the
//!    voxel occupancy) x albedo into mip 0 of the graph-persistent RGBA16F radiance volume
//!    ("gi.radiance"; rgb premultiplied by opacity, a = opacity), and `gi.mip` passes build its
//!    mips: isotropic (one chain) or anisotropic (six directional chains "gi.aniso.*" beside
//!    mip 0, `GiSettings::mips`). Both run only when the lights change (or the volume is fresh /
//!    re-voxelized).
//! 3. `gi.trace` (`passes::gi_trace`, shaders/include/gi.glsl) traces diffuse cones around the
//!    normal, an optional specular cone and cone-traced AO at full or half resolution, and
//!    `gi.temporal` optionally accumulates the trace over frames; the lighting pass
//!    (`LightingFeatures::GI`, `WITH_GI`) upsamples it with depth and normal weights.
//!
//! Emissive meshes are voxelized a second time into an emission volume (their emitted
//! radiance, `VoxelizeContent::Emission`), which the injection adds to mip 0: they light the
//! scene through the cones.
//!
//! With `GiMode::VctTwoBounces` the injection writes a first-bounce volume ("gi.direct", with
//! its own mips or the directional chains) instead, and `gi.bounce` (`passes::gi_bounce`)
//! writes each voxel's direct light plus its albedo times the cones it gathers from that
//! volume into mip 0: the pixels' cones then carry two bounces.
//!
//! Moved instances are voxelized alone over a copy of the static ones (`voxelize`); the scene's
//! solid colour volumes are added to every voxelization (`passes::gi_volume_voxels`).
//!
//! Open scenes and the streamed terrain take camera-centred clipmaps instead of the one volume
//! (`GiLayout::Clipmap`, `clipmap`, `clipmap_passes`).
#![deny(unsafe_code)]
use super::frame::VoxelPasses;
use super::frame_buffers::FrameBuffers;
use super::passes::gi_bounce::GiBounceInputs;
use super::passes::gi_inject::{GiInjectInputs, GiInjectPush};
use super::passes::voxelize_gpu::VoxelizeGpuPass;
pub mod clipmap;
pub mod clipmap_passes;
pub mod keys;
pub mod voxelize;
pub use keys::{bounce_key, light_key, material_key, volumes_key};
pub use voxelize::GiVoxelize;
use super::voxel_volume::{VoxelVolume, VoxelizeGeometry};
use crate::graph::resource::full_mip_count;
use crate::graph::{Graph, Handle, Image, ImageDesc, PassBuilder, PassId};
use crate::scene::Scene;
use crate::settings::{GiMips, GiSettings};
use crate::voxel::voxelize::{GridMapping, Resolution};
use crate::vk::{raw as vk, GfxError, GfxResult, Gpu, SamplerInfo};

pub const RADIANCE_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

/// Push constants of the GI trace (mirrors `GiTrace` in include/gi.glsl; the lighting pass
/// reads the strength, the flags and the trace scale of the same block).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GiTracePush {
    /// xyz: volume corner relative to the camera; w: voxel size.
    pub origin: [f32; 4],
    /// xyz: voxels per axis; w: mip levels.
    pub dims: [f32; 4],
    /// x: diffuse cones, y: tan(half-angle), z: step (x diameter), w: max distance (voxels).
    pub cone: [f32; 4],
    /// x: cone offset (voxels), y: normal offset (voxels), z: strength, w: flags (1 AO, 2 specular).
    pub bias: [f32; 4],
    /// x: AO distance (voxels).
    pub extra: [f32; 4],
    /// x: trace scale (1 full, 2 half resolution), y: 1 = cones turned per pixel and frame.
    pub pad: [f32; 4],
}

/// The scene voxelization GI traces through, and what it holds.
pub struct GiVolume {
    pub geometry: VoxelizeGeometry,
    pub mapping: GridMapping,
    pub resolution: u32,
    pub volume: VoxelVolume,
    /// The emissive meshes' emitted radiance (over `geometry.emissive_max`), voxelized beside
    /// `volume` (its normal image is written, not read); None when nothing emits.
    pub emission: Option<VoxelVolume>,
    /// The packed volume holds a voxelization (false until the first GI frame).
    pub voxelized: bool,
    /// Per instance the voxelizer draws (`voxelize::instance_worlds`): its world matrix when
    /// last voxelized, and whether it has moved since the volume was made (dynamic).
    pub worlds: Vec<glam::DMat4>,
    pub dynamic: Vec<bool>,
    /// The static instances' voxels, made when the first instance moves.
    pub static_volume: Option<VoxelVolume>,
    /// What the next voxelization does.
    pub plan: GiVoxelize,
    /// `gpu_voxels::scene_key` of the geometry.
    pub scene_key: u64,
    /// `material_key` of the materials it was uploaded with.
    pub material_key: u64,
    /// `volumes_key` of the scene volumes last voxelized.
    pub volumes_key: u64,
    /// Key of the lights last injected (None: inject next frame).
    pub light_key: Option<u64>,
}

/// What one frame does with the GI volume.
#[derive(Clone, Copy)]
pub struct GiFrameInput<'a> {
    pub volume: &'a GiVolume,
    /// What to voxelize this frame (None: the volume as it is).
    pub voxelize: Option<GiVoxelize>,
    pub inject: bool,
    /// With temporal accumulation: this frame's camera and the previous frame's.
    pub temporal: Option<(super::passes::taa::TaaFrame, Option<super::passes::taa::TaaFrame>)>,
}

/// How the radiance volume and its chains are sampled: trilinear, transparent black beyond the
/// volume (the default border colour: no clamped edge smearing the boundary's lit surfaces
/// outwards).
pub fn volume_sampler() -> SamplerInfo {
    let border = vk::SamplerAddressMode::CLAMP_TO_BORDER;
    SamplerInfo { wrap_u: border, wrap_v: border, ..SamplerInfo::LINEAR_CLAMP }
}

/// Binds the six directional chains (`passes::gi_inject::ANISO_DIRECTIONS` order) at `bindings`
/// (the shader's gi_aniso_px, _nx, _py, _ny, _pz, _nz).
pub fn bind_chains<'g, 'a>(pass: PassBuilder<'g, 'a>, bindings: [crate::shaders::Binding; 6], chains: &[Handle<Image>; 6]) -> PassBuilder<'g, 'a> {
    bindings.into_iter().zip(chains).fold(pass, |pass, (b, chain)| pass.sampled_with(b, chain, volume_sampler()))
}

impl GiVolume {
    /// Uploads `scene`'s meshes and sizes the grid: `resolution` voxels along the longest side
    /// of their bounds padded by two voxels on every side.
    pub fn new(gpu: &Gpu, pass: &VoxelizeGpuPass, scene: &Scene, resolution: u32) -> GfxResult<Self> {
        let inputs = crate::voxel::input::from_scene(scene);
        let geometry = pass.upload(gpu, &inputs)?;
        let (mut lo, mut hi) = geometry.bounds.ok_or_else(|| GfxError::Invalid("gi: the scene has no finite mesh positions".into()))?;
        // The solid colour volumes are voxelized into the grid too.
        for b in scene.volumes.iter().filter(|v| !v.is_scalar()).map(|v| v.bounds()) {
            for k in 0..3 {
                lo[k] = lo[k].min(b.min[k] as f32);
                hi[k] = hi[k].max(b.max[k] as f32);
            }
        }
        let longest = (0..3).map(|k| hi[k] - lo[k]).fold(0f32, f32::max).max(1e-3);
        let res = resolution.clamp(8, 512);
        let pad = 2.0 * longest / (res as f32 - 4.0).max(1.0);
        let bounds = (lo.map(|v| v - pad), hi.map(|v| v + pad));
        let mapping = GridMapping::fit(bounds, Resolution::Cube(res)).map_err(|e| GfxError::Invalid(format!("gi grid: {e}")))?;
        let volume = VoxelVolume::new(gpu, "gi.voxels", mapping.dims)?;
        let geometry_meshes = geometry.meshes.len();
        let emission = if geometry.emissive_max > 0.0 { Some(VoxelVolume::new(gpu, "gi.emission", mapping.dims)?) } else { None };
        Ok(Self {
            geometry,
            mapping,
            resolution,
            volume,
            emission,
            voxelized: false,
            worlds: voxelize::instance_worlds(scene),
            dynamic: vec![false; geometry_meshes],
            static_volume: None,
            plan: GiVoxelize::Whole,
            scene_key: super::gpu_voxels::scene_key(scene),
            material_key: material_key(scene),
            volumes_key: volumes_key(scene),
            light_key: None,
        })
    }

    pub fn levels(&self) -> u32 {
        let d = self.mapping.dims;
        full_mip_count(vk::Extent3D { width: d[0], height: d[1], depth: d[2] })
    }

    /// The trace's push constants for a camera at `eye`; cone-traced AO gathers within
    /// `ao_radius` world units (the SSAO radius, as the reference's AO term).
    pub fn trace_push(&self, eye: glam::DVec3, s: &GiSettings, ao_radius: f32) -> GiTracePush {
        let longest = self.mapping.dims.iter().copied().max().unwrap_or(1) as f32;
        trace_push(&self.mapping, self.levels(), longest, eye, s, ao_radius)
    }

    /// The second bounce's cones (`passes::gi_bounce`): the settings' cone set and offsets in
    /// voxel units from the voxel centre (through the first-bounce volume and, with
    /// anisotropic mips, its chains), no AO.
    fn bounce_push(&self, s: &GiSettings) -> GiTracePush {
        let t = self.trace_push(glam::DVec3::ZERO, s, 0.0);
        GiTracePush { origin: [0.0, 0.0, 0.0, 1.0], bias: [t.bias[0], t.bias[1], t.bias[2], 0.0], extra: [0.0; 4], pad: [1.0, 0.0, 0.0, 0.0], ..t }
    }
}

/// The trace's push constants over the grid `m` (`levels` mips; cones reach `max_distance` x
/// `longest` voxels, at most twice that) for a camera at `eye`.
pub fn trace_push(m: &GridMapping, levels: u32, longest: f32, eye: glam::DVec3, s: &GiSettings, ao_radius: f32) -> GiTracePush {
    let o = glam::DVec3::from(m.origin.map(f64::from)) - eye;
    let d = m.dims;
    let max_dist = (s.max_distance.max(0.01) * longest).min(2.0 * longest);
    let flags = (s.ao as u32) | ((s.specular as u32) << 1);
    GiTracePush {
        origin: [o.x as f32, o.y as f32, o.z as f32, m.voxel_size[0]],
        dims: [d[0] as f32, d[1] as f32, d[2] as f32, levels as f32],
        cone: [s.cone_count() as f32, s.aperture().tan(), s.step.clamp(0.1, 4.0), max_dist],
        bias: [s.cone_offset.max(0.0), s.bias.max(0.0), s.strength.max(0.0), flags as f32],
        extra: [(ao_radius / m.voxel_size[0].max(1e-9)).clamp(1.0, max_dist), 0.0, 0.0, 0.0],
        pad: [super::passes::gi_trace::trace_scale(s) as f32, s.temporal as u32 as f32, 0.0, 0.0],
    }
}

/// The injection's push constants over the grid `m` (`emissive_max`: the emission volume's
/// scale) for a camera at `eye`.
pub fn inject_push(m: &GridMapping, eye: glam::DVec3, lights: usize, emissive_max: f32) -> GiInjectPush {
    let o = glam::DVec3::from(m.origin.map(f64::from)) - eye;
    let d = m.dims;
    let steps = 2 * (d[0] + d[1] + d[2]);
    GiInjectPush {
        origin: [o.x as f32, o.y as f32, o.z as f32, m.voxel_size[0]],
        dims: [d[0], d[1], d[2], lights as u32],
        // Normal offset 1 voxel, the ray leaves the voxel's own neighbourhood first.
        params: [1.0, 1.0, steps as f32, 0.0],
        pad: [emissive_max, 0.0, 0.0, 0.0],
    }
}

/// What the GI trace reads: the radiance volume (all mips), the six directional chains with
/// anisotropic mips (`passes::gi_inject::ANISO_DIRECTIONS` order), the push constants.
pub struct GiTrace {
    pub radiance: Handle<Image>,
    pub aniso: Option<[Handle<Image>; 6]>,
    pub push: GiTracePush,
}

/// What the GI passes of either layout take from the frame.
#[derive(Clone, Copy)]
pub struct GiPassInputs<'a, 'h> {
    pub frame: &'a FrameBuffers,
    pub lights: usize,
    pub eye: glam::DVec3,
    pub settings: &'h GiSettings,
    /// Cone-traced AO gathers within this distance (world units).
    pub ao_radius: f32,
    /// The sun's static map (not a cascade atlas), used by the injection with
    /// `GiSettings::shadow_map`.
    pub shadow_map: Option<&'h Handle<Image>>,
    /// The scene's solid colour volumes (with clipmaps, the terrain window too), added to the
    /// voxelization.
    pub volumes: &'h [voxelize::GiSceneVolume<'a>],
}

/// Adds the frame's GI passes (voxelization when asked, injection + mips when asked or when a
/// persistent volume is fresh) and returns what the trace reads.
pub fn add_passes<'a>(g: &mut Graph<'a>, p: &'a VoxelPasses, gi: GiFrameInput<'a>, i: &GiPassInputs<'a, '_>) -> Option<GiTrace> {
    let GiPassInputs { frame, lights, eye, settings: s, ao_radius, shadow_map, volumes } = *i;
    let (voxelizer, passes) = (p.voxelize_gpu.as_ref()?, p.gi.as_ref()?);
    let v = gi.volume;
    let desc = ImageDesc::d3(RADIANCE_FORMAT, v.mapping.dims).mips(v.levels());
    let (mut radiance, mut fresh) = g.persistent("gi.radiance", desc);
    // Level 0 of each chain is the size of the radiance volume's mip 1 (dims >= 8: 3+ levels).
    let mut aniso = (s.mips == GiMips::Anisotropic).then(|| {
        let d = v.mapping.dims.map(|x| (x / 2).max(1));
        let desc = ImageDesc::d3(RADIANCE_FORMAT, d).mips(v.levels().saturating_sub(1).max(1));
        super::passes::gi_inject::ANISO_DIRECTIONS.map(|(_, _, dir)| {
            let (h, f) = g.persistent(&format!("gi.aniso.{dir}"), desc);
            fresh |= f;
            h
        })
    });
    if gi.voxelize.is_some() || gi.inject || fresh {
        let (color, normal, emission) = voxelize::add_voxelization(g, voxelizer, passes, v, gi.voxelize, volumes);
        let inputs = GiInjectInputs { frame, color: &color, normal: &normal, emission: emission.as_ref(), shadow_map: shadow_map.filter(|_| s.shadow_map), keep: false, push: inject_push(&v.mapping, eye, lights, v.geometry.emissive_max) };
        if s.mode.bounces() >= 2 {
            // The first bounce goes to its own volume, mipped as the settings ask (the
            // directional chains are built from it here and again from the result below);
            // each voxel gathers it into the radiance volume's mip 0.
            let levels = if aniso.is_some() { 1 } else { v.levels() };
            let (mut direct, _) = g.persistent("gi.direct", ImageDesc::d3(RADIANCE_FORMAT, v.mapping.dims).mips(levels));
            passes.add_inject(g, inputs, &mut direct);
            match aniso.as_mut() {
                Some(chains) => passes.add_aniso_mips(g, &direct, chains, &normal, PassId::GiDirectMip),
                None => passes.add_mips(g, &mut direct, s.opacity_max, PassId::GiDirectMip),
            }
            let bounce = GiBounceInputs { color: &color, normal: &normal, direct: &direct, aniso: aniso.as_ref(), push: v.bounce_push(s) };
            passes.bounce.add(g, bounce, &mut radiance);
        } else {
            passes.add_inject(g, inputs, &mut radiance);
        }
        match aniso.as_mut() {
            // The trace samples the chains for coarse cones and mip 0 for fine ones.
            Some(chains) => passes.add_aniso_mips(g, &radiance, chains, &normal, PassId::GiMipAniso),
            None => passes.add_mips(g, &mut radiance, s.opacity_max, PassId::GiMip),
        }
    }
    Some(GiTrace { radiance, aniso, push: v.trace_push(eye, s, ao_radius) })
}
