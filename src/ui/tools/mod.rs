//! The developer tools: one file per tool, each an egui window opened and closed from the menu
//! bar (`ToolBox::show`). Plain egui windows rather than egui_dock: they need no extra crate,
//! overlap the viewport instead of shrinking it, and egui's own memory remembers where each one
//! was (saved with the open set by `ui::layout`).
#![deny(unsafe_code)]
use super::model::{ToolModel, UiAction};

mod cameras;
mod effects;
mod graph;
mod hdr;
mod lights;
mod materials;
mod meshes;
mod profiler;
mod rendering;
mod scene;
mod shaders;
mod shadow_map;
mod textures;
mod voxel_edit;
mod voxelizer;
mod volume;
mod xray;

pub use shadow_map::NAME as SHADOW_MAP;
pub use voxel_edit::NAME as VOXEL_EDIT;

/// One developer tool.
pub trait Tool {
    /// Window title and menu entry (also the key in the saved layout).
    fn name(&self) -> &'static str;
    /// Called every frame whether the window is open or not (e.g. to record history).
    fn update(&mut self, _m: &ToolModel) {}
    /// The window's contents; edits go straight into the model (live).
    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel);
    /// The scene node this tool has selected (the Scene tool), shared with viewport picking.
    fn selected_node(&self) -> Option<usize> {
        None
    }
    /// Selects a node (picked in the viewport).
    fn select_node(&mut self, _node: Option<usize>) {}
    /// The light this tool has selected (the Lights tool), for its viewport gizmo.
    fn selected_light(&self) -> Option<usize> {
        None
    }
    /// The gizmo mode this tool chose (the Scene tool).
    fn gizmo_mode(&self) -> Option<super::gizmo::GizmoMode> {
        None
    }
    /// Sets the gizmo mode (a 1 / 2 / 3 / 4 key over the view).
    fn set_gizmo_mode(&mut self, _mode: super::gizmo::GizmoMode) {}
}

/// A tool and whether its window is open.
pub struct ToolWindow {
    pub tool: Box<dyn Tool>,
    pub open: bool,
}

/// Every tool, in menu order, and the settings-file path of the Settings menu.
pub struct ToolBox {
    pub windows: Vec<ToolWindow>,
    pub settings_path: String,
    /// The selected node's gizmo (its mode, from the Scene tool, and drag state).
    pub gizmo: super::gizmo::Gizmo,
    /// The selected light's gizmo (while the Lights tool is open).
    pub light_gizmo: super::gizmo::Gizmo,
}

/// The tools open on a first run (no saved layout).
pub const DEFAULT_OPEN: [&str; 2] = ["Profiler", "Rendering"];

impl Default for ToolBox {
    fn default() -> Self {
        let tools: Vec<Box<dyn Tool>> = vec![
            Box::new(profiler::Profiler::default()),
            Box::new(rendering::Rendering),
            Box::new(effects::Effects),
            Box::new(hdr::HdrColor::default()),
            Box::new(shadow_map::ShadowMap),
            Box::new(xray::Xray),
            Box::new(lights::Lights::default()),
            Box::new(materials::Materials::default()),
            Box::new(meshes::Meshes),
            Box::new(textures::Textures),
            Box::new(cameras::Cameras),
            Box::new(scene::SceneTool::default()),
            Box::new(shaders::Shaders),
            Box::new(voxelizer::Voxelizer::default()),
            Box::new(voxel_edit::VoxelEdit),
            Box::new(volume::Volume::default()),
            Box::new(graph::RenderGraph),
        ];
        let windows = tools.into_iter().map(|tool| ToolWindow { open: DEFAULT_OPEN.contains(&tool.name()), tool }).collect();
        Self { windows, settings_path: "voxen-settings.toml".into(), gizmo: Default::default(), light_gizmo: Default::default() }
    }
}

