//! Golden images (NVIDIA FLIP against `tests/golden/*.png`; `VOXEN_BLESS=1` rewrites them) of the
//! demo scene (final view and every xray channel), every glTF sample and Sponza; plus semantic
//! checks of the xray channels that a wrong renderer cannot pass by accident.
mod common;

use common::golden::{self, FlipStats};
use glam::DVec3;
use image::RgbaImage;
use std::time::Instant;
use voxen::render::headless::Headless;
use voxen::scene::{Camera, Scene};
use voxen::settings::{DebugChannel, RenderSettings, View};

/// Mean-FLIP thresholds. Lavapipe is deterministic for a given Mesa/LLVM; the headroom covers
/// other Mesa versions (rasterisation rules, texture filtering, transcendental precision).
const DEMO_MAX_FLIP: f32 = 0.02;
const XRAY_MAX_FLIP: f32 = 0.02;
const GLTF_MAX_FLIP: f32 = 0.03;
/// Sponza: ~66k triangles, many thin ones only a pixel wide at 160×90.
const SPONZA_MAX_FLIP: f32 = 0.05;

/// Xray views whose intermediate the demo's default frame does not have (bloom is off, 5
/// lights are drawn without tiles, cascades are off): they show the final image, asserted
/// directly. Their effect-on goldens: post_bloom_bright / post_bloom (tests/post_effects.rs),
/// lighting_light_tiles and lighting_csm_cascades (tests/lighting.rs).
const FALLS_BACK_TO_FINAL: [DebugChannel; 4] = [DebugChannel::Bloom, DebugChannel::BloomBright, DebugChannel::LightTiles, DebugChannel::Cascades];

fn xray(channel: DebugChannel) -> RenderSettings {
    RenderSettings { view: View::Xray(channel), ..Default::default() }
}

/// Fails on an all-black / single-colour image (a render that produced nothing).
fn assert_has_content(name: &str, img: &RgbaImage) {
    let mut colours: Vec<[u8; 3]> = img.pixels().map(|p| [p[0], p[1], p[2]]).collect();
    colours.sort_unstable();
    colours.dedup();
    let max = img.pixels().map(|p| p[0].max(p[1]).max(p[2])).max().unwrap_or(0);
    assert!(colours.len() >= 16 && max >= 32, "{name}: image looks empty ({} distinct colours, max channel {max})", colours.len());
}

/// Mean RGB over the pixels of a rectangle (clamped to the image).
fn mean_rgb(img: &RgbaImage, x0: u32, y0: u32, x1: u32, y1: u32) -> [f32; 3] {
    let (w, h) = img.dimensions();
    let (x1, y1) = (x1.min(w), y1.min(h));
    let mut s = [0f64; 3];
    let mut n = 0f64;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y);
            for c in 0..3 {
                s[c] += p[c] as f64;
            }
            n += 1.0;
        }
    }
    assert!(n > 0.0, "empty rectangle");
    s.map(|v| (v / n) as f32)
}

/// Pixel (x, y) where world point `p` lands for the scene's active camera.
fn project(scene: &Scene, w: u32, h: u32, p: DVec3) -> (u32, u32) {
    let cam = scene.active_camera().expect("camera");
    let clip = cam.view_proj_relative(w as f32 / h as f32) * cam.relative(p).extend(1.0);
    let ndc = clip / clip.w;
    assert!(clip.w > 0.0 && ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0, "{p} is off screen: {ndc}");
    (((ndc.x * 0.5 + 0.5) * w as f32) as u32, ((ndc.y * 0.5 + 0.5) * h as f32) as u32)
}

/// World position of a demo node (its parents "demo" and "objects" have identity transforms).
fn node_position(scene: &Scene, name: &str) -> DVec3 {
    let n = scene.nodes.iter().find(|n| n.name == name).unwrap_or_else(|| panic!("no node {name}"));
    n.local.translation
}

fn linear_to_srgb8(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    255.0 * if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }
}

fn finish(mut h: Headless, gpu: &voxen::vk::Gpu) {
    h.finish().expect("finish");
    drop(h);
    gpu.wait_idle().expect("idle");
    common::assert_clean(gpu);
}

#[test]
fn demo_final() {
    let Some(gpu) = common::gpu() else { return };
    let t = Instant::now();
    let scene = voxen::scene::demo::demo_scene();
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let img = h.render(&scene, &s, 2).expect("render");
    assert_has_content("demo_final", &img);
    golden::assert_golden("demo_final", &img, DEMO_MAX_FLIP);
    finish(h, &gpu);
    eprintln!("demo_final: {:?}", t.elapsed());
}

