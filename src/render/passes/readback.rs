//! Readback pass: copies the output image into a host-visible buffer (headless rendering,
//! screenshots). A side-effect pass: it is never culled.
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image, ImportedBuffer, PassId};
use crate::vk::{raw as vk, Access, Buffer, PassKind};

pub fn add<'a>(g: &mut Graph<'a>, image: &Handle<Image>, buffer: &'a Buffer) {
    let extent = g.extent(image);
    let h = image.clone();
    // The buffer is a graph resource: the export publishes the copy to the host (the graph
    // derives the COPY -> HOST barrier; the frame's fence then orders the host's read).
    let mut out = g.import_buffer("readback.buffer", ImportedBuffer::owned(buffer));
    let hb = out.clone();
    g.pass(PassId::Readback, PassKind::Transfer).transfer_src(image).transfer_dst(&mut out).side_effect().record(move |ctx| {
        let img = ctx.image(&h)?;
        ctx.rec.copy_image_to_buffer(img.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, extent, ctx.buffer(&hb)?);
        Ok(())
    });
    g.export(&out, Access::HostRead);
}
