//! The extremes suite (issue 10 item 4; the precision cases — camera 1e7 from the origin,
//! planes 1 mm apart at 10 km, near planes — are in `tests/precision.rs`, the DDA's axis-parallel
//! and grazing rays in `tests/voxel_dda.rs`, NaN / fp16 overflow into bloom in
//! `tests/post_effects.rs`). Each case renders under validation + synchronization validation and
//! must add no validation message and no NaN to the output.
//!
//! NaN detector: the final image is UNORM8, and Vulkan converts NaN to 0 there, so a pixel that
//! went NaN anywhere in the chain reads back exactly black. `nan_like` counts exactly-black
//! pixels of a case that are not exactly black in its reference (the same view without the
//! extreme, or the plain demo): the tolerance is 0 everywhere.
mod common;
use glam::{DAffine3, DVec3, Vec3};
use voxen::render::headless::Headless;
use voxen::scene::{demo_scene, primitives, Light, Material, Model, Node, Scene, TextureData, TextureRef, Vertex};
use voxen::settings::{LightCulling, RenderSettings};

const W: u32 = 96;
const H: u32 = 64;

fn render_at(gpu: &voxen::vk::Gpu, scene: &Scene, s: &RenderSettings, (w, h): (u32, u32), frames: u32) -> image::RgbaImage {
    let mut hl = Headless::new(gpu, w, h).expect("headless");
    hl.renderer.set_scene(scene, s).expect("upload");
    hl.render(scene, s, frames).expect("render")
}

fn render(gpu: &voxen::vk::Gpu, scene: &Scene, s: &RenderSettings) -> image::RgbaImage {
    render_at(gpu, scene, s, (W, H), 2)
}

fn black(p: &image::Rgba<u8>) -> bool {
    p[0] == 0 && p[1] == 0 && p[2] == 0
}

/// Pixels exactly black in `img` but not in `reference` (see the module comment).
fn nan_like(img: &image::RgbaImage, reference: &image::RgbaImage) -> usize {
    img.pixels().zip(reference.pixels()).filter(|(a, b)| black(a) && !black(b)).count()
}

/// Adds `mesh` with `material` under its own node and model at `local`; returns the node index.
fn add_object(s: &mut Scene, mut mesh: voxen::scene::Mesh, material: Material, local: DAffine3) -> usize {
    s.materials.push(material);
    mesh.material = s.materials.len() - 1;
    s.meshes.push(mesh);
    s.nodes.push(Node::new("extreme", local).with_meshes(vec![s.meshes.len() - 1]));
    s.models.push(Model::new("extreme", vec![s.nodes.len() - 1]));
    s.nodes.len() - 1
}

fn plain(base: [f32; 4]) -> Material {
    let mut m = Material { name: "extreme".into(), base_color: base, roughness: 0.5, ..Default::default() };
    m.derive_blinn_phong();
    m
}

/// In front of the demo camera, filling the middle of the view.
fn in_view(scene: &Scene) -> DVec3 {
    let c = scene.active_camera().expect("camera");
    c.position + c.forward().as_dvec3() * 3.0
}

#[test]
fn degenerate_targets_1x1_4096x1_1x4096() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    for preset in [RenderSettings::default(), RenderSettings::preset(voxen::settings::Quality::Ultra)] {
        for size in [(1, 1), (4096, 1), (1, 4096)] {
            let img = render_at(&gpu, &scene, &preset, size, 1);
            assert_eq!(img.dimensions(), size);
            let lit = img.pixels().filter(|p| !black(p)).count();
            assert!(lit * 2 >= img.pixels().count(), "{size:?}: {lit} of {} pixels lit (NaN reads back black)", img.pixels().count());
        }
    }
    common::assert_clean(&gpu);
}

