//! Greedy quad meshing of block chunks (cf. M. Lysenko, "Meshing in a Minecraft game", 2012).
//! For each of the 6 face directions and each slice, the visible faces form a bitmask per row
//! (one u64 per row, so chunk sides are at most 64); runs of equal keys are grown first along
//! the row, then across rows, and cleared from the mask. Faces merge only when their voxel keys
//! (colours) are equal.

use super::{Mesh, MeshVertex, PaddedChunk};

/// A greedy quad: face direction `face` (0 = -x, 1 = +x, ...), voxel-space minimum corner of
/// the covered faces `min` (chunk-local, unpadded), and extent `w` × `h` along the two in-plane
/// axes `u = (axis+1)%3`, `v = (axis+2)%3`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quad {
    pub face: u8,
    pub min: [u32; 3],
    pub w: u32,
    pub h: u32,
    pub key: u32,
    /// Ambient-occlusion levels (0..=3, 3 = unoccluded) of the four corners, 2 bits each:
    /// corner (du, dv) along (u, v) at bits `2 (du + 2 dv)`. `0xFF` = no occlusion (meshers
    /// without AO).
    pub ao: u8,
}

/// Transposes a 64×64 bit matrix in place: afterwards bit `c` of row `r` is the old bit `r` of
/// row `c` (recursive block swap, H. Warren, *Hacker's Delight* §7-3, LSB-first).
pub fn transpose64(m: &mut [u64; 64]) {
    let mut j = 32usize;
    let mut mask: u64 = 0x0000_0000_FFFF_FFFF;
    while j != 0 {
        let mut k = 0usize;
        while k < 64 {
            let t = ((m[k] >> j) ^ m[k + j]) & mask;
            m[k] ^= t << j;
            m[k + j] ^= t;
            k = (k + j + 1) & !j;
        }
        j >>= 1;
        mask ^= mask << j;
    }
}

/// The `w` lowest bits set (all 64 for `w >= 64`).
#[inline]
pub(super) fn low_bits(w: u32) -> u64 {
    if w >= 64 {
        u64::MAX
    } else {
        (1u64 << w) - 1
    }
}

/// Occupancy of a padded chunk as bit rows along x: `occ[y + py * z]` has bit `x` set when
/// interior voxel `x` of padded row (y, z) is solid; `lob`/`hib` are the two border voxels.
pub(crate) struct OccRows {
    pub occ: Vec<u64>,
    pub lob: Vec<bool>,
    pub hib: Vec<bool>,
    /// `Some(key)` when every solid voxel has the same key.
    pub uniform: Option<u32>,
}

impl OccRows {
    /// Requires `c.size[0] <= 64`.
    pub fn new(c: &PaddedChunk) -> Self {
        let pd = c.padded_dims();
        let p0 = pd[0] as usize;
        let s0 = c.size[0] as usize;
        let nrow = pd[1] as usize * pd[2] as usize;
        let mut occ = vec![0u64; nrow];
        let mut lob = vec![false; nrow];
        let mut hib = vec![false; nrow];
        let first = c.keys.iter().copied().find(|&k| k != 0).unwrap_or(0);
        let mut differs = false;
        for r in 0..nrow {
            let row = &c.keys[r * p0..(r + 1) * p0];
            let inner = &row[1..=s0];
            let mut bits = 0u64;
            let mut it = inner.chunks_exact(8);
            let mut b = 0;
            for c8 in &mut it {
                let mut byte = 0u64;
                for k in 0..8 {
                    byte |= ((c8[k] != 0) as u64) << k;
                    differs |= (c8[k] != 0) & (c8[k] != first);
                }
                bits |= byte << (8 * b);
                b += 1;
            }
            for (i, &k) in it.remainder().iter().enumerate() {
                bits |= ((k != 0) as u64) << (8 * b + i);
                differs |= (k != 0) & (k != first);
            }
            occ[r] = bits;
            lob[r] = row[0] != 0;
            hib[r] = row[s0 + 1] != 0;
        }
        let uniform = !differs;
        Self { occ, lob, hib, uniform: (uniform && first != 0).then_some(first) }
    }
    /// The six face masks (-x, +x, -y, +y, -z, +z) of interior row (y, z) (interior coords).
    #[inline]
    pub fn faces(&self, c: &PaddedChunk, y: usize, z: usize) -> [u64; 6] {
        let py = c.size[1] as usize + 2;
        let s0 = c.size[0];
        let r = (y + 1) + py * (z + 1);
        let o = self.occ[r];
        let interior = low_bits(s0);
        [
            o & !((o << 1) | self.lob[r] as u64) & interior,
            o & !((o >> 1) | ((self.hib[r] as u64) << (s0 - 1))),
            o & !self.occ[r - 1],
            o & !self.occ[r + 1],
            o & !self.occ[r - py],
            o & !self.occ[r + py],
        ]
    }
}

