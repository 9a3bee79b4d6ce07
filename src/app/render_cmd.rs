//! `voxen render`: headless rendering to a PNG (optionally with a RenderDoc capture).
#![deny(unsafe_code)]
use super::scene_source::{load_blocking, override_camera, parse_size, parse_vec3};
use crate::render::headless::Headless;
use crate::settings::{DebugChannel, RenderSettings};
use crate::vk::{Capture, Gpu};
use anyhow::{anyhow, Context};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug, Clone)]
pub struct RenderArgs {
    /// Scene file (.gltf, .glb, .obj, .ply), voxel volume (.vox, .dat, .nrrd, .nhdr, a folder of
    /// PNG/TIFF slices), "demo" (default) or "terrain".
    pub scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(long, default_value = "voxen.png")]
    pub out: PathBuf,
    /// Output size WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Camera position "x,y,z" (default: the scene's camera).
    #[arg(long, value_parser = parse_vec3)]
    pub camera: Option<glam::DVec3>,
    /// Point the camera looks at "x,y,z".
    #[arg(long = "look-at", value_parser = parse_vec3)]
    pub look_at: Option<glam::DVec3>,
    /// Vertical field of view in degrees.
    #[arg(long)]
    pub fov: Option<f32>,
    /// What to show: final, depth, normal, albedo, specular, shininess, metallic, roughness,
    /// occlusion, emissive, position.
    #[arg(long, default_value = "final", value_parser = parse_view)]
    pub view: crate::settings::View,
    /// Frames to render (the last one is written). A streamed terrain first renders frames
    /// until its window is complete (at most 60 s).
    #[arg(long, default_value_t = 1)]
    pub frames: u32,
    /// Enable the Vulkan validation layer (always on in debug builds).
    #[arg(long)]
    pub validate: bool,
    /// Capture frame N (1-based) with RenderDoc (needs the librenderdoc package).
    #[arg(long = "capture-frame")]
    pub capture_frame: Option<u32>,
    /// Use Phong instead of Blinn-Phong specular.
    #[arg(long)]
    pub phong: bool,
    #[command(flatten)]
    pub post: super::post_args::PostArgs,
    #[command(flatten)]
    pub points: super::point_args::PointArgs,
    /// Cook-Torrance metallic-roughness (PBR) shading instead of Blinn-Phong.
    #[arg(long, conflicts_with = "phong")]
    pub pbr: bool,
    /// Cascaded shadow maps for the main directional light instead of the static map.
    #[arg(long)]
    pub cascades: bool,
    /// Steep parallax mapping for materials with a height map.
    #[arg(long)]
    pub parallax: bool,
    /// How voxel volumes are drawn: raymarch (default), cubes, accumulate (scalar volumes
    /// composited through the transfer function; others ray-marched), off.
    #[arg(long = "voxel-mode", default_value = "raymarch", value_parser = parse_voxel_mode)]
    pub voxel_mode: (crate::settings::VoxelRenderMode, crate::settings::ScalarMode),
    /// Voxelize the scene's meshes on the GPU inside the frame at RES voxels along the longest
    /// side of their bounds, and draw the voxels with --voxel-mode.
    #[arg(long = "gpu-voxelize", value_name = "RES")]
    pub gpu_voxelize: Option<u32>,
    /// With --gpu-voxelize: draw only the voxels (hide the meshes).
    #[arg(long = "voxels-only", requires = "gpu_voxelize")]
    pub voxels_only: bool,
    /// Streamed terrain: upload budget per frame in MiB (at least one chunk per frame).
    #[arg(long = "terrain-budget")]
    pub terrain_budget: Option<f64>,
    #[command(flatten)]
    pub volume: super::volume_args::VolumeArgs,
    #[command(flatten)]
    pub terrain: super::terrain_args::TerrainArgs,
    #[command(flatten)]
    pub reference: super::reference_cmd::ReferenceArgs,
}

/// Parses `--voxel-mode`.
pub fn parse_voxel_mode(s: &str) -> Result<(crate::settings::VoxelRenderMode, crate::settings::ScalarMode), String> {
    use crate::settings::{ScalarMode as S, VoxelRenderMode as M};
    match s {
        "raymarch" => Ok((M::RayMarch, S::Iso)),
        "accumulate" | "composite" => Ok((M::RayMarch, S::Accumulate)),
        "cubes" => Ok((M::Cubes, S::Iso)),
        "off" => Ok((M::Off, S::Iso)),
        _ => Err(format!("unknown voxel mode '{s}'; one of: raymarch, accumulate, cubes, off")),
    }
}

