//! World-space (f64) view frustum for culling.
#![deny(unsafe_code)]

use glam::{DMat4, DVec3, DVec4, Mat4};

use super::mesh::Aabb;

/// Six planes `n·p + d >= 0` inside, normals unit length, world space:
/// left, right, bottom, top, near, far. With an infinite far plane, `far` accepts everything.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frustum {
    planes: [DVec4; 6],
}

fn normalized(p: DVec4) -> DVec4 {
    let l = p.truncate().length();
    if l.is_finite() && l > 0.0 {
        p / l
    } else {
        DVec4::new(0.0, 0.0, 0.0, 1.0) // accept everything rather than cull wrongly
    }
}

impl Frustum {
    /// Planes from a camera-relative view-projection (reverse-Z, Vulkan z in [0, 1]) and the
    /// camera's world position.
    pub fn from_relative_view_proj(m: &Mat4, camera_pos: DVec3, infinite_far: bool) -> Self {
        let m: DMat4 = m.as_dmat4();
        let (r0, r1, r2, r3) = (m.row(0), m.row(1), m.row(2), m.row(3));
        let rel = [
            r3 + r0, // left
            r3 - r0, // right
            r3 + r1, // bottom/top (Y flip swaps them; irrelevant here)
            r3 - r1,
            r3 - r2, // near: z <= w (depth 1 at near)
            r2,      // far: z >= 0
        ];
        let mut planes = [DVec4::ZERO; 6];
        for (i, p) in rel.iter().enumerate() {
            let p = normalized(*p);
            // relative → world: n·(x − c) + d = n·x + (d − n·c)
            let n = p.truncate();
            planes[i] = DVec4::new(n.x, n.y, n.z, p.w - n.dot(camera_pos));
        }
        if infinite_far {
            planes[5] = DVec4::new(0.0, 0.0, 0.0, 1.0);
        }
        Self { planes }
    }

    /// From explicit world-space planes (normalised here).
    pub fn from_planes(planes: [DVec4; 6]) -> Self {
        Self { planes: planes.map(normalized) }
    }

    pub fn planes(&self) -> &[DVec4; 6] {
        &self.planes
    }

    /// Conservative p-vertex test: `false` only when the box is entirely outside one plane.
    /// Empty boxes are never visible.
    pub fn intersects_aabb(&self, aabb: &Aabb) -> bool {
        if aabb.is_empty() {
            return false;
        }
        for p in &self.planes {
            let n = p.truncate();
            let v = DVec3::select(n.cmpge(DVec3::ZERO), aabb.max, aabb.min);
            if n.dot(v) + p.w < 0.0 {
                return false;
            }
        }
        true
    }

    pub fn contains_point(&self, x: DVec3) -> bool {
        self.planes.iter().all(|p| p.truncate().dot(x) + p.w >= 0.0)
    }

    pub fn intersects_sphere(&self, center: DVec3, radius: f64) -> bool {
        self.planes.iter().all(|p| p.truncate().dot(center) + p.w >= -radius)
    }
}

#[cfg(test)]
mod tests {
    use super::super::camera::{Camera, Projection};
    use super::*;

    fn bx(c: DVec3, h: f64) -> Aabb {
        Aabb::new(c - DVec3::splat(h), c + DVec3::splat(h))
    }

    fn check(offset: DVec3) {
        let mut cam = Camera::default(); // looks along -Z
        cam.position = offset;
        let f = cam.frustum(16.0 / 9.0);
        assert!(f.intersects_aabb(&bx(offset + DVec3::new(0.0, 0.0, -10.0), 1.0)), "in front");
        assert!(!f.intersects_aabb(&bx(offset + DVec3::new(0.0, 0.0, 10.0), 1.0)), "behind");
        assert!(!f.intersects_aabb(&bx(offset + DVec3::new(100.0, 0.0, -10.0), 1.0)), "right");
        assert!(!f.intersects_aabb(&bx(offset + DVec3::new(-100.0, 0.0, -10.0), 1.0)), "left");
        assert!(!f.intersects_aabb(&bx(offset + DVec3::new(0.0, 100.0, -10.0), 1.0)), "above");
        assert!(f.intersects_aabb(&bx(offset, 1000.0)), "contains camera");
        assert!(f.intersects_aabb(&bx(offset + DVec3::new(0.0, 0.0, -1e9), 1.0)), "infinitely far");
        assert!(!f.intersects_aabb(&bx(offset + DVec3::new(0.0, 0.0, -0.01), 0.001)), "before near");
        // touching the side plane: partially visible must be kept
        assert!(f.intersects_aabb(&Aabb::new(offset + DVec3::new(-100.0, -0.5, -10.5), offset + DVec3::new(0.0, 0.5, -9.5))));
        assert!(!f.intersects_aabb(&Aabb::empty()));
    }

    #[test]
    fn culling_cases() {
        check(DVec3::ZERO);
        check(DVec3::new(1e7, 1e7, -1e7));
    }

    #[test]
    fn orthographic_far_plane() {
        let cam = Camera { projection: Projection::Orthographic { half_height: 5.0, near: 0.0, far: 50.0 }, ..Camera::default() };
        let f = cam.frustum(1.0);
        assert!(f.intersects_aabb(&bx(DVec3::new(0.0, 0.0, -20.0), 1.0)));
        assert!(!f.intersects_aabb(&bx(DVec3::new(0.0, 0.0, -100.0), 1.0)));
        assert!(!f.intersects_aabb(&bx(DVec3::new(20.0, 0.0, -20.0), 1.0)));
    }
}
