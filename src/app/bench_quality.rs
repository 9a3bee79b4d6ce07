//! `voxen bench quality`: the speed/accuracy trade of every quality knob against the CPU
//! reference renderer (`crate::quality`); writes DIR/quality.csv, DIR/quality.md and one PNG
//! plot per scene × knob.
#![deny(unsafe_code)]
use super::bench::BenchArgs;
use super::scene_source::{load_blocking, parse_size};
use crate::quality::{knobs, plot, report, sweep};
use crate::settings::RenderSettings;
use crate::vk::Gpu;
use anyhow::Context;
use std::path::PathBuf;

/// Flags of `voxen bench quality` (next to `--scenes`, `--frames`, `--quality`, `--validate`).
#[derive(clap::Args, Debug, Clone)]
pub struct QualityArgs {
    /// Quality: knobs to sweep ("all" or names: ssao.samples ssao.blur ssao.resolution
    /// shadow.resolution shadow.pcf shadow.cascades fxaa aa.mode ibl bloom.passes light_culling gi.mode
    /// gi.cones gi.resolution gi.mips gi.layout gi.step gi.shadow_map gi.half_res gi.temporal parallax.steps
    /// voxel.steps voxel.step voxel.resolution).
    #[arg(long, num_args = 1.., default_values = ["all"], value_parser = parse_knob)]
    pub knobs: Vec<String>,
    /// Quality and stream: image size WIDTHxHEIGHT.
    #[arg(long, default_value = "320x180", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Quality: output directory for quality.csv, quality.md and the plots.
    #[arg(long, default_value = "quality")]
    pub out: PathBuf,
    /// Quality: reference samples per pixel.
    #[arg(long = "ref-spp", default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub ref_spp: u32,
    /// Quality: also write every render, its FLIP map and the reference images to DIR/images.
    #[arg(long = "save-images")]
    pub save_images: bool,
    /// Quality: instead of the sweep, print the reference's convergence: FLIP between
    /// independent renders at N and 2N spp for N = 1, 2, 4 ... up to --ref-spp (CPU only).
    #[arg(long)]
    pub convergence: bool,
    /// Quality: instead of the sweep, run the extremes suite (issue 10 item 4; the cases of
    /// `tests/extremes.rs`, with the real 1024³ GPU voxelization) under validation and print
    /// each figure against its tolerance; exit 1 if any case fails. An optional NAME runs
    /// only the cases whose name starts with it (e.g. `--extremes precision`).
    #[arg(long, num_args = 0..=1, default_missing_value = "", value_name = "NAME", value_parser = parse_extremes)]
    pub extremes: Option<String>,
}

fn parse_extremes(s: &str) -> Result<String, String> {
    if crate::quality::extremes::select(s).is_empty() {
        let names: Vec<&str> = crate::quality::extremes::CASES.iter().map(|c| c.name).collect();
        return Err(format!("no extremes case starts with '{s}'; the cases: {}", names.join(" ")));
    }
    Ok(s.to_string())
}

/// `--extremes`: every selected case, its figures against their tolerances; Err if any fails.
fn extremes(prefix: &str, q: &QualityArgs) -> anyhow::Result<()> {
    use crate::quality::extremes as x;
    let images = q.save_images.then(|| q.out.join("extremes"));
    if let Some(d) = &images {
        std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
    }
    let opts = x::Options { full_1024: true, images };
    let gpu = Gpu::headless(true)?;
    println!("extremes suite on {} (validation + synchronization validation on)", gpu.device().name());
    let mut failed = Vec::new();
    for case in x::select(prefix) {
        let t = std::time::Instant::now();
        println!("== {} ==", case.name);
        match x::run_case(&gpu, case, &opts) {
            Ok(outcomes) => {
                for o in &outcomes {
                    println!("  {}", o.line());
                    if !o.passed() {
                        failed.push(format!("{}: {} {}", case.name, o.case, o.metric));
                    }
                }
            }
            Err(e) => {
                println!("  error: {e:#}");
                failed.push(format!("{}: {e:#}", case.name));
            }
        }
        println!("  ({:.1} s)", t.elapsed().as_secs_f64());
    }
    if failed.is_empty() {
        println!("all extremes cases within tolerance");
        Ok(())
    } else {
        anyhow::bail!("{} extremes figure(s) out of tolerance:\n{}", failed.len(), failed.join("\n"))
    }
}

fn parse_knob(s: &str) -> Result<String, String> {
    knobs::select(&[s.to_string()]).map(|_| s.to_string())
}

