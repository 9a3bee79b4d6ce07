//! `voxen graph`: the compiled render graph of one frame (the frame `voxen render` would draw
//! with the same scene and flags, built and compiled by `Renderer::inspect` without recording)
//! as Graphviz DOT (`--dot`) and JSON (`--json`): passes (culled ones grey), resources with
//! shape, format and bytes (aliased transients marked), and every access as an edge. The
//! readback pass of `voxen render` is not part of it.
#![deny(unsafe_code)]
use super::render_cmd::{settings_of, validate_default, RenderArgs};
use super::scene_source::{load_blocking, override_camera};
use crate::graph::ImportedImage;
use crate::render::headless::{Headless, HEADLESS_FORMAT};
use crate::vk::{raw as vk, Access, Gpu};
use anyhow::{anyhow, Context};
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone)]
pub struct GraphArgs {
    #[command(flatten)]
    pub render: RenderArgs,
    /// Write the graph as Graphviz DOT (render it with `dot -Tsvg FILE -o graph.svg`).
    #[arg(long)]
    pub dot: Option<PathBuf>,
    /// Write the graph as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// A headless renderer with the scene and flags of `r` loaded, and frames 1..N-1 rendered (the
/// graph that `inspect` builds is then frame N's). Shared by `voxen graph` and `voxen info SCENE`.
pub struct Prepared {
    pub gpu: Gpu,
    pub scene: crate::scene::Scene,
    pub settings: crate::settings::RenderSettings,
    pub headless: Headless,
}

pub fn prepare(r: &RenderArgs) -> anyhow::Result<Prepared> {
    let mut scene = load_blocking(r.scene.as_deref())?;
    override_camera(&mut scene, r.camera, r.look_at, r.fov);
    let gpu = Gpu::headless(validate_default(r.validate)).context("creating the Vulkan device")?;
    let mut settings = settings_of(r)?;
    r.volume.apply(&mut settings.voxel)?;
    let mut headless = Headless::new(&gpu, r.size.0, r.size.1)?;
    headless.renderer.set_transfer_function(r.volume.transfer_function()?);
    headless.renderer.set_scene(&scene, &settings)?;
    if let Some(res) = r.gpu_voxelize {
        settings.gpu_voxels = crate::settings::GpuVoxelSettings { enabled: true, resolution: res, auto_refresh: false, hide_meshes: r.voxels_only, ..Default::default() };
        headless.renderer.set_gpu_voxel_source(&scene, res, None).map_err(|e| anyhow!("--gpu-voxelize {res}: {e}"))?;
    }
    headless.renderer.set_post_assets(&r.post.assets())?;
    if r.frames > 1 {
        headless.render(&scene, &settings, r.frames - 1)?;
        headless.finish()?;
    }
    Ok(Prepared { gpu, scene, settings, headless })
}

/// The compiled graph of frame `r.frames` (built and compiled without recording, as the
/// headless renderer would record it).
pub fn inspect(p: &mut Prepared, r: &RenderArgs) -> anyhow::Result<crate::graph::GraphReport> {
    let target = ImportedImage {
        image: vk::Image::null(),
        view: vk::ImageView::null(),
        format: HEADLESS_FORMAT,
        extent: p.headless.extent,
        initial_layout: vk::ImageLayout::UNDEFINED,
        initial_stages: vk::PipelineStageFlags2::ALL_COMMANDS,
        initial_access: vk::AccessFlags2::empty(),
    };
    let time = r.frames.saturating_sub(1) as f32 / 60.0;
    Ok(p.headless.renderer.inspect(&p.scene, &p.settings, target, Access::TransferSrc, time)?)
}

pub fn run(args: &GraphArgs) -> anyhow::Result<()> {
    let r = &args.render;
    // `--frames N`: the graph of frame N (the frames before it are rendered).
    let mut p = prepare(r)?;
    let report = &inspect(&mut p, r)?;
    let dot = report.to_dot();
    if let Some(p) = &args.dot {
        std::fs::write(p, &dot).with_context(|| format!("writing {}", p.display()))?;
    }
    if let Some(p) = &args.json {
        std::fs::write(p, report.to_json()).with_context(|| format!("writing {}", p.display()))?;
    }
    if args.dot.is_none() && args.json.is_none() {
        print!("{dot}");
    } else {
        let live = report.passes.iter().filter(|p| p.live).count();
        println!(
            "frame graph {}x{}: {} passes ({} live, {} culled), {} resources, {:.2} MiB transient",
            report.output[0],
            report.output[1],
            report.passes.len(),
            live,
            report.culled.len(),
            report.resources.len(),
            report.transient_bytes as f64 / (1024.0 * 1024.0)
        );
    }
    Ok(())
}
