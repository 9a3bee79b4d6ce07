//! The frame driver over an offscreen target (the swapchain side runs in tests/viewer_window.rs):
//! read-backs arrive once their frame has finished, tagged with it, and a BGRA target reads
//! back as RGBA, the same image an RGBA target gives.
mod common;
use voxen::render::frame_driver::{Begin, FrameDriver};
use voxen::render::headless::Headless;
use voxen::render::Renderer;
use voxen::scene::demo::demo_scene;
use voxen::settings::RenderSettings;
use voxen::vk::raw as vk;

#[test]
fn readbacks_arrive_when_their_frame_finished_and_bgra_reads_back_as_rgba() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let settings = RenderSettings::default();
    let mut driver = FrameDriver::offscreen(&gpu, 96, 54, vk::Format::B8G8R8A8_SRGB).expect("driver");
    assert!(driver.is_srgb());
    let mut renderer = Renderer::new(&gpu, driver.format()).expect("renderer");
    renderer.set_scene(&scene, &settings).expect("upload");
    driver.resize(0, 0);
    assert!(!driver.is_minimised(), "an offscreen target is never minimised");
    let mut completed = Vec::new();
    for n in 1..=4u64 {
        let Begin::Frame(mut f) = driver.begin(&mut renderer).expect("begin") else { panic!("an offscreen frame was skipped") };
        assert_eq!(f.number, n);
        completed.push(f.completed);
        let ready: Vec<u64> = driver.take_readbacks().iter().map(|r| r.frame).collect();
        // Frame 1 is read back; its slot comes round again at frame 3 (two frames in flight).
        assert_eq!(ready, if n == 3 { vec![1] } else { vec![] }, "frame {n}");
        if n == 1 || n == 4 {
            driver.read_back(&mut f).expect("read back");
        }
        driver.record(&mut renderer, &f, &scene, &settings, (n - 1) as f32 / 60.0, |_, _| {}).expect("record");
        driver.end(f).expect("end");
    }
    assert_eq!(completed, [0, 0, 1, 2], "each slot reports the frame that last used it");
    driver.finish(&mut renderer).expect("finish");
    let mut last = driver.take_readbacks();
    assert_eq!(last.iter().map(|r| r.frame).collect::<Vec<_>>(), [4]);
    let bgra = last.remove(0).image;

    let mut h = Headless::new(&gpu, 96, 54).expect("headless");
    h.renderer.set_scene(&scene, &settings).expect("upload");
    let rgba = h.render(&scene, &settings, 4).expect("render");
    let max = bgra.pixels().zip(rgba.pixels()).map(|(a, b)| (0..4).map(|c| (a[c] as i32 - b[c] as i32).abs()).max().unwrap_or(0)).max().unwrap_or(0);
    let blue = rgba.pixels().filter(|p| p[2] as i32 > p[0] as i32 + 20).count();
    assert!(blue > 100, "the demo sky is blue ({blue} pixels): a missing swizzle would show");
    assert!(max <= 1, "BGRA target read back as RGBA differs from the RGBA target by {max}");
    h.finish().expect("finish");
    drop((h, driver, renderer));
    common::assert_clean(&gpu);
}
