//! Tonemap pass: HDR (+ bloom) → the output target (exposure manual or adapted, operator,
//! contrast/brightness, colour-grading LUT, gamma). One pipeline per combination of bloom and
//! auto exposure (`tonemap[_bloom][_auto].frag`), so a disabled feature binds nothing.
#![deny(unsafe_code)]
use crate::gpu_types::TonemapPush;
use crate::graph::{Graph, Handle, Image, PassId};
use crate::settings::{ToneOperator, ToneOutput, TonemapSettings};
use crate::shaders::gen::{fullscreen_vert, tonemap_auto_frag, tonemap_bloom_auto_frag, tonemap_bloom_frag, tonemap_frag as sh};
use crate::shaders::{Binding, ShaderLibrary};
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline, SamplerInfo};

pub struct TonemapPass {
    /// Indexed by `bloom as usize | (auto_exposure as usize) << 1`.
    pipelines: Vec<Pipeline>,
}

pub struct TonemapInputs<'h> {
    pub hdr: &'h Handle<Image>,
    /// The 16^3 colour-grading LUT (identity unless one was loaded); sampled when `lut` is on.
    pub lut: &'h Handle<Image>,
    /// The blurred bloom and its strength.
    pub bloom: Option<(&'h Handle<Image>, f32)>,
    /// The 1x1 adapted-exposure image.
    pub exposure: Option<&'h Handle<Image>>,
}

const BLOOM_TEX: Binding = tonemap_bloom_frag::BLOOM_TEX;
const EXPOSURE_TEX: Binding = tonemap_auto_frag::EXPOSURE_TEX;

impl TonemapPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format) -> GfxResult<Self> {
        let mut pipelines = Vec::new();
        for (name, file) in [
            ("tonemap", sh::FILE),
            ("tonemap.bloom", tonemap_bloom_frag::FILE),
            ("tonemap.auto", tonemap_auto_frag::FILE),
            ("tonemap.bloom_auto", tonemap_bloom_auto_frag::FILE),
        ] {
            let desc = GraphicsDesc::fullscreen(name, shaders.get(fullscreen_vert::FILE)?, shaders.get(file)?, output);
            pipelines.push(Pipeline::graphics(gpu, &desc)?);
        }
        Ok(Self { pipelines })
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
        let output = match s.output {
            ToneOutput::Srgb => 0,
            ToneOutput::Gamma => 1,
        };
        let strength = i.bloom.map(|(_, k)| if k.is_finite() { k.max(0.0) } else { 0.0 }).unwrap_or(0.0);
        let push = TonemapPush { params: [exposure, s.gamma, s.contrast, s.brightness], mode: [op, s.lut as u32, output, 0], post: [strength, 0.0, 0.0, 0.0] };
        let mut pass = g.pass(PassId::Tonemap, PassKind::Graphics).sampled(sh::HDR, i.hdr).sampled(sh::LUT, i.lut);
        if let Some((bloom, _)) = i.bloom {
            pass = pass.sampled(BLOOM_TEX, bloom);
        }
        if let Some(e) = i.exposure {
            pass = pass.sampled_with(EXPOSURE_TEX, e, SamplerInfo::NEAREST_CLAMP);
        }
        let pipeline = &self.pipelines[i.bloom.is_some() as usize | ((i.exposure.is_some() as usize) << 1)];
        pass.color(target, Some([0.0, 0.0, 0.0, 1.0])).record(move |ctx| ctx.draw_fullscreen(pipeline, bytemuck::bytes_of(&push)));
    }
}
