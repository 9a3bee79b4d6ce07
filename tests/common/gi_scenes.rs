//! Scenes and image measures shared by the GI tests (`tests/gi.rs`, `tests/gi_trace.rs`).
use glam::{DAffine3, DQuat, DVec3, Vec3};
use image::RgbaImage;
use voxen::scene::light::Light;
use voxen::scene::material::Material;
use voxen::scene::model::{Model, Node};
use voxen::scene::{primitives, Camera, Scene};

pub fn srgb_to_linear(v: u8) -> f32 {
    voxen::reference::tonemap::srgb_to_linear(v as f32 / 255.0)
}

/// Linear luminance of every pixel (the tone operator is `None`: linear = the sRGB decode).
pub fn lum(img: &RgbaImage) -> Vec<f32> {
    img.pixels().map(|p| 0.2126 * srgb_to_linear(p[0]) + 0.7152 * srgb_to_linear(p[1]) + 0.0722 * srgb_to_linear(p[2])).collect()
}

/// Linear luminance of the reference's HDR values, clipped at 1 like the engine's 8-bit readback.
pub fn reference_lum(v: &[glam::Vec3]) -> Vec<f32> {
    v.iter().map(|c| (0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z).min(1.0)).collect()
}

pub fn mean_where(v: &[f32], mask: &[bool]) -> f32 {
    let (s, n) = v.iter().zip(mask).filter(|(_, &m)| m).fold((0f64, 0usize), |(s, n), (x, _)| (s + *x as f64, n + 1));
    (s / n.max(1) as f64) as f32
}

pub fn mean(v: &[f32]) -> f32 {
    (v.iter().map(|&x| x as f64).sum::<f64>() / v.len().max(1) as f64) as f32
}

/// A scene of boxes `(centre, size, albedo)`, one material each, lit by a sun.
pub fn boxes(name: &str, parts: &[(DVec3, DVec3, [f32; 3])], sun: Vec3, ambient: f32, camera: Camera) -> Scene {
    let mut s = Scene::new(name);
    for (k, &(centre, size, albedo)) in parts.iter().enumerate() {
        let mut m = Material { name: format!("m{k}"), base_color: [albedo[0], albedo[1], albedo[2], 1.0], ..Default::default() };
        m.derive_blinn_phong();
        m.specular = [0.0; 3];
        s.materials.push(m);
        let mut mesh = primitives::cube(1.0);
        mesh.material = k;
        s.meshes.push(mesh);
        s.nodes.push(Node::new(format!("box{k}"), DAffine3::from_scale_rotation_translation(size, DQuat::IDENTITY, centre)).with_meshes(vec![k]));
    }
    s.models = vec![Model::new(name, (0..parts.len()).collect())];
    let mut l = Light::directional("sun", sun, Vec3::ONE, 1.0);
    l.ambient = Vec3::ZERO;
    s.lights = vec![l];
    s.ambient = Vec3::splat(ambient);
    s.cameras = vec![camera];
    s
}

/// An orange floor in the sun and a grey slab over part of it: the floor under the slab is in
/// shadow and sees the sunlit floor around it.
pub fn overhang(eye: DVec3) -> Scene {
    let parts = [
        (DVec3::new(0.0, -0.1, 0.0), DVec3::new(8.0, 0.2, 8.0), [0.9, 0.5, 0.2]),
        (DVec3::new(0.0, 1.0, 0.0), DVec3::new(3.0, 0.2, 3.0), [0.7, 0.7, 0.7]),
    ];
    boxes("overhang", &parts, Vec3::new(0.25, -1.0, 0.15), 0.02, Camera::look_at("main", eye, DVec3::new(0.0, 0.3, 0.0), 60f32.to_radians()))
}

pub const OVERHANG_EYE: DVec3 = DVec3::new(0.3, 0.6, 4.5);
