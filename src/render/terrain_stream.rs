//! Streams a scene's `TerrainSource` to the GPU: one colour volume of fixed size (the window of
//! chunks around the camera) whose 3D image is updated chunk by chunk as the `ChunkManager`'s
//! workers finish them. Each frame with news (`update`, called by `Renderer::record` before the
//! frame is recorded): the window follows the camera (a GPU shift through a scratch image, the
//! newly exposed chunks cleared), finished chunks are uploaded nearest first up to the byte
//! budget (`vkCmdCopyBufferToImage` sub-regions, one submit), then the volume's brick / coarse
//! occupancy and face list are rebuilt for the whole volume (`VolumeBuildPass`). The update
//! waits for the device first (the frames in flight read the volume); frames without news cost
//! nothing. The volume is an ordinary `VolumeGpu` in `Renderer::volumes`, so the ray march,
//! cubes and voxel shadows draw it like any other.
#![deny(unsafe_code)]
use super::passes::volume_build::{VolumeBuildPass, VolumeBuildTargets};
use super::volume_gpu::{VolumeGpu, VolumeLayouts, COLOR_VOLUME_FORMAT, OCCUPANCY_FORMAT};
use crate::gpu_types::VolumePush;
use crate::scene::TerrainSource;
use crate::settings::VoxelRenderSettings;
use crate::voxel::chunks::ChunkManager;
use crate::voxel::terrain::TerrainGenerator;
use crate::vk::{raw as vk, Buffer, DescriptorPool, GfxError, GfxResult, Gpu, Image, ImageInfo, MemoryLocation, Recorder, Region3, Sampler, SamplerInfo};
use glam::DVec3;
use std::collections::HashSet;

/// Counters of the stream (cumulative unless named `last_`).
#[derive(Clone, Debug, Default)]
pub struct StreamStats {
    pub updates: u64,
    pub chunks_uploaded: u64,
    /// Chunks that arrived all air (nothing to copy: their region is already clear).
    pub chunks_empty: u64,
    pub bytes_uploaded: u64,
    pub chunks_cleared: u64,
    pub shifts: u64,
    /// Wall milliseconds of the copy submits (record + submit + wait).
    pub copy_ms: f64,
    /// GPU milliseconds of the rebuild passes (timestamps) and wall milliseconds of their submits.
    pub build_gpu_ms: f64,
    pub build_wall_ms: f64,
    pub last_chunks: usize,
}

pub struct TerrainStream {
    pub source: TerrainSource,
    manager: ChunkManager,
    /// Lowest terrain chunk of the window the GPU volume holds.
    window: [i32; 3],
    /// Chunks whose voxels are in the GPU volume.
    resident: HashSet<[i32; 3]>,
    /// Finished chunks waiting for upload.
    queue: Vec<[i32; 3]>,
    staging: Buffer,
    zeros: Buffer,
    scratch: Image,
    pub stats: StreamStats,
    /// Index of the terrain volume in `Renderer::volumes`.
    pub volume_index: usize,
    /// When the oldest part-full batch started waiting (see `COALESCE`).
    waiting_since: Option<std::time::Instant>,
    _pool: DescriptorPool,
    _samplers: [Sampler; 2],
}

/// Longest a part-full batch waits for more chunks while the workers are busy.
pub const COALESCE: std::time::Duration = std::time::Duration::from_millis(100);

/// Barrier of the volume's single mip.
fn barrier(img: vk::Image, from: (S, A, L), to: (S, A, L)) -> vk::ImageMemoryBarrier2<'static> {
    crate::vk::mip_barrier(img, 0, 1, from, to)
}

use vk::AccessFlags2 as A;
use vk::ImageLayout as L;
use vk::PipelineStageFlags2 as S;
const READ: (S, A, L) = (S::ALL_COMMANDS, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL);
const READERS: (S, A, L) = (
    S::from_raw(S::COMPUTE_SHADER.as_raw() | S::FRAGMENT_SHADER.as_raw() | S::VERTEX_SHADER.as_raw() | S::GEOMETRY_SHADER.as_raw()),
    A::SHADER_SAMPLED_READ,
    L::SHADER_READ_ONLY_OPTIMAL,
);
const DST: (S, A, L) = (S::COPY, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL);
const SRC: (S, A, L) = (S::COPY, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL);