/// Greedy merge of one slice: `rows[j]` holds the face bits of row `j`; `key_at(bit, row)`
/// gives the voxel key; `push(bit0, row0, width_bits, height_rows, key)`.
#[inline]
fn merge_slice(
    rows: &mut [u64],
    uniform: Option<u32>,
    key_at: impl Fn(u32, usize) -> u32,
    mut push: impl FnMut(u32, usize, u32, u32, u32),
) {
    let n = rows.len();
    for j in 0..n {
        while rows[j] != 0 {
            let i0 = rows[j].trailing_zeros();
            let run = (rows[j] >> i0).trailing_ones();
            let (w, key) = match uniform {
                Some(k) => (run, k),
                None => {
                    let key = key_at(i0, j);
                    let mut w = 1;
                    while w < run && key_at(i0 + w, j) == key {
                        w += 1;
                    }
                    (w, key)
                }
            };
            let bits = low_bits(w) << i0;
            let mut h = 1usize;
            while j + h < n
                && rows[j + h] & bits == bits
                && (uniform.is_some() || (0..w).all(|t| key_at(i0 + t, j + h) == key))
            {
                h += 1;
            }
            for r in &mut rows[j..j + h] {
                *r &= !bits;
            }
            push(i0, j, w, h as u32, key);
        }
    }
}

/// Greedy quads of the chunk interior. Chunk sides longer than 64 voxels are not supported
/// (no quads are produced; split larger volumes with [`super::mesh_volume`]).
///
/// Face masks come from per-row occupancy bitmasks (one u64 per (y, z) row along x): faces
/// toward ±y/±z are one AND-NOT per row; faces toward ±x are computed along x and turned into
/// rows along y with a 64×64 bit transpose. Chunks with a single key skip key comparisons.
pub fn greedy_quads(c: &PaddedChunk, out: &mut Vec<Quad>) {
    let s = c.size;
    if s.iter().any(|&v| v > 64 || v == 0) {
        return;
    }
    let pd = c.padded_dims();
    let (p0, p1) = (pd[0] as usize, pd[1] as usize);
    let (s0, s1, s2) = (s[0] as usize, s[1] as usize, s[2] as usize);
    let keys = &c.keys[..];
    let interior = low_bits(s[0]);
    let OccRows { occ, lob, hib, uniform } = OccRows::new(c);
    let uni = uniform;
    let ro = |y: usize, z: usize| y + p1 * z;
    let idx = |x: usize, y: usize, z: usize| (x + 1) + p0 * ((y + 1) + p1 * (z + 1));
    let mut rows = [0u64; 64];
    // ±z faces: slice z = d, rows y, bits x  (u = x, v = y)
    for (face, dz) in [(4u8, -1isize), (5u8, 1isize)] {
        for d in 0..s2 {
            let zn = (d as isize + 1 + dz) as usize;
            for (j, row) in rows[..s1].iter_mut().enumerate() {
                *row = occ[ro(j + 1, d + 1)] & !occ[ro(j + 1, zn)];
            }
            merge_slice(&mut rows[..s1], uni, |i, j| keys[idx(i as usize, j, d)], |i, j, w, h, key| {
                out.push(Quad { face, min: [i, j as u32, d as u32], w, h, key, ao: 0xFF });
            });
        }
    }
    // ±y faces: slice y = d, rows z, bits x  (convention u = z, v = x: swap w/h)
    for (face, dy) in [(2u8, -1isize), (3u8, 1isize)] {
        for d in 0..s1 {
            let yn = (d as isize + 1 + dy) as usize;
            for (j, row) in rows[..s2].iter_mut().enumerate() {
                *row = occ[ro(d + 1, j + 1)] & !occ[ro(yn, j + 1)];
            }
            merge_slice(&mut rows[..s2], uni, |i, j| keys[idx(i as usize, d, j)], |i, j, w, h, key| {
                out.push(Quad { face, min: [i, d as u32, j as u32], w: h, h: w, key, ao: 0xFF });
            });
        }
    }
    // ±x faces: per z, x-face bits of rows y, transposed to rows x with bits y (u = y, v = z)
    let mut tx = vec![[0u64; 64]; s2];
    for face in [0u8, 1u8] {
        for (z, m) in tx.iter_mut().enumerate() {
            for y in 0..64 {
                m[y] = if y < s1 {
                    let r = ro(y + 1, z + 1);
                    let o = occ[r];
                    if face == 1 {
                        o & !((o >> 1) | ((hib[r] as u64) << (s0 - 1)))
                    } else {
                        o & !((o << 1) | lob[r] as u64) & interior
                    }
                } else {
                    0
                };
            }
            transpose64(m);
        }
        for d in 0..s0 {
            for (j, row) in rows[..s2].iter_mut().enumerate() {
                *row = tx[j][d];
            }
            merge_slice(&mut rows[..s2], uni, |i, j| keys[idx(d, i as usize, j)], |i, j, w, h, key| {
                out.push(Quad { face, min: [d as u32, i, j as u32], w, h, key, ao: 0xFF });
            });
        }
    }
}

