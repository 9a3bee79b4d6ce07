//! Naive surface nets (S. Gibson, "Constrained Elastic SurfaceNets", 1998) on a sampled scalar
//! field: negative samples are inside. One vertex per cell (unit cube between 8 samples) whose
//! corners change sign, placed at the centroid of the linear edge crossings; one quad per
//! sign-changing lattice edge, joining the four cells around it. The conventions match
//! fast-surface-nets 0.2 (cells `0 .. dims-1`; quads are not built for edges on the minimum
//! planes or along the last cell layer) so chunk seams behave the same.
//!
//! Speed: the sign of every sample is packed into 64-bit row masks first, so cells whose eight
//! corners agree are skipped 64 at a time with bit operations.

use super::{Mesh, PaddedChunk};

#[derive(Clone, Debug, Default)]
pub struct SurfaceNetsBuffer {
    pub positions: Vec<[f32; 3]>,
    /// Unit normals (normalised gradient).
    pub normals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
    /// Cell (minimum sample corner) of every vertex.
    pub cells: Vec<[u32; 3]>,
    signs: Vec<u64>,
    cell_to_vertex: Vec<u32>,
    corner_masks: Vec<u8>,
}

/// Per edge: its first corner as a point and the axis it runs along.
const EDGE_GEOM: [([f32; 3], usize); 12] = {
    let mut g = [([0f32; 3], 0usize); 12];
    let mut e = 0;
    while e < 12 {
        let (a, b) = (CORNERS[EDGES[e][0]], CORNERS[EDGES[e][1]]);
        let axis = if a[0] != b[0] { 0 } else if a[1] != b[1] { 1 } else { 2 };
        g[e] = ([a[0] as f32, a[1] as f32, a[2] as f32], axis);
        e += 1;
    }
    g
};

/// Edges running along x, y and z.
const EDGE_AXIS_MASK: [u16; 3] = {
    let mut m = [0u16; 3];
    let mut e = 0;
    while e < 12 {
        m[EDGE_GEOM[e].1] |= 1 << e;
        e += 1;
    }
    m
};

/// For each sign mask, the sum of the first corners of its crossing edges.
const EDGE_ORIGIN_SUM: [[f32; 3]; 256] = {
    let mut t = [[0f32; 3]; 256];
    let mut m = 0;
    while m < 256 {
        let mut e = 0;
        while e < 12 {
            let (a, b) = (EDGES[e][0], EDGES[e][1]);
            if ((m >> a) & 1) != ((m >> b) & 1) {
                let o = EDGE_GEOM[e].0;
                t[m][0] += o[0];
                t[m][1] += o[1];
                t[m][2] += o[2];
            }
            e += 1;
        }
        m += 1;
    }
    t
};

/// For each 8-corner sign mask, the 12-bit set of edges whose endpoints differ.
const EDGE_TABLE: [u16; 256] = {
    let mut t = [0u16; 256];
    let mut m = 0usize;
    while m < 256 {
        let mut e = 0usize;
        let mut bits = 0u16;
        while e < 12 {
            let (a, b) = (EDGES[e][0], EDGES[e][1]);
            if ((m >> a) & 1) != ((m >> b) & 1) {
                bits |= 1 << e;
            }
            e += 1;
        }
        t[m] = bits;
        m += 1;
    }
    t
};

/// Corner `k` of a cell is at `(k & 1, (k >> 1) & 1, (k >> 2) & 1)` (also marching cubes').
pub(super) const CORNERS: [[usize; 3]; 8] =
    [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]];
/// Edges as corner pairs, the first corner at the lower coordinate.
pub(super) const EDGES: [[usize; 2]; 12] =
    [[0, 1], [0, 2], [0, 4], [1, 3], [1, 5], [2, 3], [2, 6], [3, 7], [4, 5], [4, 6], [5, 7], [6, 7]];

/// `v < 0.0` on the bit pattern (negative, non-zero, not NaN), branch free.
#[inline(always)]
pub(super) fn is_negative(v: f32) -> bool {
    v.to_bits().wrapping_sub(0x8000_0001) < 0x7f80_0000
}

