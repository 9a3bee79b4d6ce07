//! The meshed terrain (`TerrainSource::meshed`, `render::terrain_mesh`): the GPU-culled
//! indirect arguments equal the CPU cull (`terrain_cull::cull_chunk`) for several cameras; the
//! packed quads read back from the GPU cover every exposed face of the voxel set exactly once
//! (and nothing else), also after a sphere-brush edit, its undo and redo, which re-mesh only
//! the touched chunks; the lit meshed render equals the ray-marched render of the same voxels
//! (FLIP p99 / max) and is a golden that differs from the empty background. Everything under
//! validation + synchronization validation.
mod common;
use common::terrain::{terrain_scene_with, until_terrain_complete};
use glam::DVec3;
use voxen::render::headless::Headless;
use voxen::render::passes::terrain_cull::{cull_chunk, cull_push};
use voxen::scene::TerrainSource;
use voxen::settings::RenderSettings;
use voxen::voxel::chunk_store::Brush;
use voxen::voxel::edit::{BrushShape, VoxelPick};
use voxen::voxel::mesh::packed::unpack_quad;
use voxen::voxel::terrain::TerrainParams;

const W: u32 = 160;
const H: u32 = 90;

/// A small terrain: 4x2x4 chunks of 16 voxels (64x32x64), meshed or not.
fn small(meshed: bool) -> TerrainSource {
    let params = TerrainParams { chunk_size: 16, base_height: 12.0, amplitude: 8.0, frequency: 0.03, ..Default::default() };
    TerrainSource { params, window: [4, 2, 4], voxel_size: 0.25, threads: 2, meshed, budget_bytes: 64 << 10, ..Default::default() }
}

