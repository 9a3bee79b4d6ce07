//! Extremes: 4096 lights (tiled), zero-range lights, a light at the eye and one inside a surface.
#![deny(unsafe_code)]
use super::{changed_pixels, in_view, nan_like, render, Bound, Outcome};
use crate::scene::light::{scatter_point_lights, SCATTER_CUTOFF};
use crate::scene::{demo_scene, Light};
use crate::settings::{LightCulling, RenderSettings};
use crate::vk::Gpu;
use glam::{DVec3, Vec3};

pub fn many_zero_range_and_at_eye(gpu: &Gpu, _: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let base = demo_scene();
    let mut s = RenderSettings::default();
    s.light_culling.mode = LightCulling::Tiled;
    s.light_culling.cutoff = SCATTER_CUTOFF;
    let reference = render(gpu, &base, &s)?;
    let mut out = Vec::new();

    // 4096 scattered point lights, tiled.
    let mut many = base.clone();
    many.lights.extend(scatter_point_lights(&base.bounds(), 4096, SCATTER_CUTOFF));
    let img = render(gpu, &many, &s)?;
    out.push(Outcome::new("4096 lights (tiled)", "NaN-like pixels", nan_like(&img, &reference) as f64, Bound::AtMost(0.0)));
    out.push(Outcome::new("4096 lights (tiled)", "changed pixels (>2/255)", changed_pixels(&img, &reference, 2) as f64, Bound::AtLeast(100.0)));

    // Zero-range lights: zero intensity (and no ambient term: a light's ambient is lit within
    // its range whatever its intensity, as in the original), and an attenuation so steep that
    // the range is ~1e-28 (it used to overflow to an infinite range).
    let mut zero = base.clone();
    let at = in_view(&base)?;
    let mut dark = Light::point("zero_intensity", at, Vec3::ONE, 0.0);
    dark.ambient = Vec3::ZERO;
    zero.lights.push(dark);
    let mut steep = Light::point("steep", at, Vec3::ONE, 1.0);
    (steep.linear, steep.quadratic) = (1e30, 1e30);
    zero.lights.push(steep);
    let img = render(gpu, &zero, &s)?;
    out.push(Outcome::new("zero-range lights", "NaN-like pixels", nan_like(&img, &reference) as f64, Bound::AtMost(0.0)));
    out.push(Outcome::new("zero-range lights", "changed pixels (>2/255)", changed_pixels(&img, &reference, 2) as f64, Bound::AtMost(0.0)));

    // A point light exactly at the eye (distance 0 to the camera, not to a surface), and one
    // inside the floor (y = 0).
    let mut eye = base.clone();
    let p = base.active_camera().ok_or_else(|| anyhow::anyhow!("demo has no camera"))?.position;
    eye.lights.push(Light::point("at_eye", p, Vec3::ONE, 5.0));
    eye.lights.push(Light::point("in_floor", DVec3::ZERO, Vec3::ONE, 5.0));
    for culling in [LightCulling::Tiled, LightCulling::Off] {
        s.light_culling.mode = culling;
        let img = render(gpu, &eye, &s)?;
        out.push(Outcome::new(format!("light at the eye / in a surface ({culling:?})"), "NaN-like pixels", nan_like(&img, &reference) as f64, Bound::AtMost(0.0)));
    }
    Ok(out)
}
