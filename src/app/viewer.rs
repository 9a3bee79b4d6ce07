//! `voxen view`: the interactive viewer (winit window, swapchain, egui panel, async loading,
//! shader hot reload, F12 screenshots, RenderDoc capture of frame N).
#![deny(unsafe_code)]
use super::input::{Command, InputState};
use super::render_cmd::validate_default;
use super::scene_source::parse_size;
use crate::render::frame_driver::{Begin, FrameDriver};
use crate::render::Renderer;
use crate::scene::{apply_texture, demo::demo_scene, AssetEvent, AssetLoader, FpsController, Scene};
use crate::settings::RenderSettings;
use crate::ui::model::{ToolModel, UiAction};
use crate::ui::tools::ToolBox;
use crate::ui::UiLayer;
use crate::vk::{window_extensions, Capture, Gpu, InstanceOptions};
use anyhow::{anyhow, Context};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::{DeviceEvent, ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{CursorGrabMode, Window, WindowId};

#[derive(clap::Args, Debug, Clone)]
pub struct ViewArgs {
    /// Scene file (.gltf, .glb, .obj, .ply), voxel volume (.vox, .dat, .nrrd, .nhdr, a folder of
    /// PNG/TIFF slices), "demo" (default) or "terrain".
    pub scene: Option<PathBuf>,
    /// Initial window size WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Enable the Vulkan validation layer (always on in debug builds).
    #[arg(long)]
    pub validate: bool,
    /// Capture frame N with RenderDoc (needs the librenderdoc package).
    #[arg(long = "capture-frame")]
    pub capture_frame: Option<u32>,
    /// Present without waiting for vertical sync.
    #[arg(long = "no-vsync")]
    pub no_vsync: bool,
    /// Quit after this many frames (for scripted runs and tests).
    #[arg(long = "exit-after")]
    pub exit_after: Option<u64>,
    /// Scripted window test: resizes, a minimise (0x0) and a restore, then quits.
    #[arg(long = "resize-test")]
    pub resize_test: bool,
    /// Scripted soak: N frames of resizes, minimise/restore, scene reloads, a missing scene (the
    /// previous one is kept) and, with --shader-dir, a shader that stops compiling and is fixed
    /// (`app::viewer::soak`); exits non-zero if any check fails.
    #[arg(long = "soak-test", value_name = "FRAMES")]
    pub soak_test: Option<u64>,
    /// Scripted voxel-edit test on a meshed world (`app::viewer::edit_script`): a brush stroke
    /// through the Voxel edit tool's click action, undo, save to `.vox`, redo and load back,
    /// each checked on the re-meshed chunks and the frame; exits non-zero if any check fails.
    #[arg(long = "edit-test")]
    pub edit_test: bool,
    /// Scripted developer-UI test (`app::viewer::ui_script`): opens every tool window, then
    /// edits the first light's intensity and the first material's base colour the way the
    /// Lights and Materials tools do, and checks each edit changed the rendered frame; exits
    /// non-zero if any check fails.
    #[arg(long = "ui-test")]
    pub ui_test: bool,
    /// Once FRAMES frames are drawn, write the window as shown (scene and UI) to FILE (.png)
    /// and quit (README screenshots, scripted runs).
    #[arg(long = "screenshot-after", num_args = 2, value_names = ["FRAMES", "FILE"])]
    pub screenshot_after: Option<Vec<String>>,
    /// Select scene node N at start (the Scene tool's selection, with its gizmo in the view);
    /// for scenes present at start (demo, terrain, a meshed .vox).
    #[arg(long = "select-node", value_name = "N")]
    pub select_node: Option<usize>,
    /// Compile and hot-reload the shaders from this directory (a copy of `shaders/`) instead of
    /// the built-in sources.
    #[arg(long = "shader-dir", value_name = "DIR")]
    pub shader_dir: Option<PathBuf>,
    /// Where the developer UI's layout (open tools, window positions) is kept between runs
    /// (default: `VOXEN_UI_LAYOUT`, else `~/.config/voxen/ui-layout.json`).
    #[arg(long = "ui-layout", value_name = "FILE")]
    pub ui_layout: Option<PathBuf>,
    #[command(flatten)]
    pub post: super::post_args::PostArgs,
    #[command(flatten)]
    pub points: super::point_args::PointArgs,
    #[command(flatten)]
    pub volume: super::volume_args::VolumeArgs,
    #[command(flatten)]
    pub terrain: super::terrain_args::TerrainArgs,
}

/// Counters printed at exit (tests read them).
#[derive(Default, Debug)]
struct Counters {
    frames: u64,
    recreated: u64,
    skipped: u64,
}

struct Running {
    ui: UiLayer,
    /// The renderer's shadow preview image registered with `ui` (once it exists).
    shadow_preview_texture: Option<egui::TextureId>,
    renderer: Renderer,
    driver: FrameDriver,
    /// The frame a requested screenshot is read back from, and where it goes.
    screenshot: Option<(u64, PathBuf)>,
    gpu: Gpu,
    window: Arc<Window>,
}

struct App {
    args: ViewArgs,
    running: Option<Running>,
    error: Option<anyhow::Error>,
    scene: Scene,
    settings: RenderSettings,
    /// The `--tf` transfer function (given to every renderer this app creates).
    transfer: Option<crate::scene::transfer::TransferFunction>,
    loader: AssetLoader,
    request: Option<u64>,
    scene_path: String,
    status: Vec<String>,
    input: InputState,
    controller: FpsController,
    captured: bool,
    capture: Option<Capture>,
    last: Instant,
    start: Instant,
    fps: f32,
    frame_ms: f32,
    counters: Counters,
    screenshots: u32,
    want_screenshot: bool,
    actions: Vec<UiAction>,
    last_reload_check: Instant,
    script_step: u8,
    script_mark: u64,
    soak: soak::SoakScript,
    tools: ToolBox,
    layout_path: Option<PathBuf>,
    /// A material was edited: re-upload the material table before the next frame.
    materials_dirty: bool,
    /// Bumped whenever `scene` is replaced (the tools' thumbnail caches key on it).
    scene_generation: u64,
    /// The Voxel edit tool's brush and path, and what it shows of the edited world.
    voxel_edit: crate::voxel::edit::EditorState,
    /// The brush stroke being dragged: where it last applied, and how often it applied.
    stroke: StrokeState,
    edit_script: edit_script::EditScript,
    ui_script: ui_script::UiScript,
    /// `--screenshot-after`: the frame count to take it at and the file; then whether it was
    /// asked for.
    scripted_shot: Option<(u64, PathBuf)>,
    scripted_shot_taken: bool,
}

mod edit_script;
mod script;
mod soak;
mod ui_script;

/// `--screenshot-after FRAMES FILE`, checked before a window opens (bad input: exit 2).
fn parse_screenshot_after(v: &Option<Vec<String>>) -> anyhow::Result<Option<(u64, PathBuf)>> {
    let Some(v) = v else { return Ok(None) };
    let bad = |why: String| super::exit::BadInput(format!("--screenshot-after: {why}"));
    let [frames, file] = &v[..] else { return Err(bad("expects FRAMES FILE".into()).into()) };
    let n: u64 = frames.parse().map_err(|_| bad(format!("FRAMES '{frames}' is not a whole number")))?;
    if n == 0 {
        return Err(bad("FRAMES must be at least 1".into()).into());
    }
    let path = PathBuf::from(file);
    if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        return Err(bad(format!("{file}: the screenshot is written as PNG (name it .png)")).into());
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(bad(format!("{file}: folder {} does not exist", dir.display())).into());
    }
    Ok(Some((n, path)))
}

