//! The scripted voxel-edit test (`voxen view terrain --mode meshed --edit-test`): once the
//! meshed window is complete, the frame is read back (A); a brush stroke is asked for through
//! the Voxel edit tool's own click action (`UiAction::EditVoxels` at a screen position, handled
//! like a click: the active camera's ray, the DDA pick, the brush); when the touched chunks have
//! re-meshed and uploaded, the frame (B) must differ from A and exactly the touched chunks must
//! have been sent to re-mesh; an undo must bring the frame back to A (C); then the world is
//! saved to `edit-test.vox` (in the working folder), the edit redone and the file loaded back,
//! which must restore A again (D). Every wait is on the renderer's state (the window complete,
//! a read-back of a given frame arrived) and frame counts, never on time; a step that does not
//! finish within `TIMEOUT` frames fails. The summary line is printed at exit and any failure
//! makes the viewer exit non-zero.
use super::App;
use crate::render::frame_driver::Readback;
use crate::ui::model::UiAction;
use crate::voxel::edit::{BrushMode, BrushShape};
use winit::event_loop::ActiveEventLoop;

/// Frames a step may wait for the terrain or a read-back.
const TIMEOUT: u64 = 3000;
/// Frames drawn after the terrain completes before the frame is read back.
const SETTLE: u64 = 3;
/// Where the stroke goes (NDC, y down: a little right of and below the centre, on the terrain's
/// ground; other worlds take the first grid point with a voxel under it).
const STROKE_NDC: [f32; 2] = [0.1, 0.3];
/// The `.vox` file the test writes in the working folder.
pub const FILE: &str = "edit-test.vox";

#[derive(Default, Debug)]
pub struct EditScript {
    step: u8,
    /// Frame the current step started (for the timeout) and the frame the wait began.
    step_start: u64,
    mark: u64,
    /// Set by the script: read back the next frame; the frame it is.
    pub want_readback: bool,
    pub waiting_for: Option<u64>,
    images: Vec<image::RgbaImage>,
    meshed_before: u64,
    touched: usize,
    /// Pixels that differ from A after the edit, the undo and the load.
    pub diffs: Vec<usize>,
    pub failures: Vec<String>,
    done: bool,
}

impl EditScript {
    pub fn summary(&self) -> String {
        format!("edit test: {} steps, {} chunks touched by the stroke, pixels changed vs the first frame (edit, undo, load): {:?}, {} failures", self.step, self.touched, self.diffs, self.failures.len())
    }

    /// A read-back frame arrived (the script's, when it waits for it).
    pub fn readback_arrived(&mut self, shot: Readback) {
        if self.waiting_for == Some(shot.frame) {
            self.waiting_for = None;
            self.images.push(shot.image);
        }
    }

    fn fail(&mut self, what: String) {
        log::error!("edit test: {what}");
        self.failures.push(what);
    }
}

/// Pixels whose colour differs by more than 8 (of 255) in any channel.
fn differing(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    if a.dimensions() != b.dimensions() {
        return usize::MAX;
    }
    a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0).any(|(&x, y)| x.abs_diff(y) > 8)).count()
}

impl App {
    /// Where the stroke goes: `STROKE_NDC` if a voxel is under it, else the first point of a
    /// 9x9 grid over the screen that has one.
    fn stroke_position(&self) -> Option<[f32; 2]> {
        let cam = self.scene.active_camera()?;
        let r = self.running.as_ref()?;
        let t = r.renderer.terrain_mesh()?;
        let s = r.window.inner_size();
        let aspect = s.width.max(1) as f32 / s.height.max(1) as f32;
        let grid = (0..81).map(|i| [((i % 9) as f32 - 4.0) * 0.2, ((i / 9) as f32 - 4.0) * 0.2]);
        std::iter::once(STROKE_NDC).chain(grid).find(|&n| t.pick_cursor(cam, aspect, glam::Vec2::from(n), super::MAX_PICK_VOXELS).is_some())
    }

