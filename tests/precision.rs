//! Precision of the renderer's depth and transforms: reverse-Z D32 depth far from the camera,
//! camera-relative rendering far from the origin, and a render size the device cannot have.
mod common;

use glam::{DAffine3, DVec3};
use std::time::Instant;
use voxen::render::headless::Headless;
use voxen::scene::{primitives, Camera, Material, Model, Node, Projection, Scene};
use voxen::settings::RenderSettings;

/// Two camera-facing 20000×20000 emissive (they fill the view) quads straight ahead of a camera at the origin: red at distance
/// `d_red`, green at `d_green`, drawn in the order given (`red_first`).
fn two_quads(d_red: f64, d_green: f64, red_first: bool, near: f32) -> Scene {
    let mut s = Scene::new("two_quads");
    // black albedo + emission: the colour does not depend on lighting (the scene has no lights)
    let emitter = |name: &str, e: [f32; 3]| {
        let mut m = Material { name: name.into(), base_color: [0.0, 0.0, 0.0, 1.0], metallic: 0.0, emissive: e, emissive_strength: 1.0, ..Default::default() };
        m.derive_blinn_phong();
        m
    };
    let (red, green) = (emitter("red", [1.0, 0.0, 0.0]), emitter("green", [0.0, 1.0, 0.0]));
    s.materials = vec![red, green];
    let mut q_red = primitives::quad(20000.0, 20000.0);
    q_red.name = "red".into();
    q_red.material = 0;
    let mut q_green = primitives::quad(20000.0, 20000.0);
    q_green.name = "green".into();
    q_green.material = 1;
    let red_node = Node::new("red", DAffine3::from_translation(DVec3::new(0.0, 0.0, -d_red))).with_meshes(vec![0]);
    let green_node = Node::new("green", DAffine3::from_translation(DVec3::new(0.0, 0.0, -d_green))).with_meshes(vec![1]);
    if red_first {
        s.meshes = vec![q_red, q_green];
        s.nodes = vec![red_node, green_node];
    } else {
        // swap both the mesh and the node order (so upload order and draw order both change)
        s.meshes = vec![q_green, q_red];
        s.nodes = vec![green_node.with_meshes(vec![0]), red_node.with_meshes(vec![1])];
    }
    s.models = vec![Model::new("quads", vec![0, 1])];
    let mut cam = Camera::look_at("main", DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0), 60f32.to_radians());
    cam.projection = Projection::Perspective { fov_y: 60f32.to_radians(), near };
    s.cameras = vec![cam];
    s
}

/// (red pixels, green pixels, covered pixels).
fn count_colours(img: &image::RgbaImage) -> (usize, usize, usize) {
    let (mut r, mut g, mut n) = (0, 0, 0);
    for p in img.pixels() {
        let (pr, pg, pb) = (p[0] as i32, p[1] as i32, p[2] as i32);
        if pr > 128 && pg < 64 && pb < 64 {
            r += 1;
        }
        if pg > 128 && pr < 64 && pb < 64 {
            g += 1;
        }
        if (pr > 128 || pg > 128) && pb < 64 {
            n += 1;
        }
    }
    (r, g, n)
}

/// Red-on-top fraction of the covered pixels for each draw order at camera near plane `near`.
fn near_wins(h: &mut Headless, near: f32, d: f64, gap: f64) -> [(f64, usize); 2] {
    let s = RenderSettings::default();
    [true, false].map(|red_first| {
        let scene = two_quads(d, d + gap, red_first, near);
        h.finish().expect("finish");
        h.renderer.set_scene(&scene, &s).expect("upload");
        let img = h.render(&scene, &s, 1).expect("render");
        let (r, g, n) = count_colours(&img);
        img.save(common::out_dir().join(format!("precision_near{near}_{}.png", if red_first { "red_first" } else { "green_first" }))).expect("save");
        assert!(n > img.width() as usize * img.height() as usize / 2, "quads cover only {n} pixels (red {r}, green {g})");
        (r as f64 / n as f64, n)
    })
}