#[test]
fn demo_xray_channels() {
    let Some(gpu) = common::gpu() else { return };
    let t = Instant::now();
    let scene = voxen::scene::demo::demo_scene();
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    h.renderer.set_scene(&scene, &RenderSettings::default()).expect("upload");
    let mut results = Vec::new();
    let final_img = h.render(&scene, &RenderSettings::default(), 1).expect("render");
    for c in DebugChannel::ALL {
        let img = h.render(&scene, &xray(c), 1).expect("render");
        if matches!(c, DebugChannel::Gi | DebugChannel::GiVoxels) {
            // GI is off by default: the indirect-only view and the radiance voxels are black
            // (tests/gi.rs and tests/gi_trace.rs cover GI on).
            let max = img.pixels().map(|p| p[0].max(p[1]).max(p[2])).max().unwrap_or(0);
            assert!(max <= 2, "{} view with GI off: max channel {max}", c.name());
            continue;
        }
        if FALLS_BACK_TO_FINAL.contains(&c) {
            // the demo's default frame has no such intermediate: the view is the final image
            golden::assert_identical(&format!("demo_xray_{}_is_final", c.name()), &img, &final_img);
            assert!(!golden::reference_path(&format!("demo_xray_{}", c.name())).exists(), "{}: a golden of a fallback view would copy demo_final", c.name());
            continue;
        }
        results.push(golden::check(&format!("demo_xray_{}", c.name()), &img, XRAY_MAX_FLIP));
    }
    golden::assert_all(&results);
    finish(h, &gpu);
    eprintln!("demo_xray_channels: {:?}", t.elapsed());
}

