//! `voxen bench soak`: N frames headless with every effect on, under validation and
//! synchronization validation, checking that nothing leaks. The scene is the demo plus the
//! streamed terrain, a scalar volume and 64 scattered point lights; the settings are the ultra
//! preset with cascades, PBR, parallax, auto exposure, fog, rim, the LUT and GPU voxelization
//! refreshing every frame. The camera orbits the demo objects on a circle wide enough that the
//! terrain window shifts again and again (chunks stream in and out all the time) while staying
//! in a bounded region, so memory may not grow with distance travelled.
//!
//! Reported: validation errors/warnings, process RSS and gpu-allocator bytes / allocation
//! counts sampled every `sample_every` frames (the warm-up point and the last frame are the
//! ones the verdict compares), allocations still live after the renderer is dropped, and the
//! validation messages that destroying the device adds (the object tracker reports every
//! Vulkan object still alive there as an error).
#![deny(unsafe_code)]
use crate::render::headless::Headless;
use crate::scene::{demo::demo_scene, Scene, SceneVolume};
use crate::settings::RenderSettings;
use crate::vk::{Gpu, InstanceOptions};
use crate::voxel::grid::DensityGrid;
use glam::DVec3;
use std::time::Instant;

/// One memory sample.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct MemorySample {
    /// Frames rendered when it was taken.
    pub frame: u32,
    /// Resident set size of the process (KiB, from /proc/self/status; 0 where unavailable).
    pub rss_kib: u64,
    /// The allocator's live bytes and resident bytes (KiB, `crate::heap`; 0 where the build
    /// has no counting allocator). Live bytes are what a leak grows.
    pub heap_live_kib: u64,
    pub heap_resident_kib: u64,
    /// The part of `heap_live_kib` Rust code allocated (`heap::HeapStats::rust_live`).
    pub rust_live_kib: u64,
    /// gpu-allocator: bytes in live allocations, bytes in memory blocks, live allocations.
    pub gpu_allocated: u64,
    pub gpu_capacity: u64,
    pub gpu_allocations: usize,
    /// Validation errors so far.
    pub validation_errors: usize,
}

#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct SoakReport {
    pub device: String,
    pub frames: u32,
    pub size: [u32; 2],
    pub seconds: f64,
    /// Validation messages while rendering (errors, warnings).
    pub validation_errors: usize,
    pub validation_warnings: usize,
    /// The first few error messages, for the report.
    pub first_errors: Vec<String>,
    pub samples: Vec<MemorySample>,
    /// Terrain stream counters at the end (the soak must really stream).
    pub terrain_shifts: u64,
    pub chunks_uploaded: u64,
    /// GPU voxelizations run (auto-refresh: one per frame).
    pub gpu_voxelizations: u64,
    /// gpu-allocator allocations still live after the renderer (and everything it owns) dropped.
    pub leaked_allocations: usize,
    /// Validation errors reported while the device was destroyed (live objects).
    pub leaked_objects: usize,
}

impl SoakReport {
    /// The sample the verdict treats as "after warm-up": the first one at or past `warmup`.
    pub fn warm(&self, warmup: u32) -> Option<&MemorySample> {
        self.samples.iter().find(|s| s.frame >= warmup)
    }

    pub fn last(&self) -> Option<&MemorySample> {
        self.samples.last()
    }

    /// RSS growth from the warm-up sample to the last one (KiB, negative when it shrank).
    pub fn rss_growth_kib(&self, warmup: u32) -> i64 {
        match (self.warm(warmup), self.last()) {
            (Some(a), Some(b)) => b.rss_kib as i64 - a.rss_kib as i64,
            _ => 0,
        }
    }

    /// (frame, RSS KiB) of the samples from the warm-up on.
    fn rss_points(&self, warmup: u32) -> Vec<(f64, f64)> {
        self.points(warmup, |s| s.rss_kib)
    }

    fn points(&self, warmup: u32, f: impl Fn(&MemorySample) -> u64) -> Vec<(f64, f64)> {
        self.samples.iter().filter(|s| s.frame >= warmup).map(|s| (s.frame as f64, f(s) as f64)).collect()
    }

    /// Whether the samples carry the allocator's live-byte counter.
    pub fn has_heap_counts(&self) -> bool {
        self.samples.iter().any(|s| s.rust_live_kib > 0)
    }

