//! `voxen info SCENE`: a scene builds only what it needs, measured by the command's report
//! (pipelines created, passes run, draws, live GPU allocations).
mod common;
use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// Runs `voxen info ARGS --json` (debug build: validation and synchronization validation on;
/// a validation error fails the command) and returns the report.
fn info(name: &str, args: &[&str]) -> Option<Value> {
    common::gpu()?;
    let json = common::temp_dir(name).join("info.json");
    let out = Command::new(env!("CARGO_BIN_EXE_voxen")).arg("info").args(args).args(["--size", "96x64", "--json"]).arg(&json).output().expect("run voxen");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "voxen info {args:?} failed:\n{text}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("pipelines") && text.contains("gpu memory"), "{text}");
    Some(serde_json::from_str(&std::fs::read_to_string(&json).expect("json written")).expect("valid json"))
}

fn strings(v: &Value, key: &str) -> Vec<String> {
    v[key].as_array().unwrap_or_else(|| panic!("{key} missing")).iter().map(|s| s.as_str().expect("string").to_string()).collect()
}

fn named(list: &[String], prefixes: &[&str]) -> Vec<String> {
    list.iter().filter(|n| prefixes.iter().any(|p| n.starts_with(p))).cloned().collect()
}

const VOXEL_PIPELINES: [&str; 3] = ["volume", "voxel", "point"];

#[test]
fn a_mesh_only_scene_creates_no_voxel_or_point_pipelines_or_resources() {
    let Some(r) = info("mesh_only", &["demo"]) else { return };
    assert_eq!(strings(&r, "pass_groups"), Vec::<String>::new());
    let pipelines = strings(&r, "pipelines");
    assert!(pipelines.iter().any(|p| p.starts_with("gbuffer")), "{pipelines:?}");
    assert_eq!(named(&pipelines, &VOXEL_PIPELINES), Vec::<String>::new(), "voxel/point pipelines created for a mesh-only scene");
    assert_eq!(named(&strings(&r, "gpu_allocations"), &["volume", "gpu_voxels", "points", "terrain"]), Vec::<String>::new());
    assert!(r["draws"].as_u64().unwrap() > 0);
    assert!(r["cpu_bytes"]["meshes"].as_u64().unwrap() > 0 && r["cpu_bytes"]["volumes"].as_u64() == Some(0));
}

#[test]
fn a_voxel_only_scene_runs_no_geometry_draw_and_builds_the_voxel_passes() {
    let Some(assets) = common::assets() else { return };
    let dat = assets.join("volumes/hydrogen_atom/hydrogenatom.dat");
    let Some(r) = info("voxel_only", &[dat.to_str().unwrap()]) else { return };
    assert_eq!(r["draws"].as_u64(), Some(0), "G-buffer geometry draws for a scene without meshes");
    assert_eq!(strings(&r, "pass_groups"), vec!["voxel".to_string()]);
    assert!(strings(&r, "passes_run").iter().any(|p| p == "volume_march"), "{r}");
    assert!(!named(&strings(&r, "gpu_allocations"), &["volume"]).is_empty());
    assert_eq!(named(&strings(&r, "pipelines"), &["point"]), Vec::<String>::new());
    assert!(r["cpu_bytes"]["volumes"].as_u64().unwrap() > 0);
}

#[test]
fn a_point_cloud_creates_only_the_point_passes() {
    let Some(assets) = common::assets() else { return };
    let ply = assets.join("pointcloud/stanford_bunny/bun000.ply");
    assert!(Path::new(&ply).is_file());
    let Some(r) = info("points_only", &[ply.to_str().unwrap()]) else { return };
    assert_eq!(strings(&r, "pass_groups"), vec!["points".to_string()]);
    let pipelines = strings(&r, "pipelines");
    assert_eq!(named(&pipelines, &["volume", "voxel"]), Vec::<String>::new());
    assert!(pipelines.iter().any(|p| p == "point_splat"), "{pipelines:?}");
}

#[test]
fn gpu_voxelization_creates_the_voxel_passes_on_demand() {
    let Some(r) = info("gpu_voxelize", &["demo", "--gpu-voxelize", "32"]) else { return };
    assert_eq!(strings(&r, "pass_groups"), vec!["voxel".to_string()]);
    assert!(strings(&r, "pipelines").iter().any(|p| p == "voxelize_gpu"));
    assert!(!named(&strings(&r, "gpu_allocations"), &["gpu_voxels"]).is_empty());
}

#[test]
fn a_disabled_effect_runs_no_pass_and_allocates_nothing() {
    let Some(low) = info("preset_low", &["demo", "--quality", "low"]) else { return };
    let Some(high) = info("preset_high", &["demo", "--quality", "high"]) else { return };
    // High runs SSAO and FXAA; low has both off.
    for (r, on) in [(&high, true), (&low, false)] {
        let run = strings(r, "passes_run");
        assert_eq!(run.iter().any(|p| p.starts_with("ssao")), on, "{run:?}");
        assert_eq!(run.iter().any(|p| p == "fxaa"), on, "{run:?}");
        assert_eq!(!named(&strings(r, "gpu_allocations"), &["ssao"]).is_empty(), on, "{:?}", strings(r, "gpu_allocations"));
    }
    let bytes = |r: &Value, k: &str| r[k].as_u64().unwrap();
    assert!(bytes(&low, "gpu_transient_bytes") < bytes(&high, "gpu_transient_bytes"));
    assert!(bytes(&low, "gpu_allocated_bytes") < bytes(&high, "gpu_allocated_bytes"));
}
