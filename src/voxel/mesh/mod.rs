//! Meshing of voxel chunks: visible-face cubes with ambient occlusion ([`cubes`]), greedy quads
//! ([`greedy`]), binary greedy quads with baked AO on chunks that keep 64-bit column masks
//! ([`binary`]), naive surface nets and marching cubes on density/SDF fields ([`surface_nets`],
//! [`marching_cubes`]), and exporters ([`export`]). All meshers produce upload-ready [`Mesh`]
//! buffers (`bytemuck::Pod` vertices, u32 indices, counter-clockwise front faces, unit normals).

pub mod binary;
pub mod cubes;
pub mod export;
pub mod greedy;
pub mod marching_cubes;
pub mod packed;
pub mod surface_nets;

use bytemuck::{Pod, Zeroable};

use super::storage::{Voxel, VoxelRead};

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub color: [u8; 4],
    /// Ambient-occlusion factor in [0, 1] (1 = unoccluded).
    pub ao: f32,
}
const _: () = assert!(std::mem::size_of::<MeshVertex>() == 32);

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    /// A smooth mesh from per-vertex positions and normals (surface nets, marching cubes): one
    /// colour, unoccluded, positions offset by `offset`.
    pub fn from_smooth(positions: &[[f32; 3]], normals: &[[f32; 3]], indices: &[u32], color: [u8; 4], offset: [f32; 3]) -> Self {
        Mesh {
            vertices: positions
                .iter()
                .zip(normals)
                .map(|(p, n)| MeshVertex { position: [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]], normal: *n, color, ao: 1.0 })
                .collect(),
            indices: indices.to_vec(),
        }
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
    pub fn vertex_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.vertices)
    }
    pub fn index_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.indices)
    }
    /// Appends `other`, translated by `offset`.
    pub fn append(&mut self, other: &Mesh, offset: [f32; 3]) {
        let base = self.vertices.len() as u32;
        self.vertices.extend(other.vertices.iter().map(|v| {
            let mut v = *v;
            for k in 0..3 {
                v.position[k] += offset[k];
            }
            v
        }));
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }
    /// Axis-aligned bounds of the vertices.
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let first = self.vertices.first()?.position;
        let mut lo = first;
        let mut hi = first;
        for v in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v.position[k]);
                hi[k] = hi[k].max(v.position[k]);
            }
        }
        Some((lo, hi))
    }
}

/// Voxel key used by the block meshers: 0 = empty, otherwise the packed RGBA colour
/// (`u32::from_le_bytes(rgba)`, with an all-zero colour stored as 1 so it stays non-empty).
#[inline]
pub fn voxel_key(v: &Voxel) -> u32 {
    let k = u32::from_le_bytes(v.rgba);
    if k == 0 {
        1
    } else {
        k
    }
}

/// A chunk of `size` voxels plus a one-voxel border on every side (the border is read for
/// visibility and AO, never meshed). Layout x fastest, padded dims `size + 2`.
#[derive(Clone, Debug, PartialEq)]
pub struct PaddedChunk {
    pub size: [u32; 3],
    pub keys: Vec<u32>,
}

impl PaddedChunk {
    pub fn new(size: [u32; 3]) -> Self {
        let n = (size[0] + 2) as usize * (size[1] + 2) as usize * (size[2] + 2) as usize;
        Self { size, keys: vec![0; n] }
    }
    #[inline]
    pub fn padded_dims(&self) -> [u32; 3] {
        [self.size[0] + 2, self.size[1] + 2, self.size[2] + 2]
    }
    /// Index of padded coordinate `p` (interior voxels are at 1..=size).
    #[inline]
    pub fn index(&self, p: [u32; 3]) -> usize {
        let d = self.padded_dims();
        p[0] as usize + d[0] as usize * (p[1] as usize + d[1] as usize * p[2] as usize)
    }
    #[inline]
    pub fn key(&self, p: [i32; 3]) -> u32 {
        self.keys[self.index([p[0] as u32, p[1] as u32, p[2] as u32])]
    }
    /// Copies the region `min .. min+size` of `src` (plus border) into a chunk.
    pub fn from_read(src: &dyn VoxelRead, min: [i64; 3], size: [u32; 3]) -> Self {
        let mut c = Self::new(size);
        let d = c.padded_dims();
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    let p = [min[0] + x as i64 - 1, min[1] + y as i64 - 1, min[2] + z as i64 - 1];
                    if p.iter().all(|&c| c >= 0 && c <= u32::MAX as i64) {
                        if let Some(v) = src.get([p[0] as u32, p[1] as u32, p[2] as u32]) {
                            let i = c.index([x, y, z]);
                            c.keys[i] = voxel_key(&v);
                        }
                    }
                }
            }
        }
        c
    }
}

