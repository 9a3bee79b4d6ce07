//! Voxel ray traversal after J. Amanatides and A. Woo, "A Fast Voxel Traversal Algorithm for
//! Ray Tracing", Eurographics 1987, over dense storage, over sparse bricks (an empty 8³ brick
//! is crossed in one step of a brick-level DDA), and an opacity-accumulating march for scalar
//! volumes.
//!
//! Rays are in grid coordinates (voxel `p` covers `[p, p+1]`). Robustness rules:
//! * axis-parallel rays: a zero direction component never divides (its next boundary is at
//!   t = ∞);
//! * a ray starting on a voxel boundary belongs to the voxel it moves into (for a negative
//!   direction component the cell is `ceil(x) - 1`);
//! * a ray starting inside the grid reports the start voxel with normal `[0, 0, 0]` and
//!   distance `t_min`; otherwise the normal is the outward normal of the face it entered by;
//! * a ray that misses the grid, or whose direction is zero or non-finite, returns `None`.

use super::bricks::{BrickMap, BRICK};
use super::grid::DensityGrid;
use super::storage::VoxelRead;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: [f32; 3],
    pub dir: [f32; 3],
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    pub voxel: [u32; 3],
    /// Outward normal of the entry face (`[0,0,0]` when the ray starts inside the voxel).
    pub normal: [i32; 3],
    /// Ray parameter at entry into the voxel (distance when `dir` is unit length).
    pub t: f32,
}

/// Slab test against `[0, dims]`: `(t_enter, t_exit, entry axis)` clipped to `[t_min, t_max]`.
pub fn grid_interval(dims: [u32; 3], ray: &Ray, t_min: f32, t_max: f32) -> Option<(f32, f32, Option<usize>)> {
    if !ray.origin.iter().chain(ray.dir.iter()).all(|c| c.is_finite()) || ray.dir == [0.0; 3] {
        return None;
    }
    let mut t0 = t_min;
    let mut t1 = t_max;
    let mut axis = None;
    for k in 0..3 {
        let (o, d, hi) = (ray.origin[k], ray.dir[k], dims[k] as f32);
        if d == 0.0 {
            if o < 0.0 || o > hi {
                return None;
            }
            continue;
        }
        let (mut a, mut b) = ((0.0 - o) / d, (hi - o) / d);
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        if a > t0 {
            t0 = a;
            axis = Some(k);
        }
        t1 = t1.min(b);
    }
    (t0 <= t1).then_some((t0, t1, axis))
}

/// Amanatides–Woo walker over cells of edge `s` (voxel units) in a box of cells `lo..hi`.
struct Walker {
    cell: [i32; 3],
    step: [i32; 3],
    next: [f32; 3],
    delta: [f32; 3],
    lo: [i32; 3],
    hi: [i32; 3],
}

impl Walker {
    fn new(ray: &Ray, t: f32, s: f32, lo: [i32; 3], hi: [i32; 3]) -> Self {
        let mut w = Walker { cell: [0; 3], step: [0; 3], next: [f32::INFINITY; 3], delta: [f32::INFINITY; 3], lo, hi };
        for k in 0..3 {
            let (o, d) = (ray.origin[k], ray.dir[k]);
            let p = (o + d * t) / s;
            let c = if d < 0.0 { p.ceil() - 1.0 } else { p.floor() };
            let c = (c.max(lo[k] as f32).min((hi[k] - 1) as f32)) as i32;
            w.cell[k] = c;
            if d > 0.0 {
                w.step[k] = 1;
                w.delta[k] = s / d;
                w.next[k] = ((c + 1) as f32 * s - o) / d;
            } else if d < 0.0 {
                w.step[k] = -1;
                w.delta[k] = -s / d;
                w.next[k] = (c as f32 * s - o) / d;
            }
        }
        w
    }
    /// Advances to the next cell: returns (entry t, axis) or `None` when leaving the box.
    #[inline]
    fn advance(&mut self) -> Option<(f32, usize)> {
        let k = if self.next[0] <= self.next[1] && self.next[0] <= self.next[2] {
            0
        } else if self.next[1] <= self.next[2] {
            1
        } else {
            2
        };
        let t = self.next[k];
        if !t.is_finite() {
            return None;
        }
        self.cell[k] += self.step[k];
        if self.cell[k] < self.lo[k] || self.cell[k] >= self.hi[k] {
            return None;
        }
        self.next[k] += self.delta[k];
        Some((t, k))
    }
}

fn entry_normal(ray: &Ray, axis: Option<usize>) -> [i32; 3] {
    let mut n = [0; 3];
    if let Some(k) = axis {
        n[k] = if ray.dir[k] > 0.0 { -1 } else { 1 };
    }
    n
}

