//! The egui renderer (egui-ash-renderer) on this backend: it shares the device, the queue and
//! the allocator and draws inside a graph pass's dynamic rendering. egui's own textures (the
//! font atlas, thumbnails) are not given to egui-ash-renderer, whose uploads submit a command
//! buffer and wait for the queue: they are images of this backend, written by transfer passes
//! of the frame graph (`UiRenderer::frame` hands them to `ui::UiLayer::add`) from staging
//! buffers kept until the frame completed, and drawn through user-texture descriptor sets (the
//! draw's primitives are re-pointed at them, `remap`). Freed and replaced textures, their sets
//! and spent staging buffers go only after the frames that used them have finished.
use super::buffer::Buffer;
use super::descriptors::DescriptorPool;
use super::error::{GfxError, GfxResult, VkContext};
use super::gpu::Gpu;
use super::image::{Image, ImageInfo};
use super::region_copy::Region3;
use super::sampler::{Sampler, SamplerInfo};
use super::FRAMES_IN_FLIGHT;
use ash::vk;
use egui_ash_renderer::{DynamicRendering, Options, Renderer};
use std::collections::HashMap;

/// egui's texture format (colours premultiplied, sRGB-encoded, as egui-ash-renderer's own).
pub const UI_TEXTURE_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;
/// Descriptor sets the UI can hold at once (egui textures and engine images).
const MAX_SETS: u32 = 1024;

/// An egui texture as an image of this backend.
pub struct UiTexture {
    pub image: Image,
    set: vk::DescriptorSet,
    /// The user-texture id the draw uses for it.
    user: egui::TextureId,
    /// Whether a recorded frame has uploaded it (before that its contents are undefined).
    pub written: bool,
}

/// One upload of texels into an egui texture, recorded by the next frame's graph.
pub struct TextureUpload {
    pub texture: egui::TextureId,
    pub staging: Buffer,
    pub region: Region3,
    /// The whole image (its previous contents are not kept).
    pub full: bool,
    /// The frame that records it (set when recorded; kept until that frame completed).
    recorded: Option<u64>,
}

/// What a frame's graph records for the UI: per texture with uploads, the image, whether a
/// frame wrote it before, and its uploads in order; and the draw.
pub struct UiFrame<'a> {
    pub uploads: Vec<(&'a Image, bool, Vec<&'a TextureUpload>)>,
    pub draw: UiDraw<'a>,
}

pub struct UiDraw<'a> {
    renderer: Option<&'a mut Renderer<egui_ash_renderer::allocator::GpuAllocator>>,
}

impl UiDraw<'_> {
    /// Draws inside an active dynamic rendering instance on `cmd`.
    pub fn draw(&mut self, cmd: vk::CommandBuffer, extent: vk::Extent2D, pixels_per_point: f32, primitives: &[egui::ClippedPrimitive]) -> GfxResult<()> {
        match self.renderer.as_mut() {
            Some(r) => r.cmd_draw(cmd, extent, pixels_per_point, primitives).map_err(err),
            None => Ok(()),
        }
    }
}

struct Sets {
    layout: vk::DescriptorSetLayout,
    pool: DescriptorPool,
    linear: Sampler,
    nearest: Sampler,
}

pub struct UiRenderer {
    gpu: Gpu,
    renderer: Option<Renderer<egui_ash_renderer::allocator::GpuAllocator>>,
    sets: Sets,
    /// egui's managed textures by egui id.
    textures: HashMap<egui::TextureId, UiTexture>,
    uploads: Vec<TextureUpload>,
    /// egui ids freed after frame N (egui's `TexturesDelta::free`), and what goes once frame N
    /// completed.
    pending_free: Vec<(u64, Vec<egui::TextureId>)>,
    retired: Vec<(u64, UiTexture)>,
}

fn err(e: egui_ash_renderer::RendererError) -> GfxError {
    GfxError::Invalid(format!("egui renderer: {e}"))
}