#[test]
fn gpu_cull_equals_cpu_cull_quads_cover_every_face_once_and_edits_remesh_only_touched_chunks() {
    let Some(gpu) = common::gpu() else { return };
    let src = small(true);
    let eye0 = DVec3::new(8.0, 6.0, -8.0);
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    let scene = terrain_scene_with(src.clone(), eye0, DVec3::new(0.0, -3.0, -8.0));
    h.renderer.set_scene(&scene, &s).expect("upload");
    let frames = until_terrain_complete(&mut h, &scene, &s);
    assert!(frames > 1, "the upload budget spreads the chunks over frames");
    // Cameras inside the window (the window does not move: hysteresis 1 chunk = 4 m).
    let cams = [
        (eye0, DVec3::new(0.0, -3.0, -8.0)),
        (DVec3::new(6.0, 2.0, -6.0), DVec3::new(1.0, 0.0, 0.2)),
        (DVec3::new(9.0, 12.0, -9.0), DVec3::new(0.05, -1.0, 0.02)),
        (DVec3::new(7.0, 4.0, -10.0), DVec3::new(-1.0, -0.2, 1.0)),
    ];
    let mut drawn_total = 0;
    let mut culled_total = 0;
    for (k, (eye, look)) in cams.into_iter().enumerate() {
        let scene = terrain_scene_with(src.clone(), eye, look);
        h.render(&scene, &s, 1).expect("render");
        let t = h.renderer.terrain_mesh().expect("meshed terrain");
        let table = t.read_back_table(h.renderer.gpu()).expect("table");
        let args = t.read_back_indirect(h.renderer.gpu()).expect("indirect");
        let data = voxen::render::extract::extract(&scene, W, H, &s, 0, 0.0);
        let vp = glam::Mat4::from_cols_array_2d(&data.constants.view_proj);
        let push = cull_push(&vp, t.source.terrain_point(eye), t.source.voxel_size, t.source.chunk_size(), t.slots(), true);
        let (mut drawn, mut culled, mut unsure) = (0, 0, 0);
        for (slot, e) in table.iter().enumerate() {
            let (cpu, closest) = cull_chunk(&push, slot as u32, e);
            let gpu_cmds = &args[slot * 6..slot * 6 + 6];
            if closest < 1e-3 {
                unsure += 1; // touches a plane within rounding: either answer is right
                continue;
            }
            assert_eq!(gpu_cmds, &cpu[..], "camera {k}, slot {slot} ({e:?})");
            for c in cpu {
                if c[0] > 0 {
                    if c[1] == 1 { drawn += 1 } else { culled += 1 }
                }
            }
        }
        eprintln!("camera {k}: {drawn} face ranges drawn, {culled} culled, {unsure} slots on a plane");
        assert!(drawn > 0, "camera {k} sees terrain");
        drawn_total += drawn;
        culled_total += culled;
    }
    assert!(culled_total > 0 && drawn_total > 0, "the cameras exercise both outcomes");
    // Every exposed face of every chunk is covered by exactly one packed quad.
    assert_eq!(check_cover(&h), 32);
    // A sphere brush across a chunk corner: only the chunks whose faces change re-mesh; the
    // quads still cover the new voxel set exactly; undo and redo restore it.
    let t = h.renderer.terrain_mesh_mut().expect("meshed terrain");
    let surface_z = (0..64).rev().find(|&z| t.store.voxel([16, 16, z]) != 0).expect("ground at (16, 16)");
    // The CPU DDA pick straight down the (16, 16) column (world x = 4 m, z = -4 m) finds that
    // top voxel, entered through its +z face.
    let picked = t.pick(DVec3::new(4.125, 12.0, -4.125), DVec3::new(0.0, -1.0, 0.0), 200.0);
    assert_eq!(picked, Some(VoxelPick { voxel: [16, 16, surface_z], normal: [0, 0, 1] }));
    let centre = [16.0, 16.0, surface_z as f64];
    let before = (t.stats.chunks_meshed, t.store.voxel([16, 16, surface_z]));
    let touched = t.edit(BrushShape::Sphere, centre, 3.0, Brush::Remove);
    assert!((2..=8).contains(&touched.len()), "a corner brush touches 2..8 chunks: {touched:?}");
    assert_eq!(t.store.voxel([16, 16, surface_z]), 0);
    until_terrain_complete(&mut h, &scene, &s);
    let t = h.renderer.terrain_mesh().expect("meshed terrain");
    assert_eq!(t.stats.chunks_meshed - before.0, touched.len() as u64, "only the touched chunks re-mesh");
    assert_eq!(check_cover(&h), 32);
    let t = h.renderer.terrain_mesh_mut().expect("meshed terrain");
    assert!(t.undo());
    assert_eq!(t.store.voxel([16, 16, surface_z]), before.1);
    until_terrain_complete(&mut h, &scene, &s);
    assert_eq!(check_cover(&h), 32);
    let t = h.renderer.terrain_mesh_mut().expect("meshed terrain");
    assert!(t.redo() && !t.redo());
    assert_eq!(t.store.voxel([16, 16, surface_z]), 0);
    until_terrain_complete(&mut h, &scene, &s);
    assert_eq!(check_cover(&h), 32);
    // A box brush (half-extent 2: 5^3 voxels) adding a new colour across the same corner, then
    // painting across a border: again only the touched chunks re-mesh, and the quads cover the
    // new voxels in their colours (a new palette entry).
    for (brush, at) in [(Brush::Add(0xFF20_40E0), [16.0, 16.0, surface_z as f64 + 1.0]), (Brush::Paint(0xFF10_C0C0), [16.0, 20.5, surface_z as f64 - 1.5])] {
        let t = h.renderer.terrain_mesh_mut().expect("meshed terrain");
        let before = t.stats.chunks_meshed;
        let touched = t.edit(BrushShape::Box, at, 2.0, brush);
        assert!(!touched.is_empty() && t.last_edit_touched() == &touched[..]);
        until_terrain_complete(&mut h, &scene, &s);
        let t = h.renderer.terrain_mesh().expect("meshed terrain");
        assert_eq!(t.stats.chunks_meshed - before, touched.len() as u64, "{brush:?}: only the touched chunks re-mesh ({touched:?})");
        assert_eq!(check_cover(&h), 32);
    }
    let t = h.renderer.terrain_mesh().expect("meshed terrain");
    assert!(t.palette().contains(&0xFF20_40E0) && t.palette().contains(&0xFF10_C0C0));
    assert_eq!(t.history_depth(), (3, 0));
    h.finish().expect("finish");
    common::assert_clean(&gpu);
}

