//! Voxel cone-traced GI (issue #12): the indirect light brightens a shadowed region and shows
//! in the `gi` xray only with GI on; a closed box lit from outside stays dark inside (light
//! leak, measured against the same box opened); sub-voxel camera moves do not flicker; the
//! scene is voxelized once and light is injected only when the lights change.
mod common;
use common::gi_scenes::{boxes, lum, mean, mean_where, overhang, reference_lum, OVERHANG_EYE};
use glam::{DVec3, Vec3};
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::{Camera, Scene};
use voxen::settings::{DebugChannel, GiMode, RenderSettings, ToneOperator, View};

const SIZE: (u32, u32) = (160, 90);

/// Stated bounds, measured on lavapipe (llvmpipe, LLVM 15; the eprintln of each test prints them).
/// (a) The shadowed region under the slab (4.5% of the image): mean linear luminance with GI on
/// at least this much above GI off (measured 0.0137 -> 0.0820 with anisotropic mips, 0.0428
/// with isotropic ones), and the `gi` channel's mean there above GI_CHANNEL_ON (measured
/// 0.0692; isotropic 0.0345) and below GI_CHANNEL_OFF with GI off (0).
const SHADOW_BRIGHTEN: f32 = 0.01;
const GI_CHANNEL_ON: f32 = 0.01;
const GI_CHANNEL_OFF: f32 = 1e-4;
/// (b) Irradiance (gi channel) inside the closed box over the same box without its roof, walls
/// 3 voxels thick. Measured 0.077 with anisotropic mips (0.118 before their first level saw a
/// voxel only from the side it faces; isotropic mips with `opacity_max` 1 gave 0.106, 0.325
/// with the mean opacity), the cone's texel size capped at half its height above the surface.
/// Walls under a voxel thick (0.75) leak 0.42 with anisotropic mips (0.458 before) and 0.63
/// with isotropic ones, which cannot tell a wall's lit side from its dark one: THIN_LEAK_MAX
/// keeps that gain.
const LEAK_EPS: f32 = 0.15;
const THIN_LEAK_MAX: f32 = 0.55;
/// (c) Consecutive frames of camera steps of 1/10 voxel: the change of the gi channel's image
/// mean (relative; measured 0.0059) and the mean per-pixel change (relative to the mean;
/// measured 0.0122, which includes the geometry's own parallax).
const FLICKER_MEAN: f32 = 0.015;
/// (d) An emissive panel's indirect light against the reference's: mean absolute luminance
/// error of 16x15-pixel block means over the reference's mean (measured in the eprintln).
const EMISSION_BLOCK_ERROR_MAX: f32 = 0.9;
const FLICKER_PIXEL: f32 = 0.04;
/// (e) Inside the box without a roof: the second bounce's gain over the first (engine
/// two bounces / one - 1: measured 0.626) over the reference's (second / first: 0.659); with
/// the first-bounce volume's isotropic mips where the frame uses anisotropic ones the gain
/// was 0.30 (ratio 0.45).
const SECOND_BOUNCE_RATIO: (f32, f32) = (0.6, 1.6);
/// (f) The `gi` channel's mean of the box under a sunlit ledge: measured 0.0016 with the
/// chains seeing a voxel only from the side it faces, 0.0046 without (the reference: 0.0000x).
const LEDGE_GI_MAX: f32 = 0.003;
/// (g) Pixels of the `gi` image (of 14,400) that may differ by more than 2 levels between the
/// dynamic-only voxelization after three moves and a fresh one (measured in the eprintln).
const MOVED_PIXELS_MAX: usize = 20;
/// (h) The floor's `gi` difference between a voxel block and a mesh box of its size over the
/// box's gain (measured 0.0023 of 0.0414: 0.06).
const VOLUME_VS_MESH: f32 = 0.2;

/// Linear output, no screen-space effects that would blur what is measured.
fn settings(gi: GiMode) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.tonemap.operator = ToneOperator::None;
    s.fxaa.enabled = false;
    s.ssao.enabled = false;
    s.gi.mode = gi;
    s.gi.resolution = 64;
    // The figures below were measured with the six directional chains (the thin-wall leak
    // bound needs them).
    s.gi.mips = voxen::settings::GiMips::Anisotropic;
    s
}

fn gi_view(s: RenderSettings) -> RenderSettings {
    RenderSettings { view: View::Xray(DebugChannel::Gi), ..s }
}

#[test]
fn gi_brightens_the_shadowed_region_and_the_gi_channel_shows_it_only_when_on() {
    let Some(gpu) = common::gpu() else { return };
    let scene = overhang(OVERHANG_EYE);
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &settings(GiMode::Off)).expect("upload");
    let off = lum(&h.render(&scene, &settings(GiMode::Off), 1).expect("render"));
    let on = lum(&h.render(&scene, &settings(GiMode::Vct), 1).expect("render"));
    let gi_on = lum(&h.render(&scene, &gi_view(settings(GiMode::Vct)), 1).expect("render"));
    let gi_off = lum(&h.render(&scene, &gi_view(settings(GiMode::Off)), 1).expect("render"));
    // The shadowed region: surfaces (not sky) that GI off leaves almost black.
    let albedo = lum(&h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Albedo), ..settings(GiMode::Off) }, 1).expect("render"));
    h.finish().expect("finish");
    let mask: Vec<bool> = off.iter().zip(&albedo).map(|(&o, &a)| a > 0.01 && o < 0.04).collect();
    let lit: Vec<bool> = off.iter().map(|&o| o > 0.2).collect();
    let n = mask.iter().filter(|&&m| m).count();
    let (m_off, m_on, g_on, g_off) = (mean_where(&off, &mask), mean_where(&on, &mask), mean_where(&gi_on, &mask), mean_where(&gi_off, &mask));
    eprintln!(
        "overhang: shadowed pixels {n} ({:.1}%), mean linear luminance off {m_off:.4} on {m_on:.4}; gi channel on {g_on:.4} off {g_off:.6}; lit floor off {:.4} on {:.4}",
        100.0 * n as f32 / mask.len() as f32,
        mean_where(&off, &lit),
        mean_where(&on, &lit)
    );
    assert!(n as f32 > 0.03 * mask.len() as f32, "the shadowed region covers too few pixels ({n})");
    assert!(m_on - m_off >= SHADOW_BRIGHTEN, "GI did not brighten the shadowed region: {m_off} -> {m_on}");
    assert!(g_on >= GI_CHANNEL_ON, "gi channel in the shadow with GI on: {g_on}");
    assert!(g_off <= GI_CHANNEL_OFF, "gi channel with GI off: {g_off}");
    common::assert_clean(&gpu);
}

