//! `voxen bench volume`: frame and volume-pass milliseconds of the scalar-volume modes (iso,
//! composite, composite shaded, composite pre-integrated, MIP, MinIP, average) at several
//! projection step sizes, for one volume file (default: the hydrogen atom in the shared assets)
//! at each `--sizes` size. Medians over `--frames` frames after 3 warm-up frames.
#![deny(unsafe_code)]
use super::bench::BenchArgs;
use crate::graph::PassId;
use crate::render::headless::Headless;
use crate::scene::{load_scene_blocking, Camera};
use crate::settings::{RenderSettings, ScalarMode, VoxelRenderMode, VoxelRenderSettings};
use crate::vk::Gpu;
use glam::DVec3;
use std::path::PathBuf;
use std::time::Instant;

/// Step sizes (voxels) measured for the projection modes.
pub const STEPS: [f32; 3] = [0.25, 1.0, 4.0];

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// (label, settings) of every measured configuration.
pub fn configurations() -> Vec<(String, VoxelRenderSettings)> {
    let base = VoxelRenderSettings { mode: VoxelRenderMode::RayMarch, ramp_start: 0.02, ramp_end: 0.5, max_opacity: 0.6, colormap: Some(crate::scene::transfer::Colormap::Viridis), ..Default::default() };
    let mut out = vec![("iso".to_string(), VoxelRenderSettings { iso: 0.1, ..base })];
    let modes: [(&str, ScalarMode, bool, bool); 6] = [
        ("composite", ScalarMode::Accumulate, false, false),
        ("composite+shading", ScalarMode::Accumulate, true, false),
        ("composite+preint", ScalarMode::Accumulate, false, true),
        ("mip", ScalarMode::Mip, false, false),
        ("minip", ScalarMode::MinIp, false, false),
        ("average", ScalarMode::Average, false, false),
    ];
    for (name, scalar, shading, preintegrated) in modes {
        for step in STEPS {
            out.push((format!("{name} step {step}"), VoxelRenderSettings { scalar, shading, preintegrated, step_size: step, ..base }));
        }
    }
    out
}

pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let path = match args.scenes.iter().find(|s| s.as_str() != "demo" && s.as_str() != "sponza") {
        Some(p) => PathBuf::from(p),
        None => PathBuf::from(std::env::var("VOXEN_ASSETS").unwrap_or_else(|_| "../shared/assets".into())).join("volumes/hydrogen_atom/hydrogenatom.dat"),
    };
    let mut scene = load_scene_blocking(&path)?;
    if scene.volumes.is_empty() {
        return super::exit::bad_input(format!("{}: not a volume file", path.display()));
    }
    scene.cameras.push(Camera::look_at("bench", DVec3::new(0.0, 1.2, 5.0), DVec3::ZERO, 50f32.to_radians()));
    scene.add_default_lighting_and_camera();
    let gpu = Gpu::headless(args.validate)?;
    let v = &scene.volumes[0];
    println!("device: {}; volume {} {:?}", gpu.device().name(), path.display(), v.dims);
    println!("{:<28} {:>10} {:>10} {:>12}", "mode", "size", "frame ms", "volume gpu ms");
    for &(w, h) in &args.sizes {
        for (label, voxel) in configurations() {
            let settings = RenderSettings { voxel, ..Default::default() };
            let mut hl = Headless::new(&gpu, w, h)?;
            hl.renderer.set_scene(&scene, &settings)?;
            for _ in 0..3 {
                hl.render(&scene, &settings, 1)?;
            }
            let (mut frame, mut pass) = (Vec::new(), Vec::new());
            for _ in 0..args.frames().max(1) {
                let t = Instant::now();
                hl.render(&scene, &settings, 1)?;
                frame.push(t.elapsed().as_secs_f64() * 1e3);
                let ms: f64 = hl.renderer.gpu_timings().iter().filter(|(p, _)| matches!(p, PassId::VolumeAccum | PassId::VolumeMarch)).map(|(_, ms)| ms).sum();
                pass.push(ms);
            }
            hl.finish()?;
            println!("{:<28} {:>10} {:>10.2} {:>12.2}", label, format!("{w}x{h}"), median(frame), median(pass));
        }
    }
    Ok(())
}
