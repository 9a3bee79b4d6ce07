//! A procedural terrain as a scene element: the terrain generator's parameters plus the window
//! of chunks the renderer keeps on the GPU around the camera (`render::terrain_stream` streams
//! it). Terrain voxels are z-up integers (`voxel::terrain`); in the y-up world, terrain voxel
//! (x, y, z) covers world `[x, z, -(y+1)] * voxel_size` .. `+ voxel_size` (a rotation, like the
//! `.vox` loader's). The window follows the camera horizontally (chunk steps, with `hysteresis`) and covers a
//! fixed range of chunk layers vertically (`base_chunk ..`).
#![deny(unsafe_code)]
use super::mesh::Aabb;
use super::volume::SceneVolume;
use super::VolumeData;
use crate::voxel::mesh::PaddedChunk;
use crate::voxel::terrain::{TerrainGenerator, TerrainParams};
use glam::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub struct TerrainSource {
    pub params: TerrainParams,
    /// Window size in chunks: [world x (terrain x), world up (terrain z), world z (terrain -y)].
    pub window: [u32; 3],
    /// Lowest chunk layer (terrain z) of the window.
    pub base_chunk: i32,
    /// World size of one voxel.
    pub voxel_size: f64,
    /// Upload budget per frame in bytes (at least one chunk is uploaded per frame). Each
    /// uploaded chunk also costs its region's rebuild (bricks, face lists, neighbours' shells),
    /// so this bounds the frame's streaming work: the default, two 32^3 chunks, keeps a
    /// streaming frame within 2x of a quiet one on lavapipe; real GPUs take MiBs.
    pub budget_bytes: u64,
    /// Chunk generator threads.
    pub threads: usize,
    /// The window moves only when the camera's chunk is more than this many chunks (along x or
    /// z) from the window's centre; then it is re-centred.
    pub hysteresis: u32,
    /// Drawn as meshed chunks (`render::terrain_mesh`: packed quads, GPU culling, one
    /// multi-draw-indirect) instead of the streamed window volume (ray march or cubes).
    pub meshed: bool,
    /// A fixed world (a `.vox` opened with `--mode meshed`) instead of the generator: meshed
    /// only; its window never moves.
    pub world: Option<FixedWorld>,
    /// Chunk LOD of the meshed terrain (`render::terrain_lod`).
    pub lod: TerrainLod,
}

/// Chunk LOD of the meshed terrain: coarser rings of chunks around the window.
#[derive(Clone, Debug, PartialEq)]
pub struct TerrainLod {
    /// Coarser levels beyond the window (0 = off; 3: chunks of 2x, 4x and 8x voxels).
    pub levels: u32,
    /// Voxels from the eye the coarsest ring reaches at least (its width follows from it).
    pub view_distance: u32,
    /// Skirts on every chunk's four sides (hide the seams between levels); off only to show
    /// what they hide.
    pub skirts: bool,
    /// Tints each chunk by its level (a debug view: level 0 unchanged, then red, green, blue).
    pub tint: bool,
}

impl Default for TerrainLod {
    fn default() -> Self {
        Self { levels: 0, view_distance: 4096, skirts: true, tint: false }
    }
}

/// The chunks of a fixed voxel world (terrain coordinates, z up) and the lowest chunk of the
/// window that holds them; window chunks it lacks are air.
#[derive(Clone)]
pub struct FixedWorld {
    pub chunks: std::sync::Arc<std::collections::HashMap<[i32; 3], crate::voxel::mesh::binary::MaskedChunk>>,
    pub min: [i32; 3],
}

impl PartialEq for FixedWorld {
    fn eq(&self, o: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.chunks, &o.chunks) && self.min == o.min
    }
}

impl std::fmt::Debug for FixedWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FixedWorld {{ {} chunks from {:?} }}", self.chunks.len(), self.min)
    }
}

/// Chunk generator / mesher threads: every core but one, which stays for the render thread
/// and the driver (on a CPU-rendered device they compete for the same cores: with all of them
/// meshing, frames after a window shift took 2.5x a quiet one on this 2-core machine, 1.8x with
/// one mesher).
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map(|n| n.get().saturating_sub(1)).unwrap_or(1).max(1)
}

/// The most chunks a meshed terrain's window (ring 0) may hold.
pub const MAX_MESHED_WINDOW_CHUNKS: u64 = 16_384;

