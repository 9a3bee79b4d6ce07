//! Lighting pass (compute): Blinn-Phong or Phong over every light from the G-buffer, into HDR.
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use crate::graph::{Graph, Handle, Image, ImageDesc, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::shaders::gen::lighting_comp as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

pub struct LightingPass {
    pipeline: Pipeline,
}

pub struct LightingInputs<'h, 'a> {
    pub gbuffer: &'h GbufferOutputs,
    pub frame: &'a FrameBuffers,
}

pub struct LightingOutputs {
    pub hdr: Handle<Image>,
}

impl LightingPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipeline: Pipeline::compute(gpu, "lighting", &shaders.get(sh::FILE)?)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: LightingInputs<'_, 'a>) -> LightingOutputs {
        let mut hdr = g.create("lighting.hdr", ImageDesc::rgba16f(SizeClass::FULL));
        let extent = g.output;
        let n = SamplerInfo::NEAREST_CLAMP;
        g.pass("lighting", PassKind::Compute)
            .uniform(sh::FRAME, &i.frame.constants)
            .storage_buffer(sh::LIGHTS, &i.frame.lights)
            .sampled_with(sh::DEPTH_TEX, &i.gbuffer.depth, n)
            .sampled_with(sh::NORMAL_TEX, &i.gbuffer.normal, n)
            .sampled_with(sh::ALBEDO_TEX, &i.gbuffer.albedo, n)
            .sampled_with(sh::MATERIAL_TEX, &i.gbuffer.material, n)
            .sampled_with(sh::EMISSIVE_TEX, &i.gbuffer.emissive, n)
            .storage_write(sh::HDR_OUT, &mut hdr)
            .record(move |ctx| {
                ctx.bind(&self.pipeline)?;
                ctx.rec.dispatch(extent.width.div_ceil(8), extent.height.div_ceil(8), 1);
                Ok(())
            });
        LightingOutputs { hdr }
    }
}
