//! Streams a scene's `TerrainSource` to the GPU without stalling it: one colour volume of fixed
//! size (the window of chunks around the camera) whose 3D image is updated chunk by chunk as the
//! `ChunkManager`'s workers finish them, entirely as passes of the frame's render graph.
//!
//! Per frame (`update` on the CPU before the frame is recorded, `add_passes` into its graph):
//! 1. The window follows the camera: when it moves, the new volume is made in the spare set of
//!    images (cleared, then `terrain.shift`: kept solid chunks copied at their new offsets,
//!    bricks copied for chunks in both windows) and the two sets are swapped. Face lists stay where
//!    they are: each chunk's lists live in a slot given by its key modulo the window (stable
//!    while the chunk stays) and hold chunk-relative positions; the draw's firstInstance adds
//!    the chunk's current offset.
//! 2. Finished chunks are packed, nearest first, into this frame slot's staging buffer (one per
//!    frame in flight: slot i is written only after its fence signalled) up to the per-frame
//!    budget, and copied into their regions (`terrain.upload`).
//! 3. Only what changed is rebuilt (`terrain_plan`): the bricks within one brick of an uploaded
//!    chunk (adding only its voxels) or of a shift's changed content, the coarse image, the
//!    uploaded chunks' face lists (core and shell), and the shell lists of solid neighbours
//!    whose border faces the change affects.
//! 4. The volume's graph handles at their new versions replace its import in `build_frame`, so
//!    the voxel passes that read them are ordered after the updates by the graph; the frame
//!    ends with them published (`AnyRead`), as `VolumeGpu::import` expects next frame.
//!
//! Frames without news add nothing (the volume is imported like any other). The volume is an
//! ordinary `VolumeGpu` in `Renderer::volumes` (its `FaceDraws` say where its per-chunk draws
//! lie), so the ray march, cubes and voxel shadows draw it like any other. `update` also says
//! whether the frame only added voxels (`Change::Added`: the static shadow map draws just those
//! chunks) or replaced some (`Change::Replaced`: re-render).
#![deny(unsafe_code)]
use super::passes::volume_build::{BuildRegions, FaceRegion, RegionTargets, VolumeBuildPass};
use super::terrain_plan::{neighbours6, pack10, plan_shift, Box3, BrickMask, DrawCmd, Key, Layout, ShiftPlan, DRAW_STRIDE};
use super::volume_gpu::{FaceDraws, VolumeGpu, VolumeHandles, VolumeLayouts, COLOR_VOLUME_FORMAT, OCCUPANCY_FORMAT};
use crate::gpu_types::{VolumeBuildPush, FACES_CORE, FACES_SHELL, FACES_SHELL_ONLY, OCCUPANCY_ADD};
use crate::graph::{Graph, ImportedBuffer, ImportedImage, PassId};
use crate::scene::TerrainSource;
use crate::voxel::chunks::ChunkManager;
use crate::voxel::terrain::TerrainGenerator;
use crate::vk::{raw as vk, Access, Buffer, DescriptorPool, GfxError, GfxResult, Gpu, Image, ImageInfo, MemoryLocation, PassKind, Region3, Sampler, SamplerInfo, FRAMES_IN_FLIGHT};
use glam::DVec3;
use std::collections::{BTreeMap, HashSet};

/// Counters of the stream (cumulative unless named `last_`).
#[derive(Clone, Debug, Default)]
pub struct StreamStats {
    /// Frames that changed the volume, and those of them that uploaded chunks.
    pub updates: u64,
    pub upload_frames: u64,
    pub chunks_uploaded: u64,
    /// Chunks that arrived all air (nothing to copy: their region is already clear).
    pub chunks_empty: u64,
    pub bytes_uploaded: u64,
    pub chunks_cleared: u64,
    pub shifts: u64,
    /// Bricks, face lists (core + shell of uploaded chunks) and neighbour shell lists rebuilt.
    pub bricks_rebuilt: u64,
    pub face_lists_rebuilt: u64,
    pub shells_rebuilt: u64,
    /// CPU milliseconds of `update` (planning and packing chunks into the staging buffer).
    pub cpu_ms: f64,
    pub last_chunks: usize,
}