impl UiRenderer {
    pub fn new(gpu: &Gpu, format: vk::Format, srgb: bool) -> GfxResult<Self> {
        let renderer = Renderer::with_gpu_allocator(
            gpu.shared.allocator_arc(),
            gpu.raw().clone(),
            egui_ash_renderer::RenderMode::DynamicRendering(DynamicRendering {
                color_attachment_format: format,
                depth_attachment_format: None,
                stencil_attachment_format: None,
            }),
            Options { in_flight_frames: FRAMES_IN_FLIGHT, enable_depth_test: false, enable_depth_write: false, srgb_framebuffer: srgb },
        )
        .map_err(err)?;
        // egui's layout: one combined image sampler at binding 0 read by the fragment shader
        // (identical bindings make the layouts compatible).
        let bindings = [vk::DescriptorSetLayoutBinding::default()
            .binding(0)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .descriptor_count(1)
            .stage_flags(vk::ShaderStageFlags::FRAGMENT)];
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
        // SAFETY: valid device and create info; destroyed in Drop after waiting idle.
        let layout = unsafe { gpu.raw().create_descriptor_set_layout(&info, None) }.ctx("vkCreateDescriptorSetLayout")?;
        let sets = Sets {
            layout,
            pool: DescriptorPool::freeable(gpu, "ui.textures", MAX_SETS, 1)?,
            linear: Sampler::new(gpu, "ui.linear", SamplerInfo::LINEAR_CLAMP)?,
            nearest: Sampler::new(gpu, "ui.nearest", SamplerInfo::NEAREST_CLAMP)?,
        };
        Ok(Self { gpu: gpu.clone(), renderer: Some(renderer), sets, textures: HashMap::new(), uploads: Vec::new(), pending_free: Vec::new(), retired: Vec::new() })
    }

    fn register(&mut self, view: vk::ImageView, nearest: bool) -> GfxResult<(vk::DescriptorSet, egui::TextureId)> {
        let sampler = if nearest { self.sets.nearest.raw } else { self.sets.linear.raw };
        let set = self.sets.pool.allocate_images(self.sets.layout, &[(0, view, sampler)])?;
        let Some(r) = self.renderer.as_mut() else { return Err(GfxError::Invalid("egui renderer dropped".into())) };
        Ok((set, r.add_user_texture(set)))
    }

    /// Takes this frame's texture changes: uploads for the next recorded frame (`frame`), and
    /// frees deferred until `frame` has completed.
    pub fn update_textures(&mut self, mut delta: egui::TexturesDelta, frame: u64) -> GfxResult<()> {
        // Drain both lists: egui asserts when a TexturesDelta is dropped unapplied.
        let set = std::mem::take(&mut delta.set);
        let free: Vec<egui::TextureId> = std::mem::take(&mut delta.free).into_iter().collect();
        for (id, d) in set.into_iter().flat_map(|(id, ds)| ds.into_iter().map(move |d| (id, d))) {
            let egui::ImageData::Color(img) = &d.image;
            let [w, h] = img.size.map(|v| v as u32);
            if w == 0 || h == 0 {
                continue;
            }
            let bytes: Vec<u8> = img.pixels.iter().flat_map(|c| c.to_array()).collect();
            let full = d.pos.is_none();
            if full {
                let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
                let image = Image::new(&self.gpu, "ui.texture", ImageInfo::d2(UI_TEXTURE_FORMAT, w, h, usage))?;
                let nearest = d.options.magnification == egui::TextureFilter::Nearest;
                let (set, user) = self.register(image.view, nearest)?;
                if let Some(old) = self.textures.insert(id, UiTexture { image, set, user, written: false }) {
                    // Earlier frames may still draw it.
                    self.retired.push((frame, old));
                }
                // Uploads of the replaced image not recorded yet are moot.
                self.uploads.retain(|u| u.texture != id || u.recorded.is_some());
            } else if !self.textures.contains_key(&id) {
                return Err(GfxError::Invalid(format!("egui texture {id:?}: a partial update of a texture it never set")));
            }
            let [x, y] = d.pos.unwrap_or([0, 0]).map(|v| v as i32);
            let staging = Buffer::with_data(&self.gpu, "ui.texture.staging", &bytes, vk::BufferUsageFlags::TRANSFER_SRC)?;
            self.uploads.push(TextureUpload { texture: id, staging, region: Region3 { buffer_offset: 0, offset: [x, y, 0], extent: [w, h, 1] }, full, recorded: None });
        }
        if !free.is_empty() {
            self.pending_free.push((frame, free));
        }
        Ok(())
    }

