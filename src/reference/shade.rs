//! CPU mirror of the lighting pass (`shaders/include/lighting_main.glsl`) and of the procedural
//! sky (`shaders/include/sky_main.glsl`), fed with the same per-frame data (`render::extract`:
//! camera-relative lights, ambient, shading mode, fog and rim), so the reference differs from
//! the engine only in what the real-time passes approximate: visibility (shadow maps), ambient
//! occlusion (SSAO) and pixel coverage (one sample per pixel).
#![deny(unsafe_code)]
use super::surface::Surface;
use crate::gpu_types::{FrameConstants, GpuLight, SkyPush, LIGHT_DIRECTIONAL, LIGHT_SPOT};
use crate::render::brdf;
use glam::Vec3;

fn v3(a: &[f32; 4]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    if t.is_nan() {
        return if x >= e1 { 1.0 } else { 0.0 };
    }
    t * t * (3.0 - 2.0 * t)
}

/// `light_tiles.glsl::range_window`.
fn range_window(d: f32, r: f32) -> f32 {
    if r < 0.0 {
        return 1.0;
    }
    let x = d / r.max(1e-20);
    let x2 = x * x;
    let w = (1.0 - x2 * x2).clamp(0.0, 1.0);
    w * w
}

/// Direction and unoccluded distance towards light `l` from `pos`, and the attenuation
/// (range window × distance falloff × spot cone); `None` when it adds nothing.
pub fn light_dir(l: &GpuLight, pos: Vec3) -> Option<(Vec3, f32, f32)> {
    let kind = l.position[3] as u32;
    if kind == LIGHT_DIRECTIONAL {
        let d = -v3(&l.direction).normalize_or(Vec3::NEG_Y);
        return Some((d, f32::INFINITY, 1.0));
    }
    let d = v3(&l.position) - pos;
    let dist = d.length();
    let dir = d / dist.max(1e-6);
    let mut atten = range_window(dist, l.ambient[3]) / (1.0 + l.attenuation[0] * dist + l.attenuation[1] * dist * dist);
    if kind == LIGHT_SPOT {
        let c = (-dir).dot(v3(&l.direction).normalize_or(Vec3::NEG_Y));
        atten *= smoothstep(l.attenuation[3], l.attenuation[2], c);
    }
    (atten > 0.0).then_some((dir, dist, atten))
}

/// A sample's shading split the way the reference needs it: `ambient` is multiplied by the
/// ambient occlusion term, `direct` is the sum over lights (visibility applied), `emitted`
/// the emissive + rim terms; fog is applied by `finish`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Shaded {
    pub ambient: Vec3,
    pub direct: Vec3,
    pub emitted: Vec3,
}

/// Lighting of `s` at camera-relative `pos` seen from the eye at the origin, with
/// `visibility(i, dir, dist)` ∈ [0, 1] the shadow factor of light `i` (already including the
/// shadow strength), as lighting_main.glsl.
pub fn shade(f: &FrameConstants, lights: &[GpuLight], s: &Surface, pos: Vec3, view: Vec3, mut visibility: impl FnMut(usize, Vec3, f32) -> f32) -> Shaded {
    let shading = f.counts[1];
    if shading == 2 {
        return Shaded { emitted: s.albedo + s.emissive, ..Default::default() };
    }
    let n = s.n;
    let v = view;
    let pbr = shading == 3;
    let phong = shading == 1;
    let amb_response = if pbr {
        let f0 = Vec3::splat(0.04).lerp(s.albedo, s.metallic);
        s.albedo * (1.0 - s.metallic) * (Vec3::ONE - f0) + f0
    } else {
        s.albedo
    };
    let ao = s.occlusion;
    let mut out = Shaded { ambient: v3(&f.ambient) * amb_response * ao, ..Default::default() };
    for (i, l) in lights.iter().enumerate() {
        let Some((ld, dist, atten)) = light_dir(l, pos) else { continue };
        let mut intensity = l.direction[3];
        let lam = if pbr { amb_response } else { s.albedo };
        out.ambient += atten * v3(&l.ambient) * lam * ao;
        let ndl = n.dot(ld).max(0.0);
        let contrib = if pbr {
            intensity * std::f32::consts::PI * v3(&l.diffuse) * brdf::pbr_direct(n, v, ld, s.albedo, s.metallic, s.roughness)
        } else {
            let mut spec = 0.0;
            if ndl > 0.0 {
                spec = if phong {
                    let r = (-ld) - 2.0 * n.dot(-ld) * n;
                    r.dot(v).max(0.0).powf(s.shininess)
                } else {
                    n.dot((ld + v).normalize_or_zero()).max(0.0).powf(s.shininess)
                };
            }
            intensity * (v3(&l.diffuse) * s.albedo * ndl + v3(&l.specular) * s.spec * spec)
        };
        if contrib.max_element() <= 0.0 {
            continue;
        }
        intensity = visibility(i, ld, dist);
        out.direct += atten * intensity * contrib;
    }
    out.emitted = s.emissive;
    let rim_k = f.fog_rim[1];
    if rim_k > 0.0 {
        let rim = smoothstep(f.fog_rim[2], f.fog_rim[3], 1.0 - n.dot(v).max(0.0));
        out.emitted += rim * rim_k * s.albedo;
    }
    out
}

/// Distance fog factor at camera-relative `pos` (0: none), as lighting_main.glsl.
pub fn fog_factor(f: &FrameConstants, pos: Vec3) -> f32 {
    if f.fog[3] > 0.0 {
        (1.0 - (-(f.fog[3] * pos.length()).powf(f.fog_rim[0])).exp()).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

pub fn fog_color(f: &FrameConstants) -> Vec3 {
    v3(&f.fog)
}

/// The procedural sky of `sky_main.glsl` (gradient + the sun disc of `sun`), or lighting's
/// gradient alone when the sky pass is off (`sun` None then).
pub fn sky(f: &FrameConstants, sun: Option<&SkyPush>, dir: Vec3) -> Vec3 {
    let bg = v3(&f.background) * 2.5;
    let horizon = bg.lerp(Vec3::splat(2.2), 0.5);
    let ground = bg * 0.3;
    let mut c = if dir.y >= 0.0 { horizon.lerp(bg, dir.y.powf(0.6)) } else { horizon.lerp(ground, (-dir.y).powf(0.5)) };
    if let Some(p) = sun.filter(|p| p.sun_color[3] > 0.5) {
        let d = dir.dot(v3(&p.sun_dir));
        let edge = p.sun_dir[3];
        let col = v3(&p.sun_color);
        c += col * smoothstep(edge - (1.0 - edge) * 0.5, edge, d);
        c += col * 0.02 * d.max(0.0).powf(256.0);
    }
    if !c.is_finite() {
        return Vec3::ZERO;
    }
    c.clamp(Vec3::ZERO, Vec3::splat(60000.0))
}