/// A box (outer 4 x 3 x 4) with walls `wall` thick on a floor in the sun, the camera inside;
/// `roof` false leaves it open at the top.
fn closed_box(wall: f64, roof: bool) -> Scene {
    let (w, hgt, t) = (4.0, 3.0, wall);
    let grey = [0.8, 0.8, 0.8];
    let mut parts = vec![
        (DVec3::new(0.0, -0.1, 0.0), DVec3::new(8.0, 0.2, 8.0), [0.9, 0.9, 0.9]),
        (DVec3::new(w / 2.0 - t / 2.0, hgt / 2.0, 0.0), DVec3::new(t, hgt, w), grey),
        (DVec3::new(-w / 2.0 + t / 2.0, hgt / 2.0, 0.0), DVec3::new(t, hgt, w), grey),
        (DVec3::new(0.0, hgt / 2.0, w / 2.0 - t / 2.0), DVec3::new(w - 2.0 * t, hgt, t), grey),
        (DVec3::new(0.0, hgt / 2.0, -w / 2.0 + t / 2.0), DVec3::new(w - 2.0 * t, hgt, t), grey),
    ];
    if roof {
        parts.push((DVec3::new(0.0, hgt - t / 2.0, 0.0), DVec3::new(w, t, w), grey));
    }
    let cam = Camera::look_at("inside", DVec3::new(0.0, 1.5, 1.2), DVec3::new(0.0, 0.4, -1.0), 75f32.to_radians());
    boxes("box", &parts, Vec3::new(0.4, -1.0, 0.3), 0.0, cam)
}

#[test]
fn closed_box_lit_from_outside_stays_dark_inside() {
    let Some(gpu) = common::gpu() else { return };
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    let s = gi_view(settings(GiMode::Vct));
    let mut measure = |scene: &Scene| {
        h.renderer.set_scene(scene, &s).expect("upload");
        mean(&lum(&h.render(scene, &s, 1).expect("render")))
    };
    // 64 voxels over the 8.4-unit floor: a voxel is ~0.13 units; 0.4 = 3 voxels.
    let thick = (measure(&closed_box(0.4, true)), measure(&closed_box(0.4, false)));
    let thin = (measure(&closed_box(0.1, true)), measure(&closed_box(0.1, false)));
    h.finish().expect("finish");
    let leak = |(closed, open): (f32, f32)| closed / open.max(1e-6);
    eprintln!(
        "light leak (gi channel mean, closed / open): walls 3 voxels {:.5} / {:.5} = {:.4}; walls 0.75 voxel {:.5} / {:.5} = {:.4}",
        thick.0,
        thick.1,
        leak(thick),
        thin.0,
        thin.1,
        leak(thin)
    );
    assert!(thick.1 > 0.01, "the open box receives no indirect light: {}", thick.1);
    assert!(leak(thick) < LEAK_EPS, "light leaks into the closed box: {} of the open box's", leak(thick));
    assert!(leak(thin) < THIN_LEAK_MAX, "light leaks through sub-voxel walls: {} of the open box's", leak(thin));
    common::assert_clean(&gpu);
}

#[test]
fn sub_voxel_camera_steps_do_not_flicker() {
    let Some(gpu) = common::gpu() else { return };
    let s = gi_view(settings(GiMode::Vct));
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    let base = overhang(OVERHANG_EYE);
    h.renderer.set_scene(&base, &s).expect("upload");
    // The voxel is 8.4 / 64 units; steps of a tenth of it along x and y.
    let voxel = 8.4 / 64.0;
    let mut frames = Vec::new();
    for k in 0..6 {
        let eye = OVERHANG_EYE + DVec3::new(0.1 * voxel, 0.05 * voxel, 0.0) * k as f64;
        let mut scene = base.clone();
        scene.cameras = vec![Camera::look_at("main", eye, DVec3::new(0.0, 0.3, 0.0), 60f32.to_radians())];
        frames.push(lum(&h.render(&scene, &s, 1).expect("render")));
    }
    h.finish().expect("finish");
    let (mut worst_mean, mut worst_pixel) = (0f32, 0f32);
    for w in frames.windows(2) {
        let (a, b) = (mean(&w[0]), mean(&w[1]));
        let pixel = w[0].iter().zip(&w[1]).map(|(x, y)| (x - y).abs()).sum::<f32>() / w[0].len() as f32;
        worst_mean = worst_mean.max((a - b).abs() / a.max(1e-6));
        worst_pixel = worst_pixel.max(pixel / a.max(1e-6));
    }
    eprintln!("flicker: gi channel mean {:.4}; worst frame-to-frame change of the mean {worst_mean:.5}, mean per-pixel change / mean {worst_pixel:.4}", mean(&frames[0]));
    assert!(mean(&frames[0]) > 0.005, "no indirect light to measure");
    assert!(worst_mean < FLICKER_MEAN, "the gi image mean changes by {worst_mean} between frames");
    assert!(worst_pixel < FLICKER_PIXEL, "the gi image changes by {worst_pixel} per pixel between frames");
    common::assert_clean(&gpu);
}