/// Properties of the G-buffer channels that follow from the demo scene's definition.
#[test]
fn demo_xray_semantics() {
    let Some(gpu) = common::gpu() else { return };
    let t = Instant::now();
    let scene = voxen::scene::demo::demo_scene();
    let (w, h_px) = (320u32, 180u32);
    let mut h = Headless::new(&gpu, w, h_px).expect("headless");
    h.renderer.set_scene(&scene, &RenderSettings::default()).expect("upload");
    let mut problems: Vec<String> = Vec::new();

    // Normal: the floor (bottom centre) faces +Y → encoded (0.5, 1, 0.5), shown through an sRGB target.
    let normal = h.render(&scene, &xray(DebugChannel::Normal), 1).expect("render");
    let floor = mean_rgb(&normal, w / 2 - 20, h_px - 16, w / 2 + 20, h_px - 2);
    eprintln!("normal view, floor patch mean RGB {floor:?}");
    if !(floor[1] > 240.0 && floor[1] > floor[0] + 30.0 && floor[1] > floor[2] + 30.0) {
        problems.push(format!("Normal view: floor at the bottom centre should be dominated by +Y (green): mean RGB {floor:?}"));
    }

    // Depth: nearer is brighter; the floor at the bottom of the image is nearer than the far floor edge.
    let depth = h.render(&scene, &xray(DebugChannel::Depth), 1).expect("render");
    let near = mean_rgb(&depth, w / 2 - 20, h_px - 10, w / 2 + 20, h_px - 2)[0];
    // the far floor edge (z = -10) below the pillar's foot, seen from the main camera
    let (fx, fy) = project(&scene, w, h_px, DVec3::new(1.0, 0.0, -9.0));
    let far = mean_rgb(&depth, fx.saturating_sub(3), fy, fx + 3, fy + 3)[0];
    let sky = mean_rgb(&depth, 0, 0, w, 4)[0];
    eprintln!("depth view: bottom {near:.1}, far floor ({fx},{fy}) {far:.1}, top rows {sky:.1}");
    if !(near > far + 20.0 && far > sky) {
        problems.push(format!("Depth view: bottom {near:.1} should be brighter than far floor {far:.1}, brighter than background {sky:.1}"));
    }

    // Albedo: the red and gold spheres show their material's base colour (linear → sRGB target).
    let albedo = h.render(&scene, &xray(DebugChannel::Albedo), 1).expect("render");
    for (node, material) in [("red_sphere", "red_plastic"), ("gold_sphere", "gold")] {
        let m = scene.materials.iter().find(|m| m.name == material).expect("material");
        let (x, y) = project(&scene, w, h_px, node_position(&scene, node));
        let got = mean_rgb(&albedo, x - 1, y - 1, x + 2, y + 2);
        let want = [0, 1, 2].map(|c| linear_to_srgb8(m.base_color[c]));
        let err = (0..3).map(|c| (got[c] - want[c]).abs()).fold(0f32, f32::max);
        eprintln!("albedo {node} at ({x},{y}): got {got:?}, material base colour {:?} → sRGB {want:?} (max diff {err:.1})", m.base_color);
        if err > 24.0 {
            problems.push(format!("Albedo view: {node} shows {got:?}, its material {material} has base colour {:?} = sRGB {want:?}", m.base_color));
        }
    }

    // Metallic: gold is metallic 1, red plastic 0.
    let metallic = h.render(&scene, &xray(DebugChannel::Metallic), 1).expect("render");
    let at = |img: &RgbaImage, node: &str| {
        let (x, y) = project(&scene, w, h_px, node_position(&scene, node));
        mean_rgb(img, x - 1, y - 1, x + 2, y + 2)[0]
    };
    let (mg, mr) = (at(&metallic, "gold_sphere"), at(&metallic, "red_sphere"));
    eprintln!("metallic: gold {mg:.1}, red {mr:.1}");
    if !(mg > 250.0 && mr < 5.0) {
        problems.push(format!("Metallic view: gold sphere {mg:.1} (want 255), red sphere {mr:.1} (want 0)"));
    }

    // Emissive: only the glow box emits; it is orange (R > G > B), everything else black.
    let emissive = h.render(&scene, &xray(DebugChannel::Emissive), 1).expect("render");
    let (gx, gy) = project(&scene, w, h_px, node_position(&scene, "glow_box"));
    let glow = mean_rgb(&emissive, gx - 2, gy - 2, gx + 3, gy + 3);
    let (rx, ry) = project(&scene, w, h_px, node_position(&scene, "red_sphere"));
    let not_glow = mean_rgb(&emissive, rx - 1, ry - 1, rx + 2, ry + 2);
    eprintln!("emissive: glow box {glow:?}, red sphere {not_glow:?}");
    if !(glow[0] > 200.0 && glow[0] >= glow[1] && glow[1] > glow[2] && not_glow.iter().all(|&c| c < 2.0)) {
        problems.push(format!("Emissive view: glow box {glow:?} (want orange), red sphere {not_glow:?} (want black)"));
    }

    for (name, img) in [("normal", &normal), ("depth", &depth), ("albedo", &albedo), ("metallic", &metallic), ("emissive", &emissive)] {
        img.save(common::out_dir().join(format!("semantics_{name}.png"))).expect("save");
    }
    finish(h, &gpu);
    eprintln!("demo_xray_semantics: {:?}", t.elapsed());
    assert!(problems.is_empty(), "{} xray property violation(s) (images in target/test-out/semantics_*.png):\n{}", problems.len(), problems.join("\n"));
}

#[test]
fn gltf_samples() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let t = Instant::now();
    let dir = assets.join("gltf_samples");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("gltf_samples")
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(!names.is_empty(), "no models in {}", dir.display());
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, 128, 128).expect("headless");
    let mut results: Vec<Result<FlipStats, String>> = Vec::new();
    let mut rendered = 0;
    for name in &names {
        let path = dir.join(name).join("glTF").join(format!("{name}.gltf"));
        if !path.exists() {
            eprintln!("notice: {name} has no glTF/{name}.gltf; skipped");
            continue;
        }
        let tm = Instant::now();
        let mut scene = voxen::scene::load_scene_blocking(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        scene.add_default_lighting_and_camera();
        h.finish().expect("finish");
        h.renderer.set_scene(&scene, &s).unwrap_or_else(|e| panic!("{name}: upload: {e}"));
        let img = h.render(&scene, &s, 1).unwrap_or_else(|e| panic!("{name}: render: {e}"));
        let golden_name = format!("gltf_{name}");
        assert_has_content(&golden_name, &img);
        results.push(golden::check(&golden_name, &img, GLTF_MAX_FLIP));
        rendered += 1;
        eprintln!("{golden_name}: {:?}", tm.elapsed());
    }
    assert!(rendered > 0, "no glTF sample rendered");
    golden::assert_all(&results);
    finish(h, &gpu);
    eprintln!("gltf_samples ({rendered} models): {:?}", t.elapsed());
}

