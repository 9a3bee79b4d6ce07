//! The viewer in a real window under Xvfb: resizes, a minimise (0x0) and a restore, validation
//! and synchronization validation clean (the debug build always validates and the viewer exits
//! non-zero on any validation error).
mod common;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

struct Xvfb(Child);
impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn start_xvfb() -> (Xvfb, String) {
    for n in 90..120 {
        let lock = format!("/tmp/.X{n}-lock");
        if std::path::Path::new(&lock).exists() {
            continue;
        }
        let display = format!(":{n}");
        let child = Command::new("Xvfb")
            .args([display.as_str(), "-screen", "0", "1024x768x24", "-nolisten", "tcp"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start Xvfb ({e}); install the apt package xvfb"));
        let sock = format!("/tmp/.X11-unix/X{n}");
        for _ in 0..100 {
            if std::path::Path::new(&sock).exists() {
                return (Xvfb(child), display);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        return (Xvfb(child), display);
    }
    panic!("no free X display number");
}

#[test]
fn resize_minimise_restore_sequence_is_validation_clean() {
    if common::gpu().is_none() {
        return;
    }
    let (_x, display) = start_xvfb();
    let out = Command::new(env!("CARGO_BIN_EXE_voxen"))
        .args(["view", "demo", "--resize-test", "--size", "400x300"])
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run viewer");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "viewer failed:\n{stdout}\n{stderr}");
    let line = stdout.lines().find(|l| l.starts_with("viewer:")).unwrap_or_else(|| panic!("no summary: {stdout}"));
    let nums: Vec<u64> = line.split(|c: char| !c.is_ascii_digit()).filter_map(|s| s.parse().ok()).collect();
    let (frames, recreated, skipped) = (nums[0], nums[1], nums[2]);
    assert!(frames >= 25, "{line}");
    assert!(recreated >= 3, "resizes must recreate the swapchain: {line}");
    assert!(skipped >= 10, "minimised frames must be skipped: {line}");
    assert!(!stderr.contains("validation error"), "{stderr}");
}
