//! What one frame of terrain streaming does to the window volume, decided on the CPU (pure: no
//! Vulkan, unit-tested): where each chunk's face lists live, which regions a window shift copies
//! and clears, and which bricks / coarse cells / face lists must be rebuilt because their inputs
//! changed. `terrain_stream` turns a plan into graph passes.
//!
//! Conventions: chunk keys are terrain chunk coordinates (z up); offsets and boxes are in the
//! window volume's axes (x, up, world z), in voxels unless named `_bricks`. A box is `(lo, hi)`,
//! `hi` exclusive.
#![deny(unsafe_code)]
use crate::scene::TerrainSource;
use crate::vk::Region3;
use std::collections::HashSet;

pub type Key = [i32; 3];
pub type Box3 = ([i32; 3], [i32; 3]);

/// Faces per alignment unit of a list's start (8 bytes each: 256 bytes, the largest
/// minStorageBufferOffsetAlignment Vulkan allows), so each slot's segment can be bound alone.
pub const FACE_ALIGN: u32 = 32;
/// Bytes between two slots' draw commands (each slot: core and shell command, then padding),
/// for the same reason.
pub const DRAW_STRIDE: u64 = 256;

/// Draw-command words of one face list: `VkDrawIndirectCommand` (vertex count, instance count,
/// first vertex, first instance).
pub type DrawCmd = [u32; 4];

/// Packs a volume position 10:10:10 (the face list's position format; also the firstInstance
/// the vertex shaders add to a list's region-relative positions).
pub fn pack10(p: [i32; 3]) -> u32 {
    (p[0] as u32 & 1023) | ((p[1] as u32 & 1023) << 10) | ((p[2] as u32 & 1023) << 20)
}

/// The fixed geometry of a window volume: chunk size, window size, face-list slots.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub src: TerrainSource,
    pub cs: i32,
    /// Window size in chunks along terrain x, y, z.
    pub n: [i32; 3],
    /// Volume size in voxels (x, up, z).
    pub dims: [i32; 3],
}

impl Layout {
    pub fn new(src: &TerrainSource) -> Self {
        let cs = src.chunk_size() as i32;
        let n = [src.window[0] as i32, src.window[2] as i32, src.window[1] as i32];
        let d = src.dims();
        Self { src: src.clone(), cs, n, dims: [d[0] as i32, d[1] as i32, d[2] as i32] }
    }

    pub fn slots(&self) -> u32 {
        (self.n[0] * self.n[1] * self.n[2]) as u32
    }

    /// The chunk's face-list slot: its position modulo the window (toroidal), so a chunk keeps
    /// its slot (and its lists) while the window moves around it, and no two chunks of one
    /// window share a slot.
    pub fn slot(&self, k: Key) -> u32 {
        let r = [0, 1, 2].map(|i| k[i].rem_euclid(self.n[i]));
        (r[0] + self.n[0] * (r[1] + self.n[1] * r[2])) as u32
    }

    /// Faces of one chunk: its core (voxels off the chunk's outer layer) and its shell.
    pub fn core_capacity(&self) -> u32 {
        ((self.cs - 2).max(0) as u32).pow(3)
    }
    pub fn shell_capacity(&self) -> u32 {
        (self.cs as u32).pow(3) - self.core_capacity()
    }
    /// Faces in one slot's segment: the core list, padded to `FACE_ALIGN`, then the shell list
    /// (every voxel can have a visible face: a list never overflows).
    pub fn segment(&self) -> u32 {
        (self.core_capacity().next_multiple_of(FACE_ALIGN) + self.shell_capacity()).next_multiple_of(FACE_ALIGN)
    }
    /// Faces in the whole list.
    pub fn face_capacity(&self) -> u32 {
        self.slots() * self.segment()
    }
    /// First face of slot `s`'s core and shell lists.
    pub fn lists(&self, s: u32) -> [u32; 2] {
        let base = s * self.segment();
        [base, base + self.core_capacity().next_multiple_of(FACE_ALIGN)]
    }
    /// The two draw commands (core, shell) of chunk `k` at volume offset `off`, with no faces,
    /// and the slot they belong to.
    pub fn empty_cmds(&self, k: Key, off: [i32; 3]) -> (u32, [DrawCmd; 2]) {
        let s = self.slot(k);
        (s, self.lists(s).map(|first| [0, 1, first, pack10(off)]))
    }
    /// Byte range of slot `s`'s face segment and of its draw commands.
    pub fn face_bytes(&self, s: u32) -> (u64, u64) {
        (s as u64 * self.segment() as u64 * 8, self.segment() as u64 * 8)
    }
    pub fn draw_bytes(&self, s: u32) -> (u64, u64) {
        (s as u64 * DRAW_STRIDE, 32)
    }

