mod common;
use common::*;
use voxen::voxel::mesh::cubes::{face_flags, mesh_cubes, visible_quads};
use voxen::voxel::mesh::greedy::{greedy_quads, mesh_greedy};
use voxen::voxel::mesh::surface_nets::{buffer_to_mesh, mesh_occupancy, surface_nets, SurfaceNetsBuffer};
use voxen::voxel::mesh::*;

#[test]
fn cube_and_greedy_meshes_of_closed_shapes_are_watertight() {
    for kind in ["sphere", "terrain"] {
        let mut c = chunk(kind, 16);
        // clear the border so every shape is closed inside the chunk
        let d = c.padded_dims();
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    if [x, y, z].iter().zip(d.iter()).any(|(&p, &n)| p == 0 || p == n - 1) {
                        let i = c.index([x, y, z]);
                        c.keys[i] = 0;
                    }
                }
            }
        }
        let cubes = mesh_cubes(&c);
        assert!(cubes.triangle_count() > 0);
        assert_eq!(lattice_open_edges(&cubes), 0, "{kind} cubes");
        assert_eq!(open_edges(&cubes), 0, "{kind} cubes exact");
        let greedy = mesh_greedy(&c);
        assert!(greedy.triangle_count() < cubes.triangle_count());
        assert_eq!(lattice_open_edges(&greedy), 0, "{kind} greedy");
        if kind == "sphere" {
            // (naive surface nets is not manifold on every block configuration; a ball is)
            let sn = mesh_occupancy(&c);
            assert_eq!(open_edges(&sn), 0, "{kind} surface nets");
        }
        for v in cubes.vertices.iter().chain(&greedy.vertices) {
            let l: f32 = v.normal.iter().map(|c| c * c).sum();
            assert!((l - 1.0).abs() < 1e-6);
        }
    }
}

#[test]
fn face_flags_and_ambient_occlusion() {
    let mut c = PaddedChunk::new([3, 3, 3]);
    // floor 3×3 at z=1 (padded), one voxel on top at the centre
    for y in 1..=3 {
        for x in 1..=3 {
            let i = c.index([x, y, 1]);
            c.keys[i] = 7;
        }
    }
    let i = c.index([2, 2, 2]);
    c.keys[i] = 9;
    let f = face_flags(&c);
    assert_eq!(f[0].count_ones(), 4); // corner floor voxel: -x, -y, -z, +z
    assert_eq!(f[4], 1 << 4); // centre floor voxel: only -z (top covered, sides by neighbours)
    let m = mesh_cubes(&c);
    // floor top faces next to the centre cube are occluded at the shared corners
    let occluded = m.vertices.iter().filter(|v| v.normal == [0.0, 0.0, 1.0] && v.position[2] == 1.0 && v.ao < 1.0).count();
    assert!(occluded >= 8, "{occluded}");
    assert!(m.vertices.iter().all(|v| (0.0..=1.0).contains(&v.ao)));
}

#[test]
fn greedy_quads_not_more_than_block_mesh() {
    let mut buf = block_mesh::GreedyQuadsBuffer::new(0);
    for kind in ["terrain", "noise", "sphere"] {
        for n in [16, 32, 64] {
            let c = chunk(kind, n);
            let mut q = Vec::new();
            greedy_quads(&c, &mut q);
            let theirs = peers::block_mesh_greedy(&peers::to_bv(&c.keys), c.padded_dims(), &mut buf);
            assert!(q.len() <= theirs, "{kind} {n}: ours {} > block-mesh {}", q.len(), theirs);
            // same covered face area as visible faces
            let area: u32 = q.iter().map(|q| q.w * q.h).sum();
            let faces: u32 = face_flags(&c).iter().map(|f| f.count_ones()).sum();
            assert_eq!(area, faces, "{kind} {n}");
            let mut ub = block_mesh::UnitQuadBuffer::new();
            assert_eq!(faces as usize, peers::block_mesh_visible(&peers::to_bv(&c.keys), c.padded_dims(), &mut ub));
            let mut vq = Vec::new();
            visible_quads(&c, &mut vq);
            assert_eq!(vq.len(), faces as usize);
        }
    }
}

