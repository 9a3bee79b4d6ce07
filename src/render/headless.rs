//! Headless rendering: a renderer and a frame driver over an offscreen sRGB target; N frames,
//! and a readback of the last one into an RGBA8 image.
#![deny(unsafe_code)]
use super::frame_driver::{Begin, FrameDriver};
use super::Renderer;
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::vk::{raw as vk, GfxError, GfxResult, Gpu};

pub const HEADLESS_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

pub struct Headless {
    pub renderer: Renderer,
    driver: FrameDriver,
    pub extent: vk::Extent2D,
}

impl Headless {
    pub fn new(gpu: &Gpu, width: u32, height: u32) -> GfxResult<Self> {
        let driver = FrameDriver::offscreen(gpu, width, height, HEADLESS_FORMAT)?;
        Ok(Self { renderer: Renderer::new(gpu, HEADLESS_FORMAT)?, extent: driver.extent(), driver })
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
            let Begin::Frame(mut frame) = self.driver.begin(&mut self.renderer)? else {
                return Err(GfxError::Invalid("an offscreen target skipped a frame".into()));
            };
            if f + 1 == frames {
                self.driver.read_back(&mut frame)?;
            }
            self.driver.record(&mut self.renderer, &frame, scene, settings, f as f32 / 60.0, |_, _| {})?;
            self.driver.end(frame)?;
            hook(f, false);
        }
        self.driver.finish(&mut self.renderer)?;
        self.driver.take_readbacks().pop().map(|r| r.image).ok_or_else(|| GfxError::Invalid("the last frame was not read back".into()))
    }

    /// As `render`, and the last frame's G-buffer depth at full precision (D32 reverse-Z,
    /// row-major, y down; 0 where nothing was drawn), copied by the graph's depth readback pass.
    pub fn render_with_depth(&mut self, scene: &Scene, settings: &RenderSettings, frames: u32) -> GfxResult<(image::RgbaImage, Vec<f32>)> {
        if frames > 1 {
            self.render(scene, settings, frames - 1)?;
        }
        self.renderer.request_depth_readback(self.extent)?;
        let img = self.render(scene, settings, 1)?;
        let depth = self.renderer.take_depth()?.ok_or_else(|| GfxError::Invalid("the armed frame's depth was not read back".into()))?;
        Ok((img, depth))
    }

    /// Waits for every frame in flight (before reading timings or shutting down).
    pub fn finish(&mut self) -> GfxResult<()> {
        self.driver.finish(&mut self.renderer)
    }

    /// `finish`, then the recorded command buffers' memory returned to the driver and the
    /// validation layers (what a memory sample should not count: it is remade every frame).
    pub fn finish_and_release(&mut self) -> GfxResult<()> {
        self.finish()?;
        self.driver.release_command_memory()
    }
}
