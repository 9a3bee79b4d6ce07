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
    /// The directional light's (first) cell; identity when only spot lights cast shadows.
    pub view_proj: Mat4,
    pub constants: ShadowConstants,
    /// Instances relative to the shadow origin (all of them: casters outside the view count).
    pub instances: Vec<GpuInstance>,
    pub draws: Vec<(usize, u32)>,
    /// Changes whenever the map's contents would change.
    pub key: u64,
    /// View-projection of each cell of the depth atlas, side by side: the static map or the
    /// directional light's cascades, then one perspective map per shadowed spot light.
    pub cells: Vec<Mat4>,
    /// Width and height of the depth atlas (`side * cells` x `side`).
    pub map_size: (u32, u32),
    /// The world point the cells and instances are relative to.
    pub origin: DVec3,
}

/// Widest shadow atlas: cells shrink so that `side * cells` stays within it.
pub const MAX_ATLAS_WIDTH: u32 = 16384;

/// Spot lights that can cast shadows at once (the first ones in the light list).
pub const MAX_SPOT_SHADOWS: usize = 4;

/// `None` when no enabled light casts shadows or the scene is empty.
pub fn shadow_frame(scene: &Scene, s: &ShadowSettings, camera: DVec3) -> Option<ShadowFrame> {
    shadow_frame_with(scene, s, None, camera)
}

/// Perspective shadow projection of a spot light at `eye` (relative to the shadow origin)
/// covering its outer cone, out to the far side of the scene; also the world texel size per
/// unit of distance (for the normal offset).
fn spot_matrix(eye: Vec3, dir: Vec3, outer_cone: f32, scene_radius: f32, side: u32) -> (Mat4, f32) {
    let fov = (2.0 * outer_cone * 1.05 + 0.02).clamp(0.05, 3.0);
    let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    let near = (scene_radius * 0.002).max(0.01);
    let far = (eye.length() + scene_radius * 1.01).max(near * 2.0);
    let view = look_at_mat4(eye, eye + dir, up);
    (proj::perspective(fov, 1.0, near, far) * view, 2.0 * (fov * 0.5).tan() / side as f32)
}

