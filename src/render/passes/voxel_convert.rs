//! In-frame GPU voxelization, after `voxelize_gpu`: `voxel_convert` turns the voxelizer's packed
//! R32_UINT colour volume into the render volume's RGBA16F colour image (the ray march, cubes
//! and occupancy build sample a float image with linear filtering, which R32_UINT cannot give,
//! so the packed format is converted rather than sampled directly) and resets the face list's
//! indirect command (a graph buffer: `voxel_faces` appends to it after the occupancy build, the
//! cube draw reads it as indirect arguments; the graph orders all of them).
#![deny(unsafe_code)]
use crate::graph::{Buffer as GraphBuffer, Graph, Handle, Image, PassId};
use crate::shaders::gen::voxel_convert_comp as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, PassKind, Pipeline};

/// The render volume's colour image format (storage-writable, linearly filterable).
pub const RENDER_COLOR_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

pub struct VoxelConvertPass {
    pipeline: Pipeline,
}

pub struct VoxelConvertInputs<'h> {
    /// The voxelizer's packed colour (read).
    pub packed: &'h Handle<Image>,
    /// The render volume's colour image (overwritten).
    pub color: Handle<Image>,
    /// The face list's indirect command (overwritten: vertex count 0, one instance).
    pub indirect: Handle<GraphBuffer>,
    pub dims: [u32; 3],
}

pub struct VoxelConvertOutputs {
    pub color: Handle<Image>,
    pub indirect: Handle<GraphBuffer>,
}

impl VoxelConvertPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipeline: Pipeline::compute(gpu, "voxel_convert", &shaders.get(sh::FILE)?)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: VoxelConvertInputs<'_>) -> VoxelConvertOutputs {
        let p = &self.pipeline;
        let (mut color, mut indirect, dims) = (i.color, i.indirect, i.dims);
        g.pass(PassId::VoxelConvert, PassKind::Compute)
            .storage_read(sh::PACKED_COLOR, i.packed)
            .storage_write(sh::COLOR_OUT, &mut color)
            .storage_write(sh::DRAW, &mut indirect)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.dispatch(dims[0].div_ceil(4), dims[1].div_ceil(4), dims[2].div_ceil(4));
                Ok(())
            });
        VoxelConvertOutputs { color, indirect }
    }
}