#[test]
fn meshed_render_equals_the_ray_march_and_is_a_golden() {
    let Some(gpu) = common::gpu() else { return };
    // Default settings: shadows (the meshed terrain draws into the shadow map), SSAO, lighting.
    let s = RenderSettings::default();
    let eye = DVec3::new(8.0, 7.0, -4.0);
    let look = DVec3::new(0.2, -4.0, -8.0);
    let render = |meshed: bool| {
        let scene = terrain_scene_with(small(meshed), eye, look);
        let mut h = Headless::new(&gpu, W, H).expect("headless");
        h.renderer.set_scene(&scene, &s).expect("upload");
        until_terrain_complete(&mut h, &scene, &s);
        let img = h.render(&scene, &s, 1).expect("render");
        h.finish().expect("finish");
        img
    };
    let meshed = render(true);
    let marched = render(false);
    let mut empty_scene = terrain_scene_with(small(true), eye, look);
    empty_scene.terrain = None;
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&empty_scene, &s).expect("upload");
    let background = h.render(&empty_scene, &s, 1).expect("render");
    h.finish().expect("finish");
    let st = common::golden::flip_pair("terrain_mesh_vs_march", &marched, &meshed);
    eprintln!("meshed vs ray march: {st}");
    // Same voxels, same G-buffer material: only rasterization vs ray-hit edges differ (a few
    // silhouette pixels), so p99 stays low; no pixel may be grossly different.
    assert!(st.p99 <= 0.05 && st.max <= 0.35, "meshed vs ray-marched terrain: {st}");
    common::golden::check_effect("terrain_meshed", &meshed, &background, 0.3, 0.02).unwrap_or_else(|e| panic!("{e}"));
    common::assert_clean(&gpu);
}