/// Eye and target inside Sponza's atrium (bounds x −17.4..17.4, y −0.9..15.7, z −7.8..7.8; the
/// atrium runs along X): standing at the east end, 1 m above the floor, looking west and slightly
/// up so both colonnades and the upper arches are in view.
pub const SPONZA_EYE: DVec3 = DVec3::new(10.5, 1.1, 0.0);
pub const SPONZA_TARGET: DVec3 = DVec3::new(0.0, 3.1, 0.0);

#[test]
fn sponza_atrium() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let t = Instant::now();
    let path = assets.join("sponza_dabrovic_obj/sponza.obj");
    let mut scene = voxen::scene::load_scene_blocking(&path).expect("sponza loads");
    let load = t.elapsed();
    scene.add_default_lighting_and_camera();
    let near = 0.05;
    let mut cam = Camera::look_at("atrium", SPONZA_EYE, SPONZA_TARGET, 60f32.to_radians());
    cam.projection = voxen::scene::Projection::Perspective { fov_y: 60f32.to_radians(), near };
    scene.cameras = vec![cam];
    scene.active_camera = 0;
    scene.main_camera = 0;
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let img = h.render(&scene, &s, 1).expect("render");
    assert_has_content("sponza_atrium", &img);
    golden::assert_golden("sponza_atrium", &img, SPONZA_MAX_FLIP);
    finish(h, &gpu);
    eprintln!("sponza_atrium: load {load:?}, total {:?}", t.elapsed());
}

/// `LightingSettings::enabled = false` is documented as "albedo + emissive, unlit": a pure red
/// quad with no lights and tone mapping off must come out pure red.
#[test]
fn lighting_disabled_is_unlit() {
    let Some(gpu) = common::gpu() else { return };
    let t = Instant::now();
    let mut scene = Scene::new("unlit");
    let mut m = voxen::scene::Material { name: "red".into(), base_color: [1.0, 0.0, 0.0, 1.0], metallic: 0.0, ..Default::default() };
    m.derive_blinn_phong();
    scene.materials = vec![m];
    let mut q = voxen::scene::primitives::quad(20.0, 20.0);
    q.material = 0;
    scene.meshes = vec![q];
    scene.nodes = vec![voxen::scene::Node::new("q", glam::DAffine3::from_translation(DVec3::new(0.0, 0.0, -5.0))).with_meshes(vec![0])];
    scene.models = vec![voxen::scene::Model::new("m", vec![0])];
    scene.cameras = vec![Camera::look_at("main", DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0), 60f32.to_radians())];
    let mut s = RenderSettings::default();
    s.lighting.enabled = false;
    s.tonemap.enabled = false;
    let mut h = Headless::new(&gpu, 32, 32).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let img = h.render(&scene, &s, 1).expect("render");
    img.save(common::out_dir().join("unlit_red_quad.png")).expect("save");
    let c = mean_rgb(&img, 12, 12, 20, 20);
    finish(h, &gpu);
    eprintln!("lighting_disabled_is_unlit: centre {c:?}, {:?}", t.elapsed());
    assert!(c[0] > 250.0 && c[1] < 3.0 && c[2] < 3.0, "lighting off, albedo (1,0,0), tonemap off: got {c:?}, want (255, 0, 0)");
}

