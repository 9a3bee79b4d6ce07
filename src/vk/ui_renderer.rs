//! The egui renderer (egui-ash-renderer) on this backend: it shares the device, the queue and
//! the allocator, draws inside a graph pass's dynamic rendering, and frees textures only after the
//! frames that used them have finished.
use super::descriptors::DescriptorPool;
use super::error::{GfxError, GfxResult, VkContext};
use super::gpu::Gpu;
use super::sampler::{Sampler, SamplerInfo};
use super::FRAMES_IN_FLIGHT;
use ash::vk;
use egui_ash_renderer::{DynamicRendering, Options, Renderer};

pub struct UiRenderer {
    gpu: Gpu,
    renderer: Option<Renderer<egui_ash_renderer::allocator::GpuAllocator>>,
    pool: vk::CommandPool,
    pending_free: Vec<(u64, Vec<egui::TextureId>)>,
    /// Engine images shown as egui user textures (`add_user_image`), made on first use.
    user: Option<UserImages>,
}

/// Sets for engine images in egui's own layout (one combined image sampler at binding 0, read
/// by its fragment shader: identical bindings make the layouts compatible).
struct UserImages {
    layout: vk::DescriptorSetLayout,
    pool: DescriptorPool,
    sampler: Sampler,
    sets: u32,
}

/// Engine images one UI can show at once.
const MAX_USER_IMAGES: u32 = 8;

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
        let info = vk::CommandPoolCreateInfo::default().queue_family_index(gpu.device().queue_family).flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid device; destroyed in Drop after waiting idle.
        let pool = unsafe { gpu.raw().create_command_pool(&info, None) }.ctx("vkCreateCommandPool")?;
        gpu.device().set_name(pool, "ui.upload_pool");
        Ok(Self { gpu: gpu.clone(), renderer: Some(renderer), pool, pending_free: Vec::new(), user: None })
    }

    /// Applies texture uploads now; frees are deferred until `frame` has completed.
    pub fn update_textures(&mut self, mut delta: egui::TexturesDelta, frame: u64) -> GfxResult<()> {
        // Drain both lists: egui asserts when a TexturesDelta is dropped unapplied.
        let set = std::mem::take(&mut delta.set);
        let free: Vec<egui::TextureId> = std::mem::take(&mut delta.free).into_iter().collect();
        let Some(r) = self.renderer.as_mut() else { return Ok(()) };
        for (id, deltas) in set {
            for d in &deltas {
                r.set_texture(self.gpu.device().queue, self.pool, id, d).map_err(err)?;
            }
        }
        if !free.is_empty() {
            self.pending_free.push((frame, free));
        }
        Ok(())
    }

    /// Frees textures whose last user frame is `<= completed`.
    pub fn frame_completed(&mut self, completed: u64) {
        let Some(r) = self.renderer.as_mut() else { return };
        let (done, keep): (Vec<_>, Vec<_>) = std::mem::take(&mut self.pending_free).into_iter().partition(|(f, _)| *f <= completed);
        self.pending_free = keep;
        for id in done.into_iter().flat_map(|(_, ids)| ids) {
            let _ = r.free_texture(id);
        }
    }

    /// Shows `view` (an image the frame graph leaves in SHADER_READ_ONLY_OPTIMAL before the UI
    /// pass reads it, for as long as this renderer lives) as an egui user texture.
    pub fn add_user_image(&mut self, view: vk::ImageView) -> GfxResult<egui::TextureId> {
        if self.user.is_none() {
            let bindings = [vk::DescriptorSetLayoutBinding::default()
                .binding(0)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::FRAGMENT)];
            let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
            // SAFETY: valid device and create info; destroyed in Drop after waiting idle.
            let layout = unsafe { self.gpu.raw().create_descriptor_set_layout(&info, None) }.ctx("vkCreateDescriptorSetLayout")?;
            let pool = DescriptorPool::new(&self.gpu, "ui.user_images", MAX_USER_IMAGES, 1)?;
            let sampler = Sampler::new(&self.gpu, "ui.user_images", SamplerInfo::LINEAR_CLAMP)?;
            self.user = Some(UserImages { layout, pool, sampler, sets: 0 });
        }
        let Some(u) = self.user.as_mut() else { return Err(GfxError::Invalid("egui user images unavailable".into())) };
        if u.sets >= MAX_USER_IMAGES {
            return Err(GfxError::Invalid(format!("egui user images: at most {MAX_USER_IMAGES}")));
        }
        let set = u.pool.allocate_images(u.layout, &[(0, view, u.sampler.raw)])?;
        u.sets += 1;
        let Some(r) = self.renderer.as_mut() else { return Err(GfxError::Invalid("egui renderer dropped".into())) };
        Ok(r.add_user_texture(set))
    }

    /// Draws inside an active dynamic rendering instance on `cmd`.
    pub fn draw(&mut self, cmd: vk::CommandBuffer, extent: vk::Extent2D, pixels_per_point: f32, primitives: &[egui::ClippedPrimitive]) -> GfxResult<()> {
        match self.renderer.as_mut() {
            Some(r) => r.cmd_draw(cmd, extent, pixels_per_point, primitives).map_err(err),
            None => Ok(()),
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
        // SAFETY: device idle; the pool is owned here.
        unsafe { self.gpu.raw().destroy_command_pool(self.pool, None) };
        if let Some(u) = self.user.take() {
            // SAFETY: device idle; no set of this layout is used any more (their pool is
            // dropped with `u`, after the layout: a pool may outlive its sets' layout).
            unsafe { self.gpu.raw().destroy_descriptor_set_layout(u.layout, None) };
        }
    }
}
