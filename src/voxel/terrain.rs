//! Procedural terrain: a fractal (fBm Perlin) height field plus 3-D Perlin caves, deterministic
//! for a given seed. World voxel coordinates are integers with z up; chunks are `size`³ cubes
//! (default 32) addressed by chunk coordinates. Each chunk is produced with a one-voxel border
//! (sampled from the same functions) so it can be meshed without its neighbours.

use noise::{Fbm, MultiFractal, NoiseFn, Perlin};

use super::bricks::BrickMap;
use super::mesh::PaddedChunk;
use super::storage::{Voxel, VoxelWrite};

#[derive(Clone, Debug, PartialEq)]
pub struct TerrainParams {
    pub seed: u32,
    pub chunk_size: u32,
    /// Mean ground height (voxels).
    pub base_height: f64,
    /// Height variation (voxels).
    pub amplitude: f64,
    /// Horizontal frequency of the height field (1/voxels).
    pub frequency: f64,
    pub octaves: usize,
    /// Frequency of the cave noise (1/voxels); 0 disables caves.
    pub cave_frequency: f64,
    /// Voxels with |cave noise| below this are carved out.
    pub cave_threshold: f64,
}

impl Default for TerrainParams {
    fn default() -> Self {
        Self {
            seed: 1,
            chunk_size: 32,
            base_height: 24.0,
            amplitude: 20.0,
            frequency: 0.01,
            octaves: 4,
            cave_frequency: 0.045,
            cave_threshold: 0.08,
        }
    }
}

pub const GRASS: [u8; 4] = [76, 160, 60, 255];
pub const DIRT: [u8; 4] = [120, 85, 55, 255];
pub const STONE: [u8; 4] = [128, 128, 132, 255];

pub struct TerrainGenerator {
    pub params: TerrainParams,
    height: Fbm<Perlin>,
    caves: Perlin,
}

impl TerrainGenerator {
    pub fn new(params: TerrainParams) -> Self {
        let height = Fbm::<Perlin>::new(params.seed).set_octaves(params.octaves.clamp(1, 16)).set_frequency(params.frequency);
        let caves = Perlin::new(params.seed.wrapping_add(0x9E37));
        Self { params, height, caves }
    }
    /// Ground height at world column (x, y).
    pub fn height_at(&self, x: i64, y: i64) -> f64 {
        self.params.base_height + self.params.amplitude * self.height.get([x as f64, y as f64])
    }
    /// Material of world voxel `p` (`None` = air). `h` is the column height.
    fn material(&self, p: [i64; 3], h: f64) -> Option<[u8; 4]> {
        self.material_cell(p, h, 0, true)
    }
    /// Material of the cell sampled at world voxel `p` that reaches `half` voxels above it (a
    /// coarse LOD cell: its top layer is grass when the surface lies within it); `caves`: carve
    /// the caves (they never reach the surface, so coarse levels leave them out).
    fn material_cell(&self, p: [i64; 3], h: f64, half: i64, caves: bool) -> Option<[u8; 4]> {
        let z = p[2] as f64;
        let top = z + half as f64;
        if z >= h {
            return None;
        }
        if caves && self.params.cave_frequency > 0.0 && top < h - 3.0 {
            let f = self.params.cave_frequency;
            let n = self.caves.get([p[0] as f64 * f, p[1] as f64 * f, z * f * 1.5]);
            if n.abs() < self.params.cave_threshold {
                return None;
            }
        }
        // grass on the top solid cell (the next cell up, a step of 2 half or 1 voxel, is air)
        let next = z + (2 * half).max(1) as f64;
        Some(if next >= h { GRASS } else if top >= h - 4.0 { DIRT } else { STONE })
    }
    pub fn voxel(&self, p: [i64; 3]) -> Option<[u8; 4]> {
        self.material(p, self.height_at(p[0], p[1]))
    }
    /// Generates chunk `c` with a one-voxel border.
    pub fn generate(&self, c: [i32; 3]) -> PaddedChunk {
        self.generate_level(c, 0)
    }
    /// Generates chunk `c` of LOD `level` with a one-cell border: `chunk_size`³ cells of
    /// 2^level voxels, each point-sampled at its centre (its colour is that of the layer its
    /// top reaches), so level 0 is the voxels themselves. Coarser levels have no caves: the
    /// caves never open to the surface, so they are only faces nobody sees from afar.
    pub fn generate_level(&self, c: [i32; 3], level: u32) -> PaddedChunk {
        let s = self.params.chunk_size;
        let k = 1i64 << level.min(20);
        let half = k / 2;
        let mut chunk = PaddedChunk::new([s; 3]);
        let o = c.map(|v| v as i64 * s as i64 - 1);
        let d = chunk.padded_dims();
        let at = |a: usize, i: u32| (o[a] + i as i64) * k + half;
        let mut heights = vec![0f64; (d[0] * d[1]) as usize];
        for y in 0..d[1] {
            for x in 0..d[0] {
                heights[(x + d[0] * y) as usize] = self.height_at(at(0, x), at(1, y));
            }
        }
        let hmax = heights.iter().fold(f64::MIN, |b, &h| b.max(h));
        if (at(2, 0) as f64) >= hmax {
            return chunk; // all air
        }
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    let h = heights[(x + d[0] * y) as usize];
                    if let Some(m) = self.material_cell([at(0, x), at(1, y), at(2, z)], h, half, level == 0) {
                        let i = chunk.index([x, y, z]);
                        chunk.keys[i] = u32::from_le_bytes(m);
                    }
                }
            }
        }
        chunk
    }
    /// Interior of a generated chunk as bricks (chunk-local coordinates).
    pub fn chunk_bricks(chunk: &PaddedChunk) -> BrickMap {
        let mut m = BrickMap::new(chunk.size);
        for z in 0..chunk.size[2] {
            for y in 0..chunk.size[1] {
                for x in 0..chunk.size[0] {
                    let k = chunk.keys[chunk.index([x + 1, y + 1, z + 1])];
                    if k != 0 {
                        m.set([x, y, z], Voxel::from_rgba(k.to_le_bytes()));
                    }
                }
            }
        }
        m
    }
}
