//! Image-based lighting (passes::ibl + lighting's WITH_IBL): DamagedHelmet and Avocado goldens
//! with IBL, each visibly different from the IBL-off render inside the object's mask; metals
//! are no longer dark; the environment maps are made once and re-made only when the sky
//! changes. The SH / BRDF-LUT maths are unit-tested on the CPU in src/render/ibl.rs.
mod common;
use image::RgbaImage;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::Scene;
use voxen::settings::{DebugChannel, RenderSettings, Shading, View};

/// Stated effect sizes inside the object mask, IBL on vs off (FLIP p99; measured on lavapipe
/// at 96x96: DamagedHelmet 0.86, Avocado 0.73; the bounds are about half).
const HELMET_P99: f32 = 0.43;
const AVOCADO_P99: f32 = 0.36;
/// Mean luminance over the helmet's mask rises by at least this factor with IBL (measured
/// 1.93x, 65.7 -> 126.7 of 255): its metal parts reflect the sky instead of the flat ambient.
const HELMET_BRIGHTER: f32 = 1.45;

const SIZE: u32 = 96;

fn pbr(ibl: bool) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.lighting.shading = Shading::Pbr;
    s.ssao.enabled = false;
    s.fxaa.enabled = false;
    s.ibl.enabled = ibl;
    s
}

fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
}

