//! Builds a volume's GPU acceleration data as graph passes: brick occupancy
//! (`volume_occupancy`, max per 8^3 brick), coarse occupancy (`volume_occupancy.coarse`, max per
//! 4^3 bricks) and the visible-face list with its indirect draw (`voxel_faces`, after an
//! optional `voxel_faces.reset` of the count). Every image and buffer is a graph resource, so
//! the barriers between the passes and to their readers (ray march, cubes, voxel shadows) are
//! derived by the graph. Builds run inside the frame that needs them (a volume's first frame,
//! an iso-value change, a GPU voxelization).
//! `add_regions` rebuilds parts of a volume (a streamed terrain: the bricks, coarse cells and
//! per-chunk face lists that changed).
#![deny(unsafe_code)]
use crate::gpu_types::{VolumeBuildPush, VolumePush};
use crate::graph::{Buffer as GraphBuffer, Graph, Handle, Image as GraphImage, PassContext, PassId};
use crate::shaders::gen::{volume_occupancy_coarse_comp as coarse_sh, volume_occupancy_comp as occ_sh, voxel_faces_comp as faces_sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, Descriptor, GfxResult, Gpu, PassKind, Pipeline, Sampler, SamplerInfo};

pub struct VolumeBuildPass {
    occupancy: Pipeline,
    coarse: Pipeline,
    faces: Pipeline,
    /// For the face pass's per-dispatch descriptors (`add_regions`).
    nearest: Sampler,
}

/// A volume's build targets in a graph (also the build's outputs, at their new versions).
#[derive(Clone)]
pub struct VolumeBuildOutputs {
    pub bricks: Handle<GraphImage>,
    pub coarse: Handle<GraphImage>,
    /// (position 10:10:10, face flags) per voxel with a visible face.
    pub faces: Handle<GraphBuffer>,
    /// `VkDrawIndirectCommand` whose vertex count `voxel_faces` appends to.
    pub indirect: Handle<GraphBuffer>,
}

pub struct VolumeBuildInputs<'h> {
    /// The voxel data (sampled).
    pub volume: &'h Handle<GraphImage>,
    /// The targets to overwrite.
    pub targets: VolumeBuildOutputs,
    /// The `PassId` index of this build (the volume's index in the frame).
    pub index: u16,
    pub push: VolumePush,
    /// Reset the indirect command (vertex count 0) first; false when an earlier pass of the
    /// graph reset it (`voxel_convert`).
    pub reset_count: bool,
}

fn groups(n: u32) -> u32 {
    n.div_ceil(4)
}

/// The indirect command `voxel_faces` starts from: no vertices, one instance.
pub const EMPTY_DRAW: [u32; 4] = [0, 1, 0, 0];

