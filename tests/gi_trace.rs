//! GI tracing off the lighting pass (issue #12, `passes::gi_trace`): half-resolution tracing
//! with the depth- and normal-aware upsample stays close to the full-resolution trace, also at
//! the slab's depth edge; temporal accumulation converges with a still camera, steadies
//! sub-voxel camera steps and leaves no ghost after a camera jump; the `gi_voxels` xray shows
//! the radiance volume's voxels at a chosen mip; the passes and images are the ones the
//! settings ask for.
mod common;
use common::gi_scenes::{lum, mean, overhang};
use common::golden::flip_pair;
use glam::DVec3;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::{Camera, Scene};
use voxen::settings::{DebugChannel, GiMode, RenderSettings, ToneOperator, View};

const SIZE: (u32, u32) = (160, 90);
const EYE: DVec3 = common::gi_scenes::OVERHANG_EYE;

/// Stated bounds (lavapipe, llvmpipe; each test prints its figures).
/// Half resolution against the full trace, gi channel: FLIP mean and p99; the control (the full
/// trace against black) is at least CONTROL_RATIO times the mean.
const HALF_FLIP_MEAN: f32 = 0.05;
const HALF_FLIP_P99: f32 = 0.3;
const CONTROL_RATIO: f32 = 4.0;
/// Mean absolute gi-channel difference at the slab's depth edge (pixels whose 3x3 depth range
/// spans a large jump) over the gi channel's mean there.
const HALF_EDGE_ERR: f32 = 0.25;
/// Temporal: with a still camera (measured: fresh traces 2.3e-4, accumulated 5.0e-5, so 0.21),
/// the accumulated frames change by under this fraction of what
/// fresh traces of the turned cones change by (weight 0.1: about 0.1 / sqrt 2 when it works; a
/// history that is not used changes like fresh traces).
const CONVERGED_RATIO: f32 = 0.5;
/// Temporal, camera steps of 1/10 voxel: mean per-pixel change over the mean (as tests/gi.rs,
/// whose fixed-cone bound is 0.04).
const TEMPORAL_FLICKER_PIXEL: f32 = 0.04;
/// After a camera jump, the first accumulated frame against the fixed-cone trace there: mean
/// absolute difference over the mean, below this and below GHOST_CONTROL times the difference
/// between the old view's image and the new one (what a kept history would show).
const GHOST_ERR: f32 = 0.2;
const GHOST_CONTROL: f32 = 0.5;

/// Mean absolute difference of `a` and `b` over the mean of `a`, where `mask` holds.
fn rel_diff(a: &[f32], b: &[f32], mask: &[bool]) -> f32 {
    let (mut d, mut s, mut n) = (0f64, 0f64, 0usize);
    for ((x, y), m) in a.iter().zip(b).zip(mask) {
        if *m {
            d += (x - y).abs() as f64;
            s += *x as f64;
            n += 1;
        }
    }
    if n == 0 {
        return 0.0;
    }
    (d / s.max(1e-9)) as f32
}

/// The gi channel, linear, no screen-space effects; anisotropic mips (tests/gi.rs's figures).
fn settings(half_res: bool, temporal: bool) -> RenderSettings {
    let mut s = RenderSettings { view: View::Xray(DebugChannel::Gi), ..Default::default() };
    s.tonemap.operator = ToneOperator::None;
    s.fxaa.enabled = false;
    s.ssao.enabled = false;
    s.gi.mode = GiMode::Vct;
    s.gi.resolution = 64;
    s.gi.mips = voxen::settings::GiMips::Anisotropic;
    s.gi.half_res = half_res;
    s.gi.temporal = temporal;
    s
}

fn moved(base: &Scene, eye: DVec3) -> Scene {
    let mut s = base.clone();
    s.cameras = vec![Camera::look_at("main", eye, DVec3::new(0.0, 0.3, 0.0), 60f32.to_radians())];
    s
}

fn live_passes(h: &Headless) -> Vec<PassId> {
    h.renderer.last_graph().expect("graph report").passes.iter().filter(|p| p.live).map(|p| p.id).collect()
}

fn resource_extent(h: &Headless, name: &str) -> Option<[u32; 3]> {
    h.renderer.last_graph().expect("graph report").resources.iter().find(|r| r.name == name && r.slot.is_some()).and_then(|r| r.extent)
}

