//! What the viewer's scripted tests (`edit_script`, `ui_script`) share: the step counter with
//! its timeout, the frame a settle wait began, the read-back of a chosen frame, the failures,
//! and the pixel comparison. Every wait is on frame counts or on a read-back arriving.
use crate::render::frame_driver::Readback;

#[derive(Default, Debug)]
pub struct ScriptRun {
    pub step: u8,
    /// Frame the current step started (for the timeout) and the frame a settle wait began.
    pub step_start: u64,
    pub mark: u64,
    /// Set by the script: read back the next frame; the frame it is.
    pub want_readback: bool,
    pub waiting_for: Option<u64>,
    /// The frames read back so far, in order.
    pub images: Vec<image::RgbaImage>,
    pub failures: Vec<String>,
    pub done: bool,
}

impl ScriptRun {
    /// A read-back frame arrived (the script's, when it waits for it).
    pub fn readback_arrived(&mut self, shot: Readback) {
        if self.waiting_for == Some(shot.frame) {
            self.waiting_for = None;
            self.images.push(shot.image);
        }
    }

    /// Records a failure, logged with the test's `label`.
    pub fn fail(&mut self, label: &str, what: String) {
        log::error!("{label}: {what}");
        self.failures.push(what);
    }

    /// At frame `f`: when the current step has run past `timeout` frames, fails and ends the
    /// run (true).
    pub fn timed_out(&mut self, label: &str, f: u64, timeout: u64) -> bool {
        if f <= self.step_start + timeout {
            return false;
        }
        let step = self.step;
        self.fail(label, format!("step {step} did not finish within {timeout} frames"));
        self.done = true;
        true
    }

    /// At frame `f`: once `settle` frames have passed since `mark`, asks for the next frame's
    /// read-back and says the step is done (true).
    pub fn settled_read_back(&mut self, f: u64, settle: u64) -> bool {
        let done = f >= self.mark + settle;
        if done {
            self.want_readback = true;
        }
        done
    }

    /// Moves to the next step at frame `f` when `next`.
    pub fn advance(&mut self, next: bool, f: u64) {
        if next {
            self.step += 1;
            self.step_start = f;
        }
    }
}

/// Pixels whose colour differs by more than 8 (of 255) in any channel (all of them when the
/// sizes differ).
pub fn differing(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    if a.dimensions() != b.dimensions() {
        return usize::MAX;
    }
    a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0).any(|(&x, y)| x.abs_diff(y) > 8)).count()
}
