//! Xray of an intermediate image (shadow map, SSAO before and after the blur): its red channel
//! as grey, filling the output.
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image, PassId};
use crate::shaders::gen::{debug_image_frag as sh, debug_image_rgb_frag, fullscreen_vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline, SamplerInfo};

pub struct DebugImagePass {
    pipeline: Pipeline,
    /// HDR colour images (bloom): rgb, Reinhard-compressed.
    rgb: Pipeline,
}

impl DebugImagePass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format) -> GfxResult<Self> {
        let desc = GraphicsDesc::fullscreen("debug_image", shaders.get(fullscreen_vert::FILE)?, shaders.get(sh::FILE)?, output);
        let rgb = GraphicsDesc::fullscreen("debug_image.rgb", shaders.get(fullscreen_vert::FILE)?, shaders.get(debug_image_rgb_frag::FILE)?, output);
        Ok(Self { pipeline: Pipeline::graphics(gpu, &desc)?, rgb: Pipeline::graphics(gpu, &rgb)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, image: &Handle<Image>, target: &mut Handle<Image>) {
        g.pass(PassId::DebugImage, PassKind::Graphics)
            .sampled_with(sh::IMAGE_TEX, image, SamplerInfo::NEAREST_CLAMP)
            .color(target, Some([0.0, 0.0, 0.0, 1.0]))
            .record(move |ctx| {
                ctx.draw_fullscreen(&self.pipeline, &[])
            });
    }

    /// Shows an HDR colour image (rgb / (1 + rgb)).
    pub fn add_rgb<'a>(&'a self, g: &mut Graph<'a>, image: &Handle<Image>, target: &mut Handle<Image>) {
        g.pass(PassId::DebugImage, PassKind::Graphics)
            .sampled_with(debug_image_rgb_frag::IMAGE_TEX, image, SamplerInfo::NEAREST_CLAMP)
            .color(target, Some([0.0, 0.0, 0.0, 1.0]))
            .record(move |ctx| ctx.draw_fullscreen(&self.rgb, &[]));
    }
}
