use std::time::{Duration, Instant};
use voxen::voxel::chunks::ChunkManager;
use voxen::voxel::mesh::{lattice_open_edges, Method};
use voxen::voxel::terrain::{TerrainGenerator, TerrainParams};

fn params(seed: u32) -> TerrainParams {
    TerrainParams { seed, chunk_size: 16, base_height: 8.0, amplitude: 6.0, ..Default::default() }
}

#[test]
fn terrain_is_deterministic_by_seed_and_has_caves() {
    let a = TerrainGenerator::new(params(7));
    let b = TerrainGenerator::new(params(7));
    let c = TerrainGenerator::new(params(8));
    assert_eq!(a.generate([0, 0, 0]), b.generate([0, 0, 0]));
    assert_ne!(a.generate([0, 0, 0]), c.generate([0, 0, 0]));
    // ground: the column below the height is mostly solid, above it air
    let h = a.height_at(5, 5);
    assert!(a.voxel([5, 5, (h + 1.0) as i64]).is_none());
    // caves: some voxels well below the ground are carved out
    let mut carved = 0;
    for x in 0..64 {
        for y in 0..64 {
            if a.voxel([x, y, -20]).is_none() {
                carved += 1;
            }
        }
    }
    assert!(carved > 0 && carved < 64 * 64 / 2, "{carved}");
    // neighbouring chunks agree on their shared border
    let c0 = a.generate([0, 0, 0]);
    let c1 = a.generate([1, 0, 0]);
    for z in 0..18 {
        for y in 0..18 {
            assert_eq!(c0.keys[c0.index([17, y, z])], c1.keys[c1.index([1, y, z])]);
        }
    }
}

#[test]
fn chunk_manager_requests_polls_and_evicts_without_blocking() {
    let mut m = ChunkManager::new(TerrainGenerator::new(params(3)), 2, Some(Method::Greedy)).expect("workers");
    let t = Instant::now();
    let queued = m.request_around([8.0, 8.0, 8.0], 1);
    assert_eq!(queued, 7);
    assert!(t.elapsed() < Duration::from_millis(200), "request must not block");
    assert_eq!(m.request_around([8.0, 8.0, 8.0], 1), 0, "no duplicates while pending");
    let deadline = Instant::now() + Duration::from_secs(30);
    while m.loaded_count() < 7 && Instant::now() < deadline {
        let _ = m.poll();
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(m.loaded_count(), 7);
    assert_eq!(m.pending_count(), 0);
    let surface = m.get([0, 0, 0]).expect("centre chunk");
    if let Some(mesh) = &surface.mesh {
        assert!(mesh.triangle_count() > 0);
        let _ = lattice_open_edges(mesh);
    }
    let gone = m.evict_far([8.0 + 16.0 * 5.0, 8.0, 8.0], 2);
    assert_eq!(gone.len(), 7);
    assert_eq!(m.loaded_count(), 0);
    // evicting while pending drops late results
    m.request_around([1000.0, 0.0, 0.0], 1);
    m.evict_far([-1000.0, 0.0, 0.0], 0);
    std::thread::sleep(Duration::from_millis(200));
    assert!(m.poll().is_empty());
}
