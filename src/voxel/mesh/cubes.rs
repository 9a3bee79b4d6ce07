//! Visible-face cube meshing with per-voxel face-visibility flags (the original engine's
//! proposed optimisation for its point→cube geometry shader) and per-vertex ambient occlusion
//! ("smooth lighting": each quad corner is darkened by the two side voxels and the corner voxel
//! in front of the face; the quad diagonal is flipped to avoid anisotropic interpolation).

use super::greedy::{OccRows, Quad};
use super::{Mesh, MeshVertex, PaddedChunk};

/// Face bits: 0 = -x, 1 = +x, 2 = -y, 3 = +y, 4 = -z, 5 = +z.
pub const FACE_DIRS: [[i32; 3]; 6] = [[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]];

/// Per interior voxel (x fastest, `size` dims): bit f set when face f is visible (neighbour empty).
/// Computed with occupancy bit rows (one AND-NOT per row and direction) for chunks up to 64
/// wide, per voxel otherwise.
pub fn face_flags(c: &PaddedChunk) -> Vec<u8> {
    let s = c.size;
    let (s0, s1, s2) = (s[0] as usize, s[1] as usize, s[2] as usize);
    let mut out = vec![0u8; s0 * s1 * s2];
    if s0 == 0 || s0 > 64 {
        let mut i = 0;
        for z in 1..=s[2] as i32 {
            for y in 1..=s[1] as i32 {
                for x in 1..=s[0] as i32 {
                    if c.key([x, y, z]) != 0 {
                        let mut f = 0u8;
                        for (b, d) in FACE_DIRS.iter().enumerate() {
                            if c.key([x + d[0], y + d[1], z + d[2]]) == 0 {
                                f |= 1 << b;
                            }
                        }
                        out[i] = f;
                    }
                    i += 1;
                }
            }
        }
        return out;
    }
    let rows = OccRows::new(c);
    for z in 0..s2 {
        for y in 0..s1 {
            let m = rows.faces(c, y, z);
            let mut any = m[0] | m[1] | m[2] | m[3] | m[4] | m[5];
            let base = s0 * (y + s1 * z);
            while any != 0 {
                let x = any.trailing_zeros();
                any &= any - 1;
                let mut f = 0u8;
                for (b, mask) in m.iter().enumerate() {
                    f |= (((mask >> x) & 1) as u8) << b;
                }
                out[base + x as usize] = f;
            }
        }
    }
    out
}

/// Unit quads of every visible face (the input of a per-face mesher; compare
/// block-mesh's `visible_block_faces`). Chunk sides ≤ 64.
pub fn visible_quads(c: &PaddedChunk, out: &mut Vec<Quad>) {
    let s = c.size;
    if s.iter().any(|&v| v == 0 || v > 64) {
        return;
    }
    let rows = OccRows::new(c);
    let p0 = s[0] as usize + 2;
    let p1 = s[1] as usize + 2;
    for z in 0..s[2] as usize {
        for y in 0..s[1] as usize {
            let m = rows.faces(c, y, z);
            for (face, &mask) in m.iter().enumerate() {
                let mut b = mask;
                while b != 0 {
                    let x = b.trailing_zeros() as usize;
                    b &= b - 1;
                    let key = c.keys[(x + 1) + p0 * ((y + 1) + p1 * (z + 1))];
                    out.push(Quad { face: face as u8, min: [x as u32, y as u32, z as u32], w: 1, h: 1, key, ao: 0xFF });
                }
            }
        }
    }
}

/// Ambient-occlusion level 0..=3 from the two sides and the corner (classic voxel AO).
#[inline]
pub fn ao_level(side1: bool, side2: bool, corner: bool) -> u8 {
    if side1 && side2 {
        0
    } else {
        3 - (side1 as u8 + side2 as u8 + corner as u8)
    }
}

