//! `voxen bench volume`: frame and volume-pass milliseconds of the scalar-volume modes (iso,
//! composite, composite shaded, composite pre-integrated, MIP, MinIP, average) at several
//! projection step sizes, for one volume file (default: the hydrogen atom in the shared assets)
//! at each `--sizes` size. Medians over `--frames` frames after 3 warm-up frames. With
//! `--large SIDE` the volume is generated (`large_volume`, never written to disk) and streamed
//! in bricks under `--brick-budget`: warm-up runs until every visible brick is resident (or the
//! budget is full), and the resident vs total bytes are printed per configuration.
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

/// A generated `side`³ scalar volume (16-bit): a spherical shell (radius 0.3 side, Gaussian
/// profile of 1/128 side) and a small dense core, zero elsewhere, so that most bricks are
/// empty under a transfer function transparent at 0 (what a scan's air is). Values through a
/// lookup table of the squared radius; rows in parallel.
pub fn large_volume(side: u32) -> Result<crate::scene::SceneVolume, String> {
    use rayon::prelude::*;
    let n = side as usize;
    let c = side as f64 * 0.5;
    let (radius, width, core) = (0.3 * side as f64, (side as f64 / 128.0).max(1.0), 0.06 * side as f64);
    // value(r) for r^2 in steps of 1/4 voxel^2 up to the corner distance
    let steps = (3.0 * c * c * 4.0) as usize + 2;
    let table: Vec<u16> = (0..steps)
        .map(|i| {
            let r = (i as f64 * 0.25).sqrt();
            let shell = 0.8 * (-(r - radius).powi(2) / (2.0 * width * width)).exp();
            let centre = (-(r / core).powi(2)).exp();
            ((shell + centre).min(1.0) * 65535.0).round() as u16
        })
        .collect();
    let mut data = vec![0u16; n * n * n];
    data.par_chunks_mut(n).enumerate().for_each(|(row, out)| {
        let (y, z) = ((row % n) as f64 + 0.5 - c, (row / n) as f64 + 0.5 - c);
        let yz = y * y + z * z;
        for (x, v) in out.iter_mut().enumerate() {
            let dx = x as f64 + 0.5 - c;
            *v = table[((dx * dx + yz) * 4.0) as usize];
        }
    });
    let voxel = 4.0 / side as f64;
    crate::scene::SceneVolume::from_samples(&format!("generated{side}"), [side; 3], data, (0.0, 1.0), DVec3::splat(-2.0), DVec3::splat(voxel))
}

pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    if let Some(side) = args.large {
        return run_large(args, side);
    }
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

/// `bench volume --large SIDE`: a few configurations on the generated volume, bricked.
fn run_large(args: &BenchArgs, side: u32) -> anyhow::Result<()> {
    if !(64..=crate::scene::volume::MAX_SCALAR_SIDE).contains(&side) || (side as u64).pow(3) > crate::scene::volume::MAX_SCALAR_VOXELS {
        return super::exit::bad_input(format!("--large {side}: the side must be 64..=1290 (at most 2^31 voxels)"));
    }
    if args.brick_budget == 0 {
        return super::exit::bad_input("--brick-budget 0: the atlas needs at least 1 MiB");
    }
    let t = Instant::now();
    let v = large_volume(side).map_err(anyhow::Error::msg)?;
    println!("generated {side}^3 uint16 volume ({} MiB) in {:.1} s", (side as u64).pow(3) * 2 >> 20, t.elapsed().as_secs_f64());
    let mut scene = crate::scene::Scene::new("large");
    scene.volumes.push(v);
    scene.cameras.push(Camera::look_at("bench", DVec3::new(0.0, 1.2, 5.0), DVec3::ZERO, 50f32.to_radians()));
    scene.add_default_lighting_and_camera();
    let gpu = Gpu::headless(args.validate)?;
    let options = crate::render::volume_stream::BrickOptions { budget_bytes: args.brick_budget << 20, ..Default::default() };
    println!("device: {}; brick budget {} MiB", gpu.device().name(), args.brick_budget);
    println!("{:<22} {:>9} {:>9} {:>12} {:>14} {:>12} {:>10}", "mode", "size", "frame ms", "volume gpu ms", "bricks res/vis", "resident MiB", "total MiB");
    let picked = ["iso", "composite step 1", "composite step 4", "composite+shading step 1", "mip step 4"];
    for &(w, h) in &args.sizes {
        for (label, voxel) in configurations().into_iter().filter(|(l, _)| picked.contains(&l.as_str())) {
            let settings = RenderSettings { voxel, ..Default::default() };
            let mut hl = Headless::new(&gpu, w, h)?;
            hl.renderer.set_brick_options(options);
            let t = Instant::now();
            hl.renderer.set_scene(&scene, &settings)?;
            let upload_s = t.elapsed().as_secs_f64();
            // Stream until nothing more arrives (every visible brick, or the budget's worth).
            let mut warm = 0;
            loop {
                hl.render(&scene, &settings, 1)?;
                warm += 1;
                let st = hl.renderer.brick_stats();
                if warm >= 400 || st.iter().all(|(_, s)| s.last_uploads == 0) {
                    break;
                }
            }
            let (mut frame, mut pass) = (Vec::new(), Vec::new());
            for _ in 0..args.frames().max(1) {
                let t = Instant::now();
                hl.render(&scene, &settings, 1)?;
                frame.push(t.elapsed().as_secs_f64() * 1e3);
                pass.push(hl.renderer.gpu_timings().iter().filter(|(p, _)| matches!(p, PassId::VolumeAccum | PassId::VolumeMarch)).map(|(_, ms)| ms).sum());
            }
            let stats = hl.renderer.brick_stats();
            hl.finish()?;
            let Some((_, st)) = stats.first() else { anyhow::bail!("the generated volume was not bricked") };
            let resident = st.resident as u64 * crate::render::volume_bricks::SLOT_BYTES;
            println!(
                "{:<22} {:>9} {:>9.1} {:>12.1} {:>14} {:>12.1} {:>10}",
                label,
                format!("{w}x{h}"),
                median(frame),
                median(pass),
                format!("{}/{}", st.resident, st.visible),
                resident as f64 / (1 << 20) as f64,
                st.total_bytes >> 20
            );
            println!(
                "    {} bricks of {}^3, atlas {} slots; GPU memory of the volume {:.1} MiB (atlas, page table, occupancy, staging); set_scene {upload_s:.1} s, {warm} frames to stream{}",
                st.bricks,
                crate::render::volume_bricks::PAGE,
                st.slots,
                st.gpu_bytes as f64 / (1 << 20) as f64,
                st.message.as_deref().map(|m| format!("; {m}")).unwrap_or_default()
            );
        }
    }
    Ok(())
}
