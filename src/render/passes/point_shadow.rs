//! Point clouds cast shadows: after the mesh and voxel shadow passes (when the map is
//! re-rendered), each cloud draws a disc per point, facing the light, into every atlas cell
//! (`point_shadow`, `point_shadow.1`, ...). Screen-size point clouds cast with the world size
//! their point spacing gives (`PointCloudGpu::shadow_size`).
#![deny(unsafe_code)]
use super::shadow::SHADOW_FORMAT;
use crate::gpu_types::PointShadowPush;
use crate::graph::{Graph, Handle, Image, PassId};
use crate::render::scene_gpu::PointCloudGpu;
use crate::settings::ShadowSettings;
use crate::shaders::gen::{point_shadow_frag as frag, point_shadow_vert as vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct PointShadowPass {
    pipeline: Pipeline,
}

pub struct PointShadowInputs<'a, 'h> {
    /// The shadow map (loaded, depth written).
    pub map: &'h mut Handle<Image>,
    /// The atlas cells' light matrices and a cell's side.
    pub cells: &'a [glam::Mat4],
    pub side: u32,
    /// Which cloud of the frame (the pass index).
    pub index: usize,
    pub cloud: &'a PointCloudGpu,
    /// The shadow map's origin (world); the cloud is placed relative to it.
    pub shadow_origin: glam::DVec3,
}

/// The discs are drawn into the map handle of the inputs (nothing new).
pub struct PointShadowOutputs;

impl PointShadowPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let pipeline = Pipeline::graphics(
            gpu,
            &GraphicsDesc {
                fragment: Some(shaders.get(frag::FILE)?),
                depth_format: Some(SHADOW_FORMAT),
                depth_test: true,
                depth_write: true,
                // As the mesh shadow pass: depth 0 near .. 1 far, biased.
                depth_compare: vk::CompareOp::LESS,
                depth_bias: true,
                ..GraphicsDesc::new("point_shadow", shaders.get(vert::FILE)?)
            },
        )?;
        Ok(Self { pipeline })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: PointShadowInputs<'a, '_>, s: &ShadowSettings) -> PointShadowOutputs {
        let p = &self.pipeline;
        let (bias_c, bias_s) = (s.bias_constant, s.bias_slope);
        let (cells, side) = (i.cells, i.side);
        let o = (i.cloud.origin - i.shadow_origin).as_vec3();
        let origin = [o.x, o.y, o.z, i.cloud.shadow_size];
        let (count, vertices) = (i.cloud.count, i.cloud.count.saturating_mul(6));
        g.pass(PassId::PointShadow(i.index as u16), PassKind::Graphics)
            .depth(i.map, None)
            .storage_buffer(vert::POINTS, &i.cloud.points)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.set_depth_bias(bias_c, bias_s);
                for (c, view_proj) in cells.iter().enumerate() {
                    ctx.rec.set_viewport_rect(c as u32 * side, 0, side, side);
                    let push = PointShadowPush { light_view_proj: view_proj.to_cols_array_2d(), origin, params: [count, 0, 0, 0] };
                    ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                    ctx.rec.draw(vertices, 1);
                }
                Ok(())
            });
        PointShadowOutputs
    }
}
