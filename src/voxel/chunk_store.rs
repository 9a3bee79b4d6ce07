//! Terrain chunks kept in meshing form: every loaded chunk is a [`MaskedChunk`] (64-bit column
//! masks plus the one-voxel padding ring from its neighbours), so meshing a chunk never
//! rebuilds occupancy. Chunks are generated straight into that form ([`generate_masked`]: the
//! ring comes from the same deterministic generator, so it equals the neighbours' voxels) and
//! [`ChunkStore::set_voxel`] keeps the owner *and* every neighbour whose ring holds the voxel up
//! to date (two bit operations each), returning the chunks whose mesh changed.

use std::collections::HashMap;

use super::mesh::binary::{MaskedChunk, CHUNK};
use super::edit::BrushShape;
use super::terrain::TerrainGenerator;

pub type ChunkKey = [i32; 3];

/// Chunk `c` of `gen` as a masked chunk, ring included. `None` when the chunk side exceeds
/// [`CHUNK`] (62). Columns are filled from the generator's padded chunk row by row.
pub fn generate_masked(gen: &TerrainGenerator, c: ChunkKey) -> Option<MaskedChunk> {
    let s = gen.params.chunk_size;
    if s > CHUNK {
        return None;
    }
    generate_masked_level(gen, c, 0)
}

/// Chunk `c` of LOD `level` (`TerrainGenerator::generate_level`) as a masked chunk.
pub fn generate_masked_level(gen: &TerrainGenerator, c: ChunkKey, level: u32) -> Option<MaskedChunk> {
    if gen.params.chunk_size > CHUNK {
        return None;
    }
    MaskedChunk::from_padded(&gen.generate_level(c, level))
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
    /// mesh may have changed (the owner first), empty when the owner is not loaded: the owner
    /// when its key changed, a neighbour only when the voxel's *occupancy* changed (a mesh
    /// reads its ring's occupancy, never its colours, so painting a border voxel re-meshes
    /// the owner alone; the neighbours' ring keys are still updated).
    pub fn set_voxel(&mut self, p: [i64; 3], key: u32) -> Vec<ChunkKey> {
        let mut touched = Vec::new();
        self.set_voxel_into(p, key, &mut touched);
        touched
    }

    /// [`ChunkStore::set_voxel`] adding the touched chunks to `touched` (each once).
    fn set_voxel_into(&mut self, p: [i64; 3], key: u32, touched: &mut Vec<ChunkKey>) {
        let (k, l) = self.locate(p);
        let Some(owner) = self.chunks.get_mut(&k) else { return };
        let s = self.size;
        let before = owner.get(l.map(|v| v + 1));
        if before == key {
            return;
        }
        owner.set(l.map(|v| v + 1), key);
        let mut add = |n: ChunkKey| {
            if !touched.contains(&n) {
                touched.push(n);
            }
        };
        add(k);
        let occupancy = (before == 0) != (key == 0);
        // Along each axis: the owner (offset 0) and, on a border voxel, the neighbour whose
        // ring holds it (padded coordinate 0 or s + 1 there).
        let opts = |a: usize| -> ([(i32, u32); 3], usize) {
            let mut v = [(0, l[a] + 1), (0, 0), (0, 0)];
            let mut n = 1;
            if l[a] == 0 {
                v[n] = (-1, s + 1);
                n += 1;
            }
            if l[a] == s - 1 {
                v[n] = (1, 0);
                n += 1;
            }
            (v, n)
        };
        let ((ox, nx), (oy, ny), (oz, nz)) = (opts(0), opts(1), opts(2));
        for &(dz, pz) in &oz[..nz] {
            for &(dy, py) in &oy[..ny] {
                for &(dx, px) in &ox[..nx] {
                    if (dx, dy, dz) == (0, 0, 0) {
                        continue;
                    }
                    let n = [k[0] + dx, k[1] + dy, k[2] + dz];
                    if let Some(c) = self.chunks.get_mut(&n) {
                        c.set([px, py, pz], key);
                        if occupancy {
                            add(n);
                        }
                    }
                }
            }
        }
    }

    /// Inserts a freshly generated chunk whose ring may be stale: voxels of loaded neighbours
    /// edited while `k` was not loaded are copied into its ring. Returns whether the ring's
    /// occupancy changed (then its mesh, made from the generator's ring, must be redone).
    pub fn insert_synced(&mut self, k: ChunkKey, mut c: MaskedChunk) -> bool {
        let s = self.size as i64;
        let mut changed = false;
        let base = k.map(|v| v as i64 * s);
        for z in 0..s + 2 {
            for y in 0..s + 2 {
                for x in 0..s + 2 {
                    let q = [x, y, z];
                    if q.iter().all(|&v| v >= 1 && v <= s) {
                        continue; // interior
                    }
                    let p: [i64; 3] = std::array::from_fn(|a| base[a] + q[a] - 1);
                    let (nk, l) = self.locate(p);
                    let Some(n) = self.chunks.get(&nk) else { continue };
                    let key = n.get(l.map(|v| v + 1));
                    let pad = q.map(|v| v as u32);
                    let old = c.get(pad);
                    if old != key {
                        changed |= (old == 0) != (key == 0);
                        c.set(pad, key);
                    }
                }
            }
        }
        self.chunks.insert(k, c);
        changed
    }

    /// The chunks, by key.
    pub fn into_chunks(self) -> HashMap<ChunkKey, MaskedChunk> {
        self.chunks
    }

    /// The world voxel box (min, max exclusive) of chunk `k`.
    pub fn chunk_box(&self, k: ChunkKey) -> ([i64; 3], [i64; 3]) {
        let s = self.size as i64;
        (k.map(|v| v as i64 * s), k.map(|v| (v as i64 + 1) * s))
    }

    /// Every solid voxel of the loaded chunks (world position, key), chunk by chunk in key order.
    pub fn solid_voxels(&self) -> Vec<([i64; 3], u32)> {
        let mut keys: Vec<ChunkKey> = self.chunks.keys().copied().collect();
        keys.sort();
        let s = self.size;
        let mut out = Vec::new();
        for k in keys {
            let c = &self.chunks[&k];
            let (lo, _) = self.chunk_box(k);
            for z in 0..s {
                for y in 0..s {
                    for x in 0..s {
                        let key = c.get([x + 1, y + 1, z + 1]);
                        if key != 0 {
                            out.push(([lo[0] + x as i64, lo[1] + y as i64, lo[2] + z as i64], key));
                        }
                    }
                }
            }
        }
        out
    }
}

