//! Tiled light culling (compute): per 16x16 tile, the view-depth bounds of the G-buffer depth
//! and the sorted list of lights whose bounding sphere (the range where their windowed
//! attenuation reaches zero, see `light_range`) touches the tile's frustum slab. The lighting
//! pass then loops over its tile's list only. The lists live in an R32_UINT image (one 16x16
//! texel block per tile: count, then indices; `shaders/include/light_tiles.glsl`), so the
//! graph orders the two passes like any other image dependency. Also the heat-map xray.
#![deny(unsafe_code)]
use super::gbuffer::GbufferOutputs;
use crate::gpu_types::DebugPush;
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId, SizeClass};
use crate::render::frame_buffers::FrameBuffers;
use crate::scene::{Light, LightKind};
use crate::shaders::gen::{fullscreen_vert, light_cull_comp as sh, light_tiles_view_frag as view_sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline, SamplerInfo};

pub const TILE_SIZE: u32 = 16;
/// Lights one tile can list; a tile touched by more loops over every light (still exact).
pub const TILE_CAPACITY: u32 = 255;
pub const TILE_OVERFLOW: u32 = u32::MAX;
pub const TILE_FORMAT: vk::Format = vk::Format::R32_UINT;

/// The distance at which a point/spot light's contribution is cut to zero: where
/// `peak · attenuation(d)` falls to `cutoff`, with `peak` the largest of the light's
/// intensity × diffuse/specular colour (× π, the PBR mode's radiance scale) and its ambient
/// colour. The lighting pass multiplies attenuation by a smooth window that is exactly zero
/// there (Karis 2013), with or without culling, so culling at this radius loses nothing.
/// `None`: unbounded (directional lights, no falloff, or `cutoff <= 0`).
pub fn light_range(l: &Light, cutoff: f32) -> Option<f32> {
    if matches!(l.kind, LightKind::Directional { .. }) || cutoff.is_nan() || cutoff <= 0.0 {
        return None;
    }
    let peak = (l.intensity.max(0.0) * l.diffuse.max(l.specular).max_element() * std::f32::consts::PI).max(l.ambient.max_element());
    let mut unit = l.clone();
    unit.intensity = 1.0;
    unit.diffuse = glam::Vec3::splat(peak.max(0.0));
    let r = unit.range(cutoff);
    r.is_finite().then_some(r.max(0.0))
}

pub struct LightCullPass {
    cull: Pipeline,
    view: Pipeline,
}

impl LightCullPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary, output: vk::Format) -> GfxResult<Self> {
        let desc = GraphicsDesc::fullscreen("light_tiles_view", shaders.get(fullscreen_vert::FILE)?, shaders.get(view_sh::FILE)?, output);
        Ok(Self { cull: Pipeline::compute(gpu, "light_cull", &shaders.get(sh::FILE)?)?, view: Pipeline::graphics(gpu, &desc)? })
    }

    /// The tile image (one 16x16 texel block per tile), for the lighting pass.
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, gbuffer: &GbufferOutputs, frame: &'a FrameBuffers) -> Handle<Image> {
        let (tx, ty) = (g.output.width.div_ceil(TILE_SIZE), g.output.height.div_ceil(TILE_SIZE));
        let size = SizeClass::Absolute { width: tx * TILE_SIZE, height: ty * TILE_SIZE };
        let mut tiles = g.create("light_cull.tiles", ImageDesc::new(TILE_FORMAT, size));
        g.pass(PassId::LightCull, PassKind::Compute)
            .uniform(sh::FRAME, &frame.constants)
            .storage_buffer(sh::LIGHTS, &frame.lights)
            .sampled_with(sh::DEPTH_TEX, &gbuffer.depth, SamplerInfo::NEAREST_CLAMP)
            .storage_write(sh::TILE_OUT, &mut tiles)
            .record(move |ctx| {
                ctx.bind(&self.cull)?;
                ctx.rec.dispatch(tx, ty, 1);
                Ok(())
            });
        tiles
    }

    /// Heat map of lights per tile into `target`; `full` lights show as red.
    pub fn add_view<'a>(&'a self, g: &mut Graph<'a>, tiles: &Handle<Image>, target: &mut Handle<Image>, full: u32) {
        let push = DebugPush { mode: [0; 4], params: [full.max(1) as f32, 0.0, 0.0, 0.0] };
        g.pass(PassId::LightTilesView, PassKind::Graphics)
            .sampled_with(view_sh::LIGHT_TILES, tiles, SamplerInfo::NEAREST_CLAMP)
            .color(target, Some([0.0, 0.0, 0.0, 1.0]))
            .record(move |ctx| ctx.draw_fullscreen(&self.view, bytemuck::bytes_of(&push)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec3, Vec3};

    #[test]
    fn range_bounds_every_term_and_directional_is_unbounded() {
        let mut p = Light::point("p", DVec3::ZERO, Vec3::new(1.0, 0.5, 0.2), 2.0);
        let r = light_range(&p, 1.0 / 256.0).expect("bounded");
        let peak = 2.0 * std::f32::consts::PI;
        assert!((peak * p.attenuation(r) - 1.0 / 256.0).abs() < 1e-5, "{r}");
        p.specular = Vec3::splat(3.0);
        assert!(light_range(&p, 1.0 / 256.0).unwrap() > r, "a stronger specular colour widens the range");
        assert_eq!(light_range(&Light::directional("d", Vec3::NEG_Y, Vec3::ONE, 1.0), 0.01), None);
        p.linear = 0.0;
        p.quadratic = 0.0;
        assert_eq!(light_range(&p, 0.01), None, "no falloff: unbounded");
        assert_eq!(light_range(&Light::point("p", DVec3::ZERO, Vec3::ONE, 1.0), 0.0), None);
    }
}
