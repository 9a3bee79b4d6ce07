//! GI tracing passes over the radiance volume (`render::gi`): `gi_trace` cone-traces the
//! diffuse cones, the cone-traced visibility and the optional specular cone once per pixel of
//! the trace resolution (the G-buffer's, or half of it: `GiSettings::half_res`), and with
//! `GiSettings::temporal` `gi_temporal` blends that trace into a history resource reprojected
//! with the camera's motion (`shaders/gi_temporal.comp`). The lighting pass reads the result
//! with a depth- and normal-aware upsample (`lighting.comp`, `gi_upsample`). The trace is
//! compiled with and without the anisotropic chains (`shaders::variants::GI_TRACE`).
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use super::taa::{reprojection, TaaFrame};
use crate::gpu_types::TaaPush;
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::gi::{GiTrace, GiTracePush};
use crate::render::pipeline_cache::ComputeVariants;
use crate::settings::GiSettings;
use crate::shaders::gen::{gi_temporal_comp as tm, gi_trace_comp as tr};
use crate::shaders::variants::GI_TRACE;
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

/// Variant key bits: the trace through the six directional chains; over the clipmap's levels.
const ANISO: u32 = 1;
const CLIPMAP: u32 = 2;

pub struct GiTracePass {
    trace: ComputeVariants,
    temporal: Pipeline,
}

pub struct GiTraceInputs<'h, 'a> {
    pub gbuffer: &'h GbufferOutputs,
    pub frame: &'a FrameBuffers,
    /// The radiance volume and its chains (`render::gi::add_passes`).
    pub volume: &'h GiTrace,
    /// With temporal accumulation: this frame's camera and the previous frame's (None: no
    /// usable history).
    pub temporal: Option<(TaaFrame, Option<TaaFrame>)>,
}

pub struct GiTraceOutputs {
    /// rgb: irradiance term (albedo x rgb is the diffuse bounce), a: visibility; at the trace
    /// resolution, accumulated over frames with temporal accumulation.
    pub diffuse: Handle<Image>,
    /// rgb: the specular cone's radiance (zero without `GiSettings::specular`).
    pub specular: Handle<Image>,
    /// What the lighting pass reads of the trace: strength, flags, trace scale (pad.x).
    pub push: GiTracePush,
}

/// The trace scale: a trace pixel q samples G-buffer pixel q * scale.
pub fn trace_scale(s: &GiSettings) -> u32 {
    if s.half_res {
        2
    } else {
        1
    }
}

/// The temporal pass's push constants (the TAA resolve's block: reprojection, jitter.w = trace
/// scale, params.x = this frame's weight, params.w = 1 when the history is usable).
pub fn temporal_push(now: &TaaFrame, previous: Option<&TaaFrame>, s: &GiSettings, history_ok: bool) -> TaaPush {
    let (reproject, delta, ok) = reprojection(now, previous);
    let blend = if s.temporal_blend.is_finite() { s.temporal_blend.clamp(0.02, 1.0) } else { 0.1 };
    TaaPush {
        reproject: reproject.to_cols_array_2d(),
        reproject_eye: [delta.x, delta.y, delta.z, 0.0],
        jitter: [0.0, 0.0, 0.0, trace_scale(s) as f32],
        params: [blend, 0.0, 0.0, if ok && history_ok { 1.0 } else { 0.0 }],
    }
}