/// One set of window images and the descriptor sets that bind them.
struct WindowImages {
    image: Image,
    bricks: Image,
    coarse: Image,
    sets: [vk::DescriptorSet; 3],
}

/// How a frame changed the volume (what the static shadow map must do about it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Change {
    None,
    /// Only voxels were added (chunks uploaded into empty regions): these face-list blocks
    /// (chunk slots) hold them. Hidden faces that shell rebuilds removed never were the
    /// nearest surface, so drawing the new lists into a depth map equals redrawing everything.
    Added(Vec<u32>),
    /// Voxels moved or were removed (a window shift, the first frame): re-render.
    Replaced,
}

/// What the next frame's terrain passes do (made by `update`, consumed by `add_passes`).
#[derive(Default)]
pub struct FramePlan {
    slot: usize,
    /// First frame: the images are cleared.
    init: bool,
    shift: Option<ShiftPlan>,
    uploads: Vec<Region3>,
    /// Draw-command writes per slot (at most one per command: they are one transfer pass).
    draws: BTreeMap<u32, SlotDraws>,
    /// Brick rebuilds: a box (in bricks) and, for bricks around an uploaded chunk, the chunk's
    /// voxel offset (only its voxels are added to the bricks' values).
    bricks: Vec<(Box3, Option<[i32; 3]>)>,
    /// Whether the coarse occupancy is rebuilt (all of it: 4^3 bricks per cell, cheap).
    coarse: bool,
    faces: Vec<FaceRegion>,
}

/// What `terrain.draws` writes into one slot's two draw commands (core, shell).
#[derive(Clone, Copy, Debug, Default)]
struct SlotDraws {
    /// Whole commands (a list about to be rebuilt, or emptied).
    cmds: [Option<DrawCmd>; 2],
    /// Only firstInstance (a kept chunk's lists after a shift: their counts stay).
    first_instance: Option<u32>,
}

impl FramePlan {
    fn set_cmd(&mut self, slot: u32, list: usize, c: DrawCmd) {
        self.draws.entry(slot).or_default().cmds[list] = Some(c);
    }
}

pub struct TerrainStream {
    pub source: TerrainSource,
    layout: Layout,
    manager: ChunkManager,
    /// Lowest terrain chunk of the window the GPU volume holds.
    window: Key,
    /// Chunks whose voxels are in the GPU volume, and those of them with solid voxels.
    resident: HashSet<Key>,
    solid: HashSet<Key>,
    /// Finished chunks waiting for upload.
    queue: Vec<Key>,
    /// Resident solid chunks whose shell faces are out of date (a neighbour changed).
    shell_dirty: HashSet<Key>,
    /// One staging buffer per frame in flight.
    staging: Vec<Buffer>,
    zeros: Buffer,
    /// The set not in use (the window's previous images after a shift).
    spare: WindowImages,
    /// This frame's plan, from `update` until `take_plan`.
    plan: Option<FramePlan>,
    /// Build push constants of the whole volume (dims, flags).
    base_push: VolumeBuildPush,
    pub stats: StreamStats,
    /// Index of the terrain volume in `Renderer::volumes`.
    pub volume_index: usize,
    _pool: DescriptorPool,
    _samplers: [Sampler; 2],
}

/// Most chunks per frame whose bricks are updated by adding their voxels, one pass each.
const ADD_PASSES: usize = 8;

/// Stages that read the volume's images in earlier frames (a write waits for all of them).
const READERS: vk::PipelineStageFlags2 = vk::PipelineStageFlags2::ALL_COMMANDS;

