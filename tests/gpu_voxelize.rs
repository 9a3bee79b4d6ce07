//! GPU voxelizer (geometry-shader conservative voxelization) against the CPU exact voxelizer:
//! same inputs, same `GridMapping`; the GPU set must contain every CPU voxel (0 false
//! negatives) and its extra voxels (false positives) stay under a stated bound.
mod common;
use std::mem::offset_of;
use std::path::Path;
use voxen::gpu_types::VoxelizePush;
use voxen::graph::Executor;
use voxen::render::passes::voxelize_gpu::{VoxelizeGpuPass, VoxelizeGpuSettings};
use voxen::render::voxel_volume::VoxelVolume;
use voxen::shaders::ShaderLibrary;
use voxen::voxel::input::load_model;
use voxen::voxel::storage::VoxelRead;
use voxen::voxel::voxelize::{voxelize, Resolution, VoxelizeOptions};
use voxen::vk::Gpu;

/// Largest accepted false-positive share (GPU voxels not in the CPU set / CPU voxel count).
/// Measured on lavapipe: at most 0.22% (Suzanne 128^3; Duck ~0.2%, Sponza 0.023%); the bound
/// leaves about 4x margin.
const MAX_FALSE_POSITIVE_SHARE: f64 = 0.01;

struct Agreement {
    cpu: usize,
    gpu: usize,
    false_negatives: usize,
    false_positives: usize,
    color_diff: f64,
}

fn agreement(gpu: &Gpu, pass: &VoxelizeGpuPass, exec: &mut Executor, name: &str, path: &Path, resolutions: &[u32]) -> Vec<(u32, Agreement)> {
    let inputs = load_model(path).unwrap_or_else(|e| panic!("{name}: {e}"));
    let geometry = pass.upload(gpu, &inputs).expect("upload");
    let tris: usize = inputs.iter().map(|m| m.triangle_count()).sum();
    let mut out = Vec::new();
    for &n in resolutions {
        let t = std::time::Instant::now();
        let cpu = voxelize(&inputs, &VoxelizeOptions { resolution: Resolution::Cube(n), ..Default::default() }).expect("cpu voxelize");
        let cpu_s = t.elapsed().as_secs_f64();
        // The GPU uses the CPU's mapping itself; the pass's own fit must agree with it.
        assert_eq!(geometry.mapping(n).expect("mapping"), cpu.mapping, "{name} {n}: grid mappings differ");
        let volume = VoxelVolume::new(gpu, "test.volume", cpu.mapping.dims).expect("volume");
        let t = std::time::Instant::now();
        let run = pass.run_blocking(gpu, exec, &geometry, &volume, cpu.mapping, &VoxelizeGpuSettings::default(), true).expect("gpu voxelize");
        let gpu_s = t.elapsed().as_secs_f64();
        let rb = run.readback.expect("readback");
        let mut fneg = 0;
        let mut both = 0usize;
        let mut diff = 0.0;
        cpu.voxels.for_each_occupied(&mut |p, v| match rb.voxel(p) {
            None => fneg += 1,
            Some(g) => {
                both += 1;
                diff += (0..3).map(|k| (g.rgba[k] as f64 - v.rgba[k] as f64).abs()).sum::<f64>() / 3.0;
            }
        });
        let a = Agreement {
            cpu: cpu.voxels.count(),
            gpu: rb.count(),
            false_negatives: fneg,
            false_positives: rb.count() - both,
            color_diff: if both > 0 { diff / both as f64 } else { 0.0 },
        };
        println!(
            "agreement {name:<16} {n:>4}^3 dims {:?} tris {tris:>7}: cpu {:>8} gpu {:>8} FN {:>3} FP {:>6} ({:.3}%) mean |drgb| {:.1}/255  cpu {:.2}s gpu(wall, incl. readback) {:.2}s gpu pass {:.2} ms",
            cpu.mapping.dims,
            a.cpu,
            a.gpu,
            a.false_negatives,
            a.false_positives,
            100.0 * a.false_positives as f64 / a.cpu.max(1) as f64,
            a.color_diff,
            cpu_s,
            gpu_s,
            run.voxelize_ms
        );
        out.push((n, a));
        drop(volume);
        gpu.wait_idle().expect("idle");
    }
    out
}

fn check(name: &str, results: &[(u32, Agreement)]) {
    for (n, a) in results {
        assert!(a.cpu > 0, "{name} {n}: empty CPU set");
        assert_eq!(a.false_negatives, 0, "{name} {n}^3: {} CPU voxels missing from the GPU set", a.false_negatives);
        let share = a.false_positives as f64 / a.cpu as f64;
        assert!(share <= MAX_FALSE_POSITIVE_SHARE, "{name} {n}^3: {} false positives = {:.3}% of {} (bound {:.1}%)", a.false_positives, share * 100.0, a.cpu, MAX_FALSE_POSITIVE_SHARE * 100.0);
    }
}

fn setup() -> Option<(Gpu, VoxelizeGpuPass, Executor, std::path::PathBuf)> {
    let gpu = common::gpu()?;
    let assets = common::assets()?;
    let shaders = ShaderLibrary::builtin().expect("shaders");
    let pass = VoxelizeGpuPass::new(&gpu, &shaders).expect("pipeline");
    let exec = Executor::new(&gpu, 1).expect("executor");
    Some((gpu, pass, exec, assets))
}

