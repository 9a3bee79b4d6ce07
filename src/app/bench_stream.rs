//! `voxen bench stream`: per-frame cost of terrain streaming, headless. The `terrain` scene is
//! rendered at a small size (default 320x180) in two phases: (a) **fill**: frames from an empty
//! window until every chunk of it is resident, with the camera still; (b) **fly**: the camera
//! flies a scripted straight path (a fixed step per frame, so the same frames on every run)
//! that moves the window several chunks, while chunks keep streaming in. Each frame is
//! recorded, submitted and waited for (as `bench frame`), so its CPU time, GPU timestamps and
//! wall time belong to the same frame. Reported per phase: p50 / p95 / p99 / max of
//! - **cpu**: wall time from starting the frame to its submit returning (recording, and whatever
//!   the renderer does on the CPU before it: terrain updates included, blocking ones too),
//! - **gpu**: the sum of the frame graph's pass timestamps,
//! - **wall**: the whole frame (cpu + waiting for the GPU + the readback copy).
#![deny(unsafe_code)]
use super::terrain_args::TerrainArgs;
use crate::render::headless::Headless;
use crate::scene::terrain_scene;
use crate::settings::RenderSettings;
use crate::vk::Gpu;
use glam::DVec3;
use std::time::{Duration, Instant};

/// Longest the fill phase waits for the window to complete.
pub const FILL_TIMEOUT: Duration = Duration::from_secs(120);

/// The fly-through: `frames` steps of `step` metres along `dir` (normalised), from the scene's
/// camera. The default moves 96 m (12 chunks of 8 m) north-east: about six window shifts.
#[derive(Clone, Copy, Debug)]
pub struct FlyPath {
    pub frames: u32,
    pub step: f64,
    pub dir: DVec3,
}

impl Default for FlyPath {
    fn default() -> Self {
        Self { frames: 240, step: 0.4, dir: DVec3::new(0.45, 0.0, -1.0).normalize() }
    }
}

/// p50 / p95 / p99 / max of one series (nearest rank).
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Percentiles {
    pub p50: f64,
    pub p95: f64,
    pub p99: f64,
    pub max: f64,
}

impl Percentiles {
    pub fn of(v: &[f64]) -> Self {
        if v.is_empty() {
            return Self { p50: f64::NAN, p95: f64::NAN, p99: f64::NAN, max: f64::NAN };
        }
        let mut s = v.to_vec();
        s.sort_by(|a, b| a.total_cmp(b));
        let rank = |q: f64| s[((q * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1];
        Self { p50: rank(0.50), p95: rank(0.95), p99: rank(0.99), max: s[s.len() - 1] }
    }
}

/// One phase's frames.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Phase {
    pub name: String,
    pub frames: usize,
    pub seconds: f64,
    pub cpu_ms: Percentiles,
    pub gpu_ms: Percentiles,
    pub wall_ms: Percentiles,
    /// Stream counters over the phase.
    pub chunks_uploaded: u64,
    pub shifts: u64,
    pub updates: u64,
    pub resident_at_end: usize,
    pub complete_at_end: bool,
    /// The slowest frames (by wall time), with their most expensive passes.
    pub slowest: Vec<SlowFrame>,
    /// Every frame's [cpu, gpu, wall] ms.
    pub samples: Vec<[f64; 3]>,
    #[serde(skip)]
    passes: Vec<Vec<(String, f64)>>,
    /// Per frame: (chunks uploaded, shifted).
    #[serde(skip)]
    events: Vec<(u64, bool)>,
}

/// One of a phase's slowest frames.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct SlowFrame {
    /// Frame index within the phase.
    pub frame: usize,
    pub cpu_ms: f64,
    pub gpu_ms: f64,
    pub wall_ms: f64,
    /// The frame's four most expensive passes (GPU ms).
    pub passes: Vec<(String, f64)>,
    /// Chunks uploaded and whether the window shifted in this frame.
    pub chunks: u64,
    pub shift: bool,
}

