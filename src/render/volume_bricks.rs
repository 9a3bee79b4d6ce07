//! Large scalar volumes in bricks (CPU side): the volume is cut into PAGE³-voxel bricks, each
//! with its value range (min / max over the brick and a one-voxel apron, so trilinear samples
//! near its faces are covered); the transfer function decides which bricks can show anything
//! (`Visibility`: a prefix sum over the table's non-zero opacities answers "is any opacity > 0
//! within [min, max]" in O(1) per brick); `Residency` keeps the visible bricks nearest the
//! camera in a fixed number of atlas slots and says which to upload this frame within a byte
//! budget, and `pack` gathers one brick (apron included, clamped at the volume's edges as a
//! clamp-to-edge sampler) into the SLOT³ texels of an atlas slot. The GPU side is
//! `volume_stream` (atlas, page table, staging ring, the upload pass).
#![deny(unsafe_code)]
use crate::scene::transfer::{TfTable, Window};
use crate::settings::ScalarMode;
use glam::Vec3;

/// Core voxels per brick side (`PAGE` in volume.glsl).
pub const PAGE: u32 = 32;
/// Texels per atlas slot side: the core and a one-voxel apron on each side.
pub const SLOT: u32 = PAGE + 2;
/// Page-table value of a brick that nothing under the transfer function shows.
pub const PAGE_EMPTY: f32 = -1.0;
/// Page-table value of a visible brick not (yet) in the atlas (the budget is full, or its
/// upload waits for a later frame).
pub const PAGE_MISSING: f32 = -2.0;
/// Bytes of one atlas slot (R16).
pub const SLOT_BYTES: u64 = (SLOT * SLOT * SLOT) as u64 * 2;

/// The brick grid of a `dims` volume and each brick's value range (16-bit units).
pub struct BrickGrid {
    pub dims: [u32; 3],
    /// Bricks per axis.
    pub grid: [u32; 3],
    /// (min, max) over the brick's core and its apron.
    pub ranges: Vec<(u16, u16)>,
}

impl BrickGrid {
    /// Ranges of the bricks of `data` (x fastest): min / max over each brick's core and its
    /// one-voxel apron (clamped into the volume), exactly the texels its slot holds; bricks in
    /// parallel, reading rows.
    pub fn new(dims: [u32; 3], data: &[u16]) -> Self {
        use rayon::prelude::*;
        let grid = dims.map(|d| d.div_ceil(PAGE));
        let n = grid.iter().map(|&g| g as usize).product::<usize>();
        let mut me = Self { dims, grid, ranges: Vec::new() };
        let (dx, dy) = (dims[0] as usize, dims[1] as usize);
        me.ranges = (0..n)
            .into_par_iter()
            .map(|i| {
                let b = me.coords(i);
                let span = |k: usize| ((b[k] * PAGE).saturating_sub(1) as usize, ((b[k] + 1) * PAGE + 1).min(dims[k]) as usize);
                let ((x0, x1), (y0, y1), (z0, z1)) = (span(0), span(1), span(2));
                let mut r = (u16::MAX, 0u16);
                for z in z0..z1 {
                    for y in y0..y1 {
                        let row = &data[(z * dy + y) * dx..][x0..x1];
                        r = row.iter().fold(r, |(lo, hi), &v| (lo.min(v), hi.max(v)));
                    }
                }
                r
            })
            .collect();
        me
    }

    pub fn count(&self) -> usize {
        self.ranges.len()
    }

    pub fn index(&self, b: [u32; 3]) -> usize {
        ((b[2] * self.grid[1] + b[1]) * self.grid[0] + b[0]) as usize
    }

    pub fn coords(&self, i: usize) -> [u32; 3] {
        let i = i as u32;
        [i % self.grid[0], (i / self.grid[0]) % self.grid[1], i / (self.grid[0] * self.grid[1])]
    }

    /// Centre of brick `i` in volume space (voxels).
    pub fn centre(&self, i: usize) -> Vec3 {
        let b = self.coords(i);
        Vec3::new(b[0] as f32 + 0.5, b[1] as f32 + 0.5, b[2] as f32 + 0.5) * PAGE as f32
    }

    /// Brick `i`'s SLOT³ texels (x fastest) into `out`: voxel `b * PAGE - 1 + t` of the volume
    /// for texel `t`, clamped into the volume.
    pub fn pack(&self, data: &[u16], i: usize, out: &mut Vec<u16>) {
        let b = self.coords(i);
        let d = self.dims;
        let clamp = |k: usize, t: u32| (b[k] as i64 * PAGE as i64 - 1 + t as i64).clamp(0, d[k] as i64 - 1) as usize;
        out.clear();
        out.reserve((SLOT * SLOT * SLOT) as usize);
        for tz in 0..SLOT {
            let z = clamp(2, tz);
            for ty in 0..SLOT {
                let y = clamp(1, ty);
                let row = &data[(z * d[1] as usize + y) * d[0] as usize..][..d[0] as usize];
                out.extend((0..SLOT).map(|tx| row[clamp(0, tx)]));
            }
        }
    }
}

/// Which value ranges can show anything under the current transfer function and mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Visibility {
    mode: ScalarMode,
    /// `opaque[i]`: table entries with opacity > 0 among the first i (a prefix sum).
    opaque: Vec<u32>,
    window: Window,
    /// Iso value (first-hit mode), 0..1.
    iso: f32,
    max_opacity: f32,
}