fn live_passes(h: &Headless) -> Vec<PassId> {
    h.renderer.last_graph().expect("graph report").passes.iter().filter(|p| p.live).map(|p| p.id).collect()
}

#[test]
fn voxelization_runs_once_and_injection_only_when_the_lights_change() {
    let Some(gpu) = common::gpu() else { return };
    let mut scene = overhang(OVERHANG_EYE);
    let s = settings(GiMode::Vct);
    let mut h = Headless::new(&gpu, 64, 36).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    h.renderer.capture_graph(true);
    let gi_pass = |p: &PassId| matches!(p, PassId::Voxelize | PassId::GiInject | PassId::GiMip(_) | PassId::GiMipAniso(_));
    h.render(&scene, &settings(GiMode::Off), 1).expect("render");
    assert!(!live_passes(&h).iter().any(gi_pass), "GI off: no GI pass");
    h.render(&scene, &s, 1).expect("render");
    let first = live_passes(&h);
    // Anisotropic mips (as `settings` asks): six directional chains, no isotropic mip pass.
    let aniso = first.iter().filter(|p| matches!(p, PassId::GiMipAniso(_))).count();
    assert!(first.contains(&PassId::Voxelize) && first.contains(&PassId::GiInject) && aniso >= 12 && aniso % 6 == 0, "first GI frame: {first:?}");
    assert!(!first.iter().any(|p| matches!(p, PassId::GiMip(_))), "anisotropic mips run isotropic mip passes: {first:?}");
    h.render(&scene, &s, 1).expect("render");
    let second = live_passes(&h);
    assert!(!second.iter().any(gi_pass) && second.contains(&PassId::Lighting), "a static second frame voxelizes or injects: {second:?}");
    // Tracing runs every frame, before the lighting pass that reads it; no accumulation unless asked.
    let at = |id: PassId| second.iter().position(|p| *p == id);
    assert!(at(PassId::GiTrace) < at(PassId::Lighting) && at(PassId::GiTrace).is_some() && at(PassId::GiTemporal).is_none(), "{second:?}");
    // The camera moves: nothing to redo.
    scene.cameras[0] = Camera::look_at("main", OVERHANG_EYE + DVec3::new(0.5, 0.0, 0.0), DVec3::ZERO, 1.0);
    h.render(&scene, &s, 1).expect("render");
    assert!(!live_passes(&h).iter().any(gi_pass), "a camera move re-injects");
    // The sun turns: injection and mips again, no voxelization.
    if let voxen::scene::light::LightKind::Directional { direction } = &mut scene.lights[0].kind {
        *direction = Vec3::new(-0.3, -1.0, 0.1);
    }
    h.render(&scene, &s, 1).expect("render");
    let lit = live_passes(&h);
    assert!(lit.contains(&PassId::GiInject) && lit.contains(&PassId::GiMipAniso(0)) && !lit.contains(&PassId::Voxelize), "a light change: {lit:?}");
    assert_eq!(h.renderer.gi_counts(), (1, 2));
    // Switching to isotropic mips rebuilds the mips (one chain) without re-voxelizing.
    let iso = RenderSettings { gi: voxen::settings::GiSettings { mips: voxen::settings::GiMips::Isotropic, ..s.gi }, ..s };
    h.render(&scene, &iso, 1).expect("render");
    let iso_passes = live_passes(&h);
    assert!(iso_passes.contains(&PassId::GiMip(1)) && !iso_passes.iter().any(|p| matches!(p, PassId::GiMipAniso(_))) && !iso_passes.contains(&PassId::Voxelize), "isotropic: {iso_passes:?}");
    h.finish().expect("finish");
    common::assert_clean(&gpu);
}

/// Exploration (not a check): leak and bounce for a few knob settings, with the shaders
/// recompiled from the source tree. `cargo test --test gi explore -- --ignored --nocapture`.
#[test]
#[ignore]
fn explore_knobs() {
    let Some(gpu) = common::gpu() else { return };
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    let combos: Vec<(&str, Box<dyn Fn(&mut RenderSettings)>)> = vec![
        ("default", Box::new(|_s: &mut RenderSettings| {})),
        ("cones16", Box::new(|s: &mut RenderSettings| s.gi.cones = 16)),
        ("cones1", Box::new(|s: &mut RenderSettings| s.gi.cones = 1)),
        ("maxd0.25", Box::new(|s: &mut RenderSettings| s.gi.max_distance = 0.25)),
        ("ap20", Box::new(|s: &mut RenderSettings| s.gi.aperture_deg = 20.0)),
        ("step0.25", Box::new(|s: &mut RenderSettings| s.gi.step = 0.25)),
        ("bias3", Box::new(|s: &mut RenderSettings| s.gi.bias = 3.0)),
    ];
    let scenes = [("closed", closed_box(0.4, true)), ("open", closed_box(0.4, false)), ("overhang", overhang(OVERHANG_EYE))];
    for (name, f) in &combos {
        let mut s = gi_view(settings(GiMode::Vct));
        f(&mut s);
        let mut r = Vec::new();
        for (_, scene) in &scenes {
            h.renderer.set_scene(scene, &s).expect("upload");
            h.renderer.recompile_all_shaders();
            let img = h.render(scene, &s, 1).expect("render");
            if *name == "default" {
                img.save(format!("/tmp/gi/explore_{}.png", r.len())).ok();
            }
            r.push(mean(&lum(&img)));
        }
        eprintln!("{name:10} closed {:.5} open {:.5} leak {:.4} overhang gi mean {:.5}", r[0], r[1], r[0] / r[1].max(1e-6), r[2]);
    }
    h.finish().expect("finish");
}

