//! A large scalar volume streamed in bricks (GPU side of `volume_bricks`): a fixed-size brick
//! atlas (R16 3D image of SLOT³-texel slots, bound where an ordinary volume's image is), the
//! page table (R32F 3D image, one texel per brick: its atlas slot, or `PAGE_EMPTY` /
//! `PAGE_MISSING`), the empty-space occupancy (8³ and 32³ maxima, from the CPU) and a staging
//! ring (one host-visible buffer per frame in flight). Per frame, before recording
//! (`update`): the residency plan for the camera and the transfer function, the uploaded
//! bricks and the page table packed into this frame slot's staging buffer (its fence has
//! signalled); the copies are the `volume_stream` pass of the frame's graph, which also
//! orders them before the voxel passes. Nothing waits on the device.
#![deny(unsafe_code)]
use super::volume_bricks::{atlas_slots, BrickGrid, BrickPlan, Residency, Visibility, PAGE, PAGE_MISSING, SLOT, SLOT_BYTES};
use crate::scene::SceneVolume;
use crate::vk::{raw as vk, Buffer, GfxError, GfxResult, Gpu, Image, ImageInfo, MemoryLocation, Region3, FRAMES_IN_FLIGHT};
use glam::Vec3;

/// How large scalar volumes are bricked and streamed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrickOptions {
    /// Brick every scalar volume (else only those too large for one image: a side above the
    /// device's maxImageDimension3D or `MAX_VOLUME_SIDE`, or more than `MAX_VOLUME_VOXELS`).
    pub force: bool,
    /// Bytes of the brick atlas (the resident bricks).
    pub budget_bytes: u64,
    /// Bytes of bricks uploaded per frame at most.
    pub upload_bytes_per_frame: u64,
}

impl Default for BrickOptions {
    fn default() -> Self {
        Self { force: false, budget_bytes: 256 << 20, upload_bytes_per_frame: 16 << 20 }
    }
}

/// What a streamed volume holds (cumulative counters unless `last_`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BrickStats {
    pub bricks: usize,
    pub slots: u32,
    pub visible: usize,
    pub resident: usize,
    /// Visible bricks the atlas cannot hold (the farthest from the camera are left out).
    pub over_budget: usize,
    pub uploaded: u64,
    pub last_uploads: usize,
    /// Bytes of the volume's samples (16-bit) and of its GPU resources (atlas, page table,
    /// occupancy, staging ring).
    pub total_bytes: u64,
    pub gpu_bytes: u64,
    /// The user-facing note when the budget cannot hold every visible brick.
    pub message: Option<String>,
}

/// One frame's copies (the data is already in staging buffer `slot`).
#[derive(Clone, Debug, Default)]
pub struct StreamPlan {
    pub slot: usize,
    /// First frame: the atlas is cleared before the copies (its layout is undefined until then).
    pub init: bool,
    pub bricks: Vec<Region3>,
    pub page: Option<Region3>,
}

pub struct BrickStream {
    pub grid: BrickGrid,
    residency: Residency,
    pub page: Image,
    staging: Vec<Buffer>,
    max_uploads: usize,
    slot_grid: [u32; 3],
    initialised: bool,
    pub stats: BrickStats,
    plan: Option<StreamPlan>,
    scratch: Vec<u16>,
}

/// Whether `v` is streamed in bricks on `gpu` under `o`.
pub fn needs_bricks(gpu: &Gpu, v: &SceneVolume, o: &BrickOptions) -> bool {
    let side = gpu.limits().max_image_dimension3_d.min(crate::scene::volume::MAX_VOLUME_SIDE);
    let voxels = v.dims.iter().map(|&d| d as u64).product::<u64>();
    v.is_scalar() && (o.force || v.dims.iter().any(|&d| d > side) || voxels > crate::scene::volume::MAX_VOLUME_VOXELS)
}

/// Max over `s`³ cells of `data`, each cell widened by its neighbours (so trilinear samples
/// one voxel outside are covered, as the GPU-built occupancy), as R32F texels 0..1.
pub fn cell_maxima(dims: [u32; 3], data: &[u16], s: u32) -> ([u32; 3], Vec<f32>) {
    let g = dims.map(|d| d.div_ceil(s));
    let idx = |c: [u32; 3]| ((c[2] * g[1] + c[1]) * g[0] + c[0]) as usize;
    let mut m = vec![0u16; g.iter().map(|&x| x as usize).product()];
    let (dx, dy) = (dims[0] as usize, dims[1] as usize);
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            let row = &data[(z as usize * dy + y as usize) * dx..][..dx];
            for (cx, chunk) in row.chunks(s as usize).enumerate() {
                let k = idx([cx as u32, y / s, z / s]);
                m[k] = m[k].max(chunk.iter().copied().max().unwrap_or(0));
            }
        }
    }
    let mut out = vec![0f32; m.len()];
    for z in 0..g[2] {
        for y in 0..g[1] {
            for x in 0..g[0] {
                let mut v = 0u16;
                for (nx, ny, nz) in (0..27).map(|i| (x as i32 + i % 3 - 1, y as i32 + (i / 3) % 3 - 1, z as i32 + i / 9 - 1)) {
                    if nx >= 0 && ny >= 0 && nz >= 0 && (nx as u32) < g[0] && (ny as u32) < g[1] && (nz as u32) < g[2] {
                        v = v.max(m[idx([nx as u32, ny as u32, nz as u32])]);
                    }
                }
                out[idx([x, y, z])] = v as f32 / 65535.0;
            }
        }
    }
    (g, out)
}