pub fn has_display() -> bool {
    std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
}

pub fn run(args: &ViewArgs) -> anyhow::Result<()> {
    args.points.apply();
    if args.capture_frame.is_some() {
        Capture::preload().map_err(|e| anyhow!("--capture-frame: {e}"))?;
    }
    // Bad volume flags / transfer-function files fail before a window opens (exit 2).
    let mut settings = args.post.settings()?;
    args.volume.apply(&mut settings.voxel)?;
    let transfer = args.volume.transfer_function()?;
    let scripted_shot = parse_screenshot_after(&args.screenshot_after)?;
    let event_loop = EventLoop::new().context("opening the display (is DISPLAY set?)")?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let loader = AssetLoader::new(2);
    let (mut scene, request, status) = match &args.scene {
        None => (demo_scene(), None, vec!["built-in demo scene".to_string()]),
        Some(p) if p.as_os_str() == "demo" => (demo_scene(), None, vec!["built-in demo scene".to_string()]),
        Some(p) if p.as_os_str() == "terrain" => (crate::scene::terrain_scene(), None, vec!["procedural terrain (chunks stream around the camera)".to_string()]),
        // A `.vox` with `--mode meshed`: an editable meshed world (loaded here, not streamed).
        Some(p) if args.terrain.mode == Some(super::terrain_args::TerrainMode::Meshed) && p.extension().is_some_and(|e| e.eq_ignore_ascii_case("vox")) => {
            let scene = crate::scene::terrain_source::vox_world_scene(p).map_err(|e| super::exit::BadInput(e.to_string()))?;
            (scene, None, vec![format!("{} as a meshed, editable world", p.display())])
        }
        Some(p) => (Scene::new("empty"), Some(loader.request(p.clone())), vec![format!("loading {}", p.display())]),
    };
    // `--mode` (terrain scene only: a file's scene is still loading and has no terrain here).
    args.terrain.apply(&mut scene, &mut settings)?;
    let mut app = App {
        scene_path: args.scene.as_ref().map(|p| p.display().to_string()).unwrap_or_else(|| "demo".into()),
        args: args.clone(),
        running: None,
        error: None,
        scene,
        settings,
        transfer,
        loader,
        request,
        status,
        input: InputState::default(),
        controller: FpsController::default(),
        captured: false,
        capture: None,
        last: Instant::now(),
        start: Instant::now(),
        fps: 0.0,
        frame_ms: 0.0,
        counters: Counters::default(),
        screenshots: 0,
        want_screenshot: false,
        actions: Vec::new(),
        last_reload_check: Instant::now(),
        script_step: 0,
        script_mark: 0,
        soak: soak::SoakScript::default(),
        tools: ToolBox::default(),
        layout_path: args.ui_layout.clone().or_else(crate::ui::layout::default_path),
        materials_dirty: false,
        scene_generation: 0,
        voxel_edit: Default::default(),
        stroke: Default::default(),
        edit_script: Default::default(),
        ui_script: Default::default(),
        scripted_shot,
        scripted_shot_taken: false,
    };
    if let Some(n) = args.select_node {
        let count = app.scene.nodes.len();
        if n >= count {
            return Err(super::exit::BadInput(format!("--select-node {n}: the scene has {count} nodes at start (0..{count})")).into());
        }
    }
    event_loop.run_app(&mut app).context("event loop")?;
    if let (Some(r), Some(p)) = (&app.running, &app.layout_path) {
        if let Err(e) = crate::ui::layout::save(p, &r.ui.ctx, &app.tools) {
            log::warn!("UI layout not saved: {e}");
        }
    }
    let validation = app.running.as_ref().map(|r| r.gpu.clone());
    let c = &app.counters;
    println!("viewer: {} frames, {} swapchain recreations, {} frames skipped while minimised", c.frames, c.recreated, c.skipped);
    drop(app.running.take());
    if let Some(e) = app.error {
        return Err(e);
    }
    if args.soak_test.is_some() {
        println!("{}", app.soak.summary());
        if !app.soak.failures.is_empty() {
            anyhow::bail!("viewer soak failed:\n{}", app.soak.failures.join("\n"));
        }
    }
    if args.edit_test {
        println!("{}", app.edit_script.summary());
        if !app.edit_script.run.failures.is_empty() {
            anyhow::bail!("viewer edit test failed:\n{}", app.edit_script.run.failures.join("\n"));
        }
    }
    if args.ui_test {
        println!("{}", app.ui_script.summary());
        if !app.ui_script.run.failures.is_empty() {
            anyhow::bail!("viewer UI test failed:\n{}", app.ui_script.run.failures.join("\n"));
        }
    }
    match validation {
        Some(gpu) => super::render_cmd::report_validation(&gpu),
        None => Ok(()),
    }
}

