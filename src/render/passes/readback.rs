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
        ctx.rec.host_read_barrier();
        Ok(())
    });
}
