//! Device robustness: a device without geometry shaders, or without the fragment-stage storage
//! atomics the GPU voxelizer needs, still renders meshes; the voxel features that need the
//! missing one are off with one message naming it. The features are masked in device selection
//! (`InstanceOptions::masked_features`), so this runs on any device.
mod common;
use glam::DVec3;
use voxen::render::headless::Headless;
use voxen::scene::{demo_scene, Scene, SceneVolume};
use voxen::settings::{RenderSettings, VoxelRenderMode};
use voxen::vk::{Gpu, InstanceOptions};
use voxen::voxel::grid::DensityGrid;

fn masked_gpu(masked: &[&str]) -> Gpu {
    let opts = InstanceOptions { validation: true, sync_validation: true, window_extensions: vec![], masked_features: masked.iter().map(|s| s.to_string()).collect() };
    Gpu::new(&opts, false).expect("a device with features masked")
}

/// The demo with a solid 16³ scalar ball in front of the camera's target.
fn scene_with_volume() -> Scene {
    let mut s = demo_scene();
    let g = DensityGrid::from_fn([16, 16, 16], |p| {
        let d = DVec3::new(p[0] as f64 - 7.5, p[1] as f64 - 7.5, p[2] as f64 - 7.5).length();
        if d < 7.0 { 1.0 } else { 0.0 }
    });
    s.volumes.push(SceneVolume::from_density("ball", &g, DVec3::new(-0.75, 0.5, -0.75), DVec3::splat(0.1)).expect("volume"));
    s
}

fn render(gpu: &Gpu, scene: &Scene, settings: &RenderSettings) -> image::RgbaImage {
    let mut h = Headless::new(gpu, 96, 64).expect("headless");
    h.renderer.set_scene(scene, settings).expect("upload");
    h.render(scene, settings, 2).expect("render")
}

#[test]
fn without_geometry_shaders_meshes_render_and_voxels_degrade() {
    let Some(full) = common::gpu() else { return };
    let gpu = masked_gpu(&["geometryShader"]);
    let f = gpu.device().features;
    assert!(!f.geometry_shader && f.fragment_stores_and_atomics);
    let msg = f.disabled_message().expect("a message");
    assert!(msg.contains("geometryShader") && msg.contains("voxel cubes") && msg.contains("GPU voxelizer"), "{msg}");
    assert!(full.device().features.disabled_message().is_none(), "the unmasked device has every feature");

    // Meshes: the same image as on the full device.
    let demo = demo_scene();
    let plain = RenderSettings::default();
    let a = render(&gpu, &demo, &plain);
    let b = render(&full, &demo, &plain);
    assert_eq!(common::changed_pixels(&a, &b, 8), 0, "meshes differ on the masked device");

    // Cubes fall back to the ray march: the volume is drawn, as the ray march draws it.
    let vs = scene_with_volume();
    let mut cubes = plain.clone();
    cubes.voxel.mode = VoxelRenderMode::Cubes;
    let mut off = plain.clone();
    off.voxel.mode = VoxelRenderMode::Off;
    let mut march = plain.clone();
    march.voxel.mode = VoxelRenderMode::RayMarch;
    let with_cubes = render(&gpu, &vs, &cubes);
    let without = render(&gpu, &vs, &off);
    assert!(common::changed_pixels(&with_cubes, &without, 8) > 50, "the volume is not drawn without geometry shaders");
    let marched = render(&gpu, &vs, &march);
    assert_eq!(common::changed_pixels(&with_cubes, &marched, 8), 0, "cubes mode should fall back to the ray march");

    // GPU voxelization: refused with the feature named; the frame still renders the meshes.
    let mut gv = plain.clone();
    gv.gpu_voxels.enabled = true;
    let mut h = Headless::new(&gpu, 96, 64).expect("headless");
    h.renderer.set_scene(&demo, &gv).expect("upload");
    let img = h.render(&demo, &gv, 2).expect("render without the voxelizer");
    let (_, err) = h.renderer.gpu_voxel_error().expect("the voxelizer's absence is reported");
    assert!(err.contains("geometryShader"), "{err}");
    assert!(h.renderer.gpu_voxels().is_none());
    assert_eq!(common::changed_pixels(&img, &b, 8), 0, "meshes change when GPU voxelization is unavailable");
    drop(h);
    common::assert_clean(&gpu);
    common::assert_clean(&full);
}

#[test]
fn without_fragment_atomics_only_the_voxelizer_is_off() {
    let Some(_) = common::gpu() else { return };
    let gpu = masked_gpu(&["fragmentStoresAndAtomics"]);
    let f = gpu.device().features;
    assert!(f.geometry_shader && !f.fragment_stores_and_atomics);
    assert_eq!(f.missing_for_voxel_raster(), Vec::<&str>::new());
    let msg = f.disabled_message().expect("a message");
    assert!(msg.contains("fragmentStoresAndAtomics") && !msg.contains("cubes"), "{msg}");
    let vs = scene_with_volume();
    let mut s = RenderSettings::default();
    s.voxel.mode = VoxelRenderMode::Cubes;
    s.gpu_voxels.enabled = true;
    let mut h = Headless::new(&gpu, 96, 64).expect("headless");
    h.renderer.set_scene(&vs, &s).expect("upload");
    h.render(&vs, &s, 2).expect("render");
    let live: Vec<_> = h.renderer.gpu_timings().iter().map(|(p, _)| p.to_string()).collect();
    assert!(live.iter().any(|p| p.starts_with("voxel_raster")), "cubes are drawn with geometry shaders: {live:?}");
    let (_, err) = h.renderer.gpu_voxel_error().expect("voxelizer refused");
    assert!(err.contains("fragmentStoresAndAtomics"), "{err}");
    drop(h);
    common::assert_clean(&gpu);
}

#[test]
fn masking_an_unknown_feature_is_an_error_naming_it() {
    let Some(_) = common::gpu() else { return };
    let opts = InstanceOptions { validation: false, sync_validation: false, window_extensions: vec![], masked_features: vec!["warpDrive".into()] };
    let e = Gpu::new(&opts, false).err().expect("refused").to_string();
    assert!(e.contains("warpDrive") && e.contains("geometryShader"), "{e}");
}
