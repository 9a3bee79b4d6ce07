//! What the GI volume's passes depend on, hashed: the lights (injection), the materials
//! (voxelization), the scene volumes' placement (voxelization), the second bounce's cones.
#![deny(unsafe_code)]
use crate::scene::Scene;
use crate::settings::GiSettings;

/// Hash of the enabled lights in world space (what the injection depends on).
pub fn light_key(scene: &Scene, eye: glam::DVec3) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for l in scene.lights.iter().filter(|l| l.enabled) {
        let p = l.world_position(eye).unwrap_or_default();
        let dir = match l.kind {
            crate::scene::light::LightKind::Directional { direction } => direction,
            crate::scene::light::LightKind::Point { .. } => glam::Vec3::ZERO,
            crate::scene::light::LightKind::Spot { direction, .. } => direction,
        };
        let mut f = vec![p.x as f32, p.y as f32, p.z as f32, l.intensity, l.linear, l.quadratic];
        f.extend(dir.to_array());
        f.extend(l.diffuse.to_array());
        for v in f {
            v.to_bits().hash(&mut h);
        }
        format!("{:?}", l.kind).hash(&mut h);
    }
    h.finish()
}

/// Hash of what the voxelization takes from the materials: base colour, its texture, emission.
pub fn material_key(scene: &Scene) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for m in &scene.materials {
        for v in m.base_color.iter().chain(&m.emissive).chain([&m.emissive_strength]) {
            v.to_bits().hash(&mut h);
        }
        m.maps.base_color.as_ref().map(|r| r.texture).hash(&mut h);
    }
    h.finish()
}

/// Hash of the scene volumes' placement (a moved volume is voxelized again).
pub fn volumes_key(scene: &Scene) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for v in &scene.volumes {
        v.dims.hash(&mut h);
        for x in v.origin.to_array().iter().chain(&v.voxel_size.to_array()).chain(&v.rotation.to_cols_array()) {
            x.to_bits().hash(&mut h);
        }
    }
    h.finish()
}

/// Hash of what the second bounce depends on beside the lights: the cones and the strength.
pub fn bounce_key(s: &GiSettings) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (s.mode.bounces(), s.cone_count()).hash(&mut h);
    for v in [s.aperture_deg, s.step, s.max_distance, s.cone_offset, s.bias, s.strength] {
        v.to_bits().hash(&mut h);
    }
    h.finish()
}