impl App {
    /// A mouse button with the pointer captured: the brush at the voxel under the screen centre
    /// (where the hidden, locked cursor is): left removes, right adds, middle paints, with the
    /// Voxel edit tool's shape, size and colour.
    fn edit_voxels(&mut self, button: winit::event::MouseButton) {
        use crate::voxel::edit::BrushMode;
        use winit::event::MouseButton;
        let mode = match button {
            MouseButton::Left => BrushMode::Remove,
            MouseButton::Right => BrushMode::Add,
            MouseButton::Middle => BrushMode::Paint,
            _ => return,
        };
        self.edit_at(glam::Vec2::ZERO, Some(mode), false);
    }

    /// The brush (`voxel_edit`, its mode replaced by `mode` when given) at the voxel under
    /// screen position `ndc`: the active camera's ray through it (`voxel::edit::pick_cursor`,
    /// the ray of mesh picking) meets the meshed world's stored chunks. `drag`: the stroke goes
    /// on (`TerrainMesh::edit_stroke`: one undo entry), applied only once its centre is
    /// `stroke_spacing` voxels from where it last applied (an even line, not a pile of
    /// applications while the pointer creeps). Returns the chunks sent to re-mesh (None:
    /// nothing to edit, nothing under the cursor, or too close to the last application).
    fn edit_at(&mut self, ndc: glam::Vec2, mode: Option<crate::voxel::edit::BrushMode>, drag: bool) -> Option<Vec<[i32; 3]>> {
        self.scene.active_camera()?;
        if self.running.as_ref()?.renderer.terrain_mesh().is_none() {
            self.status.push("voxel edit: nothing to edit (open a meshed world: voxen view terrain --mode meshed)".into());
            return None;
        }
        let mut b = self.voxel_edit.brush;
        if let Some(m) = mode {
            b.mode = m;
        }
        let Some(pick) = self.pick_at(ndc.into()) else {
            if !drag {
                self.status.push(format!("voxel edit: no voxel under the cursor within {MAX_PICK_VOXELS} voxels"));
            }
            return None;
        };
        let centre = b.centre(&pick);
        let continued = drag && self.stroke.last.is_some();
        if let (true, Some(last)) = (continued, self.stroke.last) {
            if glam::DVec3::from(centre).distance(glam::DVec3::from(last)) < stroke_spacing(&b) {
                return None;
            }
        }
        let t = self.running.as_mut()?.renderer.terrain_mesh_mut()?;
        let touched = t.edit_stroke(b.shape, centre, b.size(), b.brush(), continued);
        self.stroke.applied = if continued { self.stroke.applied + 1 } else { 1 };
        self.stroke.last = Some(centre);
        log::info!("voxel edit: {:?} {:?} of {} at {:?} (face {:?}): {} chunks re-mesh", b.mode, b.shape, b.size, pick.voxel, pick.normal, touched.len());
        Some(touched)
    }

