//! TAA (passes::taa, Halton jitter in render::extract): on a high-contrast edge scene it comes
//! closer to a 4x4 supersampled render than no anti-aliasing; a static camera is stable from
//! frame to frame; a moved object leaves no ghost where it was (history rejection), and the
//! test sees a ghost when rejection is switched off. Unlit white cubes on a black wall.
mod common;
use glam::{DAffine3, DQuat, DVec3};
use image::RgbaImage;
use voxen::render::headless::Headless;
use voxen::scene::material::Material;
use voxen::scene::model::{Model, Node};
use voxen::scene::{primitives, Camera, Scene};
use voxen::settings::{AaMode, DebugChannel, RenderSettings, View};

const W: u32 = 96;
const H: u32 = 96;
/// Stated bounds (measured on lavapipe, 96x96, 32 frames, 16 jitter points; see DESIGN-NOTES
/// "TAA"): over the edge pixels, TAA's FLIP mean / p99 against the 4x4 supersampled render are
/// at most these fractions of no-AA's (measured 0.77 and 0.50).
const TAA_VS_NOAA_MEAN: f32 = 0.85;
const TAA_VS_NOAA_P99: f32 = 0.7;
/// Mean absolute frame-to-frame change (0-255 levels) of a converged static TAA image, and the
/// factor by which it is below the raw jittered frames' change (measured 0.062 vs 0.717: 11x).
const STATIC_MAX_CHANGE: f32 = 0.2;
const STATIC_FACTOR: f32 = 4.0;
/// The region a moved cube uncovered: mean absolute difference (levels) to a render without
/// history (measured 0.04 with clamp + rejection, 0.58 with rejection alone), and the minimum a
/// ghost must show when rejection and clamping are both off (measured 40.8).
const GHOST_MAX: f32 = 2.0;
const GHOST_SEEN: f32 = 20.0;
/// A cube sliding 0.7 pixel a frame: TAA's edge FLIP mean against the supersampled final
/// position with per-object motion vectors over the camera's reprojection alone (measured
/// 0.113 vs 0.191: 0.59, each run from a fresh renderer).
const MOVING_VS_CAMERA_ONLY: f32 = 0.8;

fn material(name: &str, c: f32) -> Material {
    let mut m = Material { name: name.into(), base_color: [c, c, c, 1.0], ..Default::default() };
    m.derive_blinn_phong();
    m
}

/// A black wall at z = -1 filling the view and two white rotated cubes; cube 0 at `x`.
fn scene(x: f64) -> Scene {
    let mut s = Scene::new("taa_edges");
    s.materials = vec![material("black", 0.0), material("white", 1.0)];
    let mut wall = primitives::quad(8.0, 8.0);
    wall.material = 0;
    let mut cube = primitives::cube(0.9);
    cube.material = 1;
    s.meshes = vec![wall, cube];
    let rot = DQuat::from_rotation_z(0.35) * DQuat::from_rotation_y(0.5);
    s.nodes = vec![
        Node::new("wall", DAffine3::from_translation(DVec3::new(-4.0, -4.0, -1.0))).with_meshes(vec![0]),
        Node::new("cube0", DAffine3::from_rotation_translation(rot, DVec3::new(x, 0.2, 0.0))).with_meshes(vec![1]),
        Node::new("cube1", DAffine3::from_rotation_translation(DQuat::from_rotation_z(-0.6), DVec3::new(0.5, -0.55, 0.2))).with_meshes(vec![1]),
    ];
    s.models = vec![Model::new("m", vec![0, 1, 2])];
    s.cameras = vec![Camera::look_at("main", DVec3::new(0.0, 0.0, 3.0), DVec3::ZERO, 50f32.to_radians())];
    s
}

fn settings(aa: AaMode) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.lighting.enabled = false;
    s.shadow.enabled = false;
    s.ssao.enabled = false;
    s.bloom.enabled = false;
    s.sky.enabled = false;
    s.set_aa_mode(aa);
    s
}

