//! GI passes over the radiance volume (`render::gi`): `gi_inject` (direct light x albedo per
//! voxel of the scene voxelization into mip 0, shadows by a ray march through the voxel
//! occupancy, or for the sun by its static shadow map: `GiSettings::shadow_map`, variant
//! `shaders::variants::GI_INJECT`) and one `gi_mip` pass per further mip level (isotropic 2x2x2 mean, sampling mip
//! N-1 through a view while writing mip N), or with anisotropic mips six directional chains
//! (`gi_mip_aniso`, one pass per direction and level).
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image, ImageRange, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::shaders::gen::{gi_inject_comp as inj, gi_mip_aniso_comp as aniso, gi_mip_comp as mip};
use crate::shaders::ShaderLibrary;
use crate::render::pipeline_cache::ComputeVariants;
use crate::shaders::variants::{GI_INJECT, GI_MIP_ANISO};
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

/// Push constants of `gi_inject.comp` (64 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GiInjectPush {
    /// xyz: volume corner relative to the camera; w: voxel size.
    pub origin: [f32; 4],
    /// xyz: voxels per axis; w: light count.
    pub dims: [u32; 4],
    /// x: shadow-ray normal offset (voxels), y: shadow-ray start (voxels), z: max steps.
    pub params: [f32; 4],
    /// x: the emission volume's scale, y: the first z texel written (a clipmap level).
    pub pad: [f32; 4],
}

pub struct GiPasses {
    /// The second bounce (`GiMode::VctTwoBounces`).
    pub bounce: super::gi_bounce::GiBouncePass,
    /// Scene volumes into the voxelization.
    pub volume_voxels: super::gi_volume_voxels::GiVolumeVoxelsPass,
    inject: ComputeVariants,
    mip: Pipeline,
    mip_aniso: ComputeVariants,
}

/// The six directions of travel of the anisotropic chains, in their order: (axis, sign, name).
pub const ANISO_DIRECTIONS: [(i32, i32, &str); 6] = [(0, 1, "+x"), (0, -1, "-x"), (1, 1, "+y"), (1, -1, "-y"), (2, 1, "+z"), (2, -1, "-z")];

pub struct GiInjectInputs<'h, 'a> {
    pub frame: &'a FrameBuffers,
    /// The voxelizer's packed colour and normal volumes (R32_UINT, GENERAL).
    pub color: &'h Handle<Image>,
    pub normal: &'h Handle<Image>,
    /// The emission volume (packed R32_UINT, emitted radiance over `push.pad.x`), when
    /// anything emits (variant `WITH_EMISSION`).
    pub emission: Option<&'h Handle<Image>>,
    /// The sun's static shadow map (its constants are in `frame.shadow`); None: every light
    /// is shadowed by the occupancy march.
    pub shadow_map: Option<&'h Handle<Image>>,
    /// The pass writes one clipmap level of mip 0 (from z = `push.pad[1]`) and keeps the rest.
    pub keep: bool,
    pub push: GiInjectPush,
}