pub fn parse_view(s: &str) -> Result<crate::settings::View, String> {
    DebugChannel::parse(s).ok_or_else(|| {
        let names: Vec<&str> = std::iter::once("final").chain(DebugChannel::ALL.iter().map(|c| c.name())).collect();
        format!("unknown view '{s}'; one of: {}", names.join(", "))
    })
}

/// How long `render` waits for a streamed terrain window to complete.
pub const TERRAIN_WAIT: std::time::Duration = std::time::Duration::from_secs(60);

pub fn validate_default(flag: bool) -> bool {
    flag || cfg!(debug_assertions) || std::env::var("VOXEN_VALIDATE").map(|v| v == "1").unwrap_or(false)
}

/// The render settings the flags ask for (without the GPU voxelization, set up with the device;
/// the volume flags are applied by `run`, as they can be bad input). With `--settings FILE`
/// the file decides cascades, parallax and the voxel mode unless their flags are given.
pub fn settings_of(args: &RenderArgs) -> anyhow::Result<RenderSettings> {
    let mut settings = {
        let s = args.post.settings()?;
        RenderSettings { view: args.post.view(args.view, &s), ..s }
    };
    if args.phong {
        settings.lighting.shading = crate::settings::Shading::Phong;
    }
    if args.pbr {
        settings.lighting.shading = crate::settings::Shading::Pbr;
    }
    let file = args.post.settings_file.is_some();
    settings.cascades.enabled = args.cascades || (file && settings.cascades.enabled);
    settings.parallax.enabled = args.parallax || (file && settings.parallax.enabled);
    if !file || args.voxel_mode != (crate::settings::VoxelRenderMode::RayMarch, crate::settings::ScalarMode::Iso) {
        (settings.voxel.mode, settings.voxel.scalar) = args.voxel_mode;
    }
    Ok(settings)
}