fn srgb_to_linear(v: u8) -> f32 {
    voxen::reference::tonemap::srgb_to_linear(v as f32 / 255.0)
}
fn linear_to_srgb(c: f32) -> u8 {
    (voxen::reference::tonemap::linear_to_srgb(c).clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// Box-filters `img` by `k` in linear light.
fn downsample(img: &RgbaImage, k: u32) -> RgbaImage {
    RgbaImage::from_fn(img.width() / k, img.height() / k, |x, y| {
        let mut acc = [0f32; 3];
        for dy in 0..k {
            for dx in 0..k {
                let p = img.get_pixel(x * k + dx, y * k + dy);
                for c in 0..3 {
                    acc[c] += srgb_to_linear(p[c]);
                }
            }
        }
        let n = (k * k) as f32;
        image::Rgba([linear_to_srgb(acc[0] / n), linear_to_srgb(acc[1] / n), linear_to_srgb(acc[2] / n), 255])
    })
}

/// Pixels whose 3x3 neighbourhood in `img` spans more than 16 levels (edges).
fn edge_mask(img: &RgbaImage) -> Vec<bool> {
    let (w, h) = (img.width() as i32, img.height() as i32);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let c = img.get_pixel(x as u32, y as u32);
            (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    let (u, v) = ((x + dx).clamp(0, w - 1) as u32, (y + dy).clamp(0, h - 1) as u32);
                    let q = img.get_pixel(u, v);
                    (0..3).any(|k| (c[k] as i32 - q[k] as i32).abs() > 16)
                })
            })
        })
        .collect()
}

