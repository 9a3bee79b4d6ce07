//! Terrain chunks kept in meshing form: every loaded chunk is a [`MaskedChunk`] (64-bit column
//! masks plus the one-voxel padding ring from its neighbours), so meshing a chunk never
//! rebuilds occupancy. Chunks are generated straight into that form ([`generate_masked`]: the
//! ring comes from the same deterministic generator, so it equals the neighbours' voxels) and
//! [`ChunkStore::set_voxel`] keeps the owner *and* every neighbour whose ring holds the voxel up
//! to date (two bit operations each), returning the chunks whose mesh changed.

use std::collections::HashMap;

use super::mesh::binary::{MaskedChunk, CHUNK};
use super::terrain::TerrainGenerator;

pub type ChunkKey = [i32; 3];

/// Chunk `c` of `gen` as a masked chunk, ring included. `None` when the chunk side exceeds
/// [`CHUNK`] (62). Columns are filled from the generator's padded chunk row by row.
pub fn generate_masked(gen: &TerrainGenerator, c: ChunkKey) -> Option<MaskedChunk> {
    let s = gen.params.chunk_size;
    if s > CHUNK {
        return None;
    }
    let padded = gen.generate(c);
    MaskedChunk::from_padded(&padded)
}

/// Loaded chunks in meshing form, keyed by chunk coordinate (terrain voxels, z up).
pub struct ChunkStore {
    size: u32,
    chunks: HashMap<ChunkKey, MaskedChunk>,
}

impl ChunkStore {
    /// `size`: the chunk side (≤ 62).
    pub fn new(size: u32) -> Option<Self> {
        (1..=CHUNK).contains(&size).then(|| Self { size, chunks: HashMap::new() })
    }
    pub fn chunk_size(&self) -> u32 {
        self.size
    }
    pub fn insert(&mut self, k: ChunkKey, c: MaskedChunk) {
        self.chunks.insert(k, c);
    }
    pub fn remove(&mut self, k: ChunkKey) -> Option<MaskedChunk> {
        self.chunks.remove(&k)
    }
    pub fn get(&self, k: ChunkKey) -> Option<&MaskedChunk> {
        self.chunks.get(&k)
    }
    pub fn len(&self) -> usize {
        self.chunks.len()
    }
    pub fn is_empty(&self) -> bool {
        self.chunks.is_empty()
    }
    pub fn keys(&self) -> impl Iterator<Item = &ChunkKey> {
        self.chunks.keys()
    }
    /// The chunk holding world voxel `p` and `p`'s interior coordinate in it (0-based).
    pub fn locate(&self, p: [i64; 3]) -> (ChunkKey, [u32; 3]) {
        let s = self.size as i64;
        let k = p.map(|v| v.div_euclid(s) as i32);
        (k, p.map(|v| v.rem_euclid(s) as u32))
    }
    /// Key of world voxel `p` (0 = air, or the chunk is not loaded).
    pub fn voxel(&self, p: [i64; 3]) -> u32 {
        let (k, l) = self.locate(p);
        self.chunks.get(&k).map(|c| c.get(l.map(|v| v + 1))).unwrap_or(0)
    }
    /// Sets world voxel `p` to `key` (0 clears) in its chunk and in the padding ring of every
    /// loaded neighbour that holds it (up to 7: faces, edges, corners). Returns the chunks whose
    /// faces may have changed (the owner first), empty when the owner is not loaded.
    pub fn set_voxel(&mut self, p: [i64; 3], key: u32) -> Vec<ChunkKey> {
        let (k, l) = self.locate(p);
        if !self.chunks.contains_key(&k) {
            return Vec::new();
        }
        let s = self.size;
        let mut touched = Vec::new();
        // Along each axis: the owner (offset 0) and, on a border voxel, the neighbour whose
        // ring holds it (padded coordinate 0 or s + 1 there).
        let opts = |a: usize| -> Vec<(i32, u32)> {
            let mut v = vec![(0, l[a] + 1)];
            if l[a] == 0 {
                v.push((-1, s + 1));
            }
            if l[a] == s - 1 {
                v.push((1, 0));
            }
            v
        };
        let (ox, oy, oz) = (opts(0), opts(1), opts(2));
        for &(dz, pz) in &oz {
            for &(dy, py) in &oy {
                for &(dx, px) in &ox {
                    let n = [k[0] + dx, k[1] + dy, k[2] + dz];
                    if let Some(c) = self.chunks.get_mut(&n) {
                        let before = c.get([px, py, pz]);
                        if before != key && c.set([px, py, pz], key) {
                            touched.push(n);
                        }
                    }
                }
            }
        }
        touched
    }
}