impl Default for TerrainSource {
    fn default() -> Self {
        Self { params: TerrainParams::default(), window: [8, 2, 8], base_chunk: 0, voxel_size: 0.25, budget_bytes: 256 << 10, threads: default_threads(), hysteresis: 1, meshed: false, world: None, lod: TerrainLod::default() }
    }
}

impl TerrainSource {
    pub fn chunk_size(&self) -> u32 {
        self.params.chunk_size
    }
    /// Voxel size of the window volume.
    pub fn dims(&self) -> [u32; 3] {
        self.window.map(|w| w * self.chunk_size())
    }
    /// Bytes of one chunk on the GPU (RGBA8).
    pub fn chunk_bytes(&self) -> u64 {
        (self.chunk_size() as u64).pow(3) * 4
    }
    /// Checks the sizes against `max_3d` (the device's maxImageDimension3D) and the volume limits.
    pub fn validate(&self, max_3d: u32) -> Result<(), String> {
        let cs = self.chunk_size();
        if !(8..=256).contains(&cs) || !cs.is_multiple_of(8) {
            return Err(format!("terrain chunk size {cs}: must be a multiple of 8 within 8..=256"));
        }
        if self.window.contains(&0) {
            return Err(format!("terrain window {:?} chunks: every side must be at least 1", self.window));
        }
        let d = self.dims();
        // The meshed terrain's window is a table of chunk slots, not a 3D image.
        if self.meshed {
            let chunks = self.window.iter().map(|&n| n as u64).product::<u64>();
            if chunks > MAX_MESHED_WINDOW_CHUNKS {
                return Err(format!("terrain window {:?} chunks: the meshed terrain's window holds at most {MAX_MESHED_WINDOW_CHUNKS} chunks", self.window));
            }
        }
        let max = max_3d.min(super::volume::MAX_VOLUME_SIDE);
        if !self.meshed && d.iter().any(|&s| s > max) {
            return Err(format!(
                "terrain window {}x{}x{} chunks of {cs} = {}x{}x{} voxels exceeds {max} voxels per side (the device's maxImageDimension3D is {max_3d}, the volume limit {})",
                self.window[0], self.window[1], self.window[2], d[0], d[1], d[2], super::volume::MAX_VOLUME_SIDE
            ));
        }
        if !self.meshed && d.iter().map(|&s| s as u64).product::<u64>() > super::volume::MAX_VOLUME_VOXELS {
            return Err(format!("terrain window {:?} voxels exceeds {} voxels", d, super::volume::MAX_VOLUME_VOXELS));
        }
        if !(self.voxel_size.is_finite() && self.voxel_size > 0.0) {
            return Err(format!("terrain voxel size {}: must be finite and positive", self.voxel_size));
        }
        Ok(())
    }

    /// Terrain coordinates (z up, voxel units) of world point `p`.
    pub fn terrain_point(&self, p: DVec3) -> DVec3 {
        DVec3::new(p.x, -p.z, p.y) / self.voxel_size
    }

    /// Lowest terrain chunk of the window around world point `eye` (the eye's chunk is the
    /// window's centre horizontally; vertically the window starts at `base_chunk`).
    pub fn window_min(&self, eye: DVec3) -> [i32; 3] {
        if let Some(w) = &self.world {
            return w.min;
        }
        let t = self.terrain_point(eye) / self.chunk_size() as f64;
        let c = [t.x.floor(), t.y.floor()].map(|v| v.clamp(-1e9, 1e9) as i32);
        [c[0] - (self.window[0] / 2) as i32, c[1] - (self.window[2] / 2) as i32, self.base_chunk]
    }

    /// Whether terrain chunk `k` lies in the window starting at `min`.
    pub fn in_window(&self, min: [i32; 3], k: [i32; 3]) -> bool {
        let n = [self.window[0], self.window[2], self.window[1]];
        (0..3).all(|i| k[i] >= min[i] && k[i] < min[i] + n[i] as i32)
    }

    /// The window's chunks, in terrain chunk coordinates.
    pub fn window_chunks(&self, min: [i32; 3]) -> Vec<[i32; 3]> {
        let mut v = Vec::new();
        for z in 0..self.window[1] as i32 {
            for y in 0..self.window[2] as i32 {
                for x in 0..self.window[0] as i32 {
                    v.push([min[0] + x, min[1] + y, min[2] + z]);
                }
            }
        }
        v
    }