/// Pixels next to a depth jump: the depth xray's value (log-scaled view distance, monotonic)
/// differs by more than 5 % within the 3x3 neighbourhood, where a smooth surface changes by
/// well under 1 % per pixel; the background (0) is left out.
fn depth_edges(depth: &[f32], w: usize, h: usize) -> Vec<bool> {
    let mut out = vec![false; depth.len()];
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let c = depth[y * w + x];
            if c <= 1e-4 {
                continue;
            }
            let (mut lo, mut hi) = (c, c);
            for dy in 0..3 {
                for dx in 0..3 {
                    let v = depth[(y + dy - 1) * w + x + dx - 1];
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            out[y * w + x] = lo > 1e-4 && hi > 1.05 * lo;
        }
    }
    out
}

#[test]
fn half_resolution_trace_upsamples_close_to_the_full_trace_and_respects_depth_edges() {
    let Some(gpu) = common::gpu() else { return };
    let scene = overhang(EYE);
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &settings(false, false)).expect("upload");
    h.renderer.capture_graph(true);
    let full = h.render(&scene, &settings(false, false), 1).expect("render");
    assert_eq!(resource_extent(&h, "gi.trace"), Some([SIZE.0, SIZE.1, 1]), "full-resolution trace");
    let half = h.render(&scene, &settings(true, false), 1).expect("render");
    assert_eq!(resource_extent(&h, "gi.trace"), Some([SIZE.0 / 2, SIZE.1 / 2, 1]), "half-resolution trace");
    let passes = live_passes(&h);
    assert!(passes.contains(&PassId::GiTrace) && !passes.contains(&PassId::GiTemporal), "{passes:?}");
    let black = h.render(&scene, &RenderSettings { gi: voxen::settings::GiSettings { mode: GiMode::Off, ..settings(false, false).gi }, ..settings(false, false) }, 1).expect("render");
    let depth = lum(&h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Depth), ..settings(false, false) }, 1).expect("render"));
    h.finish().expect("finish");
    let s = flip_pair("gi_half_res", &full, &half);
    let control = flip_pair("gi_half_res_control", &full, &black);
    let edges = depth_edges(&depth, SIZE.0 as usize, SIZE.1 as usize);
    let n_edges = edges.iter().filter(|&&e| e).count();
    let (lf, lh) = (lum(&full), lum(&half));
    let edge_err = rel_diff(&lf, &lh, &edges);
    let all_err = rel_diff(&lf, &lh, &vec![true; lf.len()]);
    eprintln!(
        "half vs full: FLIP mean {:.4} p99 {:.4} max {:.4} (control vs black: mean {:.4}); relative error: all pixels {all_err:.4}, {n_edges} depth-edge pixels {edge_err:.4}",
        s.mean, s.p99, s.max, control.mean
    );
    assert!(n_edges > 50, "too few depth-edge pixels to judge the upsample: {n_edges}");
    assert!(control.mean > CONTROL_RATIO * s.mean, "the gi channel barely differs from black: {} vs {}", control.mean, s.mean);
    assert!(s.mean < HALF_FLIP_MEAN && s.p99 < HALF_FLIP_P99, "half-resolution GI: FLIP mean {} p99 {}", s.mean, s.p99);
    assert!(edge_err < HALF_EDGE_ERR, "the upsample bleeds across depth edges: {edge_err}");
    common::assert_clean(&gpu);
}

