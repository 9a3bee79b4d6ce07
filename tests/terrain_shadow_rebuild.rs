//! The static shadow map's time-sliced rebuild for the meshed terrain (`render::shadow_rebuild`):
//! while a rebuild is drawn into the second map over several frames, the previous map keeps
//! lighting (a frame mid-rebuild equals the frame before it, where nothing visible changed);
//! a rebuild after a window shift (a new map origin) ends exactly as a whole re-render at once,
//! for the meshed terrain and for the ray-marched window volume.
//! Everything under validation + synchronization validation.
mod common;
use common::terrain::{terrain_scene_with, until_terrain_complete, until_terrain_complete_counting};
use glam::DVec3;
use voxen::render::headless::Headless;
use voxen::scene::TerrainSource;
use voxen::settings::RenderSettings;
use voxen::voxel::chunk_store::Brush;
use voxen::voxel::edit::BrushShape;
use voxen::voxel::terrain::TerrainParams;

const W: u32 = 160;
const H: u32 = 90;

/// 4x2x4 chunks of 16 voxels (64x32x64), meshed.
fn small() -> TerrainSource {
    small_with(true)
}

/// The same terrain, meshed or the ray-marched window volume.
fn small_with(meshed: bool) -> TerrainSource {
    let params = TerrainParams { chunk_size: 16, base_height: 12.0, amplitude: 8.0, frequency: 0.03, ..Default::default() };
    TerrainSource { params, window: [4, 2, 4], voxel_size: 0.25, threads: 2, meshed, budget_bytes: 64 << 10, ..Default::default() }
}

/// Default settings with rebuilds sliced into pieces of about `quads` quads (0: whole).
fn sliced(quads: u32) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.shadow.rebuild_quads = quads;
    s
}

#[test]
fn the_kept_map_lights_every_frame_of_a_sliced_rebuild() {
    let Some(gpu) = common::gpu() else { return };
    let s = sliced(400);
    let (eye, look) = (DVec3::new(8.0, 7.0, -4.0), DVec3::new(0.2, -4.0, -8.0));
    let scene = terrain_scene_with(small(), eye, look);
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    until_terrain_complete(&mut h, &scene, &s);
    let before = h.render(&scene, &s, 1).expect("render");
    // The shadows are visible: without them the frame differs.
    let mut off = s;
    off.shadow.enabled = false;
    let unshadowed = h.render(&scene, &off, 1).expect("render");
    let shadowed = before.pixels().zip(unshadowed.pixels()).filter(|(a, b)| a != b).count();
    assert!(shadowed > 500, "only {shadowed} pixels are shadowed: the test could not see a missing shadow map");
    assert!(!h.renderer.shadow_rebuilding());
    // Remove one voxel deep inside the ground (it and its 26 neighbours solid): the chunk
    // re-meshes and the map is rebuilt, slice by slice, but neither the view nor the shadows
    // change, so every frame must equal `before`. Lighting from the half-drawn map would lose
    // shadows.
    let t = h.renderer.terrain_mesh_mut().expect("meshed terrain");
    let solid = |p: [i64; 3]| t.store.voxel(p) != 0;
    let inside = (2..14).flat_map(|z| (8..56).flat_map(move |y| (8..56).map(move |x| [x, y, z])))
        .find(|&[x, y, z]| (-1..=1).all(|dz| (-1..=1).all(|dy| (-1..=1).all(|dx| solid([x + dx, y + dy, z + dz])))))
        .expect("a buried voxel");
    let touched = t.edit(BrushShape::Box, inside.map(|c| c as f64 + 0.5), 0.0, Brush::Remove);
    assert!(!touched.is_empty());
    let (mut frames, mut rebuilding) = (0, 0);
    loop {
        let img = h.render(&scene, &s, 1).expect("render");
        common::golden::assert_identical(&format!("terrain_shadow_rebuild_frame{frames}"), &before, &img);
        frames += 1;
        rebuilding += h.renderer.shadow_rebuilding() as u32;
        if frames > 3 && !h.renderer.shadow_rebuilding() && h.renderer.terrain_mesh().is_some_and(|t| t.complete()) {
            break;
        }
        assert!(frames < 500, "the rebuild did not finish");
    }
    assert!(rebuilding >= 3, "the rebuild took {rebuilding} frames: it was not sliced");
    h.finish().expect("finish");
    common::assert_clean(&gpu);
}

/// Flies `path` (streaming the terrain complete at each eye) and renders at its end; returns
/// the image, the window shifts and the frames during which the shadow map was being rebuilt.
fn fly(gpu: &voxen::vk::Gpu, meshed: bool, s: &RenderSettings, path: &[DVec3], look: DVec3) -> (image::RgbaImage, u64, u32) {
    let mut h = Headless::new(gpu, W, H).expect("headless");
    let (mut shifts, mut rebuilding) = (0, 0);
    for (k, &eye) in path.iter().enumerate() {
        let scene = terrain_scene_with(small_with(meshed), eye, look);
        if k == 0 {
            h.renderer.set_scene(&scene, s).expect("upload");
        }
        rebuilding += until_terrain_complete_counting(&mut h, &scene, s).1;
        shifts = h.renderer.terrain_mesh().map(|t| t.stats.shifts).or(h.renderer.terrain().map(|t| t.stats.shifts)).unwrap_or(0);
    }
    let img = h.render(&terrain_scene_with(small_with(meshed), *path.last().expect("a path"), look), s, 1).expect("render");
    h.finish().expect("finish");
    (img, shifts, rebuilding)
}

#[test]
fn a_sliced_rebuild_after_a_window_shift_equals_a_whole_render() {
    let Some(gpu) = common::gpu() else { return };
    let look = DVec3::new(0.3, -3.0, -8.0);
    let (far, near) = (DVec3::new(20.0, 7.0, -8.0), DVec3::new(8.0, 7.0, -8.0));
    // The window moves (and with it the map's origin): the rebuild is sliced, for the meshed
    // terrain (by quads) and for the ray-marched window volume (its face-list blocks).
    for meshed in [true, false] {
        let (shifted, shifts, rebuilding) = fly(&gpu, meshed, &sliced(400), &[far, near], look);
        assert!(shifts >= 1, "meshed {meshed}: the window moved");
        assert!(rebuilding >= 3, "meshed {meshed}: the rebuilds took {rebuilding} frames: not sliced");
        let (whole, _, _) = fly(&gpu, meshed, &sliced(0), &[near], look);
        common::golden::assert_identical(&format!("terrain_shadow_rebuild_shifted_vs_whole_meshed_{meshed}"), &shifted, &whole);
    }
    common::assert_clean(&gpu);
}
