//! The frame driver: frames in flight over a window's swapchain or an offscreen image, for the
//! viewer and headless rendering alike. `begin` waits for a free frame slot (reporting the
//! frame that finished in it to the renderer), and on a window owns the swapchain's states: a
//! minimised (0x0) window, an out-of-date or suboptimal swapchain (recreated on the next
//! `begin`); `record` records the renderer's frame plus the caller's overlays (egui) into the
//! target; `end` submits and presents. `read_back` copies a frame's final image into a buffer;
//! it is returned as RGBA8 (swizzled from BGRA swapchains) once that frame has finished.
#![deny(unsafe_code)]
use super::passes::readback;
use super::Renderer;
use crate::graph::{Graph, Handle, Image as GraphImage, ImportedImage};
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::vk::{raw as vk, Access, Acquire, Buffer, FrameRing, GfxError, GfxResult, Gpu, Image, ImageInfo, MemoryLocation, Recorder, Swapchain};
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};

enum Target {
    Offscreen(Image),
    Window {
        swapchain: Box<Swapchain>,
        /// The window's size (from resize events); a 0 side is a minimised window.
        want: vk::Extent2D,
        /// Recreate before the next frame (resized, out of date, suboptimal).
        dirty: bool,
    },
}

/// One frame between `begin` and `end`.
pub struct Frame {
    /// This frame's number (1, 2, ...).
    pub number: u64,
    /// The frame that last used this frame's slot and has now finished on the GPU (0: none).
    pub completed: u64,
    slot: usize,
    /// Swapchain image index (0 offscreen).
    image: u32,
    read_back: bool,
}

/// What `begin` found.
pub enum Begin {
    Frame(Frame),
    /// The window is minimised (0x0): nothing to render until it is restored.
    Minimised,
    /// The swapchain could not be used this time (out of date, or the surface is 0x0 while
    /// recreating); the next `begin` tries again.
    Skipped,
}

/// A read-back final image of a finished frame.
pub struct Readback {
    pub frame: u64,
    pub image: image::RgbaImage,
}

struct PendingReadback {
    frame: u64,
    /// Copy after the overlays (the window as the user sees it, UI included) instead of before.
    overlays: bool,
    buffer: Buffer,
    extent: vk::Extent2D,
}

pub struct FrameDriver {
    gpu: Gpu,
    ring: FrameRing,
    target: Target,
    /// Per slot: the frame submitted in it and not yet reported to the renderer (0: none).
    in_flight: Vec<u64>,
    pending: Vec<PendingReadback>,
    done: Vec<Readback>,
    recreated: u64,
}

