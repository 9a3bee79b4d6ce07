//! Voxel benchmarks with peers side by side (block-mesh-rs, fast-surface-nets).
//! Run: `cargo bench --bench voxel_bench -- --warm-up-time 1 --measurement-time 3`
//! Counts (voxels, bytes, quads) are printed once per input to stderr.
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;

#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
use voxen::voxel::dda::{raycast_bricks, Ray};
use voxen::voxel::input::load_model;
use voxen::voxel::mesh::binary::{binary_quads, MaskedChunk, QuadOptions};
use voxen::voxel::mesh::cubes::{face_flags, mesh_cubes, mesh_cubes_reference, visible_quads};
use voxen::voxel::mesh::greedy::greedy_quads;
use voxen::voxel::mesh::marching_cubes::{marching_cubes, MarchingCubesBuffer};
use voxen::voxel::mesh::surface_nets::{surface_nets, SurfaceNetsBuffer};
use voxen::voxel::mesh::PaddedChunk;
use voxen::voxel::terrain::{TerrainGenerator, TerrainParams};
use voxen::voxel::voxelize::{voxelize, Resolution, VoxelizeOptions};
use voxen::voxel::VoxelRead;

fn chunks(n: u32) -> Vec<(&'static str, PaddedChunk)> {
    let gen = TerrainGenerator::new(TerrainParams { chunk_size: n, base_height: n as f64 * 0.5, amplitude: n as f64 * 0.3, frequency: 0.03, ..Default::default() });
    vec![("terrain", gen.generate([0, 0, 0])), ("noise", chunk("noise", n)), ("sphere", chunk("sphere", n))]
}

fn bench_voxelize(c: &mut Criterion) {
    let Some(a) = assets() else { return };
    let input = load_model(&a.join("sponza_dabrovic_obj/sponza.obj")).expect("Sponza OBJ for the benchmark");
    let mut g = c.benchmark_group("voxelize_sponza");
    g.sample_size(10);
    for n in [64u32, 256, 1024] {
        let opts = VoxelizeOptions { resolution: Resolution::Cube(n), ..Default::default() };
        if let Ok(v) = voxelize(&input, &opts) {
            eprintln!(
                "voxelize sponza {n}: voxels {} bricks {} bytes {} ({:.1} B/voxel)",
                v.voxels.count(),
                v.voxels.brick_count(),
                v.voxels.memory_bytes(),
                v.voxels.bytes_per_voxel()
            );
        }
        g.bench_with_input(BenchmarkId::from_parameter(n), &opts, |b, o| b.iter(|| black_box(voxelize(&input, o).map(|v| v.voxels.count()).ok())));
    }
    g.finish();
}

fn bench_greedy(c: &mut Criterion) {
    let mut g = c.benchmark_group("greedy");
    for n in [32u32, 64] {
        for (kind, ch) in chunks(n) {
            let bv = peers::to_bv(&ch.keys);
            let pd = ch.padded_dims();
            let mut q = Vec::new();
            greedy_quads(&ch, &mut q);
            let mut buf = block_mesh::GreedyQuadsBuffer::new(0);
            let theirs = peers::block_mesh_greedy(&bv, pd, &mut buf);
            let mut ub = block_mesh::UnitQuadBuffer::new();
            let faces = peers::block_mesh_visible(&bv, pd, &mut ub);
            eprintln!("greedy {kind} {n}: voxen quads {} block-mesh greedy quads {} visible faces {}", q.len(), theirs, faces);
            g.bench_function(format!("voxen/{kind}/{n}"), |b| {
                b.iter(|| {
                    q.clear();
                    greedy_quads(black_box(&ch), &mut q);
                    q.len()
                })
            });
            g.bench_function(format!("block_mesh/{kind}/{n}"), |b| b.iter(|| peers::block_mesh_greedy(black_box(&bv), pd, &mut buf)));
            g.bench_function(format!("voxen_visible/{kind}/{n}"), |b| {
                b.iter(|| {
                    q.clear();
                    visible_quads(black_box(&ch), &mut q);
                    q.len()
                })
            });
            g.bench_function(format!("voxen_face_flags/{kind}/{n}"), |b| b.iter(|| face_flags(black_box(&ch)).len()));
            g.bench_function(format!("voxen_cubes_ao_mesh/{kind}/{n}"), |b| b.iter(|| mesh_cubes(black_box(&ch)).indices.len()));
            g.bench_function(format!("block_mesh_visible/{kind}/{n}"), |b| b.iter(|| peers::block_mesh_visible(black_box(&bv), pd, &mut ub)));
        }
    }
    g.finish();
}