#[test]
fn gltf_samples_gpu_set_contains_cpu_set() {
    let Some((gpu, pass, mut exec, assets)) = setup() else { return };
    let models = ["Box", "Duck", "BoxTextured", "SimpleMeshes", "Suzanne", "Avocado", "CesiumMilkTruck"];
    for m in models {
        let path = assets.join(format!("gltf_samples/{m}/glTF/{m}.gltf"));
        let r = agreement(&gpu, &pass, &mut exec, m, &path, &[64, 128, 256]);
        check(m, &r);
        if m == "Box" {
            // One constant colour: the averages must agree closely.
            for (n, a) in &r {
                assert!(a.color_diff <= 2.0, "Box {n}: mean colour difference {}", a.color_diff);
            }
        }
    }
    drop((pass, exec));
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}

#[test]
fn sponza_gpu_set_contains_cpu_set() {
    let Some((gpu, pass, mut exec, assets)) = setup() else { return };
    let path = assets.join("sponza_dabrovic_obj/sponza.obj");
    let r = agreement(&gpu, &pass, &mut exec, "Sponza", &path, &[64, 128, 256]);
    check("Sponza", &r);
    drop((pass, exec));
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}

#[test]
fn resolution_above_device_limit_is_a_clear_error() {
    let Some(gpu) = common::gpu() else { return };
    let max = gpu.limits().max_image_dimension3_d;
    let err = VoxelVolume::new(&gpu, "too_big", [max + 1, 8, 8]).err().expect("must fail").to_string();
    assert!(err.contains(&(max + 1).to_string()) && err.contains(&max.to_string()) && err.contains("maxImageDimension3D"), "{err}");
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}

#[test]
fn voxelize_push_matches_glsl() {
    // Offsets of the GLSL mirror, as reflected from the compiled vertex shader.
    let r = rspirv_reflect::Reflection::new_from_spirv(voxen::shaders::gen::voxelize_vert::SPIRV).expect("reflect");
    let pc = r.get_push_constant_range().expect("push range").expect("has push constants");
    assert_eq!((pc.offset + pc.size) as usize, std::mem::size_of::<VoxelizePush>());
    assert_eq!(
        [offset_of!(VoxelizePush, origin), offset_of!(VoxelizePush, voxel_size), offset_of!(VoxelizePush, dims), offset_of!(VoxelizePush, base_color), offset_of!(VoxelizePush, flags)],
        [0, 16, 32, 48, 64]
    );
}

#[test]
fn revoxelize_on_demand_clears_inside_the_graph() {
    let Some((gpu, pass, mut exec, assets)) = setup() else { return };
    let inputs = load_model(&assets.join("gltf_samples/Duck/glTF/Duck.gltf")).expect("duck");
    let geometry = pass.upload(&gpu, &inputs).expect("upload");
    let mapping = geometry.mapping(64).expect("mapping");
    let volume = VoxelVolume::new(&gpu, "test.volume", mapping.dims).expect("volume");
    let s = VoxelizeGpuSettings { resolution: 64, ..Default::default() };
    assert!(!s.should_run(false) && s.should_run(true));
    assert!(VoxelizeGpuSettings { auto_refresh: true, ..s.clone() }.should_run(false));
    // Without readback (volume exported for shader reads), then twice with readback: the clear
    // pass must reset the counts, so both readbacks are identical.
    pass.run_blocking(&gpu, &mut exec, &geometry, &volume, mapping, &s, false).expect("run");
    let a = pass.run_blocking(&gpu, &mut exec, &geometry, &volume, mapping, &s, true).expect("run").readback.expect("rb");
    let b = pass.run_blocking(&gpu, &mut exec, &geometry, &volume, mapping, &s, true).expect("run").readback.expect("rb");
    assert!(a.count() > 0);
    let occ = |r: &voxen::render::voxel_volume::VolumeReadback| r.color.iter().map(|&c| c != 0).collect::<Vec<_>>();
    assert_eq!(occ(&a), occ(&b), "re-voxelization changed the occupancy");
    assert_eq!(a.color.iter().map(|c| c >> 24).collect::<Vec<_>>(), b.color.iter().map(|c| c >> 24).collect::<Vec<_>>(), "hit counts accumulate across runs");
    assert_eq!(a.to_brickmap().count(), a.count());
    drop((volume, geometry, pass, exec));
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}

/// The voxelizer takes its coverage from VK_EXT_conservative_rasterization exactly when the device
/// enabled it (the agreement tests above then check that path); asking for conservative
/// rasterization on a device without it is an error naming the extension, not a silent fallback.
#[test]
fn conservative_rasterization_path_follows_the_device() {
    let Some(gpu) = common::gpu() else { return };
    let shaders = ShaderLibrary::builtin().expect("shaders");
    let pass = VoxelizeGpuPass::new(&gpu, &shaders).expect("voxelize pass");
    let hw = gpu.device().features.conservative_rasterization;
    assert_eq!(pass.hardware_conservative, hw);
    eprintln!("voxelizer coverage on {}: {}", gpu.device().name(), if hw { "hardware conservative rasterization" } else { "geometry-shader enlargement" });
    if !hw {
        let vert = shaders.get(voxen::shaders::gen::fullscreen_vert::FILE).expect("vert");
        let desc = voxen::vk::GraphicsDesc { conservative: true, ..voxen::vk::GraphicsDesc::new("needs_conservative", vert) };
        let err = voxen::vk::Pipeline::graphics(&gpu, &desc).err().expect("conservative pipeline without the extension must fail");
        assert!(err.to_string().contains("VK_EXT_conservative_rasterization"), "{err}");
    }
    drop(pass);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}
