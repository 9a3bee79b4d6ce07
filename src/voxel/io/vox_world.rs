//! A voxel world (the loaded chunks of a [`ChunkStore`], terrain coordinates, z up) as a
//! MagicaVoxel `.vox` with several models, and back.
//!
//! - **Models.** A `.vox` model is at most 256 voxels per side, so the world is cut into tiles of
//!   `floor(256 / chunk side)` chunks per side (from the lowest loaded chunk; 8 chunks of 32 = 256
//!   by default). A
//!   tile whose loaded chunks fill their bounding box becomes one model of that box; otherwise
//!   each loaded chunk of the tile is its own model. So the model boxes cover exactly the loaded
//!   chunks (air included): a model's box says "this region is saved", its voxels what is solid
//!   there. Each model is placed by a transform node (`_t` = box min + floor(size / 2), the
//!   MagicaVoxel convention `vox::VoxScene::world_voxels` reads) under one group: the file's
//!   voxel coordinates are the world's terrain coordinates, z up like MagicaVoxel's.
//! - **Colours.** A voxel's key is its RGBA8 colour. A `.vox` palette holds 255 colours (index
//!   0..254; dot_vox writes index + 1). Up to 255 distinct colours round-trip exactly. Beyond
//!   that the 255 most frequent colours (ties: lower key) are kept and every other colour is
//!   quantised to its nearest kept colour (squared RGBA distance); [`SaveReport`] says how many
//!   colours and voxels were quantised, so the caller can tell the user. Saving never fails
//!   on colours.
//! - **Loading** ([`LoadedWorld`]) reads every instance's box and voxels (rotations honoured).
//!   [`LoadedWorld::changes`] gives the edits that make a store equal to the file inside the
//!   boxes (within the store's loaded chunks; voxels elsewhere are counted, not applied);
//!   [`LoadedWorld::to_store`] builds a fresh store of exactly the boxes' chunks. A palette
//!   colour of all zeros (air's key) loads as opaque black.
#![deny(unsafe_code)]
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use super::vox::{load_vox, save_vox_scene, VoxInstance, VoxModel, VoxScene, MAX_MODEL_SIDE};
use super::IoError;
use crate::voxel::chunk_store::{ChunkKey, ChunkStore};
use crate::voxel::mesh::binary::MaskedChunk;

/// Colours a `.vox` palette can hold (indices 0..=254).
pub const MAX_COLOURS: usize = 255;

/// What a save wrote.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SaveReport {
    pub models: usize,
    pub voxels: usize,
    /// Distinct colours in the world.
    pub colours: usize,
    /// Colours beyond the palette (mapped to their nearest kept colour) and their voxels.
    pub quantised_colours: usize,
    pub quantised_voxels: usize,
}

impl std::fmt::Display for SaveReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} voxels in {} models, {} colours", self.voxels, self.models, self.colours)?;
        if self.quantised_colours > 0 {
            write!(f, " ({} colours beyond the 255 of a .vox palette quantised to the nearest kept colour: {} voxels changed colour)", self.quantised_colours, self.quantised_voxels)?;
        }
        Ok(())
    }
}

