//! Scalar-volume rendering modes (volume_accum / volume_march): MIP, MinIP and the mean
//! against a CPU reference along the same camera rays, every mode against composite, gradient
//! shading by the light, pre-integration at a large step against a fine-step reference, the
//! clip box and plane as masks, extremes (constant and 1x1xN volumes, tiny and huge steps), and
//! goldens of the hydrogen atom (composite viridis + shading, MIP).
mod common;
use glam::{DVec3, Vec3, Vec4};
use voxen::render::headless::Headless;
use voxen::scene::transfer::{ColorPoint, Colormap, OpacityPoint, TransferFunction};
use voxen::scene::{load_scene_blocking, Camera, Light, Scene, SceneVolume};
use voxen::settings::{ClipSettings, RenderSettings, ScalarMode, ToneOperator, VoxelRenderMode, VoxelRenderSettings};
use voxen::voxel::grid::DensityGrid;
use voxen::vk::Gpu;

const W: u32 = 96;
const H: u32 = 96;
const N: u32 = 32;

/// A smooth analytic field: two Gaussian blobs over a floor of 0.15 (one corner voxel 0 so the
/// normalisation keeps the values), placed as a unit-voxel volume centred on the origin.
fn blobs(n: u32) -> SceneVolume {
    let c = n as f32 * 0.5;
    let g = DensityGrid::from_fn([n, n, n], |p| {
        if p == [0, 0, 0] {
            return 0.0;
        }
        let q = Vec3::new(p[0] as f32 + 0.5, p[1] as f32 + 0.5, p[2] as f32 + 0.5);
        let a = (-(q - Vec3::new(c - 4.0, c, c)).length_squared() / (2.0 * 25.0)).exp();
        let b = 0.6 * (-(q - Vec3::new(c + 7.0, c + 3.0, c - 2.0)).length_squared() / (2.0 * 9.0)).exp();
        0.15 + 0.85 * (a + b).min(1.0)
    });
    let h = n as f64 * 0.5;
    SceneVolume::from_density("blobs", &g, DVec3::splat(-h), DVec3::ONE).expect("volume")
}

fn scene_of(v: SceneVolume, eye: DVec3, light: Option<Vec3>) -> Scene {
    let mut s = Scene::new("volume");
    s.volumes.push(v);
    s.cameras.push(Camera::look_at("cam", eye, DVec3::ZERO, 40f32.to_radians()));
    if let Some(d) = light {
        s.lights.push(Light::directional("sun", d, Vec3::ONE, 1.0));
    }
    s.add_default_lighting_and_camera();
    s
}

/// Plain output: no sky (the lighting pass's background gradient, darkened), no FXAA / SSAO,
/// tone mapping a clamp only, so a pixel is the sRGB encoding of the linear HDR colour.
fn plain(voxel: VoxelRenderSettings) -> RenderSettings {
    let mut s = RenderSettings { voxel, ..Default::default() };
    s.sky.enabled = false;
    s.lighting.background = [0.0; 3];
    s.fxaa.enabled = false;
    s.ssao.enabled = false;
    s.tonemap.operator = ToneOperator::None;
    s
}

fn projection(scalar: ScalarMode) -> VoxelRenderSettings {
    VoxelRenderSettings { mode: VoxelRenderMode::RayMarch, scalar, step_size: 0.25, max_steps: 2048, ..Default::default() }
}

/// Grey ramp (sRGB gray: a pixel shows the value itself) at full opacity.
fn gray_opaque() -> TransferFunction {
    TransferFunction { range: (0.0, 1.0), colors: Colormap::Gray.color_points(0.0, 1.0), opacity: vec![OpacityPoint { value: 0.0, opacity: 1.0 }] }
}

/// One frame at W x H with the transfer function `tf` (`VOXEN_SAVE_RENDERS=PREFIX` also writes
/// each render to target/test-out/ for a look).
fn render_tf(gpu: &Gpu, scene: &Scene, s: &RenderSettings, tf: Option<TransferFunction>) -> image::RgbaImage {
    let mut h = Headless::new(gpu, W, H).expect("headless");
    h.renderer.set_transfer_function(tf);
    h.renderer.set_scene(scene, s).expect("upload");
    let img = h.render(scene, s, 1).expect("render");
    h.finish().expect("finish");
    if let Ok(name) = std::env::var("VOXEN_SAVE_RENDERS") {
        static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let k = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let _ = img.save(common::out_dir().join(format!("{name}_{k:03}_{:?}.png", s.voxel.scalar)));
    }
    img
}

