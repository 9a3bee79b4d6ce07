//! The streamed terrain drawn as meshes (`TerrainSource::meshed`): chunks are generated and
//! meshed on worker threads (binary greedy quads of `MaskedChunk`s, kept in a `ChunkStore` for
//! edits), packed at 8 bytes per quad (`voxel::mesh::packed`) and uploaded, nearest first and
//! within the per-frame budget, into ONE quad buffer (first-fit allocations per chunk). A chunk
//! table (one 48-byte entry per window slot, toroidal like the volume stream's face lists)
//! says where each chunk's quads lie; `terrain_cull` (compute) turns it into the indirect
//! arguments (6 per slot) and `terrain_draw` draws them all with one multi-draw-indirect into
//! the G-buffer. The quad buffer, the table, the palette and the indirect arguments are graph
//! resources (imported, tracked): the graph orders the uploads, the cull and the draw, and this
//! frame's uploads after the previous frames' draws. Nothing here waits for the device or
//! submits (`read_back_*` for tests do, outside the frame).
//!
//! With chunk LOD (`TerrainSource::lod`), coarser rings of chunks (`terrain_lod`) stream the
//! same way beside the window, in the same buffers and table; the table entry of each chunk
//! says its level, and only the chunks of the LOD cut are marked drawn.
#![deny(unsafe_code)]
use super::terrain_lod::{LodKey, LodRings};
use super::terrain_plan::Key;
use crate::gpu_types::TerrainChunkGpu;
use crate::graph::{Graph, Handle, ImportedBuffer, PassId};
use crate::scene::TerrainSource;
use crate::voxel::chunk_store::{generate_masked, generate_masked_level, ChunkStore};
use crate::voxel::edit::History;
use crate::voxel::mesh::binary::{binary_quads, MaskedChunk, QuadOptions};
use crate::voxel::mesh::greedy::Quad;
use crate::voxel::mesh::packed::{pack_chunk, Palette};
use crate::voxel::terrain::TerrainGenerator;
use crate::vk::{raw as vk, Access, Buffer, GfxError, GfxResult, Gpu, MemoryLocation, PassKind, FRAMES_IN_FLIGHT};
use crossbeam_channel::{unbounded, Receiver, Sender};
use glam::DVec3;
use std::collections::HashMap;

mod edit;
mod shadow_slices;

/// Quads the buffer holds per window slot on average (8 MiB for the default 8x2x8 window).
pub const QUADS_PER_SLOT: u64 = 8192;
/// Quads per slot of the coarser LOD rings (a coarse chunk is mostly air: its cells are 2^L
/// voxels tall over a terrain 64 voxels tall).
pub const LOD_QUADS_PER_SLOT: u64 = 2048;
const ENTRY: u64 = std::mem::size_of::<TerrainChunkGpu>() as u64;

/// Counters of the meshed stream (cumulative).
#[derive(Clone, Debug, Default)]
pub struct MeshStats {
    pub chunks_meshed: u64,
    pub chunks_uploaded: u64,
    pub quads_uploaded: u64,
    pub bytes_uploaded: u64,
    pub shifts: u64,
    /// Chunks that did not fit the quad buffer (not drawn) and colours beyond the palette.
    pub chunks_dropped: u64,
    pub colours_dropped: u64,
    /// Chunks sent back to the workers by edits (undo and redo included).
    pub remesh_requests: u64,
    /// Coarse LOD chunks above them sent to be generated again with the edits.
    pub coarse_remesh_requests: u64,
    /// Of `chunks_meshed`, the coarse LOD chunks.
    pub coarse_meshed: u64,
}

/// A chunk meshed on a worker.
struct Meshed {
    key: LodKey,
    /// The job's number: only the latest job of a chunk is kept (an older one is stale).
    seq: u64,
    /// The chunk meshed (level 0 only: it joins the store).
    chunk: Option<MaskedChunk>,
    quads: Vec<Quad>,
}

/// One resident chunk: its slot's quad range (`len` 0: all air / no visible face) and its
/// table entry when drawn.
#[derive(Clone, Copy, Debug)]
struct Resident {
    first: u64,
    len: u64,
    entry: TerrainChunkGpu,
}

/// A worker's job: the chunk, the masked chunk to mesh (else generated), the job's number and,
/// for a coarse chunk, the cells edits changed (`terrain_lod::edit_overrides`).
type Job = (LodKey, Option<MaskedChunk>, u64, Vec<([u32; 3], u32)>);