/// The world of `store` as a `.vox` scene (models of at most `max_side` voxels per side,
/// `max_side` ≤ 256; tiles of whole chunks, so at least one chunk).
pub fn world_to_vox(store: &ChunkStore, max_side: u32) -> (VoxScene, SaveReport) {
    let cs = store.chunk_size();
    let tile = (max_side.min(MAX_MODEL_SIDE) / cs).max(1) as i32;
    // Palette: the most frequent colours first.
    let solid = store.solid_voxels();
    let mut freq: HashMap<u32, usize> = HashMap::new();
    for &(_, k) in &solid {
        *freq.entry(k).or_default() += 1;
    }
    let mut by_count: Vec<(u32, usize)> = freq.iter().map(|(&k, &n)| (k, n)).collect();
    by_count.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let kept: Vec<u32> = by_count.iter().take(MAX_COLOURS).map(|c| c.0).collect();
    let mut index: HashMap<u32, u8> = kept.iter().enumerate().map(|(i, &k)| (k, i as u8)).collect();
    let mut report = SaveReport { colours: by_count.len(), voxels: solid.len(), ..Default::default() };
    for &(k, n) in by_count.iter().skip(MAX_COLOURS) {
        let c = k.to_le_bytes();
        let dist = |q: u32| q.to_le_bytes().iter().zip(c).map(|(&a, b)| (a as i32 - b as i32).pow(2)).sum::<i32>();
        let best = (0..kept.len()).min_by_key(|&i| (dist(kept[i]), i)).unwrap_or(0);
        index.insert(k, best as u8);
        report.quantised_colours += 1;
        report.quantised_voxels += n;
    }
    let mut palette: Vec<[u8; 4]> = kept.iter().map(|k| k.to_le_bytes()).collect();
    palette.resize(256, [0, 0, 0, 255]);
    // Tiles of chunks from the lowest loaded chunk, in key order.
    let mut tiles: BTreeMap<ChunkKey, Vec<ChunkKey>> = BTreeMap::new();
    let mut chunks: Vec<ChunkKey> = store.keys().copied().collect();
    chunks.sort();
    let origin: ChunkKey = std::array::from_fn(|a| chunks.iter().map(|k| k[a]).min().unwrap_or(0));
    for k in chunks {
        tiles.entry(std::array::from_fn(|a| (k[a] - origin[a]).div_euclid(tile))).or_default().push(k);
    }
    let mut boxes: Vec<(ChunkKey, ChunkKey)> = Vec::new(); // chunk ranges (min, max inclusive)
    for list in tiles.values() {
        let lo: ChunkKey = std::array::from_fn(|a| list.iter().map(|k| k[a]).min().unwrap_or(0));
        let hi: ChunkKey = std::array::from_fn(|a| list.iter().map(|k| k[a]).max().unwrap_or(0));
        let volume: i64 = (0..3).map(|a| (hi[a] - lo[a] + 1) as i64).product();
        if volume == list.len() as i64 {
            boxes.push((lo, hi));
        } else {
            boxes.extend(list.iter().map(|&k| (k, k)));
        }
    }
    let mut scene = VoxScene { models: Vec::new(), palette, materials: Vec::new(), instances: Vec::new() };
    let s = cs as i64;
    for (clo, chi) in boxes {
        let lo = clo.map(|c| c as i64 * s);
        let size: [u32; 3] = std::array::from_fn(|a| ((chi[a] - clo[a] + 1) as u32) * cs);
        let mut voxels = Vec::new();
        for z in 0..size[2] {
            for y in 0..size[1] {
                for x in 0..size[0] {
                    let key = store.voxel([lo[0] + x as i64, lo[1] + y as i64, lo[2] + z as i64]);
                    if key != 0 {
                        voxels.push([x as u8, y as u8, z as u8, index.get(&key).copied().unwrap_or(0)]);
                    }
                }
            }
        }
        scene.instances.push(VoxInstance {
            model: scene.models.len(),
            translation: std::array::from_fn(|a| (lo[a] + (size[a] / 2) as i64) as i32),
            rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
        });
        scene.models.push(VoxModel { size, voxels });
    }
    report.models = scene.models.len();
    (scene, report)
}

/// Saves the loaded chunks of `store` to `path` (see the module notes).
pub fn save_world(path: &Path, store: &ChunkStore) -> Result<SaveReport, IoError> {
    let (scene, report) = world_to_vox(store, MAX_MODEL_SIDE);
    save_vox_scene(path, &scene)?;
    Ok(report)
}

/// A `.vox` file's voxels in world terrain coordinates, and the boxes its models cover.
#[derive(Clone, Debug, Default)]
pub struct LoadedWorld {
    /// (min, max exclusive) of each instance's box.
    pub regions: Vec<([i64; 3], [i64; 3])>,
    /// Every solid voxel (later instances win where they overlap).
    pub voxels: HashMap<[i64; 3], u32>,
}

impl LoadedWorld {
    pub fn from_scene(scene: &VoxScene) -> Self {
        let key = |i: u8| match u32::from_le_bytes(scene.palette.get(i as usize).copied().unwrap_or([0, 0, 0, 255])) {
            0 => u32::from_le_bytes([0, 0, 0, 255]),
            k => k,
        };
        let mut voxels = HashMap::new();
        for (p, i) in scene.world_voxels() {
            voxels.insert(p.map(|c| c as i64), key(i));
        }
        let mut regions = Vec::new();
        for inst in &scene.instances {
            let Some(m) = scene.models.get(inst.model) else { continue };
            let r = inst.rotation;
            let rs: [i64; 3] = std::array::from_fn(|i| (0..3).map(|j| r[i][j] as i64 * m.size[j] as i64).sum::<i64>().abs());
            let lo: [i64; 3] = std::array::from_fn(|a| (2 * inst.translation[a] as i64 + 1 - rs[a]).div_euclid(2));
            regions.push((lo, std::array::from_fn(|a| lo[a] + rs[a])));
        }
        Self { regions, voxels }
    }

