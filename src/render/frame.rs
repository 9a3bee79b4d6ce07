//! `build_frame`: the ONLY place passes are wired, top to bottom. Passes that the settings do
//! not need are simply not added; passes whose outputs nothing reads are culled by the graph.
#![deny(unsafe_code)]
use super::extract::FrameData;
use super::frame_buffers::FrameBuffers;
use super::passes::debug_image::DebugImagePass;
use super::passes::debug_view::{DebugViewInputs, DebugViewPass};
use super::passes::fxaa::FxaaPass;
use super::passes::shadow::{ShadowInputs, ShadowPass};
use super::passes::ssao::{SsaoInputs, SsaoPass};
use super::passes::gbuffer::{GbufferInputs, GbufferPass};
use super::passes::lighting::{LightingInputs, LightingPass};
use super::passes::light_cull::LightCullPass;
use super::passes::tonemap::{TonemapInputs, TonemapPass};
use super::passes::bloom::BloomPass;
use super::passes::exposure::{ExposureInput, ExposurePass};
use super::passes::sky::{SkyInputs, SkyPass};
use super::post_assets::{sampled_import, PostImages};
use super::scene_gpu::SceneGpu;
use crate::graph::{Graph, Handle, Image, ImageDesc, ImportedImage, SizeClass};
use crate::settings::{DebugChannel, RenderSettings, View};
use crate::vk::Access;

pub struct Passes {
    pub shadow: ShadowPass,
    pub gbuffer: GbufferPass,
    pub ssao: SsaoPass,
    pub lighting: LightingPass,
    pub tonemap: TonemapPass,
    pub fxaa: FxaaPass,
    pub debug_view: DebugViewPass,
    pub debug_image: DebugImagePass,
    pub bloom: BloomPass,
    pub exposure: ExposurePass,
    pub sky: SkyPass,
    pub light_cull: LightCullPass,
}

/// The persistent shadow map this frame, and whether it must be re-rendered.
#[derive(Clone, Copy)]
pub struct ShadowMapInput {
    pub image: ImportedImage,
    pub render: bool,
}

pub struct FrameInputs<'a> {
    pub passes: &'a Passes,
    pub buffers: &'a FrameBuffers,
    pub data: &'a FrameData,
    pub scene: Option<&'a SceneGpu>,
    pub settings: &'a RenderSettings,
    pub shadow_map: Option<ShadowMapInput>,
    /// LUT and sky images of the post chain.
    pub post: &'a PostImages,
    /// The persistent auto-exposure state (when auto exposure is enabled).
    pub exposure: Option<ExposureInput>,
}

/// Records the frame's passes; the result is written into `target`.
pub fn build_frame<'a>(g: &mut Graph<'a>, i: FrameInputs<'a>, target: &mut Handle<Image>) {
    let p = i.passes;
    let s = i.settings;
    let shadow = match (i.shadow_map, i.data.shadow.as_ref(), i.scene) {
        (Some(map), Some(frame), Some(scene)) => {
            let mut h = g.import("shadow.map", map.image);
            if map.render {
                p.shadow.add(g, ShadowInputs { scene, frame, instances: &i.buffers.shadow_instances }, &mut h, &s.shadow);
            }
            // Persistent: leave it readable for the next frames.
            g.export(&h, Access::Sampled);
            Some(h)
        }
        _ => None,
    };
    let gbuffer = p.gbuffer.add(g, GbufferInputs { scene: i.scene, frame: i.buffers, draws: &i.data.draws, parallax: s.parallax.push() }, &s.gbuffer);
    let ssao = s.ssao.enabled.then(|| p.ssao.add(g, SsaoInputs { gbuffer: &gbuffer, frame: i.buffers }, &s.ssao));
    let tiles = s.light_culling.active(i.data.lights.len()).then(|| p.light_cull.add(g, &gbuffer, i.buffers));
    // Every consumer is declared; the graph culls whichever ones do not reach `target`.
    let mut lit = p.lighting.add(
        g,
        LightingInputs { gbuffer: &gbuffer, frame: i.buffers, shadow_map: shadow.as_ref(), ao: ssao.as_ref().map(|a| &a.ao), tiles: tiles.as_ref() },
    );
    if s.sky.enabled {
        let texture = i.post.sky.as_ref().map(|(img, kind)| (g.import("post.sky", sampled_import(img)), *kind));
        // camera_offset.w: the shadow-casting directional light's index, -1 when only spots cast.
        let main_light = i.data.shadow.as_ref().map(|sh| sh.constants.camera_offset[3]).filter(|&l| l >= 0.0).map(|l| l as usize);
        let inputs = SkyInputs { gbuffer: &gbuffer, frame: i.buffers, lights: &i.data.lights, main_light, texture: texture.as_ref().map(|(h, k)| (h, *k)) };
        p.sky.add(g, inputs, &mut lit.hdr, &s.sky);
    }
    // Post chain on the HDR image: bloom; the LUT is always bound (identity unless loaded).
    let bloom = s.bloom.enabled.then(|| p.bloom.add(g, &lit.hdr, &s.bloom));
    let lut = g.import("post.lut", sampled_import(&i.post.lut));
    let exposure = match (s.auto_exposure.enabled, i.exposure) {
        (true, Some(e)) => {
            let state = p.exposure.add(g, &lit.hdr, e, &s.auto_exposure);
            // Persistent: the next frame adapts from it.
            g.export(&state, Access::StorageRead);
            Some(state)
        }
        _ => None,
    };
    let tone_in = TonemapInputs { hdr: &lit.hdr, lut: &lut, bloom: bloom.as_ref().map(|b| (&b.bloom, s.bloom.strength)), exposure: exposure.as_ref() };
    let intermediate = match s.view {
        View::Xray(DebugChannel::ShadowMap) => shadow.as_ref(),
        View::Xray(DebugChannel::Ssao) => ssao.as_ref().map(|a| &a.raw),
        View::Xray(DebugChannel::SsaoBlur) => ssao.as_ref().map(|a| &a.ao),
        View::Xray(DebugChannel::BloomBright) => bloom.as_ref().map(|b| &b.bright),
        View::Xray(DebugChannel::Bloom) => bloom.as_ref().map(|b| &b.bloom),
        _ => None,
    };
    let rgb_view = matches!(s.view, View::Xray(DebugChannel::BloomBright | DebugChannel::Bloom));
    match (s.view, intermediate) {
        (_, Some(img)) if rgb_view => p.debug_image.add_rgb(g, img, target),
        (View::Xray(DebugChannel::LightTiles), _) if tiles.is_some() => {
            if let Some(t) = tiles.as_ref() {
                p.light_cull.add_view(g, t, target, s.light_culling.heat_max);
            }
        }
        (_, Some(img)) => p.debug_image.add(g, img, target),
        (View::Xray(channel), None) if channel.is_gbuffer() => p.debug_view.add(
            g,
            DebugViewInputs { gbuffer: &gbuffer, frame: i.buffers, near: i.data.constants.camera[0], depth_range: s.debug_depth_range.0 },
            channel,
            target,
        ),
        // Final, or an intermediate that this frame does not have: the lit image.
        _ if s.fxaa.enabled => {
            let format = g.resource(target).format();
            let mut ldr = g.create("tonemap.ldr", ImageDesc::new(format, SizeClass::FULL));
            p.tonemap.add(g, tone_in, &mut ldr, &s.tonemap);
            p.fxaa.add(g, &ldr, target, &s.fxaa);
        }
        _ => p.tonemap.add(g, tone_in, target, &s.tonemap),
    }
}