fn window_images(gpu: &Gpu, name: &str, dims: [u32; 3], layouts: VolumeLayouts, pool: &DescriptorPool, samplers: &[Sampler; 2]) -> GfxResult<WindowImages> {
    use vk::ImageUsageFlags as U;
    let image = Image::new(gpu, name, ImageInfo::d3(COLOR_VOLUME_FORMAT, dims, U::SAMPLED | U::TRANSFER_DST | U::TRANSFER_SRC))?;
    let occ = U::STORAGE | U::SAMPLED | U::TRANSFER_DST | U::TRANSFER_SRC;
    let bricks = Image::new(gpu, &format!("{name}.bricks"), ImageInfo::d3(OCCUPANCY_FORMAT, dims.map(|d| d / 8), occ))?;
    let coarse = Image::new(gpu, &format!("{name}.coarse"), ImageInfo::d3(OCCUPANCY_FORMAT, dims.map(|d| d.div_ceil(32)), occ))?;
    let sets = layouts.allocate(pool, &image, &bricks, &coarse, None, &samplers[0], &samplers[1])?;
    Ok(WindowImages { image, bricks, coarse, sets })
}

fn dist2(t: DVec3, k: Key) -> f64 {
    let c = DVec3::new(k[0] as f64 + 0.5, k[1] as f64 + 0.5, k[2] as f64 + 0.5);
    (c - t).length_squared()
}

impl TerrainStream {
    /// Creates the window volume around `eye` (cleared by the first frame) and starts
    /// generating its chunks. Nothing is submitted here.
    pub fn new(gpu: &Gpu, source: &TerrainSource, eye: DVec3, layouts: VolumeLayouts) -> GfxResult<(Self, VolumeGpu)> {
        source.validate(gpu.limits().max_image_dimension3_d).map_err(GfxError::Invalid)?;
        let layout = Layout::new(source);
        let dims = source.dims();
        let lin = Sampler::new(gpu, "volume.terrain.sampler", SamplerInfo::LINEAR_CLAMP)?;
        let near = Sampler::new(gpu, "volume.terrain.occupancy.sampler", SamplerInfo::NEAREST_CLAMP)?;
        let samplers = [lin, near];
        let pool = DescriptorPool::new(gpu, "volume.terrain.pool", 6, 6)?;
        let current = window_images(gpu, "volume.terrain", dims, layouts, &pool, &samplers)?;
        let spare = window_images(gpu, "volume.terrain.spare", dims, layouts, &pool, &samplers)?;
        let window = source.window_min(eye);
        let capacity = layout.face_capacity();
        let faces = Buffer::new(gpu, "volume.terrain.faces", capacity as u64 * 8, vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::GpuOnly)?;
        // Two (empty) draws per chunk slot, each at its chunk's offset in the initial window.
        let words = (DRAW_STRIDE / 4) as usize;
        let mut cmds = vec![0u32; layout.slots() as usize * words];
        for k in source.window_chunks(window) {
            let (slot, c) = layout.empty_cmds(k, layout.offset(window, k));
            let at = slot as usize * words;
            cmds[at..at + 8].copy_from_slice(bytemuck::cast_slice(&c));
        }
        let indirect = Buffer::with_data(
            gpu,
            "volume.terrain.indirect",
            bytemuck::cast_slice(&cmds),
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::INDIRECT_BUFFER | vk::BufferUsageFlags::TRANSFER_DST | vk::BufferUsageFlags::TRANSFER_SRC,
        )?;
        let chunk_bytes = source.chunk_bytes();
        let per_frame = (source.budget_bytes / chunk_bytes).max(1);
        let staging = (0..FRAMES_IN_FLIGHT)
            .map(|i| Buffer::new(gpu, &format!("volume.terrain.staging{i}"), per_frame * chunk_bytes, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu))
            .collect::<GfxResult<Vec<_>>>()?;
        // Zeros for a cleared region: one chunk's bricks.
        let brick_bytes = (source.chunk_size() as u64 / 8).pow(3) * 4;
        let zeros = Buffer::with_data(gpu, "volume.terrain.zeros", &vec![0u8; brick_bytes as usize], vk::BufferUsageFlags::TRANSFER_SRC)?;
        let WindowImages { image, bricks, coarse, sets: [march_set, accum_set, raster_set] } = current;
        let volume = VolumeGpu {
            name: "terrain".into(),
            dims,
            origin: source.volume_origin(window),
            voxel_size: DVec3::splat(source.voxel_size),
            rotation: glam::DMat3::IDENTITY,
            stream: None,
            scalar: false,
            march_set,
            accum_set,
            raster_set,
            image,
            bricks,
            coarse,
            faces,
            indirect,
            draws: FaceDraws { blocks: layout.slots(), lists: 2, stride: DRAW_STRIDE as u32 },
            face_capacity: capacity,
            faces_iso: 0.0,
            build_ms: Vec::new(),
        };
        let manager = ChunkManager::new(TerrainGenerator::new(source.params.clone()), source.threads.max(1), None)
            .map_err(|e| GfxError::Invalid(format!("terrain: cannot start the chunk workers: {e}")))?;
        let base_push = VolumeBuildPush { dims: [dims[0], dims[1], dims[2], 0], ..Default::default() };
        let mut me = Self {
            source: source.clone(),
            layout,
            manager,
            window,
            resident: HashSet::new(),
            solid: HashSet::new(),
            queue: Vec::new(),
            shell_dirty: HashSet::new(),
            staging,
            zeros,
            spare,
            plan: Some(FramePlan { init: true, ..Default::default() }),
            base_push,
            stats: StreamStats::default(),
            volume_index: 0,
            _pool: pool,
            _samplers: samplers,
        };
        me.request(eye);
        Ok((me, volume))
    }

