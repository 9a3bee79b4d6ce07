//! GI clipmaps (issue #12, `GiLayout::Clipmap`): camera-centred levels light a scene as the
//! bounded volume does (against the reference renderer's indirect light); a camera move scrolls
//! the levels, voxelizing only the slabs that came in, and ends as a fresh clipmap would; steps
//! across a scroll do not flicker; the streamed terrain is in the clipmap.
mod common;
use common::gi_scenes::{lum, mean, mean_where, overhang, OVERHANG_EYE};
use glam::DVec3;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::{Camera, Scene};
use voxen::settings::{DebugChannel, GiLayout, GiMips, GiMode, RenderSettings, ToneOperator, View};

const SIZE: (u32, u32) = (160, 90);

/// Stated bounds, measured on lavapipe (llvmpipe, LLVM 15; each test's eprintln prints them).
/// (a) Overhang scene, shadowed floor: the clipmap's `gi` mean there at least CLIP_GI_MIN, and
/// its indirect error against the reference (mean absolute error over the reference's mean) at
/// most CLIP_ERROR_OVER_BOUNDED times the bounded volume's (measured: gi 0.0426 against the
/// bounded 0.0345, error 2.20 against 1.51, 4.68 before a cone started from the voxel size of
/// the level holding its surface).
const CLIP_GI_MIN: f32 = 0.01;
const CLIP_ERROR_OVER_BOUNDED: f32 = 1.6;
/// (b) Pixels of the `gi` image (of 14,400) that may differ by more than 2 levels between a
/// scrolled clipmap and a fresh one at the same place.
/// Measured 0 (with the slab copies overwriting the kept voxels: 5,451).
const SCROLLED_PIXELS_MAX: usize = 5;
/// (c) Consecutive frames of camera steps of a quarter of the finest voxel across a scroll:
/// the largest change of the `gi` image mean (relative; measured 0.0032, 0.21 while the slab
/// copies overwrote the kept voxels).
const SCROLL_FLICKER_MEAN: f32 = 0.015;
/// (d) Terrain alone: the `gi` image mean over the terrain.
const TERRAIN_GI_MIN: f32 = 0.002; // measured 0.0064

/// Linear output, no screen-space effects; 4 levels of 32^3, the finest voxel 1/8: levels of
/// 4, 8, 16 and 32 units around the camera (the overhang's floor is 8 wide).
fn settings(layout: GiLayout) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.tonemap.operator = ToneOperator::None;
    s.fxaa.enabled = false;
    s.ssao.enabled = false;
    s.gi.mode = GiMode::Vct;
    s.gi.layout = layout;
    s.gi.mips = GiMips::Isotropic;
    s.gi.resolution = if layout == GiLayout::Clipmap { 32 } else { 64 };
    s.gi.clip_levels = 4;
    s.gi.clip_voxel = 0.125;
    s
}

fn gi_view(s: RenderSettings) -> RenderSettings {
    RenderSettings { view: View::Xray(DebugChannel::Gi), ..s }
}

fn at(eye: DVec3) -> Scene {
    let mut scene = overhang(eye);
    scene.cameras = vec![Camera::look_at("main", eye, DVec3::new(0.0, 0.3, 0.0), 60f32.to_radians())];
    scene
}

fn live_passes(h: &Headless) -> Vec<PassId> {
    h.renderer.last_graph().expect("graph report").passes.iter().filter(|p| p.live).map(|p| p.id).collect()
}

