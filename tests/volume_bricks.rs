//! Large volumes in bricks (render::volume_bricks / volume_stream): a volume forced into 32³
//! bricks renders as the same volume in one image (composite, MIP, first hit); bricks that the
//! transfer function hides are not resident; a budget too small for the visible bricks still
//! renders, nearest bricks first, with a message; a volume longer than one 3D image may be is
//! bricked instead of failing. lavapipe with validation (a message fails the test).
mod common;
use glam::{DVec3, Vec3};
use voxen::quality::metrics::{flip, to_rgb};
use voxen::render::headless::Headless;
use voxen::render::volume_bricks::{atlas_slots, BrickGrid, Residency, Visibility, PAGE, PAGE_MISSING, SLOT, SLOT_BYTES};
use voxen::scene::transfer::{TfTable, Window};
use voxen::render::volume_stream::{BrickOptions, BrickStats};
use voxen::scene::transfer::{Colormap, OpacityPoint, TransferFunction};
use voxen::scene::{Camera, Scene, SceneVolume};
use voxen::settings::{RenderSettings, ScalarMode, ToneOperator, VoxelRenderMode, VoxelRenderSettings};
use voxen::vk::Gpu;

const W: u32 = 96;
const H: u32 = 96;
const N: u32 = 96;

/// Two smooth blobs over a floor of 0.1 (a 96³ volume: 27 bricks of 32³).
fn blobs() -> Vec<u16> {
    let c = N as f32 * 0.5;
    let mut out = Vec::with_capacity((N * N * N) as usize);
    for z in 0..N {
        for y in 0..N {
            for x in 0..N {
                let q = Vec3::new(x as f32 + 0.5, y as f32 + 0.5, z as f32 + 0.5);
                let a = (-(q - Vec3::new(c - 14.0, c, c)).length_squared() / (2.0 * 150.0)).exp();
                let b = 0.7 * (-(q - Vec3::new(c + 22.0, c + 10.0, c - 8.0)).length_squared() / (2.0 * 60.0)).exp();
                out.push(((0.1 + 0.9 * (a + b).min(1.0)) * 65535.0) as u16);
            }
        }
    }
    out
}

fn scene_of(dims: [u32; 3], data: Vec<u16>, voxel: DVec3, eye: DVec3) -> Scene {
    let size = DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) * voxel;
    let v = SceneVolume::from_samples("big", dims, data, (0.0, 1.0), -size * 0.5, voxel).expect("volume");
    let mut s = Scene::new("bricks");
    s.volumes.push(v);
    s.cameras.push(Camera::look_at("cam", eye, DVec3::ZERO, 40f32.to_radians()));
    s.add_default_lighting_and_camera();
    s
}

/// Plain output (no sky, FXAA, SSAO; tone mapping a clamp) in a ray-march mode, without
/// shadows (a bricked volume casts no voxel shadows: it has no face lists).
fn plain(scalar: ScalarMode) -> RenderSettings {
    let voxel = VoxelRenderSettings { mode: VoxelRenderMode::RayMarch, scalar, step_size: 0.5, max_steps: 2048, iso: 0.5, ..Default::default() };
    let mut s = RenderSettings { voxel, ..Default::default() };
    s.sky.enabled = false;
    s.lighting.background = [0.0; 3];
    s.fxaa.enabled = false;
    s.ssao.enabled = false;
    s.shadow.enabled = false;
    s.tonemap.operator = ToneOperator::None;
    s
}

/// `frames` frames with bricking `o` (None: the default, which keeps a 96³ volume in one
/// image); the last frame and the bricked volumes' counters.
fn render(gpu: &Gpu, scene: &Scene, s: &RenderSettings, tf: Option<TransferFunction>, o: Option<BrickOptions>, frames: u32) -> (image::RgbImage, Vec<BrickStats>) {
    let mut h = Headless::new(gpu, W, H).expect("headless");
    h.renderer.set_transfer_function(tf);
    h.renderer.set_brick_options(o.unwrap_or_default());
    h.renderer.set_scene(scene, s).expect("upload");
    let img = to_rgb(&h.render(scene, s, frames).expect("render"));
    let stats = h.renderer.brick_stats().into_iter().map(|(_, st)| st).collect();
    h.finish().expect("finish");
    common::assert_clean(gpu);
    (img, stats)
}

