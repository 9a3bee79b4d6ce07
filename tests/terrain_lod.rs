//! Chunk LOD of the meshed terrain (`TerrainSource::lod`, `render::terrain_lod`): every ring
//! streams in, the table marks exactly the LOD cut drawn (each entry with its level), the
//! GPU-culled arguments of coarse chunks equal the CPU cull, moving back and forth by less
//! than the hysteresis changes nothing, and the skirts hide the seams between levels: with
//! them no pixel of a view over the seams lets the background through, without them some do.
//! Everything under validation + synchronization validation.
mod common;
use common::terrain::{terrain_scene_with, until_terrain_complete};
use glam::DVec3;
use std::collections::HashSet;
use voxen::render::headless::Headless;
use voxen::render::passes::terrain_cull::{cull_chunk, cull_push};
use voxen::scene::terrain_source::TerrainLod;
use voxen::scene::TerrainSource;
use voxen::settings::RenderSettings;
use voxen::voxel::terrain::TerrainParams;

const W: u32 = 160;
const H: u32 = 90;

/// 4x2x4 chunks of 16 voxels, two coarser levels (32 and 64 voxels a chunk) out to 256 voxels.
fn lod_terrain(skirts: bool) -> TerrainSource {
    let params = TerrainParams { chunk_size: 16, base_height: 12.0, amplitude: 8.0, frequency: 0.03, ..Default::default() };
    let lod = TerrainLod { levels: 2, view_distance: 256, skirts, tint: false };
    TerrainSource { params, window: [4, 2, 4], voxel_size: 0.25, threads: 2, meshed: true, budget_bytes: 256 << 10, lod, ..Default::default() }
}

const EYE: DVec3 = DVec3::new(8.0, 6.0, -8.0);
/// Down 45 degrees towards +x: the window's +x seam (16 m) and both side seams are in view,
/// and every pixel sees the ground.
const LOOK: DVec3 = DVec3::new(1.0, -1.0, -0.1);

#[test]
fn every_ring_streams_the_table_draws_the_lod_cut_and_gpu_cull_equals_cpu_cull() {
    let Some(gpu) = common::gpu() else { return };
    let src = lod_terrain(true);
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    let scene = terrain_scene_with(src.clone(), EYE, LOOK);
    h.renderer.set_scene(&scene, &s).expect("upload");
    until_terrain_complete(&mut h, &scene, &s);
    let t = h.renderer.terrain_mesh().expect("meshed terrain");
    let rings = t.rings().clone();
    assert_eq!(rings.levels(), 3);
    // 32 window chunks, 8x8 level-1 and 12x12 level-2 chunks (2 * ceil(256 / 64) + 4)
    assert_eq!(rings.rings.iter().map(|r| r.slots()).collect::<Vec<_>>(), vec![32, 64, 144]);
    assert_eq!(t.resident_count(), 240);
    let drawn = t.drawn().clone();
    for l in 0..3u8 {
        assert!(drawn.iter().any(|k| k.0 == l), "level {l} is drawn");
    }
    // the table marks exactly the drawn chunks that hold quads, each with its level and origin
    let table = t.read_back_table(h.renderer.gpu()).expect("table");
    let mut marked = HashSet::new();
    for k in rings.all() {
        let e = table[rings.slot(k) as usize];
        let side = rings.side(k.0);
        assert_eq!((e.counts[7], [e.min[0], e.min[1], e.min[2]]), (k.0 as u32, k.1.map(|v| v * side)), "{k:?}");
        if e.min[3] != 0 {
            marked.insert(k);
        }
    }
    assert!(marked.is_subset(&drawn), "a chunk outside the cut is drawn");
    let empty_drawn = drawn.difference(&marked).filter(|k| { let e = table[rings.slot(**k) as usize]; e.counts[1..7].iter().any(|&c| c > 0) }).count();
    assert_eq!(empty_drawn, 0, "every drawn chunk with quads is marked");
    // the GPU cull of this frame equals the CPU cull, coarse chunks included
    let args = t.read_back_indirect(h.renderer.gpu()).expect("indirect");
    let data = voxen::render::extract::extract(&scene, W, H, &s, 0, 0.0);
    let vp = glam::Mat4::from_cols_array_2d(&data.constants.view_proj);
    let push = cull_push(&vp, t.source.terrain_point(EYE), t.source.voxel_size, t.source.chunk_size(), t.slots(), true);
    let mut coarse_drawn = 0;
    for (slot, e) in table.iter().enumerate() {
        let (cpu, closest) = cull_chunk(&push, slot as u32, e);
        if closest < 1e-3 {
            continue;
        }
        assert_eq!(&args[slot * 6..slot * 6 + 6], &cpu[..], "slot {slot} ({e:?})");
        coarse_drawn += (e.counts[7] > 0 && cpu.iter().any(|c| c[1] == 1)) as u32;
    }
    assert!(coarse_drawn > 0, "coarse chunks are in view and drawn");
    // back and forth by less than the hysteresis (window: 1 chunk = 4 m; rings: 1 chunk):
    // nothing streams, the cut stays
    let before = (t.stats.chunks_meshed, t.stats.shifts);
    for dx in [3.0, -3.0, 2.0, -2.5, 0.0] {
        let scene = terrain_scene_with(src.clone(), EYE + DVec3::new(dx, 0.0, 0.0), LOOK);
        h.render(&scene, &s, 2).expect("render");
    }
    let t = h.renderer.terrain_mesh().expect("meshed terrain");
    assert_eq!((t.stats.chunks_meshed, t.stats.shifts), before, "the rings moved");
    assert_eq!(t.drawn(), &drawn);
    // flying 3 chunks east moves the window: the cut follows, still without overlap, and
    // every chunk of every ring streams again
    let far = EYE + DVec3::new(12.0, 0.0, 0.0);
    let scene = terrain_scene_with(src.clone(), far, LOOK);
    until_terrain_complete(&mut h, &scene, &s);
    let t = h.renderer.terrain_mesh().expect("meshed terrain");
    assert!(t.stats.shifts > before.1);
    assert_ne!(t.drawn(), &drawn);
    assert!(t.drawn().contains(&(0, [5, 2, 0])), "the eye's chunk is a level-0 chunk");
    common::assert_clean(&gpu);
}