/// Meshing method for whole volumes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Cubes,
    Greedy,
    SurfaceNets,
}

/// Meshes a whole voxel volume chunk by chunk (32³) and merges the result in grid units.
pub fn mesh_volume(src: &dyn VoxelRead, method: Method) -> Mesh {
    let d = src.dims();
    let cs = 32u32;
    let mut out = Mesh::default();
    for cz in 0..d[2].div_ceil(cs) {
        for cy in 0..d[1].div_ceil(cs) {
            for cx in 0..d[0].div_ceil(cs) {
                let o = [cx * cs, cy * cs, cz * cs];
                let size = [0, 1, 2].map(|k| cs.min(d[k] - o[k]));
                let chunk = PaddedChunk::from_read(src, o.map(|c| c as i64), size);
                if chunk.keys.iter().all(|&k| k == 0) {
                    continue;
                }
                let m = match method {
                    Method::Cubes => cubes::mesh_cubes(&chunk),
                    Method::Greedy => greedy::mesh_greedy(&chunk),
                    Method::SurfaceNets => surface_nets::mesh_occupancy(&chunk),
                };
                out.append(&m, o.map(|c| c as f32));
            }
        }
    }
    out
}

/// Directed-edge closure check on a mesh whose vertices lie on the integer lattice and whose
/// edges are axis aligned (cube and greedy meshes): every quad edge is split into unit
/// segments and each directed unit segment must be matched by exactly one reverse segment
/// (T-junctions of greedy meshes are allowed). Returns the number of unmatched segments.
pub fn lattice_open_edges(m: &Mesh) -> usize {
    use std::collections::HashMap;
    let mut count: HashMap<([i32; 3], [i32; 3]), i32> = HashMap::new();
    for t in m.indices.chunks_exact(3) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            let pa = m.vertices[a as usize].position.map(|c| c.round() as i32);
            let pb = m.vertices[b as usize].position.map(|c| c.round() as i32);
            let diff: Vec<usize> = (0..3).filter(|&k| pa[k] != pb[k]).collect();
            if diff.len() != 1 {
                continue; // quad diagonal: shared by the quad's two triangles, cancels below
            }
            let k = diff[0];
            let s = if pb[k] > pa[k] { 1 } else { -1 };
            let mut p = pa;
            while p[k] != pb[k] {
                let mut q = p;
                q[k] += s;
                *count.entry((p, q)).or_insert(0) += 1;
                p = q;
            }
        }
    }
    let mut open = 0;
    for (&(a, b), &c) in &count {
        let r = count.get(&(b, a)).copied().unwrap_or(0);
        if c != 1 || r != 1 {
            open += 1;
        }
    }
    open
}

/// Exact edge check (vertices welded by position): every undirected edge must be used by
/// exactly two triangles with opposite directions. Returns the number of bad edges.
pub fn open_edges(m: &Mesh) -> usize {
    use std::collections::HashMap;
    let key = |i: u32| m.vertices[i as usize].position.map(|c| c.to_bits());
    let mut count: HashMap<([u32; 3], [u32; 3]), i32> = HashMap::new();
    for t in m.indices.chunks_exact(3) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *count.entry((key(a), key(b))).or_insert(0) += 1;
        }
    }
    count.iter().filter(|(&(a, b), &c)| c != 1 || count.get(&(b, a)).copied().unwrap_or(0) != 1).count()
}
