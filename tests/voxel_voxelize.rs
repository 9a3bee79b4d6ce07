mod common;
use common::*;
use std::sync::Arc;
use voxen::voxel::input::{load_model, TextureRgba8, VoxelizeInput};
use voxen::voxel::tribox::{closest_point_barycentric, tri_box_overlap, TriBox};
use voxen::voxel::voxelize::*;
use voxen::voxel::{VoxelRead, VoxelWrite};

fn mesh(p: Vec<[f32; 3]>, i: Vec<u32>) -> VoxelizeInput {
    VoxelizeInput { positions: p, indices: i, uvs: None, texture: None, base_color: [1.0; 4], emissive: [0.0; 3] }
}

fn occupancy(v: &Voxelized) -> Vec<u64> {
    let d = v.voxels.dims();
    let mut o: Vec<u64> = v
        .voxels
        .sorted_voxels()
        .iter()
        .map(|(p, _)| p[0] as u64 + d[0] as u64 * (p[1] as u64 + d[1] as u64 * p[2] as u64))
        .collect();
    o.sort_unstable();
    o
}

fn opts_box(dims: [u32; 3], lo: [f32; 3], hi: [f32; 3]) -> VoxelizeOptions {
    VoxelizeOptions { resolution: Resolution::Dims(dims), bounds: Some((lo, hi)), solid: false, allow_open: false }
}

#[test]
fn tribox_closed_rule_and_degenerates() {
    // triangle in plane x = 1 touches the closed unit boxes at x in [0,1] and [1,2]
    let t = [[1.0, 0.2, 0.2], [1.0, 0.8, 0.2], [1.0, 0.2, 0.8]];
    assert!(tri_box_overlap(t, [0.5; 3], [0.5; 3]));
    assert!(tri_box_overlap(t, [1.5, 0.5, 0.5], [0.5; 3]));
    assert!(!tri_box_overlap(t, [2.5, 0.5, 0.5], [0.5; 3]));
    // vertex exactly on a corner
    let t = [[1.0, 1.0, 1.0], [3.0, 1.5, 1.2], [2.0, 3.0, 1.7]];
    assert!(tri_box_overlap(t, [0.5; 3], [0.5; 3]));
    // point triangle: hit only boxes containing the point
    let p = [[0.3, 0.4, 0.5]; 3];
    assert!(tri_box_overlap(p, [0.5; 3], [0.5; 3]));
    assert!(!tri_box_overlap(p, [1.5, 0.5, 0.5], [0.5; 3]));
    // collinear segment along the box diagonal's neighbour: passes near but not through box (1,0,0)
    let s = [[0.0, 0.0, 0.0], [0.5, 0.5, 0.5], [1.0, 1.0, 1.0]];
    assert!(tri_box_overlap(s, [0.5; 3], [0.5; 3]));
    assert!(tri_box_overlap(s, [1.5, 1.5, 1.5], [0.5; 3])); // touches the corner (1,1,1)
    let s2 = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.9, 0.1, 0.1]];
    assert!(!tri_box_overlap(s2, [1.5, 0.5, 0.5], [0.5; 3]));
    // segment whose bounds overlap the box but which misses it (needs an edge × box axis)
    let s3 = [[0.0, 2.0, 0.5], [0.0, 2.0, 0.5], [2.0, 0.0, 0.5]];
    assert!(!tri_box_overlap(s3, [0.5, 0.5, 0.5], [0.45; 3]));
    // non-finite input never hits
    assert!(TriBox::new([f32::NAN, 0.0, 0.0], [1.0; 3], [0.0; 3]).is_none());
    // closest point on degenerate triangles is finite
    let w = closest_point_barycentric([5.0, 1.0, 0.0], [0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]);
    assert!(w.iter().all(|x| x.is_finite()));
    let w = closest_point_barycentric([5.0, 1.0, 0.0], [1.0; 3], [1.0; 3], [1.0; 3]);
    assert!(w.iter().all(|x| x.is_finite()));
}

