//! Depth readback pass: copies the G-buffer depth (D32_SFLOAT, reverse-Z: 1 at the near plane,
//! 0 = nothing drawn) of the frame, after the mesh, voxel march / raster, terrain and point
//! passes wrote it, into a host-visible buffer at full precision. It runs only in a frame the
//! caller armed (`Renderer::request_depth_readback`: benches and tests read it after that
//! frame's fence, as the colour readback); a side-effect pass, never culled. The graph derives
//! the barriers (depth attachment -> transfer source -> the later sampled reads; copy -> host).
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image, ImportedBuffer, PassId};
use crate::vk::{raw as vk, Access, Buffer, GfxResult, Gpu, MemoryLocation, PassKind};

pub struct DepthReadbackInputs<'r, 'a> {
    /// The G-buffer depth after every pass that writes it.
    pub depth: &'r Handle<Image>,
    /// Host-visible, at least width × height × 4 bytes.
    pub buffer: &'a Buffer,
}

/// The pass produces no graph image: the buffer is exported to the host.
pub struct DepthReadbackOutputs;

pub fn add<'a>(g: &mut Graph<'a>, i: DepthReadbackInputs<'_, 'a>) -> DepthReadbackOutputs {
    let extent = g.extent(i.depth);
    let h = i.depth.clone();
    let mut out = g.import_buffer("readback.depth.buffer", ImportedBuffer::owned(i.buffer));
    let hb = out.clone();
    g.pass(PassId::DepthReadback, PassKind::Transfer).transfer_src(i.depth).transfer_dst(&mut out).side_effect().record(move |ctx| {
        let img = ctx.image(&h)?;
        ctx.rec.copy_depth_to_buffer(img.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, extent, ctx.buffer(&hb)?);
        Ok(())
    });
    g.export(&out, Access::HostRead);
    DepthReadbackOutputs
}

/// The renderer's depth readback target: armed for one frame at a time.
pub struct DepthTarget {
    pub buffer: Buffer,
    pub extent: vk::Extent2D,
    /// The next recorded frame copies its depth here.
    pub armed: bool,
    /// A frame with the copy was recorded and its values not yet taken.
    pub recorded: bool,
}

impl DepthTarget {
    pub fn new(gpu: &Gpu, extent: vk::Extent2D) -> GfxResult<Self> {
        let bytes = extent.width as u64 * extent.height as u64 * 4;
        let buffer = Buffer::new(gpu, "frame.depth_readback", bytes, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        Ok(Self { buffer, extent, armed: true, recorded: false })
    }

    /// The depth values (row-major, y down), once the recorded frame has finished.
    pub fn values(&self) -> GfxResult<Vec<f32>> {
        let n = self.extent.width as usize * self.extent.height as usize;
        let bytes = self.buffer.read()?;
        Ok(bytemuck::pod_collect_to_vec::<u8, f32>(&bytes[..n * 4]))
    }
}