fn bench_surface_nets(c: &mut Criterion) {
    let mut g = c.benchmark_group("surface_nets");
    for n in [32u32, 64] {
        let sdf = sphere_sdf(n);
        let mut ours = SurfaceNetsBuffer::default();
        let mut theirs = fast_surface_nets::SurfaceNetsBuffer::default();
        let mut mc = MarchingCubesBuffer::default();
        g.bench_function(format!("voxen_marching_cubes/sphere/{n}"), |b| {
            b.iter(|| {
                marching_cubes(black_box(&sdf), [n; 3], &mut mc);
                mc.indices.len()
            })
        });
        g.bench_function(format!("voxen/sphere/{n}"), |b| {
            b.iter(|| {
                surface_nets(black_box(&sdf), [n; 3], &mut ours);
                ours.indices.len()
            })
        });
        g.bench_function(format!("fast_surface_nets/sphere/{n}"), |b| {
            b.iter(|| {
                peers::fsn(black_box(&sdf), n, &mut theirs);
                theirs.indices.len()
            })
        });
    }
    g.finish();
}

fn bench_dda(c: &mut Criterion) {
    let Some(a) = assets() else { return };
    let input = load_model(&a.join("sponza_dabrovic_obj/sponza.obj")).expect("Sponza OBJ for the benchmark");
    let Ok(v) = voxelize(&input, &VoxelizeOptions { resolution: Resolution::Cube(256), ..Default::default() }) else { return };
    let d = v.voxels.dims();
    let mut rng = Rng(42);
    let rays: Vec<Ray> = (0..10_000)
        .map(|_| {
            let o = [0, 1, 2].map(|k| rng.range(0.0, d[k] as f32));
            let dir = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
            let l = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt().max(1e-6);
            Ray { origin: o, dir: dir.map(|c| c / l) }
        })
        .collect();
    let mut g = c.benchmark_group("dda_sponza_256");
    g.throughput(Throughput::Elements(rays.len() as u64));
    g.bench_function("raycast_bricks", |b| b.iter(|| rays.iter().filter(|r| raycast_bricks(&v.voxels, r, 0.0, 1e9).is_some()).count()));
    g.finish();
}

/// Issue 15 item 1/2: binary greedy meshing on 62³ masked chunks, today's greedy and
/// block-mesh-rs in the same run. `cargo bench --bench voxel_bench -- binary_62`
fn bench_binary(c: &mut Criterion) {
    let mut g = c.benchmark_group("binary_62");
    let mut inputs = chunks(62);
    inputs.push(("terrain_sine", chunk("terrain", 62)));
    for (kind, ch) in inputs {
        let Some(m) = MaskedChunk::from_padded(&ch) else { continue };
        let bv = peers::to_bv(&ch.keys);
        let pd = ch.padded_dims();
        let ao = QuadOptions { ao: true, merge: true };
        let mut q = Vec::new();
        binary_quads(&m, QuadOptions::default(), &mut q);
        let plain = q.len();
        q.clear();
        binary_quads(&m, ao, &mut q);
        let with_ao = q.len();
        q.clear();
        greedy_quads(&ch, &mut q);
        let today = q.len();
        let mut buf = block_mesh::GreedyQuadsBuffer::new(0);
        let theirs = peers::block_mesh_greedy(&bv, pd, &mut buf);
        eprintln!("binary_62 {kind}: binary quads {plain}, with AO {with_ao}, greedy_quads {today}, block-mesh {theirs}");
        g.bench_function(format!("voxen_binary/{kind}"), |b| {
            b.iter(|| {
                q.clear();
                binary_quads(black_box(&m), QuadOptions::default(), &mut q);
                q.len()
            })
        });
        g.bench_function(format!("voxen_binary_ao/{kind}"), |b| {
            b.iter(|| {
                q.clear();
                binary_quads(black_box(&m), ao, &mut q);
                q.len()
            })
        });
        g.bench_function(format!("voxen_greedy_quads/{kind}"), |b| {
            b.iter(|| {
                q.clear();
                greedy_quads(black_box(&ch), &mut q);
                q.len()
            })
        });
        g.bench_function(format!("block_mesh/{kind}"), |b| b.iter(|| peers::block_mesh_greedy(black_box(&bv), pd, &mut buf)));
    }
    g.finish();
}