/// Exploration: a lone lit wall in the sun sees nothing: its indirect light is what the cones
/// gather from the wall itself (self-illumination). Printed, with the shaders from the source.
#[test]
#[ignore]
fn explore_self_illumination() {
    let Some(gpu) = common::gpu() else { return };
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    let parts = [(DVec3::new(0.0, 1.0, 0.0), DVec3::new(4.0, 2.0, 0.3), [0.8, 0.8, 0.8])];
    let scene = boxes("wall", &parts, Vec3::new(0.0, -0.3, -1.0), 0.0, Camera::look_at("main", DVec3::new(0.0, 1.0, 5.0), DVec3::new(0.0, 1.0, 0.0), 60f32.to_radians()));
    let s = settings(GiMode::Vct);
    h.renderer.set_scene(&scene, &s).expect("upload");
    h.renderer.recompile_all_shaders();
    let fin = mean(&lum(&h.render(&scene, &s, 1).expect("render")));
    let gi = mean(&lum(&h.render(&scene, &gi_view(s), 1).expect("render")));
    let closed = closed_box(0.4, true);
    h.renderer.set_scene(&closed, &s).expect("upload");
    let c = mean(&lum(&h.render(&closed, &gi_view(s), 1).expect("render")));
    let open = closed_box(0.4, false);
    h.renderer.set_scene(&open, &s).expect("upload");
    let o = mean(&lum(&h.render(&open, &gi_view(s), 1).expect("render")));
    let scene = overhang(OVERHANG_EYE);
    h.renderer.set_scene(&scene, &s).expect("upload");
    let ov = mean(&lum(&h.render(&scene, &gi_view(s), 1).expect("render")));
    eprintln!("lone wall: final mean {fin:.4}, gi mean {gi:.5} ({:.3} of final); box closed {c:.5} open {o:.5} leak {:.4}; overhang gi {ov:.5}", gi / fin, c / o);
    h.finish().expect("finish");
}

/// Measurement (not a check; needs ../shared/assets): Sponza from inside the courtyard at
/// 160x90, GI on and off against the reference renderer: FLIP against the reference's final
/// image plus its one-bounce light, and the indirect light's mean absolute luminance error over
/// the reference's mean. `cargo test --test gi sponza -- --ignored --nocapture`.
/// A floor and a grey wall lit only by an emissive panel standing between them (no light
/// enabled), the camera looking at the floor beside the panel. `emissive` scales the panel's
/// emitted radiance.
fn emissive_panel(emissive: f32) -> Scene {
    let parts = [
        (DVec3::new(0.0, -0.1, 0.0), DVec3::new(6.0, 0.2, 6.0), [0.8, 0.8, 0.8]),
        (DVec3::new(0.0, 1.0, -1.5), DVec3::new(4.0, 2.0, 0.2), [0.8, 0.8, 0.8]),
        (DVec3::new(0.0, 0.6, 0.0), DVec3::new(1.2, 1.2, 0.2), [0.1, 0.1, 0.1]),
    ];
    let cam = Camera::look_at("main", DVec3::new(2.2, 2.0, 3.2), DVec3::new(0.0, 0.2, -0.3), 60f32.to_radians());
    let mut scene = boxes("emissive", &parts, Vec3::new(0.3, -1.0, 0.2), 0.0, cam);
    scene.lights[0].enabled = false;
    scene.materials[2].emissive = [3.0 * emissive, 2.0 * emissive, 1.0 * emissive];
    scene
}

/// Emissive meshes light the scene through the cones: with no light enabled, the indirect
/// light GI gives the floor and the wall next to an emissive panel follows the reference's
/// one-bounce light (which counts emission at the bounce), and without the emission (the same
/// scene with the panel's emission off) both are dark.
#[test]
fn emissive_surfaces_light_the_scene_through_the_cones() {
    let Some(gpu) = common::gpu() else { return };
    let s = gi_view(settings(GiMode::Vct));
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    let mut indirect = |scene: &Scene| {
        h.renderer.set_scene(scene, &s).expect("upload");
        lum(&h.render(scene, &s, 1).expect("render"))
    };
    let (lit, dark) = (indirect(&emissive_panel(1.0)), indirect(&emissive_panel(0.0)));
    h.finish().expect("finish");
    let base = voxen::quality::knobs::sweep_base(&settings(GiMode::Vct));
    let reference = voxen::reference::render_simple(&emissive_panel(1.0), &base, SIZE, 16, 0);
    let ref_lum = reference_lum(&reference.indirect);
    let err = voxen::quality::sweep::indirect_error(&lit, &reference.indirect);
    // The reference's 16 paths a pixel rarely find the small panel: compare 16x15-pixel block
    // means (3,840 paths each), where its noise averages out.
    let blocks = |v: &[f32]| -> Vec<f32> {
        let (w, hh) = (SIZE.0 as usize, SIZE.1 as usize);
        (0..hh / 15).flat_map(|by| (0..w / 16).map(move |bx| (by, bx))).map(|(by, bx)| (0..15).flat_map(|y| (0..16).map(move |x| v[(by * 15 + y) * w + bx * 16 + x])).sum::<f32>() / 240.0).collect()
    };
    let (eb, rb) = (blocks(&lit), blocks(&ref_lum));
    let block_err = eb.iter().zip(&rb).map(|(a, b)| (a - b).abs()).sum::<f32>() / rb.iter().sum::<f32>().max(1e-9);
    eprintln!("emissive panel: engine indirect mean {:.4} (emission off {:.5}), reference {:.4}; mean abs error / reference mean {err:.3} per pixel, {block_err:.3} over 16x15 blocks", mean(&lit), mean(&dark), mean(&ref_lum));
    assert!(mean(&ref_lum) > 0.02, "the reference sees no light from the panel: {}", mean(&ref_lum));
    assert!(mean(&dark) < 1e-3, "indirect light without any emission or light: {}", mean(&dark));
    assert!(mean(&lit) > 0.3 * mean(&ref_lum), "the panel's emission does not reach the scene: {} against the reference's {}", mean(&lit), mean(&ref_lum));
    assert!(mean(&lit) < 3.0 * mean(&ref_lum), "the panel lights the scene too much: {} against the reference's {}", mean(&lit), mean(&ref_lum));
    assert!(block_err < EMISSION_BLOCK_ERROR_MAX, "indirect light from the panel: block error {block_err} over the reference mean (per pixel {err})");
    common::assert_clean(&gpu);
}

