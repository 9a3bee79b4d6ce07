//! Commands for volumes that are updated piece by piece (streamed terrain): multi-draws of
//! face lists, and whole-resource readbacks for tests.
use super::buffer::Buffer;
use super::cmd::{BufferRef, Recorder};
use super::error::GfxResult;
use super::gpu::Gpu;
use super::image::{full_range, Image};
use ash::vk;
use gpu_allocator::MemoryLocation;

impl Recorder<'_> {
    /// `count` indirect draws whose commands lie `stride` bytes apart from `offset` in `args`:
    /// one multi-draw where the device has `multiDrawIndirect`, else one draw each.
    pub fn draw_indirect_multi(&self, args: impl Into<BufferRef>, offset: u64, count: u32, stride: u32) {
        let a = args.into();
        let dev = self.gpu.raw();
        if count > 1 && self.gpu.device().features.multi_draw_indirect {
            // SAFETY: a graphics pipeline is bound inside dynamic rendering; the commands lie
            // inside `args` (INDIRECT_BUFFER usage); multiDrawIndirect is enabled.
            unsafe { dev.cmd_draw_indirect(self.cmd, a.raw(), a.offset + offset, count, stride) };
        } else {
            for i in 0..count as u64 {
                // SAFETY: as above, one command at a time.
                unsafe { dev.cmd_draw_indirect(self.cmd, a.raw(), a.offset + offset + i * stride as u64, 1, 16) };
            }
        }
    }
}

impl Gpu {
    /// The texels of a single-mip colour image (2D or 3D, tightly packed), after waiting for
    /// the device; the image is in `layout` and is left in it. For tests and tools, not frames.
    pub fn read_back_image(&self, image: &Image, layout: vk::ImageLayout) -> GfxResult<Vec<u8>> {
        self.wait_idle()?;
        let e = image.info.extent;
        let n = e.width as u64 * e.height as u64 * e.depth as u64 * super::image::format_bytes(image.info.format) as u64;
        let buf = Buffer::new(self, &format!("{}.readback", image.name), n, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        use vk::AccessFlags2 as A;
        use vk::ImageLayout as L;
        use vk::PipelineStageFlags2 as S;
        let range = full_range(&image.info);
        let b = |old, new, src: (S, A), dst: (S, A)| {
            vk::ImageMemoryBarrier2::default()
                .image(image.raw)
                .old_layout(old)
                .new_layout(new)
                .src_stage_mask(src.0)
                .src_access_mask(src.1)
                .dst_stage_mask(dst.0)
                .dst_access_mask(dst.1)
                .subresource_range(range)
        };
        self.one_shot(|rec| {
            rec.barrier(&[b(layout, L::TRANSFER_SRC_OPTIMAL, (S::ALL_COMMANDS, A::MEMORY_WRITE), (S::COPY, A::TRANSFER_READ))], &[], &[]);
            rec.copy_image3d_to_buffer(image.raw, L::TRANSFER_SRC_OPTIMAL, e, &buf);
            rec.barrier(&[b(L::TRANSFER_SRC_OPTIMAL, layout, (S::COPY, A::NONE), (S::ALL_COMMANDS, A::MEMORY_READ))], &[], &[]);
            rec.host_read_barrier();
            Ok(())
        })?;
        Ok(buf.read()?.to_vec())
    }

    /// The contents of a device buffer (created with TRANSFER_SRC), after waiting for the
    /// device. For tests and tools, not frames.
    pub fn read_back_buffer(&self, src: &Buffer) -> GfxResult<Vec<u8>> {
        self.wait_idle()?;
        let buf = Buffer::new(self, "readback", src.size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        self.one_shot(|rec| {
            let mb = vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
                .src_access_mask(vk::AccessFlags2::MEMORY_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::COPY)
                .dst_access_mask(vk::AccessFlags2::TRANSFER_READ);
            rec.barrier(&[], &[], &[mb]);
            rec.copy_buffer(src, &buf, 0, 0, src.size);
            rec.host_read_barrier();
            Ok(())
        })?;
        Ok(buf.read()?.to_vec())
    }
}
