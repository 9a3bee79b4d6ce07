//! Tonemap pass: HDR → the output target (exposure, operator, contrast/brightness, gamma).
#![deny(unsafe_code)]
use crate::gpu_types::TonemapPush;
use crate::graph::{Graph, Handle, Image};
use crate::settings::{ToneOperator, TonemapSettings};
use crate::shaders::gen::{fullscreen_vert, tonemap_frag as sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct TonemapPass {
    pipeline: Pipeline,
}

pub struct TonemapInputs<'h> {
    pub hdr: &'h Handle<Image>,
}

impl TonemapPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format) -> GfxResult<Self> {
        let desc = GraphicsDesc::fullscreen("tonemap", shaders.get(fullscreen_vert::FILE)?, shaders.get(sh::FILE)?, output);
        Ok(Self { pipeline: Pipeline::graphics(gpu, &desc)? })
    }

    /// Writes the tone-mapped image into `target` (fully overwritten).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: TonemapInputs<'_>, target: &mut Handle<Image>, s: &TonemapSettings) {
        let (op, exposure) = if s.enabled {
            let op = match s.operator {
                ToneOperator::Reinhard => 0,
                ToneOperator::Uncharted2 => 1,
                ToneOperator::Aces => 2,
                ToneOperator::None => 3,
            };
            (op, s.exposure)
        } else {
            (3, 1.0)
        };
        let push = TonemapPush { params: [exposure, s.gamma, s.contrast, s.brightness], mode: [op, 0, 0, 0] };
        g.pass("tonemap", PassKind::Graphics)
            .sampled(sh::HDR, i.hdr)
            .color(target, Some([0.0, 0.0, 0.0, 1.0]))
            .record(move |ctx| {
                ctx.draw_fullscreen(&self.pipeline, bytemuck::bytes_of(&push))
            });
    }
}