    /// Points `primitives` at the user textures egui's textures are drawn through.
    pub fn remap(&self, primitives: &mut [egui::ClippedPrimitive]) {
        for p in primitives {
            if let egui::epaint::Primitive::Mesh(m) = &mut p.primitive {
                if let Some(t) = self.textures.get(&m.texture_id) {
                    m.texture_id = t.user;
                }
            }
        }
    }

    /// Shows `view` (an image the frame graph leaves in SHADER_READ_ONLY_OPTIMAL before the UI
    /// pass reads it, for as long as this renderer lives) as an egui user texture.
    pub fn add_user_image(&mut self, view: vk::ImageView) -> GfxResult<egui::TextureId> {
        Ok(self.register(view, false)?.1)
    }

    /// This frame's (number `frame`) uploads, grouped per texture, and the draw. The uploads
    /// count as recorded by this frame: the caller records them into its graph.
    pub fn frame(&mut self, frame: u64) -> UiFrame<'_> {
        let mut order: Vec<egui::TextureId> = Vec::new();
        for u in self.uploads.iter_mut().filter(|u| u.recorded.is_none()) {
            u.recorded = Some(frame);
            if !order.contains(&u.texture) {
                order.push(u.texture);
            }
        }
        // Whether an earlier frame wrote each texture; from this frame on they all are.
        let written: Vec<bool> = order.iter().map(|id| self.textures.get_mut(id).is_some_and(|t| std::mem::replace(&mut t.written, true))).collect();
        let Self { renderer, textures, uploads, .. } = self;
        let uploads = order
            .iter()
            .zip(written)
            .filter_map(|(id, written)| {
                let t = textures.get(id)?;
                Some((&t.image, written, uploads.iter().filter(|u| u.texture == *id && u.recorded == Some(frame)).collect()))
            })
            .collect();
        UiFrame { uploads, draw: UiDraw { renderer: renderer.as_mut() } }
    }

    /// Frame `completed` has finished: its spent staging buffers go, and the textures freed or
    /// replaced by frames up to it (with their descriptor sets).
    pub fn frame_completed(&mut self, completed: u64) {
        let (done, keep): (Vec<_>, Vec<_>) = std::mem::take(&mut self.pending_free).into_iter().partition(|(f, _)| *f <= completed);
        self.pending_free = keep;
        for id in done.into_iter().flat_map(|(_, ids)| ids) {
            if let Some(t) = self.textures.remove(&id) {
                self.retired.push((completed, t));
            }
        }
        // Staging buffers of completed frames (their copies are done).
        self.uploads.retain(|u| !u.recorded.is_some_and(|f| f <= completed));
        let (gone, keep): (Vec<_>, Vec<_>) = std::mem::take(&mut self.retired).into_iter().partition(|(f, _)| *f <= completed);
        self.retired = keep;
        for (_, t) in gone {
            if let Some(r) = self.renderer.as_mut() {
                r.remove_user_texture(t.user);
            }
            if let Err(e) = self.sets.pool.free(t.set) {
                log::warn!("freeing a UI texture's descriptor set: {e}");
            }
        }
    }
}

impl Drop for UiRenderer {
    fn drop(&mut self) {
        // SAFETY: wait for every frame that used the UI's buffers and textures.
        unsafe {
            let _ = self.gpu.raw().device_wait_idle();
        }
        self.renderer = None;
        // SAFETY: device idle; no set of this layout is in use (the pool, which may outlive
        // its sets' layout, is dropped with `sets`).
        unsafe { self.gpu.raw().destroy_descriptor_set_layout(self.sets.layout, None) };
    }
}
