//! Chunk LOD of the meshed terrain, decided on the CPU (pure: no Vulkan, unit-tested): nested
//! camera-centred rings of chunks, ring `L` made of chunks of `cs` cells of 2^L voxels each (a
//! geometry clipmap over chunks, after Losasso & Hoppe, "Geometry Clipmaps", SIGGRAPH 2004),
//! and the cut through them that is drawn.
//!
//! - **Rings.** Ring 0 is the terrain's window (`TerrainSource::window`, its hysteresis). Ring
//!   `L >= 1` is `n_L x n_L` columns of level-`L` chunks centred on the eye; it covers the
//!   vertical extent of ring 0. Each ring moves only when the eye's chunk is more than one
//!   chunk from its centre (hysteresis: moving back and forth by less changes nothing, so LOD
//!   does not flicker), and each ring's slots are toroidal like ring 0's.
//! - **The cut.** Every ring meshes all of its chunks (also those a finer ring covers), so when
//!   a finer chunk leaves, its parent is already there. A level-`L` chunk is replaced by its
//!   eight children only when every child is *represented*: resident, outside the world's
//!   vertical extent (air), or itself replaced by represented children. So the drawn set tiles
//!   the terrain without overlap, finer where the finer rings are complete, and a new finer
//!   chunk shows only once all its siblings arrived (no holes while chunks stream in).
//! - **Seams** between levels are hidden by skirts (the mesher sees air beyond the chunk's
//!   four sides: `MaskedChunk::clear_side_ring`), since neighbours may differ by any number of
//!   levels.
#![deny(unsafe_code)]
use super::terrain_plan::Key;
use crate::scene::TerrainSource;
use glam::DVec3;
use std::collections::HashSet;

/// A chunk of one ring: (level, chunk key in that level's chunk units).
pub type LodKey = (u8, Key);

/// Levels the LOD may have (2x .. 128x).
pub const MAX_LEVELS: u32 = 7;

#[derive(Clone, Debug, PartialEq)]
pub struct Ring {
    /// Chunks along terrain x, y, z.
    pub n: [i32; 3],
    /// First table slot of the ring.
    pub base: u32,
    /// Lowest chunk of the ring now.
    pub min: Key,
    /// Moves when the eye's chunk is farther than this from the centre (x or y).
    pub slack: i32,
}

impl Ring {
    pub fn slots(&self) -> u32 {
        (self.n[0] * self.n[1] * self.n[2]) as u32
    }
    pub fn contains(&self, k: Key) -> bool {
        (0..3).all(|i| k[i] >= self.min[i] && k[i] < self.min[i] + self.n[i])
    }
    pub fn slot(&self, k: Key) -> u32 {
        let r = [0, 1, 2].map(|i| k[i].rem_euclid(self.n[i]));
        self.base + (r[0] + self.n[0] * (r[1] + self.n[1] * r[2])) as u32
    }
    pub fn chunks(&self) -> Vec<Key> {
        let mut v = Vec::with_capacity(self.slots() as usize);
        for z in 0..self.n[2] {
            for y in 0..self.n[1] {
                for x in 0..self.n[0] {
                    v.push([self.min[0] + x, self.min[1] + y, self.min[2] + z]);
                }
            }
        }
        v
    }
}

/// The rings of one terrain (ring 0 alone when LOD is off).
#[derive(Clone, Debug, PartialEq)]
pub struct LodRings {
    pub rings: Vec<Ring>,
    cs: i32,
    /// Vertical extent of the world in level-0 chunks (ring 0's), [lo, hi).
    z0: [i32; 2],
}

impl LodRings {
    /// The rings of `src` around `eye` (world position): ring 0 is the window; with
    /// `src.lod.levels` more levels, ring 1..L-1 are `window + 4` chunks wide (so a ring always
    /// holds its finer ring with a margin for both rings' hysteresis), the last ring as wide as
    /// `src.lod.view_distance` needs wherever its hysteresis left it (two chunks of margin).
    pub fn new(src: &TerrainSource, eye: DVec3) -> Self {
        let cs = src.chunk_size() as i32;
        let w = src.window.map(|v| v as i32);
        let r0 = Ring { n: [w[0], w[2], w[1]], base: 0, min: src.window_min(eye), slack: src.hysteresis.min(1 << 20) as i32 };
        let z0 = [r0.min[2], r0.min[2] + r0.n[2]];
        let mut me = Self { rings: vec![r0], cs, z0 };
        let levels = if src.world.is_some() { 0 } else { src.lod.levels.min(MAX_LEVELS) };
        let t = src.terrain_point(eye);
        for l in 1..=levels as i32 {
            let side = (cs << l) as f64;
            let inner = w[0].max(w[2]) + 4;
            let n = if l == levels as i32 { inner.max(2 * (src.lod.view_distance as f64 / side).ceil() as i32 + 4) } else { inner };
            let zlo = z0[0].div_euclid(1 << l);
            let zhi = (z0[1] + (1 << l) - 1).div_euclid(1 << l);
            let base = me.slots();
            let mut ring = Ring { n: [n, n, zhi - zlo], base, min: [0, 0, zlo], slack: 1 };
            ring.min = centred(&ring, t, side);
            me.rings.push(ring);
        }
        me
    }

