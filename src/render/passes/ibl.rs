//! Image-based lighting precompute (compute passes): the sky is captured into a 6-layer cube
//! (`ibl.capture`, procedural / cubemap / equirect like the sky pass, without the sun disc),
//! box-filtered into a mip chain (`ibl.downsample`), GGX-prefiltered into one roughness per
//! mip of the persistent `ibl.specular` cube (`ibl.specular`, Karis 2013 split sum) and
//! projected onto 9 SH coefficients into the persistent `ibl.sh` (`ibl.sh`, Ramamoorthi &
//! Hanrahan 2001). The split-sum BRDF LUT (`ibl.brdf_lut`) is generated once into the persistent
//! `ibl.lut`. The environment passes run only when the renderer's sky key changed (or the
//! images are fresh); other frames only read the persistent images.
#![deny(unsafe_code)]
use crate::gpu_types::{IblPush, SkyPush};
use crate::graph::{Graph, Handle, Image, ImageDesc, ImageRange, PassId, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::post_assets::SkyKind;
use crate::settings::SkySettings;
use crate::shaders::gen::{ibl_brdf_lut_comp, ibl_capture_comp as cap, ibl_capture_cubemap_comp, ibl_capture_equirect_comp, ibl_downsample_comp as down, ibl_sh_comp, ibl_specular_comp as spec};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

/// Side of the captured cube's faces (mip 0) and of the specular cube's mip 0.
pub const CAPTURE_SIDE: u32 = 64;
/// Roughness levels of the specular cube: mip m holds roughness m / (SPECULAR_MIPS - 1).
pub const SPECULAR_MIPS: u32 = 6;
/// GGX samples per specular texel (filtered importance sampling keeps this small).
pub const SPECULAR_SAMPLES: u32 = 64;
/// Side of the captured mip the SH projection reads (16: 1,536 texels).
pub const SH_SIDE: u32 = 16;
/// The BRDF LUT's side (n.v x roughness) and its samples per texel.
pub const LUT_SIDE: u32 = 32;
pub const LUT_SAMPLES: u32 = 256;

pub struct IblPass {
    capture: Pipeline,
    capture_cubemap: Pipeline,
    capture_equirect: Pipeline,
    downsample: Pipeline,
    specular: Pipeline,
    sh: Pipeline,
    brdf_lut: Pipeline,
}

pub struct IblInputs<'h, 'a> {
    pub frame: &'a FrameBuffers,
    /// A loaded sky image (imported into the graph) and its layout; None: the procedural sky.
    pub texture: Option<(&'h Handle<Image>, SkyKind)>,
    /// The sky changed since the persistent maps were made: re-capture and re-filter.
    pub recompute: bool,
}

/// The persistent images the lighting pass samples.
pub struct IblOutputs {
    /// 6 layers of CAPTURE_SIDE², SPECULAR_MIPS roughness mips (RGBA16F).
    pub specular: Handle<Image>,
    /// 9x1 RGBA32F: the radiance's SH coefficients L_0..L_8 (rgb).
    pub sh: Handle<Image>,
    /// LUT_SIDE² RGBA16F: (A, B) of the split sum at (n.v, roughness).
    pub lut: Handle<Image>,
    /// Whether this frame recomputed the environment maps / the LUT.
    pub recomputed: bool,
    pub lut_generated: bool,
}

fn groups(side: u32) -> (u32, u32) {
    (side.div_ceil(8), side.div_ceil(8))
}

impl IblPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let c = |name: &str, file: &str| -> GfxResult<Pipeline> { Pipeline::compute(gpu, name, &shaders.get(file)?) };
        Ok(Self {
            capture: c("ibl.capture", cap::FILE)?,
            capture_cubemap: c("ibl.capture.cubemap", ibl_capture_cubemap_comp::FILE)?,
            capture_equirect: c("ibl.capture.equirect", ibl_capture_equirect_comp::FILE)?,
            downsample: c("ibl.downsample", down::FILE)?,
            specular: c("ibl.specular", spec::FILE)?,
            sh: c("ibl.sh", ibl_sh_comp::FILE)?,
            brdf_lut: c("ibl.brdf_lut", ibl_brdf_lut_comp::FILE)?,
        })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: IblInputs<'_, 'a>, s: &SkySettings) -> IblOutputs {
        let spec_desc = ImageDesc::rgba16f(SizeClass::Absolute { width: CAPTURE_SIDE, height: CAPTURE_SIDE }).layers(6).mips(SPECULAR_MIPS);
        let (mut specular, fresh_spec) = g.persistent("ibl.specular", spec_desc);
        let (mut sh, fresh_sh) = g.persistent("ibl.sh", ImageDesc::new(vk::Format::R32G32B32A32_SFLOAT, SizeClass::Absolute { width: 9, height: 1 }));
        let (mut lut, fresh_lut) = g.persistent("ibl.lut", ImageDesc::rgba16f(SizeClass::Absolute { width: LUT_SIDE, height: LUT_SIDE }));
        let recompute = i.recompute || fresh_spec || fresh_sh;
        if recompute {
            let env = self.add_capture(g, &i, s);
            self.add_specular(g, &env, &mut specular);
            let push = IblPush { params: [(CAPTURE_SIDE / SH_SIDE).trailing_zeros() as f32, SH_SIDE as f32, 0.0, 0.0] };
            let pipeline = &self.sh;
            g.pass(PassId::IblSh, PassKind::Compute)
                .sampled_with(ibl_sh_comp::ENV_TEX, &env, SamplerInfo::NEAREST_CLAMP)
                .storage_write(ibl_sh_comp::SH_OUT, &mut sh)
                .record(move |ctx| {
                    ctx.bind(pipeline)?;
                    ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
                    ctx.rec.dispatch(1, 1, 1);
                    Ok(())
                });
        }
        if fresh_lut {
            let push = IblPush { params: [LUT_SAMPLES as f32, 0.0, 0.0, 0.0] };
            let pipeline = &self.brdf_lut;
            let (gx, gy) = groups(LUT_SIDE);
            g.pass(PassId::IblBrdfLut, PassKind::Compute).storage_write(ibl_brdf_lut_comp::LUT_OUT, &mut lut).record(move |ctx| {
                ctx.bind(pipeline)?;
                ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
                ctx.rec.dispatch(gx, gy, 1);
                Ok(())
            });
        }
        IblOutputs { specular, sh, lut, recomputed: recompute, lut_generated: fresh_lut }
    }

    /// The sky into mip 0 of a transient cube, then its box-filtered mips.
    fn add_capture<'a>(&'a self, g: &mut Graph<'a>, i: &IblInputs<'_, 'a>, s: &SkySettings) -> Handle<Image> {
        let desc = ImageDesc::rgba16f(SizeClass::Absolute { width: CAPTURE_SIDE, height: CAPTURE_SIDE }).layers(6).full_mips();
        let mut env = g.create("ibl.env", desc);
        let finite = |x: f32| if x.is_finite() { x } else { 0.0 };
        // No sun disc (sun_color.w = 0): the sun is lit as the directional light.
        let push = SkyPush { params: [finite(s.texture_intensity).max(0.0), finite(s.rotation_deg).to_radians(), 0.0, 0.0], ..Default::default() };
        let mut pass = g
            .pass(PassId::IblCapture, PassKind::Compute)
            .uniform(cap::FRAME, &i.frame.constants)
            .storage_write_range(cap::CUBE_OUT, &mut env, ImageRange::mip(0));
        let pipeline = match i.texture {
            Some((t, SkyKind::Cubemap)) => {
                pass = pass.sampled(ibl_capture_cubemap_comp::SKY_TEX, t);
                &self.capture_cubemap
            }
            Some((t, SkyKind::Equirect)) => {
                pass = pass.sampled(ibl_capture_equirect_comp::SKY_TEX, t);
                &self.capture_equirect
            }
            None => &self.capture,
        };
        let (gx, gy) = groups(CAPTURE_SIDE);
        pass.record(move |ctx| {
            ctx.bind(pipeline)?;
            ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
            ctx.rec.dispatch(gx, gy, 6);
            Ok(())
        });
        for m in 1..full_levels() {
            let pipeline = &self.downsample;
            let (gx, gy) = groups((CAPTURE_SIDE >> m).max(1));
            g.pass(PassId::IblDownsample(m as u8), PassKind::Compute)
                .sampled_range(down::SRC_TEX, &env, ImageRange::mip(m - 1), SamplerInfo::NEAREST_CLAMP)
                .storage_write_range(down::DST_OUT, &mut env, ImageRange::mip(m))
                .record(move |ctx| {
                    ctx.bind(pipeline)?;
                    ctx.rec.dispatch(gx, gy, 6);
                    Ok(())
                });
        }
        env
    }

    /// One pass per roughness mip of the persistent specular cube.
    fn add_specular<'a>(&'a self, g: &mut Graph<'a>, env: &Handle<Image>, specular: &mut Handle<Image>) {
        for m in 0..SPECULAR_MIPS {
            let roughness = m as f32 / (SPECULAR_MIPS - 1) as f32;
            let push = IblPush { params: [roughness, SPECULAR_SAMPLES as f32, CAPTURE_SIDE as f32, full_levels() as f32] };
            let pipeline = &self.specular;
            let (gx, gy) = groups((CAPTURE_SIDE >> m).max(1));
            g.pass(PassId::IblSpecular(m as u8), PassKind::Compute)
                .sampled_with(spec::ENV_TEX, env, SamplerInfo::LINEAR_CLAMP)
                .storage_write_range(spec::SPEC_OUT, specular, ImageRange::mip(m))
                .record(move |ctx| {
                    ctx.bind(pipeline)?;
                    ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
                    ctx.rec.dispatch(gx, gy, 6);
                    Ok(())
                });
        }
    }
}

/// Mip levels of the captured cube (down to 1x1).
pub fn full_levels() -> u32 {
    32 - CAPTURE_SIDE.leading_zeros()
}

/// The lighting pass's push constants for `s`.
pub fn lighting_push(s: &crate::settings::IblSettings) -> IblPush {
    let (k_spec, k_diff) = s.factors();
    IblPush { params: [k_spec, k_diff, (SPECULAR_MIPS - 1) as f32, 0.0] }
}
