//! The CI part of `voxen bench soak`: 500 frames at 160x90 (three orbits of warm-up, two judged) with every effect on (ultra, PBR,
//! cascades, 64 lights, a volume, GPU voxelization refreshing, streamed terrain orbiting) under
//! validation + synchronization validation: no validation message, no GPU memory growth after
//! warm-up, RSS and the live heap within the tolerance, nothing alive after the renderer and the
//! device are gone.
mod common;
use voxen::app::bench_soak::{soak, verdict, WARMUP};

#[test]
fn soak_500_frames_everything_on() {
    // Same gate as every GPU test (a missing device fails naming the apt packages); the soak
    // makes a device of its own so that it can destroy it and count what is left.
    let Some(gpu) = common::gpu() else { return };
    drop(gpu);
    let frames = WARMUP + 2 * voxen::app::bench_soak::ORBIT_FRAMES;
    // A sample every 10 frames: 21 samples after the warm-up for the trends.
    let r = soak(frames, (160, 90), 10, |_| {}).expect("soak runs");
    for s in &r.samples {
        eprintln!("frame {:>4}: RSS {} KiB, live heap {} KiB ({} KiB Rust), GPU {} B in {} allocations", s.frame, s.rss_kib, s.heap_live_kib, s.rust_live_kib, s.gpu_allocated, s.gpu_allocations);
    }
    eprintln!("{} s, terrain {} shifts / {} chunks, {} GPU voxelizations", r.seconds, r.terrain_shifts, r.chunks_uploaded, r.gpu_voxelizations);
    // The soak really exercised what it claims to.
    assert!(r.terrain_shifts >= 2, "the terrain window shifted only {} times", r.terrain_shifts);
    assert!(r.gpu_voxelizations >= frames as u64, "GPU voxelization ran {} times in {frames} frames", r.gpu_voxelizations);
    assert_eq!(r.samples.last().map(|s| s.frame), Some(frames));
    eprintln!("Rust live heap trend after frame {WARMUP}: {} KiB (the process's: {} KiB)", r.heap_trend_kib(WARMUP), r.process_heap_trend_kib(WARMUP));
    let v = verdict(&r, WARMUP);
    assert!(v.is_empty(), "soak: {}", v.join("; "));
}
