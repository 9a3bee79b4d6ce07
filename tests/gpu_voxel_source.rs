//! The GPU voxel source inside the frame (settings.gpu_voxels): the scene's meshes voxelized on
//! the GPU and drawn by the voxel passes with no CPU readback. Checks: the Duck's in-frame
//! voxelization covers the same pixels as the CPU-voxelized Duck (ray march and cubes) and
//! matches the readback path; auto-refresh follows a moved mesh while on-demand mode keeps the
//! old voxels until requested; the pass list per frame; an unsupported resolution is an error
//! that leaves the previous volume drawn; a golden.
mod common;
use common::voxel::{coverage, iou};
use glam::DVec3;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::render::passes::voxelize_gpu::{VoxelizeGpuPass, VoxelizeGpuSettings};
use voxen::render::voxel_volume::VoxelVolume;
use voxen::scene::{load_scene_blocking, Camera, Scene, SceneVolume};
use voxen::settings::{DebugChannel, DepthRange, GpuVoxelSettings, RenderSettings, View, VoxelRenderMode, VoxelRenderSettings};

const W: u32 = 160;
const H: u32 = 120;
const RES: u32 = 48;

fn settings(mode: VoxelRenderMode, auto_refresh: bool) -> RenderSettings {
    RenderSettings {
        voxel: VoxelRenderSettings { mode, ..Default::default() },
        gpu_voxels: GpuVoxelSettings { enabled: true, resolution: RES, auto_refresh, hide_meshes: true, ..Default::default() },
        ..Default::default()
    }
}

fn view(mut s: RenderSettings, c: DebugChannel) -> RenderSettings {
    s.view = View::Xray(c);
    s.debug_depth_range = DepthRange(20.0);
    s
}

fn changed(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| (0..3).any(|k| (p[k] as i32 - q[k] as i32).abs() > 8)).count()
}

fn with_camera(mut scene: Scene, c: DVec3, r: f64) -> Scene {
    scene.cameras.push(Camera::look_at("cam", c + DVec3::new(0.3, 0.5, 1.0).normalize() * r * 2.2, c, 60f32.to_radians()));
    scene.active_camera = scene.cameras.len() - 1;
    scene.main_camera = scene.active_camera;
    scene.add_default_lighting_and_camera();
    scene
}

/// The Duck with a camera; and its bounds (centre, radius) for placing other scenes' cameras.
fn duck() -> Option<(Scene, DVec3, f64)> {
    let assets = common::assets()?;
    let scene = load_scene_blocking(&assets.join("gltf_samples/Duck/glTF/Duck.gltf")).expect("duck");
    let (c, r) = (scene.bounds().center(), scene.bounds().radius());
    Some((with_camera(scene, c, r), c, r))
}

/// A scene holding only `volume`, seen from the Duck's camera.
fn volume_scene(volume: SceneVolume, c: DVec3, r: f64) -> Scene {
    let mut s = Scene::new("volume");
    s.volumes.push(volume);
    with_camera(s, c, r)
}

fn passes(h: &Headless) -> Vec<PassId> {
    h.renderer.gpu_timings().iter().map(|(p, _)| *p).collect()
}

