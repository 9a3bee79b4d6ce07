//! Lighting pass (compute): Blinn-Phong or Phong over every light from the G-buffer, into HDR,
//! with the main light's shadow map and SSAO when present. One pipeline per combination
//! (`lighting[_tiled][_shadow|_atlas][_ao].comp`), so a disabled feature binds nothing; `_atlas`
//! adds cascade selection and spot-light cells to the static map's code.
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use crate::graph::{Graph, Handle, Image, ImageDesc, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::shaders::gen::{lighting_ao_comp, lighting_comp as sh, lighting_shadow_ao_comp, lighting_shadow_comp};
use crate::shaders::gen::{lighting_tiled_ao_comp, lighting_tiled_comp, lighting_tiled_shadow_ao_comp, lighting_tiled_shadow_comp};
use crate::shaders::gen::{lighting_atlas_ao_comp, lighting_atlas_comp, lighting_tiled_atlas_ao_comp, lighting_tiled_atlas_comp};
use crate::shaders::{Binding, ShaderLibrary};
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};

pub struct LightingPass {
    /// Indexed by `shadow + 3 * ao + 6 * tiles`, shadow 0: none, 1: static map, 2: atlas.
    pipelines: Vec<Pipeline>,
}

pub struct LightingInputs<'h, 'a> {
    pub gbuffer: &'h GbufferOutputs,
    pub frame: &'a FrameBuffers,
    /// The shadow map (its constants are in `frame.shadow`).
    pub shadow_map: Option<&'h Handle<Image>>,
    /// The shadow map holds more than one cell (cascades or spot-light maps).
    pub shadow_atlas: bool,
    pub ao: Option<&'h Handle<Image>>,
    /// Per-tile light lists (`light_cull`); None: every light for every pixel.
    pub tiles: Option<&'h Handle<Image>>,
}

pub struct LightingOutputs {
    pub hdr: Handle<Image>,
}

// Binding numbers are the same in every variant (one include); these come from the variant
// that declares them.
const SHADOW: Binding = lighting_shadow_comp::SHADOW;
const SHADOW_MAP: Binding = lighting_shadow_comp::SHADOW_MAP;
const AO_TEX: Binding = lighting_ao_comp::AO_TEX;
const LIGHT_TILES: Binding = lighting_tiled_comp::LIGHT_TILES;

impl LightingPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let mut pipelines = Vec::new();
        for (name, file) in [
            ("lighting", sh::FILE),
            ("lighting.shadow", lighting_shadow_comp::FILE),
            ("lighting.atlas", lighting_atlas_comp::FILE),
            ("lighting.ao", lighting_ao_comp::FILE),
            ("lighting.shadow_ao", lighting_shadow_ao_comp::FILE),
            ("lighting.atlas_ao", lighting_atlas_ao_comp::FILE),
            ("lighting.tiled", lighting_tiled_comp::FILE),
            ("lighting.tiled_shadow", lighting_tiled_shadow_comp::FILE),
            ("lighting.tiled_atlas", lighting_tiled_atlas_comp::FILE),
            ("lighting.tiled_ao", lighting_tiled_ao_comp::FILE),
            ("lighting.tiled_shadow_ao", lighting_tiled_shadow_ao_comp::FILE),
            ("lighting.tiled_atlas_ao", lighting_tiled_atlas_ao_comp::FILE),
        ] {
            pipelines.push(Pipeline::compute(gpu, name, &shaders.get(file)?)?);
        }
        Ok(Self { pipelines })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: LightingInputs<'_, 'a>) -> LightingOutputs {
        let mut hdr = g.create("lighting.hdr", ImageDesc::rgba16f(SizeClass::FULL));
        let extent = g.output;
        let n = SamplerInfo::NEAREST_CLAMP;
        let mut pass = g
            .pass("lighting", PassKind::Compute)
            .uniform(sh::FRAME, &i.frame.constants)
            .storage_buffer(sh::LIGHTS, &i.frame.lights)
            .sampled_with(sh::DEPTH_TEX, &i.gbuffer.depth, n)
            .sampled_with(sh::NORMAL_TEX, &i.gbuffer.normal, n)
            .sampled_with(sh::ALBEDO_TEX, &i.gbuffer.albedo, n)
            .sampled_with(sh::MATERIAL_TEX, &i.gbuffer.material, n)
            .sampled_with(sh::EMISSIVE_TEX, &i.gbuffer.emissive, n)
            .storage_write(sh::HDR_OUT, &mut hdr);
        if let Some(map) = i.shadow_map {
            pass = pass.uniform(SHADOW, &i.frame.shadow).sampled_with(SHADOW_MAP, map, n);
        }
        if let Some(ao) = i.ao {
            pass = pass.sampled(AO_TEX, ao);
        }
        if let Some(tiles) = i.tiles {
            pass = pass.sampled_with(LIGHT_TILES, tiles, n);
        }
        let shadow = match (i.shadow_map.is_some(), i.shadow_atlas) {
            (false, _) => 0,
            (true, false) => 1,
            (true, true) => 2,
        };
        let pipeline = &self.pipelines[shadow + 3 * i.ao.is_some() as usize + 6 * i.tiles.is_some() as usize];
        pass.record(move |ctx| {
            ctx.bind(pipeline)?;
            ctx.rec.dispatch(extent.width.div_ceil(8), extent.height.div_ceil(8), 1);
            Ok(())
        });
        LightingOutputs { hdr }
    }
}