/// Reverse-Z, D32_SFLOAT, GREATER, cleared to 0: at 1e4 from the camera, a quad 1e-3 nearer
/// (a relative gap of 1e-7, just above f32's half-ulp of 6e-8) must win in both draw orders.
#[test]
fn reverse_z_resolves_1mm_at_10km() {
    let Some(gpu) = common::gpu() else { return };
    let t = Instant::now();
    let mut h = Headless::new(&gpu, 64, 64).expect("headless");
    let mut report = Vec::new();
    let mut pass_at = Vec::new();
    // 0.1 is the engine's default near plane; the others show whether the result depends on it.
    for near in [0.1f32, 0.01, 1.0, 0.05, 0.5] {
        let [(a, n), (b, _)] = near_wins(&mut h, near, 1e4, 1e-3);
        report.push(format!("near {near}: red (nearer) wins on {:.2}% (red drawn first) and {:.2}% (green drawn first) of {n} covered pixels", a * 100.0, b * 100.0));
        if a >= 0.99 && b >= 0.99 {
            pass_at.push(near);
        }
    }
    // a gap well above f32 resolution must always resolve (sanity check of the setup itself)
    let [(a, _), (b, _)] = near_wins(&mut h, 0.1, 1e4, 1.0);
    report.push(format!("sanity, 1 m gap at near 0.1: {:.2}% / {:.2}%", a * 100.0, b * 100.0));
    // informational: a gap of 1e-4 (1e-8 relative) is below f32 resolution at any near plane
    let [(fa, _), (fb, _)] = near_wins(&mut h, 0.1, 1e4, 1e-4);
    report.push(format!("info, 0.1 mm gap at near 0.1 (below f32 resolution): {:.2}% / {:.2}%", fa * 100.0, fb * 100.0));
    // control: equal depths tie, and with GREATER the first drawn stays, so the two orders must
    // disagree (proves the order swap really changes the draw order)
    let [(ta, _), (tb, _)] = near_wins(&mut h, 0.1, 1e4, 0.0);
    report.push(format!("control, no gap: red wins {:.2}% (red first) / {:.2}% (green first)", ta * 100.0, tb * 100.0));
    eprintln!("{}", report.join("\n"));
    drop(h);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
    eprintln!("reverse_z_resolves_1mm_at_10km: {:?}", t.elapsed());
    assert!(a >= 0.99 && b >= 0.99, "setup broken: a 1 m gap is not resolved\n{}", report.join("\n"));
    assert!(ta > 0.99 && tb < 0.01, "setup broken: swapping the order does not change which of two equal-depth quads wins\n{}", report.join("\n"));
    assert!(pass_at.contains(&0.1), "reverse-Z does not resolve 1e4 vs 1e4+1e-3 at the default near plane 0.1 (passes at near {pass_at:?}):\n{}", report.join("\n"));
}


/// The demo scene moved by +1e7 on x and z renders like the one at the origin.
#[test]
fn camera_relative_far_from_origin() {
    let Some(gpu) = common::gpu() else { return };
    let t = Instant::now();
    let s = RenderSettings::default();
    let base = voxen::scene::demo::demo_scene();
    let mut far = base.clone();
    voxen::quality::extremes::precision::translate_scene(&mut far, DVec3::new(1e7, 0.0, 1e7));
    assert!(far.bounds().min.x > 9e6, "translation did not move the geometry: {:?}", far.bounds());
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    h.renderer.set_scene(&base, &s).expect("upload");
    let a = h.render(&base, &s, 2).expect("render");
    h.finish().expect("finish");
    h.renderer.set_scene(&far, &s).expect("upload");
    let b = h.render(&far, &s, 2).expect("render");
    let stats = common::golden::flip_pair("camera_relative_1e7", &a, &b);
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0.iter()).any(|(x, y)| x.abs_diff(*y) > 2)).count();
    eprintln!("camera-relative at 1e7: {stats}; {differing} of {} pixels differ by more than 2/255", a.width() * a.height());
    h.finish().expect("finish");
    drop(h);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
    eprintln!("camera_relative_far_from_origin: {:?}", t.elapsed());
    assert!(stats.mean <= 0.01, "render at +1e7 differs from the one at the origin: {stats} (images in target/test-out/camera_relative_1e7.*.png)");
}

/// A render size beyond maxImageDimension2D is an error naming the size; the GPU stays usable.
#[test]
fn absurd_render_size_is_an_error() {
    let Some(gpu) = common::gpu() else { return };
    let t = Instant::now();
    let err = match Headless::new(&gpu, 100_000, 10) {
        Ok(_) => panic!("a 100000×10 render target was accepted"),
        Err(e) => e.to_string(),
    };
    eprintln!("100000x10: {err}");
    assert!(err.contains("100000"), "error does not name the size: {err}");
    assert!(Headless::new(&gpu, 0, 10).is_err(), "a zero-sized render target was accepted");
    // still works afterwards
    let scene = voxen::scene::demo::demo_scene();
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, 16, 16).expect("headless after the error");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let img = h.render(&scene, &s, 1).expect("render");
    assert_eq!(img.dimensions(), (16, 16));
    h.finish().expect("finish");
    drop(h);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
    eprintln!("absurd_render_size_is_an_error: {:?}", t.elapsed());
}
