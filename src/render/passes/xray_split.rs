//! Split-screen xray (the original's): the final image on the left of a split position and the
//! xray channel on the right, composed from two full-size images into the output.
#![deny(unsafe_code)]
use crate::gpu_types::DebugPush;
use crate::graph::{Graph, Handle, Image, PassId};
use crate::shaders::gen::{fullscreen_vert, xray_split_frag as sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline, SamplerInfo};

pub struct XraySplitPass {
    pipeline: Pipeline,
}

pub struct XraySplitInputs<'h> {
    /// The final (tone-mapped) image, same size and format as the output.
    pub final_image: &'h Handle<Image>,
    /// The xray channel's image, same size and format as the output.
    pub channel: &'h Handle<Image>,
    /// Fraction of the width showing the final image (0..=1).
    pub split: f32,
}

/// The pass writes the caller's target only.
pub struct XraySplitOutputs;

impl XraySplitPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format) -> GfxResult<Self> {
        let desc = GraphicsDesc::fullscreen("xray_split", shaders.get(fullscreen_vert::FILE)?, shaders.get(sh::FILE)?, output);
        Ok(Self { pipeline: Pipeline::graphics(gpu, &desc)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: XraySplitInputs<'_>, target: &mut Handle<Image>) -> XraySplitOutputs {
        let push = DebugPush { mode: [0; 4], params: [i.split.clamp(0.0, 1.0), 0.0, 0.0, 0.0] };
        let n = SamplerInfo::NEAREST_CLAMP;
        g.pass(PassId::XraySplit, PassKind::Graphics)
            .sampled_with(sh::FINAL_TEX, i.final_image, n)
            .sampled_with(sh::CHANNEL_TEX, i.channel, n)
            .color(target, Some([0.0, 0.0, 0.0, 1.0]))
            .record(move |ctx| ctx.draw_fullscreen(&self.pipeline, bytemuck::bytes_of(&push)));
        XraySplitOutputs
    }
}