    /// Queues the window's missing chunks, nearest to the eye first.
    fn request(&mut self, eye: DVec3) {
        let t = self.source.terrain_point(eye) / self.source.chunk_size() as f64;
        let mut want = self.source.window_chunks(self.window);
        want.retain(|k| !self.resident.contains(k));
        want.sort_by(|a, b| dist2(t, *a).total_cmp(&dist2(t, *b)));
        self.manager.request_list(&want);
    }

    /// Whether every chunk of the current window is in the GPU volume and every face list and
    /// brick is up to date (after the next frame's passes, when one is planned).
    pub fn complete(&self) -> bool {
        self.queue.is_empty() && self.shell_dirty.is_empty() && self.plan.is_none() && self.resident.len() == self.source.window_chunks(self.window).len()
    }
    pub fn is_resident(&self, k: Key) -> bool {
        self.resident.contains(&k)
    }
    pub fn resident_count(&self) -> usize {
        self.resident.len()
    }
    /// Lowest terrain chunk of the window on the GPU.
    pub fn window(&self) -> Key {
        self.window
    }
    /// Chunks uploaded per frame at most (the byte budget, at least one).
    pub fn chunks_per_frame(&self) -> usize {
        (self.staging[0].size / self.source.chunk_bytes()) as usize
    }

