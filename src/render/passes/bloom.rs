//! Bloom (compute): a bright pass that downsamples the HDR image by 2 or 4 keeping light above a
//! threshold (sanitised: NaN/Inf -> 0, clamped to `max_value`), then N separable gaussian blurs
//! ping-ponging between two images (the graph aliases the chain onto two physical images). The
//! tonemap pass adds the result back with a strength.
#![deny(unsafe_code)]
use crate::gpu_types::BloomPush;
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId, SizeClass};
use crate::settings::BloomSettings;
use crate::shaders::gen::{bloom_blur_comp as blur_sh, bloom_bright_comp as sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

pub const MAX_PASSES: u32 = 16;

pub struct BloomPass {
    bright: Pipeline,
    blur: Pipeline,
}

pub struct BloomOutputs {
    /// After the bright pass (for the xray view).
    pub bright: Handle<Image>,
    /// The blurred bloom the tonemap adds.
    pub bloom: Handle<Image>,
}

impl BloomPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self {
            bright: Pipeline::compute(gpu, "bloom.bright", &shaders.get(sh::FILE)?)?,
            blur: Pipeline::compute(gpu, "bloom.blur", &shaders.get(blur_sh::FILE)?)?,
        })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, hdr: &Handle<Image>, s: &BloomSettings) -> BloomOutputs {
        let f = s.factor();
        let size = SizeClass::Relative { scale: 1.0 / f as f32 };
        let extent = size.resolve(g.output);
        let groups = (extent.width.div_ceil(8), extent.height.div_ceil(8));
        let max_value = if s.max_value.is_finite() { s.max_value.clamp(1e-3, 60000.0) } else { 64.0 };
        let w = s.weights.map(|x| if x.is_finite() { x.max(0.0) } else { 0.0 });
        let push = BloomPush { params: [s.threshold.max(0.0), max_value, f as f32, 0.0], weights: [w[0], w[1], w[2], 0.0] };
        let mut bright = g.create("bloom.bright", ImageDesc::rgba16f(size));
        let n = SamplerInfo::NEAREST_CLAMP;
        g.pass(PassId::BloomBright, PassKind::Compute).sampled_with(sh::HDR, hdr, n).storage_write(sh::BRIGHT_OUT, &mut bright).record(move |ctx| {
            ctx.bind(&self.bright)?;
            ctx.rec.push_constants(&self.bright, bytemuck::bytes_of(&push))?;
            ctx.rec.dispatch(groups.0, groups.1, 1);
            Ok(())
        });
        let mut src = bright.clone();
        for i in 0..s.passes.clamp(1, MAX_PASSES) {
            for (axis, dir, vertical) in [("h", [1.0, 0.0], false), ("v", [0.0, 1.0], true)] {
                let mut dst = g.create(&format!("bloom.blur{i}{axis}"), ImageDesc::rgba16f(size));
                let push = BloomPush { params: [dir[0], dir[1], max_value, 0.0], weights: [0.0; 4] };
                g.pass(PassId::BloomBlur { vertical, level: i as u8 }, PassKind::Compute).sampled_with(blur_sh::SRC_TEX, &src, n).storage_write(blur_sh::BLUR_OUT, &mut dst).record(move |ctx| {
                    ctx.bind(&self.blur)?;
                    ctx.rec.push_constants(&self.blur, bytemuck::bytes_of(&push))?;
                    ctx.rec.dispatch(groups.0, groups.1, 1);
                    Ok(())
                });
                src = dst;
            }
        }
        BloomOutputs { bright, bloom: src }
    }
}
