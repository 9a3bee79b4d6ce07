//! The uploads of a streamed (bricked) volume inside the frame's graph: on its first frame the
//! atlas is cleared (its layout is undefined until then), then this frame's bricks are copied
//! from the staging ring into their atlas slots and the page table, when it changed, from the
//! same buffer. The volume's handles come back at their new versions, so every voxel pass that
//! reads them is ordered after the copies; they end the frame published for shader reads, as
//! `VolumeGpu::import` expects next frame.
#![deny(unsafe_code)]
use crate::graph::{Graph, ImportedBuffer, PassId};
use crate::render::volume_gpu::{VolumeGpu, VolumeHandles};
use crate::render::volume_stream::{BrickStream, StreamPlan};
use crate::vk::{raw as vk, Access, PassKind};

pub struct VolumeStreamInputs<'a> {
    pub volume: &'a VolumeGpu,
    pub stream: &'a BrickStream,
    pub plan: StreamPlan,
}

pub struct VolumeStreamOutputs {
    pub handles: VolumeHandles,
}

/// Declares the copies (before the passes that draw volumes).
pub fn add<'a>(g: &mut Graph<'a>, i: VolumeStreamInputs<'a>) -> VolumeStreamOutputs {
    let VolumeStreamInputs { volume: v, stream, plan } = i;
    // On the first frame the atlas enters undefined (nothing was written yet) and is cleared.
    let mut handles = v.import_fresh(g, plan.init);
    if plan.init {
        let (raw, format) = (v.image.raw, v.image.info.format);
        g.pass(PassId::Other("volume_stream.clear"), PassKind::Transfer).transfer_dst(&mut handles.image).record(move |ctx| {
            ctx.rec.clear_image_zero(raw, format, 1, 1);
            Ok(())
        });
    }
    if plan.bricks.is_empty() && plan.page.is_none() && !plan.init {
        return VolumeStreamOutputs { handles };
    }
    let staging = g.import_buffer(
        &format!("volume.{}.staging", v.name),
        ImportedBuffer::with_state(stream.staging(plan.slot), vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_WRITE),
    );
    let (atlas, page) = (v.image.raw, stream.page.raw);
    let dst = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
    let mut b = g.pass(PassId::Other("volume_stream"), PassKind::Transfer).transfer_src(&staging).transfer_dst_keep(&mut handles.image);
    if let (Some(_), Some(pages)) = (plan.page.as_ref(), handles.pages.as_mut()) {
        b = b.transfer_dst_keep(pages);
    }
    let (bricks, page_region) = (plan.bricks, plan.page);
    b.record(move |ctx| {
        let s = ctx.buffer(&staging)?;
        ctx.rec.copy_buffer_to_image_regions(s, atlas, dst, &bricks);
        if let Some(r) = page_region {
            ctx.rec.copy_buffer_to_image_regions(s, page, dst, &[r]);
        }
        Ok(())
    });
    g.export(&handles.image, Access::AnyRead);
    if let Some(pages) = &handles.pages {
        g.export(pages, Access::AnyRead);
    }
    VolumeStreamOutputs { handles }
}