fn mean_abs(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let d: u64 = a.as_raw().chunks(4).zip(b.as_raw().chunks(4)).map(|(p, q)| (0..3).map(|k| (p[k] as i64 - q[k] as i64).unsigned_abs()).sum::<u64>()).sum();
    d as f64 / (a.width() * a.height() * 3) as f64
}

/// Trilinear sample of the volume's data at volume-space point p (voxel v covers [v, v+1],
/// clamp to edge), as the GPU's linear sampler does.
fn trilinear(v: &SceneVolume, p: Vec3) -> f32 {
    let voxen::scene::VolumeData::Scalar(data) = &v.data else { panic!("scalar") };
    let d = v.dims;
    let at = |x: i32, y: i32, z: i32| {
        let c = |i: i32, n: u32| i.clamp(0, n as i32 - 1) as usize;
        data[c(x, d[0]) + d[0] as usize * (c(y, d[1]) + d[1] as usize * c(z, d[2]))] as f32 / 65535.0
    };
    let q = p - Vec3::splat(0.5);
    let f = q.floor();
    let (i, j, k) = (f.x as i32, f.y as i32, f.z as i32);
    let t = q - f;
    let mut out = 0.0;
    for (dz, wz) in [(0, 1.0 - t.z), (1, t.z)] {
        for (dy, wy) in [(0, 1.0 - t.y), (1, t.y)] {
            for (dx, wx) in [(0, 1.0 - t.x), (1, t.x)] {
                out += wx * wy * wz * at(i + dx, j + dy, k + dz);
            }
        }
    }
    out
}

