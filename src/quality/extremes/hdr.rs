//! Extremes at the input of every HDR pass: NaN, +Inf, 1e30 (overflows the fp16 G-buffer and
//! HDR targets to Inf) and 65504 (fp16 max) as an emissive value, rendered with lighting only,
//! then with bloom, auto exposure, TAA and SSAO in turn, and a NaN-normal mesh into SSAO and
//! lighting; a 1e6-intensity light, and an all-black then an all-NaN frame into auto exposure.
#![deny(unsafe_code)]
use super::{add_object, changed_pixels, dilate, facing_camera, in_view, nan_like, plain, render_at, Bound, Outcome, H, W};
use crate::render::headless::Headless;
use crate::scene::{demo_scene, primitives, Light, Scene};
use crate::settings::{DebugChannel, RenderSettings, View};
use crate::vk::Gpu;
use glam::{DAffine3, Vec3};

/// The demo's emissive material.
const GLOW: usize = 4;
const SIZE: (u32, u32) = (128, 72);
const FRAMES: u32 = 4;

fn with_emissive(e: f32) -> Scene {
    let mut s = demo_scene();
    s.materials[GLOW].emissive = [e; 3];
    s.materials[GLOW].emissive_strength = 1.0;
    s
}

/// The HDR configurations: which pass reads the non-finite value first.
fn configs() -> Vec<(&'static str, RenderSettings)> {
    let mut lighting = RenderSettings::default();
    (lighting.fxaa.enabled, lighting.ssao.enabled, lighting.bloom.enabled, lighting.auto_exposure.enabled) = (false, false, false, false);
    let mut bloom = lighting.clone();
    bloom.bloom.enabled = true;
    let mut exposure = lighting.clone();
    exposure.auto_exposure.enabled = true;
    let mut taa = lighting.clone();
    taa.taa.enabled = true;
    let mut ssao = lighting.clone();
    ssao.ssao.enabled = true;
    vec![("lighting+tonemap", lighting), ("bloom", bloom), ("auto exposure", exposure), ("taa", taa), ("ssao", ssao)]
}

pub fn non_finite_inputs(gpu: &Gpu, _: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let (w, h) = SIZE;
    let mut hl = Headless::new(gpu, w, h)?;
    let reference = with_emissive(0.0);
    // Where the material is: the albedo xray with a distinct base colour.
    let mut xray = RenderSettings::default();
    xray.view = View::Xray(DebugChannel::Albedo);
    hl.renderer.set_scene(&reference, &xray)?;
    let a0 = hl.render(&reference, &xray, 1)?;
    let mut marked = with_emissive(0.0);
    marked.materials[GLOW].base_color = [1.0, 0.0, 1.0, 1.0];
    marked.materials[GLOW].maps.base_color = None;
    hl.renderer.set_scene(&marked, &xray)?;
    let a1 = hl.render(&marked, &xray, 1)?;
    let object: Vec<bool> = a0.pixels().zip(a1.pixels()).map(|(p, q)| p != q).collect();
    if object.iter().filter(|&&b| b).count() < 20 {
        anyhow::bail!("the demo's emissive box is not in view");
    }
    // A non-finite value is dropped on its own pixels (TAA's 3×3 neighbourhood and FXAA may
    // reach 2 pixels further); a finite one is clamped and blooms within the blur's support.
    let own = dilate(&object, w, h, 2);
    let mut out = Vec::new();
    for (label, s) in configs() {
        // A fresh renderer per image: TAA's history and jitter phase, and the adapted
        // exposure, would otherwise carry over from the previous render.
        let base = render_at(gpu, &reference, &s, SIZE, FRAMES)?;
        let glow = (s.bloom.factor() * (4 * s.bloom.passes + 2)) as i32 + 2;
        let near = if s.bloom.enabled { dilate(&object, w, h, glow) } else { own.clone() };
        for (name, v) in [("NaN", f32::NAN), ("+Inf", f32::INFINITY), ("1e30", 1.0e30), ("65504", 65504.0)] {
            let scene = with_emissive(v);
            let img = render_at(gpu, &scene, &s, SIZE, FRAMES)?;
            let case = format!("{name} emissive into {label}");
            let outside = |region: &[bool]| base.pixels().zip(img.pixels()).enumerate().filter(|(i, (p, q))| p != q && !region[*i]).count();
            let nan_outside = base.pixels().zip(img.pixels()).enumerate().filter(|(i, (p, q))| super::black(q) && !super::black(p) && !own[*i]).count();
            out.push(Outcome::new(case.clone(), "NaN-like pixels off the object", nan_outside as f64, Bound::AtMost(0.0)));
            // Auto exposure legitimately re-exposes the whole frame for a finite hot emitter.
            if !(s.auto_exposure.enabled && v.is_finite()) {
                out.push(Outcome::new(case, "changed pixels off the object", outside(&near) as f64, Bound::AtMost(0.0)));
            }
        }
    }
    // NaN vertex normals into the G-buffer: SSAO's and lighting's normal input.
    let mut s = RenderSettings::default();
    (s.ssao.enabled, s.bloom.enabled, s.taa.enabled) = (true, true, true);
    let demo = demo_scene();
    let base = render_at(gpu, &demo, &s, SIZE, FRAMES)?;
    let mut bad = demo.clone();
    let mut cube = primitives::cube(0.6);
    for v in &mut cube.vertices {
        v.normal = [f32::NAN; 3];
    }
    add_object(&mut bad, cube, plain([0.8, 0.8, 0.8, 1.0]), DAffine3::from_translation(in_view(&demo)?));
    let img = render_at(gpu, &bad, &s, SIZE, FRAMES)?;
    out.push(Outcome::new("NaN normals into ssao+lighting+bloom+taa", "NaN-like pixels", nan_like(&img, &base) as f64, Bound::AtMost(0.0)));
    out.push(Outcome::new("NaN normals into ssao+lighting+bloom+taa", "changed pixels (drawn)", changed_pixels(&img, &base, 2) as f64, Bound::AtLeast(20.0)));
    hl.finish()?;
    Ok(out)
}

