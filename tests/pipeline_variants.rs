//! Feature-keyed lighting pipelines (`render::pipeline_cache`): a frame creates exactly the
//! variant its inputs ask for, once; each feature's variant renders differently where the
//! feature matters (tiles: the same image, it only culls); a hot reload of `lighting.comp`
//! replaces every variant.
mod common;
use image::RgbaImage;
use voxen::render::headless::Headless;
use voxen::render::passes::lighting::LightingFeatures as F;
use voxen::scene::demo::demo_scene;
use voxen::settings::{LightCulling, RenderSettings};

fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
}

/// Pixels of `a` darker than in `b` by more than `by` (luminance, 0..255).
fn darker(a: &RgbaImage, b: &RgbaImage, by: f32) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| luminance(p) + by < luminance(q)).count()
}

fn max_diff(a: &RgbaImage, b: &RgbaImage) -> i32 {
    a.pixels().zip(b.pixels()).map(|(p, q)| (0..3).map(|c| (p[c] as i32 - q[c] as i32).abs()).max().unwrap_or(0)).max().unwrap_or(0)
}

/// Everything that feeds an optional lighting input off.
fn base() -> RenderSettings {
    let mut s = RenderSettings::default();
    s.shadow.enabled = false;
    s.cascades.enabled = false;
    s.ssao.enabled = false;
    s.fxaa.enabled = false;
    s.light_culling.mode = LightCulling::Off;
    s.light_culling.cutoff = voxen::scene::light::SCATTER_CUTOFF;
    s
}

fn sorted(mut v: Vec<F>) -> Vec<u32> {
    let mut b: Vec<u32> = v.drain(..).map(|f| f.bits()).collect();
    b.sort_unstable();
    b
}

#[test]
fn each_feature_creates_its_variant_once_and_changes_the_image_where_it_matters() {
    let Some(gpu) = common::gpu() else { return };
    let mut scene = demo_scene();
    let lights = voxen::scene::light::scatter_point_lights(&scene.bounds(), 48, voxen::scene::light::SCATTER_CUTOFF);
    scene.lights.extend(lights);
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    h.renderer.set_scene(&scene, &base()).expect("upload");
    assert!(h.renderer.lighting_variants().is_empty(), "no pipeline before a frame uses it");
    let render = |h: &mut Headless, s: &RenderSettings, want: F| {
        let before = sorted(h.renderer.lighting_variants());
        let img = h.render(&scene, s, 1).expect("render");
        let mut expected = before.clone();
        if !expected.contains(&want.bits()) {
            expected.push(want.bits());
            expected.sort_unstable();
        }
        assert_eq!(sorted(h.renderer.lighting_variants()), expected, "settings asking for {want:?} created exactly that variant");
        img
    };
    let plain = render(&mut h, &base(), F::empty());
    let shadow_s = RenderSettings { shadow: voxen::settings::ShadowSettings { enabled: true, ..base().shadow }, ..base() };
    let shadow = render(&mut h, &shadow_s, F::SHADOW);
    let atlas_s = RenderSettings { cascades: voxen::settings::CascadeSettings { enabled: true, ..shadow_s.cascades }, ..shadow_s };
    let atlas = render(&mut h, &atlas_s, F::SHADOW | F::ATLAS);
    let ao_s = RenderSettings { ssao: voxen::settings::SsaoSettings { enabled: true, ..base().ssao }, ..base() };
    let ao = render(&mut h, &ao_s, F::AO);
    let tiles_s = RenderSettings { light_culling: voxen::settings::LightCullingSettings { mode: LightCulling::Tiled, ..base().light_culling }, ..base() };
    let tiles = render(&mut h, &tiles_s, F::TILES);
    let ibl_s = RenderSettings { ibl: voxen::settings::IblSettings { enabled: true, ..base().ibl }, ..base() };
    let ibl = render(&mut h, &ibl_s, F::IBL);
    let gi_s = RenderSettings { gi: voxen::settings::GiSettings { mode: voxen::settings::GiMode::Vct, ..base().gi }, ..base() };
    // Anisotropic mips: their six chains are a variant of the trace (`gi_trace.comp`), not of
    // the lighting pass, which reads the traced image either way.
    let gi_s = RenderSettings { gi: voxen::settings::GiSettings { mips: voxen::settings::GiMips::Anisotropic, ..gi_s.gi }, ..gi_s };
    let gi = render(&mut h, &gi_s, F::GI);
    assert_eq!(h.renderer.gi_trace_variants(), [1], "the anisotropic trace variant, once");
    let gi_changed = gi.pixels().zip(plain.pixels()).filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 2)).count();
    assert!(gi_changed > 0, "the GI variant changed nothing");
    let gi_iso_s = RenderSettings { gi: voxen::settings::GiSettings { mips: voxen::settings::GiMips::Isotropic, ..gi_s.gi }, ..gi_s };
    let gi_iso = render(&mut h, &gi_iso_s, F::GI);
    assert_eq!(h.renderer.gi_trace_variants(), [0, 1], "the isotropic trace variant added");
    let aniso_changed = gi.pixels().zip(gi_iso.pixels()).filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 2)).count();
    assert!(aniso_changed > 0, "anisotropic mips traced like isotropic ones");
    let all_s = RenderSettings { ssao: ao_s.ssao, light_culling: tiles_s.light_culling, ibl: ibl_s.ibl, gi: gi_s.gi, ..atlas_s };
    render(&mut h, &all_s, F::all());
    // The same key again creates nothing new.
    render(&mut h, &shadow_s, F::SHADOW);
    assert_eq!(h.renderer.lighting_variants().len(), 8);

    let (n_shadow, n_ao, ao_brighter) = (darker(&shadow, &plain, 8.0), darker(&ao, &plain, 2.0), darker(&plain, &ao, 2.0));
    let atlas_changed = atlas.pixels().zip(shadow.pixels()).filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 2)).count();
    let n_atlas = darker(&atlas, &plain, 8.0);
    let tiles_diff = max_diff(&tiles, &plain);
    println!("darker with shadow {n_shadow}, with AO {n_ao} (brighter {ao_brighter}); with cascades {n_atlas}, cascades vs static map {atlas_changed} pixels; tiles vs all lights max diff {tiles_diff}");
    assert!(n_shadow > 150, "the shadow variant shadows: {n_shadow} pixels darker");
    assert!(n_ao > 30 && ao_brighter == 0, "the AO variant only occludes: {n_ao} pixels darker, {ao_brighter} brighter");
    assert!(n_atlas > 150 && atlas_changed > 20, "the atlas variant shadows from the cascades, not the static map: {n_atlas} pixels darker, {atlas_changed} differ from the static map");
    assert!(tiles_diff <= 2, "the tiled variant lights like the loop over every light: max channel diff {tiles_diff}");
    let ibl_changed = ibl.pixels().zip(plain.pixels()).filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 4)).count();
    assert!(ibl_changed > 500, "the IBL variant replaces the flat ambient: {ibl_changed} pixels changed");
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

