//! Debug view ("xray"): one G-buffer channel, linearised depth or reconstructed position.
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use crate::gpu_types::DebugPush;
use crate::graph::{Graph, Handle, Image, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::settings::DebugChannel;
use crate::shaders::gen::{debug_view_frag as sh, fullscreen_vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline, SamplerInfo};

pub struct DebugViewPass {
    pipeline: Pipeline,
}

pub struct DebugViewInputs<'h, 'a> {
    pub gbuffer: &'h GbufferOutputs,
    pub frame: &'a FrameBuffers,
    pub near: f32,
    pub depth_range: f32,
}

impl DebugViewPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format) -> GfxResult<Self> {
        let desc = GraphicsDesc::fullscreen("debug_view", shaders.get(fullscreen_vert::FILE)?, shaders.get(sh::FILE)?, output);
        Ok(Self { pipeline: Pipeline::graphics(gpu, &desc)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: DebugViewInputs<'_, 'a>, channel: DebugChannel, target: &mut Handle<Image>) {
        let push = DebugPush { mode: [channel as u32, 0, 0, 0], params: [i.near, i.depth_range.max(1e-3), 0.0, 0.0] };
        let n = SamplerInfo::NEAREST_CLAMP;
        g.pass(PassId::DebugView, PassKind::Graphics)
            .uniform(sh::FRAME, &i.frame.constants)
            .sampled_with(sh::DEPTH_TEX, &i.gbuffer.depth, n)
            .sampled_with(sh::NORMAL_TEX, &i.gbuffer.normal, n)
            .sampled_with(sh::ALBEDO_TEX, &i.gbuffer.albedo, n)
            .sampled_with(sh::MATERIAL_TEX, &i.gbuffer.material, n)
            .sampled_with(sh::EMISSIVE_TEX, &i.gbuffer.emissive, n)
            .color(target, Some([0.0, 0.0, 0.0, 1.0]))
            .record(move |ctx| {
                ctx.draw_fullscreen(&self.pipeline, bytemuck::bytes_of(&push))
            });
    }
}
