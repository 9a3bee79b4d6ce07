//! Region copies for volumes that are updated piece by piece (streamed terrain): buffer ->
//! image sub-regions, image -> image regions and buffer fills.
use super::cmd::{BufferRef, Recorder};
use ash::vk;

/// One box of texels: `offset` / `extent` in the image, `buffer_offset` in the buffer (tightly packed).
#[derive(Clone, Copy, Debug)]
pub struct Region3 {
    pub buffer_offset: u64,
    pub offset: [i32; 3],
    pub extent: [u32; 3],
}

fn color_layer() -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 }
}

impl Recorder<'_> {
    /// Copies tightly packed boxes of texels from `buffer` into a single-mip colour image.
    pub fn copy_buffer_to_image_regions(&self, buffer: impl Into<BufferRef>, image: vk::Image, layout: vk::ImageLayout, regions: &[Region3]) {
        let buffer = buffer.into();
        if regions.is_empty() {
            return;
        }
        let r: Vec<vk::BufferImageCopy> = regions
            .iter()
            .map(|g| {
                vk::BufferImageCopy::default()
                    .buffer_offset(buffer.offset + g.buffer_offset)
                    .image_subresource(color_layer())
                    .image_offset(vk::Offset3D { x: g.offset[0], y: g.offset[1], z: g.offset[2] })
                    .image_extent(vk::Extent3D { width: g.extent[0], height: g.extent[1], depth: g.extent[2] })
            })
            .collect();
        // SAFETY: image in TRANSFER_DST (or GENERAL) layout by the caller's barrier; the caller
        // keeps every region inside the image and inside the buffer.
        unsafe { self.gpu.raw().cmd_copy_buffer_to_image(self.cmd, buffer.raw, image, layout, &r) };
    }

    /// Copies boxes between two single-mip colour images of the same format
    /// (`(src_offset, dst_offset, extent)` per region).
    pub fn copy_image_regions(&self, src: vk::Image, src_layout: vk::ImageLayout, dst: vk::Image, dst_layout: vk::ImageLayout, regions: &[([i32; 3], [i32; 3], [u32; 3])]) {
        if regions.is_empty() {
            return;
        }
        let r: Vec<vk::ImageCopy> = regions
            .iter()
            .map(|(s, d, e)| vk::ImageCopy {
                src_subresource: color_layer(),
                src_offset: vk::Offset3D { x: s[0], y: s[1], z: s[2] },
                dst_subresource: color_layer(),
                dst_offset: vk::Offset3D { x: d[0], y: d[1], z: d[2] },
                extent: vk::Extent3D { width: e[0], height: e[1], depth: e[2] },
            })
            .collect();
        // SAFETY: src in TRANSFER_SRC, dst in TRANSFER_DST layout (caller's barriers), regions
        // inside both images (caller), src and dst distinct images of the same format.
        unsafe { self.gpu.raw().cmd_copy_image(self.cmd, src, src_layout, dst, dst_layout, &r) };
    }

    /// Writes `data` (at most 65536 bytes, a multiple of 4) into `buffer` at `offset` inline in
    /// the command buffer (vkCmdUpdateBuffer: small GPU-side resets such as indirect arguments).
    pub fn update_buffer(&self, buffer: impl Into<BufferRef>, offset: u64, data: &[u8]) {
        let buffer = buffer.into();
        // SAFETY: buffer created with TRANSFER_DST; the caller keeps the range inside it.
        unsafe { self.gpu.raw().cmd_update_buffer(self.cmd, buffer.raw, buffer.offset + offset, data) };
    }

    /// Fills `size` bytes of `buffer` from `offset` (multiples of 4) with `value`.
    pub fn fill_buffer(&self, buffer: impl Into<BufferRef>, offset: u64, size: u64, value: u32) {
        let buffer = buffer.into();
        // SAFETY: buffer created with TRANSFER_DST; the caller keeps the range inside it.
        unsafe { self.gpu.raw().cmd_fill_buffer(self.cmd, buffer.raw, buffer.offset + offset, size, value) };
    }
}