/// Runs surface nets over the whole `sdf` of `dims` samples (x fastest).
pub fn surface_nets(sdf: &[f32], dims: [u32; 3], out: &mut SurfaceNetsBuffer) {
    out.positions.clear();
    out.normals.clear();
    out.indices.clear();
    out.cells.clear();
    out.corner_masks.clear();
    let [nx, ny, nz] = dims.map(|d| d as usize);
    if nx < 2 || ny < 2 || nz < 2 || sdf.len() < nx * ny * nz {
        return;
    }
    let words = nx.div_ceil(64);
    out.signs.clear();
    out.signs.resize(words * ny * nz, 0);
    for (r, row) in sdf.chunks_exact(nx).take(ny * nz).enumerate() {
        let dst = &mut out.signs[r * words..(r + 1) * words];
        for (w, chunk) in row.chunks(64).enumerate() {
            let mut bits = 0u64;
            let mut it = chunk.chunks_exact(8);
            let mut b = 0;
            for c8 in &mut it {
                let mut byte = 0u64;
                for k in 0..8 {
                    byte |= (is_negative(c8[k]) as u64) << k;
                }
                bits |= byte << (8 * b);
                b += 1;
            }
            for (i, &v) in it.remainder().iter().enumerate() {
                bits |= (is_negative(v) as u64) << (8 * b + i);
            }
            dst[w] = bits;
        }
    }
    if out.cell_to_vertex.len() < nx * ny * nz {
        out.cell_to_vertex.resize(nx * ny * nz, u32::MAX);
    }
    let (sy, sz) = (nx, nx * ny);
    let cell_mask_last = {
        let cells_x = nx - 1;
        let rem = cells_x % 64;
        if rem == 0 {
            u64::MAX
        } else {
            (1u64 << rem) - 1
        }
    };
    let last_word = (nx - 2) / 64;
    for z in 0..nz - 1 {
        for y in 0..ny - 1 {
            let r = |yy: usize, zz: usize, w: usize| out.signs[(zz * ny + yy) * words + w];
            for w in 0..=last_word {
                let a = r(y, z, w) & r(y + 1, z, w) & r(y, z + 1, w) & r(y + 1, z + 1, w);
                let o = r(y, z, w) | r(y + 1, z, w) | r(y, z + 1, w) | r(y + 1, z + 1, w);
                let (an, on) = if w + 1 < words {
                    let an = r(y, z, w + 1) & r(y + 1, z, w + 1) & r(y, z + 1, w + 1) & r(y + 1, z + 1, w + 1);
                    let on = r(y, z, w + 1) | r(y + 1, z, w + 1) | r(y, z + 1, w + 1) | r(y + 1, z + 1, w + 1);
                    (an, on)
                } else {
                    (0, 0)
                };
                let and8 = a & ((a >> 1) | (an << 63));
                let or8 = o | ((o >> 1) | (on << 63));
                let mut mixed = or8 & !and8;
                if w == last_word {
                    mixed &= cell_mask_last;
                }
                while mixed != 0 {
                    let x = w * 64 + mixed.trailing_zeros() as usize;
                    mixed &= mixed - 1;
                    let base = x + y * sy + z * sz;
                    let mut d = [0f32; 8];
                    let mut cm = 0usize;
                    for (k, c) in CORNERS.iter().enumerate() {
                        d[k] = sdf[base + c[0] + c[1] * sy + c[2] * sz];
                        cm |= ((d[k] < 0.0) as usize) << k;
                    }
                    let edges = EDGE_TABLE[cm];
                    let n = edges.count_ones();
                    // Σ over crossing edges of (first corner + t · axis), accumulated per axis in
                    // registers (a dynamic `sum[axis]` index would serialise through memory).
                    let mut sum = EDGE_ORIGIN_SUM[cm];
                    for (axis, s) in sum.iter_mut().enumerate() {
                        let mut m = edges & EDGE_AXIS_MASK[axis];
                        let mut acc = 0.0f32;
                        while m != 0 {
                            let e = EDGES[m.trailing_zeros() as usize];
                            m &= m - 1;
                            let (d1, d2) = (d[e[0]], d[e[1]]);
                            acc += d1 / (d1 - d2);
                        }
                        *s += acc;
                    }
                    let inv = 1.0 / n.max(1) as f32;
                    let g = [
                        (d[1] - d[0]) + (d[3] - d[2]) + (d[5] - d[4]) + (d[7] - d[6]),
                        (d[2] - d[0]) + (d[3] - d[1]) + (d[6] - d[4]) + (d[7] - d[5]),
                        (d[4] - d[0]) + (d[5] - d[1]) + (d[6] - d[2]) + (d[7] - d[3]),
                    ];
                    let gl = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
                    let nrm = if gl > 0.0 && gl.is_finite() {
                        let il = 1.0 / gl;
                        [g[0] * il, g[1] * il, g[2] * il]
                    } else {
                        [0.0, 0.0, 1.0]
                    };
                    out.cell_to_vertex[base] = out.positions.len() as u32;
                    out.positions.push([x as f32 + sum[0] * inv, y as f32 + sum[1] * inv, z as f32 + sum[2] * inv]);
                    out.normals.push(nrm);
                    out.cells.push([x as u32, y as u32, z as u32]);
                    out.corner_masks.push(cm as u8);
                }
            }
        }
    }
    let strides = [1usize, sy, sz];
    let max = [nx - 1, ny - 1, nz - 1];
    let nv = out.positions.len() as u32;
    let SurfaceNetsBuffer { positions, indices, cells, cell_to_vertex, corner_masks, .. } = out;
    let dist = |i: u32, j: u32| {
        let (p, q) = (positions[i as usize], positions[j as usize]);
        (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2])
    };
    for (vi, cell) in cells.iter().enumerate() {
        let c = [cell[0] as usize, cell[1] as usize, cell[2] as usize];
        let base = c[0] + c[1] * sy + c[2] * sz;
        let cm = corner_masks[vi];
        let inside = cm & 1 != 0;
        for (a, b, cc) in [(0usize, 1usize, 2usize), (1, 2, 0), (2, 0, 1)] {
            // an edge leaving the cell's minimum corner along +a, with the 4 cells around it
            if c[b] == 0 || c[cc] == 0 || c[a] == max[a] - 1 || (cm & (1u8 << (1 << a)) != 0) == inside {
                continue;
            }
            let v1 = cell_to_vertex[base];
            let v2 = cell_to_vertex[base - strides[b]];
            let v3 = cell_to_vertex[base - strides[cc]];
            let v4 = cell_to_vertex[base - strides[b] - strides[cc]];
            if v2 >= nv || v3 >= nv || v4 >= nv {
                continue; // unreachable for consistent input; never index out of bounds
            }
            // Counter-clockwise ring around +a in the (b, c) plane is v4 → v3 → v1 → v2 (reversed
            // when the inside is on the positive side); split along the shorter diagonal.
            let t = if dist(v1, v4) < dist(v2, v3) {
                if inside { [v4, v3, v1, v4, v1, v2] } else { [v1, v3, v4, v1, v4, v2] }
            } else if inside {
                [v3, v1, v2, v3, v2, v4]
            } else {
                [v2, v1, v3, v2, v3, v4]
            };
            indices.extend_from_slice(&t);
        }
    }
}

