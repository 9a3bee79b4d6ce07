//! Unit tests of the pure graph compiler (no GPU).
use super::*;
use crate::shaders::Binding;
use crate::vk::{Access, PassKind, SamplerInfo};
use ash::vk;

const B0: Binding = Binding { set: 0, binding: 0, name: "input" };
const B1: Binding = Binding { set: 0, binding: 1, name: "output" };
const OUT: vk::Extent2D = vk::Extent2D { width: 64, height: 32 };

fn compiled(g: &Graph) -> Compiled {
    compile(g.resources(), g.passes(), g.exports(), g.output).expect("compiles")
}

fn barrier_for(c: &Compiled, pass: usize, res: u32) -> Option<BarrierDesc> {
    c.passes.iter().find(|p| p.pass == pass)?.barriers.iter().copied().find(|b| b.resource == res)
}

fn barriers_for(c: &Compiled, pass: usize, res: u32) -> Vec<BarrierDesc> {
    c.passes.iter().find(|p| p.pass == pass).map(|p| p.barriers.iter().copied().filter(|b| b.resource == res).collect()).unwrap_or_default()
}

#[test]
fn color_write_then_sampled_read() {
    let mut g = Graph::new(OUT);
    let mut a = g.create("a", ImageDesc::rgba16f(SizeClass::FULL));
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("write", PassKind::Graphics).color(&mut a, Some([0.0; 4])).finish();
    g.pass("read", PassKind::Compute).sampled(B0, &a).storage_write(B1, &mut out).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    let first = barrier_for(&c, 0, a.id()).expect("initial transition");
    assert_eq!(first.old_layout, vk::ImageLayout::UNDEFINED);
    assert_eq!(first.new_layout, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL);
    let b = barrier_for(&c, 1, a.id()).expect("barrier before the read");
    assert_eq!(b.old_layout, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL);
    assert_eq!(b.new_layout, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL);
    assert_eq!(b.src_stages, vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT);
    assert!(b.src_access.contains(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE));
    assert_eq!(b.dst_stages, vk::PipelineStageFlags2::COMPUTE_SHADER);
    assert_eq!(b.dst_access, vk::AccessFlags2::SHADER_SAMPLED_READ);
    assert_eq!(c.final_barriers.len(), 1);
    assert_eq!(c.final_barriers[0].new_layout, vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
}

#[test]
fn depth_write_then_depth_read() {
    let mut g = Graph::new(OUT);
    let mut d = g.create("depth", ImageDesc::depth32(SizeClass::FULL));
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("gbuffer", PassKind::Graphics).depth(&mut d, Some(0.0)).finish();
    g.pass("forward", PassKind::Graphics).depth_test(&d).color(&mut out, Some([0.0; 4])).finish();
    g.pass("post", PassKind::Compute).sampled(B0, &d).storage_rw(B1, &mut out).finish();
    g.export(&out, Access::Sampled);
    let c = compiled(&g);
    let t = barrier_for(&c, 1, d.id()).expect("write→test");
    assert_eq!((t.old_layout, t.new_layout), (vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL, vk::ImageLayout::DEPTH_READ_ONLY_OPTIMAL));
    assert!(t.src_access.contains(vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE));
    assert!(t.dst_stages.contains(vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS));
    let s = barrier_for(&c, 2, d.id()).expect("test→sampled");
    assert_eq!(s.new_layout, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL);
    // the depth read in pass 1 must be waited for as well as the write
    assert!(s.src_stages.contains(vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS));
    // usage inferred from the accesses
    let u = c.usage[d.id() as usize];
    assert_eq!(u, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED);
    // the load of `out` (storage_rw) keeps "forward" alive
    assert!(c.is_live(1) && c.is_live(2));
}

#[test]
fn storage_write_then_storage_read_same_layout() {
    let mut g = Graph::new(OUT);
    let mut a = g.create("a", ImageDesc::rgba16f(SizeClass::HALF));
    let mut b = g.create("b", ImageDesc::rgba16f(SizeClass::FULL));
    g.pass("w", PassKind::Compute).storage_write(B1, &mut a).finish();
    g.pass("r", PassKind::Compute).storage_read(B0, &a).storage_write(B1, &mut b).finish();
    g.export(&b, Access::Sampled);
    let c = compiled(&g);
    let bar = barrier_for(&c, 1, a.id()).expect("RAW barrier");
    assert_eq!(bar.old_layout, vk::ImageLayout::GENERAL);
    assert_eq!(bar.new_layout, vk::ImageLayout::GENERAL);
    assert!(bar.src_access.contains(vk::AccessFlags2::SHADER_STORAGE_WRITE));
    assert!(bar.dst_access.contains(vk::AccessFlags2::SHADER_STORAGE_READ));
    // half size class resolves against the output
    let s = &c.slots[c.physical[a.id() as usize].expect("slot") as usize];
    assert_eq!(s.kind, SlotKind::Transient { shape: ImageShape::d2(vk::Format::R16G16B16A16_SFLOAT, vk::Extent2D { width: 32, height: 16 }) });
}

#[test]
fn unused_chain_is_culled_and_allocates_nothing() {
    let mut g = Graph::new(OUT);
    let mut used = g.create("used", ImageDesc::rgba8(SizeClass::FULL));
    let mut x = g.create("x", ImageDesc::rgba16f(SizeClass::FULL));
    let mut y = g.create("y", ImageDesc::rgba16f(SizeClass::FULL));
    g.pass("unused1", PassKind::Compute).storage_write(B1, &mut x).finish();
    g.pass("unused2", PassKind::Compute).sampled(B0, &x).storage_write(B1, &mut y).finish();
    g.pass("kept", PassKind::Graphics).color(&mut used, Some([1.0; 4])).finish();
    g.export(&used, Access::TransferSrc);
    let c = compiled(&g);
    assert_eq!(c.culled, vec![0, 1]);
    assert_eq!(c.passes.len(), 1);
    assert!(c.physical[x.id() as usize].is_none() && c.physical[y.id() as usize].is_none());
    assert_eq!(c.slots.len(), 1, "only the kept image gets a physical slot");
    assert!(c.usage[x.id() as usize].is_empty());
}

#[test]
fn usage_inference_unions_every_access() {
    let mut g = Graph::new(OUT);
    let mut a = g.create("a", ImageDesc::rgba16f(SizeClass::FULL));
    let mut o = g.create("o", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("p1", PassKind::Graphics).color(&mut a, Some([0.0; 4])).finish();
    g.pass("p2", PassKind::Compute).storage_rw(B1, &mut a).finish();
    g.pass("p3", PassKind::Compute).sampled(B0, &a).storage_write(B1, &mut o).finish();
    g.pass("copy", PassKind::Transfer).transfer_src(&o).side_effect().finish();
    let c = compiled(&g);
    use vk::ImageUsageFlags as U;
    assert_eq!(c.usage[a.id() as usize], U::COLOR_ATTACHMENT | U::STORAGE | U::SAMPLED);
    assert_eq!(c.usage[o.id() as usize], U::STORAGE | U::TRANSFER_SRC);
    assert_eq!(c.passes.len(), 4, "side-effect pass keeps its inputs alive");
}

#[test]
fn transients_with_equal_descriptions_share_a_slot() {
    let mut g = Graph::new(OUT);
    let mut a = g.create("a", ImageDesc::rgba16f(SizeClass::FULL));
    let mut b = g.create("b", ImageDesc::rgba16f(SizeClass::FULL));
    let mut c_ = g.create("c", ImageDesc::rgba16f(SizeClass::FULL));
    g.pass("p1", PassKind::Compute).storage_write(B1, &mut a).finish();
    g.pass("p2", PassKind::Compute).sampled(B0, &a).storage_write(B1, &mut b).finish();
    g.pass("p3", PassKind::Compute).sampled(B0, &b).storage_write(B1, &mut c_).finish();
    g.export(&c_, Access::Sampled);
    let c = compiled(&g);
    // a dies at p2, so c (first used at p3) can take a's image; b overlaps both.
    assert_eq!(c.physical[a.id() as usize], c.physical[c_.id() as usize]);
    assert_ne!(c.physical[a.id() as usize], c.physical[b.id() as usize]);
    assert_eq!(c.slots.len(), 2);
    // the new owner starts from UNDEFINED but waits for the previous owner's reader
    let bar = barrier_for(&c, 2, c_.id()).expect("aliasing barrier");
    assert_eq!(bar.old_layout, vk::ImageLayout::UNDEFINED);
    assert!(bar.src_stages.contains(vk::PipelineStageFlags2::COMPUTE_SHADER));
}

#[test]
fn read_after_read_in_same_layout_needs_no_second_barrier() {
    let mut g = Graph::new(OUT);
    let mut a = g.create("a", ImageDesc::rgba16f(SizeClass::FULL));
    let mut o1 = g.create("o1", ImageDesc::rgba8(SizeClass::FULL));
    let mut o2 = g.create("o2", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("w", PassKind::Compute).storage_write(B1, &mut a).finish();
    g.pass("r1", PassKind::Compute).sampled(B0, &a).storage_write(B1, &mut o1).finish();
    g.pass("r2", PassKind::Compute).sampled(B0, &a).storage_write(B1, &mut o2).finish();
    g.export(&o1, Access::Sampled);
    g.export(&o2, Access::Sampled);
    let c = compiled(&g);
    assert!(barrier_for(&c, 1, a.id()).is_some());
    assert!(barrier_for(&c, 2, a.id()).is_none());
}

#[test]
fn errors_name_the_pass_and_resource() {
    let mut g = Graph::new(OUT);
    let a = g.create("never_written", ImageDesc::rgba8(SizeClass::FULL));
    let mut o = g.create("o", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("reader", PassKind::Compute).sampled(B0, &a).storage_write(B1, &mut o).finish();
    let e = compile(g.resources(), g.passes(), g.exports(), g.output).unwrap_err();
    assert_eq!(e, GraphError::ReadBeforeWrite { pass: "reader".into(), resource: "never_written".into() });
    assert!(e.to_string().contains("reader") && e.to_string().contains("never_written"));

    let mut g = Graph::new(OUT);
    let mut a = g.create("a", ImageDesc::rgba8(SizeClass::FULL));
    let mut o = g.create("o", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("w1", PassKind::Compute).storage_write(B1, &mut a).finish();
    let stale = a.clone();
    g.pass("w2", PassKind::Compute).storage_rw(B1, &mut a).finish();
    g.pass("r", PassKind::Compute).sampled(B0, &stale).storage_write(B1, &mut o).finish();
    assert!(matches!(compile(g.resources(), g.passes(), g.exports(), g.output), Err(GraphError::StaleRead { .. })));
}

#[test]
fn imported_image_starts_in_its_declared_layout_and_is_exported_for_present() {
    let mut g = Graph::new(OUT);
    let sw = g.import(
        "swapchain",
        ImportedImage {
            image: vk::Image::null(),
            view: vk::ImageView::null(),
            format: vk::Format::B8G8R8A8_SRGB,
            extent: OUT,
            initial_layout: vk::ImageLayout::UNDEFINED,
            initial_stages: vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            initial_access: vk::AccessFlags2::empty(),
        },
    );
    let mut h = sw.clone();
    g.pass("tonemap", PassKind::Graphics).color(&mut h, None).finish();
    g.export(&h, Access::Present);
    let c = compiled(&g);
    let b = barrier_for(&c, 0, sw.id()).expect("acquire transition");
    assert_eq!(b.old_layout, vk::ImageLayout::UNDEFINED);
    assert_eq!(b.src_stages, vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT);
    assert_eq!(c.final_barriers[0].new_layout, vk::ImageLayout::PRESENT_SRC_KHR);
    assert_eq!(c.usage[sw.id() as usize], vk::ImageUsageFlags::COLOR_ATTACHMENT);
}

// ---- buffers ------------------------------------------------------------------------------

const BUF: BufferDesc = BufferDesc { size: 256 };

fn imported_buffer(stages: vk::PipelineStageFlags2, access: vk::AccessFlags2) -> ImportedBuffer {
    ImportedBuffer { buffer: vk::Buffer::null(), size: 64, origin: BufferOrigin::Given { stages, access } }
}

#[test]
fn buffer_raw_compute_write_then_indirect_draw() {
    let mut g = Graph::new(OUT);
    let mut args = g.create_buffer("args", BufferDesc::new(16));
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass(PassId::VoxelFaces(0), PassKind::Compute).storage_write(B0, &mut args).finish();
    g.pass(PassId::VoxelRaster(0), PassKind::Graphics).indirect(&args).color(&mut out, Some([0.0; 4])).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    assert_eq!(c.passes.len(), 2, "the indirect draw keeps the pass that writes its arguments");
    // The first write of a transient buffer needs no barrier.
    assert!(barrier_for(&c, 0, args.id()).is_none());
    let b = barrier_for(&c, 1, args.id()).expect("RAW barrier");
    assert!(b.buffer);
    assert_eq!(b.src_stages, vk::PipelineStageFlags2::COMPUTE_SHADER);
    assert!(b.src_access.contains(vk::AccessFlags2::SHADER_STORAGE_WRITE));
    assert_eq!(b.dst_stages, vk::PipelineStageFlags2::DRAW_INDIRECT);
    assert_eq!(b.dst_access, vk::AccessFlags2::INDIRECT_COMMAND_READ);
    assert_eq!((b.old_layout, b.new_layout), (vk::ImageLayout::UNDEFINED, vk::ImageLayout::UNDEFINED));
    assert_eq!(c.buffer_usage[args.id() as usize], vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::INDIRECT_BUFFER);
    assert!(c.usage[args.id() as usize].is_empty());
    assert_eq!(c.transient_bytes(), 16 + 64 * 32 * 4);
}

#[test]
fn indirect_dispatch_arguments_written_by_compute() {
    let mut g = Graph::new(OUT);
    let mut args = g.create_buffer("dispatch.args", BufferDesc::new(12));
    let mut data = g.create_buffer("data", BUF);
    g.pass("count", PassKind::Compute).storage_write(B0, &mut args).finish();
    g.pass("work", PassKind::Compute).indirect(&args).storage_write(B1, &mut data).finish();
    g.pass("readback", PassKind::Transfer).transfer_src(&data).side_effect().finish();
    let c = compiled(&g);
    let b = barrier_for(&c, 1, args.id()).expect("compute -> indirect");
    assert_eq!((b.src_stages, b.dst_stages), (vk::PipelineStageFlags2::COMPUTE_SHADER, vk::PipelineStageFlags2::DRAW_INDIRECT));
    let t = barrier_for(&c, 2, data.id()).expect("compute -> copy");
    assert_eq!(t.dst_access, vk::AccessFlags2::TRANSFER_READ);
    assert_eq!(c.passes.len(), 3);
}

#[test]
fn buffer_war_and_waw() {
    let mut g = Graph::new(OUT);
    // Enters with nothing pending (uploaded and published before the frame).
    let mut faces = g.import_buffer("faces", imported_buffer(vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE));
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("draw", PassKind::Graphics).vertex_buffer(&faces).color(&mut out, Some([0.0; 4])).finish();
    g.pass("rebuild", PassKind::Compute).storage_write(B0, &mut faces).finish();
    g.pass("rebuild2", PassKind::Compute).storage_rw(B0, &mut faces).finish();
    g.export(&out, Access::TransferSrc);
    g.export(&faces, Access::StorageRead);
    let c = compiled(&g);
    assert!(barrier_for(&c, 0, faces.id()).is_none(), "a published buffer is read without a barrier");
    let war = barrier_for(&c, 1, faces.id()).expect("WAR");
    assert!(war.src_stages.contains(vk::PipelineStageFlags2::VERTEX_ATTRIBUTE_INPUT));
    assert!(war.src_access.is_empty(), "WAR needs an execution dependency only");
    let waw = barrier_for(&c, 2, faces.id()).expect("WAW");
    assert_eq!(waw.src_stages, vk::PipelineStageFlags2::COMPUTE_SHADER);
    assert!(waw.src_access.contains(vk::AccessFlags2::SHADER_STORAGE_WRITE));
    // The export publishes the last write.
    let f = c.final_barriers.iter().find(|b| b.resource == faces.id()).expect("export barrier");
    assert!(f.buffer && f.dst_access == vk::AccessFlags2::SHADER_STORAGE_READ);
    // End state carried for the next frame.
    assert_eq!(c.buffer_final.len(), 1);
}

#[test]
fn tracked_buffer_without_history_gets_a_full_dependency() {
    let mut g = Graph::new(OUT);
    let b = g.import_buffer("faces", ImportedBuffer { buffer: vk::Buffer::null(), size: 64, origin: BufferOrigin::Tracked });
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("draw", PassKind::Graphics).storage_read(B0, &b).color(&mut out, Some([0.0; 4])).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    let bar = barrier_for(&c, 0, b.id()).expect("unknown history: wait for everything");
    assert_eq!(bar.src_stages, vk::PipelineStageFlags2::ALL_COMMANDS);
    assert_eq!(bar.src_access, vk::AccessFlags2::MEMORY_WRITE);
}

#[test]
fn culling_with_buffers() {
    let mut g = Graph::new(OUT);
    let mut unused = g.create_buffer("unused", BUF);
    let mut used = g.create_buffer("used", BUF);
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("writes_unused", PassKind::Compute).storage_write(B0, &mut unused).finish();
    g.pass("writes_used", PassKind::Compute).storage_write(B0, &mut used).finish();
    g.pass("reads_used", PassKind::Graphics).storage_read(B0, &used).color(&mut out, Some([0.0; 4])).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    assert_eq!(c.culled, vec![0]);
    assert!(c.physical[unused.id() as usize].is_none());
    assert!(c.physical[used.id() as usize].is_some());
}

#[test]
fn transient_buffers_of_equal_size_alias() {
    let mut g = Graph::new(OUT);
    let mut a = g.create_buffer("a", BUF);
    let mut b = g.create_buffer("b", BUF);
    let mut d = g.create_buffer("d", BUF);
    g.pass("p1", PassKind::Compute).storage_write(B0, &mut a).finish();
    g.pass("p2", PassKind::Compute).storage_read(B0, &a).storage_write(B1, &mut b).finish();
    g.pass("p3", PassKind::Compute).storage_read(B0, &b).storage_write(B1, &mut d).finish();
    g.export(&d, Access::StorageRead);
    let c = compiled(&g);
    assert_eq!(c.physical[a.id() as usize], c.physical[d.id() as usize]);
    // d takes over a's buffer: it waits for a's reader (WAR).
    let w = barrier_for(&c, 2, d.id()).expect("aliasing WAR");
    assert!(w.src_stages.contains(vk::PipelineStageFlags2::COMPUTE_SHADER));
    assert_eq!(c.aliased().len(), 2);
}

#[test]
fn wrong_accesses_are_errors() {
    let mut g = Graph::new(OUT);
    let mut b = g.create_buffer("b", BUF);
    let mut o = g.create("o", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("w", PassKind::Compute).storage_write(B0, &mut b).finish();
    g.pass("r", PassKind::Compute).reads(&b, Access::Sampled).storage_write(B1, &mut o).finish();
    assert!(matches!(compile(g.resources(), g.passes(), g.exports(), g.output), Err(GraphError::WrongAccess { .. })));
    let mut g = Graph::new(OUT);
    let mut i = g.create("i", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("w", PassKind::Compute).storage_write(B0, &mut i).finish();
    g.pass("r", PassKind::Compute).reads(&i, Access::IndirectRead).side_effect().finish();
    assert!(matches!(compile(g.resources(), g.passes(), g.exports(), g.output), Err(GraphError::WrongAccess { .. })));
}

// ---- image shapes: 3D, mips, layers -----------------------------------------------------

#[test]
fn three_d_images_resolve_their_shape_and_bytes() {
    let mut g = Graph::new(OUT);
    let mut v = g.create("volume", ImageDesc::d3(vk::Format::R32_SFLOAT, [16, 8, 4]));
    let mut o = g.create("o", ImageDesc::d3(vk::Format::R32_SFLOAT, [16, 8, 4]).full_mips());
    g.pass("fill", PassKind::Compute).storage_write(B0, &mut v).finish();
    g.pass("use", PassKind::Compute).sampled(B0, &v).storage_write(B1, &mut o).finish();
    g.export(&o, Access::Sampled);
    let c = compiled(&g);
    let s = g.shape(&v);
    assert_eq!((s.ty, s.extent, s.mip_levels, s.layers), (vk::ImageType::TYPE_3D, vk::Extent3D { width: 16, height: 8, depth: 4 }, 1, 1));
    assert_eq!(g.shape(&o).mip_levels, 5, "16x8x4 has 5 levels");
    assert_eq!(g.resource(&v).bytes(OUT), 16 * 8 * 4 * 4);
    let b = barrier_for(&c, 1, v.id()).expect("3D RAW");
    assert_eq!((b.old_layout, b.new_layout), (vk::ImageLayout::GENERAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL));
    assert_eq!((b.mips, b.layers), ((0, 1), (0, 1)));
    assert!(matches!(c.slots[c.physical[v.id() as usize].unwrap() as usize].kind, SlotKind::Transient { shape } if shape.ty == vk::ImageType::TYPE_3D));
}

#[test]
fn mip_chain_write_n_while_reading_n_minus_1() {
    let mut g = Graph::new(OUT);
    let mut chain = g.create("occupancy", ImageDesc::d3(vk::Format::R32_SFLOAT, [32, 32, 32]).mips(4));
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("mip0", PassKind::Compute).storage_write_range(B0, &mut chain, ImageRange::mip(0)).finish();
    for m in 1..4 {
        g.pass("down", PassKind::Compute)
            .sampled_range(B0, &chain, ImageRange::mip(m - 1), SamplerInfo::NEAREST_CLAMP)
            .storage_write_range(B1, &mut chain, ImageRange::mip(m))
            .finish();
    }
    g.pass("use", PassKind::Graphics).sampled(B0, &chain).color(&mut out, Some([0.0; 4])).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    assert!(c.culled.is_empty(), "each level keeps the level before it alive");
    // Pass 2 (builds mip 2): mip 1 GENERAL -> READ_ONLY, mip 2 UNDEFINED -> GENERAL, nothing else.
    let bs = barriers_for(&c, 2, chain.id());
    assert_eq!(bs.len(), 2, "{bs:?}");
    let read = bs.iter().find(|b| b.mips == (1, 1)).expect("mip 1 barrier");
    assert_eq!((read.old_layout, read.new_layout), (vk::ImageLayout::GENERAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL));
    assert!(read.src_access.contains(vk::AccessFlags2::SHADER_STORAGE_WRITE));
    let write = bs.iter().find(|b| b.mips == (2, 1)).expect("mip 2 barrier");
    assert_eq!((write.old_layout, write.new_layout), (vk::ImageLayout::UNDEFINED, vk::ImageLayout::GENERAL));
    // The consumer samples every mip: mips 0-2 are read-only already (one barrier for the
    // fragment stage), mip 3 comes from GENERAL.
    let last = barriers_for(&c, 4, chain.id());
    assert!(last.iter().any(|b| b.mips == (0, 3) && b.old_layout == vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL), "{last:?}");
    assert!(last.iter().any(|b| b.mips == (3, 1) && b.old_layout == vk::ImageLayout::GENERAL), "{last:?}");
    // Overlapping ranges in one pass are rejected; disjoint ones are fine (above).
    let mut g = Graph::new(OUT);
    let mut chain = g.create("c", ImageDesc::rgba16f(SizeClass::FULL).full_mips());
    g.pass("w", PassKind::Compute).storage_write(B0, &mut chain).finish();
    g.pass("bad", PassKind::Compute).sampled(B0, &chain).storage_write_range(B1, &mut chain, ImageRange::mip(1)).finish();
    assert!(matches!(compile(g.resources(), g.passes(), g.exports(), g.output), Err(GraphError::DuplicateAccess { .. })));
}

#[test]
fn whole_image_barriers_merge_all_mips() {
    let mut g = Graph::new(OUT);
    let mut img = g.create("img", ImageDesc::rgba16f(SizeClass::FULL).full_mips());
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("w", PassKind::Transfer).transfer_dst(&mut img).finish();
    g.pass("r", PassKind::Graphics).sampled(B0, &img).color(&mut out, Some([0.0; 4])).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    let mips = g.shape(&img).mip_levels;
    assert_eq!(mips, 7, "64x32 has 7 levels");
    assert_eq!(barriers_for(&c, 0, img.id()).len(), 1);
    let r = barriers_for(&c, 1, img.id());
    assert_eq!(r.len(), 1);
    assert_eq!((r[0].mips, r[0].layers), ((0, mips), (0, 1)));
}

#[test]
fn array_layers_are_tracked_separately() {
    let mut g = Graph::new(OUT);
    let mut cube = g.create("cube", ImageDesc::rgba16f(SizeClass::Absolute { width: 16, height: 16 }).layers(6));
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("all", PassKind::Compute).storage_write(B0, &mut cube).finish();
    g.pass("face2", PassKind::Transfer).transfer_dst_range(&mut cube, ImageRange::layer(2)).finish();
    g.pass("read", PassKind::Graphics).sampled(B0, &cube).color(&mut out, Some([0.0; 4])).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    assert_eq!(g.shape(&cube).layers, 6);
    let f = barriers_for(&c, 1, cube.id());
    assert_eq!(f.len(), 1);
    assert_eq!((f[0].layers, f[0].old_layout, f[0].new_layout), ((2, 1), vk::ImageLayout::GENERAL, vk::ImageLayout::TRANSFER_DST_OPTIMAL));
    // The reader: layers 0-1 and 3-5 from GENERAL (merged across layers), layer 2 from TRANSFER_DST.
    let r = barriers_for(&c, 2, cube.id());
    assert_eq!(r.len(), 3, "{r:?}");
    assert!(r.iter().any(|b| b.layers == (0, 2) && b.old_layout == vk::ImageLayout::GENERAL));
    assert!(r.iter().any(|b| b.layers == (2, 1) && b.old_layout == vk::ImageLayout::TRANSFER_DST_OPTIMAL));
    assert!(r.iter().any(|b| b.layers == (3, 3) && b.old_layout == vk::ImageLayout::GENERAL));
    assert!(c.is_live(0), "the layer write keeps the full write before it");
}

// ---- history and persistent resources ---------------------------------------------------

fn resident_index(g: &Graph, h: &Handle<Image>) -> u8 {
    match &g.resource(h).kind {
        super::resource::ResourceKind::Resident(r) => r.index,
        _ => panic!("not resident"),
    }
}

/// One frame of a TAA-like history: `resolve` reads `previous` and writes `current`.
fn history_frame(table: &mut ResidentTable, desc: ImageDesc) -> (Compiled, u8, u8, bool) {
    let mut g = Graph::with_resident(OUT, table.snapshot());
    let (mut cur, prev) = g.history("taa", desc);
    let fresh = g.is_fresh(&prev);
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("resolve", PassKind::Compute).sampled(B0, &prev).storage_write(B1, &mut cur).finish();
    g.pass("present", PassKind::Graphics).sampled(B0, &cur).color(&mut out, Some([0.0; 4])).finish();
    g.export(&out, Access::TransferSrc);
    table.prepare(&mut g.resources, OUT);
    let c = compiled(&g);
    let (ci, pi) = (resident_index(&g, &cur), resident_index(&g, &prev));
    table.finish(&g.resources, &c, OUT);
    (c, ci, pi, fresh)
}

#[test]
fn history_previous_is_last_frames_current_and_first_frame_is_cleared() {
    let mut table = ResidentTable::default();
    let desc = ImageDesc::rgba16f(SizeClass::FULL);
    let (c0, cur0, prev0, fresh0) = history_frame(&mut table, desc);
    assert!(fresh0);
    assert_ne!(cur0, prev0);
    // Frame 0: previous is cleared (documented zeros) before it is sampled.
    assert_eq!(c0.clears.len(), 1);
    let pre = c0.prologue.iter().find(|b| b.new_layout == vk::ImageLayout::TRANSFER_DST_OPTIMAL).expect("prologue transition");
    assert_eq!(pre.old_layout, vk::ImageLayout::UNDEFINED);
    let prev_res = c0.clears[0];
    let r = barrier_for(&c0, 0, prev_res).expect("clear -> sampled");
    assert_eq!(r.old_layout, vk::ImageLayout::TRANSFER_DST_OPTIMAL);
    assert_eq!(r.src_stages, vk::PipelineStageFlags2::CLEAR);
    // Frames 1 and 2: previous is the image the frame before wrote as current, with its layout.
    let (c1, cur1, prev1, fresh1) = history_frame(&mut table, desc);
    assert!(!fresh1);
    assert_eq!(prev1, cur0);
    assert_eq!(cur1, prev0);
    assert!(c1.clears.is_empty());
    let r = barrier_for(&c1, 0, prev_res).expect("last frame's layout -> sampled");
    // Frame 0 left its current sampled by the fragment stage (SHADER_READ_ONLY).
    assert_eq!(r.old_layout, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL);
    let (_, cur2, prev2, _) = history_frame(&mut table, desc);
    assert_eq!((cur2, prev2), (cur0, cur1));
    // A resize resets it.
    let (c3, _, _, fresh3) = history_frame(&mut table, ImageDesc::rgba16f(SizeClass::HALF));
    assert!(fresh3 && c3.clears.len() == 1);
    // An explicit invalidate too.
    table.invalidate("taa");
    let (c4, _, _, fresh4) = history_frame(&mut table, ImageDesc::rgba16f(SizeClass::HALF));
    assert!(fresh4 && c4.clears.len() == 1);
}

#[test]
fn history_current_is_kept_without_readers() {
    let mut g = Graph::new(OUT);
    let (mut cur, _prev) = g.history("h", ImageDesc::rgba16f(SizeClass::FULL));
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    g.pass("write_history", PassKind::Compute).storage_write(B0, &mut cur).finish();
    g.pass("unrelated", PassKind::Graphics).color(&mut out, Some([0.0; 4])).finish();
    let mut x = g.create("x", ImageDesc::r8(SizeClass::FULL));
    g.pass("dead", PassKind::Compute).storage_write(B0, &mut x).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    assert!(c.is_live(0), "the next frame reads it");
    assert_eq!(c.culled, vec![2]);
    assert!(c.clears.is_empty(), "nothing reads the (invalid) previous image");
}

#[test]
fn persistent_is_fresh_until_written_and_cleared_only_when_read() {
    let mut table = ResidentTable::default();
    let desc = ImageDesc::new(vk::Format::R32G32B32A32_SFLOAT, SizeClass::Absolute { width: 1, height: 1 });
    let frame = |table: &mut ResidentTable, overwrite: bool| {
        let mut g = Graph::with_resident(OUT, table.snapshot());
        let (mut state, fresh) = g.persistent("exposure.state", desc);
        if overwrite {
            g.pass("init", PassKind::Compute).storage_write(B0, &mut state).finish();
        } else {
            g.pass("adapt", PassKind::Compute).storage_rw(B0, &mut state).finish();
        }
        table.prepare(&mut g.resources, OUT);
        let c = compiled(&g);
        table.finish(&g.resources, &c, OUT);
        (c, fresh)
    };
    let (c, fresh) = frame(&mut table, false);
    assert!(fresh && c.clears.len() == 1, "read-modify-write of a fresh image reads zeros");
    assert!(c.is_live(0), "a persistent write is kept");
    let (c, fresh) = frame(&mut table, false);
    assert!(!fresh && c.clears.is_empty());
    let b = barrier_for(&c, 0, 0).expect("last frame's write -> this frame's");
    assert_eq!(b.old_layout, vk::ImageLayout::GENERAL);
    assert!(b.src_access.contains(vk::AccessFlags2::SHADER_STORAGE_WRITE));
    table.invalidate("exposure.state");
    let (c, fresh) = frame(&mut table, true);
    assert!(fresh && c.clears.is_empty(), "a full overwrite pays no clear");
    let (_, fresh) = frame(&mut table, true);
    assert!(!fresh);
}

// ---- pass identity and reports ----------------------------------------------------------

#[test]
fn pass_ids_name_and_parse() {
    assert_eq!(PassId::VoxelRaster(0).to_string(), "voxel_raster");
    assert_eq!(PassId::VoxelRaster(2).to_string(), "voxel_raster.2");
    assert_eq!(PassId::BloomBlur { vertical: true, level: 1 }.to_string(), "bloom.blur.v1");
    assert_eq!(PassId::from("lighting"), PassId::Lighting);
    assert_eq!(PassId::from("something_else"), PassId::Other("something_else"));
    assert!(PassId::VoxelRaster(3).same_kind(PassId::VoxelRaster(0)));
    let mut g = Graph::new(OUT);
    let mut out = g.create("out", ImageDesc::rgba8(SizeClass::FULL));
    let mut x = g.create("x", ImageDesc::rgba8(SizeClass::FULL));
    g.pass(PassId::Ssao, PassKind::Compute).storage_write(B0, &mut x).finish();
    g.pass(PassId::Tonemap, PassKind::Graphics).color(&mut out, Some([0.0; 4])).finish();
    g.export(&out, Access::TransferSrc);
    let c = compiled(&g);
    let culled: Vec<PassId> = c.culled.iter().map(|&i| g.passes()[i].id).collect();
    assert_eq!(culled, vec![PassId::Ssao]);
    let report = GraphReport::new(&g, &c);
    assert_eq!(report.culled, vec![PassId::Ssao]);
    let dot = report.to_dot();
    assert!(dot.starts_with("digraph") && dot.contains("(culled)") && dot.contains("R8G8B8A8_UNORM 64x32"), "{dot}");
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).expect("json");
    assert_eq!(json["passes"][0]["id"], "ssao");
    assert_eq!(json["passes"][0]["live"], false);
}
