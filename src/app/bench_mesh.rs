//! `voxen bench mesh`: the chunk meshers per input (62³ chunks: a sphere, a sine terrain, a
//! generated terrain chunk with caves, 50 % noise) as median wall times of repeated runs on one
//! thread, with their quad / triangle counts; then chunks/s over a whole terrain window (the
//! `terrain` scene's 8x2x8 chunks of 32) with rayon across chunks on 1 and 2 threads, meshing
//! the stored `MaskedChunk`s (what an edit re-mesh costs) and generating + meshing (what the
//! meshed terrain's workers do). block-mesh-rs and fast-surface-nets are dev-dependencies, so
//! they are compared in the same run by the criterion bench (`cargo bench --bench voxel_bench
//! -- binary_62`), not here.
#![deny(unsafe_code)]
use crate::scene::TerrainSource;
use crate::voxel::chunk_store::generate_masked;
use crate::voxel::mesh::binary::{binary_quads, MaskedChunk, QuadOptions};
use crate::voxel::mesh::greedy::greedy_quads;
use crate::voxel::mesh::{cubes, surface_nets, PaddedChunk};
use crate::voxel::terrain::{TerrainGenerator, TerrainParams};
use rayon::prelude::*;
use std::time::Instant;

/// The test inputs (side `n`, padded to n + 2).
pub fn inputs(n: u32) -> Vec<(&'static str, PaddedChunk)> {
    let mut out = Vec::new();
    let m = (n + 2) as f32 * 0.5;
    let r = n as f32 * 0.4;
    let fill = |f: &dyn Fn(u32, u32, u32) -> u32| {
        let mut c = PaddedChunk::new([n; 3]);
        let d = c.padded_dims();
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    let i = c.index([x, y, z]);
                    c.keys[i] = f(x, y, z);
                }
            }
        }
        c
    };
    out.push(("sphere", fill(&|x, y, z| {
        let p = [x as f32 + 0.5 - m, y as f32 + 0.5 - m, z as f32 + 0.5 - m];
        if p[0] * p[0] + p[1] * p[1] + p[2] * p[2] < r * r { 0xff80_8080 } else { 0 }
    })));
    out.push(("sine terrain", fill(&|x, y, z| {
        let h = n as f32 * 0.5 + n as f32 * 0.2 * ((x as f32 * 0.21).sin() + (y as f32 * 0.17).cos());
        let zf = z as f32;
        if zf < h { if zf + 2.0 < h { 0xff30_6090 } else { 0xff20_c040 } } else { 0 }
    })));
    let gen = TerrainGenerator::new(TerrainParams { chunk_size: n, ..Default::default() });
    out.push(("generated terrain", gen.generate([0, 0, 0])));
    out.push(("50% noise", fill(&|x, y, z| {
        let mut h = (x as u64 * 73_856_093) ^ (y as u64 * 19_349_663) ^ (z as u64 * 83_492_791) ^ 0x9E37_79B9_7F4A_7C15;
        h ^= h >> 33;
        h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
        h ^= h >> 33;
        if h & 1 == 0 { 1 + ((h >> 8) % 4) as u32 } else { 0 }
    })));
    out
}

/// A mesher run: name, the run (returns its output count), the output's unit.
type Row<'a> = (&'static str, Box<dyn FnMut() -> usize + 'a>, &'static str);

/// Median seconds of `f` over repeated runs (at least 5, about `budget` seconds in all).
fn median_s(budget: f64, mut f: impl FnMut() -> usize) -> (f64, usize) {
    let mut times = Vec::new();
    let t0 = Instant::now();
    let mut count = 0;
    while times.len() < 5 || (t0.elapsed().as_secs_f64() < budget && times.len() < 1000) {
        let t = Instant::now();
        count = f();
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(|a, b| a.total_cmp(b));
    (times[times.len() / 2], count)
}

fn per_thread_rate(threads: usize, f: impl Fn() -> usize + Sync + Send) -> anyhow::Result<(f64, usize)> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    Ok(pool.install(|| median_s(2.0, &f)))
}

pub fn run() -> anyhow::Result<()> {
    println!("meshers, 62³ chunks, one thread (median wall time of repeated runs)");
    println!("{:<18} {:<22} {:>12} {:>10}", "input", "mesher", "time", "output");
    for (name, padded) in inputs(62) {
        let masked = MaskedChunk::from_padded(&padded).ok_or_else(|| anyhow::anyhow!("62³ input does not fit a masked chunk"))?;
        let mut q = Vec::new();
        let rows: Vec<Row> = vec![
            ("binary_quads", Box::new(|| { q.clear(); binary_quads(&masked, QuadOptions::default(), &mut q); q.len() }), "quads"),
            ("binary_quads + AO", Box::new(|| { let mut v = Vec::new(); binary_quads(&masked, QuadOptions { ao: true, merge: true }, &mut v); v.len() }), "quads"),
            ("greedy_quads", Box::new(|| { let mut v = Vec::new(); greedy_quads(&padded, &mut v); v.len() }), "quads"),
            ("unit quads + AO", Box::new(|| { let mut v = Vec::new(); binary_quads(&masked, QuadOptions { ao: true, merge: false }, &mut v); v.len() }), "quads"),
            ("cubes + AO (mesh)", Box::new(|| cubes::mesh_cubes(&padded).triangle_count()), "triangles"),
            ("surface nets", Box::new(|| surface_nets::mesh_occupancy(&padded).triangle_count()), "triangles"),
        ];
        for (mesher, mut f, unit) in rows {
            let (s, n) = median_s(0.5, &mut f);
            println!("{name:<18} {mesher:<22} {:>9.1} µs {n:>10} {unit}", s * 1e6);
        }
    }
    let src = TerrainSource::default();
    let gen = TerrainGenerator::new(src.params.clone());
    let keys = src.window_chunks(src.window_min(glam::DVec3::ZERO));
    let chunks: Vec<MaskedChunk> = keys.iter().filter_map(|&k| generate_masked(&gen, k)).collect();
    println!("whole terrain: {} chunks of {}³ (the terrain scene's window), rayon across chunks", chunks.len(), src.chunk_size());
    println!("{:<34} {:>8} {:>12} {:>10}", "work", "threads", "chunks/s", "quads");
    for threads in [1usize, 2] {
        let (s, quads) = per_thread_rate(threads, || chunks.par_iter().map(|c| { let mut v = Vec::new(); binary_quads(c, QuadOptions::default(), &mut v); v.len() }).sum())?;
        println!("{:<34} {threads:>8} {:>12.0} {quads:>10}", "mesh stored chunks (binary_quads)", chunks.len() as f64 / s);
        let (s, quads) = per_thread_rate(threads, || keys.par_iter().filter_map(|&k| generate_masked(&gen, k)).map(|c| { let mut v = Vec::new(); binary_quads(&c, QuadOptions::default(), &mut v); v.len() }).sum())?;
        println!("{:<34} {threads:>8} {:>12.0} {quads:>10}", "generate + mesh", keys.len() as f64 / s);
    }
    Ok(())
}