#[test]
fn random_meshes_equal_brute_force() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for case in 0..40 {
        let dims = [5 + rng.below(12), 5 + rng.below(12), 5 + rng.below(12)];
        let hi = dims.map(|d| d as f32);
        let mut p = Vec::new();
        let ntri = 1 + rng.below(12);
        for _ in 0..ntri * 3 {
            let mut v = [0, 1, 2].map(|k| rng.range(-1.0, hi[k] + 1.0));
            // snap some coordinates to the voxel lattice to exercise face/edge/corner contacts
            for c in v.iter_mut() {
                if rng.below(3) == 0 {
                    *c = c.round();
                }
            }
            p.push(v);
        }
        // degenerate triangles: repeated and collinear vertices
        if case % 4 == 0 {
            let a = p[0];
            p.push(a);
            p.push(a);
            p.push([a[0] + 2.0, a[1], a[2]]);
            p.push(a);
            p.push([a[0] + 1.0, a[1] + 1.0, a[2] + 1.0]);
            p.push([a[0] + 2.0, a[1] + 2.0, a[2] + 2.0]);
        }
        let idx: Vec<u32> = (0..p.len() as u32).collect();
        let input = vec![mesh(p, idx)];
        let opts = opts_box(dims, [0.0; 3], hi);
        let v = voxelize(&input, &opts).expect("voxelize");
        let tris = grid_triangles(&input, &v.mapping);
        let reference = voxelize_brute_force(&tris, dims);
        assert_eq!(occupancy(&v), reference, "case {case} dims {dims:?}");
    }
}

#[test]
fn random_meshes_multi_region_equal_brute_force() {
    // A grid larger than one 64³ region, with a few large triangles crossing region borders.
    let mut rng = Rng(77);
    let dims = [70, 66, 68];
    let hi = dims.map(|d| d as f32);
    let p: Vec<[f32; 3]> = (0..9).map(|_| [0, 1, 2].map(|k| rng.range(0.0, hi[k]))).collect();
    let input = vec![mesh(p, (0..9).collect())];
    let v = voxelize(&input, &opts_box(dims, [0.0; 3], hi)).expect("voxelize");
    let tris = grid_triangles(&input, &v.mapping);
    assert_eq!(occupancy(&v), voxelize_brute_force(&tris, dims));
}

#[test]
fn axis_aligned_face_on_voxel_boundary_cuda_voxelizer_7() {
    // quad in plane x = 4 of an 8³ grid covering y,z in [2,6]
    let p = vec![[4.0, 2.0, 2.0], [4.0, 6.0, 2.0], [4.0, 6.0, 6.0], [4.0, 2.0, 6.0]];
    let input = vec![mesh(p, vec![0, 1, 2, 0, 2, 3])];
    let v = voxelize(&input, &opts_box([8; 3], [0.0; 3], [8.0; 3])).expect("voxelize");
    // closed boxes: voxels x=3 and x=4, y,z in 1..=6 (faces at y=2 / y=6 touch y=1 and y=6)
    for z in 0..8 {
        for y in 0..8 {
            for x in 0..8 {
                let expect = (x == 3 || x == 4) && (1..=6).contains(&y) && (1..=6).contains(&z);
                assert_eq!(v.voxels.is_occupied([x, y, z]), expect, "{x} {y} {z}");
            }
        }
    }
}

#[test]
fn thin_diagonal_triangle_has_no_holes_cuda_voxelizer_61() {
    let p = vec![[0.1, 0.2, 0.3], [31.7, 30.9, 29.8], [31.72, 30.95, 29.9]];
    let input = vec![mesh(p.clone(), vec![0, 1, 2])];
    let v = voxelize(&input, &opts_box([32; 3], [0.0; 3], [32.0; 3])).expect("voxelize");
    // every sample point on the sliver lies in an occupied voxel
    for i in 0..=2000 {
        let t = i as f32 / 2000.0;
        for s in [0.0f32, 0.5, 1.0] {
            let q = [0, 1, 2].map(|k| p[0][k] + t * ((1.0 - s) * (p[1][k] - p[0][k]) + s * (p[2][k] - p[0][k])));
            let c = q.map(|x| (x.floor() as u32).min(31));
            assert!(v.voxels.is_occupied(c), "hole at {q:?}");
        }
    }
    let tris = grid_triangles(&input, &v.mapping);
    assert_eq!(occupancy(&v), voxelize_brute_force(&tris, [32; 3]));
}

#[test]
fn cube_8_solid_is_exactly_8x8x8_cuda_voxelizer_64() {
    let (p, i) = box_mesh([0.0; 3], [8.0; 3]);
    let input = vec![mesh(p, i)];
    let mut o = VoxelizeOptions { resolution: Resolution::Cube(8), ..Default::default() };
    let surf = voxelize(&input, &o).expect("surface");
    assert_eq!(surf.voxels.dims(), [8, 8, 8]);
    assert_eq!(surf.voxels.count(), 8 * 8 * 8 - 6 * 6 * 6);
    o.solid = true;
    let solid = voxelize(&input, &o).expect("solid");
    assert_eq!(solid.voxels.count(), 512);
    assert_eq!(solid.voxels.occupied_bounds(), Some(([0; 3], [8; 3])));
}

