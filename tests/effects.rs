//! Shadows, SSAO and FXAA: golden images of a scene that shows each effect, semantic checks that
//! cannot be faked (a shadow darkens the floor behind an occluder, AO darkens a corner), and
//! turning an effect off removes its passes from the compiled graph.
mod common;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::demo::demo_scene;
use voxen::settings::{DebugChannel, RenderSettings, View};

/// Stated effect sizes: the fraction of pixels each effect's golden must change visibly (FLIP >
/// 0.1) against the same render without the effect. Measured on lavapipe: shadow 2.4%, FXAA
/// close-up 0.64%, fog 59%, rim 16.6%.
const SHADOW_VISIBLE: f32 = 0.015;
const FXAA_VISIBLE: f32 = 0.004;
const FOG_VISIBLE: f32 = 0.2;
const RIM_VISIBLE: f32 = 0.05;

fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
}

fn mean_lum(img: &image::RgbaImage) -> f32 {
    img.pixels().map(luminance).sum::<f32>() / (img.width() * img.height()) as f32
}

#[test]
fn shadow_and_ssao_goldens_and_effect() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    let all = RenderSettings::default();
    h.renderer.set_scene(&scene, &all).expect("upload");
    // The shadow golden shows shadows alone (no SSAO, no FXAA): not a copy of demo_final.
    let only_shadow = RenderSettings {
        ssao: voxen::settings::SsaoSettings { enabled: false, ..all.ssao },
        fxaa: voxen::settings::FxaaSettings { enabled: false, ..all.fxaa },
        ..all
    };
    let with = h.render(&scene, &only_shadow, 1).expect("render");
    let no_shadow = RenderSettings { shadow: voxen::settings::ShadowSettings { enabled: false, ..all.shadow }, ..only_shadow };
    let without = h.render(&scene, &no_shadow, 1).expect("render");
    assert!(!h.renderer.stats().culled_passes.contains(&PassId::Shadow));
    // Shadows only remove light.
    let darker = with.pixels().zip(without.pixels()).filter(|(a, b)| luminance(a) + 8.0 < luminance(b)).count();
    let brighter = with.pixels().zip(without.pixels()).filter(|(a, b)| luminance(a) > luminance(b) + 8.0).count();
    assert!(darker > 150, "a visible shadow: {darker} pixels darker");
    assert!(brighter < darker / 20, "shadows never add light: {brighter} brighter");
    common::golden::check_effect("effects_shadow", &with, &without, SHADOW_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    let ao = h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::SsaoBlur), ..all }, 1).expect("ao");
    // Ambient visibility: mostly open (white), with occluded contact regions.
    let occluded = ao.pixels().filter(|p| p[0] < 235).count();
    let min = ao.pixels().map(|p| p[0]).min().unwrap_or(255);
    assert!(mean_lum(&ao) > 200.0 && occluded > 20 && min < 220, "mean {} occluded {occluded} min {min}", mean_lum(&ao));
    common::golden::check("effects_ssao", &ao, 0.02).unwrap_or_else(|e| panic!("{e}"));
    let map = h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::ShadowMap), ..all }, 1).expect("map");
    common::golden::check("effects_shadow_map", &map, 0.02).unwrap_or_else(|e| panic!("{e}"));
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

#[test]
fn disabled_effects_are_not_in_the_graph_and_the_static_map_is_reused() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let mut h = Headless::new(&gpu, 64, 36).expect("headless");
    let all = RenderSettings::default();
    h.renderer.set_scene(&scene, &all).expect("upload");
    h.render(&scene, &all, 1).expect("render");
    let full = h.renderer.stats().live_passes;
    let names = passes(&h);
    assert!(names.contains(&PassId::Shadow) && names.contains(&PassId::Ssao) && names.contains(&PassId::SsaoBlur), "{names:?}");
    // Second frame: the static shadow map is not re-rendered.
    h.render(&scene, &all, 1).expect("render");
    let names = passes(&h);
    assert!(!names.contains(&PassId::Shadow), "static map reused: {names:?}");
    assert_eq!(h.renderer.stats().live_passes, full - 1);
    // Auto-refresh renders it every frame.
    let auto = RenderSettings { shadow: voxen::settings::ShadowSettings { auto_refresh: true, ..all.shadow }, ..all };
    h.render(&scene, &auto, 1).expect("render");
    assert!(passes(&h).contains(&PassId::Shadow));
    // Everything off: none of their passes exists.
    let off = RenderSettings {
        shadow: voxen::settings::ShadowSettings { enabled: false, ..all.shadow },
        ssao: voxen::settings::SsaoSettings { enabled: false, ..all.ssao },
        fxaa: voxen::settings::FxaaSettings { enabled: false, ..all.fxaa },
        sky: voxen::settings::SkySettings { enabled: false, ..all.sky },
        ..all
    };
    h.render(&scene, &off, 1).expect("render");
    assert_eq!(passes(&h), vec![PassId::Gbuffer, PassId::Lighting, PassId::Tonemap, PassId::Readback]);
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// Sum of absolute horizontal luminance steps: what aliasing adds and anti-aliasing removes.
fn edge_energy(img: &image::RgbaImage) -> f32 {
    let mut e = 0.0;
    for y in 0..img.height() {
        for x in 1..img.width() {
            e += (luminance(img.get_pixel(x, y)) - luminance(img.get_pixel(x - 1, y))).abs();
        }
    }
    e
}