/// The second bounce (`GiMode::VctTwoBounces`) adds what the reference's second bounce adds:
/// inside a sunlit box without a roof, the light the engine adds over one bounce (the `gi`
/// channel's mean), as a gain over its first bounce, is within SECOND_BOUNCE_RATIO of the
/// reference's, and against the reference's two-bounce light the error falls.
#[test]
fn the_second_bounce_adds_the_references_second_bounce() {
    let Some(gpu) = common::gpu() else { return };
    let scene = closed_box(0.4, false);
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.capture_graph(true);
    let mut indirect = |mode: GiMode| {
        let s = gi_view(settings(mode));
        h.renderer.set_scene(&scene, &s).expect("upload");
        let img = lum(&h.render(&scene, &s, 1).expect("render"));
        let passes = live_passes(&h);
        (img, passes)
    };
    let ((one, passes1), (two, passes2)) = (indirect(GiMode::Vct), indirect(GiMode::VctTwoBounces));
    h.finish().expect("finish");
    assert!(!passes1.contains(&PassId::GiBounce) && passes2.contains(&PassId::GiBounce), "the bounce pass runs only with two bounces");
    let base = voxen::quality::knobs::sweep_base(&settings(GiMode::VctTwoBounces));
    let reference = voxen::reference::render_simple(&scene, &base, SIZE, 16, 0);
    let (ref1, ref2) = (reference_lum(&reference.indirect), reference_lum(&reference.indirect2));
    let both = reference.indirect_bounces(2);
    let (err1, err2) = (voxen::quality::sweep::indirect_error(&one, &both), voxen::quality::sweep::indirect_error(&two, &both));
    let added = mean(&two) - mean(&one);
    eprintln!(
        "second bounce (open box): engine one bounce {:.4}, two {:.4} (+{added:.4}); reference first bounce {:.4}, second {:.4}; error against the two-bounce reference: one bounce {err1:.3}, two {err2:.3}",
        mean(&one),
        mean(&two),
        mean(&ref1),
        mean(&ref2)
    );
    assert!(mean(&ref2) > 0.1 * mean(&ref1), "the scene has no second bounce to measure: {} of {}", mean(&ref2), mean(&ref1));
    // The second bounce gathers the engine's own first bounce, so it is compared as a gain
    // over that first bounce: (engine added / engine first) over (reference second / first).
    let ratio = (added / mean(&one)) / (mean(&ref2) / mean(&ref1));
    assert!((SECOND_BOUNCE_RATIO.0..SECOND_BOUNCE_RATIO.1).contains(&ratio), "the second bounce adds {added} over the engine's first {} against the reference's {} over {} ({ratio}x)", mean(&one), mean(&ref2), mean(&ref1));
    assert!(err2 < err1, "two bounces are not closer to the two-bounce reference: error {err2} against {err1} with one");
    common::assert_clean(&gpu);
}

