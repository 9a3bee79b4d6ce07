//! Unit tests of the pure graph compiler (no GPU).
use super::*;
use crate::shaders::Binding;
use crate::vk::{Access, PassKind};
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
    assert_eq!(s.kind, SlotKind::Transient { format: vk::Format::R16G16B16A16_SFLOAT, extent: vk::Extent2D { width: 32, height: 16 } });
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
