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
use super::script::{differing, ScriptRun};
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
/// The drag after the press: up to this many steps of this much NDC, along the screen
/// direction that stays over the world longest.
const DRAG_STEPS: u32 = 20;
const DRAG_STEP: f32 = 0.02;
/// The `.vox` file the test writes in the working folder.
pub const FILE: &str = "edit-test.vox";

const LABEL: &str = "edit test";

#[derive(Default, Debug)]
pub struct EditScript {
    pub run: ScriptRun,
    meshed_before: u64,
    touched: usize,
    /// Brush applications of the dragged stroke.
    applied: usize,
    /// Pixels that differ from A after the edit, the undo and the load.
    pub diffs: Vec<usize>,
}

impl EditScript {
    pub fn summary(&self) -> String {
        format!(
            "edit test: {} steps, {} chunks touched by the stroke ({} brush applications), pixels changed vs the first frame (edit, undo, load): {:?}, {} failures",
            self.run.step,
            self.touched,
            self.applied,
            self.diffs,
            self.run.failures.len()
        )
    }

    fn fail(&mut self, what: String) {
        self.run.fail(LABEL, what);
    }
}

impl App {
    /// Where the stroke goes: `STROKE_NDC` if a voxel is under it, else the first point of a
    /// 9x9 grid over the screen that has one.
    fn stroke_position(&self) -> Option<[f32; 2]> {
        let grid = (0..81).map(|i| [((i % 9) as f32 - 4.0) * 0.2, ((i / 9) as f32 - 4.0) * 0.2]);
        std::iter::once(STROKE_NDC).chain(grid).find(|&n| self.pick_at(n).is_some())
    }