impl TerrainStream {
    /// Creates the window volume (cleared) around `eye` and starts generating its chunks.
    pub fn new(gpu: &Gpu, source: &TerrainSource, eye: DVec3, build: &VolumeBuildPass, layouts: VolumeLayouts, s: &VoxelRenderSettings) -> GfxResult<(Self, VolumeGpu)> {
        source.validate(gpu.limits().max_image_dimension3_d).map_err(GfxError::Invalid)?;
        let dims = source.dims();
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC;
        let image = Image::new(gpu, "volume.terrain", ImageInfo::d3(COLOR_VOLUME_FORMAT, dims, usage))?;
        let scratch = Image::new(gpu, "volume.terrain.scratch", ImageInfo::d3(COLOR_VOLUME_FORMAT, dims, vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC | vk::ImageUsageFlags::SAMPLED))?;
        let occ = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED;
        let bricks = Image::new(gpu, "volume.terrain.bricks", ImageInfo::d3(OCCUPANCY_FORMAT, dims.map(|d| d / 8), occ))?;
        let coarse = Image::new(gpu, "volume.terrain.coarse", ImageInfo::d3(OCCUPANCY_FORMAT, dims.map(|d| d.div_ceil(32)), occ))?;
        // Every voxel can have a visible face: the list never overflows.
        let capacity = dims.iter().map(|&d| d as u64).product::<u64>().min(u32::MAX as u64 / 8) as u32;
        let faces = Buffer::new(gpu, "volume.terrain.faces", capacity as u64 * 8, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuOnly)?;
        let indirect = Buffer::with_data(
            gpu,
            "volume.terrain.indirect",
            bytemuck::cast_slice(&[0u32, 1, 0, 0]),
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::INDIRECT_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
        )?;
        gpu.one_shot(|rec| {
            rec.barrier(&[barrier(image.raw, (S::NONE, A::NONE, L::UNDEFINED), (S::CLEAR, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL))], &[], &[]);
            rec.clear_color_image_u32(image.raw, L::TRANSFER_DST_OPTIMAL, 0);
            rec.barrier(&[barrier(image.raw, (S::CLEAR, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL), READERS)], &[], &[]);
            Ok(())
        })?;
        let chunk_bytes = source.chunk_bytes();
        let per_frame = (source.budget_bytes / chunk_bytes).max(1);
        let staging = Buffer::new(gpu, "volume.terrain.staging", per_frame * chunk_bytes, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu)?;
        let zeros = Buffer::with_data(gpu, "volume.terrain.zeros", &vec![0u8; chunk_bytes as usize], vk::BufferUsageFlags::TRANSFER_SRC)?;
        let push = build_push(dims, capacity, s);
        let build_ms = build.run(gpu, &VolumeBuildTargets { volume: &image, bricks: &bricks, coarse: &coarse, faces: &faces, indirect: &indirect }, push)?;
        let lin = Sampler::new(gpu, "volume.terrain.sampler", SamplerInfo::LINEAR_CLAMP)?;
        let near = Sampler::new(gpu, "volume.terrain.occupancy.sampler", SamplerInfo::NEAREST_CLAMP)?;
        let pool = DescriptorPool::new(gpu, "volume.terrain.pool", 3, 3)?;
        let [march_set, accum_set, raster_set] = layouts.allocate(&pool, &image, &bricks, &coarse, &lin, &near)?;
        let window = source.window_min(eye);
        let volume = VolumeGpu {
            name: "terrain".into(),
            dims,
            origin: source.volume_origin(window),
            voxel_size: DVec3::splat(source.voxel_size),
            scalar: false,
            march_set,
            accum_set,
            raster_set,
            image,
            bricks,
            coarse,
            faces,
            indirect,
            face_capacity: capacity,
            faces_iso: s.iso,
            build_ms,
        };
        let manager = ChunkManager::new(TerrainGenerator::new(source.params.clone()), source.threads.max(1), None)
            .map_err(|e| GfxError::Invalid(format!("terrain: cannot start the chunk workers: {e}")))?;
        let mut me = Self {
            source: source.clone(),
            manager,
            window,
            resident: HashSet::new(),
            queue: Vec::new(),
            staging,
            zeros,
            scratch,
            stats: StreamStats::default(),
            volume_index: 0,
            waiting_since: None,
            _pool: pool,
            _samplers: [lin, near],
        };
        me.request(eye);
        Ok((me, volume))
    }

    /// Queues the window's missing chunks, nearest to the eye first.
    fn request(&mut self, eye: DVec3) {
        let t = self.source.terrain_point(eye) / self.source.chunk_size() as f64;
        let mut want = self.source.window_chunks(self.window);
        want.sort_by(|a, b| dist2(t, *a).total_cmp(&dist2(t, *b)));
        self.manager.request_list(&want);
    }

