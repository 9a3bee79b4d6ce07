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
    lod_build(&src, &gen)?;
    edits(&src, &keys, chunks)
}

/// The LOD rings of `voxen view terrain --mode meshed` (3 levels, 4096 voxels): each ring's
/// chunks generated and meshed with skirts, as the mesh workers do, on 1 and 2 threads.
fn lod_build(src: &TerrainSource, gen: &TerrainGenerator) -> anyhow::Result<()> {
    use crate::render::terrain_lod::LodRings;
    use crate::voxel::chunk_store::generate_masked_level;
    let lod = TerrainSource { lod: crate::scene::terrain_source::TerrainLod { levels: 3, ..Default::default() }, ..src.clone() };
    let rings = LodRings::new(&lod, glam::DVec3::ZERO);
    println!("LOD build: {} rings, {} chunks in all (generate + skirts + binary_quads), rayon across chunks", rings.levels(), rings.slots());
    println!("{:<34} {:>8} {:>12} {:>10} {:>10}", "ring", "threads", "chunks/s", "chunks", "quads");
    for threads in [1usize, 2] {
        let mut total = 0.0;
        for (l, r) in rings.rings.iter().enumerate() {
            let keys = r.chunks();
            let one = |k: &[i32; 3]| {
                generate_masked_level(gen, *k, l as u32).map(|mut c| {
                    c.clear_side_ring();
                    let mut v = Vec::new();
                    binary_quads(&c, QuadOptions::default(), &mut v);
                    v.len()
                })
            };
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
            let (s, quads) = pool.install(|| median_s(1.0, || keys.par_iter().filter_map(one).sum()));
            total += s;
            println!("{:<34} {threads:>8} {:>12.0} {:>10} {quads:>10}", format!("level {l} (cells of {} voxels)", 1 << l), keys.len() as f64 / s, keys.len());
        }
        println!("{:<34} {threads:>8} {:>12.0} {:>10} {:>10}", format!("all rings: {:.0} ms", total * 1e3), rings.slots() as f64 / total, rings.slots(), "");
    }
    Ok(())
}

/// Brush strokes on the stored window (what a click in the viewer costs on the CPU): the brush
/// applied to the `ChunkStore` (voxels and the neighbours' rings), then the touched chunks
/// re-meshed from their stored masks (the workers' job) on 1 and 2 threads; undone between runs.
/// Median of 21 runs per row; the stroke is centred on the ground at the window's centre, which
/// is a chunk corner (the worst case: up to 8 owners plus their neighbours).
fn edits(src: &TerrainSource, keys: &[[i32; 3]], chunks: Vec<MaskedChunk>) -> anyhow::Result<()> {
    use crate::voxel::chunk_store::{Brush, ChunkStore};
    use crate::voxel::edit::BrushShape;
    let cs = src.chunk_size();
    let mut store = ChunkStore::new(cs).ok_or_else(|| anyhow::anyhow!("chunk size {cs}"))?;
    for (&k, c) in keys.iter().zip(chunks) {
        store.insert(k, c);
    }
    let min = src.window_min(glam::DVec3::ZERO);
    let (x, y) = ((min[0] + src.window[0] as i32 / 2) as i64 * cs as i64, (min[1] + src.window[2] as i32 / 2) as i64 * cs as i64);
    let top = (0..(src.window[1] * cs) as i64).rev().find(|&z| store.voxel([x, y, z]) != 0).unwrap_or(0);
    let centre = [x as f64, y as f64, top as f64 + 0.5];
    println!("brush strokes on the stored window at voxel ({x}, {y}, {top}) (a chunk corner on the ground), median of 21 runs");
    println!("{:<24} {:>9} {:>8} {:>10} {:>16} {:>16} {:>12}", "stroke", "voxels", "chunks", "apply", "re-mesh 1 thr", "re-mesh 2 thr", "total 2 thr");
    let stone = u32::from_le_bytes(crate::voxel::terrain::STONE);
    let pools = [1usize, 2].map(|n| rayon::ThreadPoolBuilder::new().num_threads(n).build());
    let [Ok(p1), Ok(p2)] = pools else { anyhow::bail!("rayon pools") };
    for (name, shape, brush) in [
        ("sphere r 8, remove", BrushShape::Sphere, Brush::Remove),
        ("sphere r 8, add", BrushShape::Sphere, Brush::Add(stone)),
        ("box half 8, remove", BrushShape::Box, Brush::Remove),
        ("box half 8, add", BrushShape::Box, Brush::Add(stone)),
    ] {
        let (mut apply, mut m1, mut m2) = (Vec::new(), Vec::new(), Vec::new());
        let (mut voxels, mut touched_n) = (0, 0);
        for _ in 0..21 {
            let t0 = Instant::now();
            let (changes, touched) = store.apply_brush(shape, centre, 8.0, brush);
            apply.push(t0.elapsed().as_secs_f64());
            let list: Vec<&MaskedChunk> = touched.iter().filter_map(|&k| store.get(k)).collect();
            let mesh = || list.par_iter().map(|c| { let mut v = Vec::new(); binary_quads(c, QuadOptions::default(), &mut v); v.len() }).sum::<usize>();
            let t1 = Instant::now();
            p1.install(mesh);
            m1.push(t1.elapsed().as_secs_f64());
            let t2 = Instant::now();
            p2.install(mesh);
            m2.push(t2.elapsed().as_secs_f64());
            (voxels, touched_n) = (changes.len(), touched.len());
            store.apply(changes.iter().rev().map(|&(p, old, _)| (p, old)));
        }
        let med = |v: &mut Vec<f64>| {
            v.sort_by(|a, b| a.total_cmp(b));
            v[v.len() / 2] * 1e3
        };
        let (a, r1, r2) = (med(&mut apply), med(&mut m1), med(&mut m2));
        println!("{name:<24} {voxels:>9} {touched_n:>8} {a:>7.2} ms {r1:>13.2} ms {r2:>13.2} ms {:>9.2} ms", a + r2);
    }
    Ok(())
}
