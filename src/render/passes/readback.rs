//! Readback pass: copies the output image into a host-visible buffer (headless rendering,
//! screenshots). A side-effect pass: it is never culled.
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image};
use crate::vk::{raw as vk, Buffer, PassKind};

pub fn add<'a>(g: &mut Graph<'a>, image: &Handle<Image>, buffer: &'a Buffer) {
    let extent = g.extent(image);
    let h = image.clone();
    g.pass("readback", PassKind::Transfer).transfer_src(image).side_effect().record(move |ctx| {
        let img = ctx.image(&h)?;
        ctx.rec.copy_image_to_buffer(img.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, extent, buffer);
        // Make the copy visible to the host once the frame's fence has signalled.
        let mb = vk::MemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::COPY)
            .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::HOST)
            .dst_access_mask(vk::AccessFlags2::HOST_READ);
        ctx.rec.barrier(&[], &[], &[mb]);
        Ok(())
    });
}
