//! Marching cubes (W. E. Lorensen, H. E. Cline, "Marching Cubes: A High Resolution 3D Surface
//! Construction Algorithm", SIGGRAPH 1987) on a sampled scalar field, beside
//! [`super::surface_nets`]: negative samples are inside; one vertex per sign-changing lattice
//! edge (shared by the cells around it, at the linear crossing); triangles per cell from a
//! 256-case table.
//!
//! The case table plays the role of the standard tables (Lorensen & Cline's 15 cases, as
//! tabulated by Paul Bourke, "Polygonising a scalar field", 1994) but is generated here, not
//! copied: for each corner sign mask, the isoline segments on the six cube faces are traced
//! (each segment runs from the crossing where the walk around the face, counter-clockwise seen
//! from outside the cube, enters the inside to the crossing where it leaves), chained into
//! loops and fan-triangulated from an apex whose diagonals all cross the cell interior (a
//! diagonal lying on a cube face could be drawn by the neighbour too); the rare loop without
//! such an apex is fanned around an extra vertex at its centroid ([`CENTROID`]). An ambiguous face (two diagonal inside corners) always keeps its
//! inside corners apart, and both cells sharing the face see the same four samples, so they
//! draw the same segments: the surface is watertight on closed fields (the classic 15-case
//! table with complementary symmetry is not). Triangles are counter-clockwise seen from the
//! outside (positive side), like surface nets.

use std::sync::OnceLock;

use super::surface_nets::{is_negative, CORNERS, EDGES};
use super::Mesh;

fn edge_of(a: usize, b: usize) -> usize {
    let (lo, hi) = (a.min(b), a.max(b));
    EDGES.iter().position(|e| e[0] == lo && e[1] == hi).unwrap_or(0)
}

/// Triangles (as edge triples) of corner mask `m` (bit k = corner k inside).
fn build_case(m: usize) -> Vec<[u8; 3]> {
    let inside = |c: usize| (m >> c) & 1 != 0;
    let mut next = [usize::MAX; 12];
    for a in 0..3 {
        let (u, v) = ((a + 1) % 3, (a + 2) % 3);
        for s in 0..2 {
            // corners of the face, counter-clockwise seen from outside the cube
            let uv: [(usize, usize); 4] = if s == 1 { [(0, 0), (1, 0), (1, 1), (0, 1)] } else { [(0, 0), (0, 1), (1, 1), (1, 0)] };
            let cs = uv.map(|(du, dv)| {
                let mut p = [0; 3];
                p[a] = s;
                p[u] = du;
                p[v] = dv;
                p[0] | (p[1] << 1) | (p[2] << 2)
            });
            let mut cross: Vec<(usize, bool)> = Vec::new();
            for i in 0..4 {
                let (c0, c1) = (cs[i], cs[(i + 1) % 4]);
                if inside(c0) != inside(c1) {
                    cross.push((edge_of(c0, c1), inside(c1)));
                }
            }
            for k in 0..cross.len() {
                if cross[k].1 {
                    next[cross[k].0] = cross[(k + 1) % cross.len()].0;
                }
            }
        }
    }
    let mut tris = Vec::new();
    let mut seen = [false; 12];
    for start in 0..12 {
        if next[start] == usize::MAX || seen[start] {
            continue;
        }
        let mut ring = Vec::new();
        let mut e = start;
        while e != usize::MAX && !seen[e] {
            seen[e] = true;
            ring.push(e as u8);
            e = next[e];
        }
        // Fan from an apex whose diagonals all run through the cell interior: a diagonal
        // between two points on one cube face could also be drawn by the neighbouring cell.
        // When no apex qualifies, fan around the loop's centroid (edge id `CENTROID`).
        let n = ring.len();
        let apex = (0..n).find(|&k| {
            (2..n.saturating_sub(1)).all(|d| edge_faces(ring[k] as usize) & edge_faces(ring[(k + d) % n] as usize) == 0)
        });
        match apex {
            Some(k) => {
                for i in 1..n.saturating_sub(1) {
                    tris.push([ring[k], ring[(k + i) % n], ring[(k + i + 1) % n]]);
                }
            }
            None => {
                // the centroid of this loop: marked by CENTROID, then the loop itself
                tris.push([CENTROID, n as u8, 0]);
                for i in 0..n {
                    tris.push([ring[i], ring[(i + 1) % n], CENTROID]);
                }
            }
        }
    }
    tris
}