/// FLIP per pixel of `test` against `reference`.
fn flip_values(reference: &RgbaImage, test: &RgbaImage) -> Vec<f32> {
    let (r, t) = (common::golden::to_rgb(reference), common::golden::to_rgb(test));
    let (w, h) = r.dimensions();
    let err = nv_flip::flip(nv_flip::FlipImageRgb8::with_data(w, h, r.as_raw()), nv_flip::FlipImageRgb8::with_data(w, h, t.as_raw()), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    err.to_vec()
}

/// The p99 of `values` where `mask` is set.
fn masked_p99(values: &[f32], mask: &[bool]) -> f32 {
    let mut v: Vec<f32> = values.iter().zip(mask).filter(|(_, &m)| m).map(|(v, _)| *v).collect();
    assert!(!v.is_empty(), "empty mask");
    v.sort_by(|a, b| a.total_cmp(b));
    v[((v.len() - 1) as f32 * 0.99) as usize]
}

fn mean_luminance(img: &RgbaImage, mask: &[bool]) -> f32 {
    let (sum, n) = img.pixels().zip(mask).filter(|(_, &m)| m).fold((0.0, 0.0), |(s, n), (p, _)| (s + luminance(p), n + 1.0));
    sum / n
}

/// Renders `scene` with IBL off and on and its object mask (non-zero depth in the depth xray).
fn off_on_mask(gpu: &voxen::vk::Gpu, scene: &Scene) -> (RgbaImage, RgbaImage, Vec<bool>) {
    let mut h = Headless::new(gpu, SIZE, SIZE).expect("headless");
    h.renderer.set_scene(scene, &pbr(false)).expect("upload");
    let off = h.render(scene, &pbr(false), 1).expect("render off");
    let on = h.render(scene, &pbr(true), 1).expect("render on");
    let depth = h.render(scene, &RenderSettings { view: View::Xray(DebugChannel::Depth), ..pbr(false) }, 1).expect("depth");
    h.finish().expect("finish");
    let mask = depth.pixels().map(|p| p[0] > 0).collect();
    (off, on, mask)
}

fn load(name: &str) -> Option<Scene> {
    let assets = common::assets()?;
    let mut s = voxen::scene::load_scene_blocking(&assets.join(format!("gltf_samples/{name}/glTF/{name}.gltf"))).expect(name);
    s.add_default_lighting_and_camera();
    Some(s)
}

#[test]
fn ibl_goldens_of_damaged_helmet_and_avocado_light_the_objects() {
    let Some(gpu) = common::gpu() else { return };
    let Some(helmet) = load("DamagedHelmet") else { return };
    let Some(avocado) = load("Avocado") else { return };
    let mut results = Vec::new();
    for (name, scene, p99_min) in [("ibl_damaged_helmet", &helmet, HELMET_P99), ("ibl_avocado", &avocado, AVOCADO_P99)] {
        let (off, on, mask) = off_on_mask(&gpu, scene);
        let covered = mask.iter().filter(|&&m| m).count();
        assert!(covered > 1000, "{name}: the object covers only {covered} pixels");
        let p99 = masked_p99(&flip_values(&off, &on), &mask);
        let (l_off, l_on) = (mean_luminance(&off, &mask), mean_luminance(&on, &mask));
        eprintln!("{name}: IBL on vs off in the object mask ({covered} px): FLIP p99 {p99:.3}; mean luminance {l_off:.1} -> {l_on:.1} ({:.2}x)", l_on / l_off);
        assert!(p99 >= p99_min, "{name}: IBL is not visible on the object: masked FLIP p99 {p99:.3} < {p99_min}");
        if name == "ibl_damaged_helmet" {
            assert!(l_on >= HELMET_BRIGHTER * l_off, "metals stay dark: helmet mean luminance {l_off:.1} -> {l_on:.1}, want x{HELMET_BRIGHTER}");
        }
        results.push(common::golden::check(name, &on, 0.02));
    }
    common::golden::assert_all(&results);
    common::assert_clean(&gpu);
}

/// The IBL passes that ran in the last recorded frame.
fn ibl_passes(h: &Headless) -> Vec<PassId> {
    let report = h.renderer.last_graph().expect("graph report");
    report.passes.iter().filter(|p| p.live && p.id.base().starts_with("ibl.")).map(|p| p.id).collect()
}

#[test]
fn ibl_maps_are_made_once_and_remade_only_when_the_sky_changes() {
    let Some(gpu) = common::gpu() else { return };
    let scene = voxen::scene::demo::demo_scene();
    let mut h = Headless::new(&gpu, SIZE, SIZE).expect("headless");
    h.renderer.capture_graph(true);
    let s = pbr(true);
    h.renderer.set_scene(&scene, &s).expect("upload");
    let first = h.render(&scene, &s, 1).expect("first");
    let made = ibl_passes(&h);
    for p in [PassId::IblCapture, PassId::IblDownsample(1), PassId::IblSpecular(0), PassId::IblSpecular(5), PassId::IblSh, PassId::IblBrdfLut] {
        assert!(made.contains(&p), "first frame makes {p}: ran {made:?}");
    }
    let second = h.render(&scene, &s, 1).expect("second");
    assert!(ibl_passes(&h).is_empty(), "an unchanged sky recomputes nothing: {:?}", ibl_passes(&h));
    common::golden::assert_identical("ibl_kept_maps", &first, &second);
    // A new sky colour: the environment is re-made, the BRDF LUT is not.
    let mut red = s;
    red.lighting.background = [0.8, 0.2, 0.1];
    let third = h.render(&scene, &red, 1).expect("third");
    let remade = ibl_passes(&h);
    assert!(remade.contains(&PassId::IblCapture) && remade.contains(&PassId::IblSh), "a new sky re-makes the maps: {remade:?}");
    assert!(!remade.contains(&PassId::IblBrdfLut), "the LUT is made once: {remade:?}");
    // The lit objects changed too (not only the background).
    let depth = h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Depth), ..s }, 1).expect("depth");
    let mask: Vec<bool> = depth.pixels().map(|p| p[0] > 0).collect();
    let p99 = masked_p99(&flip_values(&second, &third), &mask);
    assert!(p99 > 0.05, "the objects reflect the new sky: masked FLIP p99 {p99:.3}");
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// A white rough dielectric sphere with no lights and no flat ambient: all its light is IBL.
fn sphere() -> Scene {
    use glam::{DAffine3, DVec3};
    use voxen::scene::material::Material;
    use voxen::scene::model::{Model, Node};
    let mut s = Scene::new("ibl_sphere");
    let mut m = Material { name: "white".into(), base_color: [0.8, 0.8, 0.8, 1.0], metallic: 0.0, roughness: 1.0, ..Default::default() };
    m.derive_blinn_phong();
    s.materials = vec![m];
    let mut mesh = voxen::scene::primitives::sphere(1.0, 64, 32);
    mesh.material = 0;
    s.meshes = vec![mesh];
    s.nodes = vec![Node::new("sphere", DAffine3::IDENTITY).with_meshes(vec![0])];
    s.models = vec![Model::new("sphere", vec![0])];
    s.ambient = glam::Vec3::ZERO;
    s.cameras = vec![voxen::scene::Camera::look_at("main", DVec3::new(0.0, 0.0, 3.2), DVec3::ZERO, 50f32.to_radians())];
    s
}

