//! Per-object motion for TAA: each drawn instance's world matrix kept from one frame to the
//! next by (node, mesh), so this frame's `GpuInstance::prev_model` places the instance where it
//! was (relative to this frame's eye). The G-buffer pass writes the difference of the two
//! positions per pixel ("gbuffer.motion") and the TAA resolve reprojects through it. Instances
//! without a previous frame, and every instance while TAA is off, keep `prev_model = model`.
#![deny(unsafe_code)]
use super::extract::FrameData;
use glam::{DMat4, DVec3};
use std::collections::HashMap;

#[derive(Default)]
pub struct MotionHistory {
    previous: HashMap<(usize, usize), DMat4>,
}

impl MotionHistory {
    /// Forgets every transform (a new scene: the keys name other instances).
    pub fn clear(&mut self) {
        self.previous.clear();
    }

    /// Sets `data`'s previous model matrices (camera at `eye`) from the last frame's, and keeps
    /// this frame's for the next; with `on` false forgets them (TAA off).
    pub fn apply(&mut self, data: &mut FrameData, eye: DVec3, on: bool) {
        if !on {
            self.previous.clear();
            return;
        }
        let to_eye = DMat4::from_translation(-eye);
        for (inst, (key, _)) in data.instances.iter_mut().zip(&data.instance_worlds) {
            if let Some(prev) = self.previous.get(key) {
                let m = (to_eye * *prev).as_mat4();
                if m.is_finite() {
                    inst.prev_model = m.to_cols_array_2d();
                }
            }
        }
        // Refilled in place: the map keeps its allocation from frame to frame.
        self.previous.clear();
        self.previous.extend(data.instance_worlds.iter().copied());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu_types::GpuInstance;

    fn frame(x: f64) -> FrameData {
        let world = DMat4::from_translation(DVec3::new(x, 0.0, 0.0));
        let mut d = crate::render::extract::extract(&crate::scene::Scene::new("empty"), 8, 8, &Default::default(), 0, 0.0);
        d.instances = vec![GpuInstance { model: world.as_mat4().to_cols_array_2d(), ..Default::default() }];
        d.instance_worlds = vec![((3, 0), world)];
        d
    }

    #[test]
    fn previous_model_is_last_frames_world_relative_to_this_eye() {
        let mut m = MotionHistory::default();
        let eye = DVec3::new(1.0, 0.0, 0.0);
        let mut a = frame(5.0);
        m.apply(&mut a, eye, true);
        assert_eq!(a.instances[0].prev_model, [[0.0; 4]; 4], "no previous frame: left as extracted");
        let mut b = frame(7.0);
        m.apply(&mut b, eye, true);
        assert_eq!(b.instances[0].prev_model[3][..3], [4.0, 0.0, 0.0], "last frame's x 5 relative to the eye at 1");
        m.apply(&mut frame(9.0), eye, false);
        let mut c = frame(11.0);
        m.apply(&mut c, eye, true);
        assert_eq!(c.instances[0].prev_model, [[0.0; 4]; 4], "TAA off forgot the transforms");
    }
}
