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

use crate::graph::{Graph, Handle, Image, ImportedImage, PassId};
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
    /// The frame number the last `run` was for (its uploads are recorded by that frame).
    frame: u64,
}

impl UiLayer {
    pub fn new(gpu: &Gpu, window: &Window, format: vk::Format, srgb: bool) -> GfxResult<Self> {
        let ctx = egui::Context::default();
        let max = gpu.limits().max_image_dimension2_d as usize;
        let state = egui_winit::State::new(ctx.clone(), egui::ViewportId::ROOT, window, Some(window.scale_factor() as f32), None, Some(max));
        Ok(Self { ctx, state, renderer: UiRenderer::new(gpu, format, srgb)?, primitives: Vec::new(), pixels_per_point: 1.0, visible: true, user_images: Vec::new(), frame: 0 })
    }

    /// Returns true when egui wants the event (the camera must not see it).
    pub fn on_event(&mut self, window: &Window, event: &winit::event::WindowEvent) -> bool {
        self.state.on_window_event(window, event).consumed && self.visible
    }

    pub fn wants_pointer(&self) -> bool {
        self.visible && (self.ctx.egui_wants_pointer_input() || self.ctx.is_pointer_over_egui())
    }

    /// Runs the UI for this frame (`frame`: the number of the frame that will draw it) and
    /// queues its texture uploads for that frame's graph.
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
        self.renderer.update_textures(out.textures_delta, frame)?;
        self.renderer.remap(&mut self.primitives);
        self.frame = frame;
        Ok(())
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

    /// Adds this frame's texture uploads ("ui.upload" transfer passes) and the "ui" pass
    /// drawing the UI over `target`, which reads the uploaded textures and the engine images
    /// shown (`add_image`) that this graph writes.
    pub fn add<'a>(&'a mut self, g: &mut Graph<'a>, target: &mut Handle<Image>) {
        let extent = g.extent(target);
        let Self { renderer, primitives, pixels_per_point, user_images, frame, .. } = self;
        let ui = renderer.frame(*frame);
        let mut shown: Vec<Handle<Image>> = user_images.iter().filter_map(|name| g.latest_import(name)).collect();
        for (image, written, uploads) in ui.uploads {
            // Written by an earlier frame: as the UI pass left it (sampled); else undefined.
            let mut h = g.import("ui.texture", ImportedImage::sampled_before(image, written, vk::PipelineStageFlags2::FRAGMENT_SHADER));
            for u in uploads {
                let dst = h.clone();
                let pass = g.pass(PassId::UiUpload, PassKind::Transfer);
                let pass = if u.full { pass.transfer_dst(&mut h) } else { pass.transfer_dst_keep(&mut h) };
                pass.record(move |ctx| {
                    let img = ctx.image(&dst)?;
                    ctx.rec.copy_buffer_to_image_regions(&u.staging, img.image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &[u.region]);
                    Ok(())
                });
            }
            // Later frames sample it without the graph.
            g.export(&h, Access::AnyRead);
            shown.push(h);
        }
        if primitives.is_empty() {
            return;
        }
        let ppp = *pixels_per_point;
        let mut draw = ui.draw;
        let mut pass = g.pass(PassId::Ui, PassKind::Graphics).color(target, None);
        for h in &shown {
            pass = pass.reads(h, Access::Sampled);
        }
        pass.record(move |ctx| draw.draw(ctx.rec.cmd, extent, ppp, primitives));
    }
}