    /// Whether every chunk of the current window is in the GPU volume.
    pub fn complete(&self) -> bool {
        self.queue.is_empty() && self.resident.len() == self.source.window_chunks(self.window).len()
    }
    pub fn is_resident(&self, k: [i32; 3]) -> bool {
        self.resident.contains(&k)
    }
    pub fn resident_count(&self) -> usize {
        self.resident.len()
    }
    /// Lowest terrain chunk of the window on the GPU.
    pub fn window(&self) -> [i32; 3] {
        self.window
    }

    /// Follows the camera at `eye` and uploads what finished (see the module comment). Returns
    /// whether the volume changed.
    pub fn update(&mut self, gpu: &Gpu, eye: DVec3, volume: &mut VolumeGpu, build: &VolumeBuildPass, s: &VoxelRenderSettings) -> GfxResult<bool> {
        let want = self.source.window_min(eye);
        let slack = self.source.hysteresis as i32;
        let moved = want[2] != self.window[2] || (0..2).any(|i| (want[i] - self.window[i]).abs() > slack);
        let old = moved.then_some(self.window);
        if old.is_some() {
            self.window = want;
            let src = self.source.clone();
            self.manager.evict_unless(|k| src.in_window(want, *k));
            self.queue.retain(|k| src.in_window(want, *k));
            self.request(eye);
        }
        for k in self.manager.poll() {
            if self.source.in_window(self.window, k) && !self.resident.contains(&k) {
                self.queue.push(k);
            }
        }
        // Nearest first, up to the budget; all-air chunks cost nothing (their region is clear).
        let t = self.source.terrain_point(eye) / self.source.chunk_size() as f64;
        self.queue.sort_by(|a, b| dist2(t, *a).total_cmp(&dist2(t, *b)));
        let max = (self.staging.size / self.source.chunk_bytes()) as usize;
        let mut batch = Vec::new();
        let mut rest = Vec::new();
        // All-air chunks that arrived during a window move become resident only after the move
        // has decided what to keep: they were never in the old window, so they must not be
        // "moved" from it (that copied another chunk's voxels into their empty region).
        let mut air = Vec::new();
        for k in std::mem::take(&mut self.queue) {
            match self.manager.get(k) {
                Some(c) if c.solid_voxels == 0 => {
                    if old.is_some() {
                        air.push(k);
                    } else {
                        self.resident.insert(k);
                    }
                    self.stats.chunks_empty += 1;
                }
                Some(_) if batch.len() < max => batch.push(k),
                Some(_) => rest.push(k),
                None => {}
            }
        }
        self.queue = rest;
        if old.is_none() && batch.is_empty() {
            return Ok(false);
        }
        // Each update rebuilds the whole volume's occupancy: while workers are still busy, let a
        // part-full batch wait (at most COALESCE) so that one rebuild covers more chunks.
        if old.is_none() && batch.len() < max && self.manager.pending_count() > 0 {
            let since = *self.waiting_since.get_or_insert_with(std::time::Instant::now);
            if since.elapsed() < COALESCE {
                self.queue.extend(batch);
                return Ok(false);
            }
        }
        self.waiting_since = None;
        gpu.wait_idle()?;
        let t0 = std::time::Instant::now();
        let cs = self.source.chunk_size();
        let cb = self.source.chunk_bytes();
        let mut packed = Vec::new();
        let mut regions = Vec::new();
        for (i, k) in batch.iter().enumerate() {
            let Some(c) = self.manager.get(*k) else { continue };
            self.source.pack_chunk(&c.voxels, &mut packed);
            self.staging.write(i as u64 * cb, bytemuck::cast_slice(&packed))?;
            regions.push(Region3 { buffer_offset: i as u64 * cb, offset: self.source.chunk_offset(self.window, *k), extent: [cs; 3] });
        }
        // The window moved: keep the chunks still inside (shifted through the scratch image),
        // clear the rest.
        let mut moves = Vec::new();
        let mut clears = Vec::new();
        if let Some(old) = old {
            let kept: HashSet<[i32; 3]> = self.resident.iter().copied().filter(|k| self.source.in_window(self.window, *k)).collect();
            for k in &kept {
                moves.push((self.source.chunk_offset(old, *k), self.source.chunk_offset(self.window, *k), [cs; 3]));
            }
            for k in self.source.window_chunks(self.window) {
                if !kept.contains(&k) {
                    clears.push(Region3 { buffer_offset: 0, offset: self.source.chunk_offset(self.window, k), extent: [cs; 3] });
                }
            }
            self.resident = kept;
            // Their regions were just cleared with every other region the move did not keep.
            self.resident.extend(air.iter().copied());
            self.stats.shifts += 1;
            self.stats.chunks_cleared += clears.len() as u64;
        }
        let (img, scratch, dims) = (volume.image.raw, self.scratch.raw, volume.dims);
        let (staging, zeros, indirect) = (&self.staging, &self.zeros, &volume.indirect);
        gpu.one_shot(|rec: &mut Recorder| {
            if old.is_some() {
                rec.barrier(&[barrier(img, READ, SRC), barrier(scratch, (S::NONE, A::NONE, L::UNDEFINED), DST)], &[], &[]);
                rec.copy_image_regions(img, L::TRANSFER_SRC_OPTIMAL, scratch, L::TRANSFER_DST_OPTIMAL, &[([0; 3], [0; 3], dims)]);
                rec.barrier(&[barrier(img, SRC, DST), barrier(scratch, DST, SRC)], &[], &[]);
                rec.copy_image_regions(scratch, L::TRANSFER_SRC_OPTIMAL, img, L::TRANSFER_DST_OPTIMAL, &moves);
                rec.copy_buffer_to_image_regions(zeros, img, L::TRANSFER_DST_OPTIMAL, &clears);
                // The uploads below land in cleared regions.
                rec.barrier(&[barrier(img, DST, DST)], &[], &[]);
            } else {
                rec.barrier(&[barrier(img, READ, DST)], &[], &[]);
            }
            rec.copy_buffer_to_image_regions(staging, img, L::TRANSFER_DST_OPTIMAL, &regions);
            // The face pass counts into the indirect draw's vertex count from zero.
            rec.fill_buffer(indirect, 0, 4, 0);
            rec.barrier(&[barrier(img, DST, READERS)], &[], &[]);
            let mb = vk::MemoryBarrier2::default()
                .src_stage_mask(S::CLEAR | S::COPY)
                .src_access_mask(A::TRANSFER_WRITE)
                .dst_stage_mask(S::COMPUTE_SHADER)
                .dst_access_mask(A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE);
            rec.barrier(&[], &[], &[mb]);
            Ok(())
        })?;
        self.stats.copy_ms += t0.elapsed().as_secs_f64() * 1e3;
        let push = build_push(volume.dims, volume.face_capacity, s);
        let t = VolumeBuildTargets { volume: &volume.image, bricks: &volume.bricks, coarse: &volume.coarse, faces: &volume.faces, indirect: &volume.indirect };
        volume.build_ms = build.run(gpu, &t, push)?;
        for (name, ms) in &volume.build_ms {
            if name == "volume_build.wall" {
                self.stats.build_wall_ms += ms;
            } else {
                self.stats.build_gpu_ms += ms;
            }
        }
        volume.origin = self.source.volume_origin(self.window);
        self.resident.extend(batch.iter().copied());
        self.stats.updates += 1;
        self.stats.chunks_uploaded += batch.len() as u64;
        self.stats.bytes_uploaded += batch.len() as u64 * cb;
        self.stats.last_chunks = batch.len();
        Ok(true)
    }