/// Cubes with AO on a 64³ noise chunk: the bit-row mesher against the per-voxel reference.
/// `cargo bench --bench voxel_bench -- cubes_ao_64`
fn bench_cubes_ao(c: &mut Criterion) {
    let mut g = c.benchmark_group("cubes_ao_64");
    g.sample_size(20);
    let ch = chunk("noise", 64);
    let m = mesh_cubes(&ch);
    eprintln!("cubes_ao_64 noise: {} triangles, {} vertices", m.triangle_count(), m.vertices.len());
    g.bench_function("voxen_cubes_ao/noise", |b| b.iter(|| mesh_cubes(black_box(&ch)).indices.len()));
    g.bench_function("voxen_cubes_ao_reference/noise", |b| b.iter(|| mesh_cubes_reference(black_box(&ch)).indices.len()));
    let mut ub = block_mesh::UnitQuadBuffer::new();
    let bv = peers::to_bv(&ch.keys);
    g.bench_function("block_mesh_visible/noise", |b| b.iter(|| peers::block_mesh_visible(black_box(&bv), ch.padded_dims(), &mut ub)));
    g.finish();
}

/// A whole terrain (8 × 8 × 2 chunks of 62³) meshed with rayon across chunks on 1 and 2
/// threads; throughput is chunks/s. `cargo bench --bench voxel_bench -- terrain_chunks`
fn bench_terrain_chunks(c: &mut Criterion) {
    use rayon::prelude::*;
    let gen = TerrainGenerator::new(TerrainParams { chunk_size: 62, base_height: 62.0, amplitude: 30.0, ..Default::default() });
    let coords: Vec<[i32; 3]> = (0..2).flat_map(|z| (0..8).flat_map(move |y| (0..8).map(move |x| [x, y, z]))).collect();
    let padded: Vec<PaddedChunk> = coords.par_iter().map(|&c| gen.generate(c)).collect();
    let masked: Vec<MaskedChunk> = padded.iter().filter_map(MaskedChunk::from_padded).collect();
    let quads = |m: &MaskedChunk, o: QuadOptions| {
        let mut q = Vec::new();
        binary_quads(m, o, &mut q);
        q.len()
    };
    let total: usize = masked.iter().map(|m| quads(m, QuadOptions::default())).sum();
    eprintln!("terrain_chunks: {} chunks, {total} quads", masked.len());
    let mut g = c.benchmark_group("terrain_chunks");
    g.sample_size(10);
    g.throughput(Throughput::Elements(masked.len() as u64));
    for threads in [1usize, 2] {
        let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(threads).build() else { continue };
        g.bench_function(format!("voxen_binary/t{threads}"), |b| {
            b.iter(|| pool.install(|| masked.par_iter().map(|m| quads(m, QuadOptions::default())).sum::<usize>()))
        });
        g.bench_function(format!("voxen_binary_ao/t{threads}"), |b| {
            b.iter(|| pool.install(|| masked.par_iter().map(|m| quads(m, QuadOptions { ao: true, merge: true })).sum::<usize>()))
        });
        g.bench_function(format!("voxen_greedy_quads/t{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    padded
                        .par_iter()
                        .map(|p| {
                            let mut q = Vec::new();
                            greedy_quads(p, &mut q);
                            q.len()
                        })
                        .sum::<usize>()
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_voxelize, bench_greedy, bench_binary, bench_cubes_ao, bench_terrain_chunks, bench_surface_nets, bench_dda);
criterion_main!(benches);