    /// World position of the corner of volume voxel (0,0,0) for the window at `min`.
    pub fn volume_origin(&self, min: [i32; 3]) -> DVec3 {
        let cs = self.chunk_size() as f64;
        DVec3::new(min[0] as f64 * cs, min[2] as f64 * cs, -((min[1] + self.window[2] as i32) as f64) * cs) * self.voxel_size
    }

    /// Volume voxel offset of terrain chunk `k` in the window at `min` (volume axes x, up, z).
    pub fn chunk_offset(&self, min: [i32; 3], k: [i32; 3]) -> [i32; 3] {
        let cs = self.chunk_size() as i32;
        [(k[0] - min[0]) * cs, (k[2] - min[2]) * cs, (min[1] + self.window[2] as i32 - 1 - k[1]) * cs]
    }

    /// World bounds of the window around `eye`.
    pub fn bounds_around(&self, eye: DVec3) -> Aabb {
        let o = self.volume_origin(self.window_min(eye));
        let d = self.dims();
        Aabb::new(o, o + DVec3::new(d[0] as f64, d[1] as f64, d[2] as f64) * self.voxel_size)
    }

    /// A generated chunk's interior in volume layout (x fastest, then up, then world z), RGBA8.
    pub fn pack_chunk(&self, c: &PaddedChunk, out: &mut Vec<[u8; 4]>) {
        let cs = self.chunk_size();
        out.clear();
        out.reserve((cs as usize).pow(3));
        for lz in 0..cs {
            for ly in 0..cs {
                for lx in 0..cs {
                    // volume (lx, ly, lz) = terrain local (lx, cs-1-lz, ly); +1 for the border.
                    out.push(c.keys[c.index([lx + 1, cs - lz, ly + 1])].to_le_bytes());
                }
            }
        }
    }

    /// The whole window at `min` generated on this thread, as an ordinary scene volume (the
    /// non-streamed reference of what the stream converges to).
    pub fn window_volume(&self, min: [i32; 3]) -> SceneVolume {
        let gen = TerrainGenerator::new(self.params.clone());
        let d = self.dims();
        let cs = self.chunk_size() as usize;
        let mut data = vec![[0u8; 4]; d.iter().map(|&s| s as usize).product()];
        let mut buf = Vec::new();
        for k in self.window_chunks(min) {
            self.pack_chunk(&gen.generate(k), &mut buf);
            let o = self.chunk_offset(min, k).map(|v| v as usize);
            for z in 0..cs {
                for y in 0..cs {
                    let dst = o[0] + d[0] as usize * (o[1] + y + d[1] as usize * (o[2] + z));
                    let src = cs * (y + cs * z);
                    data[dst..dst + cs].copy_from_slice(&buf[src..src + cs]);
                }
            }
        }
        SceneVolume {
            name: "terrain".into(),
            dims: d,
            origin: self.volume_origin(min),
            voxel_size: DVec3::splat(self.voxel_size),
            data: VolumeData::Color(data),
            value_range: (0.0, 1.0),
            rotation: glam::DMat3::IDENTITY,
        }
    }
}