/// Views over the seams between the window (level 0) and level 1 where every pixel sees the
/// ground: towards +x, +z (down 39 degrees) and -x (from 3 chunks east), and the first one.
const SEAM_VIEWS: [(DVec3, DVec3); 4] = [
    (EYE, LOOK),
    (DVec3::new(8.0, 5.0, -8.0), DVec3::new(1.0, -0.8, 0.0)),
    (DVec3::new(8.0, 5.0, -8.0), DVec3::new(0.0, -0.8, 1.0)),
    (DVec3::new(20.0, 8.0, -8.0), DVec3::new(-1.0, -0.7, 0.0)),
];

/// Pixels where nothing was drawn (depth 0: the background shows), over the seam views.
fn holes(h: &mut Headless, src: TerrainSource) -> usize {
    let s = RenderSettings::default();
    let mut n = 0;
    for (eye, look) in SEAM_VIEWS {
        let scene = terrain_scene_with(src.clone(), eye, look);
        h.renderer.set_scene(&scene, &s).expect("upload");
        until_terrain_complete(h, &scene, &s);
        let (_, depth) = h.render_with_depth(&scene, &s, 1).expect("render");
        n += depth.iter().filter(|&&d| d == 0.0).count();
    }
    n
}

#[test]
fn skirts_hide_the_seams_between_lod_levels() {
    let Some(gpu) = common::gpu() else { return };
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    let with = holes(&mut h, lod_terrain(true));
    let without = holes(&mut h, lod_terrain(false));
    eprintln!("background pixels over the seams: {with} with skirts, {without} without");
    assert!(without >= 10, "without skirts the seams must show (else these views test nothing): {without} pixels");
    assert_eq!(with, 0, "the skirts leave cracks");
    common::assert_clean(&gpu);
}