fn forced(budget_slots: u64) -> BrickOptions {
    BrickOptions { force: true, budget_bytes: budget_slots * SLOT_BYTES, ..Default::default() }
}

#[test]
fn a_bricked_volume_renders_as_the_volume_in_one_image() {
    let Some(gpu) = common::gpu() else { return };
    let scene = scene_of([N; 3], blobs(), DVec3::splat(1.0 / 24.0), DVec3::new(1.5, 2.5, 7.0));
    let tf = TransferFunction::colormap(Colormap::Viridis, 0.15, 0.9);
    let blank = {
        let s = RenderSettings { voxel: VoxelRenderSettings { mode: VoxelRenderMode::Off, ..plain(ScalarMode::Accumulate).voxel }, ..plain(ScalarMode::Accumulate) };
        render(&gpu, &scene, &s, None, None, 1).0
    };
    for mode in [ScalarMode::Accumulate, ScalarMode::Mip, ScalarMode::Iso] {
        let s = plain(mode);
        let (whole, none) = render(&gpu, &scene, &s, Some(tf.clone()), None, 1);
        assert!(none.is_empty(), "a 96³ volume is not bricked by default");
        let (bricked, stats) = render(&gpu, &scene, &s, Some(tf.clone()), Some(forced(64)), 1);
        let st = &stats[0];
        assert_eq!(st.bricks, 27);
        let same = flip(&whole, &bricked).0;
        let control = flip(&whole, &blank).0;
        let _ = bricked.save(common::out_dir().join(format!("bricks_{mode:?}.png")));
        println!("{mode:?} {W}x{H}: FLIP(one image, 32³ bricks) mean {:.5} p95 {:.5} max {:.5}; without the volume max {:.3}; {} of {} bricks resident", same.mean, same.p95, same.max, control.max, st.resident, st.bricks);
        // The same texels filtered the same way (only float rounding of the coordinates).
        assert!(same.max < 0.05, "{mode:?}: bricked and whole renders differ: {same:?}");
        assert!(control.max > 0.3, "{mode:?}: the volume does not show: {control:?}");
        assert_eq!(st.over_budget, 0);
        assert_eq!(st.resident, st.visible);
    }
}

#[test]
fn bricks_the_transfer_function_hides_are_not_resident() {
    let Some(gpu) = common::gpu() else { return };
    // x < 32 (the first column of bricks) holds 0.9, the rest 0.1: under a TF transparent
    // below 0.5 only the bricks with x index 0, and through their apron (x = 31) those with
    // x index 1, can show anything: 2 x 3 x 3 = 18 of 27.
    let mut data = vec![(0.1 * 65535.0) as u16; (N * N * N) as usize];
    for (i, v) in data.iter_mut().enumerate() {
        if (i as u32 % N) < PAGE {
            *v = (0.9 * 65535.0) as u16;
        }
    }
    let scene = scene_of([N; 3], data, DVec3::splat(1.0 / 24.0), DVec3::new(1.5, 2.5, 7.0));
    let tf = TransferFunction { opacity: vec![OpacityPoint { value: 0.0, opacity: 0.0 }, OpacityPoint { value: 0.5, opacity: 0.0 }, OpacityPoint { value: 0.6, opacity: 0.8 }], ..TransferFunction::colormap(Colormap::Magma, 0.0, 1.0) };
    let s = plain(ScalarMode::Accumulate);
    let (bricked, stats) = render(&gpu, &scene, &s, Some(tf.clone()), Some(forced(64)), 1);
    let (whole, _) = render(&gpu, &scene, &s, Some(tf.clone()), None, 1);
    let st = &stats[0];
    println!("hidden range: {} of {} bricks visible, {} resident", st.visible, st.bricks, st.resident);
    assert_eq!((st.visible, st.resident), (18, 18), "{st:?}");
    let same = flip(&whole, &bricked).0;
    assert!(same.max < 0.05, "{same:?}");
    // Every brick under an opaque TF (MinIP sees every sample).
    let (_, all) = render(&gpu, &scene, &plain(ScalarMode::MinIp), Some(tf), Some(forced(64)), 1);
    assert_eq!(all[0].resident, 27);
}