    /// Growth of the heap Rust code holds (`rust_live_kib`, the engine's own) after warm-up as a
    /// Theil-Sen trend (KiB over the frames after warm-up), nothing forgiven: a swing between
    /// samples moves few pairwise slopes, a leak moves them all. This is what the verdict judges:
    /// the process's live heap (`process_heap_trend_kib`) also holds the driver's and the
    /// validation layers' allocations, which swing by ±45 MiB from one sample to the next in
    /// states the engine does not control (seen in CI: 295 to 459 MiB after warm-up, while the
    /// Rust heap stayed within 1 MiB).
    pub fn heap_trend_kib(&self, warmup: u32) -> i64 {
        self.trend(warmup, |s| s.rust_live_kib)
    }

    /// The same trend of the whole process's live heap (Rust, driver and layers); reported.
    pub fn process_heap_trend_kib(&self, warmup: u32) -> i64 {
        self.trend(warmup, |s| s.heap_live_kib)
    }

    fn trend(&self, warmup: u32, f: impl Fn(&MemorySample) -> u64) -> i64 {
        let pts = self.points(warmup, f);
        match pts.len() {
            0 | 1 => 0,
            2 => (pts[1].1 - pts[0].1).round() as i64,
            _ => theil_sen_span(&pts),
        }
    }

    /// RSS growth after warm-up as a trend (KiB over the frames after warm-up): the Theil-Sen
    /// slope (median of the pairwise slopes; Sen 1968) of the samples from the warm-up on, times
    /// their frame span. A leak grows every frame and moves every pairwise slope; malloc arenas
    /// and the layers' pools grow in occasional steps, which move few of them. Needs 3 samples.
    pub fn rss_trend_kib(&self, warmup: u32) -> i64 {
        let pts = self.rss_points(warmup);
        if pts.len() < 3 {
            return self.rss_growth_kib(warmup);
        }
        theil_sen_span(&pts)
    }

    /// The RSS trend after warm-up with its single largest rise taken out (the samples after it
    /// lowered by it): what is left of growth once one arena or driver-cache step is forgiven. A
    /// leak grows in every interval and keeps most of its trend; one step (seen in a 300-frame CI
    /// run: +42 MiB at frame ~130, then flat within ±3 MiB) keeps none. With fewer than 3
    /// samples nothing is forgiven.
    pub fn rss_leak_kib(&self, warmup: u32) -> i64 {
        let mut pts = self.rss_points(warmup);
        if pts.len() < 3 {
            return self.rss_growth_kib(warmup);
        }
        let rises: Vec<f64> = pts.windows(2).map(|w| w[1].1 - w[0].1).collect();
        if let Some((j, &step)) = rises.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).filter(|(_, &r)| r > 0.0) {
            for p in &mut pts[j + 1..] {
                p.1 -= step;
            }
        }
        theil_sen_span(&pts)
    }

    /// Largest gpu-allocator bytes seen after warm-up minus the warm-up value.
    pub fn gpu_growth_bytes(&self, warmup: u32) -> i64 {
        let Some(a) = self.warm(warmup) else { return 0 };
        self.samples.iter().filter(|s| s.frame >= a.frame).map(|s| s.gpu_allocated as i64 - a.gpu_allocated as i64).max().unwrap_or(0)
    }
}

/// The soak's scene: the demo, the streamed terrain, a 32³ scalar sphere volume beside the demo
/// objects and 64 scattered point lights.
pub fn soak_scene() -> Scene {
    let mut scene = demo_scene();
    scene.terrain = crate::scene::terrain_scene().terrain;
    let g = DensityGrid::from_fn([32, 32, 32], |p| {
        let d = DVec3::new(p[0] as f64 - 15.5, p[1] as f64 - 15.5, p[2] as f64 - 15.5).length();
        (1.0 - d / 16.0).max(0.0) as f32
    });
    let volume = SceneVolume::from_density("soak_sphere", &g, DVec3::new(2.0, 0.0, -1.0), DVec3::splat(1.5 / 32.0)).expect("a 32³ volume is within the limits");
    scene.volumes.push(volume);
    let lights = crate::scene::light::scatter_point_lights(&scene.bounds(), 64, crate::scene::light::SCATTER_CUTOFF);
    scene.lights.extend(lights);
    scene
}

