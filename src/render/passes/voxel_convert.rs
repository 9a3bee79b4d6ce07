//! In-frame GPU voxelization, after `voxelize_gpu`: `voxel_convert` turns the voxelizer's packed
//! R32_UINT colour volume into the render volume's RGBA16F colour image (the ray march, cubes
//! and occupancy build sample a float image with linear filtering, which R32_UINT cannot give,
//! so the packed format is converted rather than sampled directly) and resets the face list's
//! indirect count; `publish` (after the occupancy / face build) leaves the render volume's
//! images readable by every later pass, which bind them through pooled descriptor sets outside
//! the graph.
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image};
use crate::shaders::gen::voxel_convert_comp as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, Buffer, GfxResult, Gpu, PassKind, Pipeline, Recorder};

/// The render volume's colour image format (storage-writable, linearly filterable).
pub const RENDER_COLOR_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

pub struct VoxelConvertPass {
    pipeline: Pipeline,
}

/// A global memory barrier for the buffers the graph does not track (face list, indirect draw).
fn memory_barrier(rec: &Recorder, src: vk::PipelineStageFlags2, dst: vk::PipelineStageFlags2, dst_access: vk::AccessFlags2) {
    let mb = vk::MemoryBarrier2::default()
        .src_stage_mask(src)
        .src_access_mask(vk::AccessFlags2::MEMORY_WRITE)
        .dst_stage_mask(dst)
        .dst_access_mask(dst_access);
    rec.barrier(&[], &[], &[mb]);
}

impl VoxelConvertPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipeline: Pipeline::compute(gpu, "voxel_convert", &shaders.get(sh::FILE)?)? })
    }

    /// `packed` (the voxelizer's colour) -> `color` (the render volume, overwritten); the face
    /// list's `indirect` count is reset for `voxel_faces`.
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, packed: &Handle<Image>, color: &mut Handle<Image>, indirect: &'a Buffer, dims: [u32; 3]) {
        let p = &self.pipeline;
        g.pass("voxel_convert", PassKind::Compute)
            .storage_read(sh::PACKED_COLOR, packed)
            .storage_write(sh::COLOR_OUT, color)
            .storage_buffer(sh::DRAW, indirect)
            .record(move |ctx| {
                // Earlier frames' indirect draws and vertex reads of the face list (WAR).
                memory_barrier(ctx.rec, vk::PipelineStageFlags2::ALL_COMMANDS, vk::PipelineStageFlags2::COMPUTE_SHADER, vk::AccessFlags2::SHADER_STORAGE_WRITE);
                ctx.bind(p)?;
                ctx.rec.dispatch(dims[0].div_ceil(4), dims[1].div_ceil(4), dims[2].div_ceil(4));
                // The reset count is read and appended to by voxel_faces (compute).
                memory_barrier(
                    ctx.rec,
                    vk::PipelineStageFlags2::COMPUTE_SHADER,
                    vk::PipelineStageFlags2::COMPUTE_SHADER,
                    vk::AccessFlags2::SHADER_STORAGE_READ | vk::AccessFlags2::SHADER_STORAGE_WRITE,
                );
                Ok(())
            });
    }

    /// Transitions the render volume's images to SHADER_READ_ONLY (graph barrier into this
    /// compute pass) and chains a global barrier to every later stage (the passes that read
    /// them, the face list and the indirect count through pooled sets and untracked buffers).
    pub fn add_publish(&self, g: &mut Graph<'_>, images: [&Handle<Image>; 3]) {
        let mut b = g.pass("voxel_publish", PassKind::Compute).side_effect();
        for h in images {
            b = b.reads(h, Access::Sampled);
        }
        b.record(move |ctx| {
            memory_barrier(
                ctx.rec,
                vk::PipelineStageFlags2::COMPUTE_SHADER,
                vk::PipelineStageFlags2::ALL_COMMANDS,
                vk::AccessFlags2::MEMORY_READ | vk::AccessFlags2::INDIRECT_COMMAND_READ,
            );
            Ok(())
        });
    }
}
