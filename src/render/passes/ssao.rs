//! SSAO pass (compute): hemisphere kernel AO at full or half resolution, then a box blur. The
//! result scales the ambient term in the lighting pass.
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use crate::gpu_types::SsaoConstants;
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::settings::SsaoSettings;
use crate::shaders::gen::{ssao_blur_comp as blur_sh, ssao_comp as sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

pub const AO_FORMAT: vk::Format = vk::Format::R32_SFLOAT;

pub struct SsaoPass {
    main: Pipeline,
    blur: Pipeline,
}

pub struct SsaoInputs<'h, 'a> {
    pub gbuffer: &'h GbufferOutputs,
    pub frame: &'a FrameBuffers,
}

pub struct SsaoOutputs {
    /// Before the blur (for the xray view).
    pub raw: Handle<Image>,
    /// What lighting reads (the blurred image, or `raw` when the blur is off).
    pub ao: Handle<Image>,
}

/// The hemisphere kernel: deterministic, z up, lengths scaled so samples cluster near the
/// centre (scale = lerp(0.1, 1, (i/n)^2), as in the original).
pub fn constants(s: &SsaoSettings) -> SsaoConstants {
    let n = s.samples.clamp(1, 32);
    let mut kernel = [[0.0f32; 4]; 32];
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f32 / (1u64 << 53) as f32
    };
    for (i, k) in kernel.iter_mut().enumerate().take(n as usize) {
        let v = glam::Vec3::new(next() * 2.0 - 1.0, next() * 2.0 - 1.0, next().max(0.05)).normalize() * next();
        let t = i as f32 / n as f32;
        let scale = 0.1 + 0.9 * t * t;
        let v = v * scale;
        *k = [v.x, v.y, v.z, 0.0];
    }
    SsaoConstants {
        kernel,
        params: [s.radius.max(1e-4), s.bias.max(0.0), s.strength.max(0.0), n as f32],
        blur: [s.blur_radius.min(8) as f32, if s.half_resolution { 0.5 } else { 1.0 }, 0.0, 0.0],
    }
}

impl SsaoPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { main: Pipeline::compute(gpu, "ssao", &shaders.get(sh::FILE)?)?, blur: Pipeline::compute(gpu, "ssao.blur", &shaders.get(blur_sh::FILE)?)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: SsaoInputs<'_, 'a>, s: &SsaoSettings) -> SsaoOutputs {
        let size = if s.half_resolution { SizeClass::HALF } else { SizeClass::FULL };
        let mut raw = g.create("ssao.raw", ImageDesc::new(AO_FORMAT, size));
        let extent = size.resolve(g.output);
        let groups = (extent.width.div_ceil(8), extent.height.div_ceil(8));
        let n = SamplerInfo::NEAREST_CLAMP;
        g.pass(PassId::Ssao, PassKind::Compute)
            .uniform(sh::FRAME, &i.frame.constants)
            .uniform(sh::SSAO, &i.frame.ssao)
            .sampled_with(sh::DEPTH_TEX, &i.gbuffer.depth, n)
            .sampled_with(sh::NORMAL_TEX, &i.gbuffer.normal, n)
            .storage_write(sh::AO_OUT, &mut raw)
            .record(move |ctx| {
                ctx.bind(&self.main)?;
                ctx.rec.dispatch(groups.0, groups.1, 1);
                Ok(())
            });
        if s.blur_radius == 0 {
            return SsaoOutputs { ao: raw.clone(), raw };
        }
        let mut ao = g.create("ssao.blur", ImageDesc::new(AO_FORMAT, size));
        g.pass(PassId::SsaoBlur, PassKind::Compute)
            .uniform(blur_sh::SSAO, &i.frame.ssao)
            .sampled_with(blur_sh::AO_RAW, &raw, n)
            .storage_write(blur_sh::AO_OUT, &mut ao)
            .record(move |ctx| {
                ctx.bind(&self.blur)?;
                ctx.rec.dispatch(groups.0, groups.1, 1);
                Ok(())
            });
        SsaoOutputs { raw, ao }
    }
}