#[test]
fn temporal_accumulation_converges_steadies_camera_steps_and_leaves_no_ghost() {
    let Some(gpu) = common::gpu() else { return };
    let base = overhang(EYE);
    let s = settings(false, true);
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&base, &s).expect("upload");
    h.renderer.capture_graph(true);
    let change = |a: &[f32], b: &[f32]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f32>() / a.len() as f32;
    // A still camera: the turned cones differ per frame. Without a history (weight 1 for the
    // current frame) each frame is a fresh trace; with one, a frame moves the average by only
    // the weight times its difference from it.
    let mean_change = |h: &mut Headless, s: &RenderSettings| {
        let frames: Vec<Vec<f32>> = (0..8).map(|_| lum(&h.render(&base, s, 1).expect("render"))).collect();
        frames.windows(2).skip(3).map(|w| change(&w[0], &w[1])).sum::<f32>() / 4.0
    };
    let fresh = mean_change(&mut h, &RenderSettings { gi: voxen::settings::GiSettings { temporal_blend: 1.0, ..s.gi }, ..s });
    let (first, last) = (fresh, mean_change(&mut h, &s));
    let passes = live_passes(&h);
    assert!(passes.contains(&PassId::GiTrace) && passes.contains(&PassId::GiTemporal), "{passes:?}");
    // Sub-voxel camera steps (1/10 voxel), accumulated.
    let voxel = 8.4 / 64.0;
    let mut steps = Vec::new();
    for k in 0..6 {
        steps.push(lum(&h.render(&moved(&base, EYE + DVec3::new(0.1 * voxel, 0.05 * voxel, 0.0) * k as f64), &s, 1).expect("render")));
    }
    let m = mean(&steps[0]);
    let flicker = steps.windows(2).map(|w| change(&w[0], &w[1]) / m.max(1e-6)).fold(0f32, f32::max);
    // A jump to another view: the first accumulated frame there against the fixed-cone trace.
    let far = moved(&base, DVec3::new(-3.5, 1.2, 2.0));
    let jumped = lum(&h.render(&far, &s, 1).expect("render"));
    let fixed = lum(&h.render(&far, &settings(false, false), 1).expect("render"));
    h.finish().expect("finish");
    let all = vec![true; fixed.len()];
    let ghost = rel_diff(&fixed, &jumped, &all);
    let old_view = rel_diff(&fixed, &steps[5], &all);
    eprintln!("temporal: still camera, mean frame-to-frame change without history {first:.6}, accumulated {last:.6}; camera steps worst per-pixel change / mean {flicker:.4}; after a jump vs fixed cones {ghost:.4} (the old view's image: {old_view:.4})");
    assert!(first > 5e-5, "the turned cones change nothing between frames: {first}");
    assert!(last < CONVERGED_RATIO * first, "the history does not accumulate: frame-to-frame change {last}, without history {first}");
    assert!(flicker < TEMPORAL_FLICKER_PIXEL, "accumulated GI flickers under sub-voxel camera steps: {flicker}");
    assert!(ghost < GHOST_ERR && ghost < GHOST_CONTROL * old_view, "the old view ghosts after a camera jump: {ghost} (old view {old_view})");
    common::assert_clean(&gpu);
}

/// The `gi_voxels` xray: the radiance volume's voxels cover the scene's surfaces and nothing far
/// from them, carry the injected light (the floor in the slab's shadow is darker than the sunlit
/// floor, unlike the albedo), and a coarser mip is blockier; both ways of reading the mips work.
#[test]
fn radiance_voxel_view_shows_the_injected_light_at_the_chosen_mip() {
    let Some(gpu) = common::gpu() else { return };
    let scene = overhang(EYE);
    let base = settings(false, false);
    let voxels = |mip: u32, mips: voxen::settings::GiMips| RenderSettings {
        view: View::Xray(DebugChannel::GiVoxels),
        debug: voxen::settings::DebugSettings { gi_mip: mip, ..base.debug },
        gi: voxen::settings::GiSettings { mips, ..base.gi },
        ..base
    };
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &base).expect("upload");
    h.renderer.capture_graph(true);
    let aniso = voxen::settings::GiMips::Anisotropic;
    let img0 = h.render(&scene, &voxels(0, aniso), 1).expect("render");
    let _ = img0.save(common::out_dir().join("gi_voxels_mip0.png"));
    let v0 = lum(&img0);
    assert!(live_passes(&h).contains(&PassId::GiVoxelView), "the view's pass");
    let v2 = lum(&h.render(&scene, &voxels(2, aniso), 1).expect("render"));
    let iso1 = lum(&h.render(&scene, &voxels(1, voxen::settings::GiMips::Isotropic), 1).expect("render"));
    let plain = RenderSettings { gi: voxen::settings::GiSettings { mode: GiMode::Off, ..base.gi }, view: View::Final, ..base };
    let lit = lum(&h.render(&scene, &plain, 1).expect("render"));
    assert!(!live_passes(&h).contains(&PassId::GiVoxelView), "no view pass in the final view");
    let albedo = lum(&h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Albedo), ..plain }, 1).expect("render"));
    h.finish().expect("finish");
    let surface: Vec<bool> = albedo.iter().map(|&a| a > 0.01).collect();
    let frac = |img: &[f32], mask: &[bool], want: bool| {
        let n = mask.iter().filter(|&&m| m).count().max(1);
        img.iter().zip(mask).filter(|(v, &m)| m && ((**v > 1e-3) == want)).count() as f32 / n as f32
    };
    let sky: Vec<bool> = surface.iter().map(|s| !s).collect();
    let shadow: Vec<bool> = lit.iter().zip(&surface).map(|(&l, &s)| s && l < 0.04).collect();
    let sunny: Vec<bool> = lit.iter().zip(&surface).map(|(&l, &s)| s && l > 0.2).collect();
    // Voxels in full shadow hold no light (black but opaque): coverage is judged on the sunlit ones.
    let (covered, sky_black) = (frac(&v0, &sunny, true), frac(&v0, &sky, false));
    let mean_in = |img: &[f32], m: &[bool]| img.iter().zip(m).filter(|(_, &k)| k).map(|(v, _)| *v as f64).sum::<f64>() as f32 / m.iter().filter(|&&k| k).count().max(1) as f32;
    let (dark, bright) = (mean_in(&v0, &shadow), mean_in(&v0, &sunny));
    let blocky = v0.iter().zip(&v2).filter(|(a, b)| (*a - *b).abs() > 0.02).count();
    eprintln!(
        "gi_voxels: mip 0 covers {covered:.3} of the sunlit surface pixels, {sky_black:.3} of the sky is black; radiance in the slab's shadow {dark:.4}, sunlit {bright:.4}; mip 2 differs on {blocky} pixels; isotropic mip 1 covers {:.3}",
        frac(&iso1, &sunny, true)
    );
    assert!(covered > 0.9 && sky_black > 0.6, "the voxels do not sit on the surfaces: {covered} {sky_black}");
    assert!(bright > 2.0 * dark.max(1e-4), "the voxels do not carry the injected light: shadow {dark}, sun {bright}");
    assert!(blocky > 200 && frac(&v2, &sunny, true) > 0.9, "mip 2 is not a coarser view of the same voxels: {blocky}");
    assert!(frac(&iso1, &sunny, true) > 0.9, "the isotropic mips' view is empty");
    common::assert_clean(&gpu);
}

