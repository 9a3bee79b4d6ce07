//! `voxen bench frame`: CPU and GPU time per pass for scenes at several sizes on this device.
//! Each frame is recorded, submitted and waited for, so GPU timestamps and CPU recording times
//! belong to the same frame. Reported as medians over the measured frames.
//!
//! `voxen bench voxelize`: GPU voxelization time (GPU timestamps of the `voxelize_gpu` pass and
//! its clear) per scene, resolution and triangle count (`--copies` replicates the input to scale
//! the triangle count at constant coverage), next to the CPU exact voxelizer's wall time.
#![deny(unsafe_code)]
use crate::graph::PassId;
use super::scene_source::{load_blocking, parse_size};
use crate::render::headless::Headless;
use crate::settings::RenderSettings;
use crate::vk::Gpu;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug, Clone)]
pub struct BenchArgs {
    /// What to measure: "frame" (per-pass frame times), "voxelize" (GPU voxelizer), "stream"
    /// (terrain streaming: per-frame CPU/GPU ms percentiles while the window fills and while the
    /// camera flies through it; `app::bench_stream`), "quality" (error against the reference
    /// renderer per knob), "volume" (scalar-volume modes and step sizes on a volume file given
    /// with --scenes, default the hydrogen atom; `app::bench_volume`) or "soak" (N frames with
    /// every effect on under validation: leaks, memory growth; `app::bench_soak`, use
    /// `--size 160x90`) or "mesh" (chunk meshers per input and chunks/s over a whole terrain on
    /// 1 and 2 threads; `app::bench_mesh`) or "lod" (the meshed terrain's chunk LOD with 1..=--lod
    /// levels to --view-distance, default 512: FLIP and depth error against the full-resolution
    /// terrain, beside chunks, quads and frame ms; `app::bench_lod`).
    #[arg(default_value = "frame")]
    pub what: String,
    /// Scenes: "demo", "sponza" (../shared/assets/sponza_dabrovic_obj/sponza.obj) or files.
    #[arg(long, num_args = 1.., default_values = ["demo", "sponza"])]
    pub scenes: Vec<String>,
    /// Sizes WIDTHxHEIGHT.
    #[arg(long, num_args = 1.., default_values = ["320x180", "1280x720"], value_parser = parse_size)]
    pub sizes: Vec<(u32, u32)>,
    /// Measured frames per scene and size (after 3 warm-up frames; default 20), or the soak's
    /// frames (default 10000).
    #[arg(long)]
    pub frames: Option<u32>,
    /// Voxelize mode: resolutions (voxels along the longest side).
    #[arg(long, num_args = 1.., default_values_t = [64u32, 128, 256, 512])]
    pub resolutions: Vec<u32>,
    /// Voxelize mode: how many times the input is repeated (scales the triangle count).
    #[arg(long, num_args = 1.., default_values_t = [1u32])]
    pub copies: Vec<u32>,
    /// Frame mode: also scatter N coloured point lights over the scene bounds
    /// (`scene::light::scatter_point_lights`, deterministic) and measure each N with tiled light
    /// culling and with every light per pixel (`--lights 1 16 256`).
    #[arg(long, num_args = 1..)]
    pub lights: Vec<usize>,
    /// Enable validation (off by default: it distorts timings).
    #[arg(long)]
    pub validate: bool,
    /// Frame mode: quality presets to measure, each in turn (default: the default settings).
    #[arg(long, num_args = 1.., value_parser = super::post_args::parse_quality, conflicts_with = "settings_file")]
    pub quality: Vec<crate::settings::Quality>,
    /// Frame mode: measure the settings of this TOML file (`voxen settings --print`) instead of
    /// a preset.
    #[arg(long = "settings", value_name = "FILE")]
    pub settings_file: Option<PathBuf>,
    /// Frame mode: how voxel volumes (.vox, .dat, .nrrd scenes) are drawn, one run per mode:
    /// raymarch, cubes, accumulate, off.
    #[arg(long = "voxel-modes", num_args = 1.., default_values = ["raymarch"], value_parser = super::render_cmd::parse_voxel_mode)]
    pub voxel_modes: Vec<(crate::settings::VoxelRenderMode, crate::settings::ScalarMode)>,
    /// Frame mode: after each run, repeat it with the scene's meshes GPU-voxelized in real-time
    /// mode (auto-refresh: voxelize + convert + occupancy/face build every frame) at each
    /// resolution, drawn with the voxel mode (`--gpu-voxelize 64 128 256`).
    #[arg(long = "gpu-voxelize", num_args = 1..)]
    pub gpu_voxelize: Vec<u32>,
    /// Stream mode: frames of the scripted fly-through (0.4 m per frame).
    #[arg(long = "fly-frames", default_value_t = 240)]
    pub fly_frames: u32,
    /// Stream mode: the terrain's upload budget per frame in MiB (default: the scene's).
    #[arg(long = "terrain-budget")]
    pub terrain_budget: Option<f64>,
    /// Stream mode: shadows off (separates the streaming cost from the static shadow map
    /// re-renders that terrain changes and camera moves cause).
    #[arg(long = "no-shadows")]
    pub no_shadows: bool,
    /// Stream mode: the meshed terrain's static shadow map rebuilds draw about N terrain quads
    /// per frame (`shadow.rebuild_quads`; 0: the whole map in one frame).
    #[arg(long = "shadow-rebuild-quads", value_name = "N")]
    pub shadow_rebuild_quads: Option<u32>,
    /// Stream mode: also write the figures as JSON to FILE ("-": JSON on stdout instead of the table).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Frame mode: GI mode (off, vct, vct2 = two bounces); with vct the one-off voxelization / injection passes of
    /// the first frame are printed apart from the per-frame passes. Stream mode: GI over clipmaps (the terrain in
    /// them) during the fly-through.
    #[arg(long, value_parser = super::post_args::parse_gi)]
    pub gi: Option<crate::settings::GiMode>,
    /// Volume mode: a generated SIDE³ uint16 volume (spherical shells and a core; `--large
    /// 1024` is 2 GiB) instead of a file, streamed in bricks (`app::bench_volume::large_volume`).
    #[arg(long, value_name = "SIDE")]
    pub large: Option<u32>,
    /// Volume mode: the brick atlas budget in MiB (bricked volumes).
    #[arg(long = "brick-budget", value_name = "MIB", default_value_t = 256)]
    pub brick_budget: u64,
    #[command(flatten)]
    pub quality_args: super::bench_quality::QualityArgs,
    /// Stream mode: `--mode meshed` measures the meshed terrain (with `--lod`,
    /// `--view-distance`) instead of the streamed window volume.
    #[command(flatten)]
    pub terrain: super::terrain_args::TerrainArgs,
}