#[test]
fn clipmap_gi_lights_the_shadow_as_the_bounded_volume_does() {
    let Some(gpu) = common::gpu() else { return };
    let scene = at(OVERHANG_EYE);
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &settings(GiLayout::Bounded)).expect("upload");
    let off = lum(&h.render(&scene, &RenderSettings { gi: Default::default(), ..settings(GiLayout::Bounded) }, 1).expect("render"));
    let albedo = lum(&h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Albedo), gi: Default::default(), ..settings(GiLayout::Bounded) }, 1).expect("render"));
    let bounded = lum(&h.render(&scene, &gi_view(settings(GiLayout::Bounded)), 1).expect("render"));
    let clip = lum(&h.render(&scene, &gi_view(settings(GiLayout::Clipmap)), 1).expect("render"));
    let stats = h.renderer.gi_clipmap().expect("a clipmap").stats;
    h.finish().expect("finish");
    let mask: Vec<bool> = off.iter().zip(&albedo).map(|(&o, &a)| a > 0.01 && o < 0.04).collect();
    let base = voxen::quality::knobs::sweep_base(&settings(GiLayout::Clipmap));
    let reference = voxen::reference::render_simple(&scene, &base, SIZE, 16, 0);
    let want = reference.indirect_bounces(1);
    let (err_b, err_c) = (voxen::quality::sweep::indirect_error(&bounded, &want), voxen::quality::sweep::indirect_error(&clip, &want));
    let (g_b, g_c) = (mean_where(&bounded, &mask), mean_where(&clip, &mask));
    eprintln!("clipmap vs bounded (overhang): shadowed gi mean bounded {g_b:.4} clipmap {g_c:.4}; indirect error against the reference bounded {err_b:.3} clipmap {err_c:.3}; clipmap {stats:?}");
    assert_eq!(stats.whole, 4, "the first clipmap frame voxelizes every level");
    assert!(g_c >= CLIP_GI_MIN, "the clipmap does not light the shadow: {g_c}");
    assert!(err_c <= CLIP_ERROR_OVER_BOUNDED * err_b, "the clipmap's indirect error {err_c} against the bounded volume's {err_b}");
    common::assert_clean(&gpu);
}

/// The camera moves by more than a step of several levels: each scrolls in its turn (one a
/// frame), copying what it keeps and voxelizing the slabs that came in, and the `gi` image is
/// then a fresh clipmap's at the new place.
#[test]
fn a_scrolled_clipmap_equals_a_fresh_one_and_voxelizes_only_the_new_slabs() {
    let Some(gpu) = common::gpu() else { return };
    let s = gi_view(settings(GiLayout::Clipmap));
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.capture_graph(true);
    h.renderer.set_scene(&at(OVERHANG_EYE), &s).expect("upload");
    h.render(&at(OVERHANG_EYE), &s, 1).expect("render");
    // Less than the finest level's side (4): every level keeps voxels.
    let moved = OVERHANG_EYE + DVec3::new(-1.7, 0.4, 1.1);
    let mut per_frame = Vec::new();
    for _ in 0..5 {
        h.render(&at(moved), &s, 1).expect("render");
        let passes = live_passes(&h);
        per_frame.push((passes.iter().filter(|p| **p == PassId::Voxelize).count(), passes.contains(&PassId::VoxelizeCopy)));
    }
    let img = h.render(&at(moved), &s, 1).expect("render");
    let still = live_passes(&h);
    let stats = h.renderer.gi_clipmap().expect("a clipmap").stats;
    h.finish().expect("finish");
    let mut fresh = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    fresh.renderer.set_scene(&at(moved), &s).expect("upload");
    let want = fresh.render(&at(moved), &s, 1).expect("render");
    fresh.finish().expect("finish");
    let differ = common::changed_pixels(&img, &want, 2);
    let level_voxels = 32u64.pow(3);
    eprintln!("scroll: per frame (voxelize passes, copy) {per_frame:?}; {stats:?} ({:.2} levels' voxels voxelized by the scrolls); {differ} pixels differ by more than 2 levels from a fresh clipmap", stats.slab_voxels as f64 / level_voxels as f64);
    assert_eq!(stats.whole, 4, "a scroll voxelized a whole level");
    let n = stats.scrolls as usize;
    assert!(n >= 2, "the move scrolled {n} levels");
    assert!(per_frame[..n].iter().all(|&(k, copy)| k >= 1 && copy), "one level scrolls per frame: {per_frame:?}");
    assert!(per_frame[n..].iter().all(|&f| f == (0, false)), "nothing is left to scroll after {n} frames: {per_frame:?}");
    assert!(!still.contains(&PassId::Voxelize) && !still.contains(&PassId::GiInject), "a still camera voxelizes or injects: {still:?}");
    assert!(stats.slab_voxels < 4 * level_voxels, "the scrolls voxelized {} voxels, four levels' worth", stats.slab_voxels);
    assert!(differ <= SCROLLED_PIXELS_MAX, "the scrolled clipmap differs from a fresh one on {differ} pixels");
    common::assert_clean(&gpu);
}