/// Cube mesh of the chunk interior in chunk-local voxel units (voxel (x,y,z) spans [x,x+1]).
///
/// Occupancy is packed once into one `u128` bit row per padded (y, z) row (chunks up to 126
/// wide; wider ones take [`mesh_cubes_reference`]); visible faces are AND-NOTs of rows and the
/// AO of every corner is three bit tests, so the voxel keys are read once per solid voxel with
/// a visible face. The output is identical to [`mesh_cubes_reference`] (same vertex order,
/// same diagonals).
pub fn mesh_cubes(c: &PaddedChunk) -> Mesh {
    let pd = c.padded_dims();
    if pd[0] > 128 || c.size.contains(&0) {
        return mesh_cubes_reference(c);
    }
    let (p0, p1, p2) = (pd[0] as usize, pd[1] as usize, pd[2] as usize);
    let mut occ = vec![0u128; p1 * p2];
    let mut faces = 0usize;
    for (r, row) in c.keys.chunks_exact(p0).enumerate() {
        let mut bits = 0u128;
        for (x, &k) in row.iter().enumerate() {
            bits |= ((k != 0) as u128) << x;
        }
        occ[r] = bits;
    }
    let interior: u128 = ((1u128 << c.size[0]) - 1) << 1;
    let face_masks = |r: usize| -> [u128; 6] {
        let o = occ[r] & interior;
        [o & !(occ[r] << 1), o & !(occ[r] >> 1), o & !occ[r - 1], o & !occ[r + 1], o & !occ[r - p1], o & !occ[r + p1]]
    };
    for z in 1..p2 - 1 {
        for y in 1..p1 - 1 {
            faces += face_masks(y + p1 * z).iter().map(|m| m.count_ones() as usize).sum::<usize>();
        }
    }
    let mut m = Mesh { vertices: Vec::with_capacity(faces * 4), indices: Vec::with_capacity(faces * 6) };
    // Per face and corner: the (x, row) offsets of the two side voxels and the corner voxel in
    // front of the face (rows are (y, z) = y + p1 z), and the corner's position offset.
    let step = [(1isize, 0isize), (0, 1), (0, p1 as isize)];
    let mut probe = [[[(0isize, 0isize); 3]; 4]; 6];
    let mut offs = [[[0f32; 3]; 4]; 6];
    let mut nrms = [[0f32; 3]; 6];
    for face in 0..6 {
        let a = face / 2;
        let positive = face % 2 == 1;
        let (u, v) = ((a + 1) % 3, (a + 2) % 3);
        let sg = if positive { 1 } else { -1 };
        let front = (step[a].0 * sg, step[a].1 * sg);
        nrms[face][a] = sg as f32;
        let corners: [(usize, usize); 4] = if positive { [(0, 0), (1, 0), (1, 1), (0, 1)] } else { [(0, 0), (0, 1), (1, 1), (1, 0)] };
        for (k, &(du, dv)) in corners.iter().enumerate() {
            let su = if du == 1 { 1 } else { -1 };
            let sv = if dv == 1 { 1 } else { -1 };
            let pu = (front.0 + su * step[u].0, front.1 + su * step[u].1);
            let pv = (front.0 + sv * step[v].0, front.1 + sv * step[v].1);
            probe[face][k] = [pu, pv, (pu.0 + sv * step[v].0, pu.1 + sv * step[v].1)];
            let mut o = [0f32; 3];
            if positive {
                o[a] = 1.0;
            }
            o[u] += du as f32;
            o[v] += dv as f32;
            offs[face][k] = o;
        }
    }
    let solid = |x: isize, r: isize| (occ[r as usize] >> x as u32) & 1 != 0;
    for z in 1..p2 - 1 {
        for y in 1..p1 - 1 {
            let r = y + p1 * z;
            let fm = face_masks(r);
            let mut any = fm[0] | fm[1] | fm[2] | fm[3] | fm[4] | fm[5];
            while any != 0 {
                let x = any.trailing_zeros() as usize;
                any &= any - 1;
                let color = c.keys[x + p0 * r].to_le_bytes();
                let origin = [x as f32 - 1.0, y as f32 - 1.0, z as f32 - 1.0];
                let (xi, ri) = (x as isize, r as isize);
                for (face, mask) in fm.iter().enumerate() {
                    if (mask >> x) & 1 == 0 {
                        continue;
                    }
                    let base = m.vertices.len() as u32;
                    let mut ao = [0u8; 4];
                    for k in 0..4 {
                        let [p1_, p2_, p3_] = probe[face][k];
                        ao[k] = ao_level(solid(xi + p1_.0, ri + p1_.1), solid(xi + p2_.0, ri + p2_.1), solid(xi + p3_.0, ri + p3_.1));
                        let o = offs[face][k];
                        m.vertices.push(MeshVertex {
                            position: [origin[0] + o[0], origin[1] + o[1], origin[2] + o[2]],
                            normal: nrms[face],
                            color,
                            ao: ao[k] as f32 / 3.0,
                        });
                    }
                    if ao[0] as u32 + ao[2] as u32 >= ao[1] as u32 + ao[3] as u32 {
                        m.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
                    } else {
                        m.indices.extend_from_slice(&[base + 1, base + 2, base + 3, base + 1, base + 3, base]);
                    }
                }
            }
        }
    }
    m
}