/// Converts quads to an indexed mesh (4 vertices, 2 triangles each, CCW from outside).
pub fn quads_to_mesh(quads: &[Quad]) -> Mesh {
    let mut m = Mesh { vertices: Vec::with_capacity(quads.len() * 4), indices: Vec::with_capacity(quads.len() * 6) };
    for q in quads {
        let a = (q.face / 2) as usize;
        let positive = q.face % 2 == 1;
        let (u, v) = ((a + 1) % 3, (a + 2) % 3);
        let mut n = [0.0f32; 3];
        n[a] = if positive { 1.0 } else { -1.0 };
        let mut o = q.min.map(|c| c as f32);
        if positive {
            o[a] += 1.0;
        }
        let corners: [(u32, u32); 4] =
            if positive { [(0, 0), (q.w, 0), (q.w, q.h), (0, q.h)] } else { [(0, 0), (0, q.h), (q.w, q.h), (q.w, 0)] };
        let base = m.vertices.len() as u32;
        let mut ao = [3u8; 4];
        for (k, (du, dv)) in corners.into_iter().enumerate() {
            let mut p = o;
            p[u] += du as f32;
            p[v] += dv as f32;
            let l = (q.ao >> (2 * ((du != 0) as u32 + 2 * (dv != 0) as u32))) & 3;
            ao[k] = l;
            m.vertices.push(MeshVertex { position: p, normal: n, color: q.key.to_le_bytes(), ao: l as f32 / 3.0 });
        }
        // flip the diagonal so the brighter pair is interpolated along it (as the cubes mesher)
        if ao[0] as u32 + ao[2] as u32 >= ao[1] as u32 + ao[3] as u32 {
            m.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        } else {
            m.indices.extend_from_slice(&[base + 1, base + 2, base + 3, base + 1, base + 3, base]);
        }
    }
    m
}

pub fn mesh_greedy(c: &PaddedChunk) -> Mesh {
    let mut q = Vec::new();
    greedy_quads(c, &mut q);
    quads_to_mesh(&q)
}

#[cfg(test)]
mod tests {
    #[test]
    fn transpose64_is_a_transpose() {
        let mut m = [0u64; 64];
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        for r in m.iter_mut() {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            *r = x;
        }
        let orig = m;
        super::transpose64(&mut m);
        for r in 0..64 {
            for c in 0..64 {
                assert_eq!((m[r] >> c) & 1, (orig[c] >> r) & 1);
            }
        }
    }
}