/// Face counts (the six per-direction quad counts) of chunk `k`'s table entry.
fn counts(h: &Headless, k: voxen::render::terrain_lod::LodKey) -> [u32; 6] {
    let t = h.renderer.terrain_mesh().expect("meshed terrain");
    let e = t.read_back_table(h.renderer.gpu()).expect("table")[t.rings().slot(k) as usize];
    assert_eq!(e.counts[7], k.0 as u32);
    e.counts[1..7].try_into().unwrap()
}

#[test]
fn edits_show_in_the_coarse_chunks_above_them_and_undo_restores_them() {
    use voxen::voxel::chunk_store::Brush;
    use voxen::voxel::edit::BrushShape;
    let Some(gpu) = common::gpu() else { return };
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    let scene = terrain_scene_with(lod_terrain(true), EYE, LOOK);
    h.renderer.set_scene(&scene, &s).expect("upload");
    until_terrain_complete(&mut h, &scene, &s);
    // a 13-voxel box removed at the surface of column (40, 40): chunk (2, 2), under the level-1
    // chunk (1, 1, 0) and the level-2 chunk (0, 0, 0)
    let above = [(1u8, [1, 1, 0]), (2u8, [0, 0, 0])];
    let before = above.map(|k| counts(&h, k));
    let t = h.renderer.terrain_mesh_mut().expect("meshed terrain");
    let z = (0..32).rev().find(|&z| t.store.voxel([40, 40, z]) != 0).expect("ground");
    let touched = t.edit(BrushShape::Box, [40.5, 40.5, z as f64 + 0.5], 6.0, Brush::Remove);
    assert!(!touched.is_empty());
    assert_eq!(t.stats.coarse_remesh_requests, 2, "one coarse chunk above per level");
    until_terrain_complete(&mut h, &scene, &s);
    let after = above.map(|k| counts(&h, k));
    for i in 0..2 {
        assert_ne!(after[i], before[i], "the level-{} chunk shows the edit", above[i].0);
    }
    let t = h.renderer.terrain_mesh_mut().expect("meshed terrain");
    assert!(t.undo());
    until_terrain_complete(&mut h, &scene, &s);
    assert_eq!(above.map(|k| counts(&h, k)), before, "undo restores the coarse chunks");
    common::assert_clean(&gpu);
}

/// `quality::terrain_lod` (what `voxen bench lod` reports): against the same terrain at full
/// resolution out to the view distance, the window's own pixels are identical (the control: the
/// error is the LOD's), the coarse chunks lie where the full-resolution surface is (eye-distance
/// error and silhouette mismatch of a few percent at most: a coarse ring misplaced by one chunk
/// fails both), and the error of the coarse pixels is measured, not zero.
#[test]
fn lod_error_against_the_full_resolution_terrain_is_measured_and_bounded() {
    let Some(gpu) = common::gpu() else { return };
    let base = TerrainSource { lod: TerrainLod::default(), ..lod_terrain(true) };
    let cameras = voxen::quality::terrain_lod::views(DVec3::new(8.0, 6.0, -8.0), 2, 0.5);
    let r = voxen::quality::terrain_lod::measure(&gpu, &base, 1, 96, &cameras, (W, H), &RenderSettings::default()).expect("measure");
    eprintln!("LOD error: {r:?}");
    assert!(r.reference_chunks > r.chunks, "the reference draws more chunks: {} vs {}", r.reference_chunks, r.chunks);
    assert!(r.pixels_beyond_window > 1000, "the views see the coarse ring: {} pixels", r.pixels_beyond_window);
    let (window, coarse) = (r.bands[0], r.bands[1..].iter().filter(|b| b.1 > 0).copied().collect::<Vec<_>>());
    // (SSAO near the window's edge sees the coarse neighbours: a few thousandths)
    assert!(window.1 > 1000 && window.2 < 0.01, "inside the window both are level 0: {window:?}");
    assert!(!coarse.is_empty() && coarse.iter().all(|b| b.2 > 10.0 * window.2.max(0.005)), "the coarse ring differs measurably: {coarse:?}");
    assert!(r.depth_rel_mean < 0.02 && r.coverage_mismatch < 0.02, "coarse chunks off the surface: depth {} silhouettes {}", r.depth_rel_mean, r.coverage_mismatch);
    common::assert_clean(&gpu);
}