    pub fn levels(&self) -> usize {
        self.rings.len()
    }
    pub fn slots(&self) -> u32 {
        self.rings.iter().map(Ring::slots).sum()
    }
    pub fn slot(&self, k: LodKey) -> u32 {
        self.rings[k.0 as usize].slot(k.1)
    }
    pub fn contains(&self, k: LodKey) -> bool {
        self.rings.get(k.0 as usize).is_some_and(|r| r.contains(k.1))
    }
    /// Chunk side of `level` in voxels.
    pub fn side(&self, level: u8) -> i32 {
        self.cs << level
    }
    /// Every chunk of every ring.
    pub fn all(&self) -> Vec<LodKey> {
        self.rings.iter().enumerate().flat_map(|(l, r)| r.chunks().into_iter().map(move |k| (l as u8, k))).collect()
    }

    /// Whether `k` lies within the world's vertical extent (ring 0's layers).
    fn in_world(&self, k: LodKey) -> bool {
        let lo = k.1[2] << k.0;
        let hi = (k.1[2] + 1) << k.0;
        hi > self.z0[0] && lo < self.z0[1]
    }

    /// Moves rings 1.. after the eye (world position), each with its hysteresis (ring 0 is
    /// moved by its owner, which also sets `rings[0].min`). Returns the levels that moved.
    pub fn follow(&mut self, src: &TerrainSource, eye: DVec3) -> Vec<u8> {
        let t = src.terrain_point(eye);
        let mut moved = Vec::new();
        for l in 1..self.rings.len() {
            let side = self.side(l as u8) as f64;
            let r = &self.rings[l];
            let want = centred(r, t, side);
            if (0..2).any(|i| (want[i] - r.min[i]).abs() > r.slack) {
                self.rings[l].min = want;
                moved.push(l as u8);
            }
        }
        moved
    }

    /// The eight children of a level >= 1 chunk.
    pub fn children(k: LodKey) -> [LodKey; 8] {
        let (l, c) = k;
        std::array::from_fn(|i| (l - 1, [2 * c[0] + (i & 1) as i32, 2 * c[1] + ((i >> 1) & 1) as i32, 2 * c[2] + ((i >> 2) & 1) as i32]))
    }

    /// Whether `k`'s region can be drawn completely from resident chunks of its level or finer.
    fn represented(&self, k: LodKey, resident: &impl Fn(LodKey) -> bool) -> bool {
        if !self.in_world(k) {
            return true;
        }
        if !self.contains(k) {
            return false;
        }
        resident(k) || (k.0 > 0 && Self::children(k).iter().all(|&c| self.represented(c, resident)))
    }

    /// The chunks to draw: the coarsest ring's chunks, each replaced by its children wherever
    /// all of them are represented, recursively (see the module comment).
    pub fn cut(&self, resident: impl Fn(LodKey) -> bool) -> HashSet<LodKey> {
        let mut out = HashSet::new();
        let top = (self.rings.len() - 1) as u8;
        let mut stack: Vec<LodKey> = self.rings[top as usize].chunks().into_iter().map(|k| (top, k)).collect();
        while let Some(k) = stack.pop() {
            if !self.in_world(k) {
                continue;
            }
            if k.0 > 0 && Self::children(k).iter().all(|&c| self.represented(c, &resident)) {
                stack.extend(Self::children(k));
            } else if self.contains(k) && resident(k) {
                out.insert(k);
            }
        }
        out
    }
}

