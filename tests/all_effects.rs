//! Every effect at once on Sponza: the ultra preset plus cascaded and spot shadows, PBR, 64
//! scattered point lights (tiled culling), parallax, bloom, auto exposure, fog, rim, sky and the
//! LUT. Checks that every pass is live, that validation stays clean, that no effect masks
//! another (turning any one off changes the image), and a golden.
mod common;
use common::golden;
use glam::DVec3;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::{Camera, Projection};
use voxen::settings::{RenderSettings, Shading};

/// The atrium view of `tests/golden.rs`.
const EYE: DVec3 = DVec3::new(10.5, 1.1, 0.0);
const TARGET: DVec3 = DVec3::new(0.0, 3.1, 0.0);

fn everything() -> RenderSettings {
    RenderSettings::all_effects()
}

fn mean_abs_diff(a: &image::RgbaImage, b: &image::RgbaImage) -> f32 {
    let sum: u64 = a.pixels().zip(b.pixels()).map(|(p, q)| (0..3).map(|c| (p[c] as i32 - q[c] as i32).unsigned_abs() as u64).sum::<u64>()).sum();
    sum as f32 / (a.width() * a.height() * 3) as f32
}

#[test]
fn all_effects_on_sponza() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let mut scene = voxen::scene::load_scene_blocking(&assets.join("sponza_dabrovic_obj/sponza.obj")).expect("sponza loads");
    scene.add_default_lighting_and_camera();
    let mut cam = Camera::look_at("atrium", EYE, TARGET, 60f32.to_radians());
    cam.projection = Projection::Perspective { fov_y: 60f32.to_radians(), near: 0.05 };
    scene.cameras = vec![cam];
    scene.active_camera = 0;
    scene.main_camera = 0;
    let lights = voxen::scene::light::scatter_point_lights(&scene.bounds(), 64, voxen::scene::light::SCATTER_CUTOFF);
    scene.lights.extend(lights);

    let all = everything();
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    h.renderer.set_scene(&scene, &all).expect("upload");
    // A few frames: auto exposure adapts from its first value.
    let img = h.render(&scene, &all, 4).expect("render");
    let names: Vec<PassId> = h.renderer.gpu_timings().iter().map(|(p, _)| *p).collect();
    for pass in [PassId::Gbuffer, PassId::Ssao, PassId::LightCull, PassId::Lighting, PassId::Sky, PassId::Tonemap, PassId::Fxaa, PassId::BloomBright, PassId::ExposureAdapt] {
        assert!(names.contains(&pass), "pass {pass} missing from the all-effects frame: {names:?}");
    }
    let all_bytes = h.renderer.stats().transient_bytes;
    let all_passes = h.renderer.stats().live_passes;
    let distinct = {
        let mut c: Vec<[u8; 3]> = img.pixels().map(|p| [p[0], p[1], p[2]]).collect();
        c.sort_unstable();
        c.dedup();
        c.len()
    };
    assert!(distinct > 200, "all-effects image looks flat ({distinct} colours)");
    golden::assert_golden("all_effects_sponza", &img, 0.05);

    // No effect is masked by the others: switching any one off changes the picture.
    let toggles: [(&str, fn(&mut RenderSettings)); 8] = [
        ("ssao", |s| s.ssao.enabled = false),
        ("bloom", |s| s.bloom.enabled = false),
        ("fog", |s| s.atmosphere.fog = false),
        ("rim", |s| s.atmosphere.rim = false),
        ("fxaa", |s| s.fxaa.enabled = false),
        ("shadows", |s| s.shadow.enabled = false),
        ("pbr", |s| s.lighting.shading = Shading::BlinnPhong),
        ("auto exposure", |s| s.auto_exposure.enabled = false),
    ];
    for (name, off) in toggles {
        let mut s = all;
        off(&mut s);
        let other = h.render(&scene, &s, 4).expect("render");
        let d = mean_abs_diff(&img, &other);
        eprintln!("{name} off: mean abs diff {d:.3}");
        assert!(d > 0.1, "turning {name} off changed nothing (mean abs diff {d:.3})");
        assert!(h.renderer.stats().live_passes <= all_passes, "{name} off: more passes than everything on");
    }
    let plain = h.render(&scene, &RenderSettings::default(), 1).expect("render");
    assert!(h.renderer.stats().transient_bytes < all_bytes, "default settings use as much transient memory as everything on");
    assert!(mean_abs_diff(&img, &plain) > 1.0, "everything on looks like the default render");
    h.finish().expect("finish");
    drop(h);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}
