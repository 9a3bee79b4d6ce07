#![allow(clippy::needless_range_loop)]
mod common;
use common::Rng;
use voxen::voxel::dda::*;
use voxen::voxel::{BrickMap, DenseGrid, DensityGrid, Voxel, VoxelRead, VoxelWrite};

fn random_grid(rng: &mut Rng, dims: [u32; 3], p: f32) -> (DenseGrid, BrickMap) {
    let mut d = DenseGrid::new(dims);
    let mut b = BrickMap::new(dims);
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                if rng.f32() < p {
                    d.set([x, y, z], Voxel::from_rgba([1; 4]));
                    b.set([x, y, z], Voxel::from_rgba([1; 4]));
                }
            }
        }
    }
    (d, b)
}

/// Fine-step reference marcher: first sample point inside an occupied voxel.
fn brute(v: &dyn VoxelRead, r: &Ray, t_max: f32, dt: f32) -> Option<([u32; 3], f32)> {
    let d = v.dims();
    let mut t = 0.0f32;
    while t <= t_max {
        let p = [0, 1, 2].map(|k| r.origin[k] + r.dir[k] * t);
        if (0..3).all(|k| p[k] >= 0.0 && p[k] < d[k] as f32) {
            let c = p.map(|x| x.floor() as u32);
            if v.is_occupied(c) {
                return Some((c, t));
            }
        }
        t += dt;
    }
    None
}

/// Length of the ray inside the closed voxel box (how "grazing" the hit is).
fn chord(r: &Ray, c: [u32; 3]) -> f32 {
    let mut t0 = f32::NEG_INFINITY;
    let mut t1 = f32::INFINITY;
    for k in 0..3 {
        let (lo, hi) = (c[k] as f32, c[k] as f32 + 1.0);
        if r.dir[k] == 0.0 {
            if r.origin[k] < lo || r.origin[k] > hi {
                return 0.0;
            }
            continue;
        }
        let (mut a, mut b) = ((lo - r.origin[k]) / r.dir[k], (hi - r.origin[k]) / r.dir[k]);
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        t0 = t0.max(a);
        t1 = t1.min(b);
    }
    (t1 - t0).max(0.0)
}

#[test]
fn random_rays_match_fine_marcher_dense_and_bricks() {
    let mut rng = Rng(99);
    let dims = [20, 17, 23];
    let (dense, bricks) = random_grid(&mut rng, dims, 0.02);
    let dt = 1e-3;
    let mut hits = 0;
    for i in 0..400 {
        let origin = if i % 2 == 0 {
            [0, 1, 2].map(|k| rng.range(0.0, dims[k] as f32))
        } else {
            [0, 1, 2].map(|k| rng.range(-10.0, dims[k] as f32 + 10.0))
        };
        let mut dir = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
        if i % 7 == 0 {
            dir[i % 3] = 0.0;
        }
        let l = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        if l < 1e-3 {
            continue;
        }
        let r = Ray { origin, dir: dir.map(|c| c / l) };
        let a = raycast(&dense, &r, 0.0, 100.0);
        let b = raycast_bricks(&bricks, &r, 0.0, 100.0);
        assert_eq!(a.map(|h| (h.voxel, h.normal)), b.map(|h| (h.voxel, h.normal)), "ray {r:?}");
        if let (Some(a), Some(b)) = (a, b) {
            assert!((a.t - b.t).abs() < 1e-4);
        }
        let reference = brute(&dense, &r, 100.0, dt);
        match (a, reference) {
            (Some(h), Some((c, tb))) => {
                hits += 1;
                assert!(dense.is_occupied(h.voxel));
                if h.voxel != c {
                    // only allowed when the DDA voxel is merely grazed (chord shorter than dt)
                    assert!(chord(&r, h.voxel) < 2.0 * dt, "ray {r:?}: dda {h:?} brute {c:?}");
                } else {
                    assert!(tb >= h.t - 1e-4 && tb <= h.t + 2.0 * dt, "t {} vs {}", h.t, tb);
                }
            }
            (Some(h), None) => assert!(chord(&r, h.voxel) < 2.0 * dt, "brute missed {h:?}"),
            (None, Some((c, _))) => panic!("dda missed {c:?} for {r:?}"),
            (None, None) => {}
        }
    }
    assert!(hits > 50, "{hits}");
}

