//! Accumulate mode for scalar volumes (compute, between lighting and tone mapping): front-to-back
//! compositing through the transfer function onto the lit HDR image (read-modify-write), ending
//! at the G-buffer depth and at opacity 0.99.
#![deny(unsafe_code)]
use crate::gpu_types::VolumePush;
use crate::graph::{Graph, Handle, Image, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::volume_gpu::{VolumeGpu, VolumeHandles};
use crate::shaders::gen::volume_accum_comp as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

pub struct VolumeAccumPass {
    pipeline: Pipeline,
}

impl VolumeAccumPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipeline: Pipeline::compute(gpu, "volume_accum", &shaders.get(sh::FILE)?)? })
    }

    pub fn volume_layout(&self) -> vk::DescriptorSetLayout {
        self.pipeline.set_layout(sh::VOLUME_TEX.set).unwrap_or_default()
    }

    /// Accumulates every volume of the inputs over `hdr` (read and written), behind `depth`.
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: VolumeAccumInputs<'a, '_>) -> VolumeAccumOutputs {
        let p = &self.pipeline;
        let extent = g.output;
        let mut b = g
            .pass(PassId::VolumeAccum, PassKind::Compute)
            .uniform(sh::FRAME, &i.frame.constants)
            .sampled_with(sh::DEPTH_TEX, i.depth, SamplerInfo::NEAREST_CLAMP)
            .storage_rw(sh::HDR, i.hdr);
        for (_, h, _) in &i.volumes {
            b = b.reads(&h.image, Access::Sampled).reads(&h.bricks, Access::Sampled).reads(&h.coarse, Access::Sampled);
        }
        let volumes: Vec<(&'a VolumeGpu, VolumePush)> = i.volumes.iter().map(|(v, _, p)| (*v, *p)).collect();
        b.record(move |ctx| {
                ctx.bind(p)?;
                for (v, push) in &volumes {
                    ctx.rec.bind_set(p, sh::VOLUME_TEX.set, v.accum_set);
                    ctx.rec.push_constants(p, bytemuck::bytes_of(push))?;
                    ctx.rec.dispatch(extent.width.div_ceil(8), extent.height.div_ceil(8), 1);
                }
                Ok(())
            });
        VolumeAccumOutputs
    }
}

pub struct VolumeAccumInputs<'a, 'h> {
    /// The lit image (read and written).
    pub hdr: &'h mut Handle<Image>,
    pub depth: &'h Handle<Image>,
    pub frame: &'a FrameBuffers,
    pub volumes: Vec<(&'a VolumeGpu, &'h VolumeHandles, VolumePush)>,
}

/// The volumes are accumulated into the `hdr` handle of the inputs (nothing new).
pub struct VolumeAccumOutputs;
