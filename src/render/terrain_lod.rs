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
//! - **Edits** show at every level: a coarse chunk over edited level-0 chunks is generated with
//!   the edited voxels at its cells' centres (`edit_overrides`), and an edit re-meshes the coarse
//!   chunks above the chunks it touched.
//! - **Seams** between levels are hidden by skirts (the mesher sees air beyond the chunk's
//!   four sides: `MaskedChunk::clear_side_ring`), since neighbours may differ by any number of
//!   levels.
#![deny(unsafe_code)]
use super::terrain_plan::Key;
use crate::scene::TerrainSource;
use crate::voxel::chunk_store::ChunkStore;
use crate::voxel::terrain::TerrainGenerator;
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
        let r0 = Ring { n: [w[0], w[2], w[1]], base: 0, min: src.window_min(eye), slack: src.hysteresis.min(i32::MAX as u32) as i32 };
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

    /// Moves the rings after the eye (world position), each with its hysteresis: ring 0 to the
    /// terrain's window (`TerrainSource::window_min`: a fixed world's never moves), the others
    /// centred on the eye. Returns the levels that moved.
    pub fn follow(&mut self, src: &TerrainSource, eye: DVec3) -> Vec<u8> {
        let t = src.terrain_point(eye);
        let mut moved = Vec::new();
        for l in 0..self.rings.len() {
            let side = self.side(l as u8) as f64;
            let r = &self.rings[l];
            let want = if l == 0 { src.window_min(eye) } else { centred(r, t, side) };
            if want[2] != r.min[2] || (0..2).any(|i| (want[i] - r.min[i]).abs() > r.slack) {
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

/// The cells of level-`k.0` chunk `k` (padded cell coordinates, ring included) that edits
/// changed: each coarse cell is the voxel at its centre (`TerrainGenerator::generate_level`),
/// so where that voxel lies in an `edited` level-0 chunk of `store` and differs from what the
/// generator gives, the stored voxel (its key, 0 = air) replaces the generated cell. `cs`: the
/// level-0 chunk side.
pub fn edit_overrides(store: &ChunkStore, edited: &HashSet<Key>, gen: &TerrainGenerator, k: LodKey, cs: i32) -> Vec<([u32; 3], u32)> {
    let (level, c) = k;
    let step = 1i64 << level;
    let half = step / 2;
    let side = (cs as i64) << level;
    let lo = c.map(|v| v as i64 * side - step);
    let hi = c.map(|v| (v as i64 + 1) * side + step);
    let mut out = Vec::new();
    for e in edited {
        let (elo, ehi) = (e.map(|v| v as i64 * cs as i64), e.map(|v| (v as i64 + 1) * cs as i64));
        if (0..3).any(|a| ehi[a] <= lo[a] || elo[a] >= hi[a]) {
            continue;
        }
        // padded cells whose centre voxel lies in the edited chunk
        let range: [(i64, i64); 3] = std::array::from_fn(|a| {
            let first = (elo[a].max(lo[a]) - lo[a] - half + step - 1).div_euclid(step);
            let last = (ehi[a].min(hi[a]) - 1 - lo[a] - half).div_euclid(step);
            (first.max(0), last.min(cs as i64 + 1))
        });
        for z in range[2].0..=range[2].1 {
            for y in range[1].0..=range[1].1 {
                for x in range[0].0..=range[0].1 {
                    let p = [lo[0] + x * step + half, lo[1] + y * step + half, lo[2] + z * step + half];
                    let now = store.voxel(p);
                    let generated = gen.voxel(p).map(u32::from_le_bytes).unwrap_or(0);
                    if now != generated {
                        out.push(([x as u32, y as u32, z as u32], now));
                    }
                }
            }
        }
    }
    out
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
    fn coarse_cells_over_edits_take_the_edited_voxels() {
        use crate::voxel::chunk_store::{generate_masked, Brush};
        use crate::voxel::terrain::TerrainParams;
        let gen = TerrainGenerator::new(TerrainParams { chunk_size: 16, base_height: 12.0, amplitude: 4.0, cave_frequency: 0.0, ..Default::default() });
        let mut store = ChunkStore::new(16).unwrap();
        for x in 0..2 {
            for y in 0..2 {
                for z in 0..2 {
                    store.insert([x, y, z], generate_masked(&gen, [x, y, z]).unwrap());
                }
            }
        }
        let parent: LodKey = (1, [0, 0, 0]);
        assert!(edit_overrides(&store, &HashSet::new(), &gen, parent, 16).is_empty(), "no edits, nothing overridden");
        let mut edited = HashSet::new();
        edited.insert([0, 0, 0]);
        assert!(edit_overrides(&store, &edited, &gen, parent, 16).is_empty(), "an edited chunk that equals the generator");
        // remove the box x, y 4..=12, z 4..=12 (below the surface at 8..16): inside chunk 0
        let (changes, touched) = store.apply_box([8.5, 8.5, 8.5], 4.0, Brush::Remove);
        assert!(!changes.is_empty());
        let edited: HashSet<Key> = touched.into_iter().collect();
        let o = edit_overrides(&store, &edited, &gen, parent, 16);
        // level-1 cell (padded) p samples voxel 2 (p - 1) + 1: the cells sampling the removed
        // solid voxels, all cleared
        let expect: Vec<[u32; 3]> = changes.iter().filter(|c| c.1 != 0 && c.0.iter().all(|v| v.rem_euclid(2) == 1)).map(|c| c.0.map(|v| ((v - 1) / 2 + 1) as u32)).collect();
        assert!(!expect.is_empty());
        let mut got: Vec<[u32; 3]> = o.iter().map(|(p, _)| *p).collect();
        let mut want = expect.clone();
        got.sort();
        want.sort();
        assert_eq!(got, want);
        assert!(o.iter().all(|(_, v)| *v == 0));
        // the level-2 chunk above sees them too, at its own cells
        let o2 = edit_overrides(&store, &edited, &gen, (2, [0, 0, 0]), 16);
        assert!(!o2.is_empty() && o2.len() < o.len());
    }

    #[test]
    fn rings_move_with_hysteresis() {
        let s = src(3, 4096);
        let mut r = LodRings::new(&s, eye_at([16.0, 16.0], &s));
        let before = r.clone();
        // back and forth across x = 0, a chunk boundary of every level, by less than the
        // window's hysteresis (one 32-voxel chunk)
        for x in [-10.0, 20.0, -25.0, 10.0, 40.0] {
            assert!(r.follow(&s, eye_at([x, 16.0], &s)).is_empty(), "ring moved at x = {x}");
        }
        assert_eq!(r, before);
        // far enough: the window (4 level-0 chunks) and ring 1 (two level-1 chunks) move, the
        // coarser rings not yet
        assert_eq!(r.follow(&s, eye_at([150.0, 16.0], &s)), vec![0, 1]);
        // slots stay toroidal: no two chunks of a ring share one, rings do not share slots
        let slots: HashSet<u32> = r.all().iter().map(|&k| r.slot(k)).collect();
        assert_eq!(slots.len(), r.slots() as usize);
    }
}
