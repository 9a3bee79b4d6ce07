//! Voxel volumes cast shadows: after the mesh shadow pass (when the static map is re-rendered),
//! each volume drawn as first hit or cubes adds the visible faces of its voxels (the face list
//! of `voxel_faces`, indirect draw of points, geometry-shader cubes) to the shadow map.
#![deny(unsafe_code)]
use super::shadow::SHADOW_FORMAT;
use crate::gpu_types::{VolumePush, VoxelShadowPush};
use crate::graph::{Graph, Handle, Image, PassId};
use crate::render::volume_gpu::{VolumeGpu, VolumeHandles};
use crate::settings::ShadowSettings;
use crate::shaders::gen::{voxel_shadow_geom as geom, voxel_shadow_vert as vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct VoxelShadowPass {
    pipeline: Pipeline,
}

impl VoxelShadowPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let pipeline = Pipeline::graphics(
            gpu,
            &GraphicsDesc {
                geometry: Some(shaders.get(geom::FILE)?),
                topology: vk::PrimitiveTopology::POINT_LIST,
                depth_format: Some(SHADOW_FORMAT),
                depth_test: true,
                depth_write: true,
                // As the mesh shadow pass: depth 0 near .. 1 far, biased.
                depth_compare: vk::CompareOp::LESS,
                depth_bias: true,
                ..GraphicsDesc::new("voxel_shadow", shaders.get(vert::FILE)?)
            },
        )?;
        Ok(Self { pipeline })
    }

    /// One pass per volume (`voxel_shadow`, `voxel_shadow.1`, ...) into the map (loaded),
    /// drawn into every atlas cell (as the mesh shadow pass); `push.origin` is relative to the
    /// shadow map's origin. With `blocks`, only those blocks of the volume's face lists (a
    /// streamed terrain's chunks that arrived since the map was rendered: depth testing makes
    /// adding them equal to a full render).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: VoxelShadowInputs<'a, '_>, s: &ShadowSettings) -> VoxelShadowOutputs {
        let p = &self.pipeline;
        let (bias_c, bias_s) = (s.bias_constant, s.bias_slope);
        let (cells, side, push) = (i.cells, i.side, i.push);
        let indirect = i.handles.indirect.clone();
        let (v, blocks) = (i.volume, i.blocks);
        g.pass(PassId::VoxelShadow(i.index as u16), PassKind::Graphics)
            .depth(i.map, None)
            .storage_read(vert::FACES, &i.handles.faces)
            .indirect(&i.handles.indirect)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.set_depth_bias(bias_c, bias_s);
                let args = ctx.buffer(&indirect)?;
                for (c, view_proj) in cells.iter().enumerate() {
                    ctx.rec.set_viewport_rect(c as u32 * side, 0, side, side);
                    let cell = VoxelShadowPush { light_view_proj: view_proj.to_cols_array_2d(), origin: push.origin, voxel_size: push.voxel_size, params: push.params, axes: push.packed_axes() };
                    ctx.rec.push_constants(p, bytemuck::bytes_of(&cell))?;
                    match &blocks {
                        Some(b) => v.draw_face_blocks(ctx.rec, args, b),
                        None => v.draw_faces(ctx.rec, args),
                    }
                }
                Ok(())
            });
        VoxelShadowOutputs
    }
}

pub struct VoxelShadowInputs<'a, 'h> {
    /// The shadow map (loaded, depth written).
    pub map: &'h mut Handle<Image>,
    /// The atlas cells' light matrices and a cell's side.
    pub cells: Vec<glam::Mat4>,
    pub side: u32,
    /// Which volume of the frame (the pass index).
    pub index: usize,
    pub handles: &'h VolumeHandles,
    /// The volume (how its face lists' draws lie in the indirect buffer).
    pub volume: &'a VolumeGpu,
    /// Only these blocks of its face lists (None: all).
    pub blocks: Option<Vec<u32>>,
    pub push: VolumePush,
}

/// The faces are drawn into the map handle of the inputs (nothing new).
pub struct VoxelShadowOutputs;