#[test]
fn surface_nets_match_fast_surface_nets_topology() {
    for n in [12u32, 20, 34] {
        let sdf = sphere_sdf(n);
        let mut ours = SurfaceNetsBuffer::default();
        surface_nets(&sdf, [n; 3], &mut ours);
        let mut theirs = fast_surface_nets::SurfaceNetsBuffer::default();
        peers::fsn(&sdf, n, &mut theirs);
        assert_eq!(ours.positions.len(), theirs.positions.len(), "n={n}");
        assert_eq!(ours.indices.len(), theirs.indices.len(), "n={n}");
        // same cells with the same vertex positions
        let mut a: Vec<([u32; 3], [f32; 3])> = ours.cells.iter().copied().zip(ours.positions.iter().copied()).collect();
        let mut b: Vec<([u32; 3], [f32; 3])> =
            theirs.surface_points.iter().copied().zip(theirs.positions.iter().copied()).collect();
        a.sort_by_key(|x| x.0);
        b.sort_by_key(|x| x.0);
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.0, y.0);
            for k in 0..3 {
                assert!((x.1[k] - y.1[k]).abs() < 1e-4, "{x:?} {y:?}");
            }
        }
        // same triangles as sets of cells (orientation included)
        let tri_cells = |cells: &[[u32; 3]], idx: &[u32]| {
            let mut t: Vec<[[u32; 3]; 3]> = idx
                .chunks_exact(3)
                .map(|t| {
                    let c = [cells[t[0] as usize], cells[t[1] as usize], cells[t[2] as usize]];
                    // rotate so the smallest cell is first (keeps winding)
                    let m = (0..3).min_by_key(|&i| c[i]).unwrap_or(0);
                    [c[m], c[(m + 1) % 3], c[(m + 2) % 3]]
                })
                .collect();
            t.sort();
            t
        };
        assert_eq!(tri_cells(&ours.cells, &ours.indices), tri_cells(&theirs.surface_points, &theirs.indices), "n={n}");
        assert_eq!(open_edges(&buffer_to_mesh(&ours, [255; 4], [0.0; 3])), 0);
    }
}

#[test]
fn mesh_volume_over_chunks_is_watertight() {
    use voxen::voxel::{DenseGrid, Voxel, VoxelWrite};
    let mut g = DenseGrid::new([40, 36, 34]);
    for z in 3..30 {
        for y in 2..33 {
            for x in 5..38 {
                g.set([x, y, z], Voxel::from_rgba([(x * 6) as u8, 100, 100, 255]));
            }
        }
    }
    for m in [Method::Cubes, Method::Greedy] {
        let mesh = mesh_volume(&g, m);
        assert_eq!(lattice_open_edges(&mesh), 0, "{m:?}");
    }
}

// ---- binary greedy meshing on masked chunks (issue 15 items 1 and 2) ----

use voxen::voxel::mesh::binary::{binary_quads, quad_corner_ao, MaskedChunk, QuadOptions};
use voxen::voxel::mesh::cubes::{ao_level, mesh_cubes_reference};
use voxen::voxel::mesh::greedy::{quads_to_mesh, Quad};

fn sorted(mut q: Vec<Quad>) -> Vec<(u8, [u32; 3], u32, u32, u32, u8)> {
    let mut v: Vec<_> = q.drain(..).map(|q| (q.face, q.min, q.w, q.h, q.key, q.ao)).collect();
    v.sort();
    v
}

fn masked(kind: &str, n: u32) -> (PaddedChunk, MaskedChunk) {
    let c = chunk(kind, n);
    let m = MaskedChunk::from_padded(&c).expect("side <= 62");
    (c, m)
}

/// Brute-force AO level of corner (du, dv) of face `face` of padded voxel `p`.
fn brute_ao(c: &PaddedChunk, p: [i32; 3], face: usize, du: u32, dv: u32) -> u8 {
    let a = face / 2;
    let (u, v) = ((a + 1) % 3, (a + 2) % 3);
    let mut front = p;
    front[a] += if face % 2 == 1 { 1 } else { -1 };
    let solid = |q: [i32; 3]| c.key(q) != 0;
    let mut pu = front;
    pu[u] += if du == 1 { 1 } else { -1 };
    let mut pv = front;
    pv[v] += if dv == 1 { 1 } else { -1 };
    let mut pc = pu;
    pc[v] = pv[v];
    ao_level(solid(pu), solid(pv), solid(pc))
}