/// Loading problems are returned as `LoadError` inside the anyhow error (exit code 2).
pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    let t0 = Instant::now();
    args.points.apply();
    let mut scene = load_blocking(args.scene.as_deref())?;
    for v in &scene.volumes {
        println!("{}", v.summary());
    }
    for c in &scene.point_clouds {
        println!("point cloud '{}': {} points, {:?}", c.name, c.len(), c.size);
    }
    override_camera(&mut scene, args.camera, args.look_at, args.fov);
    if args.reference.reference {
        return super::reference_cmd::run(&scene, args);
    }
    if let (Some(mb), Some(t)) = (args.terrain_budget, scene.terrain.as_mut()) {
        if !(mb.is_finite() && mb >= 0.0) {
            return crate::app::exit::bad_input(format!("--terrain-budget {mb}: must be a non-negative number of MiB"));
        }
        t.budget_bytes = (mb * 1048576.0) as u64;
    }
    let mut capture = None;
    if let Some(n) = args.capture_frame {
        if n == 0 || n > args.frames {
            return crate::app::exit::bad_input(format!("--capture-frame {n}: must be within 1..={} (the number of --frames)", args.frames));
        }
        Capture::preload().map_err(|e| anyhow!("--capture-frame: {e}"))?;
    }
    // Bad volume flags or transfer-function files fail before the device is created (exit 2).
    let mut settings = settings_of(args)?;
    args.volume.apply(&mut settings.voxel)?;
    args.terrain.apply(&mut scene, &mut settings)?;
    let tf = args.volume.transfer_function()?;
    let validate = validate_default(args.validate);
    let gpu = Gpu::headless(validate).context("creating the Vulkan device")?;
    if args.capture_frame.is_some() {
        capture = Some(Capture::new("voxen-capture").map_err(|e| anyhow!("--capture-frame: {e}"))?);
    }
    let (w, h) = args.size;
    let mut headless = Headless::new(&gpu, w, h)?;
    headless.renderer.set_transfer_function(tf);
    headless.renderer.set_scene(&scene, &settings)?;
    if let Some(res) = args.gpu_voxelize {
        settings.gpu_voxels = crate::settings::GpuVoxelSettings { enabled: true, resolution: res, auto_refresh: false, hide_meshes: args.voxels_only, ..Default::default() };
        headless.renderer.set_gpu_voxel_source(&scene, res, None).map_err(|e| anyhow!("--gpu-voxelize {res}: {e}"))?;
    }
    headless.renderer.set_post_assets(&args.post.assets())?;
    let t_render = Instant::now();
    // Streamed terrain: render frames until the window around the camera is complete (at most
    // TERRAIN_WAIT), then the requested frames.
    if scene.terrain.is_some() {
        // The GI clipmap's levels voxelized while chunks streamed in are voxelized again too.
        let complete = |h: &Headless| h.renderer.terrain().map(|t| t.complete()).or(h.renderer.terrain_mesh().map(|t| t.complete())).unwrap_or(true) && !h.renderer.shadow_rebuilding() && !h.renderer.gi_clip_pending();
        while !complete(&headless) && t_render.elapsed() < TERRAIN_WAIT {
            headless.render(&scene, &settings, 1)?;
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        if let Some(t) = headless.renderer.terrain_mesh() {
            let st = &t.stats;
            println!(
                "terrain (meshed): {} after {:.0} ms; {} chunks meshed, {} uploaded ({} quads, {:.1} MB), {} dropped (quad buffer full), {} window shifts",
                if t.complete() { "complete" } else { "incomplete: timed out" },
                t_render.elapsed().as_secs_f64() * 1e3,
                st.chunks_meshed,
                st.chunks_uploaded,
                st.quads_uploaded,
                st.bytes_uploaded as f64 / 1e6,
                st.chunks_dropped,
                st.shifts
            );
        }
        if let Some(t) = headless.renderer.terrain() {
            let st = &t.stats;
            println!(
                "terrain: {}{} chunks resident after {:.0} ms; {} uploaded ({:.1} MB), {} all air, {} frames with updates, {} bricks / {} face lists / {} shells rebuilt, {:.1} ms CPU",
                t.resident_count(),
                if t.complete() { "" } else { " (incomplete: timed out)" },
                t_render.elapsed().as_secs_f64() * 1e3,
                st.chunks_uploaded,
                st.bytes_uploaded as f64 / 1e6,
                st.chunks_empty,
                st.updates,
                st.bricks_rebuilt,
                st.face_lists_rebuilt,
                st.shells_rebuilt,
                st.cpu_ms
            );
        }
    }
    let image = headless.render_frames(&scene, &settings, args.frames, |frame, before| {
        if let (Some(c), Some(n)) = (capture.as_mut(), args.capture_frame) {
            if frame + 1 == n {
                if before {
                    c.start();
                } else {
                    c.end();
                }
            }
        }
    })?;
    let render_ms = t_render.elapsed().as_secs_f64() * 1e3;
    headless.finish()?;
    image.save(&args.out).with_context(|| format!("writing {}", args.out.display()))?;
    let timings: Vec<String> = headless.renderer.gpu_timings().iter().map(|(n, ms)| format!("{n} {ms:.2} ms")).collect();
    println!(
        "wrote {} ({w}x{h}, {} frame(s), {:.0} ms rendering, {:.0} ms total) on {}; GPU: {}",
        args.out.display(),
        args.frames,
        render_ms,
        t0.elapsed().as_secs_f64() * 1e3,
        gpu.device().name(),
        if timings.is_empty() { "n/a".into() } else { timings.join(", ") }
    );
    if let Some(c) = &capture {
        match c.last_capture() {
            Some(p) => println!("RenderDoc capture of frame {}: {p}", args.capture_frame.unwrap_or(0)),
            None => println!("RenderDoc did not write a capture"),
        }
    }
    drop(headless);
    report_validation(&gpu)
}

/// Prints the validation summary; validation errors make the command fail.
pub fn report_validation(gpu: &Gpu) -> anyhow::Result<()> {
    let log = gpu.validation();
    if log.error_count() > 0 {
        for m in log.errors().iter().take(10) {
            eprintln!("validation error: {} {}", m.id_name, m.text);
        }
        return Err(anyhow!("{} Vulkan validation error(s)", log.error_count()));
    }
    Ok(())
}