/// Every effect on (`RenderSettings::all_effects`, as tests/all_effects.rs), GPU voxelization each frame.
pub fn soak_settings() -> RenderSettings {
    let mut s = RenderSettings::all_effects();
    s.gpu_voxels.enabled = true;
    s.gpu_voxels.auto_refresh = true;
    s.gpu_voxels.resolution = 32;
    s
}

/// Orbit period in frames: the warm-up is one full turn (every chunk the soak will ever see
/// has been streamed once).
pub const ORBIT_FRAMES: u32 = 100;

/// Camera position at frame `i`: a circle of radius 16 m around the demo, one turn per
/// `ORBIT_FRAMES` frames (1 m per frame: the terrain window, 8 m chunks with a hysteresis of
/// one, shifts several times per turn and returns to the same places every turn).
fn orbit(i: u32, height: f64) -> (DVec3, DVec3) {
    let a = i as f64 * std::f64::consts::TAU / ORBIT_FRAMES as f64;
    (DVec3::new(16.0 * a.cos(), height, 16.0 * a.sin()), DVec3::new(0.0, 0.0, 0.0))
}

pub fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("VmRSS:")).and_then(|l| l.split_whitespace().nth(1)?.parse().ok()))
        .unwrap_or(0)
}

fn sample(gpu: &Gpu, frame: u32) -> anyhow::Result<MemorySample> {
    let r = gpu.memory_report()?;
    let validation_errors = gpu.validation().error_count();
    let heap = crate::heap::stats().unwrap_or_default();
    Ok(MemorySample { frame, rss_kib: rss_kib(), heap_live_kib: heap.allocated / 1024, heap_resident_kib: heap.resident / 1024, rust_live_kib: heap.rust_live / 1024, gpu_allocated: r.allocated_bytes, gpu_capacity: r.reserved_bytes, gpu_allocations: r.allocations.len(), validation_errors })
}

/// Runs the soak on a GPU of its own (validation and synchronization validation on), so that it
/// can destroy the device at the end and count what was still alive.
pub fn soak(frames: u32, (w, h): (u32, u32), sample_every: u32, mut progress: impl FnMut(&MemorySample)) -> anyhow::Result<SoakReport> {
    let gpu = Gpu::new(&InstanceOptions { validation: true, sync_validation: true, window_extensions: vec![], masked_features: vec![] }, false)?;
    let log = std::sync::Arc::clone(gpu.validation());
    let mut scene = soak_scene();
    let settings = soak_settings();
    let mut report = SoakReport { device: gpu.device().name(), frames, size: [w, h], ..Default::default() };
    let height = scene.active_camera().map(|c| c.position.y).unwrap_or(0.0).max(crate::scene::terrain_scene().active_camera().map(|c| c.position.y).unwrap_or(30.0));
    let t0 = Instant::now();
    {
        let mut hl = Headless::new(&gpu, w, h)?;
        hl.renderer.set_scene(&scene, &settings)?;
        for i in 0..frames {
            let (eye, target) = orbit(i, height);
            if let Some(c) = scene.active_camera_mut() {
                c.position = eye;
                c.point_at(target);
            }
            hl.render_frames(&scene, &settings, 1, |_, _| {})?;
            let n = i + 1;
            if n % sample_every.max(1) == 0 || n == frames {
                // The two frame slots' recorded command buffers (the driver's command memory
                // and the synchronization layer's access state for each, tens of MiB on a frame
                // that shifts the terrain) are freed first: they are remade every frame, and
                // whether 0, 1 or 2 heavy ones happen to be alive made the live heap jump in
                // ~45 MiB steps between samples.
                hl.finish_and_release()?;
                let m = sample(&gpu, n)?;
                progress(&m);
                report.samples.push(m);
            }
        }
        hl.finish()?;
        if let Some(t) = hl.renderer.terrain() {
            report.terrain_shifts = t.stats.shifts;
            report.chunks_uploaded = t.stats.chunks_uploaded;
        }
        report.gpu_voxelizations = hl.renderer.gpu_voxelize_count();
    }
    report.seconds = t0.elapsed().as_secs_f64();
    report.validation_errors = log.error_count();
    report.validation_warnings = log.warning_count();
    report.first_errors = log.errors().iter().take(5).map(|m| format!("{} {}", m.id_name, m.text)).collect();
    gpu.wait_idle()?;
    report.leaked_allocations = gpu.memory_report()?.allocations.len();
    let before = log.error_count();
    drop(gpu);
    report.leaked_objects = log.error_count() - before;
    Ok(report)
}