impl BenchArgs {
    /// Measured frames (frame, voxelize and quality modes).
    pub fn frames(&self) -> u32 {
        self.frames.unwrap_or(20)
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn push_all(acc: &mut Vec<(PassId, Vec<f64>)>, sample: &[(PassId, f64)]) {
    for (pass, ms) in sample {
        match acc.iter_mut().find(|(n, _)| n == pass) {
            Some((_, v)) => v.push(*ms),
            None => acc.push((*pass, vec![*ms])),
        }
    }
}

pub fn scene_path(s: &str) -> Option<PathBuf> {
    match s {
        "demo" => None,
        "sponza" => Some(PathBuf::from(std::env::var("VOXEN_ASSETS").unwrap_or_else(|_| "../shared/assets".into())).join("sponza_dabrovic_obj/sponza.obj")),
        other => Some(PathBuf::from(other)),
    }
}

pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    match args.what.as_str() {
        "frame" => {}
        "voxelize" => return run_voxelize(args),
        "mesh" => return super::bench_mesh::run(),
        "lod" => return super::bench_lod::run(args.quality_args.size, args.terrain.lod, args.terrain.view_distance, args.json.as_deref(), args.validate),
        "volume" => return super::bench_volume::run(args),
        "quality" => return super::bench_quality::run(args, &args.quality_args),
        // --size is the quality flag's (320x180 by default).
        "soak" => return super::bench_soak::run(args.frames.unwrap_or(10_000), args.quality_args.size, args.json.as_deref()),
        "stream" => {
            let o = super::bench_stream::StreamOptions { shadows: !args.no_shadows, budget_mib: args.terrain_budget, shadow_rebuild_quads: args.shadow_rebuild_quads, gi: args.gi };
            return super::bench_stream::run(args.quality_args.size, args.fly_frames, o, &args.terrain, args.json.as_deref(), args.validate);
        }
        other => return super::exit::bad_input(format!("unknown benchmark '{other}': 'frame', 'voxelize', 'mesh', 'lod', 'quality', 'stream', 'volume' or 'soak'")),
    }
    let from_file = args.settings_file.as_deref().map(crate::settings::file::load).transpose()?;
    let gpu = Gpu::headless(args.validate)?;
    println!("device: {}", gpu.device().name());
    println!("{:<18} {:>10} {:<12} {:>10} {:>10}", "scene", "size", "pass", "cpu ms", "gpu ms");
    // (scattered lights, culling mode); none: the scene as it is with default settings.
    let variants: Vec<Option<(usize, crate::settings::LightCulling)>> = if args.lights.is_empty() {
        vec![None]
    } else {
        args.lights.iter().flat_map(|&n| [Some((n, crate::settings::LightCulling::Tiled)), Some((n, crate::settings::LightCulling::Off))]).collect()
    };
    for name in &args.scenes {
        let path = scene_path(name);
        let loaded = load_blocking(path.as_deref())?;
        let presets: Vec<Option<crate::settings::Quality>> = if args.quality.is_empty() { vec![None] } else { args.quality.iter().map(|&q| Some(q)).collect() };
        // Voxel modes matter only for scenes with volumes.
        let modes = if loaded.volumes.is_empty() { &args.voxel_modes[..1] } else { &args.voxel_modes[..] };
        let runs: Vec<_> = presets.iter().flat_map(|q| variants.iter().flat_map(move |v| modes.iter().map(move |m| (q, v, m)))).collect();
        for &(w, h) in &args.sizes {
            for &(quality, variant, &(vmode, smode)) in &runs {
                let mut settings = from_file.unwrap_or_else(|| quality.map(RenderSettings::preset).unwrap_or_default());
                (settings.voxel.mode, settings.voxel.scalar) = (vmode, smode);
                if let Some(gi) = args.gi {
                    settings.gi.mode = gi;
                }
                let mut scene = loaded.clone();
                let mut label = match quality {
                    Some(q) => format!("{name}@{}", q.name()),
                    None => name.clone(),
                };
                if let Some((n, mode)) = variant {
                    let cutoff = crate::scene::light::SCATTER_CUTOFF;
                    scene.lights.extend(crate::scene::light::scatter_point_lights(&scene.bounds(), *n, cutoff));
                    settings.light_culling.cutoff = cutoff;
                    settings.light_culling.mode = *mode;
                    label = format!("{label}+{n}L/{}", if *mode == crate::settings::LightCulling::Off { "all" } else { "tiled" });
                }
                if !scene.volumes.is_empty() {
                    println!("{label} {w}x{h}: voxel mode {vmode:?} (scalar {smode:?})");
                }
                measure_frame(&gpu, &scene, &settings, &label, (w, h), args.frames())?;
                for &res in &args.gpu_voxelize {
                    let mut gv = settings;
                    gv.gpu_voxels = crate::settings::GpuVoxelSettings { enabled: true, resolution: res, auto_refresh: true, hide_meshes: false, ..Default::default() };
                    measure_frame(&gpu, &scene, &gv, &format!("{label}+gv{res}"), (w, h), args.frames())?;
                }
            }
        }
    }
    Ok(())
}

/// Renders `scene` a few times to warm up, then prints the median CPU/GPU ms of each pass over
/// `frames` frames, the GPU total and the frame's transient image memory.
fn measure_frame(gpu: &Gpu, scene: &crate::scene::Scene, settings: &RenderSettings, label: &str, (w, h): (u32, u32), frames: u32) -> anyhow::Result<()> {
    let mut hl = Headless::new(gpu, w, h)?;
    hl.renderer.set_scene(scene, settings)?;
    for k in 0..3 {
        hl.render(scene, settings, 1)?;
        if k == 0 && settings.gi.enabled() {
            // GI's one-off passes (static scene: voxelized once, injected when the lights change).
            let timings = hl.renderer.gpu_timings();
            let once: Vec<_> = timings.iter().filter(|(p, _)| matches!(p, PassId::VoxelizeClear | PassId::Voxelize | PassId::VoxelizeCopy | PassId::GiVolumeVoxels(_) | PassId::GiInject | PassId::GiMip(_) | PassId::GiMipAniso(_) | PassId::GiDirectMip(_) | PassId::GiBounce)).collect();
            let total: f64 = once.iter().map(|(_, ms)| ms).sum();
            let listed: Vec<String> = once.iter().map(|(p, ms)| format!("{p} {ms:.3} ms")).collect();
            println!("{label}: GI first frame (voxelize + inject + mips + second bounce, not in the frame below): {} = {total:.3} ms", listed.join(", "));
        }
    }
    // The volumes were built inside the first frame that drew them.
    for v in hl.renderer.volumes() {
        let t: Vec<String> = v.build_ms.iter().map(|(n, ms)| format!("{n} {ms:.3} ms")).collect();
        println!("{label}: volume {} {:?}: build {}", v.name, v.dims, t.join(", "));
    }
    // Pass order as recorded.
    let mut gpu_ms: Vec<(PassId, Vec<f64>)> = Vec::new();
    let mut cpu_ms: Vec<(PassId, Vec<f64>)> = Vec::new();
    let mut frame_ms = Vec::new();
    for _ in 0..frames.max(1) {
        let t = Instant::now();
        hl.render(scene, settings, 1)?;
        frame_ms.push(t.elapsed().as_secs_f64() * 1e3);
        push_all(&mut gpu_ms, hl.renderer.gpu_timings());
        push_all(&mut cpu_ms, hl.renderer.cpu_timings());
    }
    let mut total_gpu = 0.0;
    // Real-time GPU voxelization: the passes it adds and the march that draws it.
    let gv_pass = |p: &PassId| {
        matches!(
            p,
            PassId::VoxelizeClear
                | PassId::Voxelize
                | PassId::VoxelConvert
                | PassId::VoxelFacesReset(_)
                | PassId::VolumeOccupancy(_)
                | PassId::VolumeOccupancyCoarse(_)
                | PassId::VoxelFaces(_)
                | PassId::VolumeMarch
                | PassId::VoxelRaster(_)
        )
    };
    let mut gv_ms = 0.0;
    for (pass, v) in gpu_ms.iter_mut() {
        if gv_pass(pass) {
            gv_ms += median(&mut v.clone());
        }
        let g = median(v);
        total_gpu += g;
        let c = cpu_ms.iter_mut().find(|(n, _)| n == pass).map(|(_, v)| median(v)).unwrap_or(f64::NAN);
        println!("{:<18} {:>10} {:<12} {:>10.3} {:>10.3}", label, format!("{w}x{h}"), pass.to_string(), c, g);
    }
    println!(
        "{:<18} {:>10} {:<12} {:>10.3} {:>10.3}   (frame wall time incl. submit+wait+readback; draws {}; transient images {:.2} MiB)",
        label,
        format!("{w}x{h}"),
        "frame",
        median(&mut frame_ms),
        total_gpu,
        hl.renderer.stats().draws,
        hl.renderer.stats().transient_bytes as f64 / (1024.0 * 1024.0)
    );
    if settings.gpu_voxels.enabled {
        let dims = hl.renderer.gpu_voxels().map(|v| v.render.dims);
        println!("{label}: GPU voxelization {dims:?} real-time cost (voxelize + convert + build + draw) {gv_ms:.3} ms GPU per frame");
    }
    Ok(())
}

fn run_voxelize(args: &BenchArgs) -> anyhow::Result<()> {
    use crate::graph::Executor;
    use crate::render::passes::voxelize_gpu::{VoxelizeGpuPass, VoxelizeGpuSettings};
    use crate::render::voxel_volume::VoxelVolume;
    use crate::voxel::voxelize::{voxelize, Resolution, VoxelizeOptions};
    let gpu = Gpu::headless(args.validate)?;
    let shaders = crate::shaders::ShaderLibrary::builtin()?;
    let pass = VoxelizeGpuPass::new(&gpu, &shaders)?;
    let mut exec = Executor::new(&gpu, 1)?;
    println!("device: {}", gpu.device().name());
    let coverage = if gpu.device().features.conservative_rasterization { "hardware conservative rasterization (VK_EXT_conservative_rasterization)" } else { "geometry-shader triangle enlargement" };
    println!("voxelizer coverage: {coverage} (VOXEN_NO_CONSERVATIVE_RASTER=1 forces the geometry-shader path)");
    println!("{:<10} {:>9} {:>6} {:>16} {:>10} {:>10} {:>10} {:>10}", "scene", "triangles", "res", "dims", "clear ms", "voxel ms", "cpu ms", "voxels");
    for name in &args.scenes {
        let scene = load_blocking(scene_path(name).as_deref())?;
        let base = crate::voxel::input::from_scene(&scene);
        for &copies in &args.copies {
            let inputs: Vec<_> = (0..copies.max(1)).flat_map(|_| base.iter().cloned()).collect();
            let tris: usize = inputs.iter().map(|m| m.triangle_count()).sum();
            let geometry = pass.upload(&gpu, &inputs)?;
            for &res in &args.resolutions {
                let mapping = geometry.mapping(res)?;
                let volume = match VoxelVolume::new(&gpu, "bench.volume", mapping.dims) {
                    Ok(v) => v,
                    Err(e) => {
                        println!("{name:<10} {tris:>9} {res:>6}   skipped: {e}");
                        continue;
                    }
                };
                let settings = VoxelizeGpuSettings { resolution: res, ..Default::default() };
                // Warm-up (lavapipe compiles shaders lazily on first use).
                pass.run_blocking(&gpu, &mut exec, &geometry, &volume, mapping, &settings, false)?;
                let (mut clear, mut vox) = (Vec::new(), Vec::new());
                for _ in 0..args.frames().max(1) {
                    let r = pass.run_blocking(&gpu, &mut exec, &geometry, &volume, mapping, &settings, false)?;
                    clear.push(r.clear_ms);
                    vox.push(r.voxelize_ms);
                }
                let t = Instant::now();
                let cpu = voxelize(&inputs, &VoxelizeOptions { resolution: Resolution::Cube(res), ..Default::default() })?;
                let cpu_ms = t.elapsed().as_secs_f64() * 1e3;
                let d = mapping.dims;
                println!(
                    "{name:<10} {tris:>9} {res:>6} {:>16} {:>10.3} {:>10.3} {:>10.1} {:>10}",
                    format!("{}x{}x{}", d[0], d[1], d[2]),
                    median(&mut clear),
                    median(&mut vox),
                    cpu_ms,
                    crate::voxel::storage::VoxelRead::count(&cpu.voxels)
                );
                drop(volume);
                gpu.wait_idle()?;
            }
        }
    }
    Ok(())
}