/// What `terrain_mesh.upload` copies this frame (from the frame slot's staging buffer).
#[derive(Default)]
pub struct MeshPlan {
    slot: usize,
    /// (staging offset, target 0 = quads / 1 = table / 2 = palette, target offset, bytes).
    copies: Vec<(u64, u8, u64, u64)>,
}

/// The meshed terrain's buffers in this frame's graph.
pub struct TerrainMeshHandles {
    pub quads: Handle<crate::graph::Buffer>,
    pub table: Handle<crate::graph::Buffer>,
    pub palette: Handle<crate::graph::Buffer>,
    pub indirect: Handle<crate::graph::Buffer>,
    /// Every chunk and face, for the shadow map.
    pub indirect_all: Handle<crate::graph::Buffer>,
}

pub struct TerrainMesh {
    pub source: TerrainSource,
    rings: LodRings,
    /// The generator the workers use (coarse chunks over edits compare with it).
    gen: std::sync::Arc<TerrainGenerator>,
    pub ao: bool,
    jobs: Option<Sender<Job>>,
    next_seq: u64,
    results: Receiver<Meshed>,
    workers: Vec<std::thread::JoinHandle<()>>,
    /// Chunks asked of the workers (with their latest job), meshed ones waiting for upload,
    /// uploaded ones.
    pending: HashMap<LodKey, u64>,
    ready: HashMap<LodKey, Meshed>,
    resident: HashMap<LodKey, Resident>,
    /// The chunks marked drawn in the table (the LOD cut of the resident chunks).
    drawn: std::collections::HashSet<LodKey>,
    pub store: ChunkStore,
    palette: Palette,
    palette_uploaded: usize,
    /// Free ranges of the quad buffer (first, len), sorted by first.
    free: Vec<(u64, u64)>,
    pub quads: Buffer,
    pub table: Buffer,
    pub palette_buffer: Buffer,
    pub indirect: Buffer,
    pub indirect_all: Buffer,
    staging: Vec<Buffer>,
    staging_bytes: u64,
    plan: Option<MeshPlan>,
    pub stats: MeshStats,
    history: History,
    /// The chunks the last edit, undo, redo or load sent to re-mesh.
    last_touched: Vec<Key>,
    /// Chunks an edit, undo, redo or `.vox` load touched: they stay in `store` when the window
    /// leaves them (the generator would give back the unedited voxels) and are meshed from there
    /// when it returns, so edits, undo and saving see them wherever the camera went.
    edited: std::collections::HashSet<Key>,
}

