//! Extremes of precision: the demo 1e7 from the origin against the same scene at the origin
//! (FLIP), sub-millimetre camera motion at 1e7 (pixel motion), and a 1e-3 near plane with
//! geometry at 1e7 and two quads 1e-3 apart at 1e4 (reverse-Z D32, infinite far).
#![deny(unsafe_code)]
use super::{Bound, Outcome};
use crate::quality::metrics::{flip, to_rgb};
use crate::render::headless::Headless;
use crate::scene::{demo_scene, primitives, Camera, LightKind, Material, Model, Node, Projection, Scene};
use crate::settings::{DebugChannel, RenderSettings, View};
use crate::vk::Gpu;
use glam::{DAffine3, DVec3};

const SIZE: (u32, u32) = (160, 90);

/// Moves everything in `s` by `off` (model base transforms, world-space lights, cameras).
pub fn translate_scene(s: &mut Scene, off: DVec3) {
    for m in &mut s.models {
        m.base = DAffine3::from_translation(off) * m.base;
    }
    for l in &mut s.lights {
        match &mut l.kind {
            LightKind::Point { position, camera_relative: false } | LightKind::Spot { position, .. } => *position += off,
            LightKind::Point { camera_relative: true, .. } | LightKind::Directional { .. } => {}
        }
    }
    for c in &mut s.cameras {
        c.position += off;
    }
}

/// Camera-facing emissive quads of side `side` straight ahead of a camera at `eye` looking
/// down -Z, at the given distances with the given colours, drawn in the order given.
pub fn emissive_quads(eye: DVec3, near: f32, side: f32, quads: &[(f64, [f32; 3])]) -> Scene {
    let mut s = Scene::new("quads");
    for (i, &(d, e)) in quads.iter().enumerate() {
        let mut m = Material { name: format!("quad{i}"), base_color: [0.0, 0.0, 0.0, 1.0], emissive: e, emissive_strength: 1.0, ..Default::default() };
        m.derive_blinn_phong();
        s.materials.push(m);
        let mut q = primitives::quad(side, side);
        q.material = i;
        s.meshes.push(q);
        s.nodes.push(Node::new(format!("quad{i}"), DAffine3::from_translation(eye + DVec3::new(0.0, 0.0, -d))).with_meshes(vec![i]));
    }
    s.models = vec![Model::new("quads", (0..quads.len()).collect())];
    let mut cam = Camera::look_at("main", eye, eye + DVec3::new(0.0, 0.0, -1.0), 60f32.to_radians());
    cam.projection = Projection::Perspective { fov_y: 60f32.to_radians(), near };
    s.cameras = vec![cam];
    s
}

/// Share of pixels that are red (r > 128, g and b < 64) and that are green.
pub fn red_green_share(img: &image::RgbaImage) -> (f64, f64) {
    let n = (img.width() * img.height()).max(1) as f64;
    let red = img.pixels().filter(|p| p[0] > 128 && p[1] < 64 && p[2] < 64).count() as f64;
    let green = img.pixels().filter(|p| p[1] > 128 && p[0] < 64 && p[2] < 64).count() as f64;
    (red / n, green / n)
}

/// The largest distance (pixels, Chebyshev, capped at `cap`) from a pixel of `b` to the nearest
/// pixel of `a` with the same colour (every channel within `tol` levels): how far the image moved.
pub fn pixel_motion(a: &image::RgbaImage, b: &image::RgbaImage, tol: i32, cap: i32) -> i32 {
    let (w, h) = (a.width() as i32, a.height() as i32);
    let same = |p: &image::Rgba<u8>, q: &image::Rgba<u8>| (0..3).all(|c| (p[c] as i32 - q[c] as i32).abs() <= tol);
    let mut worst = 0;
    for y in 0..h {
        for x in 0..w {
            let q = b.get_pixel(x as u32, y as u32);
            let r = (0..=cap)
                .find(|&r| {
                    (-r..=r).any(|dy| (-r..=r).any(|dx| {
                        let (xx, yy) = (x + dx, y + dy);
                        xx >= 0 && yy >= 0 && xx < w && yy < h && same(a.get_pixel(xx as u32, yy as u32), q)
                    }))
                })
                .unwrap_or(cap + 1);
            worst = worst.max(r);
        }
    }
    worst
}

fn render_pair(gpu: &Gpu, a: &Scene, b: &Scene, s: &RenderSettings) -> anyhow::Result<(image::RgbaImage, image::RgbaImage)> {
    let mut h = Headless::new(gpu, SIZE.0, SIZE.1)?;
    h.renderer.set_scene(a, s)?;
    let ia = h.render(a, s, 2)?;
    h.finish()?;
    h.renderer.set_scene(b, s)?;
    let ib = h.render(b, s, 2)?;
    h.finish()?;
    Ok((ia, ib))
}