impl FrameDriver {
    /// Frames into an offscreen `width` x `height` image of `format`.
    pub fn offscreen(gpu: &Gpu, width: u32, height: u32, format: vk::Format) -> GfxResult<Self> {
        let max = gpu.limits().max_image_dimension2_d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GfxError::Invalid(format!("render size {width}x{height} is outside 1..={max} (the device's maxImageDimension2D)")));
        }
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC | vk::ImageUsageFlags::SAMPLED;
        let image = Image::new(gpu, "offscreen.target", ImageInfo::d2(format, width, height, usage))?;
        Self::with(gpu, Target::Offscreen(image))
    }

    /// Frames into a window's swapchain (`width` x `height`: the window's size now).
    pub fn window(gpu: &Gpu, display: RawDisplayHandle, window: RawWindowHandle, width: u32, height: u32, vsync: bool) -> GfxResult<Self> {
        let want = vk::Extent2D { width, height };
        let swapchain = Swapchain::new(gpu, display, window, vk::Extent2D { width: width.max(1), height: height.max(1) }, vsync)?;
        Self::with(gpu, Target::Window { swapchain: Box::new(swapchain), want, dirty: false })
    }

    fn with(gpu: &Gpu, target: Target) -> GfxResult<Self> {
        let ring = FrameRing::new(gpu)?;
        let in_flight = vec![0; ring.slots.len()];
        Ok(Self { gpu: gpu.clone(), ring, target, in_flight, pending: Vec::new(), done: Vec::new(), recreated: 0 })
    }

    /// The format the renderer must produce (the swapchain's or the offscreen image's).
    pub fn format(&self) -> vk::Format {
        match &self.target {
            Target::Offscreen(img) => img.info.format,
            Target::Window { swapchain, .. } => swapchain.format.format,
        }
    }

    /// Whether the target encodes sRGB on write (egui blends accordingly).
    pub fn is_srgb(&self) -> bool {
        matches!(self.format(), vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB)
    }

    pub fn extent(&self) -> vk::Extent2D {
        match &self.target {
            Target::Offscreen(img) => img.extent2d(),
            Target::Window { swapchain, .. } => swapchain.extent,
        }
    }

    /// The window was resized (a 0 side: minimised). Offscreen targets keep their size.
    pub fn resize(&mut self, width: u32, height: u32) {
        if let Target::Window { want, dirty, .. } = &mut self.target {
            *want = vk::Extent2D { width, height };
            *dirty = true;
        }
    }

    pub fn is_minimised(&self) -> bool {
        matches!(&self.target, Target::Window { want, .. } if want.width == 0 || want.height == 0)
    }

    /// How many times the swapchain was recreated.
    pub fn recreations(&self) -> u64 {
        self.recreated
    }

    /// Starts the next frame: recreates the swapchain when needed, waits for a free slot,
    /// acquires the image and begins the command buffer.
    pub fn begin(&mut self, renderer: &mut Renderer) -> GfxResult<Begin> {
        if self.is_minimised() {
            return Ok(Begin::Minimised);
        }
        if let Target::Window { swapchain, want, dirty } = &mut self.target {
            if *dirty {
                if !swapchain.recreate(*want)? {
                    return Ok(Begin::Skipped);
                }
                *dirty = false;
                self.recreated += 1;
            }
        }
        let (slot, prev) = self.ring.wait_next()?;
        // Reported once, even when this frame is then skipped and the slot waited for again.
        let unreported = std::mem::take(&mut self.in_flight[slot]);
        if unreported > 0 {
            renderer.frame_finished(slot, unreported);
            self.collect(unreported)?;
        }
        let image = match &mut self.target {
            Target::Offscreen(_) => 0,
            Target::Window { swapchain, dirty, .. } => match swapchain.acquire(self.ring.slots[slot].acquired)? {
                Acquire::Image { index, suboptimal } => {
                    *dirty |= suboptimal;
                    index
                }
                Acquire::OutOfDate => {
                    *dirty = true;
                    return Ok(Begin::Skipped);
                }
            },
        };
        self.ring.start(slot)?;
        Ok(Begin::Frame(Frame { number: self.ring.frame, completed: prev, slot, image, read_back: false }))
    }

    /// Copies `frame`'s final image (before the overlays: the scene without the UI) into a
    /// buffer; it comes back from `take_readbacks` once the frame has finished.
    pub fn read_back(&mut self, frame: &mut Frame) -> GfxResult<()> {
        self.read_back_as(frame, false)
    }

    /// Like `read_back`, but copies the image after the overlays (the window with the UI).
    pub fn read_back_with_overlays(&mut self, frame: &mut Frame) -> GfxResult<()> {
        self.read_back_as(frame, true)
    }

    fn read_back_as(&mut self, frame: &mut Frame, overlays: bool) -> GfxResult<()> {
        if !frame.read_back {
            let e = self.extent();
            let buffer = Buffer::new(&self.gpu, "frame.readback", e.width as u64 * e.height as u64 * 4, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
            self.pending.push(PendingReadback { frame: frame.number, overlays, buffer, extent: e });
            frame.read_back = true;
        }
        Ok(())
    }

    /// Records the renderer's frame into the target, then `overlay` (UI) over its output. A
    /// read-back copies the image before the overlays (F12 screenshots and the scripted tests'
    /// frames show the scene, not the UI) unless it was asked for with them.
    pub fn record<'s>(
        &'s mut self,
        renderer: &'s mut Renderer,
        frame: &Frame,
        scene: &Scene,
        settings: &'s RenderSettings,
        time: f32,
        overlay: impl FnOnce(&mut Graph<'s>, &mut Handle<GraphImage>),
    ) -> GfxResult<()> {
        let (target, final_access) = match &self.target {
            Target::Offscreen(img) => (import(img.raw, img.view, img.info.format, img.extent2d(), vk::PipelineStageFlags2::ALL_COMMANDS), Access::TransferSrc),
            Target::Window { swapchain, .. } => {
                let i = frame.image as usize;
                // The acquire semaphore is waited at colour output.
                (import(swapchain.images[i], swapchain.views[i], swapchain.format.format, swapchain.extent, vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT), Access::Present)
            }
        };
        let mut rec = Recorder::new(&self.gpu, self.ring.slots[frame.slot].cmd);
        let shot = self.pending.iter().find(|p| p.frame == frame.number).map(|p| (&p.buffer, p.overlays));
        renderer.record(&mut rec, frame.slot, frame.number, scene, settings, target, final_access, time, |g, out| {
            if let Some((buf, false)) = shot {
                readback::add(g, out, buf);
            }
            overlay(g, out);
            if let Some((buf, true)) = shot {
                readback::add(g, out, buf);
            }
        })?;
        Ok(())
    }

    /// Submits the frame and presents it (window).
    pub fn end(&mut self, frame: Frame) -> GfxResult<()> {
        let slot = frame.slot;
        match &mut self.target {
            Target::Offscreen(_) => self.ring.submit(slot, None, None)?,
            Target::Window { swapchain, dirty, .. } => {
                let acquired = self.ring.slots[slot].acquired;
                let rendered = swapchain.rendered[frame.image as usize];
                self.ring.submit(slot, Some((acquired, vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)), Some(rendered))?;
                *dirty |= swapchain.present(frame.image)?;
            }
        }
        self.in_flight[slot] = frame.number;
        Ok(())
    }

    /// After `finish`: the slots' recorded command buffers give their memory back
    /// (`FrameRing::release_idle`).
    pub fn release_command_memory(&mut self) -> GfxResult<()> {
        self.ring.release_idle()
    }

    /// Waits for every frame in flight, reporting each to the renderer (before reading the last
    /// frame's read-back or timings, and before shutting down).
    pub fn finish(&mut self, renderer: &mut Renderer) -> GfxResult<()> {
        for slot in 0..self.in_flight.len() {
            let f = std::mem::take(&mut self.in_flight[slot]);
            if f > 0 {
                self.ring.wait(slot)?;
                renderer.frame_finished(slot, f);
                self.collect(f)?;
            }
        }
        Ok(())
    }

    /// The read-backs of finished frames, oldest first.
    pub fn take_readbacks(&mut self) -> Vec<Readback> {
        std::mem::take(&mut self.done)
    }

    /// Converts the read-backs of frames up to `finished` into images.
    fn collect(&mut self, finished: u64) -> GfxResult<()> {
        let bgra = matches!(self.format(), vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM);
        let (ready, waiting): (Vec<_>, Vec<_>) = std::mem::take(&mut self.pending).into_iter().partition(|p| p.frame <= finished);
        self.pending = waiting;
        for p in ready {
            let mut bytes = p.buffer.read()?.to_vec();
            if bgra {
                for px in bytes.chunks_exact_mut(4) {
                    px.swap(0, 2);
                }
            }
            let image = image::RgbaImage::from_raw(p.extent.width, p.extent.height, bytes).ok_or_else(|| GfxError::Invalid("readback size mismatch".into()))?;
            self.done.push(Readback { frame: p.frame, image });
        }
        Ok(())
    }
}

/// The target as a graph import: contents discarded each frame.
fn import(image: vk::Image, view: vk::ImageView, format: vk::Format, extent: vk::Extent2D, stages: vk::PipelineStageFlags2) -> ImportedImage {
    ImportedImage { image, view, format, extent, initial_layout: vk::ImageLayout::UNDEFINED, initial_stages: stages, initial_access: vk::AccessFlags2::empty() }
}