    /// The edits `(voxel, key)` that make `store` equal to this world inside its regions (the
    /// file's voxel or air), within the store's loaded chunks and only where they differ; and
    /// how many of the file's solid voxels lie outside the loaded chunks (not applied).
    pub fn changes(&self, store: &ChunkStore) -> (Vec<([i64; 3], u32)>, usize) {
        // (Overlapping regions list a voxel twice, with the same key: harmless.)
        let mut out = Vec::new();
        for &(lo, hi) in &self.regions {
            for z in lo[2]..hi[2] {
                for y in lo[1]..hi[1] {
                    for x in lo[0]..hi[0] {
                        let p = [x, y, z];
                        if store.get(store.locate(p).0).is_none() {
                            continue;
                        }
                        let want = self.voxels.get(&p).copied().unwrap_or(0);
                        if store.voxel(p) != want {
                            out.push((p, want));
                        }
                    }
                }
            }
        }
        let outside = self.voxels.keys().filter(|p| store.get(store.locate(**p).0).is_none()).count();
        (out, outside)
    }

    /// A fresh store (chunk side `chunk_size`) of every chunk the regions touch, holding
    /// exactly this world (rings included). `None` for a chunk size the store refuses.
    pub fn to_store(&self, chunk_size: u32) -> Option<ChunkStore> {
        let mut st = ChunkStore::new(chunk_size)?;
        let s = chunk_size as i64;
        for &(lo, hi) in &self.regions {
            if (0..3).any(|a| hi[a] <= lo[a]) {
                continue;
            }
            let (clo, chi) = (lo.map(|c| c.div_euclid(s) as i32), hi.map(|c| (c - 1).div_euclid(s) as i32));
            for z in clo[2]..=chi[2] {
                for y in clo[1]..=chi[1] {
                    for x in clo[0]..=chi[0] {
                        if st.get([x, y, z]).is_none() {
                            st.insert([x, y, z], MaskedChunk::new([chunk_size; 3])?);
                        }
                    }
                }
            }
        }
        let mut voxels: Vec<([i64; 3], u32)> = self.voxels.iter().map(|(&p, &k)| (p, k)).collect();
        voxels.sort();
        st.apply(voxels);
        Some(st)
    }
}