/// The demo moved by +1e7 on x and z renders like the one at the origin.
pub fn far_from_origin(gpu: &Gpu, _: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let s = RenderSettings::default();
    let base = demo_scene();
    let mut far = base.clone();
    translate_scene(&mut far, DVec3::new(1e7, 0.0, 1e7));
    let (a, b) = render_pair(gpu, &base, &far, &s)?;
    let f = flip(&to_rgb(&a), &to_rgb(&b)).0;
    let case = "demo 1e7 from the origin vs at the origin";
    Ok(vec![
        Outcome::new(case, "FLIP mean", f.mean as f64, Bound::AtMost(0.01)),
        Outcome::new(case, "FLIP p95", f.p95 as f64, Bound::AtMost(0.05)),
        Outcome::new(case, "pixel motion px", pixel_motion(&a, &b, 8, 4) as f64, Bound::AtMost(1.0)),
    ])
}

/// At 1e7 from the origin, a 0.5 mm camera move moves no pixel by more than 1 px; a 50 cm move
/// (the control) moves pixels by at least 2 px. Motion is measured on the linear-depth xray
/// (geometry only: the final frame and the albedo have sub-pixel floor checkers near the
/// horizon whose aliasing flips with any eye move, and SSAO noise, which is not pixel motion);
/// the final frames are compared with FLIP.
pub fn sub_mm_motion(gpu: &Gpu, o: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let s = RenderSettings::default();
    let depth = RenderSettings { view: View::Xray(DebugChannel::Depth), ..s.clone() };
    let mut far = demo_scene();
    translate_scene(&mut far, DVec3::new(1e7, 0.0, 1e7));
    let right = far.active_camera().ok_or_else(|| anyhow::anyhow!("demo has no camera"))?.right().as_dvec3();
    let moved = |d: f64| {
        let mut m = far.clone();
        for c in &mut m.cameras {
            c.position += right * d;
        }
        m
    };
    let (a, b) = render_pair(gpu, &far, &moved(5e-4), &s)?;
    let (ga, gb) = render_pair(gpu, &far, &moved(5e-4), &depth)?;
    let (_, gc) = render_pair(gpu, &far, &moved(0.5), &depth)?;
    let f = flip(&to_rgb(&a), &to_rgb(&b)).0;
    o.save("motion_a", &a);
    o.save("motion_b_0.5mm", &b);
    o.save("motion_depth_a", &ga);
    o.save("motion_depth_b_0.5mm", &gb);
    o.save("motion_depth_c_20cm", &gc);
    Ok(vec![
        Outcome::new("0.5 mm camera move at 1e7", "pixel motion px (depth)", pixel_motion(&ga, &gb, 8, 4) as f64, Bound::AtMost(1.0))
            .note(format!("final frame: {} px", pixel_motion(&a, &b, 8, 4))),
        Outcome::new("0.5 mm camera move at 1e7", "FLIP mean (final)", f.mean as f64, Bound::AtMost(0.01)).note(format!("p95 {:.4}", f.p95)),
        Outcome::new("50 cm camera move at 1e7 (control)", "pixel motion px (depth)", pixel_motion(&ga, &gc, 8, 4) as f64, Bound::AtLeast(2.0)),
    ])
}

/// Near plane 1e-3: a quad 1e7 away fills the view; two quads 1e-3 apart at 1e4 resolve in both
/// draw orders (the nearer, red, covers the frame).
pub fn near_plane(gpu: &Gpu, _: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let s = RenderSettings::default();
    let near = 1e-3;
    let mut h = Headless::new(gpu, 64, 64)?;
    let mut out = Vec::new();
    let far = emissive_quads(DVec3::ZERO, near, 4e7, &[(1e7, [1.0, 0.0, 0.0])]);
    h.renderer.set_scene(&far, &s)?;
    let img = h.render(&far, &s, 1)?;
    h.finish()?;
    out.push(Outcome::new("near 1e-3, quad at 1e7", "covered share", red_green_share(&img).0, Bound::AtLeast(0.99)));
    for (order, quads) in [("red drawn first", [(1e4, [1.0, 0.0, 0.0]), (1e4 + 1e-3, [0.0, 1.0, 0.0])]), ("green drawn first", [(1e4 + 1e-3, [0.0, 1.0, 0.0]), (1e4, [1.0, 0.0, 0.0])])] {
        let scene = emissive_quads(DVec3::ZERO, near, 2e4, &quads);
        h.renderer.set_scene(&scene, &s)?;
        let img = h.render(&scene, &s, 1)?;
        h.finish()?;
        out.push(Outcome::new(format!("near 1e-3, 1e-3 apart at 1e4 ({order})"), "nearer quad share", red_green_share(&img).0, Bound::AtLeast(0.99)));
    }
    Ok(out)
}
