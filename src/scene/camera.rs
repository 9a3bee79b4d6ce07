//! Cameras. Conventions (the renderer relies on them):
//! - right-handed, world up +Y; yaw = pitch = 0 looks along −Z; positive yaw turns left
//!   (counter-clockwise seen from above), positive pitch looks up;
//! - camera-relative rendering: `view_rotation` has no translation; geometry is passed as
//!   `(world − camera.position)` computed in f64, then converted to f32;
//! - reverse-Z (depth 1 at the near plane, 0 at infinity / the far plane), Vulkan clip space
//!   (z in [0, 1]) with Y flipped so +Y world is at the top of a positive-height viewport.
#![deny(unsafe_code)]

use glam::{DMat4, DVec3, Mat4, Vec3, Vec4};

use super::frustum::Frustum;
// glam 0.34 moved projections to `glam::camera`; the DirectX variant is z in [0, 1] with Y up,
// and the Vulkan Y flip is applied explicitly below.
use glam::camera::rh::proj::directx as proj;

/// Largest |pitch|, just short of straight up/down.
pub const MAX_PITCH: f32 = std::f32::consts::FRAC_PI_2 - 1e-3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Infinite far plane.
    Perspective { fov_y: f32, near: f32 },
    Orthographic { half_height: f32, near: f32, far: f32 },
}

impl Default for Projection {
    fn default() -> Self {
        Projection::Perspective { fov_y: 60f32.to_radians(), near: 0.1 }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    pub name: String,
    pub position: DVec3,
    pub yaw: f32,
    pub pitch: f32,
    pub projection: Projection,
    /// Movement speed in world units per second.
    pub speed: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self { name: "camera".into(), position: DVec3::ZERO, yaw: 0.0, pitch: 0.0, projection: Projection::default(), speed: 5.0 }
    }
}

fn finite_or(x: f32, d: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        d
    }
}

/// Yaw and pitch that look along `dir` (need not be normalised); (0, 0) for a zero/non-finite vector.
pub fn yaw_pitch_from_direction(dir: DVec3) -> (f32, f32) {
    let d = dir.normalize_or_zero();
    if d == DVec3::ZERO {
        return (0.0, 0.0);
    }
    let yaw = (-d.x).atan2(-d.z) as f32;
    let pitch = (d.y.clamp(-1.0, 1.0).asin() as f32).clamp(-MAX_PITCH, MAX_PITCH);
    (finite_or(yaw, 0.0), finite_or(pitch, 0.0))
}

impl Camera {
    pub fn new(name: impl Into<String>, position: DVec3, yaw: f32, pitch: f32, projection: Projection) -> Self {
        let mut c = Self { name: name.into(), position, yaw, pitch, projection, speed: 5.0 };
        c.set_pitch(pitch);
        c
    }

    /// A perspective camera at `eye` looking at `target` (near 0.1).
    pub fn look_at(name: impl Into<String>, eye: DVec3, target: DVec3, fov_y: f32) -> Self {
        let (yaw, pitch) = yaw_pitch_from_direction(target - eye);
        Self::new(name, eye, yaw, pitch, Projection::Perspective { fov_y, near: 0.1 })
    }

    /// Turns the camera to look at `target`, keeping its position.
    pub fn point_at(&mut self, target: DVec3) {
        let (yaw, pitch) = yaw_pitch_from_direction(target - self.position);
        self.yaw = yaw;
        self.pitch = pitch;
    }

    /// Sets pitch clamped to ±(π/2 − 1e-3).
    pub fn set_pitch(&mut self, pitch: f32) {
        self.pitch = finite_or(pitch, 0.0).clamp(-MAX_PITCH, MAX_PITCH);
    }

    fn angles(&self) -> (f32, f32) {
        (finite_or(self.yaw, 0.0), finite_or(self.pitch, 0.0).clamp(-MAX_PITCH, MAX_PITCH))
    }

    pub fn forward(&self) -> Vec3 {
        let (y, p) = self.angles();
        Vec3::new(-y.sin() * p.cos(), p.sin(), -y.cos() * p.cos())
    }

    pub fn right(&self) -> Vec3 {
        let (y, _) = self.angles();
        Vec3::new(y.cos(), 0.0, -y.sin())
    }

    pub fn up(&self) -> Vec3 {
        self.right().cross(self.forward())
    }

    /// World → camera rotation only (no translation).
    pub fn view_rotation(&self) -> Mat4 {
        let (r, u, f) = (self.right(), self.up(), self.forward());
        Mat4::from_cols(
            Vec4::new(r.x, u.x, -f.x, 0.0),
            Vec4::new(r.y, u.y, -f.y, 0.0),
            Vec4::new(r.z, u.z, -f.z, 0.0),
            Vec4::W,
        )
    }

    /// Full world → view matrix in f64 (for tools; the renderer uses the relative form).
    pub fn view_matrix_world(&self) -> DMat4 {
        self.view_rotation().as_dmat4() * DMat4::from_translation(-self.position)
    }

    pub fn near(&self) -> f32 {
        match self.projection {
            Projection::Perspective { near, .. } | Projection::Orthographic { near, .. } => near,
        }
    }

