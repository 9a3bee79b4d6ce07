//! Extremes of the GPU voxel paths: axis-parallel and grazing primary rays through the GPU ray
//! march against the exact CPU DDA first hit of the reference renderer, and a 1024³ GPU
//! voxelization (or, where the device cannot have it, its clear error).
#![deny(unsafe_code)]
use super::{nan_like, Bound, Outcome};
use crate::graph::Executor;
use crate::quality::metrics::{flip, to_rgb};
use crate::render::headless::Headless;
use crate::render::passes::voxelize_gpu::{VoxelizeGpuPass, VoxelizeGpuSettings};
use crate::render::voxel_volume::VoxelVolume;
use crate::scene::volume::SceneVolume;
use crate::scene::{demo_scene, Camera, Light, Projection, Scene};
use crate::settings::RenderSettings;
use crate::shaders::ShaderLibrary;
use crate::voxel::grid::DenseGrid;
use crate::voxel::voxelize::GridMapping;
use crate::voxel::storage::{Voxel, VoxelWrite};
use crate::vk::Gpu;
use glam::{DVec3, Vec3};

const N: u32 = 16;
const SIZE: (u32, u32) = (195, 195);
/// FLIP mean bound of the GPU march against the exact CPU DDA (16 spp against 1 spp: the
/// residue is silhouette anti-aliasing and sub-pixel faces seen edge-on).
const TOL_MEAN: f64 = 0.05;

/// A 16³ staircase of voxels (each column (x, z) filled up to `lift` + a height that steps with
/// x), coloured by height only, so a first hit one voxel off changes the colour, while a
/// per-voxel checker would turn into sub-pixel aliasing at grazing angles (which measures
/// anti-aliasing, not the DDA).
pub fn staircase_scene(lift: u32) -> anyhow::Result<Scene> {
    let mut g = DenseGrid::new([N; 3]);
    for z in 0..N {
        for x in 0..N {
            let top = (2 + x / 2 + lift).min(N);
            for y in 0..top {
                let k = (y * 12) as u8;
                g.set([x, y, z], Voxel { rgba: [40 + k, 140, 230 - k, 255], normal: 0 });
            }
        }
    }
    let mut s = Scene::new("staircase");
    s.volumes.push(SceneVolume::from_voxels("staircase", &g, DVec3::ZERO, DVec3::splat(1.0 / N as f64)).map_err(anyhow::Error::msg)?);
    s.lights.push(Light::directional("sun", Vec3::new(-0.3, -1.0, -0.5).normalize(), Vec3::ONE, 2.0));
    Ok(s)
}

fn with_camera(mut s: Scene, eye: DVec3, target: DVec3, fov_deg: f32) -> Scene {
    let mut c = Camera::look_at("main", eye, target, fov_deg.to_radians());
    c.projection = Projection::Perspective { fov_y: fov_deg.to_radians(), near: 0.01 };
    s.cameras = vec![c];
    s
}

/// Settings that isolate the first hit: no SSAO and an AO strength of 0 (the reference's AO is
/// then 1 too), no FXAA, no shadows (the reference leaves unshadowed lights unshadowed).
fn isolate() -> RenderSettings {
    let mut s = crate::quality::knobs::sweep_base(&RenderSettings::default());
    (s.ssao.enabled, s.fxaa.enabled, s.shadow.enabled, s.bloom.enabled) = (false, false, false, false);
    s.ssao.strength = 0.0;
    s
}

pub fn gpu_dda_axis_and_grazing(gpu: &Gpu, o: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let base = staircase_scene(0)?;
    // Negative control: the staircase one voxel higher, which a DDA off by a voxel would draw.
    let lifted = staircase_scene(1)?;
    let s = isolate();
    // Axis-parallel: straight down -y and along -z through the volume's centre with a 5° view,
    // the centre pixel's ray exactly on the axis (odd size). Grazing: the eye exactly in the
    // plane of the lowest step's top face (y = 2 voxels), looking along +x up the stairs.
    let c = 0.5;
    let step = 2.0 / N as f64;
    let views = [
        ("axis-parallel -y", DVec3::new(c, 3.0, c), DVec3::new(c, 0.0, c), 5.0),
        ("axis-parallel -z", DVec3::new(c, c, 3.0), DVec3::new(c, c, 0.0), 5.0),
        ("grazing the y=2 face along +x", DVec3::new(-1.0, step, c), DVec3::new(1.0, step, c), 40.0),
        ("grazing the z=0 face along +x", DVec3::new(-1.0, 0.3, 0.0), DVec3::new(1.0, 0.3, 0.0), 40.0),
    ];
    let mut out = Vec::new();
    let mut h = Headless::new(gpu, SIZE.0, SIZE.1)?;
    for (name, eye, target, fov) in views {
        let scene = with_camera(base.clone(), eye, target, fov);
        let reference = crate::reference::render_simple(&scene, &s, SIZE, 16, 0).final_srgb8();
        h.renderer.set_scene(&scene, &s)?;
        let img = h.render(&scene, &s, 2)?;
        h.finish()?;
        let (f, map) = flip(&reference, &to_rgb(&img));
        o.save(&format!("dda_{name}_reference"), &reference);
        o.save(&format!("dda_{name}_engine"), &img);
        o.save(&format!("dda_{name}_flip"), &map);
        let off = crate::reference::render_simple(&with_camera(lifted.clone(), eye, target, fov), &s, SIZE, 16, 0).final_srgb8();
        let control = flip(&off, &to_rgb(&img)).0;
        let ref_rgba = image::DynamicImage::ImageRgb8(reference).into_rgba8();
        out.push(Outcome::new(format!("GPU DDA {name}"), "FLIP mean vs CPU DDA", f.mean as f64, Bound::AtMost(TOL_MEAN)).note(format!("p95 {:.3} max {:.3}", f.p95, f.max)));
        out.push(Outcome::new(format!("GPU DDA {name}"), "FLIP mean, control / exact", control.mean as f64 / f.mean.max(1e-6) as f64, Bound::AtLeast(2.0)).note(format!("vs the staircase lifted 1 voxel: {:.4}", control.mean)));
        out.push(Outcome::new(format!("GPU DDA {name}"), "NaN-like pixels", nan_like(&img, &ref_rgba) as f64, Bound::AtMost(0.0)));
    }
    Ok(out)
}

