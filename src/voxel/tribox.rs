//! Triangle / axis-aligned box overlap after T. Akenine-Möller, "Fast 3D Triangle-Box Overlap
//! Testing", Journal of Graphics Tools 6(1), 2001 (separating axis theorem with 13 axes:
//! 3 box face normals, the triangle normal, and the 9 cross products of triangle edges with the
//! box edges).
//!
//! # The closed-box rule
//! Boxes and triangles are **closed** sets: a triangle that only touches a box — lying exactly on
//! one of its faces, passing through an edge or a corner — *overlaps* it. An axis separates only
//! when the projections are strictly disjoint (`min > r` or `max < -r`). Consequently a triangle
//! lying exactly in the plane `x = k` between voxels `k-1` and `k` marks **both** voxels (inside
//! the grid), and a vertex exactly on a voxel corner marks all voxels sharing that corner. The
//! voxelizer, its octree pruning, and the brute-force reference all use this one test.
//!
//! # Degenerate triangles
//! No quantity is normalised and nothing is divided, so zero-area triangles (repeated vertices,
//! collinear vertices) produce no NaN. For them the triangle normal and some edge axes are zero
//! vectors, which never separate; the remaining axes (box normals and `edge × box-edge`) are
//! exactly the separating axes of a segment or a point against a box, so the test stays exact
//! (no false hits). Triangles with non-finite coordinates are rejected by [`TriBox::new`].

/// A triangle prepared for many box tests.
#[derive(Clone, Copy, Debug)]
pub struct TriBox {
    v: [[f32; 3]; 3],
    e: [[f32; 3]; 3],
    n: [f32; 3],
    /// Axis-aligned bounds of the triangle.
    pub min: [f32; 3],
    pub max: [f32; 3],
}

