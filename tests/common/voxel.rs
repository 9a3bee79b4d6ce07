//! Voxel test support: deterministic RNG, test meshes and chunks, wrappers around the peers.
#![allow(dead_code)]

/// Deterministic xorshift64* generator.
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    pub fn range(&mut self, a: f32, b: f32) -> f32 {
        a + (b - a) * self.f32()
    }
    pub fn below(&mut self, n: u32) -> u32 {
        (self.next_u64() % n as u64) as u32
    }
}

/// Axis-aligned box mesh [lo, hi], outward CCW faces, 12 triangles, shared vertices.
pub fn box_mesh(lo: [f32; 3], hi: [f32; 3]) -> (Vec<[f32; 3]>, Vec<u32>) {
    let mut p = Vec::new();
    for i in 0..8u32 {
        p.push([
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]);
    }
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let mut idx = Vec::new();
    for q in quads {
        idx.extend_from_slice(&[q[0], q[1], q[2], q[0], q[2], q[3]]);
    }
    (p, idx)
}

/// UV sphere mesh (closed, shared vertices at the poles via explicit pole vertices).
pub fn sphere_mesh(c: [f32; 3], r: f32, seg: u32, rings: u32) -> (Vec<[f32; 3]>, Vec<u32>) {
    let mut p = vec![[c[0], c[1], c[2] + r], [c[0], c[1], c[2] - r]];
    for i in 1..rings {
        let th = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..seg {
            let ph = 2.0 * std::f32::consts::PI * j as f32 / seg as f32;
            p.push([c[0] + r * th.sin() * ph.cos(), c[1] + r * th.sin() * ph.sin(), c[2] + r * th.cos()]);
        }
    }
    let v = |i: u32, j: u32| 2 + (i - 1) * seg + (j % seg);
    let mut idx = Vec::new();
    for j in 0..seg {
        idx.extend_from_slice(&[0, v(1, j), v(1, j + 1)]);
        idx.extend_from_slice(&[1, v(rings - 1, j + 1), v(rings - 1, j)]);
        for i in 1..rings - 1 {
            idx.extend_from_slice(&[v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            idx.extend_from_slice(&[v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    (p, idx)
}

use voxen::voxel::mesh::PaddedChunk;

/// Test chunks of side `n` (padded to n+2): "sphere", "noise" (random, 4 colours), "terrain".
pub fn chunk(kind: &str, n: u32) -> PaddedChunk {
    let mut c = PaddedChunk::new([n; 3]);
    let mut rng = Rng(0xC0FFEE ^ n as u64);
    let d = c.padded_dims();
    let r = n as f32 * 0.4;
    let m = (n + 2) as f32 * 0.5;
    for z in 0..d[2] {
        for y in 0..d[1] {
            for x in 0..d[0] {
                let key = match kind {
                    "sphere" => {
                        let p = [x as f32 + 0.5 - m, y as f32 + 0.5 - m, z as f32 + 0.5 - m];
                        if p[0] * p[0] + p[1] * p[1] + p[2] * p[2] < r * r { 0xff80_8080 } else { 0 }
                    }
                    "noise" => {
                        if rng.below(2) == 0 { 1 + rng.below(4) } else { 0 }
                    }
                    _ => {
                        let h = n as f32 * 0.5
                            + n as f32 * 0.2 * ((x as f32 * 0.21).sin() + (y as f32 * 0.17).cos());
                        let zf = z as f32;
                        if zf < h { if zf + 2.0 < h { 0xff30_6090 } else { 0xff20_c040 } } else { 0 }
                    }
                };
                let i = c.index([x, y, z]);
                c.keys[i] = key;
            }
        }
    }
    c
}

/// Sphere SDF sampled on n³ points (centre of the array, radius 0.35 n).
pub fn sphere_sdf(n: u32) -> Vec<f32> {
    let c = (n as f32 - 1.0) * 0.5;
    let r = n as f32 * 0.35;
    let mut v = Vec::with_capacity((n * n * n) as usize);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let p = [x as f32 - c, y as f32 - c, z as f32 - c];
                v.push((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - r);
            }
        }
    }
    v
}

pub mod peers {
    use block_mesh::{MergeVoxel, VoxelVisibility};
    use ndshape::{RuntimeShape, Shape};

    #[derive(Clone, Copy, PartialEq, Eq)]
    pub struct Bv(pub u32);
    impl block_mesh::Voxel for Bv {
        fn get_visibility(&self) -> VoxelVisibility {
            if self.0 == 0 { VoxelVisibility::Empty } else { VoxelVisibility::Opaque }
        }
    }
    impl MergeVoxel for Bv {
        type MergeValue = u32;
        fn merge_value(&self) -> u32 {
            self.0
        }
    }

    pub fn to_bv(keys: &[u32]) -> Vec<Bv> {
        keys.iter().map(|&k| Bv(k)).collect()
    }

    pub fn block_mesh_greedy(v: &[Bv], pd: [u32; 3], buf: &mut block_mesh::GreedyQuadsBuffer) -> usize {
        let shape = RuntimeShape::<u32, 3>::new(pd);
        buf.reset(shape.size() as usize);
        block_mesh::greedy_quads(
            v,
            &shape,
            [0; 3],
            [pd[0] - 1, pd[1] - 1, pd[2] - 1],
            &block_mesh::RIGHT_HANDED_Y_UP_CONFIG.faces,
            buf,
        );
        buf.quads.num_quads()
    }

    pub fn block_mesh_visible(v: &[Bv], pd: [u32; 3], buf: &mut block_mesh::UnitQuadBuffer) -> usize {
        let shape = RuntimeShape::<u32, 3>::new(pd);
        buf.reset();
        block_mesh::visible_block_faces(
            v,
            &shape,
            [0; 3],
            [pd[0] - 1, pd[1] - 1, pd[2] - 1],
            &block_mesh::RIGHT_HANDED_Y_UP_CONFIG.faces,
            buf,
        );
        buf.num_quads()
    }

    pub fn fsn(sdf: &[f32], n: u32, buf: &mut fast_surface_nets::SurfaceNetsBuffer) {
        let shape = RuntimeShape::<u32, 3>::new([n; 3]);
        fast_surface_nets::surface_nets(sdf, &shape, [0; 3], [n - 1; 3], buf);
    }
}

/// Pixels that show something (the depth and albedo views are black where nothing was drawn).
pub fn coverage(img: &image::RgbaImage) -> Vec<bool> {
    img.pixels().map(|p| p[0] > 0).collect()
}

/// Intersection over union of two coverage masks.
pub fn iou(a: &[bool], b: &[bool]) -> f64 {
    let inter = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
    let union = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
    inter as f64 / union.max(1) as f64
}
