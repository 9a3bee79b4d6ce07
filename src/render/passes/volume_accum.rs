//! Accumulate mode for scalar volumes (compute, between lighting and tone mapping): front-to-back
//! compositing through the transfer function onto the lit HDR image (read-modify-write), ending
//! at the G-buffer depth and at opacity 0.99.
#![deny(unsafe_code)]
use crate::gpu_types::VolumePush;
use crate::graph::{Graph, Handle, Image};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::volume_gpu::VolumeGpu;
use crate::shaders::gen::volume_accum_comp as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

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

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, hdr: &mut Handle<Image>, depth: &Handle<Image>, frame: &'a FrameBuffers, volumes: Vec<(&'a VolumeGpu, VolumePush)>) {
        let p = &self.pipeline;
        let extent = g.output;
        g.pass("volume_accum", PassKind::Compute)
            .uniform(sh::FRAME, &frame.constants)
            .sampled_with(sh::DEPTH_TEX, depth, SamplerInfo::NEAREST_CLAMP)
            .storage_rw(sh::HDR, hdr)
            .record(move |ctx| {
                ctx.bind(p)?;
                for (v, push) in &volumes {
                    ctx.rec.bind_set(p, sh::VOLUME_TEX.set, v.accum_set);
                    ctx.rec.push_constants(p, bytemuck::bytes_of(push))?;
                    ctx.rec.dispatch(extent.width.div_ceil(8), extent.height.div_ceil(8), 1);
                }
                Ok(())
            });
    }
}
