//! Point clouds into the G-buffer: one pass per cloud (`point_splat`, `point_splat.1`, ...),
//! six vertices per point read from the cloud's point buffer (no vertex buffer). Points are
//! camera-facing discs of a fixed pixel size or world-size sphere impostors with their real
//! depth (`point_splat.frag`), depth tested and written like meshes, so the lighting pass lights
//! and shadows them like any G-buffer surface.
#![deny(unsafe_code)]
use super::gbuffer::{GbufferOutputs, COLOR_FORMATS, DEPTH_FORMAT};
use crate::gpu_types::{FrameConstants, PointPush, POINT_SCREEN, POINT_WORLD};
use crate::graph::{Graph, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::scene_gpu::PointCloudGpu;
use crate::scene::PointSize;
use crate::shaders::gen::{point_splat_frag as frag, point_splat_vert as vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};
use glam::{DVec3, Mat4};

pub struct PointSplatPass {
    pipeline: Pipeline,
}

pub struct PointSplatInputs<'a, 'h> {
    /// The G-buffer drawn into (loaded, depth tested and written).
    pub gbuffer: &'h mut GbufferOutputs,
    pub frame: &'a FrameBuffers,
    /// This frame's constants (the projection scale of screen-size points).
    pub constants: &'a FrameConstants,
    /// Which cloud of the frame (the pass index).
    pub index: usize,
    pub cloud: &'a PointCloudGpu,
    /// The camera position the frame is relative to.
    pub eye: DVec3,
}

/// The points are drawn into the G-buffer handles of the inputs (nothing new).
pub struct PointSplatOutputs;

/// The push block for `cloud` seen from `eye` with `constants`' projection.
pub fn point_push(cloud: &PointCloudGpu, eye: DVec3, constants: &FrameConstants) -> PointPush {
    let view_proj = Mat4::from_cols_array_2d(&constants.view_proj);
    let view = Mat4::from_cols_array_2d(&constants.view);
    let proj = view_proj * view.inverse();
    let (mode, size) = match cloud.size {
        PointSize::Screen(px) => (POINT_SCREEN, px),
        PointSize::World(w) => (POINT_WORLD, w),
    };
    let o = (cloud.origin - eye).as_vec3();
    PointPush { origin: [o.x, o.y, o.z, size], proj: [proj.x_axis.x, proj.y_axis.y, 0.0, 0.0], params: [mode, cloud.count, 0, 0] }
}

impl PointSplatPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let pipeline = Pipeline::graphics(
            gpu,
            &GraphicsDesc {
                fragment: Some(shaders.get(frag::FILE)?),
                color_formats: COLOR_FORMATS.to_vec(),
                depth_format: Some(DEPTH_FORMAT),
                depth_test: true,
                depth_write: true,
                // Reverse-Z: nearer is greater.
                depth_compare: vk::CompareOp::GREATER,
                ..GraphicsDesc::new("point_splat", shaders.get(vert::FILE)?)
            },
        )?;
        Ok(Self { pipeline })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: PointSplatInputs<'a, '_>) -> PointSplatOutputs {
        let p = &self.pipeline;
        let push = point_push(i.cloud, i.eye, i.constants);
        let vertices = i.cloud.count.saturating_mul(6);
        let gb = i.gbuffer;
        g.pass(PassId::PointSplat(i.index as u16), PassKind::Graphics)
            .depth(&mut gb.depth, None)
            .color(&mut gb.normal, None)
            .color(&mut gb.albedo, None)
            .color(&mut gb.material, None)
            .color(&mut gb.emissive, None)
            .color(&mut gb.motion, None)
            .uniform(vert::FRAME, &i.frame.constants)
            .storage_buffer(vert::POINTS, &i.cloud.points)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                ctx.rec.draw(vertices, 1);
                Ok(())
            });
        PointSplatOutputs
    }
}