/// Every exposed face is covered by exactly one quad, no quad covers a hidden face or a face
/// of another key, and (with AO) every covered unit face has the quad's corner AO.
fn check_cover(c: &PaddedChunk, quads: &[Quad], ao: bool, what: &str) {
    use std::collections::HashMap;
    let s = c.size;
    let mut covered: HashMap<([i32; 3], u8), u32> = HashMap::new();
    for q in quads {
        let a = (q.face / 2) as usize;
        let (u, v) = ((a + 1) % 3, (a + 2) % 3);
        for du in 0..q.w {
            for dv in 0..q.h {
                let mut p = q.min.map(|x| x as i32 + 1);
                p[u] += du as i32;
                p[v] += dv as i32;
                assert_eq!(c.key(p), q.key, "{what}: quad {q:?} covers a voxel of another key at {p:?}");
                let mut n = p;
                n[a] += if q.face % 2 == 1 { 1 } else { -1 };
                assert_eq!(c.key(n), 0, "{what}: quad {q:?} covers a hidden face at {p:?}");
                *covered.entry((p, q.face)).or_insert(0) += 1;
                if ao {
                    for cu in 0..2 {
                        for cv in 0..2 {
                            assert_eq!(
                                brute_ao(c, p, q.face as usize, cu, cv),
                                quad_corner_ao(q, cu, cv),
                                "{what}: AO of corner ({cu},{cv}) of face {} at {p:?} in {q:?}",
                                q.face
                            );
                        }
                    }
                } else {
                    assert_eq!(q.ao, 0xFF);
                }
            }
        }
    }
    let mut exposed = 0;
    for z in 1..=s[2] as i32 {
        for y in 1..=s[1] as i32 {
            for x in 1..=s[0] as i32 {
                let p = [x, y, z];
                if c.key(p) == 0 {
                    continue;
                }
                for f in 0..6u8 {
                    let a = (f / 2) as usize;
                    let mut n = p;
                    n[a] += if f % 2 == 1 { 1 } else { -1 };
                    if c.key(n) == 0 {
                        exposed += 1;
                        assert_eq!(covered.get(&(p, f)).copied().unwrap_or(0), 1, "{what}: face {f} of {p:?}");
                    }
                }
            }
        }
    }
    assert_eq!(covered.len(), exposed, "{what}");
}

#[test]
fn binary_quads_equal_greedy_quads_and_cover_every_face_once() {
    let mut buf = block_mesh::GreedyQuadsBuffer::new(0);
    for kind in ["terrain", "noise", "sphere"] {
        for n in [7u32, 16, 33, 62] {
            let (c, m) = masked(kind, n);
            let mut ours = Vec::new();
            binary_quads(&m, QuadOptions::default(), &mut ours);
            check_cover(&c, &ours, false, &format!("{kind} {n} binary"));
            let theirs = peers::block_mesh_greedy(&peers::to_bv(&c.keys), c.padded_dims(), &mut buf);
            assert!(ours.len() <= theirs, "{kind} {n}: {} > block-mesh {theirs}", ours.len());
            let mut today = Vec::new();
            greedy_quads(&c, &mut today);
            assert_eq!(sorted(ours), sorted(today), "{kind} {n}: same quads as greedy_quads");
        }
    }
}

#[test]
fn binary_quads_non_cubic_chunk() {
    let mut c = PaddedChunk::new([62, 20, 41]);
    let mut rng = Rng(7);
    for k in c.keys.iter_mut() {
        *k = if rng.below(3) == 0 { 1 + rng.below(2) } else { 0 };
    }
    let m = MaskedChunk::from_padded(&c).expect("size");
    for opts in [QuadOptions { ao: false, merge: true }, QuadOptions { ao: true, merge: true }, QuadOptions { ao: true, merge: false }] {
        let mut q = Vec::new();
        binary_quads(&m, opts, &mut q);
        check_cover(&c, &q, opts.ao, &format!("non-cubic {opts:?}"));
    }
    assert!(MaskedChunk::new([63, 1, 1]).is_none());
}