    /// Before recording frame slot `slot` (whose previous use has completed: its staging
    /// buffer is free): follows the camera at `eye`, takes finished chunks and plans this
    /// frame's passes (see the module comment). Returns how the volume changes this frame.
    pub fn update(&mut self, eye: DVec3, volume: &mut VolumeGpu, slot: usize) -> GfxResult<Change> {
        let t0 = std::time::Instant::now();
        let l = self.layout.clone();
        let mut plan = self.plan.take().unwrap_or_default();
        plan.slot = slot;
        let mut bricks = BrickMask::new(l.brick_dims());
        // 1. The window follows the camera.
        let want = self.source.window_min(eye);
        let slack = self.source.hysteresis as i32;
        let moved = want[2] != self.window[2] || (0..2).any(|i| (want[i] - self.window[i]).abs() > slack);
        if moved {
            let old = self.window;
            self.window = want;
            let src = self.source.clone();
            self.manager.evict_unless(|k| src.in_window(want, *k));
            self.queue.retain(|k| src.in_window(want, *k));
            let sp = plan_shift(&l, old, want, &self.resident, &self.solid);
            for k in self.source.window_chunks(want) {
                let off = l.offset(want, k);
                if sp.kept.contains(&k) {
                    plan.draws.entry(l.slot(k)).or_default().first_instance = Some(pack10(off));
                } else {
                    let (slot, c) = l.empty_cmds(k, off);
                    plan.set_cmd(slot, 0, c[0]);
                    plan.set_cmd(slot, 1, c[1]);
                }
            }
            self.resident = sp.kept.clone();
            self.solid.retain(|k| sp.kept.contains(k));
            self.shell_dirty.retain(|k| sp.kept.contains(k));
            self.shell_dirty.extend(sp.shell_dirty.iter().copied());
            bricks.or(&sp.rebuild);
            self.stats.shifts += 1;
            self.stats.chunks_cleared += sp.cleared as u64;
            plan.shift = Some(sp);
            // The new volume is made in the spare images, which become the volume's.
            std::mem::swap(&mut volume.image, &mut self.spare.image);
            std::mem::swap(&mut volume.bricks, &mut self.spare.bricks);
            std::mem::swap(&mut volume.coarse, &mut self.spare.coarse);
            let sets = [volume.march_set, volume.accum_set, volume.raster_set];
            [volume.march_set, volume.accum_set, volume.raster_set] = self.spare.sets;
            self.spare.sets = sets;
            volume.origin = self.source.volume_origin(want);
            self.request(eye);
        }
        // 2. Finished chunks, nearest first, up to the budget; all-air ones cost nothing.
        for k in self.manager.poll() {
            if self.source.in_window(self.window, k) && !self.resident.contains(&k) && !self.queue.contains(&k) {
                self.queue.push(k);
            }
        }
        let t = self.source.terrain_point(eye) / self.source.chunk_size() as f64;
        self.queue.sort_by(|a, b| dist2(t, *a).total_cmp(&dist2(t, *b)));
        let max = self.chunks_per_frame();
        let cb = self.source.chunk_bytes();
        let mut batch = Vec::new();
        let mut rest = Vec::new();
        let mut packed = Vec::new();
        for k in std::mem::take(&mut self.queue) {
            match self.manager.get(k) {
                Some(c) if c.solid_voxels == 0 => {
                    self.resident.insert(k);
                    self.stats.chunks_empty += 1;
                }
                Some(c) if batch.len() < max => {
                    self.source.pack_chunk(&c.voxels, &mut packed);
                    let at = batch.len() as u64 * cb;
                    self.staging[slot].write(at, bytemuck::cast_slice(&packed))?;
                    plan.uploads.push(l.chunk_region(self.window, k, at));
                    batch.push(k);
                }
                Some(_) => rest.push(k),
                None => {}
            }
        }
        self.queue = rest;
        // 3. What the uploads change: their bricks (and one brick around), their face lists,
        // and the shell lists of solid neighbours.
        let in_batch: HashSet<Key> = batch.iter().copied().collect();
        // Each added chunk's bricks are a pass of their own (their writes to the brick image are
        // ordered by the graph); beyond ADD_PASSES chunks the bricks around them are merged into
        // boxes and recomputed in full instead (fewer passes).
        let add = batch.len() <= ADD_PASSES;
        for &k in &batch {
            let off = l.offset(self.window, k);
            let b = l.chunk_bricks(self.window, k);
            let around = (b.0.map(|v| v - 1), b.1.map(|v| v + 1));
            if add {
                plan.bricks.push((around, Some(off)));
                self.stats.bricks_rebuilt += ((b.1[0] - b.0[0] + 2) as u64).pow(3);
            } else {
                bricks.mark(around, |_| true);
            }
            let (slot, c) = l.empty_cmds(k, off);
            plan.set_cmd(slot, 0, c[0]);
            plan.set_cmd(slot, 1, c[1]);
            plan.faces.push(self.face_region(slot, off, FACES_CORE | FACES_SHELL));
            self.shell_dirty.remove(&k);
            self.resident.insert(k);
            self.solid.insert(k);
            for n in neighbours6(k) {
                if self.solid.contains(&n) && !in_batch.contains(&n) {
                    self.shell_dirty.insert(n);
                }
            }
        }
        for k in std::mem::take(&mut self.shell_dirty) {
            let off = l.offset(self.window, k);
            let (slot, c) = l.empty_cmds(k, off);
            plan.set_cmd(slot, 1, c[1]);
            plan.faces.push(self.face_region(slot, off, FACES_SHELL_ONLY));
            self.stats.shells_rebuilt += 1;
        }
        plan.bricks.extend(bricks.boxes().into_iter().map(|b| (b, None)));
        plan.coarse = plan.init || !plan.bricks.is_empty();
        self.stats.bricks_rebuilt += bricks.count() as u64;
        self.stats.face_lists_rebuilt += 2 * batch.len() as u64;
        self.stats.cpu_ms += t0.elapsed().as_secs_f64() * 1e3;
        let replaced = plan.init || plan.shift.is_some();
        let change = if replaced {
            Change::Replaced
        } else if !batch.is_empty() {
            Change::Added(batch.iter().map(|k| l.slot(*k)).collect())
        } else {
            Change::None
        };
        if replaced || !plan.uploads.is_empty() || !plan.faces.is_empty() {
            self.stats.updates += 1;
            self.stats.chunks_uploaded += batch.len() as u64;
            self.stats.upload_frames += !batch.is_empty() as u64;
            self.stats.bytes_uploaded += batch.len() as u64 * cb;
            self.stats.last_chunks = batch.len();
            self.plan = Some(plan);
        }
        Ok(change)
    }

