//! The radiance volume drawn as voxels (`View::Xray(DebugChannel::GiVoxels)`, issue #12 item
//! 3): `gi_voxel_view` walks each camera ray through the voxels of one mip
//! (`DebugSettings::gi_mip`) and composites their radiance front to back, as a cone of that mip
//! sees it (`shaders/gi_voxel_view.comp`). The result replaces the lit HDR image, so exposure
//! and tone mapping apply as to the `gi` xray.
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::gi::GiTrace;
use crate::render::pipeline_cache::ComputeVariants;
use crate::shaders::gen::gi_voxel_view_comp as sh;
use crate::shaders::variants::GI_VOXEL_VIEW;
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind};

pub struct GiVoxelViewPass {
    pipelines: ComputeVariants,
}

pub struct GiVoxelViewInputs<'h, 'a> {
    pub frame: &'a FrameBuffers,
    /// The radiance volume and its chains (`render::gi::add_passes`).
    pub volume: &'h GiTrace,
    /// The mip shown (clamped to the volume's levels).
    pub mip: u32,
}

pub struct GiVoxelViewOutputs {
    pub hdr: Handle<Image>,
}

impl GiVoxelViewPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipelines: ComputeVariants::new(gpu, shaders, &GI_VOXEL_VIEW, "gi_voxel_view")? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: GiVoxelViewInputs<'_, 'a>) -> GiVoxelViewOutputs {
        let mut hdr = g.create("gi.voxel_view", ImageDesc::rgba16f(SizeClass::FULL));
        let extent = g.output;
        let v = i.volume;
        let mut push = v.push;
        push.pad[2] = i.mip.min(v.push.dims[3].max(1.0) as u32 - 1) as f32;
        let linear = crate::render::gi::volume_sampler();
        let mut pass = g
            .pass(PassId::GiVoxelView, PassKind::Compute)
            .uniform(sh::FRAME, &i.frame.constants)
            .sampled_with(sh::GI_VOLUME, &v.radiance, linear)
            .storage_write(sh::HDR_OUT, &mut hdr);
        if let Some(chains) = &v.aniso {
            pass = crate::render::gi::bind_chains(pass, [sh::GI_ANISO_PX, sh::GI_ANISO_NX, sh::GI_ANISO_PY, sh::GI_ANISO_NY, sh::GI_ANISO_PZ, sh::GI_ANISO_NZ], chains);
        }
        let key = v.aniso.is_some() as u32;
        let pipelines = &self.pipelines;
        pass.record(move |ctx| {
            let pipeline = pipelines.get(key)?;
            ctx.bind(pipeline)?;
            ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
            ctx.rec.dispatch(extent.width.div_ceil(8), extent.height.div_ceil(8), 1);
            Ok(())
        });
        GiVoxelViewOutputs { hdr }
    }
}
