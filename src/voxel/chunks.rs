//! Asynchronous chunk manager: terrain chunks are generated (and optionally meshed) on worker
//! threads; the caller requests chunks around a point, polls finished ones and evicts far ones
//! without ever blocking. Results for chunks evicted while in flight are dropped on arrival.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::{unbounded, Receiver, Sender};

use super::mesh::{cubes, greedy, surface_nets, Method, Mesh, PaddedChunk};
use super::terrain::TerrainGenerator;

/// A finished chunk.
pub struct ChunkData {
    pub coord: [i32; 3],
    pub voxels: PaddedChunk,
    /// Mesh in chunk-local voxel units (when the manager was created with a method).
    pub mesh: Option<Mesh>,
    pub solid_voxels: usize,
}

pub struct ChunkManager {
    jobs: Option<Sender<[i32; 3]>>,
    results: Receiver<ChunkData>,
    workers: Vec<JoinHandle<()>>,
    pending: HashSet<[i32; 3]>,
    loaded: HashMap<[i32; 3], ChunkData>,
    chunk_size: u32,
}

impl ChunkManager {
    /// Starts `threads` workers (≥ 1). `mesh` selects the mesher run on the workers.
    pub fn new(generator: TerrainGenerator, threads: usize, mesh: Option<Method>) -> std::io::Result<Self> {
        let chunk_size = generator.params.chunk_size;
        let gen = Arc::new(generator);
        let (jtx, jrx) = unbounded::<[i32; 3]>();
        let (rtx, rrx) = unbounded::<ChunkData>();
        let mut workers = Vec::new();
        for i in 0..threads.max(1) {
            let (jrx, rtx, gen) = (jrx.clone(), rtx.clone(), gen.clone());
            workers.push(std::thread::Builder::new().name(format!("voxen-chunk-{i}")).spawn(move || {
                while let Ok(c) = jrx.recv() {
                    let voxels = gen.generate(c);
                    let solid_voxels = count_interior(&voxels);
                    let mesh = mesh.filter(|_| solid_voxels > 0).map(|m| match m {
                        Method::Cubes => cubes::mesh_cubes(&voxels),
                        Method::Greedy => greedy::mesh_greedy(&voxels),
                        Method::SurfaceNets => surface_nets::mesh_occupancy(&voxels),
                    });
                    if rtx.send(ChunkData { coord: c, voxels, mesh, solid_voxels }).is_err() {
                        break;
                    }
                }
            })?);
        }
        Ok(Self { jobs: Some(jtx), results: rrx, workers, pending: HashSet::new(), loaded: HashMap::new(), chunk_size })
    }

    pub fn chunk_of(&self, p: [f32; 3]) -> [i32; 3] {
        p.map(|c| (c / self.chunk_size as f32).floor() as i32)
    }

    /// Queues every chunk within `radius` chunks (Euclidean, in chunk units) of world point
    /// `center` that is neither loaded nor pending, nearest first. Returns how many were queued.
    pub fn request_around(&mut self, center: [f32; 3], radius: i32) -> usize {
        let c = self.chunk_of(center);
        let mut want = Vec::new();
        for dz in -radius..=radius {
            for dy in -radius..=radius {
                for dx in -radius..=radius {
                    let d2 = dx * dx + dy * dy + dz * dz;
                    if d2 <= radius * radius {
                        let k = [c[0] + dx, c[1] + dy, c[2] + dz];
                        if !self.loaded.contains_key(&k) && !self.pending.contains(&k) {
                            want.push((d2, k));
                        }
                    }
                }
            }
        }
        want.sort();
        let Some(tx) = &self.jobs else { return 0 };
        let mut n = 0;
        for (_, k) in want {
            if tx.send(k).is_ok() {
                self.pending.insert(k);
                n += 1;
            }
        }
        n
    }

    /// Moves finished chunks into the loaded set (non-blocking); returns their coordinates.
    pub fn poll(&mut self) -> Vec<[i32; 3]> {
        let mut done = Vec::new();
        while let Ok(c) = self.results.try_recv() {
            if self.pending.remove(&c.coord) {
                done.push(c.coord);
                self.loaded.insert(c.coord, c);
            }
        }
        done
    }

    /// Drops loaded and pending chunks farther than `radius` chunks from `center`.
    pub fn evict_far(&mut self, center: [f32; 3], radius: i32) -> Vec<[i32; 3]> {
        let c = self.chunk_of(center);
        let far = |k: &[i32; 3]| {
            let d = [k[0] - c[0], k[1] - c[1], k[2] - c[2]];
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > radius * radius
        };
        let gone: Vec<[i32; 3]> = self.loaded.keys().filter(|k| far(k)).copied().collect();
        for k in &gone {
            self.loaded.remove(k);
        }
        self.pending.retain(|k| !far(k));
        gone
    }

    /// Queues the chunks of `chunks` (in that order) that are neither loaded nor pending;
    /// returns how many were queued.
    pub fn request_list(&mut self, chunks: &[[i32; 3]]) -> usize {
        let Some(tx) = &self.jobs else { return 0 };
        let mut n = 0;
        for &k in chunks {
            if !self.loaded.contains_key(&k) && !self.pending.contains(&k) && tx.send(k).is_ok() {
                self.pending.insert(k);
                n += 1;
            }
        }
        n
    }

    /// Drops loaded and pending chunks for which `keep` is false; returns the dropped loaded ones.
    pub fn evict_unless(&mut self, keep: impl Fn(&[i32; 3]) -> bool) -> Vec<[i32; 3]> {
        let gone: Vec<[i32; 3]> = self.loaded.keys().filter(|k| !keep(k)).copied().collect();
        for k in &gone {
            self.loaded.remove(k);
        }
        self.pending.retain(|k| keep(k));
        gone
    }

    pub fn get(&self, c: [i32; 3]) -> Option<&ChunkData> {
        self.loaded.get(&c)
    }
    pub fn loaded(&self) -> impl Iterator<Item = &ChunkData> {
        self.loaded.values()
    }
    pub fn loaded_count(&self) -> usize {
        self.loaded.len()
    }
    pub fn pending_count(&self) -> usize {
        self.pending.len()
    }
}

impl Drop for ChunkManager {
    fn drop(&mut self) {
        self.jobs = None; // closes the queue; workers finish their current chunk and exit
        while self.results.try_recv().is_ok() {}
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

fn count_interior(c: &PaddedChunk) -> usize {
    let mut n = 0;
    for z in 1..=c.size[2] {
        for y in 1..=c.size[1] {
            for x in 1..=c.size[0] {
                n += (c.keys[c.index([x, y, z])] != 0) as usize;
            }
        }
    }
    n
}
