//! History and persistent graph resources on the device: the first frame's `previous` reads as
//! the documented zeros, every later frame's `previous` is the frame before's `current`, an
//! invalidate resets it, and a persistent image is fresh only until written. Validation
//! (including synchronization validation) stays clean across the frames.
mod common;
use voxen::graph::{Executor, ImageDesc, ImportedBuffer, PassId, SizeClass};
use voxen::vk::{raw as vk, Access, Buffer, Gpu, MemoryLocation, PassKind};

const SIDE: u32 = 4;

/// One frame: copy `previous` into the readback buffer, then fill `current` with `value`.
/// Returns the texels read back and whether the persistent image was fresh.
fn frame(gpu: &Gpu, exec: &mut Executor, buf: &Buffer, value: u32) -> (Vec<u32>, bool) {
    let extent = vk::Extent2D { width: SIDE, height: SIDE };
    let mut g = exec.graph(extent);
    let desc = ImageDesc::new(vk::Format::R32_UINT, SizeClass::Absolute { width: SIDE, height: SIDE });
    let (mut cur, prev) = g.history("test.history", desc);
    let (mut counter, fresh) = g.persistent("test.persistent", desc);
    let mut rb = g.import_buffer("readback", ImportedBuffer::owned(buf));
    let (p, b) = (prev.clone(), rb.clone());
    g.pass(PassId::Other("copy_previous"), PassKind::Transfer).transfer_src(&prev).transfer_dst(&mut rb).record(move |ctx| {
        ctx.rec.copy_image_to_buffer(ctx.image(&p)?.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, extent, ctx.buffer(&b)?);
        Ok(())
    });
    g.export(&rb, Access::HostRead);
    let c = cur.clone();
    g.pass(PassId::Other("write_current"), PassKind::Transfer).transfer_dst(&mut cur).record(move |ctx| {
        ctx.rec.clear_color_image_u32(ctx.image(&c)?.image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, value);
        Ok(())
    });
    let k = counter.clone();
    g.pass(PassId::Other("write_persistent"), PassKind::Transfer).transfer_dst(&mut counter).record(move |ctx| {
        ctx.rec.clear_color_image_u32(ctx.image(&k)?.image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, value);
        Ok(())
    });
    gpu.one_shot(|rec| exec.execute(g, rec, 0).map(|_| ())).expect("frame");
    exec.frame_finished(0, gpu.shared.current_frame());
    (bytemuck::pod_collect_to_vec(buf.read().expect("read")), fresh)
}

#[test]
fn history_previous_is_zero_first_then_last_frames_current() {
    let Some(gpu) = common::gpu() else { return };
    let mut exec = Executor::new(&gpu, 1).expect("executor");
    let buf = Buffer::new(&gpu, "history.readback", (SIDE * SIDE * 4) as u64, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu).expect("buffer");
    let n = (SIDE * SIDE) as usize;
    let (first, fresh) = frame(&gpu, &mut exec, &buf, 7);
    assert_eq!(first, vec![0; n], "first frame: previous is cleared to zero");
    assert!(fresh, "the persistent image is new");
    let (second, fresh) = frame(&gpu, &mut exec, &buf, 11);
    assert_eq!(second, vec![7; n], "previous = the last frame's current");
    assert!(!fresh, "written last frame: not fresh");
    let (third, _) = frame(&gpu, &mut exec, &buf, 13);
    assert_eq!(third, vec![11; n]);
    exec.invalidate("test.history");
    let (after, _) = frame(&gpu, &mut exec, &buf, 17);
    assert_eq!(after, vec![0; n], "invalidated: zeros again");
    let (next, _) = frame(&gpu, &mut exec, &buf, 19);
    assert_eq!(next, vec![17; n]);
    drop(exec);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}

#[test]
fn persistent_contents_survive_a_new_kind_of_use() {
    // Frame 0 only writes the image (transfer), frame 1 only reads it (copy source): the
    // executor must not recreate it for the new usage (that lost the static shadow map once).
    let Some(gpu) = common::gpu() else { return };
    let mut exec = Executor::new(&gpu, 1).expect("executor");
    let buf = Buffer::new(&gpu, "persistent.readback", (SIDE * SIDE * 4) as u64, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu).expect("buffer");
    let extent = vk::Extent2D { width: SIDE, height: SIDE };
    let desc = ImageDesc::new(vk::Format::R32_UINT, SizeClass::Absolute { width: SIDE, height: SIDE });
    let mut g = exec.graph(extent);
    let (mut img, fresh) = g.persistent("test.kept", desc);
    assert!(fresh);
    let h = img.clone();
    g.pass(PassId::Other("write"), PassKind::Transfer).transfer_dst(&mut img).record(move |ctx| {
        ctx.rec.clear_color_image_u32(ctx.image(&h)?.image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, 5);
        Ok(())
    });
    gpu.one_shot(|rec| exec.execute(g, rec, 0).map(|_| ())).expect("frame 0");
    exec.frame_finished(0, gpu.shared.current_frame());
    let mut g = exec.graph(extent);
    let (img, fresh) = g.persistent("test.kept", desc);
    assert!(!fresh);
    let mut rb = g.import_buffer("readback", ImportedBuffer::owned(&buf));
    let (i, b) = (img.clone(), rb.clone());
    g.pass(PassId::Other("read"), PassKind::Transfer).transfer_src(&img).transfer_dst(&mut rb).record(move |ctx| {
        ctx.rec.copy_image_to_buffer(ctx.image(&i)?.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, extent, ctx.buffer(&b)?);
        Ok(())
    });
    g.export(&rb, Access::HostRead);
    gpu.one_shot(|rec| exec.execute(g, rec, 0).map(|_| ())).expect("frame 1");
    exec.frame_finished(0, gpu.shared.current_frame());
    let texels: Vec<u32> = bytemuck::pod_collect_to_vec(buf.read().expect("read"));
    assert_eq!(texels, vec![5; (SIDE * SIDE) as usize], "the contents written in frame 0");
    drop(exec);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}