#[test]
fn thousands_of_lights_zero_range_lights_and_a_light_at_the_eye() {
    let Some(gpu) = common::gpu() else { return };
    let base = demo_scene();
    let mut s = RenderSettings::default();
    s.light_culling.mode = LightCulling::Tiled;
    s.light_culling.cutoff = voxen::scene::light::SCATTER_CUTOFF;
    let reference = render(&gpu, &base, &s);

    // 4096 scattered point lights, tiled.
    let mut many = base.clone();
    many.lights.extend(voxen::scene::light::scatter_point_lights(&base.bounds(), 4096, voxen::scene::light::SCATTER_CUTOFF));
    let img = render(&gpu, &many, &s);
    assert_eq!(nan_like(&img, &reference), 0, "4096 lights");
    assert!(common::changed_pixels(&img, &reference, 2) > 100, "4096 lights changed nothing");

    // Zero-range lights: zero intensity (and no ambient term: a light's ambient is lit within
    // its range whatever its intensity, as in the original), and an attenuation so steep that
    // the range is ~1e-28 (it used to overflow to an infinite range).
    let mut zero = base.clone();
    let at = in_view(&base);
    let mut dark = Light::point("zero_intensity", at, Vec3::ONE, 0.0);
    dark.ambient = Vec3::ZERO;
    zero.lights.push(dark);
    let mut steep = Light::point("steep", at, Vec3::ONE, 1.0);
    (steep.linear, steep.quadratic) = (1e30, 1e30);
    zero.lights.push(steep);
    let img = render(&gpu, &zero, &s);
    assert_eq!(nan_like(&img, &reference), 0, "zero-range lights");
    assert_eq!(common::changed_pixels(&img, &reference, 2), 0, "a zero-range light lit something");

    // A point light exactly at the eye (distance 0 to the camera, not to a surface), and one
    // exactly on a surface point is covered by the floor: a light at y = 0 inside the floor.
    let mut eye = base.clone();
    let p = base.active_camera().expect("camera").position;
    eye.lights.push(Light::point("at_eye", p, Vec3::ONE, 5.0));
    eye.lights.push(Light::point("in_floor", DVec3::new(0.0, 0.0, 0.0), Vec3::ONE, 5.0));
    for culling in [LightCulling::Tiled, LightCulling::Off] {
        s.light_culling.mode = culling;
        let img = render(&gpu, &eye, &s);
        assert_eq!(nan_like(&img, &reference), 0, "light at the eye / on a surface ({culling:?})");
    }
    common::assert_clean(&gpu);
}

#[test]
fn huge_intensities_and_black_or_nan_frames_do_not_poison_auto_exposure() {
    let Some(gpu) = common::gpu() else { return };
    let mut s = RenderSettings::default();
    s.auto_exposure.enabled = true;
    s.bloom.enabled = true;
    let demo = demo_scene();
    let reference = render_at(&gpu, &demo, &s, (W, H), 6);

    // A 1e6-intensity light: saturated, never NaN.
    let mut hot = demo.clone();
    hot.lights.push(Light::point("hot", in_view(&demo), Vec3::ONE, 1e6));
    let img = render_at(&gpu, &hot, &s, (W, H), 6);
    assert_eq!(nan_like(&img, &reference), 0, "1e6 light");

    // An all-black frame (no light, no sky, nothing emissive) into auto exposure: log(0) must
    // not reach the adapted exposure. Then a NaN frame: a NaN-emissive quad filling the view.
    let mut dark = Scene::new("dark");
    dark.cameras = demo.cameras.clone();
    add_object(&mut dark, primitives::plane(20.0, 20.0, 1, 1, 1.0), plain([0.5, 0.5, 0.5, 1.0]), DAffine3::IDENTITY);
    let mut dark_s = s.clone();
    dark_s.sky.enabled = false;
    let mut nan = dark.clone();
    let mut m = plain([0.0, 0.0, 0.0, 1.0]);
    (m.emissive, m.emissive_strength) = ([f32::NAN, f32::INFINITY, f32::NAN], 1.0);
    let c = demo.active_camera().expect("camera");
    let facing = DAffine3::from_rotation_translation(glam::DQuat::from_rotation_arc(DVec3::Z, -c.forward().as_dvec3().normalize()), in_view(&demo));
    add_object(&mut nan, primitives::quad(40.0, 40.0), m, facing);
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    for (scene, settings, frames) in [(&dark, &dark_s, 8), (&nan, &dark_s, 8)] {
        h.renderer.set_scene(scene, settings).expect("upload");
        h.render(scene, settings, frames).expect("render");
    }
    // Back to the demo: the adapted exposure is finite (a NaN or Inf exposure renders the whole
    // frame black or white); it converges back toward the reference.
    h.renderer.set_scene(&demo, &s).expect("upload");
    let after = h.render(&demo, &s, 60).expect("render");
    assert_eq!(nan_like(&after, &reference), 0, "exposure poisoned by the black / NaN frames");
    let distinct = {
        let mut v: Vec<[u8; 3]> = after.pixels().map(|p| [p[0], p[1], p[2]]).collect();
        v.sort_unstable();
        v.dedup();
        v.len()
    };
    assert!(distinct > 100, "the demo after black/NaN frames is flat ({distinct} colours)");
    drop(h);
    common::assert_clean(&gpu);
}