#[test]
fn ao_quads_merge_only_equal_ao_and_match_unit_faces() {
    for kind in ["terrain", "noise", "sphere"] {
        for n in [16u32, 62] {
            let (c, m) = masked(kind, n);
            let mut q = Vec::new();
            binary_quads(&m, QuadOptions { ao: true, merge: true }, &mut q);
            check_cover(&c, &q, true, &format!("{kind} {n} ao"));
            let mut units = Vec::new();
            binary_quads(&m, QuadOptions { ao: true, merge: false }, &mut units);
            check_cover(&c, &units, true, &format!("{kind} {n} ao units"));
            assert!(units.iter().all(|q| q.w == 1 && q.h == 1));
            let mut plain = Vec::new();
            binary_quads(&m, QuadOptions::default(), &mut plain);
            assert!(plain.len() <= q.len() && q.len() <= units.len());
            eprintln!("{kind} {n}: quads {} plain, {} with AO, {} unit faces", plain.len(), q.len(), units.len());
            if kind != "noise" {
                // AO splits merges (62³: the bumpy sine terrain 14 371 quads for 15 320 faces,
                // the ball 8 142 for 11 616, 5 022 without AO)
                let max = if n == 62 && kind == "sphere" { units.len() * 3 / 4 } else { units.len() - 1 };
                assert!(q.len() <= max, "{kind} {n}: AO quads still merge ({} of {})", q.len(), units.len());
                assert!(q.iter().any(|q| q.ao != 0xFF), "{kind} {n}: some faces are occluded");
            }
            // the AO mesh of the unit quads is the cubes mesh, face for face
            let a = quads_to_mesh(&units);
            let b = mesh_cubes(&c);
            assert_eq!(a.triangle_count(), b.triangle_count());
            let key = |m: &Mesh| {
                let mut f: Vec<Vec<[u32; 5]>> = m
                    .indices
                    .chunks_exact(6)
                    .map(|t| {
                        let mut v: Vec<[u32; 5]> = t
                            .iter()
                            .map(|&i| {
                                let v = m.vertices[i as usize];
                                [v.position[0].to_bits(), v.position[1].to_bits(), v.position[2].to_bits(), v.ao.to_bits(), u32::from_le_bytes(v.color)]
                            })
                            .collect();
                        v.sort();
                        v
                    })
                    .collect();
                f.sort();
                f
            };
            assert_eq!(key(&a), key(&b), "{kind} {n}: AO unit quads = cubes mesh (positions, AO, diagonals)");
        }
    }
}

#[test]
fn fast_cubes_mesher_equals_the_reference() {
    for kind in ["terrain", "noise", "sphere"] {
        for n in [5u32, 16, 64] {
            let c = chunk(kind, n);
            assert_eq!(mesh_cubes(&c), mesh_cubes_reference(&c), "{kind} {n}");
        }
    }
    let mut c = PaddedChunk::new([70, 9, 30]);
    let mut rng = Rng(3);
    for k in c.keys.iter_mut() {
        *k = if rng.below(2) == 0 { 5 } else { 0 };
    }
    assert_eq!(mesh_cubes(&c), mesh_cubes_reference(&c), "70x9x30");
}