/// A `.vox` file as a meshed, editable world (`voxen view model.vox --mode meshed`): its
/// models placed at their file coordinates (`voxel::io::vox_world`) in chunks of 32, a window of
/// those chunks plus one chunk of air around them (above, not below), voxels of 0.1 m, and a
/// camera looking at the middle from above one corner.
pub fn vox_world_scene(path: &std::path::Path) -> Result<super::Scene, crate::voxel::io::IoError> {
    use crate::voxel::io::{vox_world, IoError};
    const CHUNK: u32 = 32;
    let world = vox_world::load_world(path)?;
    let store = world.to_store(CHUNK).ok_or_else(|| IoError::other(path, "chunk size"))?;
    let keys: Vec<[i32; 3]> = store.keys().copied().collect();
    if keys.is_empty() {
        return Err(IoError::other(path, "the file has no models"));
    }
    let lo: [i32; 3] = std::array::from_fn(|a| keys.iter().map(|k| k[a]).min().unwrap_or(0) - (a < 2) as i32);
    let hi: [i32; 3] = std::array::from_fn(|a| keys.iter().map(|k| k[a]).max().unwrap_or(0) + 1);
    let n = [0, 1, 2].map(|a| (hi[a] - lo[a] + 1) as u32);
    let chunks = store.into_chunks();
    let mut t = TerrainSource {
        params: TerrainParams { chunk_size: CHUNK, ..Default::default() },
        window: [n[0], n[2], n[1]],
        base_chunk: lo[2],
        voxel_size: 0.1,
        meshed: true,
        hysteresis: u32::MAX / 2,
        world: Some(FixedWorld { chunks: std::sync::Arc::new(chunks), min: lo }),
        ..Default::default()
    };
    t.budget_bytes = t.budget_bytes.max(1 << 20);
    t.validate(u32::MAX).map_err(|e| IoError::other(path, e))?;
    // Camera: the middle of the models' chunks, seen from above the low corner.
    let klo: [f64; 3] = std::array::from_fn(|a| keys.iter().map(|k| k[a]).min().unwrap_or(0) as f64);
    let khi: [f64; 3] = std::array::from_fn(|a| keys.iter().map(|k| k[a]).max().unwrap_or(0) as f64 + 1.0);
    let cs = CHUNK as f64 * t.voxel_size;
    let mid = [0, 1, 2].map(|a| (klo[a] + khi[a]) * 0.5 * cs);
    let span = (0..3).map(|a| (khi[a] - klo[a]) * cs).fold(0.0, f64::max);
    let to_world = |p: [f64; 3]| DVec3::new(p[0], p[2], -p[1]);
    let target = to_world(mid);
    let eye = to_world([mid[0] - span * 0.9, mid[1] - span * 0.9, mid[2] + span * 0.8]);
    let mut s = super::Scene::new(path.file_stem().map(|n| n.to_string_lossy().to_string()).unwrap_or_else(|| "vox".into()));
    let mut cam = super::Camera::look_at("main", eye, target, 60f32.to_radians());
    cam.speed = (span as f32 * 0.3).max(2.0);
    s.cameras.push(cam);
    s.terrain = Some(t);
    s.add_default_lighting_and_camera();
    Ok(s)
}

/// The `terrain` scene: the default terrain source, a sun and a camera above the ground.
pub fn terrain_scene() -> super::Scene {
    let mut s = super::Scene::new("terrain");
    let t = TerrainSource::default();
    let h = t.params.base_height * t.voxel_size;
    let mut cam = super::Camera::look_at("main", DVec3::new(0.0, h + 14.0, 0.0), DVec3::new(0.0, h - 4.0, -22.0), 60f32.to_radians());
    cam.speed = 8.0;
    s.cameras.push(cam);
    s.terrain = Some(t);
    s.add_default_lighting_and_camera();
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_mapping_is_consistent_with_the_world_placement() {
        let t = TerrainSource { window: [4, 2, 4], ..Default::default() };
        let min = t.window_min(DVec3::new(10.0, 3.0, -20.0));
        assert_eq!(min[2], 0);
        // Terrain voxel (x, y, z) sits at world (x, z, -(y+1)) * s.
        let k = [min[0] + 1, min[1] + 2, 1];
        let o = t.chunk_offset(min, k);
        let cs = t.chunk_size() as f64;
        let world = t.volume_origin(min) + DVec3::new(o[0] as f64, o[1] as f64, o[2] as f64) * t.voxel_size;
        // Volume chunk corner = terrain chunk's (x min, z min, y max).
        let expect = DVec3::new(k[0] as f64 * cs, k[2] as f64 * cs, -((k[1] + 1) as f64 * cs)) * t.voxel_size;
        assert!((world - expect).length() < 1e-9, "{world} vs {expect}");
        assert!(t.in_window(min, k) && !t.in_window(min, [min[0] - 1, min[1], 0]));
        assert_eq!(t.window_chunks(min).len(), 32);
        let e = TerrainSource { window: [64, 2, 8], ..Default::default() }.validate(4096).expect_err("too wide");
        assert!(e.contains("64x2x8") && e.contains("maxImageDimension3D"), "{e}");
        assert!(TerrainSource::default().validate(256).is_ok());
        assert!(TerrainSource::default().validate(128).is_err());
    }
}
