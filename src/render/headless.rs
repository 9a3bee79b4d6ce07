//! Headless rendering: an offscreen sRGB target, N frames through the frame ring, and a readback
//! of the last one into an RGBA8 image.
#![deny(unsafe_code)]
use super::passes::readback;
use super::Renderer;
use crate::graph::ImportedImage;
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::vk::{raw as vk, Access, Buffer, FrameRing, GfxError, GfxResult, Gpu, Image, ImageInfo, MemoryLocation, Recorder};

pub const HEADLESS_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

pub struct Headless {
    pub renderer: Renderer,
    ring: FrameRing,
    target: Image,
    readback: Buffer,
    pub extent: vk::Extent2D,
}

impl Headless {
    pub fn new(gpu: &Gpu, width: u32, height: u32) -> GfxResult<Self> {
        let max = gpu.limits().max_image_dimension2_d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GfxError::Invalid(format!("render size {width}x{height} is outside 1..={max} (the device's maxImageDimension2D)")));
        }
        let target = Image::new(
            gpu,
            "headless.target",
            ImageInfo::d2(HEADLESS_FORMAT, width, height, vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC | vk::ImageUsageFlags::SAMPLED),
        )?;
        let readback = Buffer::new(gpu, "headless.readback", width as u64 * height as u64 * 4, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        Ok(Self { renderer: Renderer::new(gpu, HEADLESS_FORMAT)?, ring: FrameRing::new(gpu)?, target, readback, extent: vk::Extent2D { width, height } })
    }

    /// Renders `frames` frames of `scene` (≥ 1) and returns the last one as RGBA8 (sRGB).
    pub fn render(&mut self, scene: &Scene, settings: &RenderSettings, frames: u32) -> GfxResult<image::RgbaImage> {
        self.render_frames(scene, settings, frames, |_, _| {})
    }

    /// As `render`, calling `hook(frame, true)` before recording each frame and
    /// `hook(frame, false)` after submitting it (RenderDoc capture brackets).
    pub fn render_frames(&mut self, scene: &Scene, settings: &RenderSettings, frames: u32, mut hook: impl FnMut(u32, bool)) -> GfxResult<image::RgbaImage> {
        let frames = frames.max(1);
        for f in 0..frames {
            hook(f, true);
            let last = f + 1 == frames;
            let (slot, prev) = self.ring.begin()?;
            if prev > 0 {
                self.renderer.frame_finished(slot, prev);
            }
            let target = ImportedImage {
                image: self.target.raw,
                view: self.target.view,
                format: HEADLESS_FORMAT,
                extent: self.extent,
                initial_layout: vk::ImageLayout::UNDEFINED,
                initial_stages: vk::PipelineStageFlags2::ALL_COMMANDS,
                initial_access: vk::AccessFlags2::empty(),
            };
            let gpu = self.renderer.gpu.clone();
            let cmd = self.ring.slots[slot].cmd;
            let mut rec = Recorder::new(&gpu, cmd);
            let readback = &self.readback;
            self.renderer.record(&mut rec, slot, self.ring.frame, scene, settings, target, Access::TransferSrc, f as f32 / 60.0, |g, out| {
                if last {
                    readback::add(g, out, readback);
                }
            })?;
            self.ring.submit(slot, None, None)?;
            hook(f, false);
            if last {
                self.ring.wait(slot)?;
                self.renderer.frame_finished(slot, self.ring.frame);
            }
        }
        let bytes = self.readback.read()?.to_vec();
        image::RgbaImage::from_raw(self.extent.width, self.extent.height, bytes).ok_or_else(|| GfxError::Invalid("readback size mismatch".into()))
    }

    /// Waits for every frame in flight (before reading timings or shutting down).
    pub fn finish(&mut self) -> GfxResult<()> {
        for i in 0..self.ring.slots.len() {
            self.ring.wait(i)?;
        }
        Ok(())
    }
}
