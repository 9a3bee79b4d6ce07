//! Lighting pass (compute): Blinn-Phong or Phong over every light from the G-buffer, into HDR,
//! with the main light's shadow map and SSAO when present. `lighting.comp` is compiled once per
//! valid `LightingFeatures` key (generated `#define` sets, `shaders::variants::LIGHTING`), so a
//! disabled feature binds nothing; the pipeline of a key is created the first time a frame
//! uses it. `ATLAS` adds cascade selection and spot-light cells to the static map's code.
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use crate::graph::{Graph, Handle, Image, ImageDesc, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::pipeline_cache::ComputeVariants;
use crate::shaders::gen::lighting_comp as sh;
use crate::shaders::variants::LIGHTING;
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind, SamplerInfo};

bitflags::bitflags! {
    /// The optional inputs of one lighting variant; bit i is `shaders::variants::LIGHTING.defines[i]`.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub struct LightingFeatures: u32 {
        /// The shadow map (`WITH_SHADOWS`).
        const SHADOW = 1 << 0;
        /// The map is an atlas: cascades and spot-light cells (`WITH_SHADOW_ATLAS`; needs SHADOW).
        const ATLAS = 1 << 1;
        /// SSAO (`WITH_AO`).
        const AO = 1 << 2;
        /// Per-tile light lists (`WITH_TILES`).
        const TILES = 1 << 3;
        /// Image-based lighting from the sky (`WITH_IBL`, `passes::ibl`).
        const IBL = 1 << 4;
        /// Voxel cone-traced GI (`WITH_GI`): the traced images (`passes::gi_trace`).
        const GI = 1 << 5;
    }
}

impl LightingFeatures {
    /// The `#define`s this key compiles `lighting.comp` with.
    pub fn defines(self) -> Vec<&'static str> {
        LIGHTING.defines_of(self.bits())
    }

    /// What a frame's inputs need (the atlas only with a map).
    pub fn of(i: &LightingInputs) -> Self {
        let mut f = Self::empty();
        f.set(Self::SHADOW, i.shadow_map.is_some());
        f.set(Self::ATLAS, i.shadow_map.is_some() && i.shadow_atlas);
        f.set(Self::AO, i.ao.is_some());
        f.set(Self::TILES, i.tiles.is_some());
        f.set(Self::IBL, i.ibl.is_some());
        f.set(Self::GI, i.gi.is_some());
        f
    }
}

/// The lighting pass's push block (`LightingPushBlock` in lighting.comp) when GI or IBL is on:
/// the fields of an input that is off are zero and unread.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LightingPush {
    pub gi: crate::render::gi::GiTracePush,
    pub ibl: crate::gpu_types::IblPush,
}

