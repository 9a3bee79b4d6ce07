//! TAA resolve pass (compute): blends the jittered lit HDR image into a graph history resource
//! (`taa.history`: colour + camera distance), reprojected through the depth buffer with the
//! camera's motion and each moving instance's own (the G-buffer's motion target, from
//! `render::motion`), clamped in YCoCg and rejected on disocclusion (`shaders/taa.comp`). The
//! jitter itself is in the projection (`render::extract`, Halton(2,3)); the renderer keeps the
//! previous frame's camera (`TaaFrame`). Runs before bloom and tone mapping.
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use crate::gpu_types::TaaPush;
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::settings::TaaSettings;
use crate::shaders::gen::taa_comp as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};
use glam::{DVec3, Mat4, Vec2};

pub struct TaaPass {
    pipeline: Pipeline,
}

/// The camera of one frame as TAA needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaaFrame {
    /// Unjittered camera-relative view-projection.
    pub view_proj: Mat4,
    pub eye: DVec3,
    /// This frame's jitter in uv units.
    pub jitter_uv: Vec2,
}

pub struct TaaInputs<'h, 'a> {
    pub gbuffer: &'h GbufferOutputs,
    pub frame: &'a FrameBuffers,
    pub hdr: &'h Handle<Image>,
    /// This frame's camera and the previous frame's (None: no history to use).
    pub now: TaaFrame,
    pub previous: Option<TaaFrame>,
}

pub struct TaaOutputs {
    pub hdr: Handle<Image>,
}

/// This frame's camera and the last one a history-keeping pass saw, kept in `previous` while
/// `on`; off forgets it, so a pass switched back on starts without a stale history.
pub fn track(previous: &mut Option<TaaFrame>, on: bool, now: TaaFrame) -> Option<(TaaFrame, Option<TaaFrame>)> {
    if !on {
        *previous = None;
        return None;
    }
    Some((now, previous.replace(now)))
}

/// The matrix taking this frame's camera-relative positions to the previous frame's clip
/// space (previous unjittered view-projection x translation(eye now - eye before)), that eye
/// offset, and whether there is a previous frame (else the current matrix).
pub fn reprojection(now: &TaaFrame, previous: Option<&TaaFrame>) -> (Mat4, glam::Vec3, bool) {
    match previous {
        Some(prev) => {
            let d = (now.eye - prev.eye).as_vec3();
            (prev.view_proj * Mat4::from_translation(d), d, true)
        }
        None => (now.view_proj, glam::Vec3::ZERO, false),
    }
}

/// The resolve's push constants.
pub fn push(now: &TaaFrame, previous: Option<&TaaFrame>, s: &TaaSettings) -> TaaPush {
    let finite = |x: f32, d: f32| if x.is_finite() { x } else { d };
    let (reproject, delta, ok) = reprojection(now, previous);
    TaaPush {
        reproject: reproject.to_cols_array_2d(),
        reproject_eye: [delta.x, delta.y, delta.z, 0.0],
        jitter: [now.jitter_uv.x, now.jitter_uv.y, s.clamp as u32 as f32, 0.0],
        params: [finite(s.blend, 0.1).clamp(0.01, 1.0), finite(s.sharpen, 0.0).clamp(0.0, 2.0), finite(s.depth_tolerance, 0.05).max(1e-4), ok as u32 as f32],
    }
}

impl TaaPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipeline: Pipeline::compute(gpu, "taa", &shaders.get(sh::FILE)?)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: TaaInputs<'_, 'a>, s: &TaaSettings) -> TaaOutputs {
        let (mut history, previous) = g.history("taa.history", ImageDesc::rgba16f(SizeClass::FULL));
        let mut out = g.create("taa.out", ImageDesc::rgba16f(SizeClass::FULL));
        let push = push(&i.now, i.previous.as_ref(), s);
        let extent = g.output;
        let pipeline = &self.pipeline;
        g.pass(PassId::Taa, PassKind::Compute)
            .uniform(sh::FRAME, &i.frame.constants)
            .sampled_with(sh::DEPTH_TEX, &i.gbuffer.depth, SamplerInfo::NEAREST_CLAMP)
            .sampled_with(sh::HDR_TEX, i.hdr, SamplerInfo::NEAREST_CLAMP)
            .sampled_with(sh::HISTORY_TEX, &previous, SamplerInfo::LINEAR_CLAMP)
            .sampled_with(sh::MOTION_TEX, &i.gbuffer.motion, SamplerInfo::NEAREST_CLAMP)
            .storage_write(sh::HISTORY_OUT, &mut history)
            .storage_write(sh::TAA_OUT, &mut out)
            .record(move |ctx| {
                ctx.bind(pipeline)?;
                ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
                ctx.rec.dispatch(extent.width.div_ceil(8), extent.height.div_ceil(8), 1);
                Ok(())
            });
        TaaOutputs { hdr: out }
    }
}