impl Visibility {
    pub fn new(mode: ScalarMode, table: &TfTable, window: Window, iso: f32, max_opacity: f32) -> Self {
        let mut opaque = Vec::with_capacity(table.entries.len() + 1);
        opaque.push(0);
        for e in &table.entries {
            opaque.push(opaque.last().copied().unwrap_or(0) + (e[3] > 0.0) as u32);
        }
        Self { mode, opaque, window, iso, max_opacity }
    }

    /// Whether a brick whose values lie in `lo ..= hi` (16-bit units) can change the image:
    /// composite (accumulate): some table entry the trilinear samples in that range reach
    /// (the entries around both ends, as the linear table filter) has opacity > 0; first hit
    /// (iso): its maximum reaches the iso value; MIP: anything above zero; MinIP and the mean
    /// see every sample, so every brick.
    pub fn visible(&self, (lo, hi): (u16, u16)) -> bool {
        let (lo, hi) = (lo as f32 / 65535.0, hi as f32 / 65535.0);
        match self.mode {
            ScalarMode::Accumulate => {
                if self.max_opacity <= 0.0 {
                    return false;
                }
                let n = self.opaque.len() - 1;
                let last = (n - 1) as f32;
                let (u0, u1) = (self.window.to_tf(lo), self.window.to_tf(hi));
                let a = ((u0.min(u1) * last).floor().max(0.0) as usize).min(n - 1);
                let b = ((u0.max(u1) * last).ceil().max(0.0) as usize).min(n - 1);
                self.opaque[b + 1] > self.opaque[a]
            }
            ScalarMode::Iso => hi >= self.iso,
            ScalarMode::Mip => hi > 0.0,
            ScalarMode::MinIp | ScalarMode::Average => true,
        }
    }
}

/// Which bricks are in which atlas slots, and what this frame changes.
pub struct Residency {
    /// Atlas slot of each brick, if resident.
    slot_of: Vec<Option<u32>>,
    /// Free slots (a stack).
    free: Vec<u32>,
    pub slots: u32,
    /// Page-table values (`PAGE_EMPTY`, `PAGE_MISSING` or the slot), as uploaded.
    pub page: Vec<f32>,
}

/// One frame's residency change.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BrickPlan {
    /// (brick, slot) to upload this frame, nearest first.
    pub uploads: Vec<(usize, u32)>,
    /// Whether the page table changed (then it is uploaded whole).
    pub page_changed: bool,
    /// Bricks visible under the transfer function, resident after this frame, and visible
    /// bricks left out because the atlas cannot hold them (the farthest).
    pub visible: usize,
    pub resident: usize,
    pub over_budget: usize,
}

impl Residency {
    pub fn new(bricks: usize, slots: u32) -> Self {
        Self { slot_of: vec![None; bricks], free: (0..slots).rev().collect(), slots, page: vec![PAGE_MISSING; bricks] }
    }

    /// Plans a frame: the visible bricks (by `vis`) sorted by distance from `eye` (volume
    /// space, voxels), the nearest `slots` of them wanted; resident bricks no longer wanted
    /// give their slots back; wanted bricks not resident get slots, nearest first, at most
    /// `max_uploads` this frame.
    pub fn plan(&mut self, grid: &BrickGrid, vis: &Visibility, eye: Vec3, max_uploads: usize) -> BrickPlan {
        let mut visible: Vec<(f32, usize)> = (0..grid.count()).filter(|&i| vis.visible(grid.ranges[i])).map(|i| (grid.centre(i).distance_squared(eye), i)).collect();
        visible.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let keep = visible.len().min(self.slots as usize);
        let mut wanted = vec![false; grid.count()];
        for &(_, i) in &visible[..keep] {
            wanted[i] = true;
        }
        let mut plan = BrickPlan { visible: visible.len(), over_budget: visible.len() - keep, ..Default::default() };
        let old = self.page.clone();
        for i in 0..grid.count() {
            if !wanted[i] {
                if let Some(s) = self.slot_of[i].take() {
                    self.free.push(s);
                }
                self.page[i] = PAGE_EMPTY;
            }
        }
        for &(_, i) in &visible[..keep] {
            match self.slot_of[i] {
                Some(s) => self.page[i] = s as f32,
                None if plan.uploads.len() < max_uploads => {
                    let s = self.free.pop().expect("a free slot for every wanted brick");
                    self.slot_of[i] = Some(s);
                    self.page[i] = s as f32;
                    plan.uploads.push((i, s));
                }
                None => self.page[i] = PAGE_MISSING,
            }
        }
        for &(_, i) in &visible[keep..] {
            self.page[i] = PAGE_MISSING;
        }
        plan.resident = self.slot_of.iter().filter(|s| s.is_some()).count();
        plan.page_changed = old != self.page;
        plan
    }
}

/// Slots per axis of an atlas of at least `want` slots where `max_slots` allow (as cubic as
/// possible, never more than `max_slots`), each side at most `max_side` texels.
pub fn atlas_slots(want: u32, max_slots: u32, max_side: u32) -> [u32; 3] {
    let per_axis = (max_side / SLOT).max(1);
    let want = want.max(1);
    let x = ((want as f64).cbrt().ceil() as u32).clamp(1, per_axis);
    let y = want.div_ceil(x).min(x).max(1);
    let mut z = want.div_ceil(x * y).clamp(1, per_axis);
    while z > 1 && x * y * z > max_slots.max(1) {
        z -= 1;
    }
    [x, y, z]
}