pub struct LightingPass {
    pipelines: ComputeVariants,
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
    /// Image-based lighting (`passes::ibl`) and its push constants.
    pub ibl: Option<(&'h super::ibl::IblOutputs, crate::gpu_types::IblPush)>,
    /// Voxel cone-traced GI: the traced (or accumulated) images at the trace resolution and
    /// their push constants (`passes::gi_trace`).
    pub gi: Option<&'h super::gi_trace::GiTraceOutputs>,
}

pub struct LightingOutputs {
    pub hdr: Handle<Image>,
}

impl LightingPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipelines: ComputeVariants::new(gpu, shaders, &LIGHTING, "lighting")? })
    }

    /// The feature keys whose pipeline has been created (by a frame that used it).
    pub fn variants_created(&self) -> Vec<LightingFeatures> {
        self.pipelines.created().into_iter().map(LightingFeatures::from_bits_retain).collect()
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
            pass = pass.uniform(sh::SHADOW, &i.frame.shadow).sampled_with(sh::SHADOW_MAP, map, n);
        }
        if let Some(ao) = i.ao {
            pass = pass.sampled(sh::AO_TEX, ao);
        }
        if let Some(tiles) = i.tiles {
            pass = pass.sampled_with(sh::LIGHT_TILES, tiles, n);
        }
        let ibl_push = i.ibl.as_ref().map(|(_, p)| *p);
        if let Some((ibl, _)) = i.ibl {
            let l = SamplerInfo::LINEAR_CLAMP;
            pass = pass.sampled_with(sh::IBL_SPEC, &ibl.specular, l).sampled_with(sh::IBL_SH, &ibl.sh, n).sampled_with(sh::IBL_LUT, &ibl.lut, l);
        }
        let gi_push = i.gi.map(|t| t.push);
        if let Some(t) = i.gi {
            pass = pass.sampled_with(sh::GI_DIFFUSE_TEX, &t.diffuse, n).sampled_with(sh::GI_SPECULAR_TEX, &t.specular, n);
        }
        let key = LightingFeatures::of(&i).bits();
        let pipelines = &self.pipelines;
        pass.record(move |ctx| {
            let pipeline = pipelines.get(key)?;
            ctx.bind(pipeline)?;
            // One push block for both optional inputs (a shader has one): GI's, then IBL's.
            if ibl_push.is_some() || gi_push.is_some() {
                let push = LightingPush { gi: gi_push.unwrap_or_default(), ibl: ibl_push.unwrap_or_default() };
                ctx.rec.push_constants(pipeline, bytemuck::bytes_of(&push))?;
            }
            ctx.rec.dispatch(extent.width.div_ceil(8), extent.height.div_ceil(8), 1);
            Ok(())
        });
        LightingOutputs { hdr }
    }
}

#[cfg(test)]
mod tests {
    use super::LightingFeatures as F;
    use crate::shaders::gen::lighting_comp;
    use crate::shaders::variants::LIGHTING;

    #[test]
    fn feature_keys_map_to_their_defines() {
        assert!(F::empty().defines().is_empty());
        assert_eq!(F::SHADOW.defines(), ["WITH_SHADOWS"]);
        assert_eq!((F::SHADOW | F::ATLAS).defines(), ["WITH_SHADOWS", "WITH_SHADOW_ATLAS"]);
        assert_eq!((F::AO | F::TILES).defines(), ["WITH_AO", "WITH_TILES"]);
        assert_eq!(F::all().defines(), ["WITH_SHADOWS", "WITH_SHADOW_ATLAS", "WITH_AO", "WITH_TILES", "WITH_IBL", "WITH_GI"]);
        assert_eq!(F::IBL.defines(), ["WITH_IBL"]);
        assert_eq!(F::GI.defines(), ["WITH_GI"]);
        // One define per flag, and every flag is a key bit of the table.
        assert_eq!(F::all().bits(), (1 << LIGHTING.defines.len()) - 1);
        // The atlas needs the map; every other combination is a variant.
        assert!(!LIGHTING.is_valid(F::ATLAS.bits()) && !LIGHTING.is_valid((F::ATLAS | F::AO).bits()));
        assert!(LIGHTING.is_valid((F::SHADOW | F::ATLAS | F::AO | F::TILES).bits()));
        assert!(!LIGHTING.is_valid(1 << 6), "an unknown bit is not a variant");
        assert_eq!(LIGHTING.keys().len(), 48);
    }

    #[test]
    fn every_define_is_used_by_the_shader_and_every_variant_is_built_distinct() {
        let src = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/lighting.comp")).expect("lighting.comp");
        for d in LIGHTING.defines {
            assert!(src.contains(&format!("#ifdef {d}")), "lighting.comp never tests {d}");
        }
        let keys: Vec<u32> = lighting_comp::VARIANTS.iter().map(|v| v.0).collect();
        assert_eq!(keys, LIGHTING.keys(), "build.rs compiled every valid key, key 0 first");
        // The defines reached the compiler: no two variants are the same SPIR-V.
        for (i, a) in lighting_comp::VARIANTS.iter().enumerate() {
            for b in &lighting_comp::VARIANTS[i + 1..] {
                assert_ne!(a.1, b.1, "variants {:#06b} and {:#06b} compiled identically", a.0, b.0);
            }
        }
        assert!(lighting_comp::variant(F::ATLAS.bits()).is_none());
    }
}