/// A 1e6-intensity light, then an all-black frame (no light, no sky, nothing emissive: no
/// log(0)) and an all-NaN frame into auto exposure; back on the demo the adapted exposure is
/// finite and the frame is not flat.
pub fn exposure_black_and_nan_frames(gpu: &Gpu, _: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let mut s = RenderSettings::default();
    s.auto_exposure.enabled = true;
    s.bloom.enabled = true;
    let demo = demo_scene();
    let reference = render_at(gpu, &demo, &s, (W, H), 6)?;
    let mut out = Vec::new();

    let mut hot = demo.clone();
    hot.lights.push(Light::point("hot", in_view(&demo)?, Vec3::ONE, 1e6));
    let img = render_at(gpu, &hot, &s, (W, H), 6)?;
    out.push(Outcome::new("1e6-intensity light", "NaN-like pixels", nan_like(&img, &reference) as f64, Bound::AtMost(0.0)));

    let mut dark = Scene::new("dark");
    dark.cameras = demo.cameras.clone();
    add_object(&mut dark, primitives::plane(20.0, 20.0, 1, 1, 1.0), plain([0.5, 0.5, 0.5, 1.0]), DAffine3::IDENTITY);
    let mut dark_s = s.clone();
    dark_s.sky.enabled = false;
    let mut nan = dark.clone();
    let mut m = plain([0.0, 0.0, 0.0, 1.0]);
    (m.emissive, m.emissive_strength) = ([f32::NAN, f32::INFINITY, f32::NAN], 1.0);
    add_object(&mut nan, primitives::quad(40.0, 40.0), m, facing_camera(&demo, in_view(&demo)?)?);
    let mut h = Headless::new(gpu, W, H)?;
    for scene in [&dark, &nan] {
        h.renderer.set_scene(scene, &dark_s)?;
        h.render(scene, &dark_s, 8)?;
    }
    h.renderer.set_scene(&demo, &s)?;
    let after = h.render(&demo, &s, 60)?;
    h.finish()?;
    out.push(Outcome::new("demo after black + NaN frames (auto exposure)", "NaN-like pixels", nan_like(&after, &reference) as f64, Bound::AtMost(0.0)));
    let mut v: Vec<[u8; 3]> = after.pixels().map(|p| [p[0], p[1], p[2]]).collect();
    v.sort_unstable();
    v.dedup();
    out.push(Outcome::new("demo after black + NaN frames (auto exposure)", "distinct colours", v.len() as f64, Bound::AtLeast(100.0)));
    Ok(out)
}