    /// The face-list rebuild of the chunk in `slot` at volume offset `off`: its voxels, the
    /// lists `mode` names (FACES_CORE / FACES_SHELL), positions stored relative to `off`; the
    /// dispatch binds only the slot's face segment and draw commands (core list at face 0 and
    /// command 0 of them, shell list after the padded core).
    fn face_region(&self, slot: u32, off: [i32; 3], mode: i32) -> FaceRegion {
        let l = &self.layout;
        let [core, shell] = l.lists(slot);
        let mut p = self.base_push;
        p.params[3] = l.cs as f32;
        if mode == FACES_SHELL_ONLY {
            p.lo = [0, 0, 0, l.shell_capacity() as i32];
            p.hi = [16, 16, l.shell_capacity().div_ceil(256) as i32, mode];
        } else {
            p.lo = [off[0], off[1], off[2], l.shell_capacity() as i32];
            p.hi = [off[0] + l.cs, off[1] + l.cs, off[2] + l.cs, mode];
        }
        p.lists = [0, 1, 0, shell - core];
        p.local = [off[0] as u32, off[1] as u32, off[2] as u32, l.core_capacity()];
        FaceRegion { push: p, faces: l.face_bytes(slot), draws: l.draw_bytes(slot) }
    }

    /// The plan `update` made for this frame, if the volume changes.
    pub fn take_plan(&mut self) -> Option<FramePlan> {
        self.plan.take()
    }