impl GiTracePass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { trace: ComputeVariants::new(gpu, shaders, &GI_TRACE, "gi_trace")?, temporal: Pipeline::compute(gpu, "gi_temporal", &shaders.get(tm::FILE)?)? })
    }

    /// The trace variants created so far (bit 0: anisotropic chains, bit 1: clipmap).
    pub fn variants_created(&self) -> Vec<u32> {
        self.trace.created()
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: GiTraceInputs<'_, 'a>, s: &GiSettings) -> GiTraceOutputs {
        let size = if s.half_res { SizeClass::HALF } else { SizeClass::FULL };
        let extent = size.resolve(g.output);
        let groups = (extent.width.div_ceil(8), extent.height.div_ceil(8));
        let mut diffuse = g.create("gi.trace", ImageDesc::rgba16f(size));
        let mut specular = g.create("gi.specular", ImageDesc::rgba16f(size));
        let v = i.volume;
        let push = v.push;
        let n = SamplerInfo::NEAREST_CLAMP;
        let linear = crate::render::gi::volume_sampler();
        let mut pass = g
            .pass(PassId::GiTrace, PassKind::Compute)
            .uniform(tr::FRAME, &i.frame.constants)
            .sampled_with(tr::DEPTH_TEX, &i.gbuffer.depth, n)
            .sampled_with(tr::NORMAL_TEX, &i.gbuffer.normal, n)
            .sampled_with(tr::MATERIAL_TEX, &i.gbuffer.material, n)
            .sampled_with(tr::GI_VOLUME, &v.radiance, linear)
            .storage_write(tr::DIFFUSE_OUT, &mut diffuse)
            .storage_write(tr::SPECULAR_OUT, &mut specular);
        if let Some(chains) = &v.aniso {
            pass = crate::render::gi::bind_chains(pass, [tr::GI_ANISO_PX, tr::GI_ANISO_NX, tr::GI_ANISO_PY, tr::GI_ANISO_NY, tr::GI_ANISO_PZ, tr::GI_ANISO_NZ], chains);
        }
        let clip = v.push.pad[3] > 0.0;
        if clip {
            pass = pass.uniform(tr::CLIP, &i.frame.gi_clip);
        }
        let key = if v.aniso.is_some() { ANISO } else { 0 } | if clip { CLIPMAP } else { 0 };
        let pipelines = &self.trace;
        pass.record(move |ctx| {
            let pipeline = pipelines.get(key)?;
            ctx.bind(pipeline)?;
            ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
            ctx.rec.dispatch(groups.0, groups.1, 1);
            Ok(())
        });
        let Some((now, previous)) = i.temporal else {
            return GiTraceOutputs { diffuse, specular, push };
        };
        let (mut history, before) = g.history("gi.history", ImageDesc::rgba16f(size));
        let tpush = temporal_push(&now, previous.as_ref(), s, !g.is_fresh(&before));
        let p = &self.temporal;
        g.pass(PassId::GiTemporal, PassKind::Compute)
            .uniform(tm::FRAME, &i.frame.constants)
            .sampled_with(tm::DEPTH_TEX, &i.gbuffer.depth, n)
            .sampled_with(tm::TRACE_TEX, &diffuse, n)
            .sampled_with(tm::HISTORY_TEX, &before, SamplerInfo::LINEAR_CLAMP)
            .storage_write(tm::HISTORY_OUT, &mut history)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.push_constants(p, bytemuck::bytes_of(&tpush))?;
                ctx.rec.dispatch(groups.0, groups.1, 1);
                Ok(())
            });
        GiTraceOutputs { diffuse: history, specular, push }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporal_push_needs_a_previous_camera_and_a_kept_history() {
        let now = TaaFrame { view_proj: glam::Mat4::IDENTITY, eye: glam::DVec3::new(1.0, 0.0, 0.0), jitter_uv: glam::Vec2::ZERO };
        let before = TaaFrame { eye: glam::DVec3::ZERO, ..now };
        let s = GiSettings { half_res: true, temporal: true, temporal_blend: 0.25, ..Default::default() };
        let p = temporal_push(&now, Some(&before), &s, true);
        assert_eq!((p.params[0], p.params[3], p.jitter[3]), (0.25, 1.0, 2.0));
        assert_eq!(p.reproject_eye[..3], [1.0, 0.0, 0.0]);
        assert_eq!(temporal_push(&now, None, &s, true).params[3], 0.0, "no previous camera");
        assert_eq!(temporal_push(&now, Some(&before), &s, false).params[3], 0.0, "a fresh (cleared) history");
        let wild = GiSettings { temporal_blend: f32::NAN, ..s };
        assert_eq!(temporal_push(&now, Some(&before), &wild, true).params[0], 0.1);
        assert_eq!(trace_scale(&GiSettings::default()), 1);
    }
}