#[test]
fn in_frame_duck_matches_cpu_and_readback_voxelizations() {
    let Some(gpu) = common::gpu() else { return };
    let Some((scene, c, r)) = duck() else { return };
    // CPU voxelization at the same resolution, placed by its own (identical) mapping.
    let inputs = voxen::voxel::input::from_scene(&scene);
    let opts = voxen::voxel::voxelize::VoxelizeOptions { resolution: voxen::voxel::voxelize::Resolution::Cube(RES), ..Default::default() };
    let cpu = voxen::voxel::voxelize::voxelize(&inputs, &opts).expect("cpu voxelize");
    let f = |v: [f32; 3]| DVec3::from(v.map(f64::from));
    let cpu_scene = volume_scene(SceneVolume::from_voxels("cpu", &cpu.voxels, f(cpu.mapping.origin), f(cpu.mapping.voxel_size)).expect("volume"), c, r);
    // The readback path: the same GPU voxelizer, read back and uploaded as RGBA8.
    let shaders = voxen::shaders::ShaderLibrary::builtin().expect("shaders");
    let pass = VoxelizeGpuPass::new(&gpu, &shaders).expect("pass");
    let geometry = pass.upload(&gpu, &inputs).expect("upload");
    let mapping = geometry.mapping(RES).expect("mapping");
    assert_eq!(mapping, cpu.mapping);
    let volume = VoxelVolume::new(&gpu, "rb", mapping.dims).expect("volume");
    let mut exec = voxen::graph::Executor::new(&gpu, 1).expect("executor");
    let run = pass.run_blocking(&gpu, &mut exec, &geometry, &volume, mapping, &VoxelizeGpuSettings::default(), true).expect("voxelize");
    let rb_scene = volume_scene(run.readback.expect("readback").to_scene_volume("rb", &mapping).expect("volume"), c, r);
    gpu.wait_idle().expect("idle");

    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &RenderSettings::default()).expect("upload");
    let mut ref_h = Headless::new(&gpu, W, H).expect("headless");
    for mode in [VoxelRenderMode::RayMarch, VoxelRenderMode::Cubes] {
        let s = settings(mode, false);
        let plain = RenderSettings { voxel: s.voxel, ..Default::default() };
        let gpu_depth = h.render(&scene, &view(s, DebugChannel::Depth), 1).expect("render");
        if mode == VoxelRenderMode::RayMarch {
            assert!(passes(&h).contains(&PassId::Voxelize), "the first frame voxelizes");
        }
        ref_h.renderer.set_scene(&cpu_scene, &plain).expect("upload");
        let cpu_depth = ref_h.render(&cpu_scene, &view(plain, DebugChannel::Depth), 1).expect("render");
        let (a, b) = (coverage(&gpu_depth), coverage(&cpu_depth));
        let n = a.iter().filter(|&&x| x).count();
        assert!(n > 1500, "{mode:?}: the voxel duck covers the view ({n} pixels)");
        let j = iou(&a, &b);
        println!("{mode:?}: in-frame vs CPU silhouette IoU {j:.4} ({n} pixels)");
        assert!(j > 0.95, "{mode:?}: in-frame GPU vs CPU voxel silhouette IoU {j:.4}");
        // Against the readback path (same voxels; RGBA16F linear vs RGBA8 sRGB colour).
        let gpu_alb = h.render(&scene, &view(s, DebugChannel::Albedo), 1).expect("render");
        ref_h.renderer.set_scene(&rb_scene, &plain).expect("upload");
        let rb_alb = ref_h.render(&rb_scene, &view(plain, DebugChannel::Albedo), 1).expect("render");
        let stats = common::golden::flip_pair(&format!("gpu_voxels_vs_readback_{mode:?}"), &gpu_alb, &rb_alb);
        let differ = changed(&gpu_alb, &rb_alb);
        println!("{mode:?}: in-frame vs readback albedo: mean FLIP {:.5}, {differ} pixels differ by > 8/255", stats.mean);
        assert!(stats.mean < 0.01 && differ < 20, "{mode:?}: in-frame vs readback: FLIP {:.4}, {differ} pixels", stats.mean);
    }
    let fin = h.render(&scene, &settings(VoxelRenderMode::RayMarch, false), 1).expect("render");
    h.finish().expect("finish");
    ref_h.finish().expect("finish");
    common::golden::check("gpu_voxels_duck_march", &fin, 0.03).unwrap_or_else(|e| panic!("{e}"));
    common::assert_clean(&gpu);
}