#[test]
fn axis_parallel_boundary_inside_and_miss() {
    let mut g = DenseGrid::new([8; 3]);
    g.set([5, 2, 2], Voxel::from_rgba([1; 4]));
    g.set([2, 2, 2], Voxel::from_rgba([1; 4]));
    let b = BrickMap::from_read(&g);
    let cases = [
        // from outside along +x: enters through x=0, hits (2,2,2) at t=2+3 with normal -x
        (Ray { origin: [-3.0, 2.5, 2.5], dir: [1.0, 0.0, 0.0] }, Some(([2, 2, 2], [-1, 0, 0], 5.0))),
        // starting exactly on the boundary x = 0
        (Ray { origin: [0.0, 2.5, 2.5], dir: [1.0, 0.0, 0.0] }, Some(([2, 2, 2], [-1, 0, 0], 2.0))),
        // starting exactly on the boundary x = 5 moving -x: belongs to voxel 4, hits (2,2,2)
        (Ray { origin: [5.0, 2.5, 2.5], dir: [-1.0, 0.0, 0.0] }, Some(([2, 2, 2], [1, 0, 0], 2.0))),
        // starting on x = 5 moving +x: inside (5,2,2) at t=0, normal 0
        (Ray { origin: [5.0, 2.5, 2.5], dir: [1.0, 0.0, 0.0] }, Some(([5, 2, 2], [0, 0, 0], 0.0))),
        // on the grid's max face moving in
        (Ray { origin: [8.0, 2.5, 2.5], dir: [-1.0, 0.0, 0.0] }, Some(([5, 2, 2], [1, 0, 0], 2.0))),
        // starting inside an occupied voxel
        (Ray { origin: [2.5, 2.5, 2.5], dir: [0.0, 1.0, 0.0] }, Some(([2, 2, 2], [0, 0, 0], 0.0))),
        // along a voxel edge line y = 2, z = 2 (closed-box contact counts)
        (Ray { origin: [-1.0, 2.0, 2.0], dir: [1.0, 0.0, 0.0] }, Some(([2, 2, 2], [-1, 0, 0], 3.0))),
        // missing the grid
        (Ray { origin: [-1.0, 9.0, 2.5], dir: [1.0, 0.0, 0.0] }, None),
        (Ray { origin: [-1.0, -1.0, -1.0], dir: [-1.0, 0.0, 0.0] }, None),
        (Ray { origin: [1.0, 1.0, 1.0], dir: [0.0, 0.0, 0.0] }, None),
        (Ray { origin: [f32::NAN, 1.0, 1.0], dir: [1.0, 0.0, 0.0] }, None),
    ];
    for (r, want) in cases {
        for hit in [raycast(&g, &r, 0.0, 100.0), raycast_bricks(&b, &r, 0.0, 100.0)] {
            assert_eq!(hit.map(|h| (h.voxel, h.normal, h.t)), want, "{r:?}");
        }
    }
}

#[test]
fn empty_bricks_are_skipped() {
    let mut b = BrickMap::new([256, 8, 8]);
    b.set([250, 3, 3], Voxel::from_rgba([1; 4]));
    let r = Ray { origin: [-0.5, 3.5, 3.5], dir: [1.0, 0.0, 0.0] };
    let h = raycast_bricks(&b, &r, 0.0, 1000.0).expect("hit");
    assert_eq!(h.voxel, [250, 3, 3]);
    assert!((h.t - 250.5).abs() < 1e-4);
}

#[test]
fn density_march_matches_fine_integration() {
    let dims = [16, 16, 16];
    let g = DensityGrid::from_fn(dims, |p| ((p[0] * 7 + p[1] * 3 + p[2]) % 5) as f32 * 0.05);
    let mut rng = Rng(5);
    for _ in 0..30 {
        let o = [rng.range(-4.0, 20.0), rng.range(-4.0, 20.0), -2.0];
        let d = [rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), 1.0];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let r = Ray { origin: o, dir: d.map(|c| c / l) };
        let m = march_density(&g, &r, 0.0, 100.0, |v| v, 2.0);
        // fine midpoint integration of the same piecewise-constant field
        let dt = 1e-3f32;
        let mut tau = 0.0f64;
        let mut t = dt * 0.5;
        while t < 100.0 {
            let p = [0, 1, 2].map(|k| r.origin[k] + r.dir[k] * t);
            if (0..3).all(|k| p[k] >= 0.0 && p[k] < 16.0) {
                tau += g.get(p.map(|x| x as u32)).unwrap_or(0.0) as f64 * dt as f64;
            }
            t += dt;
        }
        let want = 1.0 - (-tau).exp();
        assert!((m.alpha as f64 - want).abs() < 5e-3, "{} vs {}", m.alpha, want);
    }
    // early termination
    let solid = DensityGrid::new(dims, 10.0);
    let r = Ray { origin: [-1.0, 8.5, 8.5], dir: [1.0, 0.0, 0.0] };
    let m = march_density(&solid, &r, 0.0, 100.0, |v| v, 0.99);
    assert!(m.alpha >= 0.99 && m.steps <= 2, "{m:?}");
}