#[test]
fn fxaa_smooths_aliased_edges_and_shows_them() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    let on = RenderSettings::default();
    h.renderer.set_scene(&scene, &on).expect("upload");
    let aa = h.render(&scene, &on, 1).expect("render");
    assert!(passes(&h).contains(&PassId::Fxaa));
    let off = RenderSettings { fxaa: voxen::settings::FxaaSettings { enabled: false, ..on.fxaa }, ..on };
    let raw = h.render(&scene, &off, 1).expect("render");
    assert!(!passes(&h).contains(&PassId::Fxaa));
    let (e_aa, e_raw) = (edge_energy(&aa), edge_energy(&raw));
    assert!(e_aa < e_raw * 0.97, "FXAA lowers edge energy: {e_aa} vs {e_raw}");
    // Only edges change: most pixels are identical.
    let same = aa.pixels().zip(raw.pixels()).filter(|(a, b)| a == b).count();
    assert!(same * 100 > (aa.width() * aa.height()) as usize * 40, "{same} identical pixels");
    let edges = RenderSettings { fxaa: voxen::settings::FxaaSettings { show_edges: true, ..on.fxaa }, ..on };
    let shown = h.render(&scene, &edges, 1).expect("render");
    let red = shown.pixels().filter(|p| p[0] == 255 && p[1] == 0 && p[2] == 0).count();
    let changed = aa.pixels().zip(raw.pixels()).filter(|(a, b)| a != b).count();
    assert!(red > 0 && red >= changed / 2, "edges shown {red}, pixels FXAA changed {changed}");
    common::golden::check("effects_fxaa_edges", &shown, 0.02).unwrap_or_else(|e| panic!("{e}"));
    // The FXAA golden is a close-up of the striped sphere's silhouette, where the effect is
    // visible (the full demo view with FXAA is demo_final).
    let mut close = scene.clone();
    close.cameras.push(voxen::scene::Camera::look_at("fxaa_close", glam::DVec3::new(1.6, 1.3, 2.6), glam::DVec3::new(0.0, 0.8, 0.0), 22f32.to_radians()));
    close.active_camera = close.cameras.len() - 1;
    let aa_close = h.render(&close, &on, 1).expect("render");
    let raw_close = h.render(&close, &off, 1).expect("render");
    common::golden::check_effect("effects_fxaa", &aa_close, &raw_close, FXAA_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

#[test]
fn fog_and_rim_light() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    let base = RenderSettings { fxaa: voxen::settings::FxaaSettings { enabled: false, ..Default::default() }, ..Default::default() };
    h.renderer.set_scene(&scene, &base).expect("upload");
    let clear = h.render(&scene, &base, 1).expect("render");
    let fog_color = [0.9f32, 0.2, 0.2];
    let foggy = RenderSettings {
        atmosphere: voxen::settings::AtmosphereSettings { fog: true, fog_color, fog_density: 0.12, fog_exponent: 1.5, ..base.atmosphere },
        ..base
    };
    let fogged = h.render(&scene, &foggy, 1).expect("render");
    // Fog pulls geometry towards its (red) colour, the far floor (upper rows) more than the near.
    let redness = |img: &image::RgbaImage, y: u32| (0..img.width()).map(|x| img.get_pixel(x, y)[0] as f32 - img.get_pixel(x, y)[2] as f32).sum::<f32>() / img.width() as f32;
    let (far, near) = (redness(&fogged, 40) - redness(&clear, 40), redness(&fogged, 88) - redness(&clear, 88));
    assert!(far > near && far > 20.0, "fog: far row +{far}, near row +{near}");
    // The sky is not fogged.
    assert_eq!(fogged.get_pixel(80, 2), clear.get_pixel(80, 2));
    common::golden::check_effect("effects_fog", &fogged, &clear, FOG_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    let rimmed = RenderSettings { atmosphere: voxen::settings::AtmosphereSettings { rim: true, rim_multiplier: 1.5, ..base.atmosphere }, ..base };
    let rim = h.render(&scene, &rimmed, 1).expect("render");
    let brighter = rim.pixels().zip(clear.pixels()).filter(|(a, b)| luminance(a) > luminance(b) + 6.0).count();
    let darker = rim.pixels().zip(clear.pixels()).filter(|(a, b)| luminance(a) + 1.0 < luminance(b)).count();
    assert!(brighter > 100 && darker == 0, "rim: {brighter} brighter, {darker} darker");
    common::golden::check_effect("effects_rim", &rim, &clear, RIM_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// The passes of the last read-back frame, in order.
fn passes(h: &Headless) -> Vec<PassId> {
    h.renderer.gpu_timings().iter().map(|(p, _)| *p).collect()
}