#[test]
fn a_budget_too_small_keeps_the_nearest_bricks_and_says_so() {
    let Some(gpu) = common::gpu() else { return };
    let scene = scene_of([N; 3], blobs(), DVec3::splat(1.0 / 24.0), DVec3::new(1.5, 2.5, 7.0));
    let tf = TransferFunction::colormap(Colormap::Viridis, 0.0, 0.9);
    let s = plain(ScalarMode::Accumulate);
    let (full, _) = render(&gpu, &scene, &s, Some(tf.clone()), Some(forced(64)), 1);
    let (part, stats) = render(&gpu, &scene, &s, Some(tf), Some(forced(8)), 2);
    let st = &stats[0];
    println!("budget 8 slots: {} visible, {} resident, {} over budget; {:?}", st.visible, st.resident, st.over_budget, st.message);
    assert_eq!((st.slots, st.resident, st.over_budget), (8, 8, st.visible - 8));
    let msg = st.message.as_deref().expect("a message");
    assert!(msg.contains("bricks") && msg.contains("not drawn") && msg.contains("farthest"), "{msg}");
    // The near corner (towards the camera, +x +y +z) is drawn as in the full render, the rest
    // is missing: the images differ, but not everywhere.
    let d = flip(&full, &part).0;
    assert!(d.max > 0.2, "the budget changes nothing: {d:?}");
    let same_px = full.pixels().zip(part.pixels()).filter(|(a, b)| a.0.iter().zip(b.0.iter()).all(|(x, y)| x.abs_diff(*y) <= 2)).count();
    assert!(same_px > (W * H / 10) as usize, "only {same_px} pixels as in the full render");
}

#[test]
fn a_volume_longer_than_one_3d_image_is_bricked() {
    let Some(gpu) = common::gpu() else { return };
    let side = gpu.limits().max_image_dimension3_d.max(voxen::scene::volume::MAX_VOLUME_SIDE) + 40;
    let dims = [side, 32, 32];
    let data: Vec<u16> = (0..side * 32 * 32).map(|i| if (i % side) % 256 < 128 { 50000 } else { 5000 }).collect();
    let voxel = DVec3::new(4.0 / side as f64, 0.02, 0.02);
    let scene = scene_of(dims, data, voxel, DVec3::new(0.0, 0.8, 3.0));
    let tf = TransferFunction::colormap(Colormap::Viridis, 0.0, 1.0);
    let s = plain(ScalarMode::Mip);
    let (img, stats) = render(&gpu, &scene, &s, Some(tf), None, 1);
    assert_eq!(stats.len(), 1, "bricked");
    let st = &stats[0];
    println!("{side}x32x32 volume: {} bricks, {} resident", st.bricks, st.resident);
    assert_eq!(st.bricks as u32, side.div_ceil(PAGE));
    let lit = img.pixels().filter(|p| p.0.iter().any(|&c| c > 20)).count();
    assert!(lit > 100, "the volume does not show: {lit} pixels");
}

// CPU side: ranges, packing, visibility, residency.

fn ramp(n: [u32; 3]) -> Vec<u16> {
    let mut v = Vec::new();
    for z in 0..n[2] {
        for _y in 0..n[1] {
            for _x in 0..n[0] {
                v.push((z * 65535 / (n[2] - 1)) as u16);
            }
        }
    }
    v
}