/// `voxen bench soak`: prints the report (and writes JSON with `--json`); exits non-zero when
/// validation spoke, something leaked or memory grew past the tolerance.
pub fn run(frames: u32, size: (u32, u32), json: Option<&std::path::Path>) -> anyhow::Result<()> {
    let every = (frames / 20).clamp(1, 500).min(WARMUP);
    println!("soak: {frames} frames at {}x{}, every effect on, validation + synchronization validation", size.0, size.1);
    // Each sample is printed as it is taken, so a run stopped early still shows its figures.
    let t0 = Instant::now();
    let r = soak(frames, size, every, |m| {
        eprintln!(
            "  frame {}: {:.0} s, RSS {:.1} MiB, heap {:.1} MiB live ({:.1} MiB Rust) / {:.1} MiB resident, GPU allocator {:.2} MiB in {} allocations, {} validation errors",
            m.frame,
            t0.elapsed().as_secs_f64(),
            m.rss_kib as f64 / 1024.0,
            m.heap_live_kib as f64 / 1024.0,
            m.rust_live_kib as f64 / 1024.0,
            m.heap_resident_kib as f64 / 1024.0,
            m.gpu_allocated as f64 / 1048576.0,
            m.gpu_allocations,
            m.validation_errors
        )
    })?;
    println!("device: {}  ({:.1} s, {:.1} ms/frame)", r.device, r.seconds, r.seconds * 1e3 / frames.max(1) as f64);
    println!("{:>7} {:>10} {:>14} {:>14} {:>14} {:>14} {:>14} {:>6}", "frame", "RSS MiB", "heap live MiB", "Rust live MiB", "heap res. MiB", "GPU alloc MiB", "GPU block MiB", "allocs");
    for s in &r.samples {
        let mib = |k: u64| k as f64 / 1024.0;
        println!("{:>7} {:>10.1} {:>14.1} {:>14.1} {:>14.1} {:>14.2} {:>14.2} {:>6}", s.frame, mib(s.rss_kib), mib(s.heap_live_kib), mib(s.rust_live_kib), mib(s.heap_resident_kib), s.gpu_allocated as f64 / 1048576.0, s.gpu_capacity as f64 / 1048576.0, s.gpu_allocations);
    }
    println!(
        "validation: {} errors, {} warnings; terrain: {} shifts, {} chunks; GPU voxelizations: {}",
        r.validation_errors, r.validation_warnings, r.terrain_shifts, r.chunks_uploaded, r.gpu_voxelizations
    );
    let warmup = WARMUP.min(frames);
    println!(
        "after warm-up (frame {warmup}): RSS {:+} KiB (trend {:+} KiB), Rust live heap trend {:+} KiB (the process's {:+} KiB), GPU allocator {:+} bytes; leaked: {} allocations, {} Vulkan objects",
        r.rss_growth_kib(warmup),
        r.rss_trend_kib(warmup),
        r.heap_trend_kib(warmup),
        r.process_heap_trend_kib(warmup),
        r.gpu_growth_bytes(warmup),
        r.leaked_allocations,
        r.leaked_objects
    );
    if !r.has_heap_counts() {
        println!("the live heap is not judged: this build has no counting allocator (feature jemalloc)");
    }
    for e in &r.first_errors {
        println!("  {e}");
    }
    if let Some(p) = json {
        std::fs::write(p, serde_json::to_string_pretty(&r)?)?;
    }
    let verdict = verdict(&r, warmup);
    anyhow::ensure!(verdict.is_empty(), "soak failed: {}", verdict.join("; "));
    println!("soak passed");
    Ok(())
}

/// The Theil-Sen slope of `pts` (median of the pairwise slopes; Sen 1968) times their span.
fn theil_sen_span(pts: &[(f64, f64)]) -> i64 {
    let mut slopes: Vec<f64> = Vec::new();
    for (i, a) in pts.iter().enumerate() {
        for b in &pts[i + 1..] {
            slopes.push((b.1 - a.1) / (b.0 - a.0));
        }
    }
    if slopes.is_empty() {
        return 0;
    }
    slopes.sort_by(|a, b| a.total_cmp(b));
    let n = slopes.len();
    let median = if n % 2 == 1 { slopes[n / 2] } else { 0.5 * (slopes[n / 2 - 1] + slopes[n / 2]) };
    (median * (pts[pts.len() - 1].0 - pts[0].0)).round() as i64
}