impl TerrainMesh {
    /// Creates the buffers (nothing submitted: the host-visible table and palette start as
    /// zeros, the quad buffer is only read where the table points) and starts the workers.
    pub fn new(gpu: &Gpu, source: &TerrainSource, eye: DVec3) -> GfxResult<Self> {
        source.validate(gpu.limits().max_image_dimension3_d).map_err(GfxError::Invalid)?;
        let cs = source.chunk_size();
        let store = ChunkStore::new(cs).ok_or_else(|| GfxError::Invalid(format!("terrain chunk size {cs}: the meshed terrain needs chunks of at most 62 voxels")))?;
        let rings = LodRings::new(source, eye);
        let slots = rings.slots() as u64;
        let window_slots = rings.rings[0].slots() as u64;
        let capacity = window_slots * QUADS_PER_SLOT + (slots - window_slots) * LOD_QUADS_PER_SLOT;
        let usage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST | vk::BufferUsageFlags::TRANSFER_SRC;
        let quads = Buffer::new(gpu, "terrain_mesh.quads", capacity * 8, usage, MemoryLocation::GpuOnly)?;
        let table = Buffer::with_data(gpu, "terrain_mesh.table", &vec![0u8; (slots * ENTRY) as usize], usage)?;
        let palette_buffer = Buffer::with_data(gpu, "terrain_mesh.palette", &vec![0u8; Palette::MAX * 4], usage)?;
        let indirect = Buffer::new(gpu, "terrain_mesh.indirect", slots * 6 * 16, usage | vk::BufferUsageFlags::INDIRECT_BUFFER, MemoryLocation::GpuOnly)?;
        let indirect_all = Buffer::new(gpu, "terrain_mesh.indirect_all", slots * 6 * 16, usage | vk::BufferUsageFlags::INDIRECT_BUFFER, MemoryLocation::GpuOnly)?;
        // Worst frame: the budget plus one worst chunk (a checkerboard, 3 faces per voxel: the
        // first chunk of a frame may exceed the budget), three table writes per slot (a shift
        // clears the slots that left, an upload writes its chunk undrawn, the LOD cut marks it
        // drawn; a slot with no upload gets at most the cut's write) and the whole palette.
        let worst = 3 * (cs as u64).pow(3) * 8;
        let staging_bytes = source.budget_bytes.max(1) + worst + 3 * slots * ENTRY + Palette::MAX as u64 * 4;
        let staging = (0..FRAMES_IN_FLIGHT)
            .map(|i| Buffer::new(gpu, &format!("terrain_mesh.staging{i}"), staging_bytes, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu))
            .collect::<GfxResult<Vec<_>>>()?;
        let (jtx, jrx) = unbounded::<Job>();
        let (rtx, rrx) = unbounded::<Meshed>();
        let gen = std::sync::Arc::new(TerrainGenerator::new(source.params.clone()));
        let generator = gen.clone();
        // A fixed world (a `.vox`): its chunks, air elsewhere, instead of the generator.
        let world = source.world.as_ref().map(|w| w.chunks.clone());
        let ao = false;
        let skirts = rings.levels() > 1 && source.lod.skirts;
        let mut workers = Vec::new();
        for i in 0..source.threads.max(1) {
            let (jrx, rtx, gen, world) = (jrx.clone(), rtx.clone(), gen.clone(), world.clone());
            let w = std::thread::Builder::new().name(format!("voxen-mesh-{i}")).spawn(move || {
                while let Ok(((level, key), given, seq, overrides)) = jrx.recv() {
                    let made = || match (&world, level) {
                        (Some(w), _) => w.get(&key).cloned().or_else(|| MaskedChunk::new([cs; 3])),
                        (None, 0) => generate_masked(&gen, key),
                        (None, l) => generate_masked_level(&gen, key, l as u32),
                    };
                    let Some(mut chunk) = given.or_else(made) else { continue };
                    for (p, v) in overrides {
                        chunk.set(p, v);
                    }
                    // with skirts, a copy meshed with air beyond its sides (the chunk kept is
                    // the real one)
                    let open = skirts.then(|| {
                        let mut c = chunk.clone();
                        c.clear_side_ring();
                        c
                    });
                    let mut quads = Vec::new();
                    binary_quads(open.as_ref().unwrap_or(&chunk), QuadOptions { ao, merge: true }, &mut quads);
                    let chunk = (level == 0).then_some(chunk);
                    if rtx.send(Meshed { key: (level, key), seq, chunk, quads }).is_err() {
                        break;
                    }
                }
            });
            workers.push(w.map_err(|e| GfxError::Invalid(format!("terrain: cannot start the mesh workers: {e}")))?);
        }
        let mut me = Self {
            source: source.clone(),
            rings,
            gen: generator,
            ao,
            jobs: Some(jtx),
            next_seq: 0,
            results: rrx,
            workers,
            pending: HashMap::new(),
            ready: HashMap::new(),
            resident: HashMap::new(),
            drawn: Default::default(),
            store,
            palette: Palette::default(),
            palette_uploaded: 0,
            free: vec![(0, capacity)],
            quads,
            table,
            palette_buffer,
            indirect,
            indirect_all,
            staging,
            staging_bytes,
            plan: None,
            stats: MeshStats::default(),
            history: History::default(),
            last_touched: Vec::new(),
            edited: Default::default(),
        };
        me.request(eye);
        Ok(me)
    }

    pub fn slots(&self) -> u32 {
        self.rings.slots()
    }
    /// The LOD rings (ring 0: the window).
    pub fn rings(&self) -> &LodRings {
        &self.rings
    }
    /// The chunks drawn now (the LOD cut of the resident chunks).
    pub fn drawn(&self) -> &std::collections::HashSet<LodKey> {
        &self.drawn
    }
    /// Chunks uploaded and on the GPU (all rings).
    pub fn resident_count(&self) -> usize {
        self.resident.len()
    }
    /// Lowest chunk of the resident window (ring 0).
    pub fn window(&self) -> Key {
        self.rings.rings[0].min
    }
    /// Every chunk of the window is uploaded (after the next frame's passes).
    pub fn complete(&self) -> bool {
        self.pending.is_empty() && self.ready.is_empty() && self.rings.all().iter().all(|k| self.resident.contains_key(k))
    }