#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct StreamBench {
    pub device: String,
    pub size: [u32; 2],
    pub window_chunks: [u32; 3],
    pub chunk_size: u32,
    pub budget_bytes: u64,
    pub shadows: bool,
    /// Static shadow map rebuilds of the meshed terrain: terrain quads per frame (0: whole).
    pub shadow_rebuild_quads: u32,
    /// The meshed terrain (with `lod_levels` coarser rings, `slots` chunks in all) instead of
    /// the window volume.
    pub meshed: bool,
    pub lod_levels: u32,
    pub slots: u32,
    pub phases: Vec<Phase>,
}

/// What `voxen bench stream` measures besides the terrain and the fly path.
#[derive(Clone, Copy, Debug)]
pub struct StreamOptions {
    pub shadows: bool,
    /// The terrain's upload budget per frame in MiB (None: the scene's).
    pub budget_mib: Option<f64>,
    /// `ShadowSettings::rebuild_quads` (None: the default).
    pub shadow_rebuild_quads: Option<u32>,
    /// GI over clipmaps (`GiLayout::Clipmap`, default levels) during both phases.
    pub gi: Option<crate::settings::GiMode>,
}

/// Runs both phases (see the module comment).
pub fn measure(gpu: &Gpu, (w, h): (u32, u32), path: FlyPath, o: StreamOptions, terrain: &TerrainArgs) -> anyhow::Result<StreamBench> {
    let (shadows, budget_mib) = (o.shadows, o.budget_mib);
    let mut scene = terrain_scene();
    if let (Some(mb), Some(t)) = (budget_mib, scene.terrain.as_mut()) {
        anyhow::ensure!(mb.is_finite() && mb >= 0.0, "--terrain-budget {mb}: must be a non-negative number of MiB");
        t.budget_bytes = (mb * 1048576.0) as u64;
    }
    let mut settings = RenderSettings::default();
    terrain.apply(&mut scene, &mut settings)?;
    settings.shadow.enabled = shadows;
    if let Some(q) = o.shadow_rebuild_quads {
        settings.shadow.rebuild_quads = q;
    }
    if let Some(m) = o.gi {
        settings.gi.mode = m;
        settings.gi.layout = crate::settings::GiLayout::Clipmap;
    }
    let src = scene.terrain.clone().ok_or_else(|| anyhow::anyhow!("the terrain scene has no terrain"))?;
    let mut hl = Headless::new(gpu, w, h)?;
    hl.renderer.set_scene(&scene, &settings)?;
    let mut out = StreamBench {
        device: gpu.device().name().to_string(),
        size: [w, h],
        window_chunks: src.window,
        meshed: src.meshed,
        lod_levels: if src.meshed { src.lod.levels } else { 0 },
        slots: hl.renderer.terrain_mesh().map(|t| t.slots()).unwrap_or(0),
        chunk_size: src.chunk_size(),
        budget_bytes: src.budget_bytes,
        shadows,
        shadow_rebuild_quads: settings.shadow.rebuild_quads,
        phases: Vec::new(),
    };
    let start = scene.active_camera().map(|c| c.position).unwrap_or_default();
    // (a) fill: the camera still, until the window is complete.
    let t0 = Instant::now();
    let mut fill = phase_begin(&hl, "fill");
    while !stream(&hl).complete {
        if t0.elapsed() > FILL_TIMEOUT {
            anyhow::bail!("bench stream: the terrain window did not complete within {FILL_TIMEOUT:?}");
        }
        let before = counters(&hl);
        fill.samples.push(one_frame(&mut hl, &scene, &settings)?);
        fill.passes.push(top_passes(&hl));
        fill.events.push(event(before, counters(&hl)));
    }
    phase_end(&hl, &mut fill, t0);
    out.phases.push(fill);
    // (b) fly: a fixed step per frame along the path.
    let t0 = Instant::now();
    let mut fly = phase_begin(&hl, "fly");
    for i in 1..=path.frames {
        if let Some(c) = scene.active_camera_mut() {
            c.position = start + path.dir * (path.step * i as f64);
        }
        let before = counters(&hl);
        fly.samples.push(one_frame(&mut hl, &scene, &settings)?);
        fly.passes.push(top_passes(&hl));
        fly.events.push(event(before, counters(&hl)));
    }
    phase_end(&hl, &mut fly, t0);
    out.phases.push(fly);
    hl.finish()?;
    Ok(out)
}