/// Marker for a loop centroid vertex in the case table: a `[CENTROID, n, 0]` entry announces
/// that the next `n` triangles fan around the centroid of their first two vertices' loop.
pub const CENTROID: u8 = 12;

/// Bit set of the two cube faces (axis * 2 + side) an edge lies on.
fn edge_faces(e: usize) -> u8 {
    let [a, b] = EDGES[e];
    let (pa, pb) = (CORNERS[a], CORNERS[b]);
    let mut f = 0u8;
    for t in 0..3 {
        if pa[t] == pb[t] {
            f |= 1 << (t * 2 + pa[t]);
        }
    }
    f
}

/// The generated case table: triangles (edge triples) for each of the 256 corner masks.
pub fn case_table() -> &'static [Vec<[u8; 3]>] {
    static T: OnceLock<Vec<Vec<[u8; 3]>>> = OnceLock::new();
    T.get_or_init(|| (0..256).map(build_case).collect())
}

#[derive(Clone, Debug, Default)]
pub struct MarchingCubesBuffer {
    pub positions: Vec<[f32; 3]>,
    /// Unit normals (area-weighted triangle normals, pointing outside).
    pub normals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
    edge_to_vertex: Vec<u32>,
}

/// Runs marching cubes over the whole `sdf` of `dims` samples (x fastest).
pub fn marching_cubes(sdf: &[f32], dims: [u32; 3], out: &mut MarchingCubesBuffer) {
    out.positions.clear();
    out.normals.clear();
    out.indices.clear();
    let [nx, ny, nz] = dims.map(|d| d as usize);
    if nx < 2 || ny < 2 || nz < 2 || sdf.len() < nx * ny * nz {
        return;
    }
    let table = case_table();
    let (sy, sz) = (nx, nx * ny);
    out.edge_to_vertex.clear();
    out.edge_to_vertex.resize(nx * ny * nz * 3, u32::MAX);
    let MarchingCubesBuffer { positions, normals, indices, edge_to_vertex } = out;
    for z in 0..nz - 1 {
        for y in 0..ny - 1 {
            for x in 0..nx - 1 {
                let base = x + y * sy + z * sz;
                let mut cm = 0usize;
                for (k, c) in CORNERS.iter().enumerate() {
                    cm |= (is_negative(sdf[base + c[0] + c[1] * sy + c[2] * sz]) as usize) << k;
                }
                if cm == 0 || cm == 255 {
                    continue;
                }
                let tris = &table[cm];
                let mut ti = 0;
                while ti < tris.len() {
                    let t = tris[ti];
                    ti += 1;
                    if t[0] == CENTROID {
                        // loop of t[1] points: the next t[1] triangles are (p_i, p_i+1, centroid)
                        let n = t[1] as usize;
                        let mut vs = Vec::with_capacity(n);
                        for tr in &tris[ti..ti + n] {
                            vs.push(edge_vertex(tr[0], [x, y, z], sdf, [sy, sz], edge_to_vertex, positions));
                        }
                        let mut c = [0f32; 3];
                        for &v in &vs {
                            for k in 0..3 {
                                c[k] += positions[v as usize][k] / n as f32;
                            }
                        }
                        let ci = positions.len() as u32;
                        positions.push(c);
                        for i in 0..n {
                            indices.extend_from_slice(&[vs[i], vs[(i + 1) % n], ci]);
                        }
                        ti += n;
                        continue;
                    }
                    for &e in &t {
                        indices.push(edge_vertex(e, [x, y, z], sdf, [sy, sz], edge_to_vertex, positions));
                    }
                }
            }
        }
    }
    finish_normals(positions, normals, indices);
}