    /// The drag's positions after a press at `from`: steps of `DRAG_STEP` along the screen
    /// direction (right, left, down, up) with a voxel under the most consecutive steps.
    fn drag_path(&self, from: [f32; 2]) -> Vec<[f32; 2]> {
        let mut best = Vec::new();
        for d in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
            let path: Vec<[f32; 2]> = (1..=DRAG_STEPS)
                .map(|k| [from[0] + d[0] * DRAG_STEP * k as f32, from[1] + d[1] * DRAG_STEP * k as f32])
                .take_while(|p| self.pick_at(*p).is_some())
                .collect();
            if path.len() > best.len() {
                best = path;
            }
        }
        best
    }

    pub(super) fn edit_test_script(&mut self, el: &ActiveEventLoop) {
        if !self.args.edit_test || self.edit_script.run.done {
            return;
        }
        let f = self.counters.frames;
        let Some(t) = self.running.as_ref().and_then(|r| r.renderer.terrain_mesh()) else {
            if f > 5 {
                self.edit_script.fail("no meshed terrain (run with `view terrain --mode meshed`)".into());
                self.edit_script.run.done = true;
                el.exit();
            }
            return;
        };
        // window chunks only (an edit also re-meshes the coarse LOD chunks above its chunks)
        let (complete, meshed, (edits, redos)) = (t.complete(), t.stats.chunks_meshed - t.stats.coarse_meshed, t.history_depth());
        // ... and the shadow map drawn with every chunk (its time-sliced rebuild finished)
        let complete = complete && !self.running.as_ref().is_some_and(|r| r.renderer.shadow_rebuilding());
        let last_touched = t.last_edit_touched().len();
        let applied = self.stroke.applied;
        let stroke = if self.edit_script.run.step == 2 && self.edit_script.run.images.len() == 1 { self.stroke_position() } else { None };
        // The brush preview there outlines the box the stroke will remove (12 edges, 13 voxels
        // a side, around the picked voxel), as the Voxel edit tool draws it.
        let brush = stroke_brush(&self.voxel_edit.brush);
        let preview_err = stroke.and_then(|ndc| preview_error(&self.brush_preview_with(&brush, ndc), t.source.voxel_size));
        let drag = stroke.map(|ndc| self.drag_path(ndc)).unwrap_or_default();
        let s = &mut self.edit_script;
        if s.run.timed_out(LABEL, f, TIMEOUT) {
            el.exit();
            return;
        }
        let mut next = true;
        match s.run.step {
            // Wait for the whole window, then read a frame back (A).
            0 | 3 | 6 | 9 => {
                let depth = match s.run.step {
                    0 => (0, 0),
                    3 => (1, 0),
                    6 => (0, 1),
                    _ => (2, 0),
                };
                next = complete && (edits, redos) == depth;
                if next {
                    s.run.mark = f;
                }
                // The stroke re-meshed exactly its touched chunks (the camera is still: nothing
                // streams, so every chunk meshed since is one the stroke sent).
                if next && s.run.step == 3 {
                    s.touched = last_touched;
                    s.applied = applied;
                    if applied < 2 {
                        s.fail(format!("the drag applied the brush {applied} times (one undo entry: {edits})"));
                    }
                    let remeshed = meshed - s.meshed_before;
                    if last_touched == 0 || remeshed != last_touched as u64 {
                        s.fail(format!("the stroke touched {last_touched} chunks but {remeshed} were re-meshed"));
                    }
                }
            }
            1 | 4 | 7 | 10 => {
                next = s.run.settled_read_back(f, SETTLE);
            }
            // A arrived: the stroke, through the tool's click action.
            2 => {
                next = s.run.images.len() == 1;
                if next {
                    s.meshed_before = meshed;
                    self.voxel_edit.brush = brush;
                    // The first screen position (the preferred one, then a grid) whose ray meets
                    // a voxel: a world of any shape gets a stroke.
                    match stroke {
                        Some(ndc) => {
                            if let Some(e) = preview_err {
                                s.fail(e);
                            }
                            // A press there, then a drag with the button held: one stroke, one
                            // undo entry.
                            self.actions.push(UiAction::EditVoxels { ndc, drag: false });
                            for at in drag {
                                self.actions.push(UiAction::EditVoxels { ndc: at, drag: true });
                            }
                        }
                        None => {
                            s.fail("no voxel under any screen position".into());
                            s.run.done = true;
                            el.exit();
                            return;
                        }
                    }
                }
            }
            // B arrived: the frame changed and only the touched chunks re-meshed; undo.
            5 => {
                next = s.run.images.len() == 2;
                if next {
                    let d = differing(&s.run.images[0], &s.run.images[1]);
                    s.diffs.push(d);
                    if d < 50 {
                        s.fail(format!("the stroke changed only {d} pixels"));
                    }
                    self.actions.push(UiAction::UndoVoxelEdit);
                }
            }
            // C arrived: back to A; save, redo, load the file back.
            8 => {
                next = s.run.images.len() == 3;
                if next {
                    let d = differing(&s.run.images[0], &s.run.images[2]);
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
                next = s.run.images.len() == 4;
                if next {
                    let d = differing(&s.run.images[0], &s.run.images[3]);
                    s.diffs.push(d);
                    if d * 20 > s.diffs[0] {
                        s.fail(format!("after loading {FILE} {d} pixels still differ (the stroke changed {})", s.diffs[0]));
                    }
                    s.run.done = true;
                    el.exit();
                }
            }
            _ => {}
        }
        s.run.advance(next, f);
    }
}

/// What is wrong with the box brush's preview (None: 12 edges of a cube 13 voxels wide).
fn preview_error(segments: &[[glam::DVec3; 2]], voxel_size: f64) -> Option<String> {
    if segments.len() != 12 {
        return Some(format!("the brush preview has {} segments, not a box's 12", segments.len()));
    }
    let (lo, hi) = segments.iter().flatten().fold((glam::DVec3::MAX, glam::DVec3::MIN), |(a, b), p| (a.min(*p), b.max(*p)));
    let side = (hi - lo) / voxel_size;
    ((side - glam::DVec3::splat(13.0)).abs().max_element() > 1e-6).then(|| format!("the brush preview spans {side:?} voxels, not 13"))
}

/// The stroke's brush: a box of half-extent 6 removing voxels (the colour kept).
fn stroke_brush(b: &crate::voxel::edit::BrushSettings) -> crate::voxel::edit::BrushSettings {
    crate::voxel::edit::BrushSettings { mode: BrushMode::Remove, shape: BrushShape::Box, size: 6, ..*b }
}