    /// Whether `k` is in the window at `min`.
    pub fn in_window(&self, min: Key, k: Key) -> bool {
        self.src.in_window(min, k)
    }
    pub fn offset(&self, min: Key, k: Key) -> [i32; 3] {
        self.src.chunk_offset(min, k)
    }
    /// The chunk's box in bricks (8^3 voxels), not clamped (chunks outside the window too).
    pub fn chunk_bricks(&self, min: Key, k: Key) -> Box3 {
        let o = self.offset(min, k).map(|v| v.div_euclid(8));
        let e = self.cs / 8;
        (o, [o[0] + e, o[1] + e, o[2] + e])
    }
    pub fn brick_dims(&self) -> [i32; 3] {
        self.dims.map(|d| d / 8)
    }
    pub fn coarse_dims(&self) -> [i32; 3] {
        self.dims.map(|d| (d + 31) / 32)
    }
    pub fn chunk_region(&self, min: Key, k: Key, buffer_offset: u64) -> Region3 {
        Region3 { buffer_offset, offset: self.offset(min, k), extent: [self.cs as u32; 3] }
    }
}

/// A set of bricks as a dense mask over the brick grid, turned into few boxes for dispatch.
#[derive(Clone, Debug, Default)]
pub struct BrickMask {
    dims: [i32; 3],
    bits: Vec<bool>,
}

impl BrickMask {
    pub fn new(dims: [i32; 3]) -> Self {
        Self { dims, bits: vec![false; (dims[0] * dims[1] * dims[2]).max(0) as usize] }
    }
    fn index(&self, b: [i32; 3]) -> Option<usize> {
        (0..3).all(|i| b[i] >= 0 && b[i] < self.dims[i]).then(|| (b[0] + self.dims[0] * (b[1] + self.dims[1] * b[2])) as usize)
    }
    pub fn get(&self, b: [i32; 3]) -> bool {
        self.index(b).map(|i| self.bits[i]).unwrap_or(false)
    }
    pub fn set(&mut self, b: [i32; 3]) {
        if let Some(i) = self.index(b) {
            self.bits[i] = true;
        }
    }
    /// Marks every brick of `bx` (clamped to the grid) for which `keep(brick)` holds.
    pub fn mark(&mut self, bx: Box3, mut keep: impl FnMut([i32; 3]) -> bool) {
        let lo = [0, 1, 2].map(|i| bx.0[i].max(0));
        let hi = [0, 1, 2].map(|i| bx.1[i].min(self.dims[i]));
        for z in lo[2]..hi[2] {
            for y in lo[1]..hi[1] {
                for x in lo[0]..hi[0] {
                    if keep([x, y, z]) {
                        self.set([x, y, z]);
                    }
                }
            }
        }
    }
    /// Adds every brick of `o` (same grid).
    pub fn or(&mut self, o: &BrickMask) {
        for (a, b) in self.bits.iter_mut().zip(&o.bits) {
            *a |= *b;
        }
    }
    pub fn count(&self) -> usize {
        self.bits.iter().filter(|b| **b).count()
    }
    pub fn is_empty(&self) -> bool {
        !self.bits.iter().any(|b| *b)
    }
    /// Disjoint boxes covering exactly the marked bricks: x runs, merged along y while the
    /// runs match, then along z while the rectangles match.
    pub fn boxes(&self) -> Vec<Box3> {
        let d = self.dims;
        let mut rects: Vec<Vec<Box3>> = Vec::new();
        for z in 0..d[2] {
            let mut layer: Vec<Box3> = Vec::new();
            let mut open: Vec<Box3> = Vec::new();
            for y in 0..d[1] {
                let mut runs = Vec::new();
                let mut x = 0;
                while x < d[0] {
                    if self.get([x, y, z]) {
                        let x0 = x;
                        while x < d[0] && self.get([x, y, z]) {
                            x += 1;
                        }
                        runs.push((x0, x));
                    } else {
                        x += 1;
                    }
                }
                let mut next = Vec::new();
                for (x0, x1) in runs {
                    match open.iter().position(|r| r.0[0] == x0 && r.1[0] == x1 && r.1[1] == y) {
                        Some(i) => {
                            let mut r = open.remove(i);
                            r.1[1] = y + 1;
                            next.push(r);
                        }
                        None => next.push(([x0, y, z], [x1, y + 1, z + 1])),
                    }
                }
                layer.append(&mut open);
                open = next;
            }
            layer.append(&mut open);
            rects.push(layer);
        }
        let mut out: Vec<Box3> = Vec::new();
        let mut open: Vec<Box3> = Vec::new();
        for (z, layer) in rects.into_iter().enumerate() {
            let z = z as i32;
            let mut next = Vec::new();
            for r in layer {
                match open.iter().position(|o| o.0[0] == r.0[0] && o.1[0] == r.1[0] && o.0[1] == r.0[1] && o.1[1] == r.1[1] && o.1[2] == z) {
                    Some(i) => {
                        let mut o = open.remove(i);
                        o.1[2] = z + 1;
                        next.push(o);
                    }
                    None => next.push(r),
                }
            }
            out.append(&mut open);
            open = next;
        }
        out.append(&mut open);
        out
    }
}