/// Index of the vertex on edge `e` of cell `cell` (created at the linear crossing on first use).
#[inline]
fn edge_vertex(
    e: u8,
    cell: [usize; 3],
    sdf: &[f32],
    strides: [usize; 2],
    edge_to_vertex: &mut [u32],
    positions: &mut Vec<[f32; 3]>,
) -> u32 {
    let [sy, sz] = strides;
    let [ca, cb] = EDGES[e as usize];
    let (a, b) = (CORNERS[ca], CORNERS[cb]);
    let axis = if a[0] != b[0] { 0 } else if a[1] != b[1] { 1 } else { 2 };
    let p = [cell[0] + a[0], cell[1] + a[1], cell[2] + a[2]];
    let i0 = p[0] + p[1] * sy + p[2] * sz;
    let slot = i0 * 3 + axis;
    if edge_to_vertex[slot] == u32::MAX {
        let i1 = i0 + [1, sy, sz][axis];
        let (d0, d1) = (sdf[i0], sdf[i1]);
        let tt = (d0 / (d0 - d1)).clamp(0.0, 1.0);
        let mut pos = p.map(|c| c as f32);
        pos[axis] += tt;
        edge_to_vertex[slot] = positions.len() as u32;
        positions.push(pos);
    }
    edge_to_vertex[slot]
}

fn finish_normals(positions: &[[f32; 3]], normals: &mut Vec<[f32; 3]>, indices: &[u32]) {
        normals.resize(positions.len(), [0.0; 3]);
    for t in indices.chunks_exact(3) {
        let [p0, p1, p2] = [0, 1, 2].map(|k| positions[t[k] as usize]);
        let e1 = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let e2 = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
        let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
        for &i in t {
            let a = &mut normals[i as usize];
            for k in 0..3 {
                a[k] += n[k];
            }
        }
    }
    for n in normals.iter_mut() {
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        *n = if l > 0.0 && l.is_finite() { n.map(|c| c / l) } else { [0.0, 0.0, 1.0] };
    }
}

/// Builds a [`Mesh`] from a marching-cubes buffer (colour `color`, positions offset by `offset`).
pub fn mc_buffer_to_mesh(b: &MarchingCubesBuffer, color: [u8; 4], offset: [f32; 3]) -> Mesh {
    Mesh::from_smooth(&b.positions, &b.normals, &b.indices, color, offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(mask: &[usize]) -> usize {
        case_table()[mask.iter().map(|&c| 1usize << c).sum::<usize>()].len()
    }

    #[test]
    fn basic_cases_have_the_classic_triangle_counts() {
        assert_eq!(count(&[]), 0);
        assert_eq!(count(&[0, 1, 2, 3, 4, 5, 6, 7]), 0);
        assert_eq!(count(&[0]), 1); // case 1
        assert_eq!(count(&[0, 1]), 2); // case 2: one edge
        assert_eq!(count(&[0, 3]), 2); // case 3: face diagonal, corners kept apart
        assert_eq!(count(&[0, 7]), 2); // case 4: body diagonal
        assert_eq!(count(&[1, 4, 5]), 3); // case 5: three corners on a face
        assert_eq!(count(&[0, 1, 2, 3]), 2); // case 8: a whole face
        assert_eq!(count(&[0, 3, 5, 6]), 4); // case 13 (checkerboard): four corner triangles
        for m in 0..256usize {
            // every sign-changing edge is used, no other
            let mut used = 0u16;
            for t in case_table()[m].iter().filter(|t| t[0] != CENTROID) {
                for &e in t.iter().filter(|&&e| e != CENTROID) {
                    used |= 1 << e;
                }
            }
            let want = (0..12).filter(|&e| ((m >> EDGES[e][0]) & 1) != ((m >> EDGES[e][1]) & 1)).fold(0u16, |a, e| a | (1 << e));
            assert_eq!(used, want, "mask {m:#010b}");
        }
    }
}
