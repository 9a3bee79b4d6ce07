//! The command line: documented errors and exit codes, headless output, help.
mod common;
use std::process::Command;

fn voxen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_voxen"))
}

fn gpu_allowed() -> bool {
    common::gpu().is_some()
}

#[test]
fn missing_scene_file_exits_2_naming_the_file() {
    if !gpu_allowed() {
        return;
    }
    let out = voxen().args(["render", "/nonexistent/dir/scene.gltf", "--size", "32x32", "--out"]).arg(common::temp_dir("missing").join("x.png")).output().expect("run");
    assert_eq!(out.status.code(), Some(2), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/dir/scene.gltf") && err.contains("not found"), "{err}");
}

#[test]
fn malformed_gltf_exits_2_with_reason() {
    if !gpu_allowed() {
        return;
    }
    let dir = common::temp_dir("malformed");
    let f = dir.join("broken.gltf");
    std::fs::write(&f, b"{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": [ ").expect("write");
    let out = voxen().arg("render").arg(&f).args(["--size", "32x32", "--out"]).arg(dir.join("x.png")).output().expect("run");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("broken.gltf"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_arguments_are_explained() {
    let out = voxen().args(["render", "--view", "bogus"]).output().expect("run");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown view 'bogus'") && err.contains("normal"), "{err}");
    let out = voxen().args(["render", "--size", "0x10"]).output().expect("run");
    assert!(String::from_utf8_lossy(&out.stderr).contains("1..=16384"));
    let out = voxen().args(["render", "--camera", "1,2"]).output().expect("run");
    assert!(String::from_utf8_lossy(&out.stderr).contains("x,y,z"));
}

#[test]
fn help_lists_every_command_and_render_option() {
    let out = voxen().arg("--help").output().expect("run");
    let s = String::from_utf8_lossy(&out.stdout);
    for c in ["view", "render", "info", "bench"] {
        assert!(s.contains(c), "--help lacks {c}: {s}");
    }
    let out = voxen().args(["render", "--help"]).output().expect("run");
    let s = String::from_utf8_lossy(&out.stdout);
    for o in ["--out", "--size", "--camera", "--look-at", "--view", "--frames", "--capture-frame", "--validate"] {
        assert!(s.contains(o), "render --help lacks {o}");
    }
}

#[test]
fn render_writes_a_png_of_the_requested_size_and_view() {
    if !gpu_allowed() {
        return;
    }
    let dir = common::temp_dir("render");
    let png = dir.join("depth.png");
    let out = voxen()
        .args(["render", "demo", "--size", "96x54", "--view", "depth", "--camera", "0,3,8", "--look-at", "0,0,0", "--frames", "2", "--out"])
        .arg(&png)
        .output()
        .expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(&png).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (96, 54));
    // Depth view: nearer (bottom, floor) is brighter than the sky (top).
    let top = img.get_pixel(48, 1)[0];
    let bottom = img.get_pixel(48, 52)[0];
    assert!(bottom > top, "bottom {bottom} top {top}");
}

#[test]
fn info_prints_device_limits_and_heaps() {
    if !gpu_allowed() {
        return;
    }
    let out = voxen().arg("info").output().expect("run");
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("device") && s.contains("maxImageDimension3D") && s.contains("heap 0"), "{s}");
}

#[test]
fn render_gpu_voxelize_draws_voxels_and_rejects_an_unsupported_resolution() {
    if !gpu_allowed() {
        return;
    }
    let Some(assets) = common::assets() else { return };
    let duck = assets.join("gltf_samples/Duck/glTF/Duck.gltf");
    let dir = common::temp_dir("gpu_voxelize");
    let out_png = dir.join("duck.png");
    let out = voxen().arg("render").arg(&duck).args(["--gpu-voxelize", "32", "--voxels-only", "--voxel-mode", "cubes", "--size", "64x48", "--out"]).arg(&out_png).output().expect("run");
    let so = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    assert!(so.contains("voxelize_gpu") && so.contains("voxel_convert") && so.contains("voxel_raster"), "{so}");
    let img = image::open(&out_png).expect("png").to_rgba8();
    // Duck yellow where the voxels are drawn.
    let yellow = img.pixels().filter(|p| p[0] > 120 && p[1] > 100 && p[2] < 60).count();
    assert!(yellow > 100, "{yellow} yellow pixels");
    let out = voxen().arg("render").arg(&duck).args(["--gpu-voxelize", "100000", "--size", "32x32", "--out"]).arg(dir.join("bad.png")).output().expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("--gpu-voxelize 100000") && err.contains("maxImageDimension3D"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
