//! Keyboard and mouse state → camera movement input (the original's InputController/Handler).
#![deny(unsafe_code)]
use crate::scene::MoveInput;
use winit::keyboard::{KeyCode, PhysicalKey};

/// Held keys and mouse motion accumulated since the last frame.
#[derive(Default)]
pub struct InputState {
    held: MoveInput,
    ctrl: bool,
}

/// Discrete commands bound to keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    ToggleUi,
    ToggleCapture,
    Screenshot,
    Quit,
    /// Ctrl+Z / Ctrl+Y: undo / redo the last voxel edit (meshed terrain).
    Undo,
    Redo,
}

impl InputState {
    /// Updates held keys; returns a command for keys that trigger one (on press).
    pub fn key(&mut self, key: PhysicalKey, pressed: bool) -> Option<Command> {
        let PhysicalKey::Code(code) = key else { return None };
        let h = &mut self.held;
        match code {
            KeyCode::KeyW => h.forward = pressed,
            KeyCode::KeyS => h.back = pressed,
            KeyCode::KeyA => h.left = pressed,
            KeyCode::KeyD => h.right = pressed,
            KeyCode::KeyE | KeyCode::Space => h.up = pressed,
            KeyCode::KeyQ if !self.ctrl => h.down = pressed,
            KeyCode::ShiftLeft | KeyCode::ShiftRight => h.fast = pressed,
            KeyCode::ControlLeft => self.ctrl = pressed,
            KeyCode::ControlRight if pressed => return Some(Command::ToggleUi),
            KeyCode::KeyQ if pressed && self.ctrl => return Some(Command::Quit),
            KeyCode::KeyZ if pressed && self.ctrl => return Some(Command::Undo),
            KeyCode::KeyY if pressed && self.ctrl => return Some(Command::Redo),
            KeyCode::Escape if pressed => return Some(Command::ToggleCapture),
            KeyCode::F12 if pressed => return Some(Command::Screenshot),
            _ => {}
        }
        None
    }

    pub fn mouse_motion(&mut self, dx: f64, dy: f64) {
        self.held.mouse_dx += dx as f32;
        self.held.mouse_dy += dy as f32;
    }

    /// The movement for this frame; mouse deltas are consumed (and ignored unless the pointer
    /// is captured by the camera).
    pub fn take(&mut self, mouse_enabled: bool) -> MoveInput {
        let mut m = self.held;
        (self.held.mouse_dx, self.held.mouse_dy) = (0.0, 0.0);
        if !mouse_enabled {
            (m.mouse_dx, m.mouse_dy) = (0.0, 0.0);
        }
        m
    }

    pub fn clear(&mut self) {
        *self = Self::default();
    }
}
