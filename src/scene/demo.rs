//! A built-in demo scene generated purely by code (no files, deterministic): a tiled floor with
//! albedo + normal + height maps, boxes and spheres with procedural materials (one emissive,
//! one metallic, one blended), a shadow-casting sun, three coloured world-space point lights,
//! a spot light and two cameras ("main", "overview").
#![deny(unsafe_code)]

use glam::{DAffine3, DQuat, DVec3, Vec3};

use super::camera::Camera;
use super::light::Light;
use super::material::{AlphaMode, Material};
use super::mesh::Mesh;
use super::model::{Model, Node};
use super::primitives;
use super::scene::Scene;
use super::texture::{TextureData, TextureRef};

/// Deterministic hash noise in [0, 1).
fn hash(x: u32, y: u32, seed: u32) -> f32 {
    let mut h = x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841) ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0xffff) as f32 / 65536.0
}

fn to_u8(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

fn rgb(c: Vec3) -> [u8; 4] {
    [to_u8(c.x), to_u8(c.y), to_u8(c.z), 255]
}

/// Tangent-space normal map (glTF convention: +X = +u, +Y = image up, +Z out) from a height
/// field sampled with wrap-around.
pub fn normal_map_from_height(name: &str, w: u32, h: u32, height: &[f32], strength: f32) -> TextureData {
    let at = |x: i64, y: i64| {
        let (xx, yy) = (x.rem_euclid(w as i64) as usize, y.rem_euclid(h as i64) as usize);
        height.get(yy * w as usize + xx).copied().unwrap_or(0.0)
    };
    TextureData::from_fn(name, w, h, |x, y| {
        let (x, y) = (x as i64, y as i64);
        let dx = (at(x + 1, y) - at(x - 1, y)) * 0.5 * strength;
        let dy = (at(x, y + 1) - at(x, y - 1)) * 0.5 * strength; // image y grows downwards
        let n = Vec3::new(-dx, dy, 1.0).normalize_or(Vec3::Z);
        rgb(n * 0.5 + Vec3::splat(0.5))
    })
}

fn height_texture(name: &str, w: u32, h: u32, height: &[f32]) -> TextureData {
    TextureData::from_fn(name, w, h, |x, y| {
        let v = to_u8(height.get((y * w + x) as usize).copied().unwrap_or(0.0));
        [v, v, v, 255]
    })
}

/// Floor tiles: 4×4 tiles per texture, grout lines, bevelled edges.
fn floor_textures() -> (TextureData, TextureData, TextureData) {
    const N: u32 = 256;
    const TILE: u32 = 64;
    let grout = 3.0;
    let bevel = 5.0;
    let mut height = vec![0.0f32; (N * N) as usize];
    for y in 0..N {
        for x in 0..N {
            let (tx, ty) = ((x % TILE) as f32 + 0.5, (y % TILE) as f32 + 0.5);
            let edge = tx.min(TILE as f32 - tx).min(ty).min(TILE as f32 - ty);
            height[(y * N + x) as usize] = ((edge - grout) / bevel).clamp(0.0, 1.0);
        }
    }
    let albedo = TextureData::from_fn("demo.floor.albedo", N, N, |x, y| {
        let (ix, iy) = (x / TILE, y / TILE);
        let base = if (ix + iy) % 2 == 0 { Vec3::new(0.78, 0.74, 0.68) } else { Vec3::new(0.32, 0.34, 0.38) };
        let n = 0.9 + 0.1 * hash(x, y, 1) + 0.05 * hash(ix, iy, 2);
        let h = height[(y * N + x) as usize];
        let c = base * n;
        rgb(c * h + Vec3::splat(0.12) * (1.0 - h))
    });
    let normal = normal_map_from_height("demo.floor.normal", N, N, &height, 3.0);
    (albedo, normal, height_texture("demo.floor.height", N, N, &height))
}

/// Bricks: 32×16 texel bricks in running bond, mortar grooves.
fn brick_textures() -> (TextureData, TextureData) {
    const N: u32 = 128;
    let (bw, bh) = (32u32, 16u32);
    let mut height = vec![0.0f32; (N * N) as usize];
    let mut id = vec![(0u32, 0u32); (N * N) as usize];
    for y in 0..N {
        let row = y / bh;
        let off = if row % 2 == 0 { 0 } else { bw / 2 };
        for x in 0..N {
            let xs = (x + off) % N;
            let (lx, ly) = ((xs % bw) as f32 + 0.5, (y % bh) as f32 + 0.5);
            let edge = lx.min(bw as f32 - lx).min(ly).min(bh as f32 - ly);
            height[(y * N + x) as usize] = ((edge - 1.0) / 2.0).clamp(0.0, 1.0);
            id[(y * N + x) as usize] = (xs / bw, row);
        }
    }
    let albedo = TextureData::from_fn("demo.bricks.albedo", N, N, |x, y| {
        let i = (y * N + x) as usize;
        let (bx, by) = id[i];
        let tint = 0.75 + 0.25 * hash(bx, by, 7);
        let brick = Vec3::new(0.62, 0.25, 0.16) * tint * (0.92 + 0.08 * hash(x, y, 8));
        let mortar = Vec3::new(0.7, 0.68, 0.63);
        let h = height[i];
        rgb(brick * h + mortar * (1.0 - h))
    });
    (albedo, normal_map_from_height("demo.bricks.normal", N, N, &height, 2.5))
}

fn stripes_texture() -> TextureData {
    TextureData::from_fn("demo.stripes", 128, 128, |x, y| {
        let s = ((x + y) / 16) % 2 == 0;
        rgb(if s { Vec3::new(0.9, 0.85, 0.2) } else { Vec3::new(0.1, 0.3, 0.8) })
    })
}

fn glow_texture() -> TextureData {
    TextureData::from_fn("demo.glow", 64, 64, |x, y| {
        let (dx, dy) = (x as f32 - 31.5, y as f32 - 31.5);
        let r = (dx * dx + dy * dy).sqrt();
        let ring = 0.5 + 0.5 * (r * 0.6).cos();
        rgb(Vec3::splat(0.25 + 0.75 * ring))
    })
}

fn mat(name: &str, base: [f32; 4], metallic: f32, roughness: f32) -> Material {
    let mut m = Material { name: name.into(), base_color: base, metallic, roughness, ..Default::default() };
    m.derive_blinn_phong();
    m
}

fn node(name: &str, t: DVec3, r: DQuat, s: DVec3, mesh: usize) -> Node {
    Node::new(name, DAffine3::from_scale_rotation_translation(s, r, t)).with_meshes(vec![mesh])
}

/// The demo scene (see the module docs). `main_camera = active_camera = 0` ("main").
pub fn demo_scene() -> Scene {
    let mut s = Scene::new("demo");
    let (floor_albedo, floor_normal, floor_height) = floor_textures();
    let (brick_albedo, brick_normal) = brick_textures();
    let textures = [floor_albedo, floor_normal, floor_height, brick_albedo, brick_normal, stripes_texture(), glow_texture()];
    s.textures = textures.into_iter().map(Some).collect();
    let (t_floor_a, t_floor_n, t_floor_h, t_brick_a, t_brick_n, t_stripes, t_glow) = (0, 1, 2, 3, 4, 5, 6);

    // materials
    let mut floor = mat("floor", [1.0; 4], 0.0, 0.8);
    floor.maps.base_color = Some(TextureRef::new(t_floor_a, true));
    floor.maps.normal = Some(TextureRef::new(t_floor_n, false));
    floor.maps.height = Some(TextureRef::new(t_floor_h, false));
    floor.height_scale = 0.03;
    let mut bricks = mat("bricks", [1.0; 4], 0.0, 0.9);
    bricks.maps.base_color = Some(TextureRef::new(t_brick_a, true));
    bricks.maps.normal = Some(TextureRef::new(t_brick_n, false));
    let mut stripes = mat("stripes", [1.0; 4], 0.0, 0.4);
    stripes.maps.base_color = Some(TextureRef::new(t_stripes, true));
    let gold = mat("gold", [1.0, 0.77, 0.34, 1.0], 1.0, 0.25);
    let mut glow = mat("glow", [0.1, 0.05, 0.02, 1.0], 0.0, 0.6);
    glow.emissive = [1.0, 0.45, 0.1];
    glow.emissive_strength = 4.0;
    glow.maps.emissive = Some(TextureRef::new(t_glow, true));
    let red = mat("red_plastic", [0.8, 0.08, 0.06, 1.0], 0.0, 0.35);
    let mut glass = mat("glass", [0.6, 0.8, 1.0, 0.35], 0.0, 0.1);
    glass.alpha_mode = AlphaMode::Blend;
    s.materials = vec![floor, bricks, stripes, gold, glow, red, glass];
    let (m_floor, m_bricks, m_stripes, m_gold, m_glow, m_red, m_glass) = (0, 1, 2, 3, 4, 5, 6);

    // meshes (one material each)
    let with = |mut m: Mesh, name: &str, material: usize| {
        m.name = name.into();
        m.material = material;
        m
    };
    s.meshes = vec![
        with(primitives::plane(20.0, 20.0, 8, 8, 5.0), "floor", m_floor),
        with(primitives::cube(1.0), "brick_box", m_bricks),
        with(primitives::cube(1.0), "glow_box", m_glow),
        with(primitives::sphere(1.0, 48, 24), "stripe_sphere", m_stripes),
        with(primitives::sphere(1.0, 32, 16), "gold_sphere", m_gold),
        with(primitives::sphere(1.0, 32, 16), "red_sphere", m_red),
        with(primitives::sphere(1.0, 32, 16), "glass_sphere", m_glass),
    ];
    let (floor_mesh, brick_box, glow_box, stripe_sphere, gold_sphere, red_sphere, glass_sphere) = (0, 1, 2, 3, 4, 5, 6);

    // nodes: root "demo" → floor + "objects" → each object
    let q0 = DQuat::IDENTITY;
    let one = DVec3::ONE;
    s.nodes = vec![
        Node::new("demo", DAffine3::IDENTITY),
        node("floor", DVec3::ZERO, q0, one, floor_mesh),
        Node::new("objects", DAffine3::IDENTITY),
        node("brick_box", DVec3::new(-2.2, 0.75, -0.3), DQuat::from_rotation_y(0.35), DVec3::splat(1.5), brick_box),
        node("brick_pillar", DVec3::new(-3.5, 1.5, -3.0), q0, DVec3::new(1.0, 3.0, 1.0), brick_box),
        node("glow_box", DVec3::new(2.3, 0.5, -1.6), DQuat::from_rotation_y(-0.5), one, glow_box),
        node("stripe_sphere", DVec3::new(0.0, 0.8, 0.0), q0, DVec3::splat(0.8), stripe_sphere),
        node("gold_sphere", DVec3::new(2.2, 0.6, 1.3), q0, DVec3::splat(0.6), gold_sphere),
        node("red_sphere", DVec3::new(-1.0, 0.4, 2.0), q0, DVec3::splat(0.4), red_sphere),
        node("glass_sphere", DVec3::new(0.7, 0.5, 2.6), q0, DVec3::splat(0.5), glass_sphere),
    ];
    s.nodes[0].children = vec![1, 2];
    s.nodes[2].children = (3..s.nodes.len()).collect();
    s.models = vec![Model::new("demo", vec![0])];

    // lights
    let mut sun = Light::directional("sun", Vec3::new(0.55, -1.0, -0.3), Vec3::new(1.0, 0.95, 0.88), 2.2);
    sun.casts_shadow = true;
    sun.ambient = Vec3::splat(0.08);
    let spot_pos = DVec3::new(0.0, 5.0, 3.0);
    let spot_dir = (DVec3::ZERO - spot_pos).as_vec3();
    s.lights = vec![
        sun,
        Light::point("point_red", DVec3::new(3.0, 1.2, 2.0), Vec3::new(1.0, 0.15, 0.1), 4.0),
        Light::point("point_green", DVec3::new(-3.0, 1.2, 1.5), Vec3::new(0.15, 1.0, 0.2), 4.0),
        Light::point("point_blue", DVec3::new(0.0, 1.5, -3.0), Vec3::new(0.2, 0.3, 1.0), 4.0),
        Light::spot("spot", spot_pos, spot_dir, 0.3, 0.45, Vec3::new(1.0, 0.9, 0.75), 8.0),
    ];
    s.ambient = Vec3::splat(0.03);

    let fov = 60f32.to_radians();
    let mut main = Camera::look_at("main", DVec3::new(4.6, 3.0, 6.8), DVec3::new(0.0, 0.7, 0.0), fov);
    main.speed = 4.0;
    let mut overview = Camera::look_at("overview", DVec3::new(0.0, 16.0, 12.0), DVec3::ZERO, fov);
    overview.speed = 8.0;
    s.cameras = vec![main, overview];
    s.main_camera = 0;
    s.active_camera = 0;
    s
}

#[cfg(test)]
mod tests {
    use super::super::light::LightKind;
    use super::*;

    #[test]
    fn demo_contents() {
        let s = demo_scene();
        assert_eq!(s, demo_scene(), "deterministic");
        assert!(s.textures.iter().all(|t| t.as_ref().is_some_and(|t| t.width <= 256 && t.height <= 256)));
        for m in &s.materials {
            for (_, t) in m.maps.iter() {
                assert!(t.texture < s.textures.len());
            }
        }
        let floor = &s.materials[s.meshes[0].material];
        assert!(floor.maps.base_color.is_some() && floor.maps.normal.is_some() && floor.maps.height.is_some());
        assert!(s.materials.iter().any(|m| m.emission().iter().any(|&e| e > 0.0)));
        assert!(s.lights.iter().any(|l| matches!(l.kind, LightKind::Directional { .. }) && l.casts_shadow));
        let points = s.lights.iter().filter(|l| matches!(l.kind, LightKind::Point { camera_relative: false, .. })).count();
        assert_eq!(points, 3);
        assert_eq!(s.lights.iter().filter(|l| matches!(l.kind, LightKind::Spot { .. })).count(), 1);
        assert_eq!((s.cameras[0].name.as_str(), s.cameras[1].name.as_str()), ("main", "overview"));
        let all = s.instances();
        assert_eq!(all.len(), 8);
        assert_eq!(s.visible_instances(16.0 / 9.0).len(), all.len(), "main camera sees every object");
        for m in &s.meshes {
            m.validate().unwrap();
        }
        // the normal map is flat (128,128,255) in the middle of a tile
        let n = s.textures[1].as_ref().and_then(|t| t.pixel(32, 32));
        assert_eq!(n, Some([128, 128, 255, 255]));
        // grout to the left of a tile's left bevel: height rises to the right → normal tilts to -x
        let edge = s.textures[1].as_ref().and_then(|t| t.pixel(67, 32)).map(|p| p[0]);
        assert!(edge.is_some_and(|r| r < 128), "{edge:?}");
    }
}
