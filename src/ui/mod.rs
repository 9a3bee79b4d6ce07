//! egui integration: input from winit, the developer tools (`tools`, one window each, opened
//! from a menu bar), and a graph pass that draws them.
#![deny(unsafe_code)]
pub mod gizmo;
pub mod gizmo_rotate;
pub mod gizmo_scale;
pub mod graph_view;
pub mod helpers;
pub mod layout;
pub mod light_helpers;
pub mod model;
pub mod settings_menu;
pub mod split_handle;
pub mod tf_editor;
pub mod thumbnails;
pub mod tools;
pub mod viewport;
pub mod volume_panel;
pub mod widgets;

use crate::graph::{Graph, Handle, Image, PassId};
use crate::vk::{raw as vk, Access, GfxResult, Gpu, PassKind, UiRenderer};
use winit::window::Window;

pub struct UiLayer {
    pub ctx: egui::Context,
    state: egui_winit::State,
    renderer: UiRenderer,
    primitives: Vec<egui::ClippedPrimitive>,
    pixels_per_point: f32,
    /// Right Ctrl toggles the panel, as in the original.
    pub visible: bool,
    /// Frame-graph imports the UI shows as user textures (`add_image`): the UI pass reads
    /// each one this frame's graph has, so the graph orders its writers before the UI.
    user_images: Vec<&'static str>,
}

impl UiLayer {
    pub fn new(gpu: &Gpu, window: &Window, format: vk::Format, srgb: bool) -> GfxResult<Self> {
        let ctx = egui::Context::default();
        let max = gpu.limits().max_image_dimension2_d as usize;
        let state = egui_winit::State::new(ctx.clone(), egui::ViewportId::ROOT, window, Some(window.scale_factor() as f32), None, Some(max));
        Ok(Self { ctx, state, renderer: UiRenderer::new(gpu, format, srgb)?, primitives: Vec::new(), pixels_per_point: 1.0, visible: true, user_images: Vec::new() })
    }

    /// Returns true when egui wants the event (the camera must not see it).
    pub fn on_event(&mut self, window: &Window, event: &winit::event::WindowEvent) -> bool {
        self.state.on_window_event(window, event).consumed && self.visible
    }

    pub fn wants_pointer(&self) -> bool {
        self.visible && (self.ctx.egui_wants_pointer_input() || self.ctx.is_pointer_over_egui())
    }

    /// Runs the UI for this frame and uploads its textures (`frame` is the frame number that
    /// will draw it).
    pub fn run(&mut self, window: &Window, frame: u64, mut build: impl FnMut(&mut egui::Ui)) -> GfxResult<()> {
        let input = self.state.take_egui_input(window);
        let visible = self.visible;
        let out = self.ctx.run_ui(input, |ui| {
            if visible {
                build(ui);
            }
        });
        self.state.handle_platform_output(window, out.platform_output);
        self.pixels_per_point = out.pixels_per_point;
        self.primitives = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        self.renderer.update_textures(out.textures_delta, frame)
    }

    /// Shows the image imported into the frame graph as `import_name` (whose view is `view`,
    /// alive as long as this layer) as an egui texture.
    pub fn add_image(&mut self, import_name: &'static str, view: vk::ImageView) -> GfxResult<egui::TextureId> {
        let id = self.renderer.add_user_image(view)?;
        self.user_images.push(import_name);
        Ok(id)
    }

    pub fn frame_completed(&mut self, frame: u64) {
        self.renderer.frame_completed(frame);
    }

    /// Adds the "ui" pass drawing this frame's UI over `target`.
    pub fn add<'a>(&'a mut self, g: &mut Graph<'a>, target: &mut Handle<Image>) {
        if self.primitives.is_empty() {
            return;
        }
        let extent = g.extent(target);
        let Self { renderer, primitives, pixels_per_point, user_images, .. } = self;
        let ppp = *pixels_per_point;
        let shown: Vec<_> = user_images.iter().filter_map(|name| g.latest_import(name)).collect();
        let mut pass = g.pass(PassId::Ui, PassKind::Graphics).color(target, None);
        for h in &shown {
            pass = pass.reads(h, Access::Sampled);
        }
        pass.record(move |ctx| renderer.draw(ctx.rec.cmd, extent, ppp, primitives));
    }
}