#[test]
fn cli_terrain_mode_flag() {
    if common::gpu().is_none() {
        return;
    }
    let out = common::temp_dir("terrain_mode").join("meshed.png");
    let run = |args: &[&str]| std::process::Command::new(env!("CARGO_BIN_EXE_voxen")).args(args).output().expect("run voxen");
    let o = run(&["render", "terrain", "--mode", "meshed", "--size", "64x64", "--out", out.to_str().expect("utf-8 path")]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("terrain (meshed): complete") && stdout.contains("terrain_draw"), "{stdout}");
    assert!(out.exists());
    // --mode on a scene without a terrain is bad input (exit code 2, the flag named).
    let o = run(&["render", "demo", "--mode", "cubes", "--size", "64x64", "--out", out.to_str().expect("utf-8 path")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--mode cubes: only the terrain scene"), "{}", String::from_utf8_lossy(&o.stderr));
    // LOD flags: too many levels, or without the meshed mode, are bad input too.
    for (args, says) in [
        (&["--mode", "meshed", "--lod", "9"][..], "--lod 9: at most 7 levels"),
        (&["--mode", "raymarch", "--lod", "2"][..], "apply to --mode meshed (not --mode raymarch)"),
        (&["--lod-tint"][..], "apply to --mode meshed (no --mode given)"),
        (&["--mode", "meshed", "--view-distance", "0"][..], "--view-distance 0: must be within"),
    ] {
        let o = run(&[&["render", "terrain", "--size", "64x64", "--out", out.to_str().expect("utf-8 path")][..], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(says), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
    // `bench lod` builds a full-resolution reference: its distance and levels are bounded.
    for (args, says) in [(&["--view-distance", "5000"][..], "--view-distance 5000: bench lod builds a full-resolution reference"), (&["--lod", "0"][..], "--lod 0: bench lod measures 1..=7 levels")] {
        let o = run(&[&["bench", "lod"][..], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(says), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

/// Reads every resident chunk's packed quads back and checks that they cover each exposed face
/// of the stored voxels exactly once, in the voxel's colour; returns the chunks checked.
fn check_cover(h: &Headless) -> usize {
    let t = h.renderer.terrain_mesh().expect("meshed terrain");
    let cs = t.source.chunk_size();
    let mut chunks_checked = 0;
    for k in t.source.window_chunks(t.window()) {
        let Some(chunk) = t.store.get(k) else { continue };
        let (entry, quads) = t.read_back_chunk(h.renderer.gpu(), k).expect("readback").expect("resident");
        assert_eq!(entry.min[..3], [k[0] * cs as i32, k[1] * cs as i32, k[2] * cs as i32]);
        let n = cs as usize;
        let mut cover = vec![0u8; n * n * n * 6];
        let mut counts = [0u32; 6];
        for p in &quads {
            let q = unpack_quad(*p);
            counts[q.face as usize] += 1;
            let a = (q.face / 2) as usize;
            let (u, v) = ((a + 1) % 3, (a + 2) % 3);
            for dv in 0..q.h {
                for du in 0..q.w {
                    let mut c = q.min;
                    c[u] += du;
                    c[v] += dv;
                    let key = chunk.get([c[0] + 1, c[1] + 1, c[2] + 1]);
                    assert_eq!(t.palette()[q.key as usize], key, "chunk {k:?}: quad colour at {c:?}");
                    cover[((c[0] as usize + n * (c[1] as usize + n * c[2] as usize)) * 6) + q.face as usize] += 1;
                }
            }
        }
        assert_eq!(&counts[..], &entry.counts[1..7], "chunk {k:?}: face counts in the table");
        for z in 0..cs {
            for y in 0..cs {
                for x in 0..cs {
                    let solid = chunk.get([x + 1, y + 1, z + 1]) != 0;
                    for f in 0..6u32 {
                        let a = (f / 2) as usize;
                        let mut nb = [x + 1, y + 1, z + 1];
                        if f % 2 == 1 { nb[a] += 1 } else { nb[a] -= 1 }
                        let exposed = solid && chunk.get(nb) == 0;
                        let c = cover[(x as usize + n * (y as usize + n * z as usize)) * 6 + f as usize];
                        assert_eq!(c, exposed as u8, "chunk {k:?}, voxel {:?}, face {f}: covered {c} times, exposed {exposed}", [x, y, z]);
                    }
                }
            }
        }
        chunks_checked += 1;
    }
    chunks_checked
}

#[test]
fn window_shift_replaces_chunks_and_no_multi_draw_indirect_renders_the_same() {
    let Some(gpu) = common::gpu() else { return };
    let s = RenderSettings::default();
    let look = DVec3::new(0.3, -3.0, -8.0);
    // Start 3 chunks (12 m) east, stream, then fly back: the window shifts; the chunks that left
    // are cleared from the table, the new ones streamed, and the image equals a fresh start there.
    let far = DVec3::new(20.0, 7.0, -8.0);
    let near = DVec3::new(8.0, 7.0, -8.0);
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    let scene_far = terrain_scene_with(small(true), far, look);
    h.renderer.set_scene(&scene_far, &s).expect("upload");
    until_terrain_complete(&mut h, &scene_far, &s);
    let w0 = h.renderer.terrain_mesh().expect("meshed").window();
    let scene_near = terrain_scene_with(small(true), near, look);
    until_terrain_complete(&mut h, &scene_near, &s);
    let t = h.renderer.terrain_mesh().expect("meshed");
    assert_ne!(t.window(), w0, "the window moved");
    assert!(t.stats.shifts >= 1);
    let (win, cs) = (t.window(), t.source.chunk_size() as i32);
    for e in t.read_back_table(h.renderer.gpu()).expect("table").iter().filter(|e| e.min[3] != 0) {
        let k = [e.min[0] / cs, e.min[1] / cs, e.min[2] / cs];
        assert!(t.source.in_window(win, k), "table entry of chunk {k:?} outside the window {win:?}");
    }
    assert_eq!(check_cover(&h), 32);
    let shifted = h.render(&scene_near, &s, 1).expect("render");
    h.finish().expect("finish");
    let mut fresh_h = Headless::new(&gpu, W, H).expect("headless");
    fresh_h.renderer.set_scene(&scene_near, &s).expect("upload");
    until_terrain_complete(&mut fresh_h, &scene_near, &s);
    let fresh = fresh_h.render(&scene_near, &s, 1).expect("render");
    fresh_h.finish().expect("finish");
    common::golden::assert_identical("terrain_mesh_shifted_vs_fresh", &shifted, &fresh);
    common::assert_clean(&gpu);
    // Without multiDrawIndirect: one draw per command, the same image.
    let opts = voxen::vk::InstanceOptions { validation: true, sync_validation: true, window_extensions: vec![], masked_features: vec!["multiDrawIndirect".into()] };
    let masked = voxen::vk::Gpu::new(&opts, false).expect("a device without multiDrawIndirect");
    assert!(!masked.device().features.multi_draw_indirect);
    let mut mh = Headless::new(&masked, W, H).expect("headless");
    mh.renderer.set_scene(&scene_near, &s).expect("upload");
    until_terrain_complete(&mut mh, &scene_near, &s);
    let single = mh.render(&scene_near, &s, 1).expect("render");
    mh.finish().expect("finish");
    common::golden::assert_identical("terrain_mesh_no_multi_draw", &single, &fresh);
    common::assert_clean(&masked);
}

/// An edit survives its chunk leaving the streamed window: the edited chunk stays in the store
/// while the camera is away (the generator would give back the unedited voxels), is meshed from
/// there when the window returns, and its quads cover the edited surface; undo then still
/// reaches it.
#[test]
fn edits_survive_their_chunk_leaving_the_window_and_coming_back() {
    let Some(gpu) = common::gpu() else { return };
    let s = RenderSettings::default();
    let look = DVec3::new(0.3, -3.0, -8.0);
    let (near, far) = (DVec3::new(8.0, 7.0, -8.0), DVec3::new(20.0, 7.0, -8.0));
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    let scene_near = terrain_scene_with(small(true), near, look);
    h.renderer.set_scene(&scene_near, &s).expect("upload");
    until_terrain_complete(&mut h, &scene_near, &s);
    // A solid voxel in the westmost chunk column, which the window leaves when the camera flies east.
    let t = h.renderer.terrain_mesh_mut().expect("meshed");
    let west = t.window()[0];
    let (p, _) = t.store.solid_voxels().into_iter().filter(|(p, _)| p[0].div_euclid(16) == west as i64).last().expect("a solid voxel in the west column");
    let (k, _) = t.store.locate(p);
    let centre = p.map(|v| v as f64 + 0.5);
    let touched = t.edit(BrushShape::Sphere, centre, 2.0, Brush::Remove);
    assert!(touched.contains(&k));
    assert_eq!(t.store.voxel(p), 0);
    until_terrain_complete(&mut h, &scene_near, &s);
    let scene_far = terrain_scene_with(small(true), far, look);
    until_terrain_complete(&mut h, &scene_far, &s);
    let t = h.renderer.terrain_mesh().expect("meshed");
    assert!(!t.source.in_window(t.window(), k), "the edited chunk {k:?} left the window {:?}", t.window());
    assert!(t.store.get(k).is_some() && t.edited_chunks() >= 1, "the edited chunk is kept while away");
    until_terrain_complete(&mut h, &scene_near, &s);
    let t = h.renderer.terrain_mesh().expect("meshed");
    assert!(t.source.in_window(t.window(), k), "back in the window");
    assert_eq!(t.store.voxel(p), 0, "the removed voxel is still removed after coming back");
    // Every exposed face of the store (with the edit) is covered by exactly one quad.
    assert_eq!(check_cover(&h), 32);
    // Undo reaches the chunk: the voxel is back.
    let t = h.renderer.terrain_mesh_mut().expect("meshed");
    assert!(t.undo());
    assert_ne!(t.store.voxel(p), 0);
    until_terrain_complete(&mut h, &scene_near, &s);
    assert_eq!(check_cover(&h), 32);
    common::assert_clean(&gpu);
}

/// A `.vox` file as a fixed meshed world (`voxen view model.vox --mode meshed`,
/// `scene::terrain_source::vox_world_scene`): the store holds exactly the file's voxels, the
/// window (the models' chunks plus a margin of air) does not move, the quads cover every exposed
/// face; an edit re-meshes only its touched chunks, and saving the edited world and loading the
/// file gives back exactly the edited voxels.
#[test]
fn a_vox_file_becomes_a_fixed_meshed_world_that_edits_and_saves() {
    let Some(gpu) = common::gpu() else { return };
    use voxen::voxel::io::vox_world::{load_world, save_world};
    let dir = common::temp_dir("vox_meshed_world");
    // A 48x32x32 piece of generated terrain (chunks of 16) with negative x, saved as .vox.
    let gen = voxen::voxel::terrain::TerrainGenerator::new(TerrainParams { chunk_size: 16, base_height: 14.0, amplitude: 6.0, ..Default::default() });
    let mut st = voxen::voxel::chunk_store::ChunkStore::new(16).unwrap();
    for z in 0..2 {
        for y in 0..2 {
            for x in -1..2 {
                st.insert([x, y, z], voxen::voxel::chunk_store::generate_masked(&gen, [x, y, z]).unwrap());
            }
        }
    }
    let file = dir.join("piece.vox");
    save_world(&file, &st).expect("save");
    let scene = voxen::scene::terrain_source::vox_world_scene(&file).expect("a meshed world");
    let src = scene.terrain.clone().expect("terrain");
    assert!(src.meshed && src.world.is_some());
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    until_terrain_complete(&mut h, &scene, &s);
    let t = h.renderer.terrain_mesh().expect("meshed");
    assert_eq!(t.window(), src.world.as_ref().unwrap().min, "the fixed window");
    // (solid_voxels lists chunk by chunk: sorted, since the chunk sides differ, 16 vs 32)
    let sorted = |mut v: Vec<([i64; 3], u32)>| {
        v.sort();
        v
    };
    let (got, want) = (sorted(t.store.solid_voxels()), sorted(st.solid_voxels()));
    assert!(got == want, "the store holds exactly the file's voxels: {} vs {} solid", got.len(), want.len());
    let chunks = t.source.window_chunks(t.window()).len();
    assert_eq!(check_cover(&h), chunks);
    // Flying away does not move the window.
    let mut far = scene.clone();
    far.cameras[0].position += DVec3::new(40.0, 0.0, 40.0);
    h.render(&far, &s, 3).expect("render");
    assert_eq!(h.renderer.terrain_mesh().unwrap().window(), src.world.as_ref().unwrap().min);
    // Edit, save, load: the edited voxels.
    let t = h.renderer.terrain_mesh_mut().expect("meshed");
    let before = t.stats.chunks_meshed;
    let top = (0..64).rev().find(|&z| t.store.voxel([0, 16, z]) != 0).expect("ground at (0, 16)");
    let touched = t.edit(BrushShape::Box, [0.5, 16.5, top as f64 + 0.5], 3.0, Brush::Remove);
    assert!(touched.len() >= 2, "the box crosses x = 0: {touched:?}");
    until_terrain_complete(&mut h, &scene, &s);
    let t = h.renderer.terrain_mesh().expect("meshed");
    assert_eq!(t.stats.chunks_meshed - before, touched.len() as u64);
    assert_eq!(check_cover(&h), chunks);
    let edited = dir.join("edited.vox");
    save_world(&edited, &t.store).expect("save the edited world");
    let back = load_world(&edited).expect("load").to_store(32).expect("store");
    let back = sorted(back.solid_voxels());
    assert!(back == sorted(t.store.solid_voxels()), "the saved edited world loads back exactly");
    assert!(back != want && back.len() < want.len(), "the edit is in the file");
    h.finish().expect("finish");
    common::assert_clean(&gpu);
}
