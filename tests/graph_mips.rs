//! A mip chain built one level per pass on the device: each pass samples mip N-1 through a
//! per-mip view and writes mip N as a storage image (per-subresource barriers), under
//! validation and synchronization validation.
mod common;
use voxen::gpu_types::BloomPush;
use voxen::graph::{Executor, ImageDesc, ImageRange, ImportedBuffer, PassId, SizeClass};
use voxen::shaders::gen::bloom_blur_comp as sh;
use voxen::shaders::ShaderLibrary;
use voxen::vk::{raw as vk, Access, Buffer, MemoryLocation, PassKind, Pipeline, SamplerInfo};

fn f16_to_f32(h: u16) -> f32 {
    let (s, e, m) = ((h >> 15) as u32, ((h >> 10) & 31) as i32, (h & 1023) as f32);
    let v = if e == 0 { m / 1024.0 * 2f32.powi(-14) } else { (1.0 + m / 1024.0) * 2f32.powi(e - 15) };
    if s == 1 { -v } else { v }
}

#[test]
fn mip_chain_one_pass_per_level_samples_the_level_above() {
    let Some(gpu) = common::gpu() else { return };
    let shaders = ShaderLibrary::builtin().expect("shaders");
    // The bloom blur: texelFetch of its sampled input at lod 0 (of the view: mip N-1), written
    // to a storage image (the view of mip N); a constant image stays constant.
    let blur = Pipeline::compute(&gpu, "mip_test.blur", &shaders.get(sh::FILE).expect("shader")).expect("pipeline");
    let mut exec = Executor::new(&gpu, 1).expect("executor");
    let side = 16u32;
    let levels = 3u32;
    let last = side >> (levels - 1);
    let buf = Buffer::new(&gpu, "mips.readback", (last * last * 8) as u64, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu).expect("buffer");
    let mut g = exec.graph(vk::Extent2D { width: side, height: side });
    let mut chain = g.create("chain", ImageDesc::rgba16f(SizeClass::Absolute { width: side, height: side }).mips(levels));
    assert_eq!(g.shape(&chain).mip_levels, levels);
    let h = chain.clone();
    g.pass(PassId::Other("fill_mip0"), PassKind::Transfer).transfer_dst_range(&mut chain, ImageRange::mip(0)).record(move |ctx| {
        ctx.rec.clear_color_image_u32(ctx.image(&h)?.image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, 0.5f32.to_bits());
        Ok(())
    });
    for m in 1..levels {
        let size = side >> m;
        let p = &blur;
        g.pass(PassId::Other("downsample"), PassKind::Compute)
            .sampled_range(sh::SRC_TEX, &chain, ImageRange::mip(m - 1), SamplerInfo::NEAREST_CLAMP)
            .storage_write_range(sh::BLUR_OUT, &mut chain, ImageRange::mip(m))
            .record(move |ctx| {
                ctx.bind(p)?;
                let push = BloomPush { params: [1.0, 0.0, 100.0, 0.0], weights: [0.0; 4] };
                ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                ctx.rec.dispatch(size.div_ceil(8), size.div_ceil(8), 1);
                Ok(())
            });
    }
    let mut rb = g.import_buffer("readback", ImportedBuffer::owned(&buf));
    let (c, b) = (chain.clone(), rb.clone());
    g.pass(PassId::Other("read_last_mip"), PassKind::Transfer)
        .transfer_src_range(&chain, ImageRange::mip(levels - 1))
        .transfer_dst(&mut rb)
        .record(move |ctx| {
            let e = vk::Extent3D { width: last, height: last, depth: 1 };
            ctx.rec.copy_image_mip_to_buffer(ctx.image(&c)?.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, levels - 1, e, ctx.buffer(&b)?);
            Ok(())
        });
    g.export(&rb, Access::HostRead);
    gpu.one_shot(|rec| exec.execute(g, rec, 0).map(|_| ())).expect("execute");
    exec.frame_finished(0, gpu.shared.current_frame());
    let texels: Vec<u16> = bytemuck::pod_collect_to_vec(buf.read().expect("read"));
    assert_eq!(texels.len(), (last * last * 4) as usize);
    for (i, t) in texels.chunks(4).enumerate() {
        let rgb = [f16_to_f32(t[0]), f16_to_f32(t[1]), f16_to_f32(t[2])];
        assert!(rgb.iter().all(|v| (v - 0.5).abs() < 0.01), "texel {i} of the last mip: {rgb:?}");
        assert_eq!(f16_to_f32(t[3]), 1.0);
    }
    drop(exec);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}
