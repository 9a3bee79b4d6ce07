//! Meshed terrain into the G-buffer: every chunk slot's six face ranges (the indirect
//! arguments `terrain_cull` wrote) in one multi-draw-indirect (a loop of single draws where the
//! device lacks multiDrawIndirect, with a warning when the pass is created; drawIndirectCount is
//! not used: culled ranges have instanceCount 0); the vertex shader pulls the
//! 8-byte quads (no vertex buffers), with the mesh pass's depth test and back-face culling.
#![deny(unsafe_code)]
use super::gbuffer::{GbufferOutputs, COLOR_FORMATS, DEPTH_FORMAT};
use crate::gpu_types::TerrainDrawPush;
use crate::graph::{Buffer, Graph, Handle, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::shaders::gen::{terrain_draw_frag as frag, terrain_draw_vert as vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct TerrainDrawPass {
    pipeline: Pipeline,
}

pub struct TerrainDrawInputs<'a, 'h> {
    /// The G-buffer drawn into (loaded, depth tested and written).
    pub gbuffer: &'h mut GbufferOutputs,
    pub frame: &'a FrameBuffers,
    pub quads: &'h Handle<Buffer>,
    pub table: &'h Handle<Buffer>,
    pub palette: &'h Handle<Buffer>,
    pub indirect: &'h Handle<Buffer>,
    pub slots: u32,
    pub push: TerrainDrawPush,
}

/// The quads are drawn into the G-buffer handles of the inputs (nothing new).
pub struct TerrainDrawOutputs;

impl TerrainDrawPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        if !gpu.device().features.multi_draw_indirect {
            log::warn!("terrain_draw: this device lacks multiDrawIndirect; the meshed terrain is drawn with one vkCmdDrawIndirect per chunk face range instead of one call");
        }
        let pipeline = Pipeline::graphics(
            gpu,
            &GraphicsDesc {
                fragment: Some(shaders.get(frag::FILE)?),
                cull_mode: vk::CullModeFlags::BACK,
                color_formats: COLOR_FORMATS.to_vec(),
                depth_format: Some(DEPTH_FORMAT),
                depth_test: true,
                depth_write: true,
                depth_compare: vk::CompareOp::GREATER,
                ..GraphicsDesc::new("terrain_draw", shaders.get(vert::FILE)?)
            },
        )?;
        Ok(Self { pipeline })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: TerrainDrawInputs<'a, '_>) -> TerrainDrawOutputs {
        let p = &self.pipeline;
        let gb = i.gbuffer;
        let (indirect, push, count) = (i.indirect.clone(), i.push, i.slots * 6);
        g.pass(PassId::Other("terrain_draw"), PassKind::Graphics)
            .depth(&mut gb.depth, None)
            .color(&mut gb.normal, None)
            .color(&mut gb.albedo, None)
            .color(&mut gb.material, None)
            .color(&mut gb.emissive, None)
            .color(&mut gb.motion, None)
            .uniform(vert::FRAME, &i.frame.constants)
            .storage_read(vert::QUADS, i.quads)
            .storage_read(vert::CHUNKS, i.table)
            .storage_read(vert::PALETTE, i.palette)
            .indirect(i.indirect)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                let args = ctx.buffer(&indirect)?;
                ctx.rec.draw_indirect_multi(args, 0, count, 16);
                Ok(())
            });
        TerrainDrawOutputs
    }
}