#[test]
#[ignore]
fn sponza_against_the_reference() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let mut scene = voxen::scene::load::load_scene_blocking(&assets.join("sponza_dabrovic_obj/sponza.obj")).expect("sponza");
    scene.add_default_lighting_and_camera();
    let b = scene.bounds();
    let (lo, hi) = (b.min, b.max);
    let c = (lo + hi) * 0.5;
    let eye = DVec3::new(lo.x + 0.2 * (hi.x - lo.x), lo.y + 0.2 * (hi.y - lo.y), c.z);
    let at = DVec3::new(hi.x - 0.2 * (hi.x - lo.x), lo.y + 0.25 * (hi.y - lo.y), c.z);
    scene.cameras = vec![Camera::look_at("inside", eye, at, 70f32.to_radians())];
    eprintln!("sponza bounds {lo:?} .. {hi:?}; eye {eye:?}; lights {} (shadow-casting {})", scene.lights.len(), scene.lights.iter().filter(|l| l.casts_shadow).count());
    let base = voxen::quality::knobs::sweep_base(&RenderSettings::default());
    // The reference traces two bounces (its `indirect` stays the first alone).
    let two = RenderSettings { gi: voxen::settings::GiSettings { mode: GiMode::VctTwoBounces, ..base.gi }, ..base };
    let reference = voxen::reference::render_simple(&scene, &two, SIZE, 64, 0);
    let with_bounce: Vec<glam::Vec3> = reference.final_hdr.iter().zip(&reference.indirect).map(|(a, b)| *a + *b).collect();
    let ref_gi = reference.tonemapped(&with_bounce);
    let ref_plain = reference.final_srgb8();
    let out = common::out_dir();
    reference.write(&out.join("gi_sponza.reference.png")).ok();
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &base).expect("upload");
    let variants = [
        ("off", voxen::settings::GiSettings::default()),
        ("vct anisotropic", voxen::settings::GiSettings { mode: GiMode::Vct, mips: voxen::settings::GiMips::Anisotropic, ..Default::default() }),
        ("vct isotropic", voxen::settings::GiSettings { mode: GiMode::Vct, mips: voxen::settings::GiMips::Isotropic, ..Default::default() }),
        ("vct isotropic opacity_max 0", voxen::settings::GiSettings { mode: GiMode::Vct, mips: voxen::settings::GiMips::Isotropic, opacity_max: 0.0, ..Default::default() }),
        ("vct max_distance 1", voxen::settings::GiSettings { mode: GiMode::Vct, max_distance: 1.0, ..Default::default() }),
        ("vct anisotropic res 128", voxen::settings::GiSettings { mode: GiMode::Vct, mips: voxen::settings::GiMips::Anisotropic, resolution: 128, ..Default::default() }),
        ("vct anisotropic march", voxen::settings::GiSettings { mode: GiMode::Vct, mips: voxen::settings::GiMips::Anisotropic, shadow_map: false, ..Default::default() }),
        ("vct isotropic march", voxen::settings::GiSettings { mode: GiMode::Vct, mips: voxen::settings::GiMips::Isotropic, shadow_map: false, ..Default::default() }),
        ("vct anisotropic half res", voxen::settings::GiSettings { mode: GiMode::Vct, mips: voxen::settings::GiMips::Anisotropic, half_res: true, ..Default::default() }),
        ("vct anisotropic temporal", voxen::settings::GiSettings { mode: GiMode::Vct, mips: voxen::settings::GiMips::Anisotropic, temporal: true, ..Default::default() }),
        ("vct2 anisotropic", voxen::settings::GiSettings { mode: GiMode::VctTwoBounces, mips: voxen::settings::GiMips::Anisotropic, ..Default::default() }),
        ("vct2 isotropic", voxen::settings::GiSettings { mode: GiMode::VctTwoBounces, mips: voxen::settings::GiMips::Isotropic, ..Default::default() }),
    ];
    let both = reference.indirect_bounces(2);
    let l = |v: &[glam::Vec3]| mean(&reference_lum(v));
    eprintln!("sponza reference indirect: first bounce mean {:.4}, second {:.4}", l(&reference.indirect), l(&reference.indirect2));
    let ref_gi2 = reference.tonemapped(&reference.final_hdr.iter().zip(&both).map(|(a, b)| *a + *b).collect::<Vec<_>>());
    for (name, gi) in variants {
        let s = RenderSettings { gi, ..base };
        // Eight frames: the temporal variant's history settles (the others are static).
        let img = h.render(&scene, &s, 8).expect("render");
        img.save(out.join(format!("gi_sponza.{name}.png").replace(' ', "_"))).ok();
        let mut v = RenderSettings { view: View::Xray(DebugChannel::Gi), ..s };
        v.tonemap.operator = ToneOperator::None;
        v.fxaa.enabled = false;
        let gi_img = h.render(&scene, &v, if gi.temporal { 8 } else { 1 }).expect("render");
        gi_img.save(out.join(format!("gi_sponza.{name}.gi.png").replace(' ', "_"))).ok();
        let rgb = voxen::quality::metrics::to_rgb(&img);
        let (f_gi, _) = voxen::quality::metrics::flip(&ref_gi, &rgb);
        let (f_plain, _) = voxen::quality::metrics::flip(&ref_plain, &rgb);
        let err = voxen::quality::sweep::indirect_error(&lum(&gi_img), &reference.indirect);
        let err2 = voxen::quality::sweep::indirect_error(&lum(&gi_img), &both);
        let (f_gi2, _) = voxen::quality::metrics::flip(&ref_gi2, &rgb);
        let ref_mean = l(&reference.indirect);
        eprintln!(
            "sponza gi {name}: FLIP vs reference+bounce mean {:.4} (+2 bounces {:.4}; without bounce {:.4}); indirect: engine mean {:.4}, reference mean {ref_mean:.4}, mean abs error / reference mean {err:.3} (against two bounces {err2:.3})",
            f_gi.mean,
            f_gi2.mean,
            f_plain.mean,
            mean(&lum(&gi_img))
        );
    }
    h.finish().expect("finish");
}

/// The overhang scene with a small box on the floor at `x` (node 2: the one that moves).
fn with_box(x: f64) -> Scene {
    let parts = [
        (DVec3::new(0.0, -0.1, 0.0), DVec3::new(8.0, 0.2, 8.0), [0.9, 0.5, 0.2]),
        (DVec3::new(0.0, 1.0, 0.0), DVec3::new(3.0, 0.2, 3.0), [0.7, 0.7, 0.7]),
        (DVec3::new(x, 0.3, 1.8), DVec3::new(0.6, 0.6, 0.6), [0.2, 0.8, 0.3]),
    ];
    boxes("moving box", &parts, Vec3::new(0.25, -1.0, 0.15), 0.02, Camera::look_at("main", OVERHANG_EYE, DVec3::new(0.0, 0.3, 0.0), 60f32.to_radians()))
}

/// Moving one instance voxelizes only it: the first move voxelizes the static instances once
/// into their own volume, each move copies them and adds the moving box (no clear pass after
/// the first), and the `gi` image after three moves equals a fresh renderer's of the final
/// scene (the voxels' running averages may round differently where the box meets the floor).
#[test]
fn a_moving_instance_is_voxelized_alone_over_the_static_voxels() {
    let Some(gpu) = common::gpu() else { return };
    let s = gi_view(settings(GiMode::Vct));
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.capture_graph(true);
    h.renderer.set_scene(&with_box(-2.0), &s).expect("upload");
    h.render(&with_box(-2.0), &s, 1).expect("render");
    assert_eq!(h.renderer.gi_dynamic_voxelizations(), 0, "the first voxelization is the whole scene");
    let mut clears = Vec::new();
    let mut img = None;
    for (k, x) in [-1.0, 0.0, 1.2].into_iter().enumerate() {
        img = Some(h.render(&with_box(x), &s, 1).expect("render"));
        assert_eq!(h.renderer.gi_dynamic_voxelizations(), k as u64 + 1, "move {k} voxelized the whole scene");
        let passes = live_passes(&h);
        assert!(passes.contains(&PassId::VoxelizeCopy), "move {k}: no copy of the static voxels: {passes:?}");
        clears.push(passes.iter().filter(|p| **p == PassId::VoxelizeClear).count());
        let t = h.renderer.gpu_timings().iter().filter(|(p, _)| matches!(p, PassId::Voxelize | PassId::VoxelizeClear | PassId::VoxelizeCopy)).map(|(p, ms)| format!("{p} {ms:.2} ms")).collect::<Vec<_>>();
        eprintln!("move {k}: {}", t.join(", "));
    }
    h.finish().expect("finish");
    assert_eq!(clears, [1, 0, 0], "the static voxels are voxelized on the first move only");
    let moved = img.expect("frames");
    let mut fresh = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    fresh.renderer.set_scene(&with_box(1.2), &s).expect("upload");
    let want = fresh.render(&with_box(1.2), &s, 1).expect("render");
    fresh.finish().expect("finish");
    let differ = common::changed_pixels(&moved, &want, 2);
    let worst = moved.pixels().zip(want.pixels()).flat_map(|(p, q)| p.0.iter().zip(q.0).map(|(x, y)| x.abs_diff(y)).collect::<Vec<_>>()).max().unwrap_or(0);
    eprintln!("moving box: after three moves {differ} pixels differ by more than 2 levels from a fresh render (largest difference {worst})");
    assert!(differ <= MOVED_PIXELS_MAX, "the moved box's GI differs from a fresh render on {differ} pixels");
    common::assert_clean(&gpu);
}