impl GiPasses {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self {
            bounce: super::gi_bounce::GiBouncePass::new(gpu, shaders)?,
            volume_voxels: super::gi_volume_voxels::GiVolumeVoxelsPass::new(gpu, shaders)?,
            inject: ComputeVariants::new(gpu, shaders, &GI_INJECT, "gi_inject")?,
            mip: Pipeline::compute(gpu, "gi_mip", &shaders.get(mip::FILE)?)?,
            mip_aniso: ComputeVariants::new(gpu, shaders, &GI_MIP_ANISO, "gi_mip_aniso")?,
        })
    }

    /// Injection into mip 0 of `radiance`.
    pub fn add_inject<'a>(&'a self, g: &mut Graph<'a>, i: GiInjectInputs<'_, 'a>, radiance: &mut Handle<Image>) {
        let d = i.push.dims;
        let push = i.push;
        let pipelines = &self.inject;
        let mut pass = g
            .pass(PassId::GiInject, PassKind::Compute)
            .uniform(inj::FRAME, &i.frame.constants)
            .storage_buffer(inj::LIGHTS, &i.frame.lights)
            .storage_read(inj::COLOR_VOLUME, i.color)
            .storage_read(inj::NORMAL_VOLUME, i.normal);
        pass = match i.keep {
            true => pass.storage_rw_range(inj::RADIANCE_OUT, radiance, ImageRange::mip(0)),
            false => pass.storage_write_range(inj::RADIANCE_OUT, radiance, ImageRange::mip(0)),
        };
        if let Some(map) = i.shadow_map {
            pass = pass.uniform(inj::SHADOW, &i.frame.shadow).sampled_with(inj::SHADOW_MAP, map, SamplerInfo::NEAREST_CLAMP);
        }
        if let Some(e) = i.emission {
            pass = pass.storage_read(inj::EMISSION_VOLUME, e);
        }
        let key = i.shadow_map.is_some() as u32 | (i.emission.is_some() as u32) << 1;
        pass.record(move |ctx| pipelines.dispatch_voxels(ctx, key, bytemuck::bytes_of(&push), [d[0], d[1], d[2]]));
    }

    /// Mips 1..levels of `radiance` from mip 0, one pass per level (`opacity_max`: see
    /// `GiSettings::opacity_max`), each named `id(level)`.
    pub fn add_mips<'a>(&'a self, g: &mut Graph<'a>, radiance: &mut Handle<Image>, opacity_max: f32, id: fn(u16) -> PassId) {
        let push = [opacity_max, 0.0, 0.0, 0.0];
        let shape = g.shape(radiance);
        for m in 1..shape.mip_levels {
            let e = shape.mip_extent(m);
            let p = &self.mip;
            let src = radiance.clone();
            g.pass(id(m as u16), PassKind::Compute)
                .sampled_range(mip::SRC_MIP, &src, ImageRange::mip(m - 1), SamplerInfo::NEAREST_CLAMP)
                .storage_write_range(mip::DST_MIP, radiance, ImageRange::mip(m))
                .record(move |ctx| {
                    ctx.bind(p)?;
                    ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                    ctx.rec.dispatch(e.width.div_ceil(4), e.height.div_ceil(4), e.depth.div_ceil(4));
                    Ok(())
                });
        }
    }

    /// The six directional chains (`ANISO_DIRECTIONS` order) from mip 0 of `radiance`: level 0
    /// of each chain (the size of the radiance volume's mip 1) from the isotropic voxels, each
    /// further level from the one above it; the passes are named `id(level * 6 + direction)`.
    /// `normal`: the voxelizer's packed normal volume, so level 0 sees each voxel's light only
    /// from the side its surface faces (variant `WITH_FACING`; the further levels are plain).
    pub fn add_aniso_mips<'a>(&'a self, g: &mut Graph<'a>, radiance: &Handle<Image>, chains: &mut [Handle<Image>; 6], normal: &Handle<Image>, id: fn(u16) -> PassId) {
        let levels = g.shape(&chains[0]).mip_levels;
        for level in 0..levels {
            for (d, chain) in chains.iter_mut().enumerate() {
                let e = g.shape(chain).mip_extent(level);
                let push = [ANISO_DIRECTIONS[d].0, ANISO_DIRECTIONS[d].1, 0, 0];
                let p = &self.mip_aniso;
                let (src, src_mip) = if level == 0 { (radiance.clone(), 0) } else { (chain.clone(), level - 1) };
                let facing = (level == 0).then_some(normal);
                let mut pass = g
                    .pass(id((level * 6 + d as u32) as u16), PassKind::Compute)
                    .sampled_range(aniso::SRC_MIP, &src, ImageRange::mip(src_mip), SamplerInfo::NEAREST_CLAMP)
                    .storage_write_range(aniso::DST_MIP, chain, ImageRange::mip(level));
                if let Some(n) = facing {
                    pass = pass.storage_read(aniso::NORMAL_VOLUME, n);
                }
                let key = facing.is_some() as u32;
                pass.record(move |ctx| p.dispatch_voxels(ctx, key, bytemuck::bytes_of(&push), [e.width, e.height, e.depth]));
            }
        }
    }
}
