//! Shared test support: a validated headless GPU, asset paths, golden-image comparison.
#![allow(dead_code)]
use std::path::PathBuf;
use voxen::vk::Gpu;

pub mod gi_scenes;
pub mod golden;
pub mod loader;
pub mod terrain;
pub mod voxel;
#[allow(unused_imports)]
pub use voxel::*;

/// Apt packages that provide a Vulkan device and validation on Debian.
pub const VULKAN_PACKAGES: &str = "mesa-vulkan-drivers libvulkan1 vulkan-validationlayers";

/// A headless GPU with validation + synchronization validation. `None` only when
/// VOXEN_SKIP_GPU_TESTS=1; otherwise a missing device fails the test naming the packages.
pub fn gpu() -> Option<Gpu> {
    if std::env::var("VOXEN_SKIP_GPU_TESTS").map(|v| v == "1").unwrap_or(false) {
        eprintln!("VOXEN_SKIP_GPU_TESTS=1: skipping GPU test");
        return None;
    }
    match Gpu::headless(true) {
        Ok(g) => Some(g),
        Err(e) => panic!("no Vulkan device with validation: {e}\ninstall the apt packages: {VULKAN_PACKAGES} (or set VOXEN_SKIP_GPU_TESTS=1)"),
    }
}

/// Fails the test if the validation layer reported any error (core or synchronization).
pub fn assert_clean(gpu: &Gpu) {
    let log = gpu.validation();
    let errors = log.errors();
    assert!(
        log.error_count() == 0,
        "{} validation error(s):\n{}",
        log.error_count(),
        errors.iter().map(|m| format!("{} {}", m.id_name, m.text)).collect::<Vec<_>>().join("\n")
    );
}

pub fn assets() -> Option<PathBuf> {
    let p = std::env::var("VOXEN_ASSETS").map(PathBuf::from).unwrap_or_else(|_| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/assets"));
    if p.is_dir() {
        Some(p)
    } else if std::env::var("CI").is_ok() {
        panic!("test assets missing at {} (CI must have ../shared/assets)", p.display());
    } else {
        eprintln!("notice: test assets not found at {}; skipping", p.display());
        None
    }
}

pub fn out_dir() -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-out");
    let _ = std::fs::create_dir_all(&p);
    p
}

/// A fresh temporary directory for one test.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("voxen_test_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// A fresh temp dir holding a copy of the project's `shaders/` (top level and `include/`), for
/// hot-reload tests that edit shader sources.
pub fn shader_copy(name: &str) -> PathBuf {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let dir = temp_dir(name);
    std::fs::create_dir_all(dir.join("include")).expect("dir");
    for sub in ["", "include"] {
        for e in std::fs::read_dir(src.join(sub)).expect("read").flatten() {
            if e.path().is_file() {
                std::fs::copy(e.path(), dir.join(sub).join(e.file_name())).expect("copy");
            }
        }
    }
    dir
}

/// Renders one frame of `scene` at `w`x`h` on a fresh headless renderer: the image and the passes
/// that ran (from the GPU timings).
pub fn render_with_passes(gpu: &Gpu, scene: &voxen::scene::Scene, s: &voxen::settings::RenderSettings, (w, h): (u32, u32)) -> (image::RgbaImage, Vec<voxen::graph::PassId>) {
    let mut hl = voxen::render::headless::Headless::new(gpu, w, h).expect("headless");
    hl.renderer.set_scene(scene, s).expect("upload");
    let img = hl.render(scene, s, 1).expect("render");
    let names = hl.renderer.gpu_timings().iter().map(|(p, _)| *p).collect();
    hl.finish().expect("finish");
    (img, names)
}

/// Pixels whose red, green or blue differ by more than `tol` levels between `a` and `b`.
pub fn changed_pixels(a: &image::RgbaImage, b: &image::RgbaImage, tol: i32) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > tol)).count()
}
