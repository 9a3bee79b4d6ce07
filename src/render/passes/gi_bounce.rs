//! GI second bounce (`GiMode::VctTwoBounces`, `shaders/gi_bounce.comp`): per occupied voxel,
//! diffuse cones about its normal through the first-bounce volume ("gi.direct": the injected
//! direct light, with isotropic mips or the six directional chains built from it: variant
//! `shaders::variants::GI_BOUNCE`), written as direct + albedo x gathered into mip 0 of the
//! radiance volume the frame's trace reads. It runs with the injection (only when the lights
//! change or the volume is fresh), so a static scene pays for it once.
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image, ImageRange, PassId};
use crate::render::gi::GiTracePush;
use crate::shaders::gen::gi_bounce_comp as b;
use crate::shaders::ShaderLibrary;
use crate::render::pipeline_cache::ComputeVariants;
use crate::shaders::variants::GI_BOUNCE;
use crate::vk::{GfxResult, Gpu, PassKind};

pub struct GiBouncePass {
    pipelines: ComputeVariants,
}

pub struct GiBounceInputs<'h> {
    /// The voxelizer's packed colour and normal volumes (R32_UINT).
    pub color: &'h Handle<Image>,
    pub normal: &'h Handle<Image>,
    /// The first-bounce radiance volume: with all its isotropic mips, or mip 0 alone with
    /// the directional chains built from it (`ANISO_DIRECTIONS` order).
    pub direct: &'h Handle<Image>,
    pub aniso: Option<&'h [Handle<Image>; 6]>,
    /// The cones: origin (0, 0, 0, 1) (voxel units), the volume's dims and levels, the GI
    /// settings' cone set, offsets and strength (`GiVolume::bounce_push`).
    pub push: GiTracePush,
}

impl GiBouncePass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipelines: ComputeVariants::new(gpu, shaders, &GI_BOUNCE, "gi_bounce")? })
    }

    /// Writes mip 0 of `radiance` (the same size as `direct`'s mip 0).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: GiBounceInputs<'_>, radiance: &mut Handle<Image>) {
        let push = i.push;
        let d = push.dims.map(|x| x as u32);

        let linear = crate::render::gi::volume_sampler();
        let pipelines = &self.pipelines;
        let mut pass = g
            .pass(PassId::GiBounce, PassKind::Compute)
            .storage_read(b::COLOR_VOLUME, i.color)
            .storage_read(b::NORMAL_VOLUME, i.normal)
            .sampled_with(b::DIRECT_VOLUME, i.direct, linear)
            .storage_write_range(b::RADIANCE_OUT, radiance, ImageRange::mip(0));
        if let Some(chains) = i.aniso {
            pass = crate::render::gi::bind_chains(pass, [b::GI_ANISO_PX, b::GI_ANISO_NX, b::GI_ANISO_PY, b::GI_ANISO_NY, b::GI_ANISO_PZ, b::GI_ANISO_NZ], chains);
        }
        let key = i.aniso.is_some() as u32;
        pass.record(move |ctx| pipelines.dispatch_voxels(ctx, key, bytemuck::bytes_of(&push), [d[0], d[1], d[2]]));
    }
}