    /// Undo / redo / save / load of the meshed world (the Voxel edit tool, Ctrl+Z / Ctrl+Y).
    fn world_action(&mut self, a: &UiAction) {
        use crate::voxel::io::vox_world;
        let Some(t) = self.running.as_mut().and_then(|r| r.renderer.terrain_mesh_mut()) else {
            self.status.push("voxel edit: nothing to edit (open a meshed world: voxen view terrain --mode meshed)".into());
            return;
        };
        match a {
            UiAction::UndoVoxelEdit => {
                t.undo();
            }
            UiAction::RedoVoxelEdit => {
                t.redo();
            }
            UiAction::SaveVox(p) => match vox_world::save_world(p, &t.store) {
                Ok(report) => self.status.push(format!("saved {}: {report}", p.display())),
                Err(e) => self.status.push(format!("error: save .vox: {e}")),
            },
            UiAction::LoadVox(p) => match vox_world::load_world(p) {
                Ok(world) => {
                    let (edits, outside) = world.changes(&t.store);
                    let (n, touched) = t.edit_voxels(edits);
                    let mut msg = format!("loaded {}: {n} voxels changed in {} chunks (undo restores them)", p.display(), touched.len());
                    if outside > 0 {
                        msg.push_str(&format!("; {outside} voxels lie outside the loaded chunks and were not applied"));
                    }
                    self.status.push(msg);
                }
                Err(e) => self.status.push(format!("error: load .vox: {e}")),
            },
            _ => {}
        }
    }

    /// The brush's outline (world segments) at the voxel under screen position `ndc`, as the
    /// Voxel edit tool draws it (empty: nothing under it, or nothing to edit).
    fn brush_preview(&self, ndc: [f32; 2]) -> Vec<[glam::DVec3; 2]> {
        self.brush_preview_with(&self.voxel_edit.brush, ndc)
    }

    /// `brush_preview` for brush `b`.
    fn brush_preview_with(&self, b: &crate::voxel::edit::BrushSettings, ndc: [f32; 2]) -> Vec<[glam::DVec3; 2]> {
        let voxel_size = self.running.as_ref().and_then(|r| r.renderer.terrain_mesh()).map(|t| t.source.voxel_size);
        match (self.pick_at(ndc), voxel_size) {
            (Some(pick), Some(vs)) => crate::voxel::edit::brush_outline(b, &pick, vs),
            _ => Vec::new(),
        }
    }

    /// The meshed world's voxel under screen position `ndc` (NDC, y down) for the active
    /// camera and the window's aspect (`TerrainMesh::pick_cursor`); None without a meshed world.
    fn pick_at(&self, ndc: [f32; 2]) -> Option<crate::voxel::edit::VoxelPick> {
        let cam = self.scene.active_camera()?;
        let r = self.running.as_ref()?;
        let t = r.renderer.terrain_mesh()?;
        let s = r.window.inner_size();
        let aspect = s.width.max(1) as f32 / s.height.max(1) as f32;
        t.pick_cursor(cam, aspect, glam::Vec2::from(ndc), MAX_PICK_VOXELS)
    }

    /// What the Voxel edit tool shows of the meshed world this frame.
    fn sync_voxel_edit(&mut self) {
        self.voxel_edit.preview = self.voxel_edit.hover.map(|h| self.brush_preview(h)).unwrap_or_default();
        if !self.voxel_edit.stroking {
            self.stroke.last = None;
        }
        let t = self.running.as_ref().and_then(|r| r.renderer.terrain_mesh());
        let e = &mut self.voxel_edit;
        (e.edits, e.redos) = t.map(|t| t.history_depth()).unwrap_or((0, 0));
        e.world = t.map(|t| format!("{} ({} chunks loaded)", if t.source.world.is_some() { "the meshed .vox world" } else { "the meshed terrain" }, t.store.len()));
    }

    fn init(&mut self, el: &ActiveEventLoop) -> anyhow::Result<()> {
        let (w, h) = self.args.size;
        let attrs = Window::default_attributes().with_title("voxen").with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = Arc::new(el.create_window(attrs).context("creating the window")?);
        let display = window.display_handle().map_err(|e| anyhow!("display handle: {e}"))?.as_raw();
        let handle = window.window_handle().map_err(|e| anyhow!("window handle: {e}"))?.as_raw();
        let validate = validate_default(self.args.validate);
        let opts = InstanceOptions { validation: validate, sync_validation: validate, window_extensions: window_extensions(display)?, masked_features: vec![] };
        let gpu = Gpu::new(&opts, true).context("creating the Vulkan device")?;
        if self.args.capture_frame.is_some() {
            self.capture = Some(Capture::new("voxen-capture").map_err(|e| anyhow!("--capture-frame: {e}"))?);
        }
        let size = window.inner_size();
        let driver = FrameDriver::window(&gpu, display, handle, size.width, size.height, !self.args.no_vsync)?;
        let mut renderer = Renderer::new(&gpu, driver.format())?;
        if let Some(dir) = &self.args.shader_dir {
            anyhow::ensure!(dir.join("include").is_dir(), "--shader-dir {}: not a copy of shaders/ (no include/ folder)", dir.display());
            renderer.shaders_mut().set_dir(Some(dir.clone()));
        }
        renderer.set_transfer_function(self.transfer.clone());
        renderer.set_scene(&self.scene, &self.settings)?;
        renderer.set_post_assets(&self.args.post.assets())?;
        let ui = UiLayer::new(&gpu, &window, driver.format(), driver.is_srgb())?;
        if let Some(p) = &self.layout_path {
            match crate::ui::layout::load(p, &ui.ctx, &mut self.tools) {
                Ok(_) => {}
                // An explicit --ui-layout must be readable; the default one is only a convenience.
                Err(e) if self.args.ui_layout.is_some() => return Err(crate::app::exit::BadInput(e.to_string()).into()),
                Err(e) => self.status.push(format!("UI layout ignored: {e}")),
            }
        }
        if let Some(n) = self.args.select_node {
            for w in &mut self.tools.windows {
                w.tool.select_node(Some(n));
            }
        }
        self.running = Some(Running { ui, shadow_preview_texture: None, renderer, driver, screenshot: None, gpu, window });
        Ok(())
    }