/// The samples (every 1/16 voxel) of the volume along pixel (x, y)'s camera ray, as the shader
/// builds it (t = 1 at the near plane, through the box).
fn ray_samples(v: &SceneVolume, cam: &Camera, x: u32, y: u32) -> Vec<f32> {
    let inv = cam.view_proj_relative(W as f32 / H as f32).inverse();
    let uv = glam::Vec2::new((x as f32 + 0.5) / W as f32, (y as f32 + 0.5) / H as f32);
    let c = inv * Vec4::new(uv.x * 2.0 - 1.0, uv.y * 2.0 - 1.0, 1.0, 1.0);
    let dir = c.truncate() / c.w;
    let o = ((cam.position - v.origin) / v.voxel_size).as_vec3();
    let d = dir / v.voxel_size.as_vec3();
    let dims = Vec3::new(v.dims[0] as f32, v.dims[1] as f32, v.dims[2] as f32);
    let (mut t0, mut t1) = (1.0f32, f32::MAX);
    for k in 0..3 {
        if d[k] == 0.0 {
            if o[k] < 0.0 || o[k] > dims[k] {
                return vec![];
            }
            continue;
        }
        let (a, b) = ((0.0 - o[k]) / d[k], (dims[k] - o[k]) / d[k]);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    if t0 > t1 {
        return vec![];
    }
    let dt = (1.0 / 16.0) / d.length();
    let mut out = Vec::new();
    let mut t = t0;
    while t < t1 {
        out.push(trilinear(v, o + d * t));
        t += dt;
    }
    out
}

#[test]
fn mip_minip_and_average_match_the_cpu_projection_of_each_ray() {
    let Some(gpu) = common::gpu() else { return };
    let eye = DVec3::new(3.0, 5.0, 60.0);
    let scene = scene_of(blobs(N), eye, None);
    let cam = scene.cameras[scene.active_camera].clone();
    let v = &scene.volumes[0];
    // At full opacity the projected value's colour hides the background: a pixel is the value.
    type Reduce = fn(&[f32]) -> f32;
    let cases: [(ScalarMode, Reduce, f64, u8); 3] = [
        (ScalarMode::Mip, |s| s.iter().copied().fold(f32::MIN, f32::max), 0.5, 3),
        (ScalarMode::MinIp, |s| s.iter().copied().fold(f32::MAX, f32::min), 0.5, 3),
        (ScalarMode::Average, |s| s.iter().sum::<f32>() / s.len() as f32, 0.5, 3),
    ];
    for (mode, reduce, mean_tol, max_tol) in cases {
        let img = render_tf(&gpu, &scene, &plain(projection(mode)), Some(gray_opaque()));
        let (mut sum, mut max, mut n) = (0.0f64, 0u8, 0u32);
        for y in 0..H {
            for x in 0..W {
                let s = ray_samples(v, &cam, x, y);
                let got = img.get_pixel(x, y)[0];
                // Rays that graze the box (few samples) are left out: their sample positions
                // depend on the step more than on the mode.
                if s.len() < 32 {
                    continue;
                }
                let want = (reduce(&s).clamp(0.0, 1.0) * 255.0).round() as u8;
                let e = got.abs_diff(want);
                sum += e as f64;
                max = max.max(e);
                n += 1;
            }
        }
        let mean = sum / n as f64;
        println!("{mode:?}: {n} rays, |GPU - CPU| mean {mean:.3} max {max} (8-bit levels)");
        assert!(n > 2000, "{mode:?}: the volume covers {n} pixels");
        assert!(mean <= mean_tol && max <= max_tol, "{mode:?}: mean {mean:.3} (<= {mean_tol}), max {max} (<= {max_tol})");
    }
    common::assert_clean(&gpu);
}

#[test]
fn every_mode_differs_from_composite_and_from_nothing() {
    let Some(gpu) = common::gpu() else { return };
    let scene = scene_of(blobs(N), DVec3::new(3.0, 5.0, 60.0), None);
    // Opacity from 0 up: the floor (0.15) that MinIP shows has some.
    let tf = TransferFunction::colormap(Colormap::Viridis, 0.0, 0.9);
    let composite = render_tf(&gpu, &scene, &plain(projection(ScalarMode::Accumulate)), Some(tf.clone()));
    let off = render_tf(&gpu, &scene, &plain(VoxelRenderSettings { mode: VoxelRenderMode::Off, ..Default::default() }), None);
    assert!(mean_abs(&composite, &off) > 5.0, "composite draws something");
    let mut seen = vec![composite.clone()];
    for mode in [ScalarMode::Mip, ScalarMode::MinIp, ScalarMode::Average, ScalarMode::Iso] {
        let img = render_tf(&gpu, &scene, &plain(VoxelRenderSettings { iso: 0.5, ..projection(mode) }), Some(tf.clone()));
        let d = mean_abs(&img, &composite);
        println!("{mode:?}: mean |difference| to composite {d:.2}, to nothing {:.2}", mean_abs(&img, &off));
        assert!(d > 2.0 && mean_abs(&img, &off) > 2.0, "{mode:?} differs from composite ({d:.2}) and from no volume");
        for other in &seen {
            assert!(mean_abs(&img, other) > 1.0, "{mode:?} differs from the modes before it");
        }
        seen.push(img);
    }
    common::assert_clean(&gpu);
}

#[test]
fn shading_lights_the_side_facing_the_light() {
    let Some(gpu) = common::gpu() else { return };
    // Light travelling towards -x: the +x side (right half of the image) faces it.
    let scene = scene_of(blobs(N), DVec3::new(0.0, 0.0, 60.0), Some(Vec3::new(-1.0, 0.0, -0.2)));
    let tf = TransferFunction {
        range: (0.0, 1.0),
        colors: vec![ColorPoint { value: 0.0, rgb: [0.6, 0.6, 0.6] }],
        opacity: vec![OpacityPoint { value: 0.3, opacity: 0.0 }, OpacityPoint { value: 0.5, opacity: 1.0 }],
    };
    let flat = VoxelRenderSettings { max_opacity: 1.0, ..projection(ScalarMode::Accumulate) };
    let unshaded = render_tf(&gpu, &scene, &plain(flat), Some(tf.clone()));
    let shaded = render_tf(&gpu, &scene, &plain(VoxelRenderSettings { shading: true, ..flat }), Some(tf));
    let d = mean_abs(&shaded, &unshaded);
    // Mean green of the pixels the shell covers (unshaded grey, the background is white), right / left of the centre.
    let half = |img: &image::RgbaImage, right: bool| -> f64 {
        let xs = if right { W / 2 + 4..W } else { 0..W / 2 - 4 };
        let px: Vec<f64> = xs.flat_map(|x| (0..H).map(move |y| (x, y))).filter(|&(x, y)| unshaded.get_pixel(x, y)[2] < 240).map(|(x, y)| img.get_pixel(x, y)[1] as f64).collect();
        px.iter().sum::<f64>() / px.len().max(1) as f64
    };
    let (r, l) = (half(&shaded, true) - half(&unshaded, true), half(&shaded, false) - half(&unshaded, false));
    println!("shading: mean |difference| {d:.2}; shaded - unshaded mean green: lit side {r:.2}, far side {l:.2}");
    assert!(d > 2.0, "shading changes the image ({d:.2})");
    assert!(r > l + 5.0, "the side facing the light is brighter: {r:.2} vs {l:.2}");
    common::assert_clean(&gpu);
}

#[test]
fn preintegration_at_a_large_step_is_closer_to_the_fine_reference() {
    let Some(gpu) = common::gpu() else { return };
    let scene = scene_of(blobs(N), DVec3::new(3.0, 5.0, 60.0), None);
    // A thin shell: opacity only in a narrow band of values.
    let tf = TransferFunction {
        range: (0.0, 1.0),
        colors: vec![ColorPoint { value: 0.0, rgb: [0.3, 0.01, 0.01] }, ColorPoint { value: 1.0, rgb: [0.6, 0.05, 0.01] }],
        opacity: vec![
            OpacityPoint { value: 0.55, opacity: 0.0 },
            OpacityPoint { value: 0.6, opacity: 1.0 },
            OpacityPoint { value: 0.65, opacity: 0.0 },
        ],
    };
    let at = |step: f32, preintegrated: bool| {
        let v = VoxelRenderSettings { step_size: step, preintegrated, max_opacity: 0.8, max_steps: 8192, ..projection(ScalarMode::Accumulate) };
        render_tf(&gpu, &scene, &plain(v), Some(tf.clone()))
    };
    let reference = at(1.0 / 16.0, false);
    let plain4 = at(4.0, false);
    let pre4 = at(4.0, true);
    let (e_plain, e_pre) = (mean_abs(&plain4, &reference), mean_abs(&pre4, &reference));
    let rgb = common::golden::to_rgb;
    let (f_plain, _) = common::golden::flip(&rgb(&reference), &rgb(&plain4));
    let (f_pre, _) = common::golden::flip(&rgb(&reference), &rgb(&pre4));
    println!("step 4 vs step 1/16: mean |error| plain {e_plain:.3}, pre-integrated {e_pre:.3} (8-bit levels); FLIP mean plain {:.4}, pre-integrated {:.4}", f_plain.mean, f_pre.mean);
    assert!(mean_abs(&reference, &render_tf(&gpu, &scene, &plain(VoxelRenderSettings { mode: VoxelRenderMode::Off, ..Default::default() }), None)) > 3.0, "the shell is visible");
    assert!(e_pre < e_plain * 0.7 && f_pre.mean < f_plain.mean, "pre-integrated {e_pre:.3} / FLIP {:.4} vs plain {e_plain:.3} / FLIP {:.4}", f_pre.mean, f_plain.mean);
    common::assert_clean(&gpu);
}

/// Columns of the image left / right of the centre (the camera is on the volume's centre line,
/// so a ray left of centre never reaches x > 0.5 of the volume and one right of it never x < 0.5).
fn halves(img: &image::RgbaImage) -> (Vec<[u8; 4]>, Vec<[u8; 4]>) {
    let (mut l, mut r) = (Vec::new(), Vec::new());
    for (x, _, p) in img.enumerate_pixels() {
        if x + 1 < W / 2 {
            l.push(p.0);
        } else if x > W / 2 {
            r.push(p.0);
        }
    }
    (l, r)
}

#[test]
fn clip_box_and_plane_remove_exactly_the_clipped_half() {
    let Some(gpu) = common::gpu() else { return };
    let scene = scene_of(blobs(N), DVec3::new(0.0, 4.0, 60.0), None);
    let tf = TransferFunction::colormap(Colormap::Plasma, 0.1, 0.8);
    let off = render_tf(&gpu, &scene, &plain(VoxelRenderSettings { mode: VoxelRenderMode::Off, ..Default::default() }), None);
    let (off_l, off_r) = halves(&off);
    for mode in [ScalarMode::Accumulate, ScalarMode::Mip, ScalarMode::Iso] {
        let base = VoxelRenderSettings { iso: 0.5, ..projection(mode) };
        let full = render_tf(&gpu, &scene, &plain(base), Some(tf.clone()));
        let (full_l, full_r) = halves(&full);
        assert!(full_l != off_l && full_r != off_r, "{mode:?}: the volume covers both halves");
        // Keep x <= 0.5 (box), then x >= 0.5 (plane n = +x, d = 0.5).
        let boxed = VoxelRenderSettings { clip: ClipSettings { box_max: [0.5, 1.0, 1.0], ..Default::default() }, ..base };
        let (l, r) = halves(&render_tf(&gpu, &scene, &plain(boxed), Some(tf.clone())));
        assert_eq!(r, off_r, "{mode:?}: clip box: nothing right of the cut");
        let close = |a: &[[u8; 4]], b: &[[u8; 4]]| a.iter().zip(b).all(|(p, q)| (0..3).all(|k| p[k].abs_diff(q[k]) <= 1));
        if mode != ScalarMode::Iso {
            assert!(close(&l, &full_l), "{mode:?}: clip box: the kept half is unchanged");
        } else {
            // Iso: the cut face itself is drawn where the surface was cut open.
            assert!(l != off_l, "{mode:?}: the kept half is drawn");
        }
        let planed = VoxelRenderSettings { clip: ClipSettings { plane: Some([1.0, 0.0, 0.0, 0.5]), ..Default::default() }, ..base };
        let (l, r) = halves(&render_tf(&gpu, &scene, &plain(planed), Some(tf.clone())));
        assert_eq!(l, off_l, "{mode:?}: clip plane: nothing on the removed side");
        if mode != ScalarMode::Iso {
            assert!(close(&r, &full_r), "{mode:?}: clip plane: the kept half is unchanged");
        }
    }
    common::assert_clean(&gpu);
}

#[test]
fn extremes_render_finite_images() {
    let Some(gpu) = common::gpu() else { return };
    let tf = TransferFunction::colormap(Colormap::Inferno, 0.0, 1.0);
    let off = |scene: &Scene| render_tf(&gpu, scene, &plain(VoxelRenderSettings { mode: VoxelRenderMode::Off, ..Default::default() }), None);
    // A constant volume (normalised to 0 everywhere: nothing has opacity but the first entry).
    let constant = SceneVolume::from_density("constant", &DensityGrid::from_fn([8, 8, 8], |_| 3.0), DVec3::splat(-4.0), DVec3::ONE).expect("constant");
    let opaque = TransferFunction { range: (0.0, 1.0), colors: vec![ColorPoint { value: 0.0, rgb: [0.5, 0.25, 0.1] }], opacity: vec![OpacityPoint { value: 0.0, opacity: 1.0 }] };
    let scene = scene_of(constant, DVec3::new(0.0, 0.0, 20.0), None);
    for mode in [ScalarMode::Accumulate, ScalarMode::Mip, ScalarMode::MinIp, ScalarMode::Average] {
        let img = render_tf(&gpu, &scene, &plain(VoxelRenderSettings { shading: true, max_opacity: 1.0, ..projection(mode) }), Some(opaque.clone()));
        // The box's centre pixel is the (opaque) TF colour, never NaN-black.
        let c = img.get_pixel(W / 2, H / 2);
        assert!(c[0] > 40 && c[0] > c[1] && c[1] > c[2], "{mode:?}: constant volume centre {c:?}");
    }
    // A 1x1xN column, seen from the side.
    let column = SceneVolume::from_density("column", &DensityGrid::from_fn([1, 1, 40], |p| p[2] as f32), DVec3::new(-0.5, -0.5, -20.0), DVec3::ONE).expect("column");
    let scene = scene_of(column, DVec3::new(30.0, 0.0, 0.0), None);
    let none = off(&scene);
    for mode in [ScalarMode::Accumulate, ScalarMode::Mip, ScalarMode::Iso] {
        let img = render_tf(&gpu, &scene, &plain(VoxelRenderSettings { iso: 0.5, shading: true, ..projection(mode) }), Some(tf.clone()));
        assert!(mean_abs(&img, &none) > 0.05, "{mode:?}: the column is drawn");
    }
    // Steps of 1/64 voxel and 8 voxels: both close to the usual 0.5 (no holes, no overflow).
    let scene = scene_of(blobs(N), DVec3::new(3.0, 5.0, 60.0), None);
    let at = |step: f32| render_tf(&gpu, &scene, &plain(VoxelRenderSettings { step_size: step, max_steps: 1 << 14, ..projection(ScalarMode::Accumulate) }), Some(tf.clone()));
    let mid = at(0.5);
    for step in [1.0 / 64.0, 8.0] {
        let d = mean_abs(&at(step), &mid);
        println!("step {step}: mean |difference| to step 0.5: {d:.2}");
        assert!(d < 12.0, "step {step}: {d:.2}");
    }
    common::assert_clean(&gpu);
}

fn hydrogen() -> Option<Scene> {
    let p = common::assets()?.join("volumes/hydrogen_atom/hydrogenatom.dat");
    let mut scene = load_scene_blocking(&p).unwrap_or_else(|e| panic!("{e}"));
    scene.cameras.push(Camera::look_at("cam", DVec3::new(0.0, 1.2, 5.0), DVec3::ZERO, 50f32.to_radians()));
    scene.add_default_lighting_and_camera();
    Some(scene)
}

#[test]
fn hydrogen_goldens_composite_viridis_shaded_and_mip() {
    let Some(gpu) = common::gpu() else { return };
    let Some(scene) = hydrogen() else { return };
    let render = |v: VoxelRenderSettings| {
        let s = RenderSettings { voxel: v, ..Default::default() };
        let mut h = Headless::new(&gpu, 160, 120).expect("headless");
        h.renderer.set_scene(&scene, &s).expect("upload");
        let img = h.render(&scene, &s, 1).expect("render");
        h.finish().expect("finish");
        img
    };
    // Window 0..0.5 (the atom's values are mostly low), viridis, the opacity ramp of the
    // accumulate golden in tests/voxel_render.rs.
    let window = Some(voxen::scene::transfer::Window { width: 0.5, level: 0.25 });
    let base = VoxelRenderSettings { mode: VoxelRenderMode::RayMarch, scalar: ScalarMode::Accumulate, ramp_start: 0.02, ramp_end: 0.5, max_opacity: 0.6, colormap: Some(Colormap::Viridis), window, ..Default::default() };
    let flat = render(base);
    let shaded = render(VoxelRenderSettings { shading: true, ..base });
    // MIP through a narrower window (the maxima are mostly below 0.25).
    let mip = render(VoxelRenderSettings { scalar: ScalarMode::Mip, window: Some(voxen::scene::transfer::Window { width: 0.25, level: 0.125 }), ..base });
    let results = [
        common::golden::check_effect("volume_hydrogen_viridis_shaded", &shaded, &flat, 0.02, 0.03),
        common::golden::check_effect("volume_hydrogen_mip", &mip, &flat, 0.02, 0.03),
    ];
    common::golden::assert_all(&results);
    common::assert_clean(&gpu);
}

#[test]
fn cli_renders_modes_and_explains_bad_transfer_functions() {
    let Some(assets) = common::assets() else { return };
    let dat = assets.join("volumes/hydrogen_atom/hydrogenatom.dat");
    let dir = common::temp_dir("volume_cli");
    let run = |args: &[&str]| std::process::Command::new(env!("CARGO_BIN_EXE_voxen")).args(args).output().expect("run voxen");
    let tf = dir.join("tf.json");
    std::fs::write(&tf, r#"{"range": [0, 0.5], "colormap": "magma", "opacity": [[0.02, 0], [0.3, 0.8]]}"#).expect("tf");
    let out = dir.join("mip.png");
    let (d, t, o) = (dat.to_str().expect("utf-8"), tf.to_str().expect("utf-8"), out.to_str().expect("utf-8"));
    let ok = run(&["render", d, "--size", "64x48", "--scalar-mode", "mip", "--tf", t, "--clip-box", "0,0,0,1,1,0.5", "--out", o]);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    assert!(String::from_utf8_lossy(&ok.stdout).contains("volume_accum"), "the projection pass ran");
    assert_eq!(image::open(&out).expect("png").width(), 64);
    // A bad file names itself and the field, a bad flag value the flag: both exit 2.
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"colors": [[0, 1, 1, 1]], "opacity": [[0, 0.5], [1, 7]]}"#).expect("bad");
    let e = run(&["render", d, "--tf", bad.to_str().expect("utf-8"), "--out", o]);
    let err = String::from_utf8_lossy(&e.stderr);
    assert!(e.status.code() == Some(2) && err.contains("bad.json") && err.contains("opacity[1]"), "{err}");
    for args in [["--window", "0", "--level", "0.5"], ["--clip-box", "0,0,0,1,1", "--step", "1"], ["--colormap", "jet", "--step", "1"], ["--scalar-mode", "xray", "--step", "1"]] {
        let mut a = vec!["render", d, "--out", o];
        a.extend(args);
        let e = run(&a);
        assert_eq!(e.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&e.stderr));
    }
}
