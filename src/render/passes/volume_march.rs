//! First-hit ray march of voxel volumes (full screen, after the mesh G-buffer pass): per volume,
//! intersect its box, walk it voxel by voxel (Amanatides-Woo) skipping empty 32^3 cells and 8^3
//! bricks, and write depth (`gl_FragDepth`, reverse-Z), normal (entry face, or the gradient of a
//! scalar volume) and albedo into the SAME G-buffer attachments (loaded). The depth test
//! (GREATER) keeps whichever of mesh and voxel is nearer.
#![deny(unsafe_code)]
use super::gbuffer::{GbufferOutputs, COLOR_FORMATS, DEPTH_FORMAT};
use crate::gpu_types::VolumePush;
use crate::graph::{Graph, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::volume_gpu::{VolumeGpu, VolumeHandles};
use crate::shaders::gen::{fullscreen_vert, volume_march_frag as sh, volume_march_vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub struct VolumeMarchPass {
    /// Full-screen triangle (camera inside or near the box).
    pipeline: Pipeline,
    /// Back faces of the box (camera outside): only covered pixels run the march.
    boxed: Pipeline,
}

/// Whether the camera (at the origin of camera-relative space) is outside `v`'s box by more
/// than `margin`: then the box's back faces cannot be clipped by the near plane. Decided in
/// the volume's own (turned) axes.
pub fn camera_outside(push: &VolumePush, margin: f32) -> bool {
    let axes = push.axes();
    // The eye relative to the corner, along the volume's axes.
    let eye = axes.transpose() * -glam::Vec3::from_slice(&push.origin[..3]);
    (0..3).any(|k| {
        let size = push.dims[k] as f32 * push.voxel_size[k];
        eye[k] < -margin || eye[k] > size + margin
    })
}

impl VolumeMarchPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        // Same G-buffer targets and reverse-Z depth test as the mesh pass (nearer is greater);
        // drawn full screen, or over the volume box's back faces (front faces culled).
        let desc = |name: &str, vertex, cull_mode| -> GfxResult<Pipeline> {
            Pipeline::graphics(
                gpu,
                &GraphicsDesc {
                    fragment: Some(shaders.get(sh::FILE)?),
                    color_formats: COLOR_FORMATS.to_vec(),
                    depth_format: Some(DEPTH_FORMAT),
                    depth_test: true,
                    depth_write: true,
                    depth_compare: vk::CompareOp::GREATER,
                    cull_mode,
                    ..GraphicsDesc::new(name, vertex)
                },
            )
        };
        let pipeline = desc("volume_march", shaders.get(fullscreen_vert::FILE)?, vk::CullModeFlags::NONE)?;
        let boxed = desc("volume_march.box", shaders.get(volume_march_vert::FILE)?, vk::CullModeFlags::FRONT)?;
        Ok(Self { pipeline, boxed })
    }

    /// Layout of set 1 (the volume and its occupancy).
    pub fn volume_layout(&self) -> vk::DescriptorSetLayout {
        self.pipeline.set_layout(sh::VOLUME_TEX.set).unwrap_or_default()
    }

    /// One pass drawing every volume of the inputs (with this frame's push constants).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: VolumeMarchInputs<'a, '_>) -> VolumeMarchOutputs {
        let (full, boxed) = (&self.pipeline, &self.boxed);
        let gbuffer = i.gbuffer;
        let near = i.near;
        let mut b = g
            .pass(PassId::VolumeMarch, PassKind::Graphics)
            .depth(&mut gbuffer.depth, None)
            .color(&mut gbuffer.normal, None)
            .color(&mut gbuffer.albedo, None)
            .color(&mut gbuffer.material, None)
            .color(&mut gbuffer.emissive, None)
            .color(&mut gbuffer.motion, None)
            .uniform(sh::FRAME, &i.frame.constants);
        // Set 1 (pooled) of each volume: the volume and its occupancy.
        for (_, h, _) in &i.volumes {
            b = b.reads(&h.image, Access::Sampled).reads(&h.bricks, Access::Sampled).reads(&h.coarse, Access::Sampled);
            if let Some(pages) = &h.pages {
                b = b.reads(pages, Access::Sampled);
            }
        }
        let volumes: Vec<(&'a VolumeGpu, VolumePush)> = i.volumes.iter().map(|(v, _, p)| (*v, *p)).collect();
        b.record(move |ctx| {
                for (v, push) in &volumes {
                    // The near plane's corners are within 2 * near of the eye for fov < 120 deg.
                    let outside = camera_outside(push, near * 4.0);
                    let (p, vertices) = if outside { (boxed, 36) } else { (full, 3) };
                    ctx.bind(p)?;
                    ctx.rec.bind_set(p, sh::VOLUME_TEX.set, v.march_set);
                    ctx.rec.push_constants(p, bytemuck::bytes_of(push))?;
                    ctx.rec.draw(vertices, 1);
                }
                Ok(())
            });
        VolumeMarchOutputs
    }
}

pub struct VolumeMarchInputs<'a, 'h> {
    /// The G-buffer drawn into (loaded, depth tested and written).
    pub gbuffer: &'h mut GbufferOutputs,
    pub frame: &'a FrameBuffers,
    /// The volumes, their graph handles and this frame's push constants.
    pub volumes: Vec<(&'a VolumeGpu, &'h VolumeHandles, VolumePush)>,
    /// The camera's near distance (a box closer than a few times it is drawn full screen).
    pub near: f32,
}

/// The volumes are drawn into the G-buffer handles of the inputs (nothing new).
pub struct VolumeMarchOutputs;
