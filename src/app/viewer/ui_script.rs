//! The scripted developer-UI test (`voxen view demo --ui-test`): every tool window of the
//! `ToolBox` is opened (`ToolBox::set_open`, what the Tools menu's checkboxes set) and drawn by
//! egui, each must then have a window area in egui's memory; the frame is read back twice with
//! nothing edited (A, A': they must agree, or a changed frame would prove nothing); the first
//! light's intensity is quartered and the frame read back (B), which must differ from A'; the
//! first material's base colour is made red and the frame read back (C), which must differ
//! from B. The frames are read before the UI is drawn over them (the scene, not the windows).
//!
//! How the edits are made: not by synthesised clicks on the egui widgets but through the same
//! model path those widgets write to. The Lights tool's intensity slider edits
//! `Scene::lights[i].intensity` in the `ToolModel` in place (the renderer reads the lights every
//! frame); the Materials tool's colour button edits `Scene::materials[i].base_color` in place
//! and, as the tool does when a material differs from the frame before, pushes
//! `UiAction::MaterialsChanged`, on which the viewer re-uploads the material table. The script
//! does exactly those two writes between frames, so a break anywhere after the widget (the
//! light or material upload, the shading, the action's handling) fails the test.
//!
//! Every wait is on frame counts and on the read-back of a given frame arriving, never on time;
//! a step that does not finish within `TIMEOUT` frames fails. The summary line is printed at
//! exit and any failure makes the viewer exit non-zero.
use super::App;
use super::script::{differing, ScriptRun};
use crate::ui::model::UiAction;
use winit::event_loop::ActiveEventLoop;

/// Frames a step may wait for a read-back.
const TIMEOUT: u64 = 600;
/// Frames drawn after opening the tools or an edit before the frame is read back (the tools'
/// first layout passes, texture uploads, temporal filters).
const SETTLE: u64 = 6;
/// The least share of the view (1 / N of its pixels) an edit must change.
const MIN_CHANGED_SHARE: usize = 100;
/// The most pixels two frames with no edit between them may differ in (dithering, none here).
const MAX_STILL_DIFF: usize = 0;
/// What the light edit multiplies the first light's intensity by.
const INTENSITY_SCALE: f32 = 0.25;
/// The base colour the material edit gives the first material.
const EDITED_BASE_COLOUR: [f32; 4] = [1.0, 0.1, 0.1, 1.0];

const LABEL: &str = "ui test";

#[derive(Default, Debug)]
pub struct UiScript {
    pub run: ScriptRun,
    /// Tool windows egui laid out, of how many.
    tools_drawn: usize,
    tools: usize,
    /// Tiles of the ShadowMap tool's atlas preview the frames wrote while it was open.
    shadow_tiles: usize,
    /// Pixels that differ: A vs A' (no edit), A' vs B (light), B vs C (material).
    pub diffs: Vec<usize>,
}

impl UiScript {
    pub fn summary(&self) -> String {
        let px = self.run.images.first().map(|i| i.width() as usize * i.height() as usize).unwrap_or(0);
        format!(
            "ui test: {} steps, {} of {} tool windows drawn, {} shadow preview tiles, pixels changed of {px} (no edit, light intensity, material colour): {:?}, {} failures",
            self.run.step,
            self.tools_drawn,
            self.tools,
            self.shadow_tiles,
            self.diffs,
            self.run.failures.len()
        )
    }

    fn fail(&mut self, what: String) {
        self.run.fail(LABEL, what);
    }

    /// Compares the last two frames read back; `edit` names what came between them.
    fn check_changed(&mut self, edit: &str) {
        let n = self.run.images.len();
        let (a, b) = (&self.run.images[n - 2], &self.run.images[n - 1]);
        let d = differing(a, b);
        let least = a.width() as usize * a.height() as usize / MIN_CHANGED_SHARE;
        self.diffs.push(d);
        if d < least {
            self.fail(format!("{edit} changed {d} pixels of the frame (at least {least} expected)"));
        }
    }
}

impl App {
    pub(super) fn ui_test_script(&mut self, el: &ActiveEventLoop) {
        if !self.args.ui_test || self.ui_script.run.done {
            return;
        }
        let f = self.counters.frames;
        let names: Vec<String> = self.tools.names().iter().map(|n| n.to_string()).collect();
        let drawn = self.running.as_ref().map(|r| r.ui.ctx.memory(|m| names.iter().filter(|n| m.area_rect(egui::Id::new(("voxen.tool", n.as_str()))).is_some()).count())).unwrap_or(0);
        // The ShadowMap tool is open: frames write its preview (the demo's sun casts shadows).
        let shadow_tiles = self.running.as_ref().and_then(|r| r.renderer.shadow_preview().filter(|p| p.written && r.renderer.stats().shadow_preview)).map_or(0, |p| p.labels.len());
        let s = &mut self.ui_script;
        if s.run.timed_out(LABEL, f, TIMEOUT) {
            el.exit();
            return;
        }
        let mut next = true;
        match s.run.step {
            // Open every tool, as the Tools menu's checkboxes do.
            0 => {
                let unknown = self.tools.set_open(&names);
                debug_assert!(unknown.is_empty());
                s.tools = names.len();
                s.run.mark = f;
            }
            // Settle, then read back A (and later A', B, C).
            1 | 3 | 6 | 9 => {
                next = s.run.settled_read_back(f, SETTLE);
            }
            // A arrived: every tool window was laid out; read A' with nothing edited.
            2 => {
                next = s.run.images.len() == 1;
                if next {
                    s.tools_drawn = drawn;
                    if drawn != names.len() || self.tools.open_names().len() != names.len() {
                        s.fail(format!("{drawn} of {} tool windows were drawn", names.len()));
                    }
                    s.shadow_tiles = shadow_tiles;
                    if shadow_tiles == 0 {
                        s.fail("the open ShadowMap tool's atlas preview was not written".into());
                    }
                    s.run.mark = f;
                }
            }
            // A' arrived: with no edit the frame must not change; the light edit.
            4 => {
                next = s.run.images.len() == 2;
                if next {
                    let d = differing(&s.run.images[0], &s.run.images[1]);
                    s.diffs.push(d);
                    if d > MAX_STILL_DIFF {
                        s.fail(format!("with nothing edited {d} pixels changed between two frames: a change after an edit would prove nothing"));
                    }
                    // The Lights tool's intensity slider: the light in the model, in place.
                    match self.scene.lights.first_mut() {
                        Some(l) => l.intensity *= INTENSITY_SCALE,
                        None => {
                            s.fail("the scene has no light to edit".into());
                            s.run.done = true;
                            el.exit();
                            return;
                        }
                    }
                }
            }
            5 => s.run.mark = f,
            // B arrived: the light edit changed the frame; the material edit.
            7 => {
                next = s.run.images.len() == 3;
                if next {
                    s.check_changed("quartering the first light's intensity");
                    // The Materials tool's base-colour button, then its change notice.
                    match self.scene.materials.first_mut() {
                        Some(m) => m.base_color = EDITED_BASE_COLOUR,
                        None => {
                            s.fail("the scene has no material to edit".into());
                            s.run.done = true;
                            el.exit();
                            return;
                        }
                    }
                    self.actions.push(UiAction::MaterialsChanged);
                }
            }
            8 => s.run.mark = f,
            // C arrived: the material edit changed the frame; done.
            10 => {
                next = s.run.images.len() == 4;
                if next {
                    s.check_changed("the first material's base colour");
                    s.run.done = true;
                    el.exit();
                }
            }
            _ => {}
        }
        s.run.advance(next, f);
    }
}