#[test]
fn hot_reload_of_lighting_replaces_every_variant() {
    let Some(gpu) = common::gpu() else { return };
    let dir = common::shader_copy("variant_reload");
    let scene = demo_scene();
    let plain = base();
    let shadow_ao = RenderSettings { shadow: voxen::settings::ShadowSettings { enabled: true, ..plain.shadow }, ssao: voxen::settings::SsaoSettings { enabled: true, ..plain.ssao }, ..plain };
    let mut h = Headless::new(&gpu, 64, 36).expect("headless");
    h.renderer.set_scene(&scene, &plain).expect("upload");
    h.renderer.shaders_mut().set_dir(Some(dir.clone()));
    let black = |img: &RgbaImage| img.pixels().filter(|p| p[0] == 0 && p[1] == 0 && p[2] == 0).count();
    let before = [h.render(&scene, &plain, 1).expect("render"), h.render(&scene, &shadow_ao, 1).expect("render")];

    let file = dir.join("lighting.comp");
    let good = std::fs::read_to_string(&file).expect("read");
    let lit = "imageStore(hdr_out, p, vec4(finite_or_zero(color), 1.0));";
    assert!(good.contains(lit), "lighting.comp changed: update this test");
    // A broken edit names the file, line and the variant's defines; the old pipelines stay.
    std::thread::sleep(std::time::Duration::from_millis(20));
    std::fs::write(&file, good.replace(lit, "imageStore(hdr_out, p, vec4(color, 1.0) + undefined_symbol);")).expect("write");
    assert!(h.renderer.hot_reload().is_empty());
    let errors = h.renderer.shaders().errors();
    assert!(errors.iter().any(|e| e.0 == "lighting.comp" && e.1.contains("lighting.comp:") && e.1.contains("undefined_symbol")), "{errors:?}");
    assert_eq!(h.render(&scene, &plain, 1).expect("render").as_raw(), before[0].as_raw());
    // A valid edit reaches both variants: lit surfaces black (the sky keeps the background).
    std::thread::sleep(std::time::Duration::from_millis(20));
    std::fs::write(&file, good.replace(lit, "imageStore(hdr_out, p, vec4(0.0, 0.0, 0.0, 1.0));")).expect("write");
    let changed = h.renderer.hot_reload();
    assert_eq!(changed, ["lighting.comp"]);
    assert!(h.renderer.lighting_variants().is_empty(), "the reload rebuilt the pass with an empty cache");
    let after = [h.render(&scene, &plain, 1).expect("render"), h.render(&scene, &shadow_ao, 1).expect("render")];
    let n = (64 * 36) as usize;
    for (b, a) in before.iter().zip(&after) {
        assert!(black(a) > black(b) + n / 4, "black pixels {} -> {}", black(b), black(a));
    }
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}