    /// Reverse-Z, Vulkan clip space, Y flipped; infinite far for perspective.
    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 { aspect } else { 1.0 };
        let flip_y = Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0));
        let p = match self.projection {
            Projection::Perspective { fov_y, near } => {
                let fov = finite_or(fov_y, 1.0).clamp(1e-4, std::f32::consts::PI - 1e-4);
                let near = finite_or(near, 0.1).max(1e-6);
                proj::perspective_infinite_reverse(fov, aspect, near)
            }
            Projection::Orthographic { half_height, near, far } => {
                let h = finite_or(half_height, 1.0).abs().max(1e-6);
                let w = h * aspect;
                let near = finite_or(near, 0.0);
                let mut far = finite_or(far, near + 1.0);
                if (far - near).abs() < 1e-6 {
                    far = near + 1e-3;
                }
                // swapping near and far gives reverse-Z: near → 1, far → 0
                proj::orthographic(-w, w, -h, h, far, near)
            }
        };
        flip_y * p
    }

    /// `projection * view_rotation`: apply to camera-relative positions.
    pub fn view_proj_relative(&self, aspect: f32) -> Mat4 {
        self.projection_matrix(aspect) * self.view_rotation()
    }

    /// World-space (f64) frustum of this camera.
    pub fn frustum(&self, aspect: f32) -> Frustum {
        let infinite = matches!(self.projection, Projection::Perspective { .. });
        Frustum::from_relative_view_proj(&self.view_proj_relative(aspect), self.position, infinite)
    }

    /// World position → camera-relative f32 position (f64 subtraction first).
    pub fn relative(&self, world: DVec3) -> Vec3 {
        (world - self.position).as_vec3()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clip(cam: &Camera, world: DVec3) -> Vec4 {
        cam.view_proj_relative(16.0 / 9.0) * cam.relative(world).extend(1.0)
    }

    #[test]
    fn basis_conventions() {
        let c = Camera::default();
        assert!((c.forward() - Vec3::NEG_Z).length() < 1e-6);
        assert!((c.right() - Vec3::X).length() < 1e-6);
        assert!((c.up() - Vec3::Y).length() < 1e-6);
        let mut l = c.clone();
        l.yaw = std::f32::consts::FRAC_PI_2;
        assert!((l.forward() - Vec3::NEG_X).length() < 1e-6, "positive yaw turns left");
        let v = c.view_rotation();
        assert!((v.transform_vector3(Vec3::NEG_Z) - Vec3::NEG_Z).length() < 1e-6);
        // look_at round trip and view rotation maps forward to -Z
        let cam = Camera::look_at("a", DVec3::new(6.0, 4.5, 9.0), DVec3::new(0.0, 0.8, 0.0), 1.0);
        let dir = (DVec3::new(0.0, 0.8, 0.0) - DVec3::new(6.0, 4.5, 9.0)).normalize().as_vec3();
        assert!((cam.forward() - dir).length() < 1e-5);
        assert!((cam.view_rotation().transform_vector3(dir) - Vec3::NEG_Z).length() < 1e-5);
        let up = Camera::look_at("u", DVec3::ZERO, DVec3::Y, 1.0);
        assert!((up.pitch - MAX_PITCH).abs() < 1e-6);
        let same = Camera::look_at("s", DVec3::ONE, DVec3::ONE, 1.0);
        assert!(same.forward().is_finite());
    }

    #[test]
    fn reverse_z_and_y_flip() {
        let c = Camera::default(); // near 0.1
        let near = clip(&c, DVec3::new(0.0, 0.0, -0.1));
        assert!((near.z / near.w - 1.0).abs() < 1e-5);
        let far = clip(&c, DVec3::new(0.0, 0.0, -1e6));
        assert!(far.z / far.w > 0.0 && far.z / far.w < 1e-6);
        // +Y world at the top: Vulkan NDC y = -1 is the top row
        let top = clip(&c, DVec3::new(0.0, 1.0, -5.0));
        assert!(top.y / top.w < 0.0);
        let right = clip(&c, DVec3::new(1.0, 0.0, -5.0));
        assert!(right.x / right.w > 0.0);
        // orthographic also reverse-Z
        let o = Camera { projection: Projection::Orthographic { half_height: 2.0, near: 1.0, far: 11.0 }, ..Camera::default() };
        let n = clip(&o, DVec3::new(0.0, 0.0, -1.0));
        let f = clip(&o, DVec3::new(0.0, 0.0, -11.0));
        assert!((n.z / n.w - 1.0).abs() < 1e-6 && (f.z / f.w).abs() < 1e-6);
        assert!(clip(&o, DVec3::new(0.0, 1.0, -5.0)).y < 0.0);
    }

    #[test]
    fn depth_precision_far_away() {
        let c = Camera::default();
        let m = c.view_proj_relative(1.0);
        let depth = |d: f32| {
            let p = m * Vec4::new(0.0, 0.0, -d, 1.0);
            p.z / p.w
        };
        let (a, b) = (depth(1e4), depth(1e4 + 1e-3));
        assert!(a > b, "{a} vs {b}: nearer must be larger with reverse-Z");
    }

    #[test]
    fn translation_invariance_of_relative_geometry() {
        let mut c = Camera::look_at("c", DVec3::ZERO, DVec3::new(1.0, -0.5, -3.0), 1.0);
        let rels = [DVec3::new(0.3, 0.2, -2.0), DVec3::new(-1.0, 1.0, -10.0), DVec3::new(5.0, -3.0, -50.0)];
        let base: Vec<Vec4> = rels.iter().map(|r| clip(&c, c.position + *r)).collect();
        c.position = DVec3::new(1e7, -1e7, 1e7);
        for (r, b) in rels.iter().zip(&base) {
            let p = clip(&c, c.position + *r);
            assert!((p - *b).abs().max_element() < 1e-6, "{p} vs {b}");
        }
    }
}