/// Frames after which memory must stay flat: three full turns of the orbit. One turn streams
/// every chunk the soak will see, but the stream's worker threads, the allocator's caches and
/// the driver's and layers' caches go on settling: with glibc RSS was measured settling until
/// frame ~225 of a 300-frame run (443 → 534 MiB, then flat); with jemalloc and the command
/// memory released before each sample the live heap stepped between 320 and 430 MiB until frame
/// 275 and was 397.7 MiB (±0.1) at every sample from 300 to 400.
pub const WARMUP: u32 = 3 * ORBIT_FRAMES;
/// The RSS trend after warm-up (`SoakReport::rss_trend_kib`) may reach this (KiB): allocator
/// steps and the validation layers' own bookkeeping, not per-frame growth (10,000 frames of
/// 1 KiB would be 10 MiB).
pub const RSS_TOLERANCE_KIB: i64 = 8 * 1024;

/// What failed, empty when the soak passed: validation messages, leaks, GPU memory growth (none
/// tolerated: every per-frame resource is pooled) or RSS growth past `RSS_TOLERANCE_KIB`.
pub fn verdict(r: &SoakReport, warmup: u32) -> Vec<String> {
    let mut v = Vec::new();
    if r.validation_errors > 0 {
        v.push(format!("{} validation errors (first: {:?})", r.validation_errors, r.first_errors.first()));
    }
    if r.leaked_allocations > 0 {
        v.push(format!("{} GPU allocations alive after the renderer dropped", r.leaked_allocations));
    }
    if r.leaked_objects > 0 {
        v.push(format!("{} Vulkan objects alive at device destruction", r.leaked_objects));
    }
    if r.gpu_growth_bytes(warmup) > 0 {
        v.push(format!("GPU allocator grew {} bytes after frame {warmup}", r.gpu_growth_bytes(warmup)));
    }
    // A leak is growth that goes on: judged on the trend with one step forgiven (an arena or a
    // driver cache growing once moves the Theil-Sen trend of 9 samples, see `rss_leak_kib`).
    if r.rss_leak_kib(warmup) > RSS_TOLERANCE_KIB {
        v.push(format!(
            "RSS grew {} KiB after frame {warmup} (trend {} KiB, {} KiB with its largest step forgiven, tolerance {RSS_TOLERANCE_KIB} KiB)",
            r.rss_growth_kib(warmup),
            r.rss_trend_kib(warmup),
            r.rss_leak_kib(warmup)
        ));
    }
    let heap = r.heap_trend_kib(warmup);
    if heap > RSS_TOLERANCE_KIB {
        v.push(format!("the Rust live heap grew: trend {heap} KiB after frame {warmup} (tolerance {RSS_TOLERANCE_KIB} KiB)"));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The warm-up these synthetic runs were written for (their samples start at frame 100).
    const WARMUP: u32 = 100;

    fn report(samples: &[(u32, u64, u64)]) -> SoakReport {
        let samples = samples.iter().map(|&(frame, rss_kib, gpu_allocated)| MemorySample { frame, rss_kib, gpu_allocated, ..Default::default() }).collect();
        SoakReport { samples, ..Default::default() }
    }

    #[test]
    fn verdict_flags_each_failure() {
        let flat = report(&[(50, 900_000, 5), (100, 100_000, 10), (200, 100_500, 10), (300, 100_100, 10)]);
        assert!(verdict(&flat, WARMUP).is_empty(), "{:?}", verdict(&flat, WARMUP));
        // Warm-up growth before frame 100 is allowed; any GPU growth after it is not, even if it
        // comes back down by the last sample.
        let gpu = report(&[(100, 100_000, 10), (200, 100_000, 11), (300, 100_000, 10)]);
        assert!(verdict(&gpu, WARMUP).iter().any(|m| m.contains("GPU allocator grew 1 bytes")), "{:?}", verdict(&gpu, WARMUP));
        let rss = report(&[(100, 100_000, 10), (300, 100_000 + RSS_TOLERANCE_KIB as u64 + 1, 10)]);
        assert!(verdict(&rss, WARMUP).iter().any(|m| m.contains("RSS grew")));
        // A steady 64 KiB per frame over 200 frames (12.5 MiB) fails; one 10 MiB step at the
        // last sample of an otherwise flat run (a malloc arena growing) does not.
        let steady: Vec<(u32, u64, u64)> = (0..9).map(|i| (100 + 25 * i, 100_000 + 64 * 25 * i as u64, 10)).collect();
        assert!(verdict(&report(&steady), WARMUP).iter().any(|m| m.contains("RSS grew")), "{:?}", report(&steady).rss_trend_kib(WARMUP));
        let mut step: Vec<(u32, u64, u64)> = (0..9).map(|i| (100 + 25 * i, 100_000 + (i % 2) as u64 * 300, 10)).collect();
        step[8].1 += 10_240;
        assert!(verdict(&report(&step), WARMUP).is_empty(), "trend {}", report(&step).rss_trend_kib(WARMUP));
        // A CI run's RSS (KiB, every 25 frames from 100): one 42 MiB step, then flat. Passes.
        let ci = [494_468u64, 494_484, 536_584, 538_876, 534_832, 536_340, 539_952, 540_464, 539_000];
        let ci: Vec<(u32, u64, u64)> = ci.iter().enumerate().map(|(i, &r)| (100 + 25 * i as u32, r, 10)).collect();
        assert!(report(&ci).rss_trend_kib(WARMUP) > RSS_TOLERANCE_KIB, "the step moves the trend");
        assert!(verdict(&report(&ci), WARMUP).is_empty(), "{:?}", verdict(&report(&ci), WARMUP));
        // A steady leak that also steps: still fails.
        let mut leak_steps = steady.clone();
        for p in &mut leak_steps[3..] {
            p.1 += 40_000;
        }
        assert!(verdict(&report(&leak_steps), WARMUP).iter().any(|m| m.contains("RSS grew")));
        let mut leaks = flat.clone();
        (leaks.leaked_allocations, leaks.leaked_objects, leaks.validation_errors) = (1, 2, 3);
        let v = verdict(&leaks, WARMUP);
        assert_eq!(v.len(), 3, "{v:?}");
    }

    #[test]
    fn verdict_judges_the_live_heap_trend() {
        let heap = |live: &[u64]| {
            let samples = live.iter().enumerate().map(|(i, &k)| MemorySample { frame: 100 + 25 * i as u32, rss_kib: 100_000, heap_live_kib: k, rust_live_kib: k, ..Default::default() }).collect();
            SoakReport { samples, ..Default::default() }
        };
        // Swinging by ±70 MiB around a level (as glibc's malloc_stats measured it): passes.
        let swing = heap(&[400_000, 470_000, 330_000, 420_000, 400_000, 470_000, 330_000, 420_000, 400_000]);
        assert!(verdict(&swing, WARMUP).is_empty(), "{:?} trend {}", verdict(&swing, WARMUP), swing.heap_trend_kib(WARMUP));
        // 8 KiB a frame under the same swing (1.6 MiB per sample, 12.5 MiB in all): fails.
        let live: Vec<u64> = [400_000u64, 470_000, 330_000, 420_000, 400_000, 470_000, 330_000, 420_000, 400_000].iter().enumerate().map(|(i, &k)| k + 1_600 * i as u64).collect();
        let leak = heap(&live);
        assert!(verdict(&leak, WARMUP).iter().any(|m| m.contains("live heap grew")), "trend {}", leak.heap_trend_kib(WARMUP));
        assert!(leak.has_heap_counts() && !report(&[(100, 1, 1)]).has_heap_counts());
    }

    #[test]
    fn orbit_stays_bounded_and_moves() {
        let (a, _) = orbit(0, 10.0);
        let (b, _) = orbit(1, 10.0);
        let step = (b - a).length();
        assert!(step > 0.9 && step < 1.1, "{step}");
        assert!((0..2000).all(|i| (orbit(i, 10.0).0.length() - (16f64.powi(2) + 100.0).sqrt()).abs() < 1e-9));
        assert!((orbit(ORBIT_FRAMES, 10.0).0 - a).length() < 1e-9, "one turn per ORBIT_FRAMES");
    }
}