/// FLIP(N spp, 2N spp) of independent reference renders (different seeds), N = 1, 2, 4 ...
pub fn convergence(scene: &crate::scene::Scene, settings: &RenderSettings, size: (u32, u32), max_spp: u32) -> Vec<(u32, crate::quality::metrics::FlipStats, f64)> {
    let mut out = Vec::new();
    let mut n = 1;
    while n <= max_spp.max(1) {
        let t = std::time::Instant::now();
        let a = crate::reference::render_simple(scene, settings, size, n, 2 * n as u64).final_srgb8();
        let b = crate::reference::render_simple(scene, settings, size, 2 * n, 2 * n as u64 + 1).final_srgb8();
        out.push((n, crate::quality::metrics::flip(&a, &b).0, t.elapsed().as_secs_f64()));
        n *= 2;
    }
    out
}

pub fn run(args: &BenchArgs, q: &QualityArgs) -> anyhow::Result<()> {
    if let Some(prefix) = &q.extremes {
        return extremes(prefix, q);
    }
    if q.convergence {
        let base = args.quality.first().map(|&p| RenderSettings::preset(p)).unwrap_or_default();
        println!("reference convergence at {}x{} on {} CPU threads: FLIP between independent N and 2N spp renders", q.size.0, q.size.1, rayon::current_num_threads());
        for name in &args.scenes {
            let scene = load_blocking(super::bench::scene_path(name).as_deref())?;
            let mut below = None;
            for (n, f, secs) in convergence(&scene, &base, q.size, q.ref_spp) {
                println!("{name:<8} N {n:>5}  FLIP mean {:.4} p95 {:.4} max {:.4}  ({secs:.1} s)", f.mean, f.p95, f.max);
                if f.mean < 0.01 && below.is_none() {
                    below = Some(n);
                }
            }
            match below {
                Some(n) => println!("{name}: FLIP(N, 2N) mean below 0.01 from N = {n} spp"),
                None => println!("{name}: FLIP(N, 2N) mean not below 0.01 up to N = {}", q.ref_spp),
            }
        }
        return Ok(());
    }
    let knobs = knobs::select(&q.knobs).map_err(|e| anyhow::anyhow!(e))?;
    let mut base = args.quality.first().map(|&p| RenderSettings::preset(p)).unwrap_or_default();
    // `--voxel-modes accumulate`: volumes composited (the voxel.step knob's case).
    if let Some(&(mode, scalar)) = args.voxel_modes.first() {
        (base.voxel.mode, base.voxel.scalar) = (mode, scalar);
    }
    std::fs::create_dir_all(&q.out).with_context(|| format!("creating {}", q.out.display()))?;
    let images = q.save_images.then(|| q.out.join("images"));
    if let Some(d) = &images {
        std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
    }
    let gpu = Gpu::headless(args.validate)?;
    let device = gpu.device().name().to_string();
    println!("device: {device}; reference: {} spp on {} CPU threads", q.ref_spp, rayon::current_num_threads());
    let opts = sweep::SweepOptions { size: q.size, spp: q.ref_spp, frames: args.frames(), base, images };
    let mut rows = Vec::new();
    for name in &args.scenes {
        let path = super::bench::scene_path(name);
        let scene = load_blocking(path.as_deref())?;
        let (r, _) = sweep::sweep_scene(&gpu, name, &scene, &knobs, &opts)?;
        rows.extend(r);
    }
    let csv = q.out.join("quality.csv");
    std::fs::write(&csv, report::csv(&rows)).with_context(|| format!("writing {}", csv.display()))?;
    let header = format!(
        "Device: {device}. Size {}x{}, reference {} spp, GPU ms = median of {} frames (GPU timestamps). Base settings: {}. \
         Error = NVIDIA FLIP of the engine frame against the CPU reference (exact visibility, ray-traced AO, supersampled).",
        q.size.0,
        q.size.1,
        q.ref_spp,
        args.frames().max(1),
        args.quality.first().map(|p| format!("preset {}", p.name())).unwrap_or_else(|| "defaults".into())
    );
    let md = q.out.join("quality.md");
    std::fs::write(&md, report::markdown(&rows, &header)).with_context(|| format!("writing {}", md.display()))?;
    let mut plots = 0;
    for g in report::groups(&rows) {
        let p = q.out.join(format!("{}_{}.png", g[0].scene, g[0].knob).replace(['/', ' '], "_"));
        plot::plot(&g, &device, &p)?;
        plots += 1;
    }
    println!("wrote {}, {} and {plots} plots", csv.display(), md.display());
    super::render_cmd::report_validation(&gpu)
}