    /// Declares this frame's terrain passes on `g` (before every pass that draws volumes) and
    /// returns the volume's graph handles at their new versions (the voxel passes read those,
    /// so the graph orders them after the updates); they end the frame published (`AnyRead`).
    pub fn add_passes<'a>(&'a self, g: &mut Graph<'a>, plan: FramePlan, build: &'a VolumeBuildPass, v: &'a VolumeGpu) -> VolumeHandles {
        let shader_read = |img: &Image| ImportedImage::owned(img, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, READERS, vk::AccessFlags2::empty());
        let discard = |img: &Image| ImportedImage::owned(img, vk::ImageLayout::UNDEFINED, READERS, vk::AccessFlags2::empty());
        let fresh = plan.init || plan.shift.is_some();
        let state = |img: &Image| if fresh { discard(img) } else { shader_read(img) };
        let mut image = g.import("volume.terrain", state(&v.image));
        let mut bricks = g.import("volume.terrain.bricks", state(&v.bricks));
        let mut coarse = g.import("volume.terrain.coarse", state(&v.coarse));
        let mut faces = g.import_buffer("volume.terrain.faces", ImportedBuffer::owned(&v.faces));
        let mut indirect = g.import_buffer("volume.terrain.indirect", ImportedBuffer::owned(&v.indirect));
        if plan.init {
            let (img, b, c) = (&v.image, &v.bricks, &v.coarse);
            g.pass(PassId::Other("terrain.clear"), PassKind::Transfer).transfer_dst(&mut image).transfer_dst(&mut bricks).transfer_dst(&mut coarse).record(move |ctx| {
                for i in [img, b, c] {
                    ctx.rec.clear_image_zero(i.raw, i.info.format, 1, 1);
                }
                Ok(())
            });
        }
        let zeros = g.import_buffer("terrain.zeros", ImportedBuffer::with_state(&self.zeros, vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE));
        // A shift in the first frame (the camera moved between `new` and the first update)
        // keeps nothing: the init clear makes the new volume, and the old images were never
        // written (importing them as shader-read would be a lie about their layout).
        if let Some(sp) = plan.shift.filter(|_| !plan.init) {
            // The previous images (now the spare set) were last read by earlier frames. The
            // new volume starts cleared; kept solid chunks are copied to their new offsets, the
            // bricks of every chunk in both windows likewise, the others' bricks cleared.
            let old = g.import("terrain.volume.old", shader_read(&self.spare.image));
            let old_bricks = g.import("terrain.bricks.old", shader_read(&self.spare.bricks));
            let dst = v.image.raw;
            let format = v.image.info.format;
            g.pass(PassId::Other("terrain.shift.clear"), PassKind::Transfer).transfer_dst(&mut image).record(move |ctx| {
                ctx.rec.clear_image_zero(dst, format, 1, 1);
                Ok(())
            });
            let (src, bsrc, bdst) = (self.spare.image.raw, self.spare.bricks.raw, v.bricks.raw);
            g.pass(PassId::TerrainShift, PassKind::Transfer)
                .transfer_src(&old)
                .transfer_src(&old_bricks)
                .transfer_src(&zeros)
                .transfer_dst_keep(&mut image)
                .transfer_dst(&mut bricks)
                .record(move |ctx| {
                    let z = ctx.buffer(&zeros)?;
                    let (s, d) = (vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::ImageLayout::TRANSFER_DST_OPTIMAL);
                    ctx.rec.copy_image_regions(src, s, dst, d, &sp.copies);
                    ctx.rec.copy_image_regions(bsrc, s, bdst, d, &sp.brick_copies);
                    ctx.rec.copy_buffer_to_image_regions(z, bdst, d, &sp.brick_clears);
                    Ok(())
                });
        }
        if !plan.uploads.is_empty() {
            let staging = g.import_buffer("terrain.staging", ImportedBuffer::with_state(&self.staging[plan.slot], vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_WRITE));
            let (dst, regions) = (v.image.raw, plan.uploads);
            g.pass(PassId::TerrainUpload, PassKind::Transfer).transfer_src(&staging).transfer_dst_keep(&mut image).record(move |ctx| {
                let s = ctx.buffer(&staging)?;
                ctx.rec.copy_buffer_to_image_regions(s, dst, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &regions);
                Ok(())
            });
        }
        if !plan.draws.is_empty() {
            let draws = plan.draws;
            let h = indirect.clone();
            g.pass(PassId::Other("terrain.draws"), PassKind::Transfer).transfer_dst_keep(&mut indirect).record(move |ctx| {
                let b = ctx.buffer(&h)?;
                for (&slot, w) in &draws {
                    let at = slot as u64 * DRAW_STRIDE;
                    match w.cmds {
                        [Some(c), Some(s)] => ctx.rec.update_buffer(b, at, bytemuck::cast_slice(&[c, s])),
                        cmds => {
                            for (i, c) in cmds.iter().enumerate() {
                                match (c, w.first_instance) {
                                    (Some(c), _) => ctx.rec.update_buffer(b, at + 16 * i as u64, bytemuck::cast_slice(c)),
                                    (None, Some(f)) => ctx.rec.update_buffer(b, at + 16 * i as u64 + 12, bytemuck::bytes_of(&f)),
                                    (None, None) => {}
                                }
                            }
                        }
                    }
                }
                Ok(())
            });
        }
        let regions = BuildRegions {
            bricks: plan
                .bricks
                .iter()
                .map(|&((lo, hi), add)| {
                    let bd = self.layout.brick_dims();
                    let mut p = self.base_push.region(lo.map(|v| v.max(0)), [0, 1, 2].map(|i| hi[i].min(bd[i])));
                    if let Some(o) = add {
                        p.hi[3] = OCCUPANCY_ADD;
                        p.local = [o[0] as u32, o[1] as u32, o[2] as u32, 0];
                        p.params[3] = self.layout.cs as f32;
                    }
                    p
                })
                .collect(),
            coarse: if plan.coarse { vec![self.base_push.region([0; 3], self.layout.coarse_dims())] } else { Vec::new() },
            faces: plan.faces,
        };
        build.add_regions(g, RegionTargets { volume: &image, bricks: &mut bricks, coarse: &mut coarse, faces: &mut faces, indirect: &mut indirect }, regions, 1);
        // Later frames import the volume as `VolumeGpu::import` does: images SHADER_READ_ONLY.
        for h in [&image, &bricks, &coarse] {
            g.export(h, Access::AnyRead);
        }
        g.export(&faces, Access::AnyRead);
        g.export(&indirect, Access::AnyRead);
        VolumeHandles { image, bricks, coarse, faces, indirect, pages: None }
    }

    /// Reads the GPU volume back (RGBA8, volume layout) after waiting for the device (tests).
    pub fn read_back(&self, gpu: &Gpu, volume: &VolumeGpu) -> GfxResult<Vec<[u8; 4]>> {
        Ok(bytemuck::cast_slice(&gpu.read_back_image(&volume.image, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)?).to_vec())
    }

    /// The face lists read back (tests): (volume position, face flags) of every listed face,
    /// all slots together.
    pub fn read_back_faces(&self, gpu: &Gpu, v: &VolumeGpu) -> GfxResult<Vec<([u32; 3], u32)>> {
        let cmds: Vec<u32> = bytemuck::cast_slice(&gpu.read_back_buffer(&v.indirect)?).to_vec();
        let faces: Vec<[u32; 2]> = bytemuck::cast_slice(&gpu.read_back_buffer(&v.faces)?).to_vec();
        let unpack = |p: u32| [p & 1023, (p >> 10) & 1023, (p >> 20) & 1023];
        let words = (DRAW_STRIDE / 4) as usize;
        let mut out = Vec::new();
        for s in 0..self.layout.slots() as usize {
            for l in 0..2 {
                let c = &cmds[s * words + 4 * l..s * words + 4 * l + 4];
                let o = unpack(c[3]);
                for f in &faces[c[2] as usize..(c[2] + c[0]) as usize] {
                    let p = unpack(f[0]);
                    out.push(([p[0] + o[0], p[1] + o[1], p[2] + o[2]], f[1]));
                }
            }
        }
        Ok(out)
    }

    /// The brick occupancy (R32F per brick) read back (tests).
    pub fn read_back_bricks(&self, gpu: &Gpu, volume: &VolumeGpu) -> GfxResult<Vec<f32>> {
        Ok(bytemuck::cast_slice(&gpu.read_back_image(&volume.bricks, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)?).to_vec())
    }
}