    fn fail(&mut self, el: &ActiveEventLoop, e: anyhow::Error) {
        log::error!("{e:#}");
        self.error = Some(e);
        el.exit();
    }

    fn set_capture(&mut self, on: bool) {
        let Some(r) = &self.running else { return };
        self.captured = on;
        if on {
            let _ = r.window.set_cursor_grab(CursorGrabMode::Locked).or_else(|_| r.window.set_cursor_grab(CursorGrabMode::Confined));
        } else {
            let _ = r.window.set_cursor_grab(CursorGrabMode::None);
        }
        r.window.set_cursor_visible(!on);
        self.input.clear();
    }

    fn poll_assets(&mut self) {
        for ev in self.loader.poll() {
            if Some(ev.request()) != self.request {
                continue;
            }
            match ev {
                AssetEvent::SceneLoaded { path, mut scene, .. } => {
                    scene.add_default_lighting_and_camera();
                    let Some(r) = self.running.as_mut() else { continue };
                    match r.renderer.set_scene(&scene, &self.settings) {
                        Ok(()) => {
                            self.status.push(format!("loaded {} ({} triangles), textures streaming", path.display(), scene.triangle_count()));
                            self.scene = scene;
                            self.scene_generation += 1;
                        }
                        Err(e) => self.status.push(format!("{}: GPU upload failed: {e}; previous scene kept", path.display())),
                    }
                }
                ev @ AssetEvent::TextureLoaded { .. } => {
                    if let AssetEvent::TextureLoaded { index, .. } = ev {
                        if apply_texture(&mut self.scene, &ev) {
                            if let Some(r) = self.running.as_mut() {
                                if let Err(e) = r.renderer.texture_arrived(&self.scene, index) {
                                    self.status.push(format!("texture {index}: {e}"));
                                }
                            }
                        }
                    }
                }
                AssetEvent::Failed { path, error, .. } => self.status.push(format!("error: {}: {error} (previous scene kept)", path.display())),
                AssetEvent::Done { .. } => self.status.push("all textures loaded".into()),
            }
        }
    }

    fn handle_actions(&mut self, el: &ActiveEventLoop) {
        for a in std::mem::take(&mut self.actions) {
            match a {
                UiAction::LoadScene(p) if p.as_os_str() == "demo" => {
                    let scene = demo_scene();
                    if let Some(r) = self.running.as_mut() {
                        match r.renderer.set_scene(&scene, &self.settings) {
                            Ok(()) => {
                                self.scene = scene;
                            self.scene_generation += 1;
                                self.request = None;
                                self.status.push("built-in demo scene".into());
                            }
                            Err(e) => self.status.push(format!("demo: {e}")),
                        }
                    }
                }
                UiAction::LoadScene(p) => {
                    self.status.push(format!("loading {}", p.display()));
                    self.request = Some(self.loader.request(p));
                }
                UiAction::ClearScene => {
                    let mut scene = Scene::new("empty");
                    scene.add_default_lighting_and_camera();
                    if let Some(r) = self.running.as_mut() {
                        match r.renderer.set_scene(&scene, &self.settings) {
                            Ok(()) => {
                                self.scene = scene;
                            self.scene_generation += 1;
                                self.request = None;
                                self.status.push("scene cleared".into());
                            }
                            Err(e) => self.status.push(format!("clear: {e}")),
                        }
                    }
                }
                UiAction::MaterialsChanged => self.materials_dirty = true,
                UiAction::TextureRemoved(i) => {
                    if let Some(r) = self.running.as_mut() {
                        r.renderer.texture_removed(i);
                    }
                }
                UiAction::LoadLut { path, texels } => {
                    if let Some(r) = self.running.as_mut() {
                        match r.renderer.set_lut(&texels) {
                            Ok(()) => self.status.push(format!("LUT {}", path.display())),
                            Err(e) => self.status.push(format!("error: {}: {e} (previous LUT kept)", path.display())),
                        }
                    }
                }
                UiAction::SetTransferFunction(tf) => {
                    self.transfer = Some(tf.clone());
                    if let Some(r) = self.running.as_mut() {
                        r.renderer.set_transfer_function(self.transfer.clone());
                    }
                }
                UiAction::RecompileShaders => {
                    if let Some(r) = self.running.as_mut() {
                        let changed = r.renderer.recompile_all_shaders();
                        self.status.push(format!("recompiled {} shader(s)", changed.len()));
                    }
                }
                UiAction::ReloadShader(f) => {
                    if let Some(r) = self.running.as_mut() {
                        let msg = match r.renderer.recompile_shader(&f) {
                            Ok(true) => format!("reloaded {f}"),
                            Ok(false) => format!("{f} did not compile (previous version kept; see Shaders)"),
                            Err(e) => format!("reload {f}: {e}"),
                        };
                        self.status.push(msg);
                    }
                }
                UiAction::OpenShader(p) => self.status.push(open_in_editor(&p)),
                UiAction::Screenshot => self.want_screenshot = true,
                UiAction::Shutdown => el.exit(),
                UiAction::CaptureGraph(on) => {
                    if let Some(r) = self.running.as_mut() {
                        r.renderer.capture_graph(on);
                    }
                }
                // With the pointer captured the click was already a stroke at the screen centre
                // (`window_event`); egui still saw it at the stale cursor position.
                UiAction::EditVoxels { .. } if self.captured => {}
                UiAction::EditVoxels { ndc, drag } => {
                    self.edit_at(glam::Vec2::from(ndc), None, drag);
                }
                a @ (UiAction::UndoVoxelEdit | UiAction::RedoVoxelEdit | UiAction::SaveVox(_) | UiAction::LoadVox(_)) => self.world_action(&a),
                UiAction::Revoxelize => {
                    if let Some(r) = self.running.as_mut() {
                        r.renderer.request_revoxelize();
                        if let Some((res, e)) = r.renderer.gpu_voxel_error() {
                            self.status.push(format!("GPU voxelization at {res}: {e}"));
                        }
                    }
                }
            }
        }
    }