    fn request(&mut self, eye: DVec3) {
        let t = self.source.terrain_point(eye);
        let cs = self.source.chunk_size() as f64;
        let mut want: Vec<LodKey> = self.rings.all().into_iter().filter(|k| !self.resident.contains_key(k) && !self.pending.contains_key(k) && !self.ready.contains_key(k)).collect();
        want.sort_by(|a, b| dist2(t, cs, *a).total_cmp(&dist2(t, cs, *b)));
        for k in want {
            // An edited chunk coming back is meshed from the store, not generated again.
            let kept = if k.0 == 0 { self.store.get(k.1).cloned() } else { None };
            self.send(k, kept);
        }
    }

    /// Queues a job for chunk `k` (generate it, or mesh the given chunk).
    fn send(&mut self, k: LodKey, chunk: Option<MaskedChunk>) -> bool {
        let seq = self.next_seq;
        self.next_seq += 1;
        let overrides = if k.0 > 0 && !self.edited.is_empty() { super::terrain_lod::edit_overrides(&self.store, &self.edited, &self.gen, k, self.source.chunk_size() as i32) } else { Vec::new() };
        let sent = self.jobs.as_ref().is_some_and(|tx| tx.send((k, chunk, seq, overrides)).is_ok());
        if sent {
            self.pending.insert(k, seq);
        }
        sent
    }

    fn alloc(&mut self, n: u64) -> Option<u64> {
        let i = self.free.iter().position(|&(_, len)| len >= n)?;
        let (first, len) = self.free[i];
        if len == n {
            self.free.remove(i);
        } else {
            self.free[i] = (first + n, len - n);
        }
        Some(first)
    }

    fn release(&mut self, r: Resident) {
        if r.len == 0 {
            return;
        }
        let i = self.free.partition_point(|&(f, _)| f < r.first);
        self.free.insert(i, (r.first, r.len));
        // merge with the next, then the previous range
        if i + 1 < self.free.len() && self.free[i].0 + self.free[i].1 == self.free[i + 1].0 {
            self.free[i].1 += self.free[i + 1].1;
            self.free.remove(i + 1);
        }
        if i > 0 && self.free[i - 1].0 + self.free[i - 1].1 == self.free[i].0 {
            self.free[i - 1].1 += self.free[i].1;
            self.free.remove(i);
        }
    }