/// A loaded sky lights the sphere from the right directions: an equirect with a red upper and a
/// green lower hemisphere makes the sphere's top red, its bottom green and its front (+Z, facing
/// the horizon) an even mix (E(+Z) = pi (L_red + L_green) / 2); a cubemap with a blue +Y face and
/// a yellow -Y face makes the top blue and the bottom yellow (the capture's and the lighting's
/// face conventions agree with the sky pass's).
#[test]
fn a_loaded_sky_lights_the_sphere_from_its_directions() {
    let Some(gpu) = common::gpu() else { return };
    let scene = sphere();
    let dir = common::temp_dir("ibl_sky");
    let mut h = Headless::new(&gpu, SIZE, SIZE).expect("headless");
    let s = pbr(true);
    h.renderer.set_scene(&scene, &s).expect("upload");
    let depth = h.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Depth), ..s }, 1).expect("depth");
    let rows: Vec<u32> = (0..SIZE).filter(|&y| depth.get_pixel(SIZE / 2, y)[0] > 0).collect();
    let (top, bottom) = (rows[0] + 4, rows[rows.len() - 1] - 4);
    let equi = dir.join("equirect.png");
    image::RgbaImage::from_fn(64, 32, |_, y| if y < 16 { image::Rgba([230, 20, 20, 255]) } else { image::Rgba([20, 230, 20, 255]) }).save(&equi).expect("write");
    h.renderer.set_post_assets(&voxen::settings::PostAssets { sky: voxen::settings::SkySource::Equirect(equi), ..Default::default() }).expect("equirect");
    let img = h.render(&scene, &s, 1).expect("equirect render");
    img.save(common::out_dir().join("ibl_sphere_equirect.png")).ok();
    let (t, b, c) = (img.get_pixel(SIZE / 2, top), img.get_pixel(SIZE / 2, bottom), img.get_pixel(SIZE / 2, SIZE / 2));
    eprintln!("equirect sky: top {t:?} centre {c:?} bottom {b:?}");
    assert!(t[0] as f32 > 1.5 * t[1] as f32, "top lit by the red upper sky: {t:?}");
    assert!(b[1] as f32 > 1.5 * b[0] as f32, "bottom lit by the green lower sky: {b:?}");
    assert!((c[0] as f32 - c[1] as f32).abs() < 0.2 * c[0].max(c[1]) as f32 && c[0] > 40, "front: an even mix: {c:?}");
    let colors = [[128u8, 128, 128], [128, 128, 128], [20, 20, 230], [230, 230, 20], [128, 128, 128], [128, 128, 128]];
    let faces: [std::path::PathBuf; 6] = std::array::from_fn(|i| {
        let p = dir.join(format!("face{i}.png"));
        let [r, g, bl] = colors[i];
        image::RgbaImage::from_pixel(8, 8, image::Rgba([r, g, bl, 255])).save(&p).expect("write");
        p
    });
    h.renderer.set_post_assets(&voxen::settings::PostAssets { sky: voxen::settings::SkySource::Cubemap(faces), ..Default::default() }).expect("cubemap");
    let img = h.render(&scene, &s, 1).expect("cubemap render");
    img.save(common::out_dir().join("ibl_sphere_cubemap.png")).ok();
    let (t, b) = (img.get_pixel(SIZE / 2, top), img.get_pixel(SIZE / 2, bottom));
    eprintln!("cubemap sky: top {t:?} bottom {b:?}");
    assert!(t[2] as f32 > 1.3 * t[0] as f32 && t[2] > t[1], "top lit by the blue +Y face: {t:?}");
    assert!(b[0] as f32 > 1.3 * b[2] as f32 && b[1] as f32 > 1.3 * b[2] as f32, "bottom lit by the yellow -Y face: {b:?}");
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}
