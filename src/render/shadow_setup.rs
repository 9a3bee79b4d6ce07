//! CPU side of the shadow map: which light casts it, the light's orthographic frustum around
//! the scene (in f64, relative to a fixed origin so a static map stays valid while the camera
//! moves), the instances relative to that origin, and a key that changes when the map must be
//! re-rendered.
#![deny(unsafe_code)]
use crate::gpu_types::{GpuInstance, ShadowConstants};
use crate::scene::{LightKind, Scene};
use crate::scene::Camera;
use crate::settings::{CascadeSettings, ShadowSettings};
use glam::camera::rh::proj::directx as proj;
use glam::camera::rh::view::look_at_mat4;
use glam::{DMat4, DVec3, Mat4, Vec3};
use std::hash::{Hash, Hasher};

pub struct ShadowFrame {
    pub view_proj: Mat4,
    pub constants: ShadowConstants,
    /// Instances relative to the shadow origin (all of them: casters outside the view count).
    pub instances: Vec<GpuInstance>,
    pub draws: Vec<(usize, u32)>,
    /// Changes whenever the map's contents would change.
    pub key: u64,
    /// View-projection of each cascade, rendered side by side (one entry: the static map).
    pub cascades: Vec<Mat4>,
    /// Width and height of the depth image (`resolution * cascades` x `resolution`).
    pub map_size: (u32, u32),
}

/// `None` when no enabled directional light casts shadows or the scene is empty.
pub fn shadow_frame(scene: &Scene, s: &ShadowSettings, camera: DVec3) -> Option<ShadowFrame> {
    shadow_frame_with(scene, s, None, camera)
}

/// As `shadow_frame`; with `cascades` (the main camera, its aspect ratio and the settings) the
/// map becomes an atlas of cascades fitted to that camera (`cascade_setup`), whose key changes
/// whenever a snapped cascade moves.
pub fn shadow_frame_with(scene: &Scene, s: &ShadowSettings, cascades: Option<(&Camera, f32, &CascadeSettings)>, camera: DVec3) -> Option<ShadowFrame> {
    let enabled: Vec<_> = scene.lights.iter().filter(|l| l.enabled).collect();
    let (index, dir) = enabled.iter().enumerate().find_map(|(i, l)| match l.kind {
        LightKind::Directional { direction } if l.casts_shadow => Some((i, direction)),
        _ => None,
    })?;
    let dir = dir.try_normalize()?;
    let bounds = scene.bounds();
    if bounds.is_empty() {
        return None;
    }
    let origin = bounds.center();
    let radius = (bounds.radius() as f32).max(1e-3);
    let half = if s.frustum_size > 0.0 { s.frustum_size } else { radius };
    let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    let eye = -dir * radius * 2.0;
    let view = look_at_mat4(eye, Vec3::ZERO, up);
    let projection = proj::orthographic(-half, half, -half, half, radius * 0.01, radius * 4.0);
    let view_proj = projection * view;
    let mut instances = Vec::new();
    let mut draws = Vec::new();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for inst in scene.instances() {
        let rel = DMat4::from_translation(-origin) * inst.world;
        for c in rel.to_cols_array() {
            c.to_bits().hash(&mut h);
        }
        inst.mesh.hash(&mut h);
        instances.push(GpuInstance { model: rel.as_mat4().to_cols_array_2d(), normal: Mat4::IDENTITY.to_cols_array_2d() });
        draws.push((inst.mesh, instances.len() as u32 - 1));
    }
    for v in view_proj.to_cols_array() {
        v.to_bits().hash(&mut h);
    }
    for v in [s.resolution as f32, s.bias_constant, s.bias_slope] {
        v.to_bits().hash(&mut h);
    }
    let offset = (camera - origin).as_vec3();
    let res = s.resolution.max(1) as f32;
    let texel_world = 2.0 * half / res;
    let mut constants = ShadowConstants {
        light_view_proj: view_proj.to_cols_array_2d(),
        camera_offset: [offset.x, offset.y, offset.z, index as f32],
        params: [s.strength.clamp(0.0, 1.0), s.pcf_radius.min(4) as f32, s.pcf_randomize as u32 as f32, texel_world * 1.5],
        texel: [1.0 / res, 1.0 / res, 0.0, 0.0],
        cascade: [1.0, 0.0, 0.0, 0.0],
        ..Default::default()
    };
    let side = s.resolution.max(1);
    let mut frame = ShadowFrame { view_proj, constants, instances, draws, key: 0, cascades: vec![view_proj], map_size: (side, side) };
    let fit = cascades.filter(|c| c.2.enabled).and_then(|(cam, aspect, c)| {
        super::cascade_setup::fit_cascades(cam, aspect, dir.as_dvec3(), origin, radius as f64, c).map(|f| (f, c))
    });
    if let Some((fit, c)) = fit {
        let side = c.resolution.clamp(16, 4096);
        let n = fit.view_proj.len() as u32;
        for m in &fit.view_proj {
            for v in m.to_cols_array() {
                v.to_bits().hash(&mut h);
            }
        }
        side.hash(&mut h);
        constants.light_view_proj = fit.view_proj[0].to_cols_array_2d();
        for (i, m) in fit.view_proj.iter().skip(1).enumerate() {
            constants.cascade_view_proj[i] = m.to_cols_array_2d();
        }
        constants.splits = fit.splits;
        constants.cascade_texel = fit.texel_world.map(|t| t * 1.5);
        constants.texel = [1.0 / (side * n) as f32, 1.0 / side as f32, 0.0, 0.0];
        constants.cascade = [n as f32, c.blend.clamp(0.0, 1.0), 0.0, 0.0];
        frame.view_proj = fit.view_proj[0];
        frame.cascades = fit.view_proj;
        frame.map_size = (side * n, side);
    }
    frame.constants = constants;
    frame.key = h.finish();
    Some(frame)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::demo::demo_scene;

    #[test]
    fn demo_has_a_shadow_caster_and_the_key_ignores_the_camera() {
        let scene = demo_scene();
        let s = ShadowSettings::default();
        let a = shadow_frame(&scene, &s, DVec3::ZERO).expect("sun casts shadows");
        let b = shadow_frame(&scene, &s, DVec3::new(1e7, 3.0, -2.0)).expect("sun");
        assert_eq!(a.key, b.key, "a static map survives camera motion");
        assert_ne!(a.constants.camera_offset, b.constants.camera_offset);
        // The scene centre projects to the middle of the map, inside the depth range.
        let c = a.view_proj * glam::Vec4::new(0.0, 0.0, 0.0, 1.0);
        assert!(c.x.abs() < 1e-4 && c.y.abs() < 1e-4 && c.z > 0.0 && c.z < 1.0, "{c:?}");
        let moved = ShadowSettings { bias_slope: 3.0, ..s };
        assert_ne!(shadow_frame(&scene, &moved, DVec3::ZERO).map(|f| f.key), Some(a.key));
    }
}