    /// CPU part of a frame (before it is recorded; this frame slot's staging buffer is free):
    /// follows the camera, takes meshed chunks (nearest first, within the budget) and writes
    /// what the upload pass copies. Returns whether the terrain changed.
    pub fn update(&mut self, eye: DVec3, slot: usize) -> GfxResult<bool> {
        let mut staged: Vec<u8> = Vec::new();
        let mut plan = MeshPlan { slot, copies: Vec::new() };
        let mut table_writes: Vec<(u32, TerrainChunkGpu)> = Vec::new();
        // 1. The window follows the camera (with hysteresis, like the volume stream), and the
        // LOD rings follow it with theirs.
        let moved = self.rings.follow(&self.source, eye);
        if moved.contains(&0) {
            self.stats.shifts += 1;
        }
        let mut cut_changed = !moved.is_empty();
        if !moved.is_empty() {
            let rings = &self.rings;
            let gone: Vec<LodKey> = self.resident.keys().filter(|k| moved.contains(&k.0) && !rings.contains(**k)).copied().collect();
            for k in gone {
                if let Some(r) = self.resident.remove(&k) {
                    self.release(r);
                }
                if k.0 == 0 && !self.edited.contains(&k.1) {
                    self.store.remove(k.1);
                }
                self.drawn.remove(&k);
                table_writes.push((self.rings.slot(k), TerrainChunkGpu::default()));
            }
            let rings = &self.rings;
            self.ready.retain(|k, _| rings.contains(*k));
            self.pending.retain(|k, _| rings.contains(*k));
            self.request(eye);
        }
        // 2. Meshed chunks arrive (stale ones are dropped).
        while let Ok(m) = self.results.try_recv() {
            if self.pending.get(&m.key) == Some(&m.seq) && self.rings.contains(m.key) {
                self.pending.remove(&m.key);
                self.stats.chunks_meshed += 1;
                self.stats.coarse_meshed += (m.key.0 > 0) as u64;
                self.ready.insert(m.key, m);
            }
        }
        // 3. Uploads, nearest first, within the budget (at least one chunk per frame).
        let t = self.source.terrain_point(eye);
        let cs = self.source.chunk_size() as f64;
        let mut order: Vec<LodKey> = self.ready.keys().copied().collect();
        order.sort_by(|a, b| dist2(t, cs, *a).total_cmp(&dist2(t, cs, *b)));
        let mut bytes = 0u64;
        for k in order {
            let n = self.ready[&k].quads.len() as u64;
            if bytes > 0 && bytes + n * 8 > self.source.budget_bytes {
                break;
            }
            let Some(m) = self.ready.remove(&k) else { continue };
            let (packed, missing) = pack_chunk(&m.quads, &mut self.palette);
            self.stats.colours_dropped += missing as u64;
            if let Some(old) = self.resident.remove(&k) {
                self.release(old);
            }
            cut_changed = true;
            let first = if n == 0 { Some(0) } else { self.alloc(n) };
            let Some(first) = first else {
                self.stats.chunks_dropped += 1;
                self.resident.insert(k, Resident { first: 0, len: 0, entry: TerrainChunkGpu::default() });
                table_writes.push((self.rings.slot(k), TerrainChunkGpu::default()));
                continue;
            };
            let side = self.rings.side(k.0);
            let c = k.1;
            let mut e = TerrainChunkGpu { min: [c[0] * side, c[1] * side, c[2] * side, (n > 0) as i32], counts: [first as u32, 0, 0, 0, 0, 0, 0, k.0 as u32] };
            e.counts[1..7].copy_from_slice(&packed.face_counts);
            if n > 0 {
                plan.copies.push((staged.len() as u64, 0, first * 8, n * 8));
                staged.extend_from_slice(bytemuck::cast_slice(&packed.quads));
            }
            // drawn or not: the LOD cut below decides (the entry is written there)
            self.drawn.remove(&k);
            table_writes.push((self.rings.slot(k), TerrainChunkGpu { min: [e.min[0], e.min[1], e.min[2], 0], ..e }));
            self.resident.insert(k, Resident { first, len: n, entry: e });
            // A re-mesh job meshed a copy of the stored chunk, which stays authoritative (later
            // edits may have changed it since); a generated chunk joins the store, its ring
            // brought up to date with neighbours edited while it was not loaded (then it
            // re-meshes: its quads came from the generator's ring).
            if let (0, Some(chunk)) = (k.0, m.chunk) {
                if self.store.get(k.1).is_none() && self.store.insert_synced(k.1, chunk) {
                    if let Some(c) = self.store.get(k.1).cloned() {
                        self.send(k, Some(c));
                    }
                }
            }
            bytes += n * 8;
            self.stats.chunks_uploaded += 1;
            self.stats.quads_uploaded += n;
        }
        // The LOD cut of the resident chunks: entries whose drawn state changed are rewritten.
        if cut_changed {
            let resident = &self.resident;
            let cut = self.rings.cut(|k| resident.contains_key(&k));
            for k in cut.symmetric_difference(&self.drawn) {
                let Some(r) = self.resident.get(k) else { continue };
                let mut e = r.entry;
                e.min[3] = (cut.contains(k) && r.len > 0) as i32;
                table_writes.push((self.rings.slot(*k), e));
            }
            self.drawn = cut;
        }
        // 4. Table entries (the last write of a slot wins: copies run in order) and new colours.
        for (s, e) in &table_writes {
            plan.copies.push((staged.len() as u64, 1, *s as u64 * ENTRY, ENTRY));
            staged.extend_from_slice(bytemuck::bytes_of(e));
        }
        if self.palette.keys.len() > self.palette_uploaded {
            let new = &self.palette.keys[self.palette_uploaded..];
            plan.copies.push((staged.len() as u64, 2, self.palette_uploaded as u64 * 4, new.len() as u64 * 4));
            staged.extend_from_slice(bytemuck::cast_slice(new));
            self.palette_uploaded = self.palette.keys.len();
        }
        if staged.len() as u64 > self.staging_bytes {
            return Err(GfxError::Invalid(format!("terrain_mesh: {} staged bytes exceed the staging buffer ({})", staged.len(), self.staging_bytes)));
        }
        let changed = !plan.copies.is_empty();
        if changed {
            self.staging[slot].write(0, &staged)?;
            self.stats.bytes_uploaded += staged.len() as u64;
            self.plan = Some(plan);
        }
        Ok(changed)
    }

