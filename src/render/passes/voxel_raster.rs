//! Voxel cube raster: one indirect draw of points per volume (the vertex count was written by
//! the `voxel_faces` compute pass when the volume was uploaded); the geometry shader expands
//! each point into the camera-facing visible faces of a cube (edge = cube scale x voxel size),
//! drawn into the G-buffer with the mesh pass's depth test.
#![deny(unsafe_code)]
use super::gbuffer::{GbufferOutputs, ALBEDO_FORMAT, DEPTH_FORMAT, EMISSIVE_FORMAT, MATERIAL_FORMAT, NORMAL_FORMAT};
use crate::gpu_types::VolumePush;
use crate::graph::Graph;
use crate::render::frame_buffers::FrameBuffers;
use crate::render::volume_gpu::VolumeGpu;
use crate::shaders::gen::{voxel_raster_frag, voxel_raster_geom as geom, voxel_raster_vert as vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct VoxelRasterPass {
    pipeline: Pipeline,
}

impl VoxelRasterPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let pipeline = Pipeline::graphics(
            gpu,
            &GraphicsDesc {
                geometry: Some(shaders.get(geom::FILE)?),
                fragment: Some(shaders.get(voxel_raster_frag::FILE)?),
                topology: vk::PrimitiveTopology::POINT_LIST,
                color_formats: vec![NORMAL_FORMAT, ALBEDO_FORMAT, MATERIAL_FORMAT, EMISSIVE_FORMAT],
                depth_format: Some(DEPTH_FORMAT),
                depth_test: true,
                depth_write: true,
                depth_compare: vk::CompareOp::GREATER,
                ..GraphicsDesc::new("voxel_raster", shaders.get(vert::FILE)?)
            },
        )?;
        Ok(Self { pipeline })
    }

    pub fn volume_layout(&self) -> vk::DescriptorSetLayout {
        self.pipeline.set_layout(vert::VOLUME_TEX.set).unwrap_or_default()
    }

    /// One pass per volume (`voxel_raster`, `voxel_raster.1`, ...): each binds its face list.
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, gbuffer: &mut GbufferOutputs, frame: &'a FrameBuffers, index: usize, v: &'a VolumeGpu, push: VolumePush) {
        let p = &self.pipeline;
        let name = if index == 0 { "voxel_raster".to_string() } else { format!("voxel_raster.{index}") };
        g.pass(&name, PassKind::Graphics)
            .depth(&mut gbuffer.depth, None)
            .color(&mut gbuffer.normal, None)
            .color(&mut gbuffer.albedo, None)
            .color(&mut gbuffer.material, None)
            .color(&mut gbuffer.emissive, None)
            .uniform(geom::FRAME, &frame.constants)
            .storage_buffer(vert::FACES, &v.faces)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.bind_set(p, vert::VOLUME_TEX.set, v.raster_set);
                ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                ctx.rec.draw_indirect(&v.indirect);
                Ok(())
            });
    }
}