    pub(super) fn edit_test_script(&mut self, el: &ActiveEventLoop) {
        if !self.args.edit_test || self.edit_script.done {
            return;
        }
        let f = self.counters.frames;
        let Some(t) = self.running.as_ref().and_then(|r| r.renderer.terrain_mesh()) else {
            if f > 5 {
                self.edit_script.fail("no meshed terrain (run with `view terrain --mode meshed`)".into());
                self.edit_script.done = true;
                el.exit();
            }
            return;
        };
        let (complete, meshed, (edits, redos)) = (t.complete(), t.stats.chunks_meshed, t.history_depth());
        let last_touched = t.last_edit_touched().len();
        let stroke = if self.edit_script.step == 2 && self.edit_script.images.len() == 1 { self.stroke_position() } else { None };
        let s = &mut self.edit_script;
        if f > s.step_start + TIMEOUT {
            let step = s.step;
            s.fail(format!("step {step} did not finish within {TIMEOUT} frames"));
            s.done = true;
            el.exit();
            return;
        }
        let mut next = true;
        match s.step {
            // Wait for the whole window, then read a frame back (A).
            0 | 3 | 6 | 9 => {
                let depth = match s.step {
                    0 => (0, 0),
                    3 => (1, 0),
                    6 => (0, 1),
                    _ => (2, 0),
                };
                next = complete && (edits, redos) == depth;
                if next {
                    s.mark = f;
                }
                // The stroke re-meshed exactly its touched chunks (the camera is still: nothing
                // streams, so every chunk meshed since is one the stroke sent).
                if next && s.step == 3 {
                    s.touched = last_touched;
                    let remeshed = meshed - s.meshed_before;
                    if last_touched == 0 || remeshed != last_touched as u64 {
                        s.fail(format!("the stroke touched {last_touched} chunks but {remeshed} were re-meshed"));
                    }
                }
            }
            1 | 4 | 7 | 10 => {
                next = f >= s.mark + SETTLE;
                if next {
                    s.want_readback = true;
                }
            }
            // A arrived: the stroke, through the tool's click action.
            2 => {
                next = s.images.len() == 1;
                if next {
                    s.meshed_before = meshed;
                    let b = &mut self.voxel_edit.brush;
                    (b.mode, b.shape, b.size) = (BrushMode::Remove, BrushShape::Box, 6);
                    // The first screen position (the preferred one, then a grid) whose ray meets
                    // a voxel: a world of any shape gets a stroke.
                    match stroke {
                        Some(ndc) => self.actions.push(UiAction::EditVoxels { ndc }),
                        None => {
                            s.fail("no voxel under any screen position".into());
                            s.done = true;
                            el.exit();
                            return;
                        }
                    }
                }
            }
            // B arrived: the frame changed and only the touched chunks re-meshed; undo.
            5 => {
                next = s.images.len() == 2;
                if next {
                    let d = differing(&s.images[0], &s.images[1]);
                    s.diffs.push(d);
                    if d < 50 {
                        s.fail(format!("the stroke changed only {d} pixels"));
                    }
                    self.actions.push(UiAction::UndoVoxelEdit);
                }
            }
            // C arrived: back to A; save, redo, load the file back.
            8 => {
                next = s.images.len() == 3;
                if next {
                    let d = differing(&s.images[0], &s.images[2]);
                    s.diffs.push(d);
                    if d * 20 > s.diffs[0] {
                        s.fail(format!("after the undo {d} pixels still differ (the stroke changed {})", s.diffs[0]));
                    }
                    self.actions.push(UiAction::SaveVox(FILE.into()));
                    self.actions.push(UiAction::RedoVoxelEdit);
                    self.actions.push(UiAction::LoadVox(FILE.into()));
                }
            }
            11 => {
                next = s.images.len() == 4;
                if next {
                    let d = differing(&s.images[0], &s.images[3]);
                    s.diffs.push(d);
                    if d * 20 > s.diffs[0] {
                        s.fail(format!("after loading {FILE} {d} pixels still differ (the stroke changed {})", s.diffs[0]));
                    }
                    s.done = true;
                    el.exit();
                }
            }
            _ => {}
        }
        if next {
            s.step += 1;
            s.step_start = f;
        }
    }
}
