//! Voxel cube raster: one indirect draw of points per volume (the vertex count was written by
//! the `voxel_faces` compute pass when the volume was uploaded); the geometry shader expands
//! each point into the camera-facing visible faces of a cube (edge = cube scale x voxel size),
//! drawn into the G-buffer with the mesh pass's depth test.
#![deny(unsafe_code)]
use super::gbuffer::{GbufferOutputs, COLOR_FORMATS, DEPTH_FORMAT};
use crate::gpu_types::VolumePush;
use crate::graph::{Graph, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::volume_gpu::{VolumeGpu, VolumeHandles};
use crate::shaders::gen::{voxel_raster_frag, voxel_raster_geom as geom, voxel_raster_vert as vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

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
                color_formats: COLOR_FORMATS.to_vec(),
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

    /// One pass per volume (`voxel_raster`, `voxel_raster.1`, ...): an indirect draw of the
    /// volume's face list (graph buffers: the draw waits for a build in the same frame).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: VoxelRasterInputs<'a, '_>) -> VoxelRasterOutputs {
        let p = &self.pipeline;
        let (v, h, push) = (i.volume, i.handles, i.push);
        let gb = i.gbuffer;
        let indirect = h.indirect.clone();
        g.pass(PassId::VoxelRaster(i.index as u16), PassKind::Graphics)
            .depth(&mut gb.depth, None)
            .color(&mut gb.normal, None)
            .color(&mut gb.albedo, None)
            .color(&mut gb.material, None)
            .color(&mut gb.emissive, None)
            .color(&mut gb.motion, None)
            .uniform(geom::FRAME, &i.frame.constants)
            .storage_read(vert::FACES, &h.faces)
            .indirect(&h.indirect)
            // Set 1 (pooled): the volume and its occupancy.
            .reads(&h.image, Access::Sampled)
            .reads(&h.bricks, Access::Sampled)
            .reads(&h.coarse, Access::Sampled)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.bind_set(p, vert::VOLUME_TEX.set, v.raster_set);
                ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                let args = ctx.buffer(&indirect)?;
                v.draw_faces(ctx.rec, args);
                Ok(())
            });
        VoxelRasterOutputs
    }
}

pub struct VoxelRasterInputs<'a, 'h> {
    /// The G-buffer drawn into (loaded, depth tested and written).
    pub gbuffer: &'h mut GbufferOutputs,
    pub frame: &'a FrameBuffers,
    /// Which volume of the frame (the pass index).
    pub index: usize,
    pub volume: &'a VolumeGpu,
    pub handles: &'h VolumeHandles,
    pub push: VolumePush,
}

/// The cubes are drawn into the G-buffer handles of the inputs (nothing new).
pub struct VoxelRasterOutputs;