/// The sun's injected light shadowed by its static shadow map (`gi.shadow_map`, the default
/// when the sun casts shadows) instead of the occupancy march: the floor voxels in the slab's
/// shadow stay dark as with the march, the sunlit ones bright, and the two differ (the map
/// follows the meshes, the march the voxels).
#[test]
fn injection_shadows_from_the_shadow_map_agree_with_the_march() {
    let Some(gpu) = common::gpu() else { return };
    let mut scene = overhang(EYE);
    scene.lights[0].casts_shadow = true;
    let base = settings(false, false);
    let voxels = |map: bool| RenderSettings { view: View::Xray(DebugChannel::GiVoxels), gi: voxen::settings::GiSettings { shadow_map: map, ..base.gi }, ..base };
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &base).expect("upload");
    let with_map = lum(&h.render(&scene, &voxels(true), 1).expect("render"));
    let (_, injections) = h.renderer.gi_counts();
    let march = lum(&h.render(&scene, &voxels(false), 1).expect("render"));
    assert_eq!(h.renderer.gi_counts().1, injections + 1, "switching the shadows re-injects");
    let plain = RenderSettings { gi: voxen::settings::GiSettings { mode: GiMode::Off, ..base.gi }, view: View::Final, ..base };
    let lit = lum(&h.render(&scene, &plain, 1).expect("render"));
    let albedo = lum(&h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Albedo), ..plain }, 1).expect("render"));
    h.finish().expect("finish");
    let shadow: Vec<bool> = lit.iter().zip(&albedo).map(|(&l, &a)| a > 0.01 && l < 0.04).collect();
    let sunny: Vec<bool> = lit.iter().zip(&albedo).map(|(&l, &a)| a > 0.01 && l > 0.2).collect();
    let mean_in = |img: &[f32], m: &[bool]| img.iter().zip(m).filter(|(_, &k)| k).map(|(v, _)| *v as f64).sum::<f64>() as f32 / m.iter().filter(|&&k| k).count().max(1) as f32;
    let (map_dark, map_bright) = (mean_in(&with_map, &shadow), mean_in(&with_map, &sunny));
    let (march_dark, march_bright) = (mean_in(&march, &shadow), mean_in(&march, &sunny));
    let differ = with_map.iter().zip(&march).filter(|(a, b)| (*a - *b).abs() > 0.01).count();
    eprintln!("injection shadows: map: shadow {map_dark:.4} sun {map_bright:.4}; march: shadow {march_dark:.4} sun {march_bright:.4}; {differ} pixels differ");
    assert!(map_bright > 2.0 * map_dark.max(1e-4), "the shadow map does not shadow the injection: {map_dark} vs {map_bright}");
    assert!((map_dark - march_dark).abs() < 0.5 * march_bright, "the map and the march disagree in the slab's shadow: {map_dark} vs {march_dark}");
    assert!(differ > 0, "the shadow-map variant changed nothing");
    common::assert_clean(&gpu);
}