/// What a sphere brush does to the voxels it covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Brush {
    /// Fill with this key.
    Add(u32),
    /// Clear.
    Remove,
    /// Recolour solid voxels only.
    Paint(u32),
}

/// One changed voxel: world position, key before, key after (undo swaps them).
pub type VoxelChange = ([i64; 3], u32, u32);

impl ChunkStore {
    /// Applies `brush` to every voxel whose centre lies within `radius` of `center` (world
    /// voxel coordinates, voxel centres at +0.5) in loaded chunks. Returns the changes (for
    /// undo) and the chunks whose faces changed, each once.
    pub fn apply_sphere(&mut self, center: [f64; 3], radius: f64, brush: Brush) -> (Vec<VoxelChange>, Vec<ChunkKey>) {
        let r = radius.max(0.0);
        let lo = center.map(|c| (c - r - 0.5).floor() as i64);
        let hi = center.map(|c| (c + r - 0.5).ceil() as i64);
        let mut changes = Vec::new();
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    let d = [x as f64 + 0.5 - center[0], y as f64 + 0.5 - center[1], z as f64 + 0.5 - center[2]];
                    if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > r * r {
                        continue;
                    }
                    let p = [x, y, z];
                    let (k, _) = self.locate(p);
                    if !self.chunks.contains_key(&k) {
                        continue;
                    }
                    let old = self.voxel(p);
                    let new = match brush {
                        Brush::Add(key) => key,
                        Brush::Remove => 0,
                        Brush::Paint(key) if old != 0 => key,
                        Brush::Paint(_) => old,
                    };
                    if new != old {
                        changes.push((p, old, new));
                    }
                }
            }
        }
        let touched = self.apply(changes.iter().map(|&(p, _, new)| (p, new)));
        (changes, touched)
    }

    /// Sets every `(position, key)`; returns the chunks whose faces changed, each once.
    pub fn apply(&mut self, edits: impl IntoIterator<Item = ([i64; 3], u32)>) -> Vec<ChunkKey> {
        let mut touched: Vec<ChunkKey> = Vec::new();
        for (p, key) in edits {
            for k in self.set_voxel(p, key) {
                if !touched.contains(&k) {
                    touched.push(k);
                }
            }
        }
        touched
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::voxel::terrain::TerrainParams;

    #[test]
    fn generated_rings_equal_neighbours_and_edits_reach_them() {
        let gen = TerrainGenerator::new(TerrainParams { chunk_size: 16, base_height: 8.0, amplitude: 6.0, ..Default::default() });
        let mut st = ChunkStore::new(16).unwrap();
        for z in 0..2 {
            for y in 0..2 {
                for x in 0..2 {
                    st.insert([x, y, z], generate_masked(&gen, [x, y, z]).unwrap());
                }
            }
        }
        // a ring voxel of chunk (0,0,0) equals the neighbour's interior voxel
        let a = st.get([0, 0, 0]).unwrap();
        for (y, z) in [(3u32, 5u32), (8, 1), (15, 15)] {
            assert_eq!(a.get([17, y + 1, z + 1]), st.voxel([16, y as i64, z as i64]));
        }
        // an edit on the corner voxel (15, 15, 15) reaches all eight chunks around it
        let t = st.set_voxel([15, 15, 15], 0xFF00_00FF);
        assert_eq!(t.len(), 8, "{t:?}");
        assert_eq!(t[0], [0, 0, 0]);
        assert_eq!(st.get([1, 1, 1]).unwrap().get([0, 0, 0]), 0xFF00_00FF);
        assert!(st.keys().all(|k| st.get(*k).unwrap().masks_match_keys()));
        // setting the same value again touches nothing; an interior voxel only its owner
        assert!(st.set_voxel([15, 15, 15], 0xFF00_00FF).is_empty());
        assert_eq!(st.set_voxel([5, 6, 7], 0x0102_03FF), vec![[0, 0, 0]]);
    }
}
