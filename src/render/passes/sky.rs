//! Sky pass (compute): writes the sky into the lit HDR image where nothing was rasterised
//! (reverse-Z depth 0), before bloom and tone mapping. Procedural (the background gradient plus
//! a sun disc in the main directional light's direction) unless a cubemap or equirectangular
//! image was loaded. One pipeline per source (`sky[_cubemap|_equirect].comp`).
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use crate::gpu_types::{GpuLight, SkyPush, LIGHT_DIRECTIONAL};
use crate::graph::{Graph, Handle, Image, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::post_assets::SkyKind;
use crate::settings::SkySettings;
use crate::shaders::gen::{sky_comp as sh, sky_cubemap_comp, sky_equirect_comp};
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

pub struct SkyPass {
    procedural: Pipeline,
    cubemap: Pipeline,
    equirect: Pipeline,
}

pub struct SkyInputs<'h, 'a> {
    pub gbuffer: &'h GbufferOutputs,
    pub frame: &'a FrameBuffers,
    /// This frame's lights and the index of the main (shadow) light, if any.
    pub lights: &'a [GpuLight],
    pub main_light: Option<usize>,
    /// A loaded sky image (imported into the graph) and its layout.
    pub texture: Option<(&'h Handle<Image>, SkyKind)>,
}

/// Direction towards the sun and its disc radiance: the main light, else the first directional.
pub fn sun(lights: &[GpuLight], main_light: Option<usize>, s: &SkySettings) -> Option<SkyPush> {
    let is_dir = |l: &&GpuLight| l.position[3] as u32 == LIGHT_DIRECTIONAL;
    let l = main_light.and_then(|i| lights.get(i)).filter(is_dir).or_else(|| lights.iter().find(is_dir))?;
    let d = glam::Vec3::from_slice(&l.direction[..3]);
    let to_sun = (-d).try_normalize()?;
    let k = l.direction[3] * s.sun_intensity.max(0.0);
    let radius = s.sun_size_deg.clamp(0.0, 45.0).to_radians();
    (radius > 0.0).then(|| SkyPush {
        sun_dir: [to_sun.x, to_sun.y, to_sun.z, radius.cos()],
        sun_color: [l.diffuse[0] * k, l.diffuse[1] * k, l.diffuse[2] * k, 1.0],
        params: [0.0; 4],
    })
}

impl SkyPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self {
            procedural: Pipeline::compute(gpu, "sky", &shaders.get(sh::FILE)?)?,
            cubemap: Pipeline::compute(gpu, "sky.cubemap", &shaders.get(sky_cubemap_comp::FILE)?)?,
            equirect: Pipeline::compute(gpu, "sky.equirect", &shaders.get(sky_equirect_comp::FILE)?)?,
        })
    }

    /// Writes the sky pixels of `hdr` (the others keep lighting's result).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: SkyInputs<'_, 'a>, hdr: &mut Handle<Image>, s: &SkySettings) {
        let mut push = sun(i.lights, i.main_light, s).unwrap_or_default();
        let finite = |x: f32| if x.is_finite() { x } else { 0.0 };
        push.params = [finite(s.texture_intensity).max(0.0), finite(s.rotation_deg).to_radians(), 0.0, 0.0];
        let extent = g.extent(hdr);
        let groups = (extent.width.div_ceil(8), extent.height.div_ceil(8));
        let mut pass = g
            .pass(PassId::Sky, PassKind::Compute)
            .uniform(sh::FRAME, &i.frame.constants)
            .sampled_with(sh::DEPTH_TEX, &i.gbuffer.depth, SamplerInfo::NEAREST_CLAMP)
            .storage_rw(sh::HDR_OUT, hdr);
        let pipeline = match i.texture {
            Some((t, SkyKind::Cubemap)) => {
                pass = pass.sampled(sky_cubemap_comp::SKY_TEX, t);
                &self.cubemap
            }
            Some((t, SkyKind::Equirect)) => {
                pass = pass.sampled(sky_equirect_comp::SKY_TEX, t);
                &self.equirect
            }
            None => &self.procedural,
        };
        pass.record(move |ctx| {
            ctx.bind(pipeline)?;
            ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
            ctx.rec.dispatch(groups.0, groups.1, 1);
            Ok(())
        });
    }
}