/// A window move: how the new volume (the spare images) is made from the old one.
#[derive(Clone, Debug, Default)]
pub struct ShiftPlan {
    /// Colour copies old -> new: (old offset, new offset, extent), one per kept solid chunk
    /// (the new volume is cleared whole first).
    pub copies: Vec<([i32; 3], [i32; 3], [u32; 3])>,
    /// Chunks of the new window that start empty (not kept).
    pub cleared: usize,
    /// Brick copies old -> new (offsets and extents in bricks), one per chunk in both windows.
    pub brick_copies: Vec<([i32; 3], [i32; 3], [u32; 3])>,
    /// Brick regions of the new volume cleared (chunks only in the new window).
    pub brick_clears: Vec<Region3>,
    /// Bricks whose copied or cleared value is wrong: their dilated footprint reaches a chunk
    /// whose content differs between the two volumes (a dropped chunk, or kept content next to
    /// a newly exposed chunk).
    pub rebuild: BrickMask,
    /// Resident chunks still in the window.
    pub kept: HashSet<Key>,
    /// Kept solid chunks next to a dropped solid chunk: their shell faces must be rebuilt
    /// (faces towards the dropped chunk became visible at the new window edge).
    pub shell_dirty: HashSet<Key>,
}

const N6: [[i32; 3]; 6] = [[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]];

pub fn neighbours6(k: Key) -> impl Iterator<Item = Key> {
    N6.into_iter().map(move |d| [k[0] + d[0], k[1] + d[1], k[2] + d[2]])
}

/// The chunk (terrain key, window at `min`) a brick of the volume belongs to.
fn brick_chunk(l: &Layout, min: Key, b: [i32; 3]) -> Key {
    let e = l.cs / 8;
    let c = b.map(|v| v.div_euclid(e));
    // Inverse of chunk_offset: volume (x, up, z) chunk index -> terrain key.
    [min[0] + c[0], min[1] + l.n[1] - 1 - c[2], min[2] + c[1]]
}