/// The stream's counters, of the window volume or of the meshed terrain.
#[derive(Default)]
struct StreamState {
    uploaded: u64,
    shifts: u64,
    updates: u64,
    resident: usize,
    complete: bool,
}

fn stream(hl: &Headless) -> StreamState {
    if let Some(t) = hl.renderer.terrain() {
        return StreamState { uploaded: t.stats.chunks_uploaded, shifts: t.stats.shifts, updates: t.stats.updates, resident: t.resident_count(), complete: t.complete() };
    }
    if let Some(t) = hl.renderer.terrain_mesh() {
        return StreamState { uploaded: t.stats.chunks_uploaded, shifts: t.stats.shifts, updates: t.stats.chunks_uploaded, resident: t.resident_count(), complete: t.complete() };
    }
    StreamState { complete: true, ..Default::default() }
}

fn phase_begin(hl: &Headless, name: &str) -> Phase {
    let st = stream(hl);
    Phase { name: name.into(), chunks_uploaded: st.uploaded, shifts: st.shifts, updates: st.updates, ..Default::default() }
}

fn counters(hl: &Headless) -> (u64, u64) {
    let st = stream(hl);
    (st.uploaded, st.shifts)
}

fn event(a: (u64, u64), b: (u64, u64)) -> (u64, bool) {
    (b.0 - a.0, b.1 > a.1)
}

fn top_passes(hl: &Headless) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = hl.renderer.gpu_timings().iter().map(|(p, ms)| (p.to_string(), *ms)).collect();
    v.sort_by(|a, b| b.1.total_cmp(&a.1));
    v.truncate(4);
    v
}

fn phase_end(hl: &Headless, p: &mut Phase, t0: Instant) {
    let mut order: Vec<usize> = (0..p.samples.len()).collect();
    order.sort_by(|&a, &b| p.samples[b][2].total_cmp(&p.samples[a][2]));
    p.slowest = order
        .into_iter()
        .take(3)
        .map(|i| SlowFrame { frame: i, cpu_ms: p.samples[i][0], gpu_ms: p.samples[i][1], wall_ms: p.samples[i][2], passes: p.passes[i].clone(), chunks: p.events[i].0, shift: p.events[i].1 })
        .collect();
    let col = |i: usize| p.samples.iter().map(|s| s[i]).collect::<Vec<_>>();
    p.frames = p.samples.len();
    p.seconds = t0.elapsed().as_secs_f64();
    p.cpu_ms = Percentiles::of(&col(0));
    p.gpu_ms = Percentiles::of(&col(1));
    p.wall_ms = Percentiles::of(&col(2));
    let st = stream(hl);
    p.chunks_uploaded = st.uploaded - p.chunks_uploaded;
    p.shifts = st.shifts - p.shifts;
    p.updates = st.updates - p.updates;
    p.resident_at_end = st.resident;
    p.complete_at_end = st.complete;
}

/// Renders one frame and returns its [cpu, gpu, wall] milliseconds.
fn one_frame(hl: &mut Headless, scene: &crate::scene::Scene, settings: &RenderSettings) -> anyhow::Result<[f64; 3]> {
    let t0 = Instant::now();
    let mut cpu_start = t0;
    let mut cpu = 0.0;
    hl.render_frames(scene, settings, 1, |_, before| {
        if before {
            cpu_start = Instant::now();
        } else {
            cpu = cpu_start.elapsed().as_secs_f64() * 1e3;
        }
    })?;
    let wall = t0.elapsed().as_secs_f64() * 1e3;
    let gpu: f64 = hl.renderer.gpu_timings().iter().map(|(_, ms)| ms).sum();
    Ok([cpu, gpu, wall])
}