#[test]
fn auto_refresh_follows_a_moved_mesh_and_on_demand_waits_for_a_request() {
    let Some(gpu) = common::gpu() else { return };
    let Some((scene, _, _)) = duck() else { return };
    let mut moved = scene.clone();
    let shift = scene.bounds().extent().x * 0.3;
    moved.models[0].base.translation.x += shift;
    for auto in [true, false] {
        let s = view(settings(VoxelRenderMode::RayMarch, auto), DebugChannel::Depth);
        let mut h = Headless::new(&gpu, W, H).expect("headless");
        h.renderer.set_scene(&scene, &s).expect("upload");
        let before = h.render(&scene, &s, 1).expect("render");
        let after = h.render(&moved, &s, 1).expect("render");
        let n = changed(&before, &after);
        if auto {
            assert!(n > 300, "auto-refresh: the voxels follow the moved mesh ({n} pixels changed)");
            // Moving it back restores the first image.
            let back = h.render(&scene, &s, 1).expect("render");
            assert!(changed(&before, &back) < 10, "auto-refresh: moving back restores the voxels");
        } else {
            assert_eq!(n, 0, "on demand: the old voxels stay until requested");
            h.renderer.request_revoxelize();
            let requested = h.render(&moved, &s, 1).expect("render");
            let m = changed(&before, &requested);
            assert!(m > 300, "on demand: the requested frame re-voxelizes the moved mesh ({m} pixels changed)");
        }
        h.finish().expect("finish");
    }
    common::assert_clean(&gpu);
}

#[test]
fn voxelize_pass_per_frame_follows_the_settings() {
    let Some(gpu) = common::gpu() else { return };
    let Some((scene, _, _)) = duck() else { return };
    let count = |names: &[PassId], p: PassId| names.iter().filter(|n| **n == p).count();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &RenderSettings::default()).expect("upload");
    // Off: no pass of the source at all.
    let off = RenderSettings { gpu_voxels: GpuVoxelSettings { enabled: false, ..settings(VoxelRenderMode::RayMarch, true).gpu_voxels }, ..settings(VoxelRenderMode::RayMarch, true) };
    for _ in 0..2 {
        h.render(&scene, &off, 1).expect("render");
        let names = passes(&h);
        assert!(!names.iter().any(|n| matches!(n, PassId::VoxelizeClear | PassId::Voxelize | PassId::VoxelConvert | PassId::VolumeMarch)), "{names:?}");
    }
    assert!(h.renderer.gpu_voxels().is_none(), "a disabled source allocates nothing");
    // Auto-refresh: one voxelization (and one conversion) every frame.
    let auto = settings(VoxelRenderMode::RayMarch, true);
    for _ in 0..3 {
        h.render(&scene, &auto, 1).expect("render");
        let names = passes(&h);
        // The source's build is the frame's first volume build (the duck scene has no volumes).
        for p in [PassId::VoxelizeClear, PassId::Voxelize, PassId::VoxelConvert, PassId::VolumeOccupancy(0), PassId::VolumeOccupancyCoarse(0), PassId::VoxelFaces(0), PassId::VolumeMarch] {
            assert_eq!(count(&names, p), 1, "auto-refresh: {p} once per frame: {names:?}");
        }
    }
    // On demand: only on the requested frame (the source already holds a voxelization).
    let demand = settings(VoxelRenderMode::RayMarch, false);
    let mut runs = Vec::new();
    for f in 0..4 {
        if f == 2 {
            h.renderer.request_revoxelize();
        }
        h.render(&scene, &demand, 1).expect("render");
        let names = passes(&h);
        assert_eq!(count(&names, PassId::VolumeMarch), 1, "the voxels are drawn every frame: {names:?}");
        runs.push(count(&names, PassId::Voxelize));
    }
    assert_eq!(runs, vec![0, 0, 1, 0], "on demand: voxelize only on the requested frame");
    h.finish().expect("finish");
    common::assert_clean(&gpu);
}