    /// This frame's uploads (from `update` until the frame is recorded).
    pub fn take_plan(&mut self) -> Option<MeshPlan> {
        self.plan.take()
    }

    /// Imports the buffers into `g` and declares this frame's uploads (`terrain_mesh.upload`);
    /// the buffers are exported readable (the next frames draw what this one uploaded).
    pub fn add_passes<'a>(&'a self, g: &mut Graph<'a>, plan: Option<MeshPlan>) -> TerrainMeshHandles {
        let mut h = TerrainMeshHandles {
            quads: g.import_buffer("terrain_mesh.quads", ImportedBuffer::owned(&self.quads)),
            table: g.import_buffer("terrain_mesh.table", ImportedBuffer::owned(&self.table)),
            palette: g.import_buffer("terrain_mesh.palette", ImportedBuffer::owned(&self.palette_buffer)),
            indirect: g.import_buffer("terrain_mesh.indirect", ImportedBuffer::owned(&self.indirect)),
            indirect_all: g.import_buffer("terrain_mesh.indirect_all", ImportedBuffer::owned(&self.indirect_all)),
        };
        if let Some(plan) = plan.filter(|p| !p.copies.is_empty()) {
            let staging = &self.staging[plan.slot];
            let src = g.import_buffer("terrain_mesh.staging", ImportedBuffer::with_state(staging, vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_WRITE));
            let (q, t, p) = (h.quads.clone(), h.table.clone(), h.palette.clone());
            let copies = plan.copies;
            g.pass(PassId::Other("terrain_mesh.upload"), PassKind::Transfer)
                .transfer_src(&src)
                .transfer_dst_keep(&mut h.quads)
                .transfer_dst_keep(&mut h.table)
                .transfer_dst_keep(&mut h.palette)
                .record(move |ctx| {
                    let s = ctx.buffer(&src)?;
                    let dst = [ctx.buffer(&q)?, ctx.buffer(&t)?, ctx.buffer(&p)?];
                    for (so, which, dof, size) in &copies {
                        ctx.rec.copy_buffer(s, dst[*which as usize], *so, *dof, *size);
                    }
                    Ok(())
                });
            for b in [&h.quads, &h.table, &h.palette] {
                g.export(b, Access::AnyRead);
            }
        }
        h
    }

    /// The chunk table as the GPU holds it, slot by slot (tests).
    pub fn read_back_table(&self, gpu: &Gpu) -> GfxResult<Vec<TerrainChunkGpu>> {
        Ok(bytemuck::cast_slice(&gpu.read_back_buffer(&self.table)?).to_vec())
    }
    /// The indirect arguments of the last frame's cull, (vertexCount, instanceCount,
    /// firstVertex, firstInstance) per slot and face (tests).
    pub fn read_back_indirect(&self, gpu: &Gpu) -> GfxResult<Vec<[u32; 4]>> {
        Ok(bytemuck::cast_slice(&gpu.read_back_buffer(&self.indirect)?).to_vec())
    }
    /// The packed quads of resident chunk `k` read back, with the chunk's table entry (tests).
    pub fn read_back_chunk(&self, gpu: &Gpu, k: Key) -> GfxResult<Option<(TerrainChunkGpu, Vec<[u32; 2]>)>> {
        let Some(r) = self.resident.get(&(0, k)) else { return Ok(None) };
        let table = self.read_back_table(gpu)?;
        let e = table[self.rings.slot((0, k)) as usize];
        let all: Vec<[u32; 2]> = bytemuck::cast_slice(&gpu.read_back_buffer(&self.quads)?).to_vec();
        Ok(Some((e, all[r.first as usize..(r.first + r.len) as usize].to_vec())))
    }
    /// The palette's colour keys (index -> RGBA8 key).
    pub fn palette(&self) -> &[u32] {
        &self.palette.keys
    }
}

impl Drop for TerrainMesh {
    fn drop(&mut self) {
        self.jobs = None;
        while self.results.try_recv().is_ok() {}
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

/// Squared distance from terrain point `t` to chunk `k`'s centre, in chunks of `k`'s level
/// (`cs`: level-0 chunk side), so each ring streams nearest first at its own scale.
fn dist2(t: DVec3, cs: f64, k: LodKey) -> f64 {
    let side = cs * (1u64 << k.0) as f64;
    let c = DVec3::new(k.1[0] as f64 + 0.5, k.1[1] as f64 + 0.5, k.1[2] as f64 + 0.5);
    (c - t / side).length_squared()
}
