//! Automatic exposure (compute): a log-average luminance reduction of the HDR image in two
//! passes (64x64 tiles, then one workgroup over the tiles) and a temporal adaptation of the
//! exposure kept in a persistent 1x1 graph image (`Graph::persistent`: the executor owns it
//! and carries its layout; a fresh one makes the adaptation take the target directly), which
//! the tonemap pass reads.
#![deny(unsafe_code)]
use crate::gpu_types::ExposurePush;
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId, SizeClass};
use crate::settings::AutoExposureSettings;
use crate::shaders::gen::{exposure_adapt_comp as adapt_sh, exposure_reduce_comp as sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

pub const STATE_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
/// Pixels per side of one reduction tile (16x16 threads x 4x4 texels).
pub const TILE: u32 = 64;

pub struct ExposurePass {
    reduce: Pipeline,
    adapt: Pipeline,
}

/// This frame's adaptation input (the state itself is the graph's persistent
/// "exposure.state": a fresh one takes the target exposure directly).
#[derive(Clone, Copy)]
pub struct ExposureInput {
    /// Seconds since the previous frame.
    pub dt: f32,
}

impl ExposurePass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self {
            reduce: Pipeline::compute(gpu, "exposure.reduce", &shaders.get(sh::FILE)?)?,
            adapt: Pipeline::compute(gpu, "exposure.adapt", &shaders.get(adapt_sh::FILE)?)?,
        })
    }

    /// Returns the state image (exported for the next frame) for the tonemap pass.
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, hdr: &Handle<Image>, input: ExposureInput, s: &AutoExposureSettings) -> Handle<Image> {
        let e = g.extent(hdr);
        let tiles = (e.width.div_ceil(TILE), e.height.div_ceil(TILE));
        let mut partial = g.create("exposure.partial", ImageDesc::new(STATE_FORMAT, SizeClass::Absolute { width: tiles.0, height: tiles.1 }));
        let n = SamplerInfo::NEAREST_CLAMP;
        g.pass(PassId::ExposureReduce, PassKind::Compute).sampled_with(sh::HDR, hdr, n).storage_write(sh::PARTIAL_OUT, &mut partial).record(move |ctx| {
            ctx.bind(&self.reduce)?;
            ctx.rec.dispatch(tiles.0, tiles.1, 1);
            Ok(())
        });
        let (mut state, reset) = g.persistent("exposure.state", ImageDesc::new(STATE_FORMAT, SizeClass::Absolute { width: 1, height: 1 }));
        let finite = |x: f32, d: f32| if x.is_finite() { x } else { d };
        let lo = finite(s.min_exposure, 0.05).max(1e-6);
        let hi = finite(s.max_exposure, 16.0).max(lo);
        let factor = 1.0 - (-finite(s.speed, 2.0).max(0.0) * input.dt.max(0.0)).exp();
        let push = ExposurePush { params: [finite(s.key, 0.18).max(1e-4), lo, hi, factor], flags: [reset as u32, tiles.0, tiles.1, 0] };
        g.pass(PassId::ExposureAdapt, PassKind::Compute).sampled_with(adapt_sh::PARTIAL_TEX, &partial, n).storage_rw(adapt_sh::STATE, &mut state).record(move |ctx| {
            ctx.bind(&self.adapt)?;
            ctx.rec.push_constants(&self.adapt, bytemuck::bytes_of(&push))?;
            ctx.rec.dispatch(1, 1, 1);
            Ok(())
        });
        state
    }
}