/// As `shadow_frame`; with `cascades` (the main camera, its aspect ratio and the settings) the
/// directional light gets an atlas of cascades fitted to that camera (`cascade_setup`), whose
/// key changes whenever a snapped cascade moves. Spot lights that cast shadows get a
/// perspective map each (up to `MAX_SPOT_SHADOWS`).
pub fn shadow_frame_with(scene: &Scene, s: &ShadowSettings, cascades: Option<(&Camera, f32, &CascadeSettings)>, camera: DVec3) -> Option<ShadowFrame> {
    let enabled: Vec<_> = scene.lights.iter().filter(|l| l.enabled).collect();
    let sun = enabled.iter().enumerate().find_map(|(i, l)| match l.kind {
        LightKind::Directional { direction } if l.casts_shadow => direction.try_normalize().map(|d| (i, d)),
        _ => None,
    });
    let spots: Vec<(usize, DVec3, Vec3, f32)> = enabled
        .iter()
        .enumerate()
        .filter_map(|(i, l)| match l.kind {
            LightKind::Spot { position, direction, outer_cone, .. } if l.casts_shadow => direction.try_normalize().map(|d| (i, position, d, outer_cone)),
            _ => None,
        })
        .take(MAX_SPOT_SHADOWS)
        .collect();
    if sun.is_none() && spots.is_empty() {
        return None;
    }
    let bounds = scene.bounds();
    if bounds.is_empty() {
        return None;
    }
    let origin = bounds.center();
    let radius = (bounds.radius() as f32).max(1e-3);
    let mut instances = Vec::new();
    let mut draws = Vec::new();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    // The map is rendered relative to the origin: when it moves (a streamed terrain's bounds
    // follow the camera) the map must be re-rendered even if no instance moved relative to it.
    for c in origin.to_array() {
        c.to_bits().hash(&mut h);
    }
    for inst in scene.instances() {
        let rel = DMat4::from_translation(-origin) * inst.world;
        for c in rel.to_cols_array() {
            c.to_bits().hash(&mut h);
        }
        inst.mesh.hash(&mut h);
        instances.push(GpuInstance { model: rel.as_mat4().to_cols_array_2d(), normal: Mat4::IDENTITY.to_cols_array_2d(), prev_model: rel.as_mat4().to_cols_array_2d() });
        draws.push((inst.mesh, instances.len() as u32 - 1));
    }
    let offset = (camera - origin).as_vec3();
    let mut constants = ShadowConstants {
        camera_offset: [offset.x, offset.y, offset.z, sun.map(|(i, _)| i as f32).unwrap_or(-1.0)],
        params: [s.strength.clamp(0.0, 1.0), s.pcf_radius.min(4) as f32, s.pcf_randomize as u32 as f32, 0.0],
        spot_lights: [-1.0; 4],
        ..Default::default()
    };
    // Cells in the atlas and their side, fixed before any matrix is built (the cascades snap to
    // the texel grid of the side actually rendered). The atlas must fit maxImageDimension2D.
    let cascade = cascades.filter(|c| sun.is_some() && c.2.enabled && matches!(c.0.projection, crate::scene::Projection::Perspective { .. }));
    let dir_cells = match (sun, cascade) {
        (None, _) => 0,
        (Some(_), None) => 1,
        (Some(_), Some(c)) => (c.2.count as usize).clamp(1, super::cascade_setup::MAX_CASCADES),
    };
    let n = (dir_cells + spots.len()) as u32;
    let side = cascade.map(|c| c.2.resolution).unwrap_or(s.resolution).clamp(16, 4096).min(MAX_ATLAS_WIDTH / n.max(1)).max(16);
    let mut cells = Vec::new();
    let mut view_proj = Mat4::IDENTITY;
    if let Some((_, dir)) = sun {
        let half = if s.frustum_size > 0.0 { s.frustum_size } else { radius };
        let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
        let eye = -dir * radius * 2.0;
        let view = look_at_mat4(eye, Vec3::ZERO, up);
        let projection = proj::orthographic(-half, half, -half, half, radius * 0.01, radius * 4.0);
        view_proj = projection * view;
        constants.params[3] = 2.0 * half / side as f32 * 1.5;
        constants.light_view_proj = view_proj.to_cols_array_2d();
        constants.cascade = [1.0, 0.0, 0.0, 0.0];
        cells.push(view_proj);
        let fit = cascade.and_then(|(cam, aspect, c)| {
            let c = CascadeSettings { resolution: side, ..*c };
            super::cascade_setup::fit_cascades(cam, aspect, dir.as_dvec3(), origin, radius as f64, &c).map(|f| (f, c))
        });
        if let Some((fit, c)) = fit {
            constants.light_view_proj = fit.view_proj[0].to_cols_array_2d();
            for (i, m) in fit.view_proj.iter().skip(1).enumerate() {
                constants.cascade_view_proj[i] = m.to_cols_array_2d();
            }
            constants.splits = fit.splits;
            constants.cascade_texel = fit.texel_world.map(|t| t * 1.5);
            constants.cascade = [fit.view_proj.len() as f32, c.blend.clamp(0.0, 1.0), 0.0, 0.0];
            view_proj = fit.view_proj[0];
            cells = fit.view_proj;
        }
    }
    let first_spot = cells.len();
    for (k, &(index, position, dir, outer)) in spots.iter().enumerate() {
        let (m, texel) = spot_matrix((position - origin).as_vec3(), dir, outer, radius, side);
        constants.spot_view_proj[k] = m.to_cols_array_2d();
        constants.spot_lights[k] = index as f32;
        constants.spot_texel[k] = texel * 1.5;
        cells.push(m);
    }
    constants.spot = [spots.len() as f32, first_spot as f32, 0.0, 0.0];
    debug_assert_eq!(cells.len() as u32, n);
    constants.texel = [1.0 / (side * n) as f32, 1.0 / side as f32, 0.0, 0.0];
    constants.cascade[2] = n as f32;
    for m in &cells {
        for v in m.to_cols_array() {
            v.to_bits().hash(&mut h);
        }
    }
    for v in [side as f32, s.bias_constant, s.bias_slope] {
        v.to_bits().hash(&mut h);
    }
    Some(ShadowFrame { view_proj, constants, instances, draws, key: h.finish(), cells, map_size: (side * n, side), origin })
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
        // 4 cascades + 2 shadowed spots at the largest resolution still fit one atlas.
        let mut spots = scene.clone();
        for l in spots.lights.iter_mut().filter(|l| matches!(l.kind, LightKind::Spot { .. })) {
            l.casts_shadow = true;
        }
        let extra = spots.lights.iter().find(|l| matches!(l.kind, LightKind::Spot { .. })).cloned().expect("spot");
        spots.lights.push(extra);
        let c = CascadeSettings { enabled: true, resolution: 4096, ..Default::default() };
        let cam = spots.cameras[0].clone();
        let f = shadow_frame_with(&spots, &s, Some((&cam, 16.0 / 9.0, &c)), cam.position).expect("shadows");
        assert_eq!(f.cells.len(), 6);
        assert!(f.map_size.0 <= MAX_ATLAS_WIDTH && f.map_size.0 == f.map_size.1 * 6, "{:?}", f.map_size);
        assert_eq!(f.constants.spot[0], 2.0);
        let moved = ShadowSettings { bias_slope: 3.0, ..s };
        assert_ne!(shadow_frame(&scene, &moved, DVec3::ZERO).map(|f| f.key), Some(a.key));
    }
}
