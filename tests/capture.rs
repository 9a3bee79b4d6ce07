//! RenderDoc in-app capture of frame N, headless and in the viewer (needs the librenderdoc
//! package, which scripts/install-deps.sh installs).
mod common;
use std::process::Command;

fn rdc_files(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    std::fs::read_dir(dir).map(|d| d.flatten().map(|e| e.path()).filter(|p| p.extension().map(|e| e == "rdc").unwrap_or(false)).collect()).unwrap_or_default()
}

#[test]
fn headless_capture_of_frame_two_writes_an_rdc() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("capture_headless");
    let out = Command::new(env!("CARGO_BIN_EXE_voxen"))
        .current_dir(&dir)
        .args(["render", "demo", "--frames", "3", "--capture-frame", "2", "--size", "64x48", "--out", "c.png"])
        .output()
        .expect("run");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("RenderDoc capture of frame 2"), "{stdout}");
    let files = rdc_files(&dir);
    assert_eq!(files.len(), 1, "{files:?}");
    assert!(std::fs::metadata(&files[0]).expect("rdc").len() > 10_000);
}

#[test]
fn capture_frame_outside_the_run_is_an_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_voxen")).args(["render", "--frames", "2", "--capture-frame", "5"]).output().expect("run");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--capture-frame 5"));
}