    /// The scripted window test (`--resize-test`): two resizes, a minimise to 0x0 held for ten
    /// loop iterations, a restore and a last resize, then exit.
    fn resize_script(&mut self, el: &ActiveEventLoop) {
        if !self.args.resize_test {
            return;
        }
        let Some(r) = &self.running else { return };
        let (f, skipped) = (self.counters.frames, self.counters.skipped);
        let size = |w: u32, h: u32| {
            let _ = r.window.request_inner_size(winit::dpi::PhysicalSize::new(w, h));
        };
        match self.script_step {
            0 if f >= 5 => size(320, 200),
            1 if f >= 10 => size(640, 360),
            2 if f >= 15 => {
                r.window.set_minimized(true);
                // Without a window manager (Xvfb) nothing iconifies: deliver the 0x0 resize a
                // compositor sends, through the same handler as a real one.
                self.script_mark = skipped;
                self.on_resize(0, 0);
            }
            3 if skipped >= self.script_mark + 10 => {
                r.window.set_minimized(false);
                let s = r.window.inner_size();
                size(500, 320);
                self.on_resize(s.width, s.height);
            }
            4 if f >= 25 => el.exit(),
            _ => return,
        }
        self.script_step += 1;
    }

    fn on_resize(&mut self, w: u32, h: u32) {
        if let Some(r) = self.running.as_mut() {
            r.driver.resize(w, h);
        }
    }