#[test]
fn solid_sphere_volume_and_open_mesh_error() {
    let (p, i) = sphere_mesh([0.0; 3], 1.0, 48, 24);
    let input = vec![mesh(p.clone(), i.clone())];
    let o = VoxelizeOptions { resolution: Resolution::Cube(32), solid: true, ..Default::default() };
    let v = voxelize(&input, &o).expect("solid sphere");
    let expected = 4.0 / 3.0 * std::f64::consts::PI * 16.0f64.powi(3);
    let n = v.voxels.count() as f64;
    assert!(n > expected && n < expected * 1.4, "count {n} vs volume {expected}");
    // every voxel whose centre is well inside must be set
    for z in 0..32u32 {
        for y in 0..32u32 {
            for x in 0..32u32 {
                let c = [x, y, z].map(|k| k as f32 + 0.5 - 16.0);
                if (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() < 15.0 {
                    assert!(v.voxels.is_occupied([x, y, z]));
                }
            }
        }
    }
    // open mesh: drop two triangles
    let open = vec![mesh(p, i[6..].to_vec())];
    match voxelize(&open, &o) {
        Err(VoxelizeError::NotWatertight { .. }) => {}
        other => panic!("expected NotWatertight, got {:?}", other.map(|v| v.voxels.count())),
    }
    let fallback = VoxelizeOptions { allow_open: true, ..o };
    assert!(voxelize(&open, &fallback).expect("fallback").voxels.count() > 0);
}

#[test]
fn texture_colour_at_closest_point() {
    // quad z=0.5 over [0,4]²; texture 2×2: left half red, right half blue (u < 0.5 red)
    let p = vec![[0.0, 0.0, 0.5], [4.0, 0.0, 0.5], [4.0, 4.0, 0.5], [0.0, 4.0, 0.5]];
    let uv = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let tex = TextureRgba8 { width: 2, height: 2, pixels: vec![255, 0, 0, 255, 0, 0, 255, 255, 255, 0, 0, 255, 0, 0, 255, 255] };
    let input = vec![VoxelizeInput {
        positions: p,
        indices: vec![0, 1, 2, 0, 2, 3],
        uvs: Some(uv),
        texture: Some(Arc::new(tex)),
        base_color: [1.0; 4],
        emissive: [0.0; 3],
    }];
    let v = voxelize(&input, &opts_box([4, 4, 1], [0.0; 3], [4.0, 4.0, 1.0])).expect("voxelize");
    assert_eq!(v.voxels.count(), 16);
    assert_eq!(v.voxels.get([0, 2, 0]).map(|v| v.rgba), Some([255, 0, 0, 255]));
    assert_eq!(v.voxels.get([3, 1, 0]).map(|v| v.rgba), Some([0, 0, 255, 255]));
    let n = v.voxels.get([1, 1, 0]).map(|v| v.normal_f32()).unwrap_or_default();
    assert!((n[2] - 1.0).abs() < 1e-3, "{n:?}");
}

#[test]
fn sparse_memory_grows_with_occupied_bricks() {
    let mut small = voxen::voxel::BrickMap::new([64; 3]);
    let mut big = voxen::voxel::BrickMap::new([4096; 3]);
    for x in 0..64 {
        let v = voxen::voxel::Voxel::from_rgba([1, 2, 3, 4]);
        small.set([x, 3, 3], v);
        big.set([x, 3, 3], v);
    }
    assert_eq!(small.memory_bytes(), big.memory_bytes());
    assert!(big.bytes_per_voxel() < 100.0);
    assert_eq!(big.count(), 64);
    assert_eq!(big.brick_count(), 8);
}

#[test]
fn sponza_obj_low_res() {
    let Some(a) = assets() else { return };
    let input = load_model(&a.join("sponza_dabrovic_obj/sponza.obj")).expect("load sponza");
    let tris: usize = input.iter().map(|m| m.triangle_count()).sum();
    assert!(tris > 60_000, "{tris}");
    let v = voxelize(&input, &VoxelizeOptions { resolution: Resolution::Cube(48), ..Default::default() }).expect("voxelize");
    assert!(v.voxels.count() > 5_000);
    assert!(v.voxels.dims().iter().all(|&d| d <= 48));
}
