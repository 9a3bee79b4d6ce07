//! FXAA pass: anti-aliases the tone-mapped image into the output (or paints detected edges).
#![deny(unsafe_code)]
use crate::gpu_types::FxaaPush;
use crate::graph::{Graph, Handle, Image, PassId};
use crate::settings::FxaaSettings;
use crate::shaders::gen::{fullscreen_vert, fxaa_frag as sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct FxaaPass {
    pipeline: Pipeline,
}

impl FxaaPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format) -> GfxResult<Self> {
        let desc = GraphicsDesc::fullscreen("fxaa", shaders.get(fullscreen_vert::FILE)?, shaders.get(sh::FILE)?, output);
        Ok(Self { pipeline: Pipeline::graphics(gpu, &desc)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, ldr: &Handle<Image>, target: &mut Handle<Image>, s: &FxaaSettings) {
        let e = g.extent(ldr);
        let push = FxaaPush {
            params: [s.subpixel.clamp(0.0, 1.0), s.edge_threshold.max(0.0), s.edge_threshold_min.max(0.0), s.show_edges as u32 as f32],
            texel: [1.0 / e.width as f32, 1.0 / e.height as f32, 0.0, 0.0],
        };
        g.pass(PassId::Fxaa, PassKind::Graphics).sampled(sh::LDR, ldr).color(target, Some([0.0, 0.0, 0.0, 1.0])).record(move |ctx| {
            ctx.draw_fullscreen(&self.pipeline, bytemuck::bytes_of(&push))
        });
    }
}