    fn frame(&mut self, el: &ActiveEventLoop) -> anyhow::Result<()> {
        let now = Instant::now();
        let dt = now.duration_since(self.last).as_secs_f32().min(0.25);
        self.last = now;
        self.poll_assets();
        self.handle_actions(el);
        self.resize_script(el);
        self.soak_script(el);
        self.edit_test_script(el);
        self.ui_test_script(el);
        self.sync_voxel_edit();
        let Some(r) = self.running.as_mut() else { return Ok(()) };
        if r.driver.is_minimised() {
            self.counters.skipped += 1;
            std::thread::sleep(Duration::from_millis(5));
            return Ok(());
        }
        if self.last_reload_check.elapsed() > Duration::from_millis(500) {
            self.last_reload_check = Instant::now();
            for f in r.renderer.hot_reload() {
                self.status.push(format!("reloaded {f}"));
            }
        }
        let mv = self.input.take(self.captured);
        if let Some(cam) = self.scene.active_camera_mut() {
            self.controller.update(cam, &mv, dt);
        }
        let mut f = match r.driver.begin(&mut r.renderer)? {
            Begin::Frame(f) => f,
            Begin::Minimised | Begin::Skipped => return Ok(()),
        };
        self.counters.recreated = r.driver.recreations();
        if f.completed > 0 {
            r.ui.frame_completed(f.completed);
        }
        for shot in r.driver.take_readbacks() {
            if let Some((_, path)) = r.screenshot.take_if(|s| s.0 == shot.frame) {
                if self.scripted_shot_taken {
                    // `--screenshot-after`: written, then quit (a failed write is an error).
                    write_png(&shot.image, &path).with_context(|| format!("--screenshot-after: writing {}", path.display()))?;
                    println!("viewer: screenshot of frame {} ({}x{}) written to {}", shot.frame, shot.image.width(), shot.image.height(), path.display());
                    el.exit();
                } else {
                    save_screenshot(&shot.image, &path, &mut self.status);
                }
            } else if self.args.ui_test {
                self.ui_script.run.readback_arrived(shot);
            } else {
                self.edit_script.run.readback_arrived(shot);
            }
        }
        let frame = f.number;
        let capture_now = self.args.capture_frame.map(u64::from) == Some(frame);
        if capture_now {
            if let Some(c) = self.capture.as_mut() {
                c.start();
            }
        }
        // The ShadowMap tool's atlas preview: written by frames while the tool is open.
        r.renderer.set_shadow_preview(self.tools.is_open(crate::ui::tools::SHADOW_MAP))?;
        if let (None, Some(img)) = (r.shadow_preview_texture, r.renderer.shadow_preview()) {
            r.shadow_preview_texture = Some(r.ui.add_image(crate::render::passes::shadow_preview::IMPORT_NAME, img.image.view)?);
        }
        let shadow_preview = match (r.shadow_preview_texture, r.renderer.shadow_preview()) {
            (Some(texture), Some(img)) if img.written => {
                Some(crate::ui::model::ShadowPreviewView { texture, labels: img.labels.clone(), tiles: crate::render::passes::shadow_preview::MAX_CELLS, current: r.renderer.stats().shadow_preview })
            }
            _ => None,
        };
        // UI for this frame.
        let gpu_t = r.renderer.gpu_timings().to_vec();
        let cpu_t = r.renderer.cpu_timings().to_vec();
        let stats = r.renderer.stats().clone();
        let shaders = r.renderer.shaders().files();
        let shader_dir = r.renderer.shaders().dir().map(std::path::Path::to_path_buf);
        let mut shader_errors = r.renderer.shaders().errors();
        if let Some(e) = r.renderer.pipeline_error() {
            shader_errors.push(("pipelines".into(), e.to_string()));
        }
        let device = r.gpu.device().name();
        let validation_errors = r.gpu.validation().error_count();
        let (fps, frame_ms) = (self.fps, self.frame_ms);
        let graph_capture = r.renderer.capturing_graph();
        let graph = r.renderer.last_graph();
        // The helper shows the renderer's grid while the GPU voxelizer is on, else the planned one.
        let voxelizer_grid = r.renderer.gpu_voxel_mapping().filter(|_| self.settings.gpu_voxels.enabled);
        {
            let Self { settings, scene, scene_path, status, actions, tools, scene_generation, voxel_edit, .. } = self;
            let scene_generation = *scene_generation;
            r.ui.run(&r.window, frame, |ui| {
                tools.show(
                    ui,
                    &mut ToolModel {
                        fps,
                        frame_ms,
                        device: &device,
                        gpu_timings: &gpu_t,
                        cpu_timings: &cpu_t,
                        culled: &stats.culled_passes,
                        draws: stats.draws,
                        instances: stats.total_instances,
                        visible_instances: stats.visible_instances,
                        voxelizer_grid,
                        settings,
                        scene,
                        scene_generation,
                        scene_path,
                        status,
                        shaders: shaders.clone(),
                        shader_errors: shader_errors.clone(),
                        shader_dir: shader_dir.clone(),
                        validation_errors,
                        actions,
                        graph,
                        graph_capture,
                        voxel_edit,
                        shadow_preview: shadow_preview.clone(),
                    },
                )
            })?;
        }
        // Material edits of this frame's UI reach the GPU before this frame is recorded.
        if self.actions.contains(&UiAction::MaterialsChanged) {
            self.actions.retain(|a| *a != UiAction::MaterialsChanged);
            self.materials_dirty = true;
        }
        if std::mem::take(&mut self.materials_dirty) {
            r.renderer.update_materials(&self.scene, &self.settings)?;
        }
        for run in [&mut self.edit_script.run, &mut self.ui_script.run] {
            if std::mem::take(&mut run.want_readback) {
                r.driver.read_back(&mut f)?;
                run.waiting_for = Some(frame);
            }
        }
        let scripted = self.scripted_shot.as_ref().filter(|(n, _)| !self.scripted_shot_taken && self.counters.frames + 1 >= *n);
        if let (Some((_, path)), None) = (scripted, &r.screenshot) {
            r.driver.read_back_with_overlays(&mut f)?;
            r.screenshot = Some((frame, path.clone()));
            self.scripted_shot_taken = true;
        } else if std::mem::take(&mut self.want_screenshot) && r.screenshot.is_none() {
            r.driver.read_back(&mut f)?;
            self.screenshots += 1;
            r.screenshot = Some((frame, PathBuf::from(format!("voxen-screenshot-{}.png", self.screenshots))));
        }
        let time = self.start.elapsed().as_secs_f32();
        let ui = &mut r.ui;
        r.driver.record(&mut r.renderer, &f, &self.scene, &self.settings, time, |g, out| ui.add(g, out))?;
        r.driver.end(f)?;
        if capture_now {
            if let Some(c) = self.capture.as_mut() {
                c.end();
                self.status.push(format!("RenderDoc capture: {}", c.last_capture().unwrap_or_else(|| "none written".into())));
            }
        }
        self.counters.frames += 1;
        let ms = dt * 1e3;
        self.frame_ms = if self.frame_ms == 0.0 { ms } else { self.frame_ms * 0.9 + ms * 0.1 };
        self.fps = if self.frame_ms > 0.0 { 1e3 / self.frame_ms } else { 0.0 };
        if self.args.exit_after.map(|n| self.counters.frames >= n).unwrap_or(false) {
            el.exit();
        }
        Ok(())
    }
}