/// First occupied voxel along the ray within `[t_min, t_max]`, one voxel per step.
pub fn raycast<V: VoxelRead + ?Sized>(v: &V, ray: &Ray, t_min: f32, t_max: f32) -> Option<RayHit> {
    let dims = v.dims();
    let (t0, t1, axis) = grid_interval(dims, ray, t_min, t_max)?;
    let di = dims.map(|d| d as i32);
    let mut w = Walker::new(ray, t0, 1.0, [0; 3], di);
    let mut t = t0;
    let mut normal = entry_normal(ray, axis);
    loop {
        let c = w.cell;
        if v.is_occupied([c[0] as u32, c[1] as u32, c[2] as u32]) {
            return Some(RayHit { voxel: [c[0] as u32, c[1] as u32, c[2] as u32], normal, t });
        }
        let (tn, k) = w.advance()?;
        if tn > t1 {
            return None;
        }
        t = tn;
        normal = [0; 3];
        normal[k] = -w.step[k];
    }
}

/// Two-level traversal of a brick map: a brick-level DDA skips each empty 8³ brick in one
/// step; occupied bricks are walked voxel by voxel. Same results as [`raycast`].
pub fn raycast_bricks(map: &BrickMap, ray: &Ray, t_min: f32, t_max: f32) -> Option<RayHit> {
    let dims = map.dims();
    let (t0, t1, axis) = grid_interval(dims, ray, t_min, t_max)?;
    let bd = map.brick_dims().map(|d| d as i32);
    let s = BRICK as f32;
    let mut bw = Walker::new(ray, t0, s, [0; 3], bd);
    let mut t = t0;
    let mut normal = entry_normal(ray, axis);
    loop {
        let b = bw.cell;
        let bu = [b[0] as u32, b[1] as u32, b[2] as u32];
        if let Some(brick) = map.brick(bu) {
            let lo = [0, 1, 2].map(|k| b[k] * BRICK as i32);
            let hi = [0, 1, 2].map(|k| (lo[k] + BRICK as i32).min(dims[k] as i32));
            let mut w = Walker::new(ray, t, 1.0, lo, hi);
            let mut tv = t;
            let mut nv = normal;
            loop {
                let c = w.cell;
                let l = [(c[0] - lo[0]) as u32, (c[1] - lo[1]) as u32, (c[2] - lo[2]) as u32];
                if brick.occupied(super::bricks::Brick::local_index(l)) {
                    if tv > t1 {
                        return None;
                    }
                    return Some(RayHit { voxel: [c[0] as u32, c[1] as u32, c[2] as u32], normal: nv, t: tv });
                }
                match w.advance() {
                    Some((tn, k)) => {
                        if tn > t1 {
                            return None;
                        }
                        tv = tn;
                        nv = [0; 3];
                        nv[k] = -w.step[k];
                    }
                    None => break,
                }
            }
        }
        let (tn, k) = bw.advance()?;
        if tn > t1 {
            return None;
        }
        t = tn;
        normal = [0; 3];
        normal[k] = -bw.step[k];
    }
}

/// Result of [`march_density`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarchResult {
    /// Accumulated opacity in [0, 1].
    pub alpha: f32,
    /// Parameter where the march stopped (exit, `t_max`, or early termination).
    pub t_end: f32,
    /// Number of voxels visited.
    pub steps: u32,
}

/// Front-to-back opacity accumulation through a scalar volume: each voxel crossed over a
/// length `L` (ray-parameter units) contributes `1 - exp(-sigma(value) L)`. Stops early when the
/// opacity reaches `alpha_stop`.
pub fn march_density(
    grid: &DensityGrid,
    ray: &Ray,
    t_min: f32,
    t_max: f32,
    sigma: impl Fn(f32) -> f32,
    alpha_stop: f32,
) -> MarchResult {
    let Some((t0, t1, _)) = grid_interval(grid.dims, ray, t_min, t_max) else {
        return MarchResult { alpha: 0.0, t_end: t_min, steps: 0 };
    };
    let di = grid.dims.map(|d| d as i32);
    let mut w = Walker::new(ray, t0, 1.0, [0; 3], di);
    let mut t = t0;
    let mut transmittance = 1.0f32;
    let mut steps = 0;
    loop {
        let c = w.cell;
        let v = grid.data[grid.index([c[0] as u32, c[1] as u32, c[2] as u32])];
        let next = w.advance();
        let t_out = next.map(|(tn, _)| tn).unwrap_or(t1).min(t1);
        let len = (t_out - t).max(0.0);
        let s = sigma(v).max(0.0);
        transmittance *= (-s * len).exp();
        steps += 1;
        if 1.0 - transmittance >= alpha_stop {
            return MarchResult { alpha: 1.0 - transmittance, t_end: t_out, steps };
        }
        match next {
            Some((tn, _)) if tn <= t1 => t = tn,
            _ => return MarchResult { alpha: 1.0 - transmittance, t_end: t1, steps },
        }
    }
}
