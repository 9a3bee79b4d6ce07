//! Builds a volume's GPU acceleration data once, when it is uploaded (compute, one blocking
//! submit): brick occupancy (`volume_occupancy`, max per 8^3 brick), coarse occupancy
//! (`volume_occupancy.coarse`, max per 4^3 bricks) and the visible-face list with its indirect
//! draw (`voxel_faces`). A volume is immutable afterwards, so the per-frame passes bind these
//! through a pooled descriptor set and need no graph barriers.
#![deny(unsafe_code)]
use crate::gpu_types::VolumePush;
use crate::graph::{Executor, Graph, Handle, Image as GraphImage, ImportedImage};
use crate::shaders::gen::{volume_occupancy_coarse_comp as coarse_sh, volume_occupancy_comp as occ_sh, voxel_faces_comp as faces_sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, Buffer, GfxResult, Gpu, Image, PassKind, Pipeline};

pub struct VolumeBuildPass {
    occupancy: Pipeline,
    coarse: Pipeline,
    faces: Pipeline,
}

/// What one build writes (all created by the caller).
pub struct VolumeBuildTargets<'a> {
    pub volume: &'a Image,
    pub bricks: &'a Image,
    pub coarse: &'a Image,
    pub faces: &'a Buffer,
    pub indirect: &'a Buffer,
}

fn import(img: &Image, layout: vk::ImageLayout) -> ImportedImage {
    ImportedImage {
        image: img.raw,
        view: img.view,
        format: img.info.format,
        extent: img.extent2d(),
        initial_layout: layout,
        initial_stages: vk::PipelineStageFlags2::ALL_COMMANDS,
        initial_access: vk::AccessFlags2::empty(),
    }
}

fn groups(n: u32) -> u32 {
    n.div_ceil(4)
}

impl VolumeBuildPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self {
            occupancy: Pipeline::compute(gpu, "volume_occupancy", &shaders.get(occ_sh::FILE)?)?,
            coarse: Pipeline::compute(gpu, "volume_occupancy.coarse", &shaders.get(coarse_sh::FILE)?)?,
            faces: Pipeline::compute(gpu, "voxel_faces", &shaders.get(faces_sh::FILE)?)?,
        })
    }

    /// Records and runs the build; returns the GPU milliseconds per pass (timestamps) and the
    /// wall time of the blocking submit (`volume_build.wall`).
    pub fn run(&self, gpu: &Gpu, t: &VolumeBuildTargets, push: VolumePush) -> GfxResult<Vec<(String, f64)>> {
        let mut exec = Executor::new(gpu, 1)?;
        let e = t.bricks.info.extent;
        let mut g = Graph::new(vk::Extent2D { width: e.width, height: e.height });
        let volume = g.import("volume", import(t.volume, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL));
        let mut bricks = g.import("volume.bricks", import(t.bricks, vk::ImageLayout::UNDEFINED));
        let mut coarse = g.import("volume.coarse", import(t.coarse, vk::ImageLayout::UNDEFINED));
        self.add(&mut g, &volume, &mut bricks, &mut coarse, t.faces, t.indirect, push);
        g.export(&bricks, Access::Sampled);
        g.export(&coarse, Access::Sampled);
        let t0 = std::time::Instant::now();
        gpu.one_shot(|rec| {
            exec.execute(g, rec, 0)?;
            // The face list and indirect count are read by later submissions (indirect draw,
            // vertex shader), the occupancy images by fragment and compute shaders.
            let mb = vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
                .src_access_mask(vk::AccessFlags2::MEMORY_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
                .dst_access_mask(vk::AccessFlags2::MEMORY_READ | vk::AccessFlags2::INDIRECT_COMMAND_READ);
            rec.barrier(&[], &[], &[mb]);
            Ok(())
        })?;
        let wall = t0.elapsed().as_secs_f64() * 1e3;
        exec.frame_finished(0, gpu.shared.current_frame());
        let mut t = exec.timings.clone();
        t.push(("volume_build.wall".into(), wall));
        Ok(t)
    }

    /// Declares the build on `g` (also used inside a frame, after the GPU voxelizer): `volume`
    /// is read sampled, `bricks` / `coarse` are overwritten, the face list is appended to the
    /// count already in `indirect` (zero it first).
    #[allow(clippy::too_many_arguments)]
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, volume: &Handle<GraphImage>, bricks: &mut Handle<GraphImage>, coarse: &mut Handle<GraphImage>, faces: &'a Buffer, indirect: &'a Buffer, push: VolumePush) {
        let e = side3(push.dims, 8);
        let c = side3(push.dims, 32);
        let (occ, crs, fcs) = (&self.occupancy, &self.coarse, &self.faces);
        let bytes = bytemuck::bytes_of(&push).to_vec();
        let b3 = bytes.clone();
        let dims = push.dims;
        g.pass("volume_occupancy", PassKind::Compute)
            .sampled(occ_sh::SRC_VOLUME, volume)
            .storage_write(occ_sh::BRICKS_OUT, bricks)
            .record(move |ctx| {
                ctx.bind(occ)?;
                ctx.rec.push_constants(occ, &bytes)?;
                ctx.rec.dispatch(groups(e[0]), groups(e[1]), groups(e[2]));
                Ok(())
            });
        g.pass("volume_occupancy.coarse", PassKind::Compute)
            .storage_read(coarse_sh::BRICKS_IN, bricks)
            .storage_write(coarse_sh::COARSE_OUT, coarse)
            .record(move |ctx| {
                ctx.bind(crs)?;
                ctx.rec.dispatch(groups(c[0]), groups(c[1]), groups(c[2]));
                Ok(())
            });
        g.pass("voxel_faces", PassKind::Compute)
            .sampled(faces_sh::SRC_VOLUME, volume)
            .storage_buffer(faces_sh::FACES, faces)
            .storage_buffer(faces_sh::DRAW, indirect)
            .side_effect()
            .record(move |ctx| {
                ctx.bind(fcs)?;
                ctx.rec.push_constants(fcs, &b3)?;
                ctx.rec.dispatch(groups(dims[0]), groups(dims[1]), groups(dims[2]));
                Ok(())
            });
    }
}

fn side3(d: [u32; 4], s: u32) -> [u32; 3] {
    [d[0], d[1], d[2]].map(|x| x.div_ceil(s).max(1))
}
