//! The split-screen xray (`debug.split_enabled`, `debug.split`): the final image left of the
//! split and the xray channel right of it, composed by the `xray_split` pass; off by default
//! (and with the final view) the frame has no such pass and is unchanged.
mod common;
use image::RgbaImage;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::demo::demo_scene;
use voxen::settings::{DebugChannel, DebugSettings, RenderSettings, View};

const W: u32 = 96;
const H: u32 = 54;

/// Pixels of columns `xs` whose colour differs between `a` and `b` by more than `tol` levels.
fn differing(a: &RgbaImage, b: &RgbaImage, xs: std::ops::Range<u32>, tol: i32) -> usize {
    let mut n = 0;
    for y in 0..a.height() {
        for x in xs.clone() {
            let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
            n += (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > tol) as usize;
        }
    }
    n
}

fn passes(h: &Headless) -> Vec<PassId> {
    h.renderer.gpu_timings().iter().map(|(p, _)| *p).collect()
}

#[test]
fn split_xray_shows_the_final_image_left_and_the_channel_right() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let base = RenderSettings::default();
    assert_eq!(base.debug.split_for(View::Xray(DebugChannel::Normal)), None, "the split is on by default");
    let mut hl = Headless::new(&gpu, W, H).expect("headless");
    hl.renderer.set_scene(&scene, &base).expect("upload");
    let final_img = hl.render(&scene, &base, 1).expect("render");
    // Split on with the final view: nothing changes.
    let on = DebugSettings { split_enabled: true, split: 0.5, ..Default::default() };
    let final_split = hl.render(&scene, &RenderSettings { debug: on, ..base }, 1).expect("render");
    assert!(!passes(&hl).contains(&PassId::XraySplit));
    assert_eq!(differing(&final_split, &final_img, 0..W, 0), 0, "the split changed the final view");
    // A G-buffer channel (debug_view) and an intermediate image (SSAO, debug_image).
    for (channel, split, cut) in [(DebugChannel::Normal, 0.5, W / 2), (DebugChannel::Ssao, 0.25, W / 4)] {
        let xray = RenderSettings { view: View::Xray(channel), ..base };
        let channel_img = hl.render(&scene, &xray, 1).expect("render");
        assert!(!passes(&hl).contains(&PassId::XraySplit), "the split pass runs while the split is off");
        let img = hl.render(&scene, &RenderSettings { debug: DebugSettings { split_enabled: true, split, ..Default::default() }, ..xray }, 1).expect("render");
        assert!(passes(&hl).contains(&PassId::XraySplit), "{channel:?}: no xray_split pass: {:?}", passes(&hl));
        let name = channel.name();
        let ms: f64 = hl.renderer.gpu_timings().iter().filter(|(p, _)| *p == PassId::XraySplit).map(|(_, t)| t).sum();
        eprintln!("{name}: xray_split pass {ms:.3} ms GPU ({W}x{H})");
        // Left of the cut exactly the final image, right of it exactly the channel.
        assert_eq!(differing(&img, &final_img, 0..cut, 0), 0, "{name}: the left part is not the final image");
        assert_eq!(differing(&img, &channel_img, cut..W, 0), 0, "{name}: the right part is not the channel");
        // ... and so it differs from both whole images (on the other side of the cut).
        let (vs_final, vs_channel) = (differing(&img, &final_img, 0..W, 8), differing(&img, &channel_img, 0..W, 8));
        eprintln!("{name} split {split}: {vs_final} px differ from the final image, {vs_channel} from the channel ({W}x{H})");
        assert!(vs_final > (H * (W - cut)) as usize / 4, "{name}: the split image is the final image ({vs_final} px differ)");
        assert!(vs_channel > (H * cut) as usize / 4, "{name}: the split image is the channel ({vs_channel} px differ)");
    }
    hl.finish().expect("finish");
    common::assert_clean(&gpu);
}