impl VolumeBuildPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self {
            occupancy: Pipeline::compute(gpu, "volume_occupancy", &shaders.get(occ_sh::FILE)?)?,
            coarse: Pipeline::compute(gpu, "volume_occupancy.coarse", &shaders.get(coarse_sh::FILE)?)?,
            faces: Pipeline::compute(gpu, "voxel_faces", &shaders.get(faces_sh::FILE)?)?,
            nearest: Sampler::new(gpu, "volume_build.sampler", SamplerInfo::NEAREST_CLAMP)?,
        })
    }

    /// Declares the build on `g`: the volume is sampled, the occupancy images and the face list
    /// are overwritten, the indirect count is reset (or was) and appended to.
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: VolumeBuildInputs<'_>) -> VolumeBuildOutputs {
        let VolumeBuildOutputs { mut bricks, mut coarse, mut faces, mut indirect } = i.targets;
        let whole = VolumeBuildPush::whole(&i.push);
        let all = |s: u32| whole.region([0; 3], side3(i.push.dims, s).map(|x| x as i32));
        let (b, c) = (all(8), all(32));
        let (occ, crs, fcs) = (&self.occupancy, &self.coarse, &self.faces);
        g.pass(PassId::VolumeOccupancy(i.index), PassKind::Compute)
            .sampled(occ_sh::SRC_VOLUME, i.volume)
            .storage_write(occ_sh::BRICKS_OUT, &mut bricks)
            .record(move |ctx| dispatch_region(ctx, occ, &b, true));
        g.pass(PassId::VolumeOccupancyCoarse(i.index), PassKind::Compute)
            .storage_read(coarse_sh::BRICKS_IN, &bricks)
            .storage_write(coarse_sh::COARSE_OUT, &mut coarse)
            .record(move |ctx| dispatch_region(ctx, crs, &c, true));
        if i.reset_count {
            let h = indirect.clone();
            g.pass(PassId::VoxelFacesReset(i.index), PassKind::Transfer).transfer_dst(&mut indirect).record(move |ctx| {
                ctx.rec.update_buffer(ctx.buffer(&h)?, 0, bytemuck::cast_slice(&EMPTY_DRAW));
                Ok(())
            });
        }
        g.pass(PassId::VoxelFaces(i.index), PassKind::Compute)
            .sampled(faces_sh::SRC_VOLUME, i.volume)
            .storage_write(faces_sh::FACES, &mut faces)
            .storage_rw(faces_sh::DRAW, &mut indirect)
            .record(move |ctx| dispatch_region(ctx, fcs, &whole, true));
        VolumeBuildOutputs { bricks, coarse, faces, indirect }
    }

    /// Rebuilds parts of a volume: each brick box and each coarse box (after the bricks) is a
    /// pass of its own, so the graph orders their writes to the same image; the face lists are
    /// one pass whose dispatches each bind only their own ranges of the face and indirect
    /// buffers (disjoint memory). Whatever lies outside the boxes keeps its contents. Pass ids:
    /// `VolumeOccupancy(first + i)`, `VolumeOccupancyCoarse(first + i)`, `VoxelFaces(first)`.
    pub fn add_regions<'a>(&'a self, g: &mut Graph<'a>, t: RegionTargets, r: BuildRegions, first: u16) {
        let (occ, crs, fcs) = (&self.occupancy, &self.coarse, &self.faces);
        for (i, push) in r.bricks.into_iter().enumerate() {
            g.pass(PassId::VolumeOccupancy(first + i as u16), PassKind::Compute)
                .sampled(occ_sh::SRC_VOLUME, t.volume)
                .storage_rw(occ_sh::BRICKS_OUT, t.bricks)
                .record(move |ctx| dispatch_region(ctx, occ, &push, true));
        }
        for (i, push) in r.coarse.into_iter().enumerate() {
            g.pass(PassId::VolumeOccupancyCoarse(first + i as u16), PassKind::Compute)
                .storage_read(coarse_sh::BRICKS_IN, t.bricks)
                .storage_rw(coarse_sh::COARSE_OUT, t.coarse)
                .record(move |ctx| dispatch_region(ctx, crs, &push, true));
        }
        if r.faces.is_empty() {
            return;
        }
        let (vol, fh, dh) = (t.volume.clone(), t.faces.clone(), t.indirect.clone());
        let sampler = self.nearest.raw;
        let faces = r.faces;
        g.pass(PassId::VoxelFaces(first), PassKind::Compute)
            .sampled(faces_sh::SRC_VOLUME, t.volume)
            .storage_rw(faces_sh::FACES, t.faces)
            .storage_rw(faces_sh::DRAW, t.indirect)
            .record(move |ctx| {
                ctx.bind(fcs)?;
                let (img, f, d) = (ctx.image(&vol)?, ctx.buffer(&fh)?, ctx.buffer(&dh)?);
                for fr in &faces {
                    let writes = [
                        (faces_sh::SRC_VOLUME.binding, Descriptor::SampledImage { view: img.view, sampler, layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL }),
                        (faces_sh::FACES.binding, Descriptor::StorageBuffer { buffer: f.raw(), offset: f.offset + fr.faces.0, range: fr.faces.1 }),
                        (faces_sh::DRAW.binding, Descriptor::StorageBuffer { buffer: d.raw(), offset: d.offset + fr.draws.0, range: fr.draws.1 }),
                    ];
                    ctx.rec.push_descriptors(fcs, 0, &writes)?;
                    dispatch_region(ctx, fcs, &fr.push, false)?;
                }
                Ok(())
            });
    }
}


impl VolumeBuildOutputs {
    /// Keeps the build (its results are read by later frames too) and publishes it to every
    /// later reader: images in SHADER_READ_ONLY_OPTIMAL, buffers readable by any stage.
    pub fn export(&self, g: &mut Graph<'_>) {
        g.export(&self.bricks, Access::AnyRead);
        g.export(&self.coarse, Access::AnyRead);
        g.export(&self.faces, Access::AnyRead);
        g.export(&self.indirect, Access::AnyRead);
    }
}

/// The graph resources a region rebuild updates (imported by the caller).
pub struct RegionTargets<'h> {
    pub volume: &'h Handle<GraphImage>,
    pub bricks: &'h mut Handle<GraphImage>,
    pub coarse: &'h mut Handle<GraphImage>,
    pub faces: &'h mut Handle<GraphBuffer>,
    pub indirect: &'h mut Handle<GraphBuffer>,
}

/// One face-list rebuild: its push constants (region, emit mode, list indices and bases
/// relative to the bound ranges) and the byte ranges of the face and indirect buffers it
/// writes. Each dispatch binds only its own ranges, so the dispatches of one pass touch
/// disjoint memory.
#[derive(Clone, Copy, Debug)]
pub struct FaceRegion {
    pub push: VolumeBuildPush,
    pub faces: (u64, u64),
    pub draws: (u64, u64),
}

/// What a region rebuild recomputes: brick boxes (one pass each), coarse boxes (one pass
/// each; after the bricks) and face lists (one pass).
#[derive(Clone, Debug, Default)]
pub struct BuildRegions {
    pub bricks: Vec<VolumeBuildPush>,
    pub coarse: Vec<VolumeBuildPush>,
    pub faces: Vec<FaceRegion>,
}

/// Dispatches `p` over `r.lo .. r.hi` (4^3 invocations per group), binding it first if asked.
fn dispatch_region(ctx: &mut PassContext, p: &Pipeline, r: &VolumeBuildPush, bind: bool) -> GfxResult<()> {
    if bind {
        ctx.bind(p)?;
    }
    let e = [0, 1, 2].map(|i| (r.hi[i] - r.lo[i]).max(0) as u32);
    if e.contains(&0) {
        return Ok(());
    }
    ctx.rec.push_constants(p, bytemuck::bytes_of(r))?;
    ctx.rec.dispatch(groups(e[0]), groups(e[1]), groups(e[2]));
    Ok(())
}

fn side3(d: [u32; 4], s: u32) -> [u32; 3] {
    [d[0], d[1], d[2]].map(|x| x.div_ceil(s).max(1))
}
