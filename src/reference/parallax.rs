//! Parallax occlusion mapping's ground truth: the view ray through the material's height
//! field found (nearly) exactly, in the model `gbuffer.frag` approximates — the height map
//! (white = high, bilinear from the top mip level, repeat wrap) is a depth field under the
//! flat surface; in the (∇u, ∇v, n) frame the ray to the viewer `vt` moves the uv by
//! `vt.xy / max(vt.z, 0.08) · scale` per unit of depth (the same grazing clamp as the shader),
//! and the visible point is the first depth `t` where `t ≥ depth(uv − shift · t)`. The engine
//! marches that in 8–32 layers (steep parallax, Tatarchuk 2006) with a binary-search and secant
//! refinement (Policarpo et al. 2005); here it is marched in layers fine enough that the uv
//! advances at most a quarter texel per layer (at least [`MIN_LAYERS`]) and the crossing is
//! bisected to float precision, so the error of the engine's image against the reference falls
//! as its step count rises.
#![deny(unsafe_code)]
use super::geometry::SceneGeometry;
use super::surface::Textures;
use crate::scene::{TextureRef, Wrap};
use glam::{Vec2, Vec3};

/// Fewest linear layers of the ground-truth march (the engine uses 8–32 by default, at most 256).
pub const MIN_LAYERS: u32 = 256;
/// Most layers (a grazing ray across a large texture).
const MAX_LAYERS: u32 = 16384;
const BISECTIONS: u32 = 24;

/// Depth below the surface (0 top .. 1 deepest) at `uv`: `depth_at` of `gbuffer.frag`.
fn depth(tex: &Textures, r: &TextureRef, uv: Vec2) -> f32 {
    let mut rr = r.clone();
    (rr.sampler.wrap_u, rr.sampler.wrap_v) = (Wrap::Repeat, Wrap::Repeat);
    rr.srgb = false;
    1.0 - tex.sample(&rr, uv).map_or(1.0, |t| t.x)
}

/// The gradients of u and v along triangle `tri`'s plane (the cotangent frame the shader
/// builds from screen-space derivatives, here exact): `g·e = Δuv` along both edges.
fn uv_gradients(geo: &SceneGeometry, tri: usize) -> Option<(Vec3, Vec3)> {
    let t = &geo.tris[tri];
    let (p0, p1, p2) = (Vec3::from(t.v0), Vec3::from(t.v1), Vec3::from(t.v2));
    let uv = geo.attrs[tri].uv;
    let (e1, e2) = (p1 - p0, p2 - p0);
    let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
    let n = e1.cross(e2);
    let nn = n.length_squared();
    if !(nn > 1e-30) {
        return None;
    }
    let (a, b) = (e2.cross(n) / nn, n.cross(e1) / nn);
    Some((a * d1.x + b * d2.x, a * d1.y + b * d2.y))
}

/// The uv the viewer sees at a hit with flat uv `uv`, interpolated normal `n` (facing the
/// viewer's side), `to_eye` the unit direction to the viewer, `scale` = the settings' scale ×
/// the material's height scale. `uv` itself where the shader would not shift.
pub fn parallax_uv(tex: &Textures, height: &TextureRef, geo: &SceneGeometry, tri: usize, uv: Vec2, n: Vec3, to_eye: Vec3, scale: f32) -> Vec2 {
    let Some((tu, tv)) = uv_gradients(geo, tri) else { return uv };
    let (lu, lv) = (tu.length(), tv.length());
    if !(lu > 1e-20 && lv > 1e-20) {
        return uv;
    }
    let vt = Vec3::new(to_eye.dot(tu / lu), to_eye.dot(tv / lv), to_eye.dot(n));
    if !(vt.z > 0.0) {
        return uv;
    }
    let shift = Vec2::new(vt.x, vt.y) / vt.z.max(0.08) * scale;
    let below = |t: f32| t >= depth(tex, height, uv - shift * t);
    if below(0.0) {
        return uv;
    }
    let (tw, th) = tex.size(height);
    let texels = (shift.x.abs() * tw as f32).max(shift.y.abs() * th as f32);
    let layers = ((texels * 4.0).ceil() as u32).clamp(MIN_LAYERS, MAX_LAYERS);
    let mut a = 0.0f32;
    for i in 1..=layers {
        let b = i as f32 / layers as f32;
        if below(b) {
            let mut b = b;
            for _ in 0..BISECTIONS {
                let m = 0.5 * (a + b);
                if below(m) {
                    b = m;
                } else {
                    a = m;
                }
            }
            return uv - shift * b;
        }
        a = b;
    }
    uv - shift
}