/// The table `voxen bench stream` prints.
pub fn print_table(b: &StreamBench) {
    println!("device: {}", b.device);
    if b.meshed {
        println!("meshed terrain: {} LOD levels beyond the window, {} chunks in all", b.lod_levels, b.slots);
    }
    println!(
        "terrain window {}x{}x{} chunks of {} voxels, budget {:.2} MiB per frame, {}x{}{}",
        b.window_chunks[0],
        b.window_chunks[1],
        b.window_chunks[2],
        b.chunk_size,
        b.budget_bytes as f64 / 1048576.0,
        b.size[0],
        b.size[1],
        if b.shadows { "" } else { ", shadows off" }
    );
    if b.meshed && b.shadows {
        match b.shadow_rebuild_quads {
            0 => println!("static shadow map rebuilds: whole, in one frame"),
            q => println!("static shadow map rebuilds: sliced, about {q} terrain quads per frame"),
        }
    }
    println!("{:<6} {:>6} {:>5} {:>8} {:>6} {:>6} {:>9} {:>9} {:>9} {:>9}", "phase", "frames", "s", "chunks", "shifts", "what", "p50 ms", "p95 ms", "p99 ms", "max ms");
    for p in &b.phases {
        for (i, (what, v)) in [("cpu", p.cpu_ms), ("gpu", p.gpu_ms), ("wall", p.wall_ms)].into_iter().enumerate() {
            let head = if i == 0 {
                format!("{:<6} {:>6} {:>5.1} {:>8} {:>6}", p.name, p.frames, p.seconds, p.chunks_uploaded, p.shifts)
            } else {
                format!("{:<6} {:>6} {:>5} {:>8} {:>6}", "", "", "", "", "")
            };
            println!("{head} {what:>6} {:>9.2} {:>9.2} {:>9.2} {:>9.2}", v.p50, v.p95, v.p99, v.max);
        }
        let ratio = p.wall_ms.p99 / p.wall_ms.p50;
        println!(
            "{:<6} wall p99/p50 {ratio:.2}; {} chunks resident at the end{}",
            "",
            p.resident_at_end,
            if p.complete_at_end { " (window complete)" } else { "" }
        );
        for f in &p.slowest {
            let passes: Vec<String> = f.passes.iter().map(|(n, ms)| format!("{n} {ms:.1}")).collect();
            println!(
                "{:<6} slow frame {:>4}: wall {:.1} cpu {:.1} gpu {:.1} ms, {} chunks{}; {}",
                "",
                f.frame,
                f.wall_ms,
                f.cpu_ms,
                f.gpu_ms,
                f.chunks,
                if f.shift { ", window shift" } else { "" },
                passes.join(", ")
            );
        }
    }
}

/// `voxen bench stream [--size WxH] [--fly-frames N] [--terrain-budget MiB] [--no-shadows]
/// [--shadow-rebuild-quads N] [--mode meshed [--lod N] [--view-distance V]] [--json FILE|-]`.
pub fn run(size: (u32, u32), fly_frames: u32, o: StreamOptions, terrain: &TerrainArgs, json: Option<&std::path::Path>, validate: bool) -> anyhow::Result<()> {
    let gpu = Gpu::headless(validate)?;
    let path = FlyPath { frames: fly_frames, ..Default::default() };
    let b = measure(&gpu, size, path, o, terrain)?;
    match json {
        Some(p) if p.as_os_str() == "-" => println!("{}", serde_json::to_string_pretty(&b)?),
        Some(p) => {
            print_table(&b);
            std::fs::write(p, serde_json::to_string_pretty(&b)?)?;
            println!("wrote {}", p.display());
        }
        None => print_table(&b),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::Percentiles;

    #[test]
    fn percentiles_are_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(|i| i as f64).collect();
        let p = Percentiles::of(&v);
        assert_eq!((p.p50, p.p95, p.p99, p.max), (50.0, 95.0, 99.0, 100.0));
        let p = Percentiles::of(&[3.0, 1.0, 2.0]);
        assert_eq!((p.p50, p.p95, p.p99, p.max), (2.0, 3.0, 3.0, 3.0));
        assert!(Percentiles::of(&[]).p50.is_nan());
    }
}
