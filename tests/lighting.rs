//! Lighting models and many lights: PBR (Cook-Torrance) goldens and semantic checks on a lone
//! sphere; later sections add tiled light culling, cascaded and spot shadows, parallax.
mod common;
use glam::{DAffine3, DVec3, Vec3};
use image::RgbaImage;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::demo::demo_scene;
use voxen::scene::light::Light;
use voxen::scene::material::Material;
use voxen::scene::model::{Model, Node};
use voxen::scene::{primitives, Camera, Scene};
use voxen::settings::{DebugChannel, RenderSettings, Shading, View};


/// Stated effect sizes: the fraction of pixels each golden must change visibly (FLIP > 0.1)
/// against the same render without the effect. Measured on lavapipe: PBR vs Blinn-Phong 32.9%,
/// cascaded shadows vs none 2.43%, spot shadow vs none 0.78%, parallax 23.2%; the bounds are
/// about half of that.
const PBR_VISIBLE: f32 = 0.15;
const CSM_VISIBLE: f32 = 0.012;
const SPOT_VISIBLE: f32 = 0.004;
const PARALLAX_VISIBLE: f32 = 0.10;

fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
}

/// Only the lighting itself: no shadows, SSAO or FXAA (they would blur what is measured).
fn plain(shading: Shading) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.lighting.shading = shading;
    s.shadow.enabled = false;
    s.ssao.enabled = false;
    s.fxaa.enabled = false;
    s
}

/// A unit sphere at the origin with one material, lit by one directional light travelling
/// along `light_dir`, seen from +Z.
fn sphere_scene(albedo: [f32; 3], metallic: f32, roughness: f32, light_dir: Vec3, intensity: f32) -> Scene {
    let mut s = Scene::new("sphere");
    let mut m = Material { name: "m".into(), base_color: [albedo[0], albedo[1], albedo[2], 1.0], metallic, roughness, ..Default::default() };
    m.derive_blinn_phong();
    s.materials = vec![m];
    let mut mesh = primitives::sphere(1.0, 96, 48);
    mesh.material = 0;
    s.meshes = vec![mesh];
    s.nodes = vec![Node::new("sphere", DAffine3::IDENTITY).with_meshes(vec![0])];
    s.models = vec![Model::new("sphere", vec![0])];
    let mut sun = Light::directional("sun", light_dir, Vec3::ONE, intensity);
    sun.ambient = Vec3::ZERO;
    s.lights = vec![sun];
    s.ambient = Vec3::splat(0.02);
    s.cameras = vec![Camera::look_at("main", DVec3::new(0.0, 0.0, 3.2), DVec3::ZERO, 50f32.to_radians())];
    s
}

/// Pixels of the sphere (non-zero albedo in the xray view of the same sphere made white).
fn sphere_mask(h: &mut Headless, scene: &Scene) -> Vec<bool> {
    let s = RenderSettings { view: View::Xray(DebugChannel::Albedo), ..plain(Shading::Pbr) };
    let mut white = scene.clone();
    white.materials[0].base_color = [1.0; 4];
    h.finish().expect("finish");
    h.renderer.set_scene(&white, &s).expect("upload");
    let img = h.render(&white, &s, 1).expect("albedo");
    h.finish().expect("finish");
    h.renderer.set_scene(scene, &s).expect("upload");
    img.pixels().map(|p| p[0] > 0 || p[1] > 0 || p[2] > 0).collect()
}

