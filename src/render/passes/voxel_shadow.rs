//! Voxel volumes cast shadows: after the mesh shadow pass (when the static map is re-rendered),
//! each volume drawn as first hit or cubes adds the visible faces of its voxels (the face list
//! of `voxel_faces`, indirect draw of points, geometry-shader cubes) to the shadow map.
#![deny(unsafe_code)]
use super::shadow::SHADOW_FORMAT;
use crate::gpu_types::{VolumePush, VoxelShadowPush};
use crate::graph::{Graph, Handle, Image};
use crate::render::volume_gpu::VolumeGpu;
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

    /// One pass per volume (`voxel_shadow`, `voxel_shadow.1`, ...) into `map` (loaded), drawn
    /// into every atlas cell (`cells`: the cells' light matrices, `side`: a cell's side, as the
    /// mesh shadow pass); `push.origin` is relative to the shadow map's origin.
    #[allow(clippy::too_many_arguments)]
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, map: &mut Handle<Image>, cells: &'a [glam::Mat4], side: u32, index: usize, v: &'a VolumeGpu, push: VolumePush, s: &ShadowSettings) {
        let p = &self.pipeline;
        let (bias_c, bias_s) = (s.bias_constant, s.bias_slope);
        let name = if index == 0 { "voxel_shadow".to_string() } else { format!("voxel_shadow.{index}") };
        g.pass(&name, PassKind::Graphics).depth(map, None).storage_buffer(vert::FACES, &v.faces).record(move |ctx| {
            ctx.bind(p)?;
            ctx.rec.set_depth_bias(bias_c, bias_s);
            for (c, view_proj) in cells.iter().enumerate() {
                ctx.rec.set_viewport_rect(c as u32 * side, 0, side, side);
                let cell = VoxelShadowPush { light_view_proj: view_proj.to_cols_array_2d(), origin: push.origin, voxel_size: push.voxel_size, params: push.params };
                ctx.rec.push_constants(p, bytemuck::bytes_of(&cell))?;
                ctx.rec.draw_indirect(&v.indirect);
            }
            Ok(())
        });
    }
}