impl BrickStream {
    /// The page table (all missing) and the staging ring for scalar volume `v` (`data` its
    /// samples), and the atlas (`o.budget_bytes`, at most one slot per brick; the volume's
    /// image: its layout stays undefined until the first frame clears it).
    pub fn new(gpu: &Gpu, v: &SceneVolume, data: &[u16], o: &BrickOptions) -> GfxResult<(Self, Image)> {
        let grid = BrickGrid::new(v.dims, data);
        let max_side = gpu.limits().max_image_dimension3_d;
        if grid.grid.iter().any(|&g| g > max_side) {
            return Err(GfxError::Invalid(format!("volume '{}': {:?} bricks exceed the device's maxImageDimension3D {max_side} for the page table", v.name, grid.grid)));
        }
        let budget = ((o.budget_bytes / SLOT_BYTES) as u32).max(1);
        let slot_grid = atlas_slots(budget.min(grid.count() as u32), budget, max_side);
        let slots = slot_grid.iter().product::<u32>().min(grid.count() as u32);
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
        let atlas = Image::new(gpu, &format!("volume.{}.atlas", v.name), ImageInfo::d3(super::volume_gpu::SCALAR_VOLUME_FORMAT, slot_grid.map(|n| n * SLOT), usage))?;
        let missing = vec![PAGE_MISSING; grid.count()];
        let page = gpu.upload_image(&format!("volume.{}.pages", v.name), ImageInfo::d3(vk::Format::R32_SFLOAT, grid.grid, usage), bytemuck::cast_slice(&missing))?;
        let max_uploads = ((o.upload_bytes_per_frame / SLOT_BYTES) as usize).max(1);
        let bytes = max_uploads as u64 * SLOT_BYTES + grid.count() as u64 * 4;
        let staging = (0..FRAMES_IN_FLIGHT)
            .map(|i| Buffer::new(gpu, &format!("volume.{}.staging{i}", v.name), bytes, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu))
            .collect::<GfxResult<Vec<_>>>()?;
        let total_bytes = data.len() as u64 * 2;
        let gpu_bytes = slot_grid.iter().map(|&n| (n * SLOT) as u64).product::<u64>() * 2 + grid.count() as u64 * 4 + bytes * FRAMES_IN_FLIGHT as u64;
        let stats = BrickStats { bricks: grid.count(), slots, total_bytes, gpu_bytes, ..Default::default() };
        let residency = Residency::new(grid.count(), slots);
        Ok((Self { grid, residency, page, staging, max_uploads, slot_grid, initialised: false, stats, plan: None, scratch: Vec::new() }, atlas))
    }

    /// Adds the occupancy images' bytes to the GPU total (they are made by the caller).
    pub fn note_gpu_bytes(&mut self, bytes: u64) {
        self.stats.gpu_bytes += bytes;
    }

    /// Texel offset of atlas slot `s`.
    fn slot_offset(&self, s: u32) -> [i32; 3] {
        let g = self.slot_grid;
        [(s % g[0]) as i32, ((s / g[0]) % g[1]) as i32, (s / (g[0] * g[1])) as i32].map(|c| c * SLOT as i32)
    }

    /// Before recording frame slot `slot` (its staging buffer is free): plans residency for
    /// the camera at `eye` (volume space, voxels) under `vis` and packs the uploads and, when
    /// it changed, the page table into the staging buffer. `name` labels the budget message.
    pub fn update(&mut self, name: &str, data: &[u16], vis: &Visibility, eye: Vec3, slot: usize) -> GfxResult<()> {
        let BrickPlan { uploads, page_changed, visible, resident, over_budget } = self.residency.plan(&self.grid, vis, eye, self.max_uploads);
        let mut plan = StreamPlan { slot, init: !self.initialised, ..Default::default() };
        self.initialised = true;
        let mut at = 0u64;
        for &(brick, s) in &uploads {
            self.grid.pack(data, brick, &mut self.scratch);
            self.staging[slot].write(at, bytemuck::cast_slice(&self.scratch))?;
            plan.bricks.push(Region3 { buffer_offset: at, offset: self.slot_offset(s), extent: [SLOT; 3] });
            at += SLOT_BYTES;
        }
        if page_changed || plan.init {
            self.staging[slot].write(at, bytemuck::cast_slice(&self.residency.page))?;
            plan.page = Some(Region3 { buffer_offset: at, offset: [0; 3], extent: self.grid.grid });
        }
        let message = (over_budget > 0).then(|| {
            format!(
                "volume '{name}': {visible} bricks ({PAGE}³) are visible under the transfer function but the {:.1} MiB atlas holds {}; the {over_budget} farthest from the camera are not drawn (raise the brick budget)",
                (self.stats.slots as u64 * SLOT_BYTES) as f64 / (1 << 20) as f64,
                self.stats.slots
            )
        });
        if message.is_some() && message != self.stats.message {
            log::warn!("{}", message.as_deref().unwrap_or_default());
        }
        self.stats = BrickStats { visible, resident, over_budget, uploaded: self.stats.uploaded + uploads.len() as u64, last_uploads: uploads.len(), message, ..self.stats.clone() };
        self.plan = Some(plan);
        Ok(())
    }

    /// This frame's copies (taken once).
    pub fn take_plan(&mut self) -> Option<StreamPlan> {
        self.plan.take()
    }

    pub fn staging(&self, slot: usize) -> &Buffer {
        &self.staging[slot]
    }
}
