//! Keyboard and mouse state → camera movement input (the original's InputController/Handler).
#![deny(unsafe_code)]
use crate::scene::MoveInput;
use winit::keyboard::{KeyCode, PhysicalKey};

#[derive(Default)]
pub struct InputState {
    pub forward: bool,
    pub back: bool,
    pub left: bool,
    pub right: bool,
    pub up: bool,
    pub down: bool,
    pub fast: bool,
    mouse: (f64, f64),
}

/// Discrete commands bound to keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    ToggleUi,
    ToggleCapture,
    Screenshot,
}

impl InputState {
    /// Updates held keys; returns a command for keys that trigger one (on press).
    pub fn key(&mut self, key: PhysicalKey, pressed: bool) -> Option<Command> {
        let PhysicalKey::Code(code) = key else { return None };
        match code {
            KeyCode::KeyW => self.forward = pressed,
            KeyCode::KeyS => self.back = pressed,
            KeyCode::KeyA => self.left = pressed,
            KeyCode::KeyD => self.right = pressed,
            KeyCode::KeyE | KeyCode::Space => self.up = pressed,
            KeyCode::KeyQ => self.down = pressed,
            KeyCode::ShiftLeft | KeyCode::ShiftRight => self.fast = pressed,
            KeyCode::ControlRight if pressed => return Some(Command::ToggleUi),
            KeyCode::Escape if pressed => return Some(Command::ToggleCapture),
            KeyCode::F12 if pressed => return Some(Command::Screenshot),
            _ => {}
        }
        None
    }

    pub fn mouse_motion(&mut self, dx: f64, dy: f64) {
        self.mouse.0 += dx;
        self.mouse.1 += dy;
    }

    /// The movement for this frame (mouse deltas are consumed).
    pub fn take(&mut self, mouse_enabled: bool) -> MoveInput {
        let (dx, dy) = std::mem::take(&mut self.mouse);
        let (dx, dy) = if mouse_enabled { (dx as f32, dy as f32) } else { (0.0, 0.0) };
        MoveInput {
            forward: self.forward,
            back: self.back,
            left: self.left,
            right: self.right,
            up: self.up,
            down: self.down,
            fast: self.fast,
            mouse_dx: dx,
            mouse_dy: dy,
        }
    }

    pub fn clear(&mut self) {
        *self = Self::default();
    }
}
