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
use voxen::voxel::mesh::cubes::{face_flags, mesh_cubes, visible_quads};
use voxen::voxel::mesh::greedy::greedy_quads;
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
    let Ok(input) = load_model(&a.join("sponza_dabrovic_obj/sponza.obj")) else { return };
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
    let Ok(input) = load_model(&a.join("sponza_dabrovic_obj/sponza.obj")) else { return };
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

criterion_group!(benches, bench_voxelize, bench_greedy, bench_surface_nets, bench_dda);
criterion_main!(benches);
