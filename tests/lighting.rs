//! Lighting models and many lights: PBR (Cook-Torrance) goldens and semantic checks on a lone
//! sphere; later sections add tiled light culling, cascaded and spot shadows, parallax.
mod common;
use glam::{DAffine3, DVec3, Vec3};
use image::RgbaImage;
use voxen::render::headless::Headless;
use voxen::scene::demo::demo_scene;
use voxen::scene::light::Light;
use voxen::scene::material::Material;
use voxen::scene::model::{Model, Node};
use voxen::scene::{primitives, Camera, Scene};
use voxen::settings::{DebugChannel, RenderSettings, Shading, View};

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
    common::golden::check("lighting_pbr_demo", &img, 0.02).unwrap_or_else(|e| panic!("{e}"));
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