/// FLIP of `test` against `reference` over `mask`: (mean, p99).
fn masked_flip(reference: &RgbaImage, test: &RgbaImage, mask: &[bool]) -> (f32, f32) {
    let (r, t) = (common::golden::to_rgb(reference), common::golden::to_rgb(test));
    let (w, h) = r.dimensions();
    let err = nv_flip::flip(nv_flip::FlipImageRgb8::with_data(w, h, r.as_raw()), nv_flip::FlipImageRgb8::with_data(w, h, t.as_raw()), nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec();
    let mut v: Vec<f32> = err.iter().zip(mask).filter(|(_, &m)| m).map(|(e, _)| *e).collect();
    v.sort_by(|a, b| a.total_cmp(b));
    let mean = v.iter().sum::<f32>() / v.len() as f32;
    (mean, v[((v.len() - 1) as f32 * 0.99) as usize])
}

fn mean_abs_diff(a: &RgbaImage, b: &RgbaImage, mask: Option<&[bool]>) -> f32 {
    let (mut sum, mut n) = (0.0, 0.0);
    for (i, (p, q)) in a.pixels().zip(b.pixels()).enumerate() {
        if mask.map(|m| m[i]).unwrap_or(true) {
            sum += (0..3).map(|c| (p[c] as f32 - q[c] as f32).abs()).sum::<f32>() / 3.0;
            n += 1.0;
        }
    }
    sum / n
}

#[test]
fn taa_converges_towards_the_supersampled_image_and_is_stable() {
    let Some(gpu) = common::gpu() else { return };
    let sc = scene(-0.5);
    let reference = {
        let mut h = Headless::new(&gpu, W * 4, H * 4).expect("headless 4x");
        h.renderer.set_scene(&sc, &settings(AaMode::Off)).expect("upload");
        let big = h.render(&sc, &settings(AaMode::Off), 1).expect("4x");
        h.finish().expect("finish");
        downsample(&big, 4)
    };
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&sc, &settings(AaMode::Off)).expect("upload");
    let off = h.render(&sc, &settings(AaMode::Off), 1).expect("off");
    let fxaa = h.render(&sc, &settings(AaMode::Fxaa), 1).expect("fxaa");
    let taa_s = settings(AaMode::Taa);
    let taa = h.render(&sc, &taa_s, 32).expect("taa");
    let ref_rgb = common::golden::to_rgb(&reference);
    // The region under test: pixels within one pixel of an edge of the supersampled image
    // (anti-aliasing changes nothing elsewhere; the whole-image statistics are printed too).
    let edge = edge_mask(&reference);
    let n_edge = edge.iter().filter(|&&m| m).count();
    assert!(n_edge > 300, "the scene has only {n_edge} edge pixels");
    let mut stats = Vec::new();
    for (name, img) in [("no AA", &off), ("FXAA", &fxaa), ("TAA (32 frames)", &taa)] {
        let (whole, _) = common::golden::flip(&ref_rgb, &common::golden::to_rgb(img));
        let (mean, p99) = masked_flip(&reference, img, &edge);
        eprintln!("vs 4x4 supersampled ({W}x{H}), {name}: edge pixels ({n_edge}) FLIP mean {mean:.4} p99 {p99:.4}; whole image {whole}");
        stats.push((mean, p99));
    }
    for (name, img) in [("taa_reference_ss4", &reference), ("taa_noaa", &off), ("taa_32", &taa)] {
        img.save(common::out_dir().join(format!("{name}.png"))).ok();
    }
    let ((off_mean, off_p99), (taa_mean, taa_p99)) = (stats[0], stats[2]);
    assert!(taa_mean <= TAA_VS_NOAA_MEAN * off_mean, "TAA is not closer to the supersampled image on the edges: FLIP mean {taa_mean:.4} vs no-AA {off_mean:.4}");
    assert!(taa_p99 <= TAA_VS_NOAA_P99 * off_p99, "TAA edge FLIP p99 {taa_p99:.4} vs no-AA {off_p99:.4}");
    // Static camera: consecutive converged frames barely change (the jitter keeps moving).
    let a = h.render(&sc, &taa_s, 1).expect("a");
    let b = h.render(&sc, &taa_s, 1).expect("b");
    let raw_s = RenderSettings { taa: voxen::settings::TaaSettings { blend: 1.0, ..taa_s.taa }, ..taa_s };
    let ra = h.render(&sc, &raw_s, 1).expect("raw a");
    let rb = h.render(&sc, &raw_s, 1).expect("raw b");
    let (change, raw_change) = (mean_abs_diff(&a, &b, None), mean_abs_diff(&ra, &rb, None));
    eprintln!("static camera: TAA frame-to-frame mean change {change:.3} levels, raw jittered frames {raw_change:.3}");
    assert!(change <= STATIC_MAX_CHANGE, "a static TAA image flickers: {change:.3} levels per frame");
    assert!(change * STATIC_FACTOR <= raw_change, "the history does not stabilise the jitter: {change:.3} vs raw {raw_change:.3}");
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// Renders 12 TAA frames with cube 0 at x = -0.6, moves it to +0.6 and renders one more.
fn moved(h: &mut Headless, s: &RenderSettings) -> RgbaImage {
    let (a, b) = (scene(-0.6), scene(0.6));
    h.render(&a, s, 12).expect("before the move");
    h.render(&b, s, 1).expect("after the move")
}

#[test]
fn a_moved_object_leaves_no_ghost() {
    let Some(gpu) = common::gpu() else { return };
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    let (a, b) = (scene(-0.6), scene(0.6));
    h.renderer.set_scene(&a, &settings(AaMode::Off)).expect("upload");
    let albedo = |h: &mut Headless, sc: &Scene| -> Vec<u8> {
        let img = h.render(sc, &RenderSettings { view: View::Xray(DebugChannel::Albedo), ..settings(AaMode::Off) }, 1).expect("albedo");
        img.pixels().map(|p| p[1]).collect()
    };
    // Pixels the white cube covered before the move and the black wall covers after it, one
    // pixel off the edges (which TAA softens by design).
    let (aa, ab) = (albedo(&mut h, &a), albedo(&mut h, &b));
    let uncovered: Vec<bool> = (0..(W * H) as i32)
        .map(|i| {
            let (x, y) = (i % W as i32, i / W as i32);
            (-1..=1).all(|dy| {
                (-1..=1).all(|dx| {
                    let (u, v) = (x + dx, y + dy);
                    u >= 0 && v >= 0 && u < W as i32 && v < H as i32 && {
                        let k = (v * W as i32 + u) as usize;
                        aa[k] > 128 && ab[k] < 16
                    }
                })
            })
        })
        .collect();
    let n = uncovered.iter().filter(|&&m| m).count();
    assert!(n > 150, "the move uncovers only {n} pixels");
    let no_history = h.render(&b, &settings(AaMode::Off), 1).expect("no history");
    let taa_s = settings(AaMode::Taa);
    let mut results = Vec::new();
    for (name, clamp, reject) in [("clamp+reject", true, true), ("reject only", false, true), ("neither", false, false)] {
        let tol = if reject { taa_s.taa.depth_tolerance } else { 1e6 };
        let s = RenderSettings { taa: voxen::settings::TaaSettings { clamp, depth_tolerance: tol, ..taa_s.taa }, ..taa_s };
        let img = moved(&mut h, &s);
        img.save(common::out_dir().join(format!("taa_moved_{}.png", name.replace(['+', ' '], "_")))).ok();
        let d = mean_abs_diff(&img, &no_history, Some(&uncovered));
        eprintln!("moved cube, {name}: uncovered region ({n} px) differs from the no-history render by {d:.2} levels");
        results.push(d);
    }
    assert!(results[0] <= GHOST_MAX, "ghost with clamping and rejection: {:.2} levels", results[0]);
    assert!(results[1] <= GHOST_MAX, "disocclusion rejection alone leaves a ghost: {:.2} levels", results[1]);
    assert!(results[2] >= GHOST_SEEN, "without rejection or clamping the test must see the ghost: {:.2} levels", results[2]);
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// The 4x4 supersampled render of `sc` (box-filtered to W x H).
fn supersampled(gpu: &voxen::vk::Gpu, sc: &Scene) -> RgbaImage {
    let mut h = Headless::new(gpu, W * 4, H * 4).expect("headless 4x");
    h.renderer.set_scene(sc, &settings(AaMode::Off)).expect("upload");
    let big = h.render(sc, &settings(AaMode::Off), 1).expect("4x");
    h.finish().expect("finish");
    downsample(&big, 4)
}

/// Per-object motion vectors: cube 0 slides 0.7 pixel a frame for 32 TAA frames. Its
/// history follows it (the G-buffer's motion target), so over the moving cube's edge pixels
/// TAA is closer to the supersampled image at the final position than with the camera's
/// reprojection alone, where the edges trail behind the cube (FLIP mean at most
/// MOVING_VS_CAMERA_ONLY of it; no AA is printed beside: a moving edge under TAA is still
/// softer than the aliased one at this size).
#[test]
fn a_moving_object_keeps_anti_aliased_edges_through_its_motion_vectors() {
    let Some(gpu) = common::gpu() else { return };
    let x = |k: u32| -0.6 + 0.02 * k as f64;
    let last = scene(x(32));
    let reference = supersampled(&gpu, &last);
    let without = supersampled(&gpu, &scene(100.0));
    let (edge, static_edge) = (edge_mask(&reference), edge_mask(&without));
    let mask: Vec<bool> = edge.iter().zip(&static_edge).map(|(&e, &s)| e && !s).collect();
    let n = mask.iter().filter(|&&m| m).count();
    assert!(n > 100, "the moving cube has only {n} edge pixels");
    // Each run from a fresh renderer (no history).
    let slide = |aa: AaMode, motion_vectors: bool| {
        let s = settings(aa);
        let s = RenderSettings { taa: voxen::settings::TaaSettings { motion_vectors, ..s.taa }, ..s };
        let mut h = Headless::new(&gpu, W, H).expect("headless");
        h.renderer.set_scene(&last, &s).expect("upload");
        let mut img = None;
        for k in 0..=32 {
            img = Some(h.render(&scene(x(k)), &s, 1).expect("frame"));
        }
        h.finish().expect("finish");
        img.expect("frames")
    };
    let (off, taa, camera_only) = (slide(AaMode::Off, true), slide(AaMode::Taa, true), slide(AaMode::Taa, false));
    for (name, img) in [("taa_moving", &taa), ("taa_moving_camera_only", &camera_only), ("taa_moving_reference", &reference)] {
        img.save(common::out_dir().join(format!("{name}.png"))).ok();
    }
    let flip = |img: &RgbaImage| masked_flip(&reference, img, &mask);
    let ((off_mean, off_p99), (taa_mean, taa_p99), (cam_mean, cam_p99)) = (flip(&off), flip(&taa), flip(&camera_only));
    eprintln!("moving cube ({n} edge px): FLIP mean / p99 against the supersampled final position: no AA {off_mean:.4} / {off_p99:.4}, TAA {taa_mean:.4} / {taa_p99:.4}, TAA with the camera's motion only {cam_mean:.4} / {cam_p99:.4}");
    assert!(taa_mean <= MOVING_VS_CAMERA_ONLY * cam_mean, "motion vectors do not help the moving cube's edges: FLIP mean {taa_mean:.4} against {cam_mean:.4} with the camera's motion only");
    common::assert_clean(&gpu);
}