impl ToolBox {
    pub fn names(&self) -> Vec<&'static str> {
        self.windows.iter().map(|w| w.tool.name()).collect()
    }

    pub fn open_names(&self) -> Vec<String> {
        self.windows.iter().filter(|w| w.open).map(|w| w.tool.name().to_string()).collect()
    }

    /// Opens exactly the named tools; returns the names that are not tools.
    pub fn set_open(&mut self, names: &[String]) -> Vec<String> {
        for w in &mut self.windows {
            w.open = names.iter().any(|n| n == w.tool.name());
        }
        names.iter().filter(|n| !self.windows.iter().any(|w| w.tool.name() == n.as_str())).cloned().collect()
    }

    pub fn is_open(&self, name: &str) -> bool {
        self.windows.iter().any(|w| w.open && w.tool.name() == name)
    }

    /// The menu bar and every open tool window.
    pub fn show(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        for w in &mut self.windows {
            w.tool.update(m);
        }
        // The xray split's animation runs whether its window is open or not.
        if xray::animate(m.settings, ui.ctx().input(|i| i.time)) {
            ui.ctx().request_repaint();
        }
        // Thumbnails of a replaced scene are freed even while no tool shows them.
        super::thumbnails::sync(ui.ctx(), m.scene_generation);
        egui::Panel::top("voxen.menu").show(ui, |ui| {
            egui::MenuBar::new().ui(ui, |ui| self.menu_bar(ui, m));
        });
        let ctx = ui.ctx().clone();
        for w in &mut self.windows {
            let name = w.tool.name();
            let tool = &mut w.tool;
            egui::Window::new(name).id(egui::Id::new(("voxen.tool", name))).open(&mut w.open).default_width(320.0).vscroll(true).show(&ctx, |ui| tool.ui(ui, m));
        }
        // 1 / 2 / 3 / 4 over the view (not while typing) switch the gizmo's mode.
        if !ctx.egui_wants_keyboard_input() {
            let key = ctx.input(|i| i.events.iter().find_map(|e| match e {
                egui::Event::Key { key, pressed: true, modifiers, .. } if modifiers.is_none() => super::gizmo::GizmoMode::from_key(*key),
                _ => None,
            }));
            if let Some(mode) = key {
                for w in &mut self.windows {
                    w.tool.set_gizmo_mode(mode);
                }
            }
        }
        let mode = self.windows.iter().find_map(|w| w.tool.gizmo_mode()).unwrap_or_default();
        self.gizmo.mode = mode;
        self.light_gizmo.mode = mode;
        // The voxelizer volume and the main camera's frustum, when asked for.
        super::helpers::draw(&ctx, m);
        // The split-screen xray's grip (a drag on it is not a pick).
        let mut busy = super::split_handle::interact(&ctx, m.settings);
        // With the Lights tool open: light icons, and the selected light's gizmo.
        if let Some(camera) = m.scene.active_camera().cloned() {
            if let Some(l) = self.windows.iter().filter(|w| w.open).find_map(|w| w.tool.selected_light()) {
                super::light_helpers::draw_icons(&ctx, &camera, m.scene);
                busy |= super::light_helpers::interact(&ctx, &camera, m.scene, l, &mut self.light_gizmo);
            }
        }
        // With the Voxel edit tool open, a click on the 3D view is a brush stroke.
        if self.is_open(VOXEL_EDIT) {
            busy |= voxel_edit::interact(&ctx, m);
        }
        // Otherwise it picks a node; the selection is the Scene tool's.
        let mut selected = self.selected_node();
        if super::viewport::interact(&ctx, m, &mut selected, &mut self.gizmo, busy) {
            for w in &mut self.windows {
                w.tool.select_node(selected);
            }
        }
    }

    /// The selected scene node (picked in the view or chosen in the Scene tool).
    pub fn selected_node(&self) -> Option<usize> {
        self.windows.iter().find_map(|w| w.tool.selected_node())
    }

    fn menu_bar(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        ui.menu_button("Tools", |ui| {
            for w in &mut self.windows {
                ui.checkbox(&mut w.open, w.tool.name());
            }
        });
        ui.menu_button("Settings", |ui| super::settings_menu::show(ui, &mut self.settings_path, m));
        if ui.button("Screenshot").clicked() {
            m.actions.push(UiAction::Screenshot);
        }
        if ui.button("Shutdown").clicked() {
            m.actions.push(UiAction::Shutdown);
        }
        ui.label(format!("{:.0} fps  {:.2} ms  {}", m.fps, m.frame_ms, m.device));
        if m.validation_errors > 0 {
            ui.colored_label(egui::Color32::RED, format!("{} validation errors (see log)", m.validation_errors));
        }
    }
}