#[inline]
fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
#[inline]
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl TriBox {
    /// `None` when a coordinate is NaN or infinite.
    pub fn new(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> Option<Self> {
        if !a.iter().chain(b.iter()).chain(c.iter()).all(|x| x.is_finite()) {
            return None;
        }
        let v = [a, b, c];
        let e = [sub(b, a), sub(c, b), sub(a, c)];
        let n = cross(e[0], e[1]);
        let mut min = a;
        let mut max = a;
        for p in [b, c] {
            for k in 0..3 {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        Some(Self { v, e, n, min, max })
    }

    pub fn vertices(&self) -> [[f32; 3]; 3] {
        self.v
    }

    /// True when the closed box `center ± half` and the closed triangle share a point.
    #[inline]
    pub fn overlaps(&self, center: [f32; 3], half: [f32; 3]) -> bool {
        // Axes 1-3: box face normals = AABB test.
        for k in 0..3 {
            if self.min[k] > center[k] + half[k] || self.max[k] < center[k] - half[k] {
                return false;
            }
        }
        // Work relative to the box centre (exact for grid-aligned inputs of moderate size).
        let v0 = sub(self.v[0], center);
        let v1 = sub(self.v[1], center);
        let v2 = sub(self.v[2], center);
        // Axis 4: triangle normal.
        let s = dot(self.n, v0);
        let r = self.n[0].abs() * half[0] + self.n[1].abs() * half[1] + self.n[2].abs() * half[2];
        if s > r || s < -r {
            return false;
        }
        // Axes 5-13: edge × box axis.
        for e in &self.e {
            let (ex, ey, ez) = (e[0], e[1], e[2]);
            let (fx, fy, fz) = (ex.abs(), ey.abs(), ez.abs());
            // a = X × e = (0, -ez, ey)
            let p0 = -ez * v0[1] + ey * v0[2];
            let p1 = -ez * v1[1] + ey * v1[2];
            let p2 = -ez * v2[1] + ey * v2[2];
            let r = fz * half[1] + fy * half[2];
            if sep(p0, p1, p2, r) {
                return false;
            }
            // a = Y × e = (ez, 0, -ex)
            let p0 = ez * v0[0] - ex * v0[2];
            let p1 = ez * v1[0] - ex * v1[2];
            let p2 = ez * v2[0] - ex * v2[2];
            let r = fz * half[0] + fx * half[2];
            if sep(p0, p1, p2, r) {
                return false;
            }
            // a = Z × e = (-ey, ex, 0)
            let p0 = -ey * v0[0] + ex * v0[1];
            let p1 = -ey * v1[0] + ex * v1[1];
            let p2 = -ey * v2[0] + ex * v2[1];
            let r = fy * half[0] + fx * half[1];
            if sep(p0, p1, p2, r) {
                return false;
            }
        }
        true
    }

    /// Test against the closed unit voxel `[p, p+1]` in grid coordinates.
    #[inline]
    pub fn overlaps_voxel(&self, p: [u32; 3]) -> bool {
        self.overlaps([p[0] as f32 + 0.5, p[1] as f32 + 0.5, p[2] as f32 + 0.5], [0.5; 3])
    }
}

#[inline]
fn sep(p0: f32, p1: f32, p2: f32, r: f32) -> bool {
    let mn = p0.min(p1).min(p2);
    let mx = p0.max(p1).max(p2);
    mn > r || mx < -r
}

/// Convenience wrapper: closed triangle vs closed box. `false` for non-finite input.
pub fn tri_box_overlap(tri: [[f32; 3]; 3], center: [f32; 3], half: [f32; 3]) -> bool {
    TriBox::new(tri[0], tri[1], tri[2]).is_some_and(|t| t.overlaps(center, half))
}

/// Closest point of triangle `abc` to `p`, returned as barycentric weights `(wa, wb, wc)`.
/// After C. Ericson, *Real-Time Collision Detection* (2005) §5.1.5 (Voronoi regions), with a
/// guarded fallback to the closest edge point for degenerate triangles (never NaN for finite input).
pub fn closest_point_barycentric(p: [f32; 3], a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> [f32; 3] {
    let ab = sub(b, a);
    let ac = sub(c, a);
    let n = cross(ab, ac);
    if dot(n, n) <= f32::MIN_POSITIVE * 16.0 {
        return closest_on_degenerate(p, a, b, c);
    }
    let ap = sub(p, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    let bp = sub(p, b);
    let d3 = dot(ab, bp);
    let d4 = dot(ac, bp);
    if d3 >= 0.0 && d4 <= d3 {
        return [0.0, 1.0, 0.0];
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = safe_div(d1, d1 - d3);
        return [1.0 - v, v, 0.0];
    }
    let cp = sub(p, c);
    let d5 = dot(ab, cp);
    let d6 = dot(ac, cp);
    if d6 >= 0.0 && d5 <= d6 {
        return [0.0, 0.0, 1.0];
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = safe_div(d2, d2 - d6);
        return [1.0 - w, 0.0, w];
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = safe_div(d4 - d3, (d4 - d3) + (d5 - d6));
        return [0.0, 1.0 - w, w];
    }
    let sum = va + vb + vc;
    if !(sum > 0.0) || !sum.is_finite() {
        return closest_on_degenerate(p, a, b, c);
    }
    let v = vb / sum;
    let w = vc / sum;
    [1.0 - v - w, v, w]
}

#[inline]
fn safe_div(a: f32, b: f32) -> f32 {
    if b != 0.0 && b.is_finite() {
        (a / b).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

fn closest_on_segment(p: [f32; 3], a: [f32; 3], b: [f32; 3]) -> (f32, f32) {
    let ab = sub(b, a);
    let l = dot(ab, ab);
    let t = if l > 0.0 { (dot(sub(p, a), ab) / l).clamp(0.0, 1.0) } else { 0.0 };
    let q = [a[0] + ab[0] * t, a[1] + ab[1] * t, a[2] + ab[2] * t];
    let d = sub(p, q);
    (t, dot(d, d))
}

fn closest_on_degenerate(p: [f32; 3], a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> [f32; 3] {
    let (t0, d0) = closest_on_segment(p, a, b);
    let (t1, d1) = closest_on_segment(p, b, c);
    let (t2, d2) = closest_on_segment(p, c, a);
    if d0 <= d1 && d0 <= d2 {
        [1.0 - t0, t0, 0.0]
    } else if d1 <= d2 {
        [0.0, 1.0 - t1, t1]
    } else {
        [t2, 0.0, 1.0 - t2]
    }
}