/// Plans the move of the window from `old` to `new`. `resident`: chunks in the old volume;
/// `solid`: those of them with solid voxels. Bricks of one brick size beyond a chunk are
/// affected by it (occupancy is dilated by one voxel).
pub fn plan_shift(l: &Layout, old: Key, new: Key, resident: &HashSet<Key>, solid: &HashSet<Key>) -> ShiftPlan {
    let cs = l.cs as u32;
    let eb = (l.cs / 8) as u32;
    let mut p = ShiftPlan { rebuild: BrickMask::new(l.brick_dims()), ..Default::default() };
    let chunks = l.src.window_chunks(new);
    for &k in &chunks {
        let in_old = l.in_window(old, k);
        if in_old && resident.contains(&k) {
            p.kept.insert(k);
            if solid.contains(&k) {
                p.copies.push((l.offset(old, k), l.offset(new, k), [cs; 3]));
            }
        } else {
            p.cleared += 1;
        }
        if in_old {
            let (o, n) = (l.chunk_bricks(old, k).0, l.chunk_bricks(new, k).0);
            p.brick_copies.push((o, n, [eb; 3]));
        } else {
            let o = l.chunk_bricks(new, k).0;
            p.brick_clears.push(Region3 { buffer_offset: 0, offset: o, extent: [eb; 3] });
        }
    }
    let dropped: Vec<Key> = solid.iter().copied().filter(|k| !l.in_window(new, *k)).collect();
    let dilate = |b: Box3| -> Box3 { (b.0.map(|v| v - 1), b.1.map(|v| v + 1)) };
    // A dropped chunk's content was in the old volume, not in the new: bricks of chunks in both
    // windows whose footprint reaches it were copied with its voxels counted.
    for &d in &dropped {
        p.rebuild.mark(dilate(l.chunk_bricks(new, d)), |b| l.in_window(old, brick_chunk(l, new, b)));
    }
    // Kept content next to a chunk only in the new window: that chunk's bricks were cleared,
    // but their footprint reaches the kept voxels.
    for &k in &p.kept {
        if solid.contains(&k) {
            p.rebuild.mark(dilate(l.chunk_bricks(new, k)), |b| !l.in_window(old, brick_chunk(l, new, b)));
        }
    }
    for &d in &dropped {
        for n in neighbours6(d) {
            if p.kept.contains(&n) && solid.contains(&n) {
                p.shell_dirty.insert(n);
            }
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::voxel::terrain::TerrainParams;

    fn layout(cs: u32, window: [u32; 3]) -> Layout {
        let params = TerrainParams { chunk_size: cs, ..Default::default() };
        Layout::new(&TerrainSource { params, window, ..Default::default() })
    }

    #[test]
    fn slots_are_distinct_in_every_window_and_stable_while_it_moves() {
        let l = layout(16, [4, 2, 3]);
        for min in [[0, 0, 0], [-3, 5, 0], [7, -2, 0]] {
            let s: HashSet<u32> = l.src.window_chunks(min).iter().map(|k| l.slot(*k)).collect();
            assert_eq!(s.len(), l.slots() as usize);
            assert!(s.iter().all(|&x| x < l.slots()));
        }
        assert_eq!(l.slot([1, 2, 1]), l.slot([5, 5, 1]));
        let [cf, sf] = l.lists(3);
        assert_eq!(cf, 3 * l.segment());
        assert_eq!(sf - cf, (14u32 * 14 * 14).next_multiple_of(32));
        assert_eq!(l.core_capacity() + l.shell_capacity(), 16 * 16 * 16);
        assert!(sf + l.shell_capacity() <= 4 * l.segment());
        assert!(l.face_capacity() >= l.dims.iter().product::<i32>() as u32);
        assert_eq!(l.face_bytes(3).0 % 256, 0);
        assert_eq!(l.draw_bytes(3), (768, 32));
    }

    #[test]
    fn brick_boxes_cover_exactly_the_marked_bricks() {
        let d = [9, 4, 7];
        let mut m = BrickMask::new(d);
        let mut want = HashSet::new();
        let mut seed = 12345u32;
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    seed = seed.wrapping_mul(1103515245).wrapping_add(12345);
                    if (seed >> 16).is_multiple_of(3) || ((2..6).contains(&x) && y >= 1) {
                        m.set([x, y, z]);
                        want.insert([x, y, z]);
                    }
                }
            }
        }
        let boxes = m.boxes();
        let mut got = HashSet::new();
        for (lo, hi) in &boxes {
            for z in lo[2]..hi[2] {
                for y in lo[1]..hi[1] {
                    for x in lo[0]..hi[0] {
                        assert!(got.insert([x, y, z]), "boxes overlap at {:?}", [x, y, z]);
                    }
                }
            }
        }
        assert_eq!(got, want);
        assert!(boxes.len() < want.len() / 2, "{} boxes for {} bricks", boxes.len(), want.len());
        let mut full = BrickMask::new(d);
        full.mark(([-5, -5, -5], [50, 50, 50]), |_| true);
        assert_eq!(full.boxes(), vec![([0, 0, 0], d)]);
    }

    /// A small CPU model of the GPU volume: voxel alpha by volume position.
    struct Model {
        l: Layout,
        v: Vec<u8>,
    }

    /// Deterministic terrain content: chunk `k`'s voxel (local) is solid or not; chunks with
    /// x + y odd in the lowest layer are all air, so air chunks take part too.
    fn content(k: Key, p: [i32; 3]) -> u8 {
        if (k[0] + k[1]).rem_euclid(3) == 0 && k[2] == 1 {
            return 0;
        }
        let h = (p[0] * 73856093) ^ (p[1] * 19349663) ^ (p[2] * 83492791) ^ (k[0] * 7 + k[1] * 13 + k[2] * 29);
        if h.rem_euclid(5) < 2 { 255 } else { 0 }
    }

    impl Model {
        fn new(l: &Layout, min: Key, chunks: &HashSet<Key>) -> Self {
            let n = (l.dims[0] * l.dims[1] * l.dims[2]) as usize;
            let mut m = Self { l: l.clone(), v: vec![0; n] };
            for &k in chunks {
                let o = l.offset(min, k);
                for z in 0..l.cs {
                    for y in 0..l.cs {
                        for x in 0..l.cs {
                            let i = m.index([o[0] + x, o[1] + y, o[2] + z]).expect("in volume");
                            m.v[i] = content(k, [x, y, z]);
                        }
                    }
                }
            }
            m
        }
        fn index(&self, p: [i32; 3]) -> Option<usize> {
            let d = self.l.dims;
            (0..3).all(|i| p[i] >= 0 && p[i] < d[i]).then(|| (p[0] + d[0] * (p[1] + d[1] * p[2])) as usize)
        }
        fn at(&self, p: [i32; 3]) -> u8 {
            self.index(p).map(|i| self.v[i]).unwrap_or(0)
        }
        /// volume_occupancy.comp: max over the brick dilated by one voxel, clipped to the volume.
        fn brick(&self, b: [i32; 3]) -> u8 {
            let mut m = 0;
            for z in b[2] * 8 - 1..b[2] * 8 + 9 {
                for y in b[1] * 8 - 1..b[1] * 8 + 9 {
                    for x in b[0] * 8 - 1..b[0] * 8 + 9 {
                        m = m.max(self.at([x, y, z]));
                    }
                }
            }
            m
        }
        fn bricks(&self) -> Vec<u8> {
            let d = self.l.brick_dims();
            let mut out = Vec::new();
            for z in 0..d[2] {
                for y in 0..d[1] {
                    for x in 0..d[0] {
                        out.push(self.brick([x, y, z]));
                    }
                }
            }
            out
        }
        /// voxel_faces.comp's shell list of the chunk at `o` (positions relative to `o`).
        fn shell_faces(&self, o: [i32; 3]) -> HashSet<([i32; 3], u32)> {
            let mut out = HashSet::new();
            let cs = self.l.cs;
            for z in 0..cs {
                for y in 0..cs {
                    for x in 0..cs {
                        let q = [x, y, z];
                        if !q.iter().any(|&c| c == 0 || c == cs - 1) {
                            continue;
                        }
                        let p = [o[0] + x, o[1] + y, o[2] + z];
                        if self.at(p) == 0 {
                            continue;
                        }
                        let mut mask = 0;
                        for (f, d) in N6.iter().enumerate() {
                            if self.at([p[0] + d[0], p[1] + d[1], p[2] + d[2]]) == 0 {
                                mask |= 1 << f;
                            }
                        }
                        if mask != 0 {
                            out.insert((q, mask));
                        }
                    }
                }
            }
            out
        }
    }

    #[test]
    fn a_shift_plan_reproduces_a_fresh_build_brick_for_brick_and_face_for_face() {
        let l = layout(16, [4, 2, 4]);
        let old = [0, 0, 0];
        for new in [[2, 1, 0], [-1, 0, 0], [0, -3, 0], [3, 3, 0], [9, 0, 0]] {
            // Every chunk of the old window resident except two still streaming.
            let resident: HashSet<Key> = l.src.window_chunks(old).into_iter().filter(|k| *k != [1, 1, 0] && *k != [3, 2, 1]).collect();
            let solid: HashSet<Key> = resident.iter().copied().filter(|k| !((k[0] + k[1]).rem_euclid(3) == 0 && k[2] == 1)).collect();
            let before = Model::new(&l, old, &resident);
            let p = plan_shift(&l, old, new, &resident, &solid);
            let after = Model::new(&l, new, &p.kept);
            // Colour: a cleared volume and copies of the kept solid chunks give the new volume.
            let mut v = vec![0u8; after.v.len()];
            for (o, n, e) in &p.copies {
                for z in 0..e[2] as i32 {
                    for y in 0..e[1] as i32 {
                        for x in 0..e[0] as i32 {
                            let s = before.at([o[0] + x, o[1] + y, o[2] + z]);
                            v[after.index([n[0] + x, n[1] + y, n[2] + z]).expect("in")] = s;
                        }
                    }
                }
            }
            assert!(v == after.v, "window {new:?}: colour differs");
            // Bricks: copies, clears, then the rebuilt ones equal a fresh build.
            let bd = l.brick_dims();
            let bi = |b: [i32; 3]| (b[0] + bd[0] * (b[1] + bd[1] * b[2])) as usize;
            let old_b = before.bricks();
            let mut b = vec![99u8; old_b.len()];
            for r in &p.brick_clears {
                let mut m = BrickMask::new(bd);
                m.mark((r.offset, [0, 1, 2].map(|i| r.offset[i] + r.extent[i] as i32)), |_| true);
                for (lo, hi) in m.boxes() {
                    for z in lo[2]..hi[2] {
                        for y in lo[1]..hi[1] {
                            for x in lo[0]..hi[0] {
                                b[bi([x, y, z])] = 0;
                            }
                        }
                    }
                }
            }
            for (o, n, e) in &p.brick_copies {
                for z in 0..e[2] as i32 {
                    for y in 0..e[1] as i32 {
                        for x in 0..e[0] as i32 {
                            b[bi([n[0] + x, n[1] + y, n[2] + z])] = old_b[bi([o[0] + x, o[1] + y, o[2] + z])];
                        }
                    }
                }
            }
            let rebuilt = p.rebuild.count();
            for (lo, hi) in p.rebuild.boxes() {
                for z in lo[2]..hi[2] {
                    for y in lo[1]..hi[1] {
                        for x in lo[0]..hi[0] {
                            b[bi([x, y, z])] = after.brick([x, y, z]);
                        }
                    }
                }
            }
            assert!(b == after.bricks(), "window {new:?}: bricks differ ({rebuilt} rebuilt)");
            assert!(rebuilt < b.len() / 2, "window {new:?}: {rebuilt} of {} bricks rebuilt", b.len());
            // Faces: a kept chunk's shell list stays right unless the plan marks it dirty.
            for &k in &p.kept {
                if p.shell_dirty.contains(&k) {
                    continue;
                }
                assert_eq!(before.shell_faces(l.offset(old, k)), after.shell_faces(l.offset(new, k)), "window {new:?}: chunk {k:?} shell faces changed");
            }
        }
    }

    #[test]
    fn a_shift_keeps_resident_chunks_and_rebuilds_only_the_bricks_next_to_changed_content() {
        let l = layout(16, [4, 2, 4]);
        let old = [0, 0, 0];
        let new = [2, 1, 0];
        let resident: HashSet<Key> = l.src.window_chunks(old).into_iter().filter(|k| k[2] == 0).collect();
        let solid = resident.clone();
        let p = plan_shift(&l, old, new, &resident, &solid);
        // (4-2) x (4-1) chunks of the lower layer stay.
        assert_eq!(p.kept.len(), 6);
        assert_eq!(p.copies.len(), 6);
        assert_eq!(p.cleared, 32 - 6);
        assert_eq!(p.brick_copies.len(), 12);
        assert_eq!(p.brick_clears.len(), 20);
        for (o, n, _) in &p.copies {
            // Terrain +2 x: volume x offsets drop by 2 chunks; terrain +1 y: volume z grows by 1.
            assert_eq!((n[0] - o[0], n[1] - o[1], n[2] - o[2]), (-32, 0, 16));
        }
        // Only bricks next to changed content are rebuilt, not the kept chunks' interiors.
        assert!(!p.rebuild.is_empty() && p.rebuild.count() < l.brick_dims().iter().product::<i32>() as usize / 2);
        assert!(p.shell_dirty.iter().all(|k| p.kept.contains(k)));
        assert!(!p.shell_dirty.is_empty());
    }
}
