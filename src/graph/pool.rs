//! Physical images behind transient graph resources, reused across frames by description.
//! One pool per frame in flight, so a frame never reuses an image the previous frame may still
//! be reading on the GPU.
use crate::vk::{Gpu, GfxResult, Image, ImageInfo};
use ash::vk;
use std::collections::HashMap;

type Key = (vk::Format, u32, u32, vk::ImageUsageFlags);

#[derive(Default)]
pub struct ImagePool {
    free: HashMap<Key, Vec<(Image, u64)>>,
    in_use: Vec<(Key, Image)>,
    created: usize,
}

/// Frames an unused image is kept before it is released (e.g. after a resize).
const KEEP_FRAMES: u64 = 8;

impl ImagePool {
    /// An image with exactly this format, extent and usage: recycled when one is free.
    pub fn acquire(&mut self, gpu: &Gpu, name: &str, format: vk::Format, extent: vk::Extent2D, usage: vk::ImageUsageFlags) -> GfxResult<(vk::Image, vk::ImageView)> {
        let key = (format, extent.width, extent.height, usage);
        let img = match self.free.get_mut(&key).and_then(|v| v.pop()) {
            Some((img, _)) => img,
            None => {
                self.created += 1;
                Image::new(gpu, name, ImageInfo::d2(format, extent.width, extent.height, usage))?
            }
        };
        let handles = (img.raw, img.view);
        self.in_use.push((key, img));
        Ok(handles)
    }

    /// Returns this frame's images to the free list; drops those unused for a while.
    pub fn end_frame(&mut self, frame: u64) {
        for (key, img) in self.in_use.drain(..) {
            self.free.entry(key).or_default().push((img, frame));
        }
        for list in self.free.values_mut() {
            list.retain(|(_, used)| frame.saturating_sub(*used) <= KEEP_FRAMES);
        }
        self.free.retain(|_, l| !l.is_empty());
    }

    /// Images created since the pool was made (a measure of reuse).
    pub fn created(&self) -> usize {
        self.created
    }

    pub fn live_images(&self) -> usize {
        self.in_use.len() + self.free.values().map(Vec::len).sum::<usize>()
    }
}
