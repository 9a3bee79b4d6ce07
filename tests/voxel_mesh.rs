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