/// A sunlit floor with a white block on it: `block` 0 none, 1 a mesh box, 2 a voxel volume of
/// the same size and colour (12^3 voxels of 0.1).
fn floor_and_block(block: u32) -> Scene {
    let mut parts = vec![(DVec3::new(0.0, -0.1, 0.0), DVec3::new(6.0, 0.2, 6.0), [0.8, 0.8, 0.8])];
    let white = voxen::reference::tonemap::srgb_to_linear(230.0 / 255.0);
    if block == 1 {
        parts.push((DVec3::new(0.0, 0.6, 0.0), DVec3::splat(1.2), [white; 3]));
    }
    let cam = Camera::look_at("main", DVec3::new(1.5, 2.2, 3.6), DVec3::new(0.0, 0.3, 0.0), 60f32.to_radians());
    let mut scene = boxes("block", &parts, Vec3::new(-0.6, -1.0, -0.3), 0.0, cam);
    if block == 2 {
        use voxen::voxel::VoxelWrite;
        let mut g = voxen::voxel::grid::DenseGrid::new([12; 3]);
        for z in 0..12 {
            for y in 0..12 {
                for x in 0..12 {
                    g.set([x, y, z], voxen::voxel::Voxel::from_rgba([230, 230, 230, 255]));
                }
            }
        }
        scene.volumes.push(voxen::scene::SceneVolume::from_voxels("block", &g, DVec3::new(-0.6, 0.0, -0.6), DVec3::splat(0.1)).expect("volume"));
    }
    scene
}

/// Voxels and meshes light each other: a solid voxel volume is voxelized into the GI volume, so
/// the light its sunlit block bounces onto the floor matches a mesh box of the same size and
/// colour (the `gi` channel over the floor pixels all three scenes show): the two differ by
/// less than VOLUME_VS_MESH of what either block adds over no block.
#[test]
fn a_voxel_volume_bounces_light_like_a_mesh_of_its_shape() {
    let Some(gpu) = common::gpu() else { return };
    let s = gi_view(settings(GiMode::Vct));
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.capture_graph(true);
    let mut render = |block: u32| {
        let scene = floor_and_block(block);
        h.renderer.set_scene(&scene, &s).expect("upload");
        let gi = lum(&h.render(&scene, &s, 1).expect("render"));
        let passes = live_passes(&h);
        let albedo: Vec<u8> = h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Albedo), ..s }, 1).expect("albedo").pixels().map(|p| p[1]).collect();
        (gi, albedo, passes)
    };
    let ((none, a0, _), (mesh, a1, _), (voxels, a2, p2)) = (render(0), render(1), render(2));
    h.finish().expect("finish");
    assert!(p2.iter().any(|p| matches!(p, PassId::GiVolumeVoxels(_))), "the volume is not voxelized into GI: {p2:?}");
    // Floor pixels in all three images.
    let floor: Vec<bool> = (0..a0.len()).map(|i| a0[i] > 100 && a0[i] == a1[i] && a0[i] == a2[i]).collect();
    let n = floor.iter().filter(|&&m| m).count();
    let (m0, m1, m2) = (mean_where(&none, &floor), mean_where(&mesh, &floor), mean_where(&voxels, &floor));
    let gap = floor.iter().enumerate().filter(|(_, &m)| m).map(|(i, _)| (mesh[i] - voxels[i]).abs()).sum::<f32>() / n.max(1) as f32;
    eprintln!("block bounce on {n} floor pixels: gi mean no block {m0:.4}, mesh box {m1:.4}, voxel block {m2:.4}; mean abs difference mesh vs voxels {gap:.4} (of the mesh box's gain {:.4})", m1 - m0);
    assert!(n > 2000, "too few floor pixels: {n}");
    assert!(m1 - m0 > 0.005, "the mesh box adds no bounce: {m0} -> {m1}");
    assert!(m2 - m0 > 0.5 * (m1 - m0), "the voxel block adds too little bounce: {m0} -> {m2} (mesh {m1})");
    assert!(gap < VOLUME_VS_MESH * (m1 - m0), "the voxel block's bounce differs from the mesh box's by {gap} (the box adds {})", m1 - m0);
    common::assert_clean(&gpu);
}