/// Loads a `.vox` file as a world (errors name the file and what is wrong).
pub fn load_world(path: &Path) -> Result<LoadedWorld, IoError> {
    Ok(LoadedWorld::from_scene(&load_vox(path)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::voxel::chunk_store::{generate_masked, Brush};
    use crate::voxel::terrain::{TerrainGenerator, TerrainParams};

    fn terrain(keys: &[ChunkKey]) -> ChunkStore {
        let gen = TerrainGenerator::new(TerrainParams { chunk_size: 16, base_height: 14.0, amplitude: 6.0, ..Default::default() });
        let mut st = ChunkStore::new(16).unwrap();
        for &k in keys {
            st.insert(k, generate_masked(&gen, k).unwrap());
        }
        st
    }

    fn grid(x: std::ops::Range<i32>, y: std::ops::Range<i32>, z: std::ops::Range<i32>) -> Vec<ChunkKey> {
        let mut v = Vec::new();
        for z in z {
            for y in y.clone() {
                for x in x.clone() {
                    v.push([x, y, z]);
                }
            }
        }
        v
    }

    fn temp(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("voxen-vox-world-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d.join(name)
    }

    /// Every voxel of every chunk of `a` equals `b`'s, and they hold the same chunks.
    fn assert_same_world(a: &ChunkStore, b: &ChunkStore) {
        let mut ka: Vec<_> = a.keys().copied().collect();
        let mut kb: Vec<_> = b.keys().copied().collect();
        ka.sort();
        kb.sort();
        assert_eq!(ka, kb, "the same chunks");
        assert_eq!(a.solid_voxels(), b.solid_voxels(), "every voxel and colour");
    }

    #[test]
    fn save_then_load_round_trips_every_voxel_and_colour() {
        // 3x2x2 chunks of 16 with negative coordinates, edited and painted in a few colours.
        let mut st = terrain(&grid(-2..1, -1..1, 0..2));
        st.apply_box([-8.5, 0.5, 12.5], 5.0, Brush::Remove);
        st.apply_sphere([-20.0, -6.0, 14.0], 4.0, Brush::Add(0xFF10_20F0));
        st.apply_box([0.5, -0.5, 10.5], 6.0, Brush::Paint(0x8040_2010));
        let path = temp("round_trip.vox");
        let report = save_world(&path, &st).unwrap();
        assert_eq!(report.models, 1, "12 chunks of 16 fit one 256 tile");
        assert!(report.colours >= 5 && report.quantised_colours == 0, "{report}");
        let world = load_world(&path).unwrap();
        assert_eq!(world.regions, vec![([-32, -16, 0], [16, 16, 32])]);
        assert_same_world(&world.to_store(16).unwrap(), &st);
        // Loading the file into a changed store gives back exactly the saved world.
        let saved = st.solid_voxels();
        st.apply_sphere([-10.0, -3.0, 12.0], 7.0, Brush::Remove);
        st.apply_box([5.5, 5.5, 20.5], 3.0, Brush::Add(0xFF00_FF00));
        let (changes, outside) = world.changes(&st);
        assert!(!changes.is_empty() && outside == 0);
        st.apply(changes);
        assert_eq!(st.solid_voxels(), saved);
        assert!(world.changes(&st).0.is_empty(), "nothing left to change");
    }

    #[test]
    fn small_tiles_split_the_world_into_models_and_gaps_become_per_chunk_models() {
        // Tiles of 2 chunks (32 voxels); chunk (1, 1, 0) missing, so tile (0, 0, 0) has 7 of 8.
        let keys: Vec<ChunkKey> = grid(0..4, 0..2, 0..2).into_iter().filter(|k| *k != [1, 1, 0]).collect();
        let st = terrain(&keys);
        let (scene, report) = world_to_vox(&st, 32);
        // tile (0,0,0): 7 single-chunk models; tile (1,0,0): one 32^3 model.
        assert_eq!(report.models, 8, "{report}");
        assert!(scene.models.iter().all(|m| m.size.iter().all(|&s| s <= 32)));
        let path = temp("tiles.vox");
        crate::voxel::io::vox::save_vox_scene(&path, &scene).unwrap();
        let world = load_world(&path).unwrap();
        assert_eq!(world.regions.len(), 8);
        assert_same_world(&world.to_store(16).unwrap(), &st);
        // A full-size tiling of the same world: the 7-chunk tile is split, as at 32.
        let (_, full) = world_to_vox(&st, 256);
        assert_eq!(full.models, 15, "15 chunks, one tile with a hole: one model per chunk");
    }

    #[test]
    fn more_than_255_colours_keep_the_most_frequent_and_quantise_the_rest() {
        let mut st = ChunkStore::new(16).unwrap();
        st.insert([0, 0, 0], MaskedChunk::new([16; 3]).unwrap());
        // 300 colours: colour i (grey level i / 300, red marks) on 300 - i voxels... keep it
        // simple: colour i on i + 1 voxels, so colours 45..299 are the 255 most frequent.
        let mut edits = Vec::new();
        let mut n = 0i64;
        let colour = |i: u32| u32::from_le_bytes([(i % 256) as u8, (i * 7 % 256) as u8, (i / 2) as u8, 255]);
        for i in 0..300u32 {
            for _ in 0..=i.min(12) {
                edits.push(([n % 16, (n / 16) % 16, n / 256], colour(i)));
                n += 1;
            }
        }
        // frequencies saturate at 13 voxels for i >= 12: the 255 kept are the 13-voxel colours
        // with the lowest keys.
        st.apply(edits);
        let (scene, report) = world_to_vox(&st, 256);
        assert_eq!(report.colours, 300);
        assert_eq!(report.quantised_colours, 45, "{report}");
        assert!(report.to_string().contains("quantised"));
        let world = LoadedWorld::from_scene(&scene);
        let kept: std::collections::HashSet<u32> = scene.palette[..255].iter().map(|c| u32::from_le_bytes(*c)).collect();
        let mut exact = 0;
        let mut moved = 0;
        for (p, k) in st.solid_voxels() {
            let got = world.voxels[&p];
            assert!(kept.contains(&got));
            if kept.contains(&k) {
                assert_eq!(got, k, "a kept colour is exact");
                exact += 1;
            } else {
                // the nearest kept colour
                let d = |q: u32| q.to_le_bytes().iter().zip(k.to_le_bytes()).map(|(&a, b)| (a as i32 - b as i32).pow(2)).sum::<i32>();
                assert_eq!(d(got), kept.iter().map(|&q| d(q)).min().unwrap());
                moved += 1;
            }
        }
        assert_eq!(moved, report.quantised_voxels);
        assert!(exact > 0);
    }

    #[test]
    fn bad_paths_name_the_file_and_the_reason() {
        let st = terrain(&[[0, 0, 0]]);
        let bad = std::path::Path::new("/nonexistent-voxen-dir/world.vox");
        let e = save_world(bad, &st).unwrap_err().to_string();
        assert!(e.contains("/nonexistent-voxen-dir/world.vox") && e.to_lowercase().contains("no such file"), "{e}");
        let e = load_world(bad).unwrap_err().to_string();
        assert!(e.contains("/nonexistent-voxen-dir/world.vox") && e.to_lowercase().contains("no such file"), "{e}");
        let junk = temp("junk.vox");
        std::fs::write(&junk, b"not a vox file").unwrap();
        let e = load_world(&junk).unwrap_err().to_string();
        assert!(e.contains("junk.vox") && e.contains("MagicaVoxel"), "{e}");
    }
}