#[test]
fn edited_masked_chunk_meshes_like_a_rebuilt_one() {
    let (_, mut m) = masked("terrain", 62);
    let mut rng = Rng(99);
    for step in 0..6 {
        // a box brush of random size, adding or removing, ring voxels included
        let lo = [rng.below(60), rng.below(60), rng.below(60)];
        let ext = [1 + rng.below(8), 1 + rng.below(8), 1 + rng.below(8)];
        let key = if step % 2 == 0 { 0 } else { 0xff00_00ff };
        for z in lo[2]..(lo[2] + ext[2]).min(64) {
            for y in lo[1]..(lo[1] + ext[1]).min(64) {
                for x in lo[0]..(lo[0] + ext[0]).min(64) {
                    m.set([x, y, z], key);
                }
            }
        }
        let padded = m.to_padded();
        let mut ours = Vec::new();
        binary_quads(&m, QuadOptions::default(), &mut ours);
        check_cover(&padded, &ours, false, &format!("edit {step}"));
        let mut rebuilt = Vec::new();
        greedy_quads(&padded, &mut rebuilt);
        assert_eq!(sorted(ours), sorted(rebuilt), "edit {step}");
    }
}

// ---- marching cubes (issue 15 item 5) ----

use voxen::voxel::mesh::marching_cubes::{marching_cubes, mc_buffer_to_mesh, MarchingCubesBuffer};

fn signed_volume(m: &Mesh) -> f64 {
    m.indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| m.vertices[t[k] as usize].position.map(|v| v as f64));
            (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0
        })
        .sum()
}

#[test]
fn marching_cubes_is_watertight_and_outward_on_closed_fields() {
    let mut buf = MarchingCubesBuffer::default();
    for n in [8u32, 21, 40] {
        let sdf = sphere_sdf(n);
        marching_cubes(&sdf, [n; 3], &mut buf);
        let m = mc_buffer_to_mesh(&buf, [255; 4], [0.0; 3]);
        assert!(m.triangle_count() > 0);
        assert_eq!(open_edges(&m), 0, "sphere {n}");
        let r = n as f64 * 0.35;
        let want = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let got = signed_volume(&m);
        // linear crossings cut chords inside a convex surface: 7 % low at r = 2.8, ~1 % at r = 7
        let tol = if n < 16 { 0.1 } else { 0.03 };
        assert!((got - want).abs() < tol * want, "sphere {n}: volume {got} vs {want}");
        // normals point away from the centre
        let c = (n as f32 - 1.0) * 0.5;
        for (p, nr) in buf.positions.iter().zip(&buf.normals) {
            let d = [p[0] - c, p[1] - c, p[2] - c];
            assert!(d[0] * nr[0] + d[1] * nr[1] + d[2] * nr[2] > 0.0);
        }
    }
    // random fields (every ambiguous face and cell configuration occurs), closed by a positive
    // border; no sample is exactly 0 so no two lattice edges share a vertex position
    let mut rng = Rng(5);
    for (n, p_inside) in [(12u32, 0.5f32), (16, 0.3), (16, 0.7)] {
        let idx = |x: u32, y: u32, z: u32| (x + n * (y + n * z)) as usize;
        let mut f = vec![1.0f32; (n * n * n) as usize];
        for z in 1..n - 1 {
            for y in 1..n - 1 {
                for x in 1..n - 1 {
                    let v = rng.range(0.05, 1.0);
                    f[idx(x, y, z)] = if rng.f32() < p_inside { -v } else { v };
                }
            }
        }
        marching_cubes(&f, [n; 3], &mut buf);
        let m = mc_buffer_to_mesh(&buf, [255; 4], [0.0; 3]);
        assert_eq!(open_edges(&m), 0, "noise {n} {p_inside}");
        assert!(signed_volume(&m) > 0.0, "noise {n} {p_inside}: outward");
        // one vertex per sign-changing lattice edge
        let mut crossings = 0;
        for z in 0..n {
            for y in 0..n {
                for x in 0..n {
                    let s = f[idx(x, y, z)] < 0.0;
                    crossings += (x + 1 < n && s != (f[idx(x + 1, y, z)] < 0.0)) as usize;
                    crossings += (y + 1 < n && s != (f[idx(x, y + 1, z)] < 0.0)) as usize;
                    crossings += (z + 1 < n && s != (f[idx(x, y, z + 1)] < 0.0)) as usize;
                }
            }
        }
        // one vertex per sign-changing lattice edge, plus the centroids of the few loops no
        // fan can triangulate without a diagonal on a cube face
        assert!(buf.positions.len() >= crossings && buf.positions.len() < crossings + crossings / 10, "noise {n} {p_inside}");
    }
}
