//! The scripted viewer soak (`voxen view SCENE --soak-test N [--shader-dir DIR]`): N frames in
//! cycles of `CYCLE` frames, each cycle resizing the window, minimising it to 0x0 and restoring
//! it, reloading the scene (`SCENE`, through the asynchronous loader), asking for a scene file
//! that does not exist (the previous scene must stay), and, with `--shader-dir`, breaking the
//! tone-map include so that it no longer compiles (the previous pipelines must stay and the
//! frames keep coming) and then fixing it (the reload must pick it up). Every check that fails
//! is collected; the summary line is printed at exit and any failure makes the viewer exit
//! non-zero (with validation, any validation message does too).
use super::App;
use crate::ui::model::UiAction;
use std::path::PathBuf;
use winit::event_loop::ActiveEventLoop;

/// Frames per cycle.
pub const CYCLE: u64 = 200;
/// The include the shader step breaks and fixes, and the line it edits.
const SHADER: &str = "include/tonemap_main.glsl";
const LINE: &str = "o_color = vec4(c, 1.0);";
/// A scene path that does not exist.
pub const MISSING: &str = "soak-missing-scene.gltf";
const SIZES: [(u32, u32); 3] = [(320, 200), (480, 270), (256, 256)];

#[derive(Default, Debug)]
pub struct SoakScript {
    step: u8,
    cycle_start: u64,
    mark: u64,
    /// The scene's triangle count and status length before the missing-scene request.
    before_missing: (usize, usize),
    original: Option<String>,
    pub cycles: u64,
    pub resizes: u64,
    pub minimised: u64,
    pub loads: u64,
    pub kept_after_bad_load: u64,
    pub shader_breaks: u64,
    pub shader_fixes: u64,
    pub failures: Vec<String>,
}

impl SoakScript {
    pub fn summary(&self) -> String {
        format!(
            "soak: {} cycles, {} resizes, {} minimised, {} scene loads, {} bad loads kept the scene, {} shader breaks kept the pipelines, {} shader fixes reloaded, {} failures",
            self.cycles, self.resizes, self.minimised, self.loads, self.kept_after_bad_load, self.shader_breaks, self.shader_fixes, self.failures.len()
        )
    }

    fn fail(&mut self, what: String) {
        log::error!("soak: {what}");
        self.failures.push(what);
    }
}

/// Writes `text` to `path` with a modification time `step` minutes ahead, so the hot reloader
/// sees a strictly newer file on every edit without waiting for the clock.
fn write_newer(path: &std::path::Path, text: &str, step: u64) -> std::io::Result<()> {
    std::fs::write(path, text)?;
    let t = std::time::SystemTime::now() + std::time::Duration::from_secs(60 * step);
    std::fs::File::options().write(true).open(path)?.set_modified(t)
}

impl App {
    /// One step of the soak script before a frame (see the module comment).
    pub(super) fn soak_script(&mut self, el: &ActiveEventLoop) {
        let Some(total) = self.args.soak_test else { return };
        let (f, skipped) = (self.counters.frames, self.counters.skipped);
        if f >= total {
            el.exit();
            return;
        }
        let Some(r) = self.running.as_mut() else { return };
        let s = &mut self.soak;
        let c = f - s.cycle_start;
        let shader_path = self.args.shader_dir.as_ref().map(|d| d.join(SHADER));
        match s.step {
            0 if c >= 10 => {
                let (w, h) = SIZES[(s.cycles % 3) as usize];
                let _ = r.window.request_inner_size(winit::dpi::PhysicalSize::new(w, h));
                s.resizes += 1;
            }
            1 if c >= 30 => {
                // Xvfb has no window manager: deliver the 0x0 resize a compositor would send.
                r.window.set_minimized(true);
                r.driver.resize(0, 0);
                s.mark = skipped;
                s.minimised += 1;
            }
            2 if skipped >= s.mark + 5 => {
                r.window.set_minimized(false);
                let size = r.window.inner_size();
                r.driver.resize(size.width, size.height);
            }
            3 if c >= 60 => {
                self.actions.push(UiAction::LoadScene(PathBuf::from(&self.scene_path)));
                s.loads += 1;
            }
            4 if c >= 100 => {
                s.before_missing = (self.scene.triangle_count(), self.status.len());
                self.actions.push(UiAction::LoadScene(PathBuf::from(MISSING)));
            }
            5 if c >= 130 => {
                let kept = self.scene.triangle_count() == s.before_missing.0 && s.before_missing.0 > 0;
                let reported = self.status[s.before_missing.1.min(self.status.len())..].iter().any(|m| m.contains(MISSING) && m.contains("previous scene kept"));
                if kept && reported {
                    s.kept_after_bad_load += 1;
                } else {
                    let msgs = self.status[s.before_missing.1.min(self.status.len())..].join(" | ");
                    s.fail(format!("cycle {}: the missing scene {MISSING} did not keep the previous scene (triangles {} -> {}, messages: {msgs})", s.cycles, s.before_missing.0, self.scene.triangle_count()));
                }
            }
            6 if c >= 140 => {
                if let Some(p) = &shader_path {
                    let good = s.original.get_or_insert_with(|| std::fs::read_to_string(p).unwrap_or_default()).clone();
                    if !good.contains(LINE) {
                        s.fail(format!("{} does not contain '{LINE}'", p.display()));
                    } else if let Err(e) = write_newer(p, &good.replace(LINE, "o_color = vec4(c, 1.0) + soak_undefined_symbol;"), 2 * s.cycles + 1) {
                        s.fail(format!("{}: {e}", p.display()));
                    } else {
                        let changed = r.renderer.hot_reload();
                        let errors = r.renderer.shaders().errors();
                        if changed.is_empty() && errors.iter().any(|e| e.1.contains("soak_undefined_symbol")) {
                            s.shader_breaks += 1;
                        } else {
                            s.fail(format!("cycle {}: a broken shader was accepted (changed {changed:?}, errors {errors:?})", s.cycles));
                        }
                    }
                }
            }
            7 if c >= 170 => {
                if let (Some(p), Some(good)) = (&shader_path, s.original.clone()) {
                    match write_newer(p, &good, 2 * s.cycles + 2) {
                        Err(e) => s.fail(format!("{}: {e}", p.display())),
                        Ok(()) => {
                            let changed = r.renderer.hot_reload();
                            if changed.iter().any(|c| c.starts_with("tonemap")) && r.renderer.shaders().errors().is_empty() {
                                s.shader_fixes += 1;
                            } else {
                                s.fail(format!("cycle {}: the fixed shader was not reloaded (changed {changed:?}, errors {:?})", s.cycles, r.renderer.shaders().errors()));
                            }
                        }
                    }
                }
            }
            8 if c >= CYCLE => {
                s.cycles += 1;
                s.cycle_start = f;
                s.step = 0;
                return;
            }
            _ => return,
        }
        s.step += 1;
    }
}
