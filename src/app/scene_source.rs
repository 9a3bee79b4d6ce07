//! Where a scene comes from: the built-in demo or a file (glTF, GLB, OBJ).
#![deny(unsafe_code)]
use crate::scene::{demo::demo_scene, load_scene_blocking, Camera, LoadError, Scene};
use glam::DVec3;
use std::path::Path;

/// `None` or "demo" gives the built-in demo scene, "terrain" the streamed procedural terrain; anything else is loaded as a file, with a
/// sun and a framing camera added when the file has none.
pub fn load_blocking(spec: Option<&Path>) -> Result<Scene, LoadError> {
    match spec {
        None => Ok(demo_scene()),
        Some(p) if p.as_os_str() == "demo" => Ok(demo_scene()),
        Some(p) if p.as_os_str() == "terrain" => Ok(crate::scene::terrain_scene()),
        Some(p) => {
            let mut s = load_scene_blocking(p)?;
            s.add_default_lighting_and_camera();
            Ok(s)
        }
    }
}

/// Parses "x,y,z".
pub fn parse_vec3(s: &str) -> Result<DVec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("'{s}': expected three comma-separated numbers x,y,z"));
    }
    let mut v = [0.0; 3];
    for (i, p) in parts.iter().enumerate() {
        v[i] = p.parse::<f64>().map_err(|e| format!("'{s}': component {} ('{p}'): {e}", i + 1))?;
        if !v[i].is_finite() {
            return Err(format!("'{s}': component {} is not finite", i + 1));
        }
    }
    Ok(DVec3::from_array(v))
}

/// Parses "WxH" (each 1..=16384).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("'{s}': expected WIDTHxHEIGHT, e.g. 1280x720"))?;
    let w: u32 = w.trim().parse().map_err(|e| format!("'{s}': width: {e}"))?;
    let h: u32 = h.trim().parse().map_err(|e| format!("'{s}': height: {e}"))?;
    if w == 0 || h == 0 || w > 16384 || h > 16384 {
        return Err(format!("'{s}': each side must be within 1..=16384"));
    }
    Ok((w, h))
}

/// Replaces the camera in use with one at `eye` looking at `target` (defaults: keep the
/// scene's camera, look at the scene centre).
pub fn override_camera(scene: &mut Scene, eye: Option<DVec3>, target: Option<DVec3>, fov_deg: Option<f32>) {
    if eye.is_none() && target.is_none() && fov_deg.is_none() {
        return;
    }
    let current = scene.active_camera().cloned();
    let eye = eye.or(current.as_ref().map(|c| c.position)).unwrap_or(DVec3::new(0.0, 1.0, 5.0));
    let target = target.unwrap_or_else(|| {
        current.as_ref().map(|c| c.position + c.forward().as_dvec3()).unwrap_or_else(|| scene.bounds().center())
    });
    let fov = fov_deg.map(f32::to_radians).unwrap_or(60f32.to_radians());
    let cam = Camera::look_at("cli", eye, target, fov);
    scene.cameras.push(cam);
    scene.active_camera = scene.cameras.len() - 1;
    scene.main_camera = scene.active_camera;
}