/// What a brush does to the voxels it covers.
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
    /// Applies `brush` to every voxel of `shape` of `size` voxels at `center` (world voxel
    /// coordinates; voxel centres at +0.5: a voxel is covered when its centre lies within
    /// `size` of `center`, Euclidean for a sphere, per axis for a box) in loaded chunks.
    /// Returns the changes (for undo, in a deterministic z, y, x order) and the chunks whose
    /// mesh changed, each once (see [`ChunkStore::set_voxel`]).
    pub fn apply_brush(&mut self, shape: BrushShape, center: [f64; 3], size: f64, brush: Brush) -> (Vec<VoxelChange>, Vec<ChunkKey>) {
        let r = if size.is_finite() { size.max(0.0) } else { 0.0 };
        if !center.iter().all(|c| c.is_finite()) {
            return (Vec::new(), Vec::new());
        }
        let lo = center.map(|c| (c - r - 0.5).floor() as i64);
        let hi = center.map(|c| (c + r - 0.5).ceil() as i64);
        let mut changes = Vec::new();
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    let d = [x as f64 + 0.5 - center[0], y as f64 + 0.5 - center[1], z as f64 + 0.5 - center[2]];
                    if !shape.contains(d, r) {
                        continue;
                    }
                    let p = [x, y, z];
                    let (k, l) = self.locate(p);
                    let Some(c) = self.chunks.get(&k) else { continue };
                    let old = c.get(l.map(|v| v + 1));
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

    /// [`ChunkStore::apply_brush`] with a sphere of `radius`.
    pub fn apply_sphere(&mut self, center: [f64; 3], radius: f64, brush: Brush) -> (Vec<VoxelChange>, Vec<ChunkKey>) {
        self.apply_brush(BrushShape::Sphere, center, radius, brush)
    }

    /// [`ChunkStore::apply_brush`] with an axis-aligned box of half-extent `half` (a box of
    /// `2 half + 1` voxels per side around a voxel centre).
    pub fn apply_box(&mut self, center: [f64; 3], half: f64, brush: Brush) -> (Vec<VoxelChange>, Vec<ChunkKey>) {
        self.apply_brush(BrushShape::Box, center, half, brush)
    }

    /// Sets every `(position, key)`; returns the chunks whose faces changed, each once.
    pub fn apply(&mut self, edits: impl IntoIterator<Item = ([i64; 3], u32)>) -> Vec<ChunkKey> {
        let mut touched: Vec<ChunkKey> = Vec::new();
        for (p, key) in edits {
            self.set_voxel_into(p, key, &mut touched);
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
