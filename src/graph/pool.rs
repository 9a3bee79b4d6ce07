//! Physical images and buffers behind transient graph resources, reused across frames by
//! description. One pool per frame in flight, so a frame never reuses a resource the previous
//! frame may still be using on the GPU.
use super::resource::ImageShape;
use crate::vk::{Buffer, GfxResult, Gpu, Image, MemoryLocation};
use ash::vk;
use std::collections::HashMap;

type Key = (ImageShape, vk::ImageUsageFlags);
type BufferKey = (u64, vk::BufferUsageFlags);

#[derive(Default)]
pub struct ImagePool {
    free: HashMap<Key, Vec<(Image, u64)>>,
    in_use: Vec<(Key, Image)>,
    free_buffers: HashMap<BufferKey, Vec<(Buffer, u64)>>,
    buffers_in_use: Vec<(BufferKey, Buffer)>,
    created: usize,
}

/// Frames an unused resource is kept before it is released (e.g. after a resize).
const KEEP_FRAMES: u64 = 8;

impl ImagePool {
    /// An image with exactly this shape and usage: recycled when one is free.
    pub fn acquire(&mut self, gpu: &Gpu, name: &str, shape: ImageShape, usage: vk::ImageUsageFlags) -> GfxResult<(vk::Image, vk::ImageView)> {
        let key = (shape, usage);
        let img = match self.free.get_mut(&key).and_then(|v| v.pop()) {
            Some((img, _)) => img,
            None => {
                self.created += 1;
                Image::new(gpu, name, shape.info(usage))?
            }
        };
        let handles = (img.raw, img.view);
        self.in_use.push((key, img));
        Ok(handles)
    }

    /// A device-local buffer of exactly this size and usage: recycled when one is free.
    pub fn acquire_buffer(&mut self, gpu: &Gpu, name: &str, size: u64, usage: vk::BufferUsageFlags) -> GfxResult<vk::Buffer> {
        let key = (size, usage);
        let buf = match self.free_buffers.get_mut(&key).and_then(|v| v.pop()) {
            Some((b, _)) => b,
            None => {
                self.created += 1;
                Buffer::new(gpu, name, size, usage, MemoryLocation::GpuOnly)?
            }
        };
        let raw = buf.raw;
        self.buffers_in_use.push((key, buf));
        Ok(raw)
    }

    /// Returns this frame's resources to the free lists; drops those unused for a while.
    pub fn end_frame(&mut self, frame: u64) {
        for (key, img) in self.in_use.drain(..) {
            self.free.entry(key).or_default().push((img, frame));
        }
        for (key, b) in self.buffers_in_use.drain(..) {
            self.free_buffers.entry(key).or_default().push((b, frame));
        }
        for list in self.free.values_mut() {
            list.retain(|(_, used)| frame.saturating_sub(*used) <= KEEP_FRAMES);
        }
        for list in self.free_buffers.values_mut() {
            list.retain(|(_, used)| frame.saturating_sub(*used) <= KEEP_FRAMES);
        }
        self.free.retain(|_, l| !l.is_empty());
        self.free_buffers.retain(|_, l| !l.is_empty());
    }

    /// Images and buffers created since the pool was made (a measure of reuse).
    pub fn created(&self) -> usize {
        self.created
    }

    pub fn live_images(&self) -> usize {
        self.in_use.len() + self.free.values().map(Vec::len).sum::<usize>()
    }

    pub fn live_buffers(&self) -> usize {
        self.buffers_in_use.len() + self.free_buffers.values().map(Vec::len).sum::<usize>()
    }
}
