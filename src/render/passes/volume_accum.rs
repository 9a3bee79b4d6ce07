//! Projections of scalar volumes (compute, between lighting and tone mapping) onto the lit HDR
//! image (read-modify-write): composite (front-to-back through the transfer function, ending at
//! opacity 0.99; optionally gradient-shaded and pre-integrated), MIP, MinIP or the mean value,
//! each ending at the G-buffer depth and inside the clip box / plane. The transfer function is
//! a 1D table (`volume_tf`); the pre-integrated variant also reads the 2D segment table.
#![deny(unsafe_code)]
use crate::gpu_types::VolumePush;
use crate::graph::{Graph, Handle, Image, PassId};
use crate::render::frame_buffers::FrameBuffers;
use crate::render::pipeline_cache::ComputeVariants;
use crate::render::volume_gpu::{VolumeGpu, VolumeHandles};
use crate::shaders::gen::volume_accum_comp as sh;
use crate::shaders::variants::VOLUME_ACCUM;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, GfxResult, Gpu, PassKind, SamplerInfo};

/// Variant key bit of the pre-integrated shader (`shaders::variants::VOLUME_ACCUM`).
const PREINTEGRATED: u32 = 1;

/// The light that shades accumulated volumes: the main (shadow-casting) light `main` when it
/// is directional, else the first directional light.
pub fn shading_light(lights: &[crate::gpu_types::GpuLight], main: Option<usize>) -> Option<usize> {
    let is_dir = |l: &crate::gpu_types::GpuLight| l.position[3] as u32 == crate::gpu_types::LIGHT_DIRECTIONAL;
    main.filter(|&k| lights.get(k).is_some_and(is_dir)).or_else(|| lights.iter().position(is_dir))
}

pub struct VolumeAccumPass {
    pipelines: ComputeVariants,
}

impl VolumeAccumPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let pipelines = ComputeVariants::new(gpu, shaders, &VOLUME_ACCUM, "volume_accum")?;
        // The plain variant always exists: it gives the volumes' set-1 layout.
        pipelines.get(0)?;
        Ok(Self { pipelines })
    }

    /// Layout of set 1 (the volume and its occupancy; the same in both variants).
    pub fn volume_layout(&self) -> vk::DescriptorSetLayout {
        self.pipelines.get(0).ok().and_then(|p| p.set_layout(sh::VOLUME_TEX.set)).unwrap_or_default()
    }

    /// Projects every volume of the inputs over `hdr` (read and written), behind `depth`.
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: VolumeAccumInputs<'a, '_>) -> VolumeAccumOutputs {
        let extent = g.output;
        let linear = SamplerInfo::LINEAR_CLAMP;
        let mut b = g
            .pass(PassId::VolumeAccum, PassKind::Compute)
            .uniform(sh::FRAME, &i.frame.constants)
            .storage_buffer(sh::LIGHTS, &i.frame.lights)
            .sampled_with(sh::DEPTH_TEX, i.depth, SamplerInfo::NEAREST_CLAMP)
            .sampled_with(sh::TF_TEX, i.table, linear)
            .storage_rw(sh::HDR, i.hdr);
        let mut key = 0;
        if let Some(p) = i.preintegrated {
            b = b.sampled_with(sh::PREINT_TEX, p, linear);
            key |= PREINTEGRATED;
        }
        for (_, h, _) in &i.volumes {
            b = b.reads(&h.image, Access::Sampled).reads(&h.bricks, Access::Sampled).reads(&h.coarse, Access::Sampled);
            if let Some(pages) = &h.pages {
                b = b.reads(pages, Access::Sampled);
            }
        }
        let volumes: Vec<(&'a VolumeGpu, VolumePush)> = i.volumes.iter().map(|(v, _, p)| (*v, *p)).collect();
        let pipelines = &self.pipelines;
        b.record(move |ctx| {
            let p = pipelines.get(key)?;
            ctx.bind(p)?;
            for (v, push) in &volumes {
                ctx.rec.bind_set(p, sh::VOLUME_TEX.set, v.accum_set);
                ctx.rec.push_constants(p, bytemuck::bytes_of(push))?;
                ctx.rec.dispatch(extent.width.div_ceil(8), extent.height.div_ceil(8), 1);
            }
            Ok(())
        });
        VolumeAccumOutputs
    }
}

pub struct VolumeAccumInputs<'a, 'h> {
    /// The lit image (read and written).
    pub hdr: &'h mut Handle<Image>,
    pub depth: &'h Handle<Image>,
    pub frame: &'a FrameBuffers,
    pub volumes: Vec<(&'a VolumeGpu, &'h VolumeHandles, VolumePush)>,
    /// The transfer function's 1D table.
    pub table: &'h Handle<Image>,
    /// The pre-integrated 2D table (composite mode with `preintegrated`), else None.
    pub preintegrated: Option<&'h Handle<Image>>,
}

/// The volumes are projected into the `hdr` handle of the inputs (nothing new).
pub struct VolumeAccumOutputs;
