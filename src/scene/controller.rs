//! First-person fly controller, independent of any windowing crate.
#![deny(unsafe_code)]

use glam::{DVec3, Vec3};

use super::camera::Camera;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MoveInput {
    pub forward: bool,
    pub back: bool,
    pub left: bool,
    pub right: bool,
    /// E / Space
    pub up: bool,
    /// Q / Ctrl
    pub down: bool,
    /// Shift: ×4 speed.
    pub fast: bool,
    /// Mouse motion in pixels since the last update (+x right, +y down).
    pub mouse_dx: f32,
    pub mouse_dy: f32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FpsController {
    /// Radians per pixel.
    pub mouse_sensitivity: f32,
}

impl Default for FpsController {
    fn default() -> Self {
        Self { mouse_sensitivity: 0.0025 }
    }
}

pub const FAST_MULTIPLIER: f32 = 4.0;

impl FpsController {
    pub fn new(mouse_sensitivity: f32) -> Self {
        Self { mouse_sensitivity }
    }

    /// Mouse right → turn right (yaw decreases); mouse down → look down. W/S move along the
    /// view direction (pitch included), A/D along `right()`, up/down along world Y.
    pub fn update(&self, cam: &mut Camera, input: &MoveInput, dt: f32) {
        let s = if self.mouse_sensitivity.is_finite() { self.mouse_sensitivity } else { 0.0 };
        let (dx, dy) = (input.mouse_dx, input.mouse_dy);
        if dx.is_finite() && dy.is_finite() {
            let yaw = cam.yaw - dx * s;
            cam.yaw = (yaw + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI;
            cam.set_pitch(cam.pitch - dy * s);
        }
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let axis = |p: bool, n: bool| (p as i32 - n as i32) as f32;
        let dir = cam.forward() * axis(input.forward, input.back)
            + cam.right() * axis(input.right, input.left)
            + Vec3::Y * axis(input.up, input.down);
        let dir = dir.normalize_or_zero();
        if dir == Vec3::ZERO {
            return;
        }
        let mult = if input.fast { FAST_MULTIPLIER } else { 1.0 };
        let speed = if cam.speed.is_finite() { cam.speed } else { 0.0 };
        cam.position += dir.as_dvec3() * (speed as f64 * mult as f64 * dt as f64);
        if !cam.position.is_finite() {
            cam.position = DVec3::ZERO;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_and_turns() {
        let ctl = FpsController::new(0.01);
        let mut cam = Camera { speed: 2.0, ..Camera::default() };
        ctl.update(&mut cam, &MoveInput { forward: true, ..Default::default() }, 0.5);
        assert!((cam.position - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-6);
        ctl.update(&mut cam, &MoveInput { right: true, fast: true, ..Default::default() }, 0.5);
        assert!((cam.position - DVec3::new(4.0, 0.0, -1.0)).length() < 1e-6);
        ctl.update(&mut cam, &MoveInput { up: true, ..Default::default() }, 1.0);
        assert!((cam.position.y - 2.0).abs() < 1e-6);
        ctl.update(&mut cam, &MoveInput { forward: true, back: true, ..Default::default() }, 1.0);
        assert!((cam.position.y - 2.0).abs() < 1e-6);
        // mouse right → turn right (forward gains +x)
        ctl.update(&mut cam, &MoveInput { mouse_dx: 10.0, ..Default::default() }, 0.0);
        assert!(cam.yaw < 0.0 && cam.forward().x > 0.0);
        // mouse down → look down; clamped
        ctl.update(&mut cam, &MoveInput { mouse_dy: 1e6, ..Default::default() }, 0.0);
        assert!((cam.pitch + crate::scene::camera::MAX_PITCH).abs() < 1e-6);
        ctl.update(&mut cam, &MoveInput { mouse_dx: f32::NAN, ..Default::default() }, f32::NAN);
        assert!(cam.yaw.is_finite() && cam.position.is_finite());
    }
}