#[test]
fn ranges_cover_the_apron_and_pack_clamps_at_the_edges() {
    let d = [40, 8, 70];
    let data = ramp(d);
    let g = BrickGrid::new(d, &data);
    assert_eq!(g.grid, [2, 1, 3]);
    // brick z = 1 holds z 32..64 and, through the apron, 31 and 64
    let r = g.ranges[g.index([0, 0, 1])];
    let at = |z: u32| data[(z * 8 * 40) as usize];
    assert_eq!(r, (at(31), at(64)), "the range is exactly the core and its apron");
    let mut out = Vec::new();
    g.pack(&data, g.index([1, 0, 2]), &mut out);
    assert_eq!(out.len(), (SLOT * SLOT * SLOT) as usize);
    // texel (0, 0, 0) is voxel (31, -1 -> 0, 63); the last z texels clamp to z = 69
    assert_eq!(out[0], at(63));
    assert_eq!(out[out.len() - 1], at(69));
}

#[test]
fn visibility_follows_the_opacity_table_and_the_mode() {
    // Opaque only above 0.6 of the data.
    let tf = TransferFunction { opacity: vec![OpacityPoint { value: 0.0, opacity: 0.0 }, OpacityPoint { value: 0.6, opacity: 0.0 }, OpacityPoint { value: 0.7, opacity: 1.0 }], ..TransferFunction::ramp([1.0; 3], [1.0; 3], 0.0, 1.0) };
    let table = TfTable::from_tf(&tf);
    let v = Visibility::new(ScalarMode::Accumulate, &table, tf.window(), 0.5, 1.0);
    let u = |x: f32| (x * 65535.0) as u16;
    assert!(!v.visible((u(0.0), u(0.5))));
    assert!(v.visible((u(0.0), u(0.8))));
    assert!(v.visible((u(0.65), u(0.66))));
    assert!(Visibility::new(ScalarMode::MinIp, &table, tf.window(), 0.5, 1.0).visible((0, 0)));
    assert!(!Visibility::new(ScalarMode::Iso, &table, tf.window(), 0.5, 1.0).visible((0, u(0.4))));
}

#[test]
fn residency_keeps_the_nearest_and_uploads_within_the_budget() {
    let d = [128, 32, 32];
    let data = vec![40000u16; 128 * 32 * 32];
    let g = BrickGrid::new(d, &data);
    let vis = Visibility::new(ScalarMode::MinIp, &TfTable::from_tf(&TransferFunction::ramp([1.0; 3], [1.0; 3], 0.0, 1.0)), Window::from_range(0.0, 1.0), 0.5, 1.0);
    let mut r = Residency::new(g.count(), 3);
    let p = r.plan(&g, &vis, Vec3::new(0.0, 16.0, 16.0), 2);
    assert_eq!((p.visible, p.over_budget, p.uploads.len()), (4, 1, 2));
    assert_eq!(p.uploads[0].0, 0, "nearest first");
    let p = r.plan(&g, &vis, Vec3::new(0.0, 16.0, 16.0), 2);
    assert_eq!((p.uploads.len(), p.resident), (1, 3));
    assert_eq!(r.page[3], PAGE_MISSING);
    // The camera moves to the other end: the far bricks replace the near ones.
    let p = r.plan(&g, &vis, Vec3::new(128.0, 16.0, 16.0), 8);
    assert_eq!(p.uploads.iter().map(|u| u.0).collect::<Vec<_>>(), vec![3]);
    assert_eq!(r.page[0], PAGE_MISSING, "visible but over budget");
    // The atlas never exceeds the budget's slots and holds every brick when the budget allows.
    assert!(atlas_slots(3413, 3413, 4096).iter().product::<u32>() <= 3413);
    assert!(atlas_slots(130, 3413, 4096).iter().product::<u32>() >= 130);
    assert!(atlas_slots(10, 4096, 4096).iter().product::<u32>() >= 10);
}