/// Builds a [`Mesh`] from a surface-nets buffer (colour `color`, positions offset by `offset`).
pub fn buffer_to_mesh(b: &SurfaceNetsBuffer, color: [u8; 4], offset: [f32; 3]) -> Mesh {
    Mesh::from_smooth(&b.positions, &b.normals, &b.indices, color, offset)
}

/// Smooth mesh of a block chunk: occupancy → ±1 field sampled at voxel centres (padding
/// included) → surface nets; vertices take the colour of a solid voxel of their cell.
pub fn mesh_occupancy(c: &PaddedChunk) -> Mesh {
    let pd = c.padded_dims();
    let sdf: Vec<f32> = c.keys.iter().map(|&k| if k != 0 { -1.0 } else { 1.0 }).collect();
    let mut b = SurfaceNetsBuffer::default();
    surface_nets(&sdf, pd, &mut b);
    let mut m = buffer_to_mesh(&b, [255; 4], [-0.5, -0.5, -0.5]);
    for (v, cell) in m.vertices.iter_mut().zip(&b.cells) {
        for corner in CORNERS {
            let p = [cell[0] + corner[0] as u32, cell[1] + corner[1] as u32, cell[2] + corner[2] as u32];
            let k = c.keys[c.index(p)];
            if k != 0 {
                v.color = k.to_le_bytes();
                break;
            }
        }
    }
    m
}