#[test]
fn pbr_goldens_of_the_demo_and_damaged_helmet() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    let pbr = RenderSettings { lighting: voxen::settings::LightingSettings { shading: Shading::Pbr, ..Default::default() }, ..Default::default() };
    h.renderer.set_scene(&scene, &pbr).expect("upload");
    let img = h.render(&scene, &pbr, 1).expect("render");
    let bp = h.render(&scene, &RenderSettings::default(), 1).expect("render");
    let differ = img.pixels().zip(bp.pixels()).filter(|(a, b)| (luminance(a) - luminance(b)).abs() > 4.0).count();
    assert!(differ > 500, "PBR shading differs from Blinn-Phong: {differ} pixels");
    common::golden::check_effect("lighting_pbr_demo", &img, &bp, PBR_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    if let Some(assets) = common::assets() {
        let path = assets.join("gltf_samples/DamagedHelmet/glTF/DamagedHelmet.gltf");
        let mut helmet = voxen::scene::load_scene_blocking(&path).expect("DamagedHelmet");
        helmet.add_default_lighting_and_camera();
        let mut hh = Headless::new(&gpu, 128, 128).expect("headless");
        hh.renderer.set_scene(&helmet, &pbr).expect("upload");
        let img = hh.render(&helmet, &pbr, 1).expect("render");
        common::golden::check("lighting_pbr_damaged_helmet", &img, 0.03).unwrap_or_else(|e| panic!("{e}"));
        hh.finish().expect("finish");
    }
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// The specular highlight of a black dielectric sphere: its peak falls and it widens as
/// roughness grows (GGX lobe), and the PBR mode renders no NaN (black holes) at roughness 0 or
/// at grazing light/view angles.
#[test]
fn pbr_highlight_falls_and_widens_with_roughness_and_is_finite_at_extremes() {
    let Some(gpu) = common::gpu() else { return };
    let mut h = Headless::new(&gpu, 96, 96).expect("headless");
    let s = plain(Shading::Pbr);
    // Light from behind the camera's upper left: the highlight sits inside the disc.
    let dir = Vec3::new(0.35, -0.35, -1.0);
    let mut prev: Option<(f32, usize)> = None;
    for &r in [0.12f32, 0.25, 0.5].iter() {
        let scene = sphere_scene([0.0; 3], 0.0, r, dir, 1.0);
        let mask = sphere_mask(&mut h, &scene);
        let img = h.render(&scene, &s, 1).expect("render");
        img.save(common::out_dir().join(format!("pbr_roughness_{r}.png"))).ok();
        let lum: Vec<f32> = img.pixels().zip(&mask).filter(|(_, &m)| m).map(|(p, _)| luminance(p)).collect();
        let peak = lum.iter().copied().fold(0.0, f32::max);
        let wide = lum.iter().filter(|&&l| l > peak * 0.5).count();
        assert!(peak < 250.0, "highlight must not clip (r {r}): {peak}");
        if let Some((pp, pw)) = prev {
            assert!(peak < pp - 2.0, "peak falls with roughness: r {r} peak {peak} vs {pp}");
            assert!(wide > pw, "highlight widens with roughness: r {r} {wide} px vs {pw}");
        }
        prev = Some((peak, wide));
    }
    // Extremes: roughness 0 (clamped, no division by zero), dielectric and metal, light at a
    // right angle to the view (the terminator and the silhouette are grazing for l and v).
    for (metallic, dir) in [(0.0, Vec3::new(-1.0, 0.0, 0.0)), (1.0, Vec3::new(-1.0, 0.0, 0.0)), (1.0, Vec3::new(0.0, 0.0, -1.0))] {
        let scene = sphere_scene([0.6, 0.6, 0.6], metallic, 0.0, dir, 2.0);
        let mask = sphere_mask(&mut h, &scene);
        let img: RgbaImage = h.render(&scene, &s, 1).expect("render");
        let inside = mask.iter().filter(|&&m| m).count();
        // NaN/Inf is replaced by black at the end of the lighting pass; ambient keeps every
        // finite sphere pixel above black.
        let black = img.pixels().zip(&mask).filter(|(p, &m)| m && p[0] == 0 && p[1] == 0 && p[2] == 0).count();
        assert!(inside > 2000 && black == 0, "metallic {metallic} light {dir}: {black} black of {inside} sphere pixels");
    }
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

fn with_scattered_lights(mut scene: Scene, n: usize) -> Scene {
    let lights = voxen::scene::light::scatter_point_lights(&scene.bounds(), n, voxen::scene::light::SCATTER_CUTOFF);
    scene.lights.extend(lights);
    scene
}

fn culling(mode: voxen::settings::LightCulling, base: RenderSettings) -> RenderSettings {
    RenderSettings { light_culling: voxen::settings::LightCullingSettings { mode, ..base.light_culling }, ..base }
}

fn passes(h: &Headless) -> Vec<PassId> {
    h.renderer.gpu_timings().iter().map(|(p, _)| *p).collect()
}

/// 256 scattered point lights (plus the demo's own): tiled culling gives the same image as
/// looping over every light per pixel (the culling is conservative and the light range is
/// windowed the same way in both), in Blinn-Phong and PBR; the heat map shows real culling.
#[test]
fn tiled_culling_of_256_lights_matches_brute_force() {
    let Some(gpu) = common::gpu() else { return };
    // The demo at night: its own lights kept (they still count) but the sun dimmed, so the
    // scattered lights dominate.
    let mut night = demo_scene();
    night.lights[0].intensity = 0.15;
    let scene = with_scattered_lights(night.clone(), 256);
    assert_eq!(scene.lights.len(), 261);
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    let mut base = RenderSettings { fxaa: voxen::settings::FxaaSettings { enabled: false, ..Default::default() }, ..Default::default() };
    base.light_culling.cutoff = voxen::scene::light::SCATTER_CUTOFF;
    h.renderer.set_scene(&scene, &base).expect("upload");
    use voxen::settings::LightCulling;
    let few = h.render(&night, &base, 1).expect("render");
    assert!(!passes(&h).contains(&PassId::LightCull), "Auto: 5 lights are not culled");
    for shading in [Shading::BlinnPhong, Shading::Pbr] {
        let s = RenderSettings { lighting: voxen::settings::LightingSettings { shading, ..base.lighting }, ..base };
        let tiled = h.render(&scene, &culling(LightCulling::Auto, s), 1).expect("tiled");
        assert!(passes(&h).contains(&PassId::LightCull), "Auto: 261 lights are culled");
        let brute = h.render(&scene, &culling(LightCulling::Off, s), 1).expect("brute");
        assert!(!passes(&h).contains(&PassId::LightCull));
        let max_diff = tiled.pixels().zip(brute.pixels()).map(|(a, b)| (0..3).map(|c| (a[c] as i32 - b[c] as i32).abs()).max().unwrap_or(0)).max().unwrap_or(0);
        let flip = common::golden::flip_pair(&format!("tiled_vs_brute_{shading:?}"), &tiled, &brute);
        assert!(max_diff <= 2 && flip.mean < 0.005, "{shading:?}: tiled vs brute force: max channel diff {max_diff}, mean FLIP {}", flip.mean);
        if shading == Shading::BlinnPhong {
            // The scattered lights are visible at all.
            let lit = tiled.pixels().zip(few.pixels()).filter(|(a, b)| luminance(a) > luminance(b) + 10.0).count();
            assert!(lit > 1000, "scattered lights light the scene: {lit} brighter pixels");
            common::golden::check("lighting_tiled_256", &tiled, 0.02).unwrap_or_else(|e| panic!("{e}"));
        }
    }
    // An orthographic camera: tile frusta are boxes, not pyramids through the camera.
    let mut ortho = scene.clone();
    ortho.cameras[0].projection = voxen::scene::Projection::Orthographic { half_height: 6.0, near: 0.1, far: 40.0 };
    let tiled = h.render(&ortho, &culling(LightCulling::Tiled, base), 1).expect("tiled");
    let brute = h.render(&ortho, &culling(LightCulling::Off, base), 1).expect("brute");
    let max_diff = tiled.pixels().zip(brute.pixels()).map(|(a, b)| (0..3).map(|c| (a[c] as i32 - b[c] as i32).abs()).max().unwrap_or(0)).max().unwrap_or(0);
    assert!(max_diff <= 2, "orthographic camera: tiled vs brute force max channel diff {max_diff}");
    // Heat map: tiles hold different numbers of lights, none overflows, and fewer than all.
    let mut heat_settings = RenderSettings { view: View::Xray(DebugChannel::LightTiles), ..culling(LightCulling::Tiled, base) };
    heat_settings.light_culling.heat_max = 200;
    let heat = h.render(&scene, &heat_settings, 1).expect("heat");
    assert!(passes(&h).contains(&PassId::LightTilesView));
    let mut colours: Vec<[u8; 3]> = heat.pixels().map(|p| [p[0], p[1], p[2]]).collect();
    colours.sort_unstable();
    colours.dedup();
    heat.save(common::out_dir().join("light_tiles_heat.png")).ok();
    let white = heat.pixels().filter(|p| p[0] == 255 && p[1] == 255 && p[2] == 255).count();
    assert!(colours.len() >= 8 && white == 0, "{} heat colours, {white} overflow pixels", colours.len());
    common::golden::check("lighting_light_tiles", &heat, 0.02).unwrap_or_else(|e| panic!("{e}"));
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

fn cascaded(base: RenderSettings, snap: bool) -> RenderSettings {
    RenderSettings { cascades: voxen::settings::CascadeSettings { enabled: true, snap, ..base.cascades }, ..base }
}

/// Cascaded shadow maps on the demo: a golden, shadows present, >= 3 cascades visible in the
/// cascades xray, and no shimmer: moving the main (culling) camera, which the cascades are
/// fitted to, by fractions of a texel leaves the image of the fixed viewing camera unchanged
/// when the cascades are snapped to their texel grid, and changes shadow edges when not.
#[test]
fn cascaded_shadows_golden_cascades_view_and_no_shimmer() {
    let Some(gpu) = common::gpu() else { return };
    let mut scene = demo_scene();
    // The viewing camera is a copy of "main"; scene.main_camera (0) is moved below.
    scene.cameras.push(scene.cameras[0].clone());
    scene.active_camera = 2;
    let mut h = Headless::new(&gpu, 160, 90).expect("headless");
    let base = RenderSettings { fxaa: voxen::settings::FxaaSettings { enabled: false, ..Default::default() }, ..Default::default() };
    h.renderer.set_scene(&scene, &base).expect("upload");
    let csm = h.render(&scene, &cascaded(base, true), 1).expect("render");
    let no_shadow = h.render(&scene, &RenderSettings { shadow: voxen::settings::ShadowSettings { enabled: false, ..base.shadow }, ..base }, 1).expect("render");
    let darker = csm.pixels().zip(no_shadow.pixels()).filter(|(a, b)| luminance(a) + 8.0 < luminance(b)).count();
    assert!(darker > 150, "cascaded shadows darken {darker} pixels");
    common::golden::check_effect("lighting_csm", &csm, &no_shadow, CSM_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    let view = h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Cascades), ..cascaded(base, true) }, 1).expect("render");
    let dominant = |c: usize| view.pixels().filter(|p| (0..3).all(|k| k == c || p[c] as i32 > p[k] as i32 + 25)).count();
    let yellow = view.pixels().filter(|p| p[0] as i32 > p[2] as i32 + 40 && p[1] as i32 > p[2] as i32 + 40).count();
    let shown = [dominant(0), dominant(1), dominant(2), yellow].iter().filter(|&&n| n > 30).count();
    eprintln!("cascades: red {} green {} blue {} yellow {yellow}", dominant(0), dominant(1), dominant(2));
    assert!(shown >= 3, "cascades visible: red {} green {} blue {} yellow {yellow}", dominant(0), dominant(1), dominant(2));
    common::golden::check("lighting_csm_cascades", &view, 0.02).unwrap_or_else(|e| panic!("{e}"));
    // Shimmer: texel of cascade 1 (the nearest one on screen) in world units.
    let cam0 = scene.cameras[0].clone();
    let texel = {
        let c = voxen::settings::CascadeSettings::default();
        let b = scene.bounds();
        let fit = voxen::render::cascade_setup::fit_cascades(&cam0, 16.0 / 9.0, glam::DVec3::new(0.55, -1.0, -0.3), b.center(), b.radius(), &c).expect("fit");
        fit.texel_world[1] as f64
    };
    for snap in [true, false] {
        let s = cascaded(base, snap);
        scene.cameras[0] = cam0.clone();
        let first = h.render(&scene, &s, 1).expect("render");
        let mut changed = 0;
        let mut rerendered = 0;
        for k in 1..=6 {
            scene.cameras[0].position = cam0.position + DVec3::new(0.37, 0.11, -0.23) * texel * k as f64;
            let moved = h.render(&scene, &s, 1).expect("render");
            rerendered += passes(&h).contains(&PassId::Shadow) as usize;
            changed = changed.max(common::changed_pixels(&first, &moved, 2));
        }
        // Snapped, the atlas is re-rendered when a cascade crosses a whole texel (the moves reach
        // 2.2 texels of cascade 1 and more of cascade 0), and those re-renders must not show.
        assert!(rerendered >= 1, "snap {snap}: the shadow map was never re-rendered");
        eprintln!("snap {snap}: up to {changed} pixels changed (cascade-1 texel {texel} m)");
        if snap {
            assert!(changed <= 3, "snapped cascades: {changed} pixels change under sub-texel camera motion (shimmer)");
        } else {
            assert!(changed >= 20, "unsnapped cascades must shimmer for this test to mean anything: {changed} pixels changed");
        }
    }
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// A floor, a box above it and a shadow-casting spot light straight above the box (no
/// directional light), seen from the side.
fn spot_scene(occluder: bool, casts_shadow: bool) -> Scene {
    let mut s = Scene::new("spot");
    let mut m = Material { name: "grey".into(), base_color: [0.7, 0.7, 0.7, 1.0], roughness: 0.8, ..Default::default() };
    m.derive_blinn_phong();
    s.materials = vec![m];
    s.meshes = vec![primitives::plane(10.0, 10.0, 4, 4, 1.0), primitives::cube(0.5)];
    let mut nodes = vec![Node::new("floor", DAffine3::IDENTITY).with_meshes(vec![0])];
    if occluder {
        nodes.push(Node::new("box", DAffine3::from_translation(DVec3::new(0.0, 1.0, 0.0))).with_meshes(vec![1]));
    }
    s.models = vec![Model::new("spot", (0..nodes.len()).collect())];
    s.nodes = nodes;
    let mut spot = Light::spot("spot", DVec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 0.35, 0.5, Vec3::ONE, 6.0);
    spot.casts_shadow = casts_shadow;
    s.lights = vec![spot];
    s.ambient = Vec3::splat(0.05);
    s.cameras = vec![Camera::look_at("main", DVec3::new(0.0, 6.0, 6.0), DVec3::ZERO, 50f32.to_radians())];
    s
}

/// Spot-light shadow maps: the floor under the box (inside the cone) is darker with the
/// box's shadow than without the box or with the spot's shadow off; lit floor elsewhere in the
/// cone is unchanged; a golden.
#[test]
fn spot_light_shadow_darkens_the_floor_behind_an_occluder() {
    let Some(gpu) = common::gpu() else { return };
    let (w, hgt) = (160u32, 90u32);
    let mut h = Headless::new(&gpu, w, hgt).expect("headless");
    let s = plain(Shading::BlinnPhong);
    let s = RenderSettings { shadow: voxen::settings::ShadowSettings { enabled: true, ..s.shadow }, ..s };
    let mut render = |scene: &Scene| {
        h.finish().expect("finish");
        h.renderer.set_scene(scene, &s).expect("upload");
        h.render(scene, &s, 1).expect("render")
    };
    let shadowed = render(&spot_scene(true, true));
    let unshadowed = render(&spot_scene(true, false));
    let empty = render(&spot_scene(false, true));
    let px = |scene: &Scene, p: DVec3| {
        let cam = &scene.cameras[0];
        let clip = cam.view_proj_relative(w as f32 / hgt as f32) * cam.relative(p).extend(1.0);
        let ndc = clip / clip.w;
        (((ndc.x * 0.5 + 0.5) * w as f32) as u32, ((ndc.y * 0.5 + 0.5) * hgt as f32) as u32)
    };
    let scene = spot_scene(true, true);
    // Floor under the box, a little towards the camera so the box does not hide it.
    let (x, y) = px(&scene, DVec3::new(0.0, 0.0, 0.12));
    let l = |img: &RgbaImage| luminance(img.get_pixel(x, y));
    assert!(l(&shadowed) + 25.0 < l(&unshadowed) && l(&shadowed) + 25.0 < l(&empty), "under the box: {} vs no shadow {} vs no box {}", l(&shadowed), l(&unshadowed), l(&empty));
    // Inside the cone but outside the box's shadow: the same with or without shadows.
    let (x2, y2) = px(&scene, DVec3::new(1.0, 0.0, 0.9));
    let (a, b) = (luminance(shadowed.get_pixel(x2, y2)), luminance(unshadowed.get_pixel(x2, y2)));
    assert!(a > 60.0 && (a - b).abs() <= 2.0, "lit floor in the cone: {a} vs {b}");
    common::golden::check_effect("lighting_spot_shadow", &shadowed, &unshadowed, SPOT_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// A 2x2 wall (quad facing +Z) at the origin with one material, seen from `angle` radians
/// off its normal (rotating about Y) at distance 3, lit from the front.
fn wall_scene(textures: Vec<voxen::scene::TextureData>, maps: (usize, Option<usize>, Option<usize>), height_scale: f32, angle: f64) -> Scene {
    use voxen::scene::TextureRef;
    let mut s = Scene::new("wall");
    s.textures = textures.into_iter().map(Some).collect();
    let mut m = Material { name: "wall".into(), base_color: [1.0; 4], roughness: 0.8, ..Default::default() };
    m.derive_blinn_phong();
    m.maps.base_color = Some(TextureRef::new(maps.0, false));
    m.maps.normal = maps.1.map(|i| TextureRef::new(i, false));
    m.maps.height = maps.2.map(|i| TextureRef::new(i, false));
    m.height_scale = height_scale;
    s.materials = vec![m];
    s.meshes = vec![primitives::quad(2.0, 2.0)];
    s.nodes = vec![Node::new("wall", DAffine3::IDENTITY).with_meshes(vec![0])];
    s.models = vec![Model::new("wall", vec![0])];
    let mut sun = Light::directional("sun", Vec3::new(0.3, -0.4, -1.0), Vec3::ONE, 1.5);
    sun.ambient = Vec3::splat(0.1);
    s.lights = vec![sun];
    let eye = DVec3::new(3.0 * angle.sin(), 0.0, 3.0 * angle.cos());
    s.cameras = vec![Camera::look_at("main", eye, DVec3::ZERO, 40f32.to_radians())];
    s
}

fn parallax(on: bool) -> RenderSettings {
    RenderSettings { parallax: voxen::settings::ParallaxSettings { enabled: on, ..Default::default() }, ..plain(Shading::BlinnPhong) }
}

/// Steep parallax / parallax occlusion mapping: on a wall whose height map is flat at depth 1,
/// the albedo xray (a texture encoding u in red) shows the uv shift directly: zero at normal
/// incidence, growing with the view angle (tan θ · scale). Disabled, a material with a height
/// map renders exactly like one without. A golden of the demo's tile textures on a wall at a
/// grazing view.
#[test]
fn parallax_shift_grows_with_view_angle_and_off_matches_no_parallax() {
    let Some(gpu) = common::gpu() else { return };
    let (w, hgt) = (96u32, 96u32);
    let mut h = Headless::new(&gpu, w, hgt).expect("headless");
    let uv_tex = voxen::scene::TextureData::from_fn("uv", 256, 256, |x, y| [x as u8, y as u8, 0, 255]);
    let deep = voxen::scene::TextureData::from_fn("deep", 4, 4, |_, _| [0, 0, 0, 255]);
    let mut render = |scene: &Scene, s: &RenderSettings| {
        h.finish().expect("finish");
        h.renderer.set_scene(scene, s).expect("upload");
        h.render(scene, s, 1).expect("render")
    };
    let albedo = |on: bool| RenderSettings { view: View::Xray(DebugChannel::Albedo), ..parallax(on) };
    let mut shifts = Vec::new();
    for deg in [0.0f64, 30.0, 55.0] {
        let scene = wall_scene(vec![uv_tex.clone(), deep.clone()], (0, None, Some(1)), 0.1, deg.to_radians());
        let (on, off) = (render(&scene, &albedo(true)), render(&scene, &albedo(false)));
        let (c_on, c_off) = (on.get_pixel(w / 2, hgt / 2), off.get_pixel(w / 2, hgt / 2));
        shifts.push(((c_on[0] as i32 - c_off[0] as i32).abs(), (c_on[1] as i32 - c_off[1] as i32).abs()));
    }
    eprintln!("parallax uv shift (red, green levels) at 0/30/55 degrees: {shifts:?}");
    assert!(shifts[0].0 <= 1 && shifts[0].1 <= 1, "no shift at normal incidence: {shifts:?}");
    assert!(shifts[1].0 >= 4 && shifts[2].0 > shifts[1].0 + 4, "shift grows with the angle: {shifts:?}");
    // tan(55)/tan(30) = 2.47 (a linear shift in u, seen through the sRGB curve near u = 0.5).
    let ratio = shifts[2].0 as f32 / shifts[1].0 as f32;
    assert!((2.0..3.0).contains(&ratio), "shift follows tan(angle): {shifts:?}");
    assert!(shifts.iter().all(|s| s.1 <= 1), "rotating about Y shifts u only: {shifts:?}");
    // Off == no height map at all.
    let demo = demo_scene();
    let tiles: Vec<_> = demo.textures[0..3].iter().map(|t| t.clone().expect("demo texture")).collect();
    let grazing = 62f64.to_radians();
    let with_height = wall_scene(tiles.clone(), (0, Some(1), Some(2)), 0.03, grazing);
    let without = wall_scene(tiles.clone(), (0, Some(1), None), 0.03, grazing);
    let off = render(&with_height, &parallax(false));
    let none = render(&without, &parallax(false));
    assert_eq!(common::changed_pixels(&off, &none, 0), 0, "parallax off renders exactly like no height map");
    let on = render(&with_height, &parallax(true));
    let moved = common::changed_pixels(&on, &off, 8);
    assert!(moved > 300, "parallax visibly moves the tile pattern at a grazing view: {moved} pixels");
    common::golden::check_effect("lighting_parallax_wall", &on, &off, PARALLAX_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    on.save(common::out_dir().join("parallax_on.png")).ok();
    off.save(common::out_dir().join("parallax_off.png")).ok();
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}
