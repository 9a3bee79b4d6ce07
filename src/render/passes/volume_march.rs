//! First-hit ray march of voxel volumes (full screen, after the mesh G-buffer pass): per volume,
//! intersect its box, walk it voxel by voxel (Amanatides-Woo) skipping empty 32^3 cells and 8^3
//! bricks, and write depth (`gl_FragDepth`, reverse-Z), normal (entry face, or the gradient of a
//! scalar volume) and albedo into the SAME G-buffer attachments (loaded). The depth test
//! (GREATER) keeps whichever of mesh and voxel is nearer.
#![deny(unsafe_code)]
use super::gbuffer::{GbufferOutputs, ALBEDO_FORMAT, DEPTH_FORMAT, EMISSIVE_FORMAT, MATERIAL_FORMAT, NORMAL_FORMAT};
use crate::gpu_types::VolumePush;
use crate::graph::Graph;
use crate::render::frame_buffers::FrameBuffers;
use crate::render::volume_gpu::VolumeGpu;
use crate::shaders::gen::{fullscreen_vert, volume_march_frag as sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct VolumeMarchPass {
    pipeline: Pipeline,
}

impl VolumeMarchPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let pipeline = Pipeline::graphics(
            gpu,
            &GraphicsDesc {
                fragment: Some(shaders.get(sh::FILE)?),
                color_formats: vec![NORMAL_FORMAT, ALBEDO_FORMAT, MATERIAL_FORMAT, EMISSIVE_FORMAT],
                depth_format: Some(DEPTH_FORMAT),
                depth_test: true,
                depth_write: true,
                // Reverse-Z: nearer is greater (as the mesh pass).
                depth_compare: vk::CompareOp::GREATER,
                ..GraphicsDesc::new("volume_march", shaders.get(fullscreen_vert::FILE)?)
            },
        )?;
        Ok(Self { pipeline })
    }

    /// Layout of set 1 (the volume and its occupancy).
    pub fn volume_layout(&self) -> vk::DescriptorSetLayout {
        self.pipeline.set_layout(sh::VOLUME_TEX.set).unwrap_or_default()
    }

    /// One pass drawing every volume of `volumes` (with this frame's push constants).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, gbuffer: &mut GbufferOutputs, frame: &'a FrameBuffers, volumes: Vec<(&'a VolumeGpu, VolumePush)>) {
        let p = &self.pipeline;
        g.pass("volume_march", PassKind::Graphics)
            .depth(&mut gbuffer.depth, None)
            .color(&mut gbuffer.normal, None)
            .color(&mut gbuffer.albedo, None)
            .color(&mut gbuffer.material, None)
            .color(&mut gbuffer.emissive, None)
            .uniform(sh::FRAME, &frame.constants)
            .record(move |ctx| {
                ctx.bind(p)?;
                for (v, push) in &volumes {
                    ctx.rec.bind_set(p, sh::VOLUME_TEX.set, v.march_set);
                    ctx.rec.push_constants(p, bytemuck::bytes_of(push))?;
                    ctx.rec.draw(3, 1);
                }
                Ok(())
            });
    }
}
