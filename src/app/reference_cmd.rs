//! `voxen render SCENE --reference [--spp N]`: the CPU reference renderer (`crate::reference`)
//! with the same camera, lights, materials and tone map as `voxen render`, a progress bar with
//! a time estimate, and Ctrl+C keeping the samples taken so far.
#![deny(unsafe_code)]
use super::render_cmd::RenderArgs;
use crate::reference::{PixelAcc, Reference, ReferenceImages};
use crate::scene::Scene;
use crate::settings::RenderSettings;
use anyhow::anyhow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Flags of `voxen render` for the reference renderer.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ReferenceArgs {
    /// Render with the CPU reference path tracer (ground truth: exact visibility, ray-traced
    /// AO, one-bounce diffuse, supersampling) instead of the GPU. Also writes .exr (HDR) and
    /// .direct/.indirect/.ao images next to --out.
    #[arg(long)]
    pub reference: bool,
    /// Reference: samples per pixel (stratified).
    #[arg(long, default_value_t = 64, requires = "reference", value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub spp: u32,
    /// Reference: random seed.
    #[arg(long = "ref-seed", default_value_t = 0, requires = "reference")]
    pub seed: u64,
}

/// Renders with a progress bar; Ctrl+C (or `cancel`) stops after the rows in flight.
pub fn render_with_progress(scene: &Scene, settings: &RenderSettings, (w, h): (u32, u32), spp: u32, seed: u64, cancel: &Arc<AtomicBool>) -> ReferenceImages {
    let t = Instant::now();
    let r = Reference::new(scene, settings, w, h, seed);
    eprintln!("reference: {} triangles, BVH built in {:.0} ms; {spp} spp at {w}x{h}", r.geo.triangle_count(), t.elapsed().as_secs_f64() * 1e3);
    let pb = indicatif::ProgressBar::new(spp as u64 * h as u64);
    pb.set_style(
        indicatif::ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:40} {percent}% sample {msg} (eta {eta})").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut acc = vec![PixelAcc::default(); w as usize * h as usize];
    for s in 0..spp {
        if cancel.load(Ordering::Relaxed) {
            break;
        }
        pb.set_message(format!("{}/{spp}", s + 1));
        r.add_sample(&mut acc, cancel, &|| pb.inc(1));
    }
    pb.finish_and_clear();
    ReferenceImages::resolve(&r, &acc)
}

pub fn run(scene: &Scene, args: &RenderArgs) -> anyhow::Result<()> {
    if args.capture_frame.is_some() || args.gpu_voxelize.is_some() {
        return Err(anyhow!("--reference renders on the CPU: --capture-frame and --gpu-voxelize do not apply"));
    }
    if args.view != crate::settings::View::Final {
        return Err(anyhow!("--reference writes the final image and its components (.direct/.indirect/.ao); --view does not apply"));
    }
    if scene.terrain.is_some() {
        eprintln!("warning: the reference does not draw a streamed terrain");
    }
    let mut settings = super::render_cmd::settings_of(args)?;
    args.volume.apply(&mut settings.voxel)?;
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = cancel.clone();
        // A second handler cannot be installed (another render in the same process): then
        // Ctrl+C keeps its default behaviour.
        if ctrlc::set_handler(move || {
            if c.swap(true, Ordering::Relaxed) {
                std::process::exit(130);
            }
            eprintln!("\ninterrupted: finishing the rows in flight and writing the samples so far (Ctrl+C again to quit)");
        })
        .is_err()
        {
            log::warn!("Ctrl+C handler already installed");
        }
    }
    let t = Instant::now();
    let images = render_with_progress(scene, &settings, args.size, args.reference.spp, args.reference.seed, &cancel);
    let written = images.write(&args.out)?;
    println!(
        "wrote {} ({}x{}, reference, {} spp{}, {:.1} s on {} CPU threads)",
        written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "),
        args.size.0,
        args.size.1,
        images.spp,
        if cancel.load(Ordering::Relaxed) { ", interrupted" } else { "" },
        t.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
    Ok(())
}