/// The lowest chunk of `r` centred on terrain point `t` (voxels) for chunks of `side` voxels.
fn centred(r: &Ring, t: DVec3, side: f64) -> Key {
    let c = [t.x / side, t.y / side].map(|v| v.floor().clamp(-1e9, 1e9) as i32);
    [c[0] - r.n[0] / 2, c[1] - r.n[1] / 2, r.min[2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::terrain_source::TerrainLod;

    fn src(levels: u32, view: u32) -> TerrainSource {
        TerrainSource { lod: TerrainLod { levels, view_distance: view, ..Default::default() }, ..Default::default() }
    }
    /// Terrain-voxel columns (x, y) of chunk `k`, at level-0 voxel resolution.
    fn area(r: &LodRings, k: LodKey) -> (i64, i64, i64, i64, i64, i64) {
        let s = r.side(k.0) as i64;
        (k.1[0] as i64 * s, k.1[1] as i64 * s, k.1[2] as i64 * s, (k.1[0] as i64 + 1) * s, (k.1[1] as i64 + 1) * s, (k.1[2] as i64 + 1) * s)
    }
    fn eye_at(t: [f64; 2], s: &TerrainSource) -> DVec3 {
        DVec3::new(t[0], 10.0, -t[1]) * s.voxel_size
    }

    #[test]
    fn lod_off_is_the_window_alone() {
        let s = src(0, 0);
        let r = LodRings::new(&s, DVec3::ZERO);
        assert_eq!(r.levels(), 1);
        assert_eq!(r.slots(), 128);
        let cut = r.cut(|_| true);
        assert_eq!(cut.len(), 128);
        assert!(cut.iter().all(|k| k.0 == 0));
    }

    #[test]
    fn the_cut_tiles_the_terrain_without_overlap_and_reaches_the_view_distance() {
        let s = src(3, 4096);
        let eye = eye_at([1000.0, -300.0], &s);
        let r = LodRings::new(&s, eye);
        assert_eq!(r.levels(), 4);
        let cut = r.cut(|_| true);
        // every level is drawn, no two drawn chunks overlap, and they cover a square around the
        // eye without gaps: sum of areas of the columns equals the bounding box's area
        for l in 0..4u8 {
            assert!(cut.iter().any(|k| k.0 == l), "level {l} drawn");
        }
        let boxes: Vec<_> = cut.iter().map(|&k| area(&r, k)).collect();
        let (x0, y0) = (boxes.iter().map(|b| b.0).min().unwrap(), boxes.iter().map(|b| b.1).min().unwrap());
        let (x1, y1) = (boxes.iter().map(|b| b.3).max().unwrap(), boxes.iter().map(|b| b.4).max().unwrap());
        // volume of the world's vertical extent (0..64) covered, cell by cell
        let cover: i64 = boxes.iter().map(|b| (b.3 - b.0) * (b.4 - b.1) * (b.5.min(64) - b.2.max(0))).sum();
        assert_eq!(cover, (x1 - x0) * (y1 - y0) * 64, "the drawn chunks overlap or leave gaps");
        let t = [1000.0, -300.0];
        let reach = [t[0] - x0 as f64, x1 as f64 - t[0], t[1] - y0 as f64, y1 as f64 - t[1]].into_iter().fold(f64::MAX, f64::min);
        assert!(reach >= 4096.0, "view distance {reach} voxels");
        // the eye's own chunk is a level-0 chunk
        assert!(cut.contains(&(0, [31, -10, 0])), "{:?}", cut.iter().filter(|k| k.0 == 0).take(3).collect::<Vec<_>>());
    }

    #[test]
    fn a_finer_chunk_shows_only_once_all_its_siblings_are_resident() {
        let s = src(2, 0);
        let r = LodRings::new(&s, DVec3::ZERO);
        let missing: LodKey = (0, [1, 1, 0]);
        let cut = r.cut(|k| k != missing);
        assert!(!cut.contains(&missing));
        // its parent is drawn instead, and none of the parent's other children
        let parent = (1, [0, 0, 0]);
        assert!(cut.contains(&parent));
        for c in LodRings::children(parent) {
            assert!(!cut.contains(&c));
        }
        // a missing coarse chunk whose children are all there does not matter
        let cut2 = r.cut(|k| k != parent);
        assert!(!cut2.contains(&parent) && cut2.contains(&(0, [0, 0, 0])));
        // nothing resident: nothing drawn (no chunk drawn from a missing one)
        assert!(r.cut(|_| false).is_empty());
    }

    #[test]
    fn rings_move_with_hysteresis() {
        let s = src(3, 4096);
        let mut r = LodRings::new(&s, eye_at([16.0, 16.0], &s));
        let before = r.clone();
        // back and forth across a level-1 chunk boundary (64 voxels), by less than a chunk
        for x in [70.0, 20.0, 90.0, 10.0, 100.0] {
            assert!(r.follow(&s, eye_at([x, 16.0], &s)).is_empty(), "ring moved at x = {x}");
        }
        assert_eq!(r, before);
        // far enough: ring 1 moves (two level-1 chunks), the coarser rings not yet
        assert_eq!(r.follow(&s, eye_at([150.0, 16.0], &s)), vec![1]);
        // slots stay toroidal: no two chunks of a ring share one, rings do not share slots
        let slots: HashSet<u32> = r.all().iter().map(|&k| r.slot(k)).collect();
        assert_eq!(slots.len(), r.slots() as usize);
    }
}