#[test]
fn camera_steps_across_a_scroll_do_not_flicker() {
    let Some(gpu) = common::gpu() else { return };
    let s = gi_view(settings(GiLayout::Clipmap));
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&at(OVERHANG_EYE), &s).expect("upload");
    // Steps of a quarter of the finest voxel (1/8) along x: 24 steps cross the finest level's
    // step of 4 voxels (0.5) at least once.
    let step = 0.25 * 0.125;
    let mut frames = Vec::new();
    for k in 0..24 {
        frames.push(lum(&h.render(&at(OVERHANG_EYE + DVec3::new(step * k as f64, 0.0, 0.0)), &s, 1).expect("render")));
    }
    let stats = h.renderer.gi_clipmap().expect("a clipmap").stats;
    h.finish().expect("finish");
    let worst = frames.windows(2).map(|w| (mean(&w[0]) - mean(&w[1])).abs() / mean(&w[0]).max(1e-6)).fold(0f32, f32::max);
    eprintln!("scroll flicker: gi mean {:.4}; worst frame-to-frame change of the mean {worst:.5}; {stats:?}", mean(&frames[0]));
    assert!(stats.scrolls >= 1, "the steps did not scroll a level: {stats:?}");
    assert!(mean(&frames[0]) > 0.005, "no indirect light to measure");
    assert!(worst < SCROLL_FLICKER_MEAN, "the gi image mean changes by {worst} between frames");
    common::assert_clean(&gpu);
}

#[test]
fn the_streamed_terrain_is_in_the_clipmap() {
    let Some(gpu) = common::gpu() else { return };
    let scene = voxen::scene::terrain_scene();
    let mut s = gi_view(settings(GiLayout::Clipmap));
    s.gi.clip_voxel = 0.5;
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    common::terrain::until_terrain_complete(&mut h, &scene, &s);
    // The levels voxelized while chunks streamed in are voxelized again, one a frame.
    let mut frames = 0;
    while h.renderer.gi_clip_pending() {
        h.render(&scene, &s, 1).expect("render");
        frames += 1;
        assert!(frames <= 4, "4 levels still pending after {frames} frames");
    }
    let gi = lum(&h.render(&scene, &s, 1).expect("render"));
    let off = lum(&h.render(&scene, &RenderSettings { gi: Default::default(), ..s.clone() }, 1).expect("render"));
    let albedo = lum(&h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Albedo), ..s.clone() }, 1).expect("render"));
    h.finish().expect("finish");
    let ground: Vec<bool> = albedo.iter().map(|&a| a > 0.01).collect();
    let (on, without) = (mean_where(&gi, &ground), mean_where(&off, &ground));
    eprintln!("terrain in the clipmap: gi mean over the terrain {on:.4} (GI off {without:.5}), terrain pixels {}", ground.iter().filter(|&&g| g).count());
    assert!(ground.iter().filter(|&&g| g).count() > 1000, "too little terrain in view");
    assert!(on >= TERRAIN_GI_MIN, "no indirect light on the terrain: {on}");
    assert!(without < 1e-4, "gi channel with GI off: {without}");
    common::assert_clean(&gpu);
}