#[test]
fn unsupported_resolution_is_an_error_and_the_previous_volume_stays() {
    let Some(gpu) = common::gpu() else { return };
    let Some((scene, _, _)) = duck() else { return };
    let max = gpu.limits().max_image_dimension3_d;
    let s = view(settings(VoxelRenderMode::RayMarch, false), DebugChannel::Depth);
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let good = h.render(&scene, &s, 1).expect("render");
    let e = h.renderer.set_gpu_voxel_source(&scene, max + 1, None).expect_err("too large").to_string();
    assert!(e.contains("maxImageDimension3D") && e.contains(&(max + 1).to_string()), "{e}");
    assert_eq!(h.renderer.gpu_voxels().map(|v| v.resolution), Some(RES), "the previous source stays");
    // Through the settings: the frame still renders (no panic, no error), with the old voxels.
    let big = RenderSettings { gpu_voxels: GpuVoxelSettings { resolution: max + 1, ..s.gpu_voxels }, ..s };
    h.renderer.request_revoxelize();
    let still = h.render(&scene, &big, 1).expect("a frame with an unsupported resolution still renders");
    let err = h.renderer.gpu_voxel_error().cloned().expect("the error is kept for the UI");
    assert_eq!(err.0, max + 1);
    assert!(err.1.contains("maxImageDimension3D"), "{}", err.1);
    assert!(changed(&good, &still) < 10, "the previous volume is still drawn");
    h.finish().expect("finish");
    common::assert_clean(&gpu);
}

/// The original's voxelizer volume in front of the main camera: a cube of `volume_size` with
/// the eye on its near face, `resolution`^3 voxels, moved with the camera when re-voxelized; it
/// voxelizes a different part of the scene than the grid fitted to the meshes.
#[test]
fn voxelizer_volume_in_front_of_the_main_camera() {
    let Some(gpu) = common::gpu() else { return };
    let mut scene = voxen::scene::demo::demo_scene();
    let fit = settings(VoxelRenderMode::RayMarch, true);
    let mut placed = fit;
    placed.gpu_voxels.placement = voxen::settings::VoxelizerPlacement::InFrontOfCamera;
    placed.gpu_voxels.volume_size = 4.0;
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &fit).expect("upload");
    let fit_img = h.render(&scene, &fit, 1).expect("render");
    let fitted = h.renderer.gpu_voxel_mapping().expect("a voxel source");
    let img = h.render(&scene, &placed, 1).expect("render");
    let m = h.renderer.gpu_voxel_mapping().expect("a voxel source");
    let (min, side) = placed.gpu_voxels.camera_box(scene.main_camera().unwrap()).unwrap();
    assert_eq!(m.dims, [RES; 3], "a cube of resolution^3 voxels");
    assert_eq!(m.origin, min);
    assert!((m.voxel_size[0] - side / RES as f32).abs() < 1e-6, "{:?}", m.voxel_size);
    assert_ne!(m, fitted);
    // The developer UI's "show voxelizer volume" plans the same grids on the CPU.
    assert_eq!(voxen::render::gpu_voxels::planned_mapping(&scene, &fit.gpu_voxels), Some(fitted), "the planned fitted grid is not the renderer's");
    assert_eq!(voxen::render::gpu_voxels::planned_mapping(&scene, &placed.gpu_voxels), Some(m), "the planned cube is not the renderer's");
    let differ = changed(&img, &fit_img);
    eprintln!("in front of the camera (side 4, {RES}^3) vs fitted ({:?}): {differ} px differ ({W}x{H})", fitted.dims);
    assert!(differ > (W * H / 50) as usize, "the placed volume draws what the fitted one does ({differ} px)");
    // The camera moves: the next voxelization (auto-refresh) moves the cube with it.
    let main = scene.main_camera;
    scene.cameras[main].position.x += 1.0;
    h.render(&scene, &placed, 1).expect("render");
    let moved = h.renderer.gpu_voxel_mapping().unwrap();
    assert!((moved.origin[0] - (min[0] + 1.0)).abs() < 1e-4 && moved.origin[1] == min[1], "{:?} vs {min:?}", moved.origin);
    h.finish().expect("finish");
    common::assert_clean(&gpu);
}