#[test]
fn degenerate_meshes_nodes_and_normal_maps() {
    let Some(gpu) = common::gpu() else { return };
    let s = RenderSettings::default();
    let demo = demo_scene();
    let at = in_view(&demo);
    let reference = render(&gpu, &demo, &s);

    // A node with zero scale draws nothing: the image equals the demo.
    let mut zero = demo.clone();
    add_object(&mut zero, primitives::cube(1.0), plain([0.9, 0.1, 0.1, 1.0]), DAffine3::from_scale_rotation_translation(DVec3::ZERO, Default::default(), at));
    let img = render(&gpu, &zero, &s);
    assert_eq!(common::changed_pixels(&img, &reference, 2), 0, "a zero-scale node changed the image");

    // A singular matrix (y scale 0): the cube becomes a square seen from the camera above it;
    // its normals come from a singular normal matrix and must not turn NaN.
    let mut flat = demo.clone();
    add_object(&mut flat, primitives::cube(1.0), plain([0.9, 0.1, 0.1, 1.0]), DAffine3::from_scale_rotation_translation(DVec3::new(1.0, 0.0, 1.0), Default::default(), at - DVec3::Y));
    let img = render(&gpu, &flat, &s);
    assert_eq!(nan_like(&img, &reference), 0, "singular node matrix");

    // A mesh without normals, tangents or UVs (all zero), and with degenerate triangles: zero
    // area, all three vertices equal, and a sliver.
    let mut bare = demo.clone();
    let v = |p: [f32; 3]| Vertex { position: p, normal: [0.0; 3], uv: [0.0; 2], tangent: [0.0; 4] };
    let verts = vec![v([-0.5, 0.0, 0.0]), v([0.5, 0.0, 0.0]), v([0.0, 0.8, 0.0]), v([0.2, 0.2, 0.0]), v([0.2, 0.2, 0.0]), v([0.2, 0.2, 0.0]), v([-0.5, -0.1, 0.0]), v([0.5, -0.1, 0.0]), v([0.5, -0.1 + 1e-7, 0.0])];
    let mesh = voxen::scene::Mesh::new("bare", verts, vec![0, 1, 2, 3, 4, 5, 6, 7, 8], 0);
    let c = demo.active_camera().expect("camera");
    add_object(&mut bare, mesh, plain([0.2, 0.8, 0.2, 1.0]), DAffine3::from_rotation_translation(glam::DQuat::from_rotation_arc(DVec3::Z, -c.forward().as_dvec3().normalize()), at));
    let img = render(&gpu, &bare, &s);
    assert_eq!(nan_like(&img, &reference), 0, "mesh without normals / UVs");
    assert!(common::changed_pixels(&img, &reference, 2) > 20, "the bare triangle is not drawn");

    // A normal map whose texels decode to zero-length normals (128, 128, 128).
    let mut nm = demo.clone();
    nm.textures.push(Some(TextureData::from_fn("zero_normals", 4, 4, |_, _| [128, 128, 128, 255])));
    let mut m = plain([0.8, 0.8, 0.8, 1.0]);
    m.maps.normal = Some(TextureRef::new(nm.textures.len() - 1, false));
    add_object(&mut nm, primitives::plane(2.0, 2.0, 1, 1, 1.0), m, DAffine3::from_translation(at - DVec3::Y * 0.5));
    let img = render(&gpu, &nm, &s);
    assert_eq!(nan_like(&img, &reference), 0, "zero-length normal-map texels");
    assert!(common::changed_pixels(&img, &reference, 2) > 20, "the normal-mapped plane is not drawn");
    common::assert_clean(&gpu);
}