/// A white sun must not wash out a textured glTF material: the lit Avocado keeps at least half
/// of its albedo's green-over-blue chroma (averaged over the object's pixels).
#[test]
fn gltf_avocado_keeps_its_colour_when_lit() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let t = Instant::now();
    let mut scene = voxen::scene::load_scene_blocking(&assets.join("gltf_samples/Avocado/glTF/Avocado.gltf")).expect("loads");
    scene.add_default_lighting_and_camera();
    let mut h = Headless::new(&gpu, 128, 128).expect("headless");
    h.renderer.set_scene(&scene, &RenderSettings::default()).expect("upload");
    let lit = h.render(&scene, &RenderSettings::default(), 1).expect("render");
    let albedo = h.render(&scene, &xray(DebugChannel::Albedo), 1).expect("render");
    let depth = h.render(&scene, &xray(DebugChannel::Depth), 1).expect("render");
    let mut sums = [[0f64; 3]; 2];
    let mut n = 0f64;
    for ((l, a), d) in lit.pixels().zip(albedo.pixels()).zip(depth.pixels()) {
        if d[0] == 0 {
            continue; // background
        }
        for c in 0..3 {
            sums[0][c] += l[c] as f64;
            sums[1][c] += a[c] as f64;
        }
        n += 1.0;
    }
    assert!(n > 500.0, "Avocado covers only {n} pixels");
    let [lit_mean, alb_mean] = sums.map(|s| s.map(|v| v / n));
    let (lit_chroma, alb_chroma) = (lit_mean[1] - lit_mean[2], alb_mean[1] - alb_mean[2]);
    lit.save(common::out_dir().join("avocado_lit.png")).expect("save");
    albedo.save(common::out_dir().join("avocado_albedo.png")).expect("save");
    let specular = h.render(&scene, &xray(DebugChannel::Specular), 1).expect("render");
    let shininess = h.render(&scene, &xray(DebugChannel::Shininess), 1).expect("render");
    let (sx, sy) = (64, 64);
    let (spec, shin) = (specular.get_pixel(sx, sy)[0], shininess.get_pixel(sx, sy)[0]);
    finish(h, &gpu);
    eprintln!(
        "avocado over {n} px: albedo mean {alb_mean:.1?} (G−B {alb_chroma:.1}), lit mean {lit_mean:.1?} (G−B {lit_chroma:.1}); centre specular {spec}/255, shininess {shin}/255; {:?}",
        t.elapsed()
    );
    let m = &scene.materials[0];
    assert!(
        alb_chroma > 20.0 && lit_chroma >= 0.5 * alb_chroma,
        "lit Avocado is washed out: mean {lit_mean:.1?} (G−B {lit_chroma:.1}) vs albedo {alb_mean:.1?} (G−B {alb_chroma:.1}); material '{}' metallic {} roughness {} → Blinn-Phong specular {:?} shininess {} (xray specular {spec}/255 at the centre)",
        m.name, m.metallic, m.roughness, m.specular, m.shininess
    );
}

/// The comparison itself (no GPU): identical images give 0, different ones a large error, and a
/// missing reference fails with instructions.
#[test]
fn flip_harness_discriminates() {
    if golden::blessing() {
        return;
    }
    let open = |n: &str| image::open(golden::reference_path(n)).map(|i| i.into_rgb8());
    let (Ok(a), Ok(b)) = (open("demo_final"), open("demo_xray_albedo")) else {
        eprintln!("notice: references missing; bless first");
        return;
    };
    let (same, _) = golden::flip(&a, &a);
    let (diff, _) = golden::flip(&a, &b);
    eprintln!("self: {same}; final vs albedo: {diff}");
    assert!(same.mean < 1e-6 && same.max < 1e-4, "{same:?}");
    assert!(diff.mean > 0.1, "{diff}");
    let rgba = image::DynamicImage::ImageRgb8(a).into_rgba8();
    let err = golden::check("does_not_exist_harness_check", &rgba, 0.02).expect_err("missing reference must fail");
    assert!(err.contains("VOXEN_BLESS=1"), "{err}");
    let _ = std::fs::remove_file(common::out_dir().join("does_not_exist_harness_check.actual.png"));
}

/// No GPU: erasing a small feature (the sun disc of post_sky_sun, ~0.2% of the pixels) barely
/// moves the mean FLIP, so a mean-only check would pass; the p99/max bounds fail it.
#[test]
fn golden_tolerance_catches_a_vanished_small_feature() {
    let Ok(sun) = image::open(golden::reference_path("post_sky_sun")).map(|i| i.into_rgb8()) else {
        panic!("tests/golden/post_sky_sun.png missing");
    };
    let lum = |p: &image::Rgb<u8>| 0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32;
    let hot: Vec<(u32, u32)> = sun.enumerate_pixels().filter(|(_, _, p)| lum(p) > 245.0).map(|(x, y, _)| (x, y)).collect();
    assert!(!hot.is_empty() && hot.len() < 100, "{} sun pixels", hot.len());
    let (cx, cy) = (hot[0].0, hot[0].1);
    let sky = *sun.get_pixel(cx.saturating_sub(12), cy);
    let mut erased = sun.clone();
    for &(x, y) in &hot {
        erased.put_pixel(x, y, sky);
    }
    let (s, _) = golden::flip(&sun, &erased);
    eprintln!("sun erased ({} px): {s}", hot.len());
    let tol = golden::Tolerance::mean(0.02);
    assert!(s.mean < tol.mean, "the mean alone would catch it: {s}");
    assert!(tol.exceeded_by(&s), "the default tolerance ({tol}) must reject a missing sun disc: {s}");
    let (same, _) = golden::flip(&sun, &sun);
    assert!(!tol.exceeded_by(&same), "{same}");
}