/// 1024³ GPU voxelization. Where 1024 exceeds maxImageDimension3D the volume must be refused
/// with an error naming the limit; otherwise the device-limit path (max + 1) is checked, the
/// demo's meshes are voxelized at 1024 along their longest side (1024×154×1024, read back: a
/// surface voxelization's count grows with n², so 1024 must give ~16× the voxels of 256) and a
/// true 1024×1024×1024 is either refused by the per-image size limit with a clear error or,
/// with `full_1024`, timed (8 GiB of images).
pub fn voxelize_1024(gpu: &Gpu, o: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let max = gpu.limits().max_image_dimension3_d;
    let clear = |side: u32| match VoxelVolume::new(gpu, "extremes.too_big", [side, 8, 8]) {
        Ok(_) => 0.0,
        Err(e) => {
            let e = e.to_string();
            (e.contains(&side.to_string()) && e.contains(&max.to_string()) && e.contains("maxImageDimension3D")) as u8 as f64
        }
    };
    let mut out = vec![Outcome::new(format!("GPU voxelize side {} (device max {max} + 1)", max + 1), "clear error naming the limit", clear(max + 1), Bound::AtLeast(1.0))];
    if max < 1024 {
        out.push(Outcome::new("GPU voxelize 1024³", "clear error naming the limit", clear(1024), Bound::AtLeast(1.0)).note(format!("device max {max}")));
        return Ok(out);
    }
    let pass = VoxelizeGpuPass::new(gpu, &ShaderLibrary::builtin()?)?;
    let mut exec = Executor::new(gpu, 1)?;
    let mut run = |scene: &Scene, n: u32, readback: bool| -> anyhow::Result<(GridMapping, f64, f64, Option<usize>)> {
        let geometry = pass.upload(gpu, &crate::voxel::input::from_scene(scene))?;
        let mapping = geometry.mapping(n)?;
        let t = std::time::Instant::now();
        let volume = VoxelVolume::new(gpu, "extremes.voxels", mapping.dims)?;
        let settings = VoxelizeGpuSettings { resolution: n, ..Default::default() };
        let r = pass.run_blocking(gpu, &mut exec, &geometry, &volume, mapping, &settings, readback)?;
        Ok((mapping, t.elapsed().as_secs_f64(), r.voxelize_ms, r.readback.map(|rb| rb.count())))
    };
    let demo = demo_scene();
    let (_, _, _, low) = run(&demo, 256, true)?;
    let (m, secs, ms, high) = run(&demo, 1024, true)?;
    let (low, high) = (low.unwrap_or(0), high.unwrap_or(0));
    let ratio = high as f64 / low.max(1) as f64;
    let d = m.dims;
    out.push(
        Outcome::new(format!("GPU voxelize demo at {}x{}x{}", d[0], d[1], d[2]), "voxels(1024) / voxels(256)", ratio, Bound::AtLeast(12.0))
            .note(format!("{high} vs {low} voxels; {secs:.1} s wall with the readback, voxelize pass {ms:.0} ms")),
    );
    out.push(Outcome::new(format!("GPU voxelize demo at {}x{}x{}", d[0], d[1], d[2]), "voxels(1024) / voxels(256) (upper)", ratio, Bound::AtMost(20.0)));
    // A true 1024×1024×1024: an R32 image of exactly 4 GiB. Where the device's per-image
    // maxResourceSize refuses it (lavapipe: 4 GiB - 1), the clear error naming that limit is
    // the expected outcome; where it fits, the bench (`full_1024`) times it.
    let cube_dims = [1024u32; 3];
    match VoxelVolume::check_dims(gpu, cube_dims) {
        Err(e) => {
            let e = e.to_string();
            out.push(Outcome::new("GPU voxelize 1024x1024x1024", "clear error naming the limit", e.contains("maxResourceSize") as u8 as f64, Bound::AtLeast(1.0)).note(e));
        }
        Ok(()) if o.full_1024 => {
            let mut cube = Scene::new("cube");
            super::add_object(&mut cube, crate::scene::primitives::cube(2.0), super::plain([0.8, 0.8, 0.8, 1.0]), glam::DAffine3::IDENTITY);
            let (m, secs, ms, _) = run(&cube, 1024, false)?;
            let d = m.dims;
            let gib = 2.0 * d.iter().map(|&v| v as f64).product::<f64>() * 4.0 / (1u64 << 30) as f64;
            out.push(Outcome::new(format!("GPU voxelize a cube at {}x{}x{}", d[0], d[1], d[2]), "wall s (alloc+clear+voxelize)", secs, Bound::AtMost(600.0)).note(format!("voxelize pass {ms:.0} ms, {gib:.1} GiB of volume images")));
        }
        Ok(()) => {}
    }
    Ok(out)
}