    /// Reads the GPU volume back (RGBA8, volume layout) after waiting for the device (tests).
    pub fn read_back(&self, gpu: &Gpu, volume: &VolumeGpu) -> GfxResult<Vec<[u8; 4]>> {
        gpu.wait_idle()?;
        let n = volume.dims.iter().map(|&d| d as u64).product::<u64>();
        let buf = Buffer::new(gpu, "volume.terrain.readback", n * 4, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        let e = vk::Extent3D { width: volume.dims[0], height: volume.dims[1], depth: volume.dims[2] };
        gpu.one_shot(|rec| {
            rec.barrier(&[barrier(volume.image.raw, READ, SRC)], &[], &[]);
            rec.copy_image3d_to_buffer(volume.image.raw, L::TRANSFER_SRC_OPTIMAL, e, &buf);
            rec.barrier(&[barrier(volume.image.raw, SRC, READERS)], &[], &[]);
            rec.host_read_barrier();
            Ok(())
        })?;
        Ok(bytemuck::cast_slice(buf.read()?).to_vec())
    }
}

fn dist2(t: DVec3, k: [i32; 3]) -> f64 {
    let c = DVec3::new(k[0] as f64 + 0.5, k[1] as f64 + 0.5, k[2] as f64 + 0.5);
    (c - t).length_squared()
}

fn build_push(dims: [u32; 3], capacity: u32, s: &VoxelRenderSettings) -> VolumePush {
    let mut push = VolumePush { dims: [dims[0], dims[1], dims[2], 0], ..Default::default() };
    push.params = [s.iso, 0.0, capacity as f32, 0.0];
    push
}