/// How far (voxels) a brush stroke's pick reaches.
const MAX_PICK_VOXELS: f32 = 1024.0;

/// Starts the user's editor on `path` ($VISUAL, then $EDITOR, else xdg-open); the status line.
fn open_in_editor(path: &std::path::Path) -> String {
    let editor = std::env::var("VISUAL").or_else(|_| std::env::var("EDITOR")).unwrap_or_else(|_| "xdg-open".into());
    let mut words = editor.split_whitespace();
    let Some(program) = words.next() else { return format!("open {}: no editor set ($VISUAL / $EDITOR)", path.display()) };
    match std::process::Command::new(program).args(words).arg(path).spawn() {
        Ok(mut child) => {
            // Reaped when the editor exits (no zombie while the viewer runs).
            std::thread::spawn(move || child.wait());
            format!("opened {} in {program}", path.display())
        }
        Err(e) => format!("open {} with {program}: {e}", path.display()),
    }
}

/// Writes a screenshot as an RGB PNG (the window's alpha is always opaque) at the encoder's
/// best compression with adaptive filters: about half the size of the default encoding.
fn write_png(img: &image::RgbaImage, path: &std::path::Path) -> anyhow::Result<()> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let rgb = image::DynamicImage::ImageRgba8(img.clone()).into_rgb8();
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    rgb.write_with_encoder(PngEncoder::new_with_quality(file, CompressionType::Best, FilterType::Adaptive))?;
    Ok(())
}

fn save_screenshot(img: &image::RgbaImage, path: &std::path::Path, status: &mut Vec<String>) {
    match write_png(img, path) {
        Ok(()) => status.push(format!("screenshot saved to {}", path.display())),
        Err(e) => status.push(format!("screenshot {}: {e}", path.display())),
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.running.is_none() && self.error.is_none() {
            if let Err(e) = self.init(el) {
                self.fail(el, e);
            }
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let consumed = match self.running.as_mut() {
            Some(r) => r.ui.on_event(&r.window, &event),
            None => false,
        };
        match event {
            WindowEvent::CloseRequested => el.exit(),
            WindowEvent::Resized(s) => self.on_resize(s.width, s.height),
            WindowEvent::KeyboardInput { event, .. } => {
                let pressed = event.state == ElementState::Pressed;
                // Keys reach the camera only when the pointer is captured (or egui is idle).
                if consumed && !self.captured && pressed {
                    return;
                }
                match self.input.key(event.physical_key, pressed) {
                    Some(Command::ToggleUi) => {
                        if let Some(r) = self.running.as_mut() {
                            r.ui.visible = !r.ui.visible;
                        }
                    }
                    Some(Command::ToggleCapture) => {
                        let on = !self.captured;
                        self.set_capture(on);
                    }
                    Some(Command::Screenshot) => self.want_screenshot = true,
                    Some(Command::Quit) => el.exit(),
                    Some(Command::Undo) => self.world_action(&UiAction::UndoVoxelEdit),
                    Some(Command::Redo) => self.world_action(&UiAction::RedoVoxelEdit),
                    None => {}
                }
            }
            // Voxel editing on the meshed terrain (`--mode meshed`), pointer captured: the brush
            // acts where the CPU DDA from the eye along the view direction (the centre of the
            // screen, where the captured cursor is) first meets a voxel. Left: remove, right:
            // add in front of the hit face, middle: paint; the Voxel edit tool's shape, size and
            // colour. Uncaptured, a click on the view with the Voxel edit tool open edits at the
            // cursor (`UiAction::EditVoxels`, from `ui::tools::voxel_edit::interact`).
            WindowEvent::MouseInput { state: ElementState::Pressed, button, .. } if self.captured && !consumed => self.edit_voxels(button),
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame(el) {
                    self.fail(el, e);
                }
            }
            _ => {}
        }
    }

    fn device_event(&mut self, _el: &ActiveEventLoop, _id: winit::event::DeviceId, event: DeviceEvent) {
        if let DeviceEvent::MouseMotion { delta } = event {
            if self.captured {
                self.input.mouse_motion(delta.0, delta.1);
            }
        }
    }

    fn about_to_wait(&mut self, _el: &ActiveEventLoop) {
        if let Some(r) = &self.running {
            r.window.request_redraw();
        }
    }
}

/// The brush stroke being dragged (`App::edit_at`).
#[derive(Default, Debug)]
struct StrokeState {
    /// Where the stroke last applied (brush centre, world voxels); None: no stroke.
    last: Option<[f64; 3]>,
    /// Applications of the current (or last) stroke.
    applied: usize,
}

/// Voxels a dragged stroke's centre moves before it applies again: the brush's size (so the
/// applications overlap into a continuous line), at least one voxel.
fn stroke_spacing(b: &crate::voxel::edit::BrushSettings) -> f64 {
    b.size().max(1.0)
}
