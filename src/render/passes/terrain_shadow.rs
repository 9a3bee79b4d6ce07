//! The meshed terrain casts shadows: after the mesh shadow pass (when the static map is
//! re-rendered), the chunks of a range of slots (all of them, or one slice of a time-sliced
//! rebuild, `shadow_rebuild`) are drawn with the indirect arguments `terrain_cull` writes for
//! the shadow map into every atlas cell by vertex pulling (`terrain_shadow.vert`), depth only,
//! biased like the mesh shadow pass.
#![deny(unsafe_code)]
use super::shadow::SHADOW_FORMAT;
use super::terrain_cull::eye_split;
use crate::gpu_types::TerrainShadowPush;
use crate::graph::{Buffer, Graph, Handle, Image, PassId};
use crate::settings::ShadowSettings;
use crate::shaders::gen::terrain_shadow_vert as vert;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct TerrainShadowPass {
    pipeline: Pipeline,
}

pub struct TerrainShadowInputs<'h> {
    /// The shadow map (loaded, depth written).
    pub map: &'h mut Handle<Image>,
    /// The atlas cells' light matrices and a cell's side.
    pub cells: Vec<glam::Mat4>,
    pub side: u32,
    pub quads: &'h Handle<Buffer>,
    pub table: &'h Handle<Buffer>,
    /// Indirect arguments of every slot (6 commands each: the shadow cull's).
    pub indirect: &'h Handle<Buffer>,
    /// The slots drawn.
    pub slots: std::ops::Range<u32>,
    /// The shadow map's origin in terrain voxels, and the voxel size.
    pub origin: glam::DVec3,
    pub voxel_size: f64,
}

/// The quads are drawn into the map handle of the inputs (nothing new).
pub struct TerrainShadowOutputs;

impl TerrainShadowPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let pipeline = Pipeline::graphics(
            gpu,
            &GraphicsDesc {
                depth_format: Some(SHADOW_FORMAT),
                depth_test: true,
                depth_write: true,
                // As the mesh shadow pass: depth 0 near .. 1 far, biased.
                depth_compare: vk::CompareOp::LESS,
                depth_bias: true,
                ..GraphicsDesc::new("terrain_shadow", shaders.get(vert::FILE)?)
            },
        )?;
        Ok(Self { pipeline })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: TerrainShadowInputs<'_>, s: &ShadowSettings) -> TerrainShadowOutputs {
        let p = &self.pipeline;
        let (bias_c, bias_s) = (s.bias_constant, s.bias_slope);
        let (cells, side) = (i.cells, i.side);
        // 6 commands of 16 bytes per slot
        let (offset, count) = (i.slots.start as u64 * 6 * 16, i.slots.len() as u32 * 6);
        let (eye, frac) = eye_split(i.origin);
        let frac = [frac[0], frac[1], frac[2], i.voxel_size as f32];
        let indirect = i.indirect.clone();
        g.pass(PassId::Other("terrain_shadow"), PassKind::Graphics)
            .depth(i.map, None)
            .storage_read(vert::QUADS, i.quads)
            .storage_read(vert::CHUNKS, i.table)
            .indirect(i.indirect)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.set_depth_bias(bias_c, bias_s);
                let args = ctx.buffer(&indirect)?;
                for (c, view_proj) in cells.iter().enumerate() {
                    ctx.rec.set_viewport_rect(c as u32 * side, 0, side, side);
                    let cell = TerrainShadowPush { light_view_proj: view_proj.to_cols_array_2d(), eye, frac };
                    ctx.rec.push_constants(p, bytemuck::bytes_of(&cell))?;
                    if count > 0 {
                        ctx.rec.draw_indirect_multi(args, offset, count, 16);
                    }
                }
                Ok(())
            });
        TerrainShadowOutputs
    }
}