/// The per-voxel cube mesher (keys read for every neighbour): the reference [`mesh_cubes`] is
/// tested against, and the path for chunks wider than 126.
pub fn mesh_cubes_reference(c: &PaddedChunk) -> Mesh {
    let flags = face_flags(c);
    let s = c.size;
    let faces: usize = flags.iter().map(|f| f.count_ones() as usize).sum();
    let mut m = Mesh { vertices: Vec::with_capacity(faces * 4), indices: Vec::with_capacity(faces * 6) };
    let mut i = 0;
    for z in 0..s[2] as i32 {
        for y in 0..s[1] as i32 {
            for x in 0..s[0] as i32 {
                let f = flags[i];
                i += 1;
                if f == 0 {
                    continue;
                }
                let key = c.key([x + 1, y + 1, z + 1]);
                let color = key.to_le_bytes();
                for face in 0..6 {
                    if f & (1 << face) != 0 {
                        emit_face(c, &mut m, [x, y, z], face, color);
                    }
                }
            }
        }
    }
    m
}

fn emit_face(c: &PaddedChunk, m: &mut Mesh, p: [i32; 3], face: usize, color: [u8; 4]) {
    let a = face / 2;
    let positive = face % 2 == 1;
    let (u, v) = ((a + 1) % 3, (a + 2) % 3);
    let pd = c.padded_dims();
    let stride = [1isize, pd[0] as isize, pd[0] as isize * pd[1] as isize];
    let mut nrm = [0.0f32; 3];
    nrm[a] = if positive { 1.0 } else { -1.0 };
    // linear index of the (padded) voxel in front of the face
    let centre = (p[0] + 1) as isize + stride[1] * (p[1] + 1) as isize + stride[2] * (p[2] + 1) as isize;
    let front = centre + if positive { stride[a] } else { -stride[a] };
    let keys = &c.keys;
    let solid = |i: isize| keys.get(i as usize).is_some_and(|&k| k != 0);
    let corners: [(i32, i32); 4] = if positive { [(0, 0), (1, 0), (1, 1), (0, 1)] } else { [(0, 0), (0, 1), (1, 1), (1, 0)] };
    let base = m.vertices.len() as u32;
    let mut ao = [0u8; 4];
    for (k, &(du, dv)) in corners.iter().enumerate() {
        let su = if du == 1 { stride[u] } else { -stride[u] };
        let sv = if dv == 1 { stride[v] } else { -stride[v] };
        ao[k] = ao_level(solid(front + su), solid(front + sv), solid(front + su + sv));
        let mut pos = [p[0] as f32, p[1] as f32, p[2] as f32];
        if positive {
            pos[a] += 1.0;
        }
        pos[u] += du as f32;
        pos[v] += dv as f32;
        m.vertices.push(MeshVertex { position: pos, normal: nrm, color, ao: ao[k] as f32 / 3.0 });
    }
    // flip the diagonal so the brighter pair is interpolated along it
    if ao[0] as u32 + ao[2] as u32 >= ao[1] as u32 + ao[3] as u32 {
        m.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    } else {
        m.indices.extend_from_slice(&[base + 1, base + 2, base + 3, base + 1, base + 3, base]);
    }
}