/// A material edit re-voxelizes: after the sunlit floor turns blue (the Materials tool's
/// `update_materials`), the `gi` channel equals a fresh renderer's of the edited scene, and
/// differs from the image before the edit.
#[test]
fn a_material_edit_changes_the_bounced_light() {
    let Some(gpu) = common::gpu() else { return };
    let s = gi_view(settings(GiMode::Vct));
    let mut scene = overhang(OVERHANG_EYE);
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let before = h.render(&scene, &s, 1).expect("render");
    scene.materials[0].base_color = [0.1, 0.2, 0.9, 1.0];
    // What the Materials tool calls (the G-buffer's colours).
    assert!(h.renderer.update_materials(&scene, &s).expect("update"));
    let counts = h.renderer.gi_counts();
    let edited = h.render(&scene, &s, 2).expect("render");
    assert_eq!(h.renderer.gi_counts(), (counts.0 + 1, counts.1 + 1), "the edit re-voxelizes and re-injects once");
    h.finish().expect("finish");
    let mut fresh = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    fresh.renderer.set_scene(&scene, &s).expect("upload");
    let want = fresh.render(&scene, &s, 2).expect("render");
    fresh.finish().expect("finish");
    let differ = |a: &image::RgbaImage, b: &image::RgbaImage| common::changed_pixels(a, b, 2);
    let blue = |img: &image::RgbaImage| img.pixels().map(|p| p[2] as f64 - p[0] as f64).sum::<f64>() / img.len() as f64;
    eprintln!("material edit: {} pixels differ from before, {} from a fresh render; mean blue - red {:.2} before, {:.2} after, {:.2} fresh", differ(&before, &edited), differ(&edited, &want), blue(&before), blue(&edited), blue(&want));
    assert!(differ(&before, &edited) > 500, "the edit did not change the bounced light");
    assert_eq!(differ(&edited, &want), 0, "the edited scene's GI differs from a fresh render of it");
    assert!(blue(&edited) > blue(&before) + 1.0, "the bounced light did not turn blue");
    common::assert_clean(&gpu);
}

/// A sunlit box with a ledge over its walls (the ledge 0.1 thick, about one voxel, its top in the
/// sun and its underside in shadow) seen from outside: the walls see only sky and the dark
/// underside, so the reference's indirect light is near zero. The anisotropic chains see each
/// voxel's light only from the side its surface faces, so the walls must not gather the
/// ledge's sunlit top: the `gi` channel's mean stays under LEDGE_GI_MAX.
#[test]
fn a_sunlit_ledge_does_not_light_the_wall_under_it() {
    let Some(gpu) = common::gpu() else { return };
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    let parts = [(DVec3::new(0.0, 1.5, 0.0), DVec3::new(6.0, 3.0, 4.0), [0.8, 0.8, 0.8]), (DVec3::new(0.0, 3.05, 0.0), DVec3::new(7.0, 0.1, 5.0), [0.8, 0.8, 0.8])];
    let scene = boxes("ledge", &parts, Vec3::new(0.3, -1.0, -0.4), 0.0, Camera::look_at("main", DVec3::new(4.0, 4.5, 9.0), DVec3::new(0.0, 1.5, 0.0), 60f32.to_radians()));
    let s = settings(GiMode::Vct);
    h.renderer.set_scene(&scene, &s).expect("upload");
    let fin = lum(&h.render(&scene, &s, 1).expect("render"));
    let g = lum(&h.render(&scene, &gi_view(s), 1).expect("render"));
    h.finish().expect("finish");
    let reference = voxen::reference::render_simple(&scene, &voxen::quality::knobs::sweep_base(&s), SIZE, 16, 0);
    let ref_mean = mean(&reference_lum(&reference.indirect));
    eprintln!("ledge: final mean {:.4}, gi mean {:.5}, reference indirect mean {ref_mean:.5}", mean(&fin), mean(&g));
    assert!(mean(&fin) > 0.3, "the box is not in view or not lit: {}", mean(&fin));
    assert!(mean(&g) < LEDGE_GI_MAX, "the walls gather {} of indirect light from under the ledge (reference {ref_mean})", mean(&g));
    common::assert_clean(&gpu);
}

/// Sponza with a small box moved across the courtyard: the GPU time of the whole voxelization
/// against the dynamic-only one (printed; `--ignored`, needs ../shared/assets).
#[test]
#[ignore]
fn sponza_moving_box_voxelization_cost() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let mut scene = voxen::scene::load::load_scene_blocking(&assets.join("sponza_dabrovic_obj/sponza.obj")).expect("sponza");
    scene.add_default_lighting_and_camera();
    let mut m = voxen::scene::material::Material { name: "box".into(), base_color: [0.2, 0.8, 0.3, 1.0], ..Default::default() };
    m.derive_blinn_phong();
    scene.materials.push(m);
    let mut mesh = voxen::scene::primitives::cube(1.0);
    mesh.material = scene.materials.len() - 1;
    scene.meshes.push(mesh);
    scene.nodes.push(voxen::scene::model::Node::new("box", glam::DAffine3::from_translation(DVec3::new(-5.0, 0.5, 0.0))).with_meshes(vec![scene.meshes.len() - 1]));
    let node = scene.nodes.len() - 1;
    scene.models.push(voxen::scene::model::Model::new("box", vec![node]));
    let s = RenderSettings { gi: voxen::settings::GiSettings { mode: GiMode::Vct, ..Default::default() }, ..RenderSettings::default() };
    let mut h = Headless::new(&gpu, SIZE.0, SIZE.1).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let ms = |h: &Headless| h.renderer.gpu_timings().iter().filter(|(p, _)| matches!(p, PassId::Voxelize | PassId::VoxelizeClear | PassId::VoxelizeCopy)).map(|(_, ms)| ms).sum::<f64>();
    h.render(&scene, &s, 1).expect("render");
    let whole = ms(&h);
    let mut moves = Vec::new();
    for k in 0..4 {
        scene.nodes[node].local = glam::DAffine3::from_translation(DVec3::new(-4.0 + k as f64, 0.5, 0.0));
        h.render(&scene, &s, 1).expect("render");
        moves.push(ms(&h));
    }
    h.finish().expect("finish");
    eprintln!("sponza + a moving box, GI voxelization GPU ms: whole scene {whole:.2}; moves {moves:.2?} (the first voxelizes the static instances once more); dynamic voxelizations {}", h.renderer.gi_dynamic_voxelizations());
}
