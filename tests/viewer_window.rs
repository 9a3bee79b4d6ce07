//! The viewer in a real window under Xvfb: resizes, a minimise (0x0) and a restore, validation
//! and synchronization validation clean (the debug build always validates and the viewer exits
//! non-zero on any validation error).
mod common;
use std::process::{Child, Command, Stdio};

/// The server and its stdout: the read end must stay open, or Xvfb dies of SIGPIPE the next
/// time it prints.
struct Xvfb(Child, #[allow(dead_code)] std::io::BufReader<std::process::ChildStdout>);
impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The viewer tests run one at a time (each with its own X server) to keep CPU contention on
/// lavapipe low.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Starts Xvfb on a display number it picks itself (-displayfd) and waits until it accepts a
/// client.
fn start_xvfb() -> (Xvfb, String, std::sync::MutexGuard<'static, ()>) {
    let guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    use std::io::BufRead;
    let mut child = Command::new("Xvfb")
        .args(["-displayfd", "1", "-screen", "0", "1024x768x24", "-nolisten", "tcp"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start Xvfb ({e}); install the apt package xvfb"));
    let mut stdout = std::io::BufReader::new(child.stdout.take().expect("stdout"));
    let mut line = String::new();
    stdout.read_line(&mut line).expect("display number from Xvfb");
    let n: u32 = line.trim().parse().unwrap_or_else(|_| panic!("Xvfb printed '{line}'"));
    let display = format!(":{n}");
    for _ in 0..200 {
        let ok = Command::new("xdotool").arg("getdisplaygeometry").env("DISPLAY", &display).output().map(|o| o.status.success()).unwrap_or(false);
        if ok {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    (Xvfb(child, stdout), display, guard)
}

/// Xvfb occasionally hands out a display whose first client connection is refused (seen about
/// once in ten runs on a loaded 2-core machine); the viewer then exits at once with winit's
/// "Failed to open connection to X server". That is the X test harness, not the viewer: start a
/// fresh server and try again (three attempts).
const X_REFUSED: &str = "Failed to open connection to X server";

fn viewer_output(args: &[&str], cwd: &std::path::Path) -> std::process::Output {
    for attempt in 1..=3 {
        let (_x, display, _serial) = start_xvfb();
        let out = Command::new(env!("CARGO_BIN_EXE_voxen"))
            .current_dir(cwd)
            .args(args)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            // The UI layout goes to the test's folder, not the user's config dir.
            .env("VOXEN_UI_LAYOUT", cwd.join("ui-layout.json"))
            .output()
            .expect("run viewer");
        if attempt < 3 && String::from_utf8_lossy(&out.stderr).contains(X_REFUSED) {
            eprintln!("X server refused the viewer on {display}; retrying with a fresh one");
            continue;
        }
        return out;
    }
    unreachable!()
}

/// Runs the viewer with `args` in `cwd`, asserts it succeeded, and returns its summary line
/// (the stdout line starting with `prefix`) and its stderr.
fn viewer_summary(args: &[&str], cwd: &std::path::Path, prefix: &str) -> (String, String) {
    let out = viewer_output(args, cwd);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "viewer failed:\n{stdout}\n{stderr}");
    let line = stdout.lines().find(|l| l.starts_with(prefix)).unwrap_or_else(|| panic!("no summary:\n{stdout}"));
    (line.to_string(), stderr)
}

#[test]
fn resize_minimise_restore_sequence_is_validation_clean() {
    if common::gpu().is_none() {
        return;
    }
    let (line, stderr) = viewer_summary(&["view", "demo", "--resize-test", "--size", "400x300"], &common::temp_dir("resize"), "viewer:");
    let nums: Vec<u64> = line.split(|c: char| !c.is_ascii_digit()).filter_map(|s| s.parse().ok()).collect();
    let (frames, recreated, skipped) = (nums[0], nums[1], nums[2]);
    assert!(frames >= 25, "{line}");
    assert!(recreated >= 3, "resizes must recreate the swapchain: {line}");
    assert!(skipped >= 10, "minimised frames must be skipped: {line}");
    assert!(!stderr.contains("validation error"), "{stderr}");
}

#[test]
fn viewer_capture_of_frame_three_writes_an_rdc() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("capture_viewer");
    let out = viewer_output(&["view", "demo", "--exit-after", "5", "--capture-frame", "3", "--size", "320x200"], &dir);
    assert!(out.status.success(), "{}\n{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let rdc: Vec<_> = std::fs::read_dir(&dir).expect("dir").flatten().filter(|e| e.path().extension().map(|x| x == "rdc").unwrap_or(false)).collect();
    assert_eq!(rdc.len(), 1, "one capture written in {}", dir.display());
}

#[test]
fn f12_saves_a_screenshot_of_the_frame_without_the_panel() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("screenshot");
    let xdotool = |display: &str, args: &[&str]| {
        Command::new("xdotool").args(args).env("DISPLAY", display).output().unwrap_or_else(|e| panic!("xdotool ({e}); install the apt package xdotool"))
    };
    let mut attempt = 0;
    let (_x, display, _serial, viewer, window) = loop {
        attempt += 1;
        let (x, display, serial) = start_xvfb();
        let mut viewer = Command::new(env!("CARGO_BIN_EXE_voxen"))
            .current_dir(&dir)
            .args(["view", "demo", "--size", "320x200"])
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            // The UI layout goes to the test's folder, not the user's config dir.
            .env("VOXEN_UI_LAYOUT", dir.join("ui-layout.json"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("viewer");
        // Watchdog: a hung viewer fails the test instead of hanging CI.
        let pid = viewer.id();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_secs(240));
            let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
        });
        let mut window = String::new();
        let mut exited = false;
        // Generous: under CI load the first frame (pipeline creation on lavapipe) can take a while.
        for _ in 0..1200 {
            let out = xdotool(&display, &["search", "--name", "voxen"]);
            window = String::from_utf8_lossy(&out.stdout).lines().next().unwrap_or_default().to_string();
            if !window.is_empty() {
                break;
            }
            if viewer.try_wait().map(|s| s.is_some()).unwrap_or(false) {
                exited = true;
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        if window.is_empty() {
            let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            let out = viewer.wait_with_output().expect("viewer output");
            let err = String::from_utf8_lossy(&out.stderr);
            if exited && attempt < 3 && err.contains(X_REFUSED) {
                eprintln!("X server refused the viewer on {display}; retrying with a fresh one");
                continue;
            }
            panic!("viewer window never appeared:\n{}\n{err}", String::from_utf8_lossy(&out.stdout));
        }
        break (x, display, serial, viewer, window);
    };
    let xdotool = |args: &[&str]| xdotool(&display, args);
    std::thread::sleep(std::time::Duration::from_millis(500));
    xdotool(&["windowfocus", "--sync", &window, "key", "F12"]);
    let shot = dir.join("voxen-screenshot-1.png");
    for _ in 0..1200 {
        if std::fs::metadata(&shot).map(|m| m.len() > 0).unwrap_or(false) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    std::thread::sleep(std::time::Duration::from_millis(200));
    // Ctrl+Q quits cleanly (the viewer then reports validation errors, if any, and exits non-zero).
    xdotool(&["windowfocus", "--sync", &window, "key", "ctrl+q"]);
    let out = viewer.wait_with_output().expect("viewer exit");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(&shot).unwrap_or_else(|e| panic!("{}: {e}", shot.display())).to_rgba8();
    assert_eq!(img.dimensions(), (320, 200));
    // The panel (dark grey, left side) is not in the screenshot: the left edge shows the scene.
    let left = img.get_pixel(5, 20);
    assert!(left[2] > 120, "sky expected at the top-left, got {left:?}");
}

/// The viewer opens a PLY point cloud (splats) and a slice folder from the command line
/// (loaded through the asynchronous Scene path) and runs validation-clean.
#[test]
fn viewer_opens_a_point_cloud_and_a_slice_folder() {
    if common::gpu().is_none() {
        return;
    }
    let Some(a) = common::assets() else { return };
    let dir = common::temp_dir("viewer_points");
    let stack = dir.join("stack");
    std::fs::create_dir_all(&stack).expect("dir");
    for z in 0..6u32 {
        image::GrayImage::from_fn(8, 8, |x, y| image::Luma([((x + y + z) * 20) as u8])).save(stack.join(format!("s{z}.png"))).expect("slice");
    }
    let bunny = a.join("pointcloud/stanford_bunny/bun000.ply");
    for scene in [bunny.to_str().unwrap(), stack.to_str().unwrap()] {
        let out = viewer_output(&["view", scene, "--exit-after", "20", "--size", "320x200"], &dir);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{scene}: {}\n{stderr}", String::from_utf8_lossy(&out.stdout));
        assert!(!stderr.contains("validation error"), "{stderr}");
    }
}

/// The viewer soak (`--soak-test`, `app::viewer::soak`) on the Duck: 1,000 frames (five
/// cycles) of resizes, minimise/restore, reloading the scene through the asynchronous loader, a
/// missing scene (the Duck stays), and a tone-map include that stops compiling (the previous
/// pipelines stay) and is fixed (reloaded); the process stays up, every check passes and
/// validation stays clean. The 2,000-frame run is in the notes.
#[test]
fn viewer_soak_with_reloads_bad_scenes_and_shader_edits() {
    if common::gpu().is_none() {
        return;
    }
    let Some(assets) = common::assets() else { return };
    let dir = common::shader_copy("viewer_soak");
    let duck = assets.join("gltf_samples/Duck/glTF/Duck.gltf");
    let (duck, dir_s) = (duck.to_string_lossy().into_owned(), dir.to_string_lossy().into_owned());
    let out = viewer_output(&["view", &duck, "--size", "320x200", "--soak-test", "1000", "--shader-dir", &dir_s], &common::temp_dir("viewer_soak_cwd"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "viewer soak failed:\n{stdout}\n{stderr}");
    let line = stdout.lines().find(|l| l.starts_with("soak:")).unwrap_or_else(|| panic!("no soak summary: {stdout}"));
    let nums: Vec<u64> = line.split(|c: char| !c.is_ascii_digit()).filter_map(|s| s.parse().ok()).collect();
    let [cycles, resizes, minimised, loads, kept, breaks, fixes, failures] = nums[..] else { panic!("{line}") };
    assert!(cycles >= 4 && resizes >= 5 && minimised >= 5 && loads >= 5, "{line}");
    assert!(kept >= 5 && breaks >= 5 && fixes >= 5, "every cycle's checks ran: {line}");
    assert_eq!(failures, 0, "{line}");
    assert!(!stderr.contains("validation error"), "{stderr}");
    // The shader copy ends as it started (the last fix restored it).
    let now = std::fs::read_to_string(dir.join("include/tonemap_main.glsl")).expect("read");
    assert!(!now.contains("soak_undefined_symbol"));
}

#[test]
fn every_tool_window_draws_in_the_viewer_and_the_layout_is_saved() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("all_tools");
    let names = voxen::ui::tools::ToolBox::default().names();
    let layout = dir.join("layout.json");
    let open: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    std::fs::write(&layout, format!("{{\"open\": [{}]}}", open.join(", "))).unwrap();
    let out = viewer_output(&["view", "demo", "--exit-after", "8", "--size", "640x400", "--ui-layout", layout.to_str().unwrap()], &dir);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "viewer with every tool open failed:\n{stdout}\n{stderr}");
    assert!(stdout.contains("viewer: 8 frames"), "{stdout}");
    // Saved at exit: the same open set, and egui's memory (the windows' areas) with it.
    let saved: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&layout).unwrap()).unwrap();
    let saved_open: Vec<&str> = saved["open"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(saved_open, names);
    assert!(saved["egui_memory"].as_str().is_some_and(|m| m.contains("areas")), "{saved}");
    // A malformed explicit layout is bad input, named.
    std::fs::write(&layout, "{\"open\": 3}").unwrap();
    let out = viewer_output(&["view", "demo", "--exit-after", "2", "--size", "320x200", "--ui-layout", layout.to_str().unwrap()], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("layout.json") && stderr.contains("open"), "{stderr}");
}

#[test]
fn viewer_draws_the_meshed_terrain_validation_clean() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("meshed_terrain");
    let out = viewer_output(&["view", "terrain", "--mode", "meshed", "--size", "320x180", "--exit-after", "30", "--validate"], &dir);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "viewer failed:\n{stdout}\n{stderr}");
    assert!(stdout.lines().any(|l| l.starts_with("viewer: 30 frames")), "{stdout}");
    assert!(!stderr.contains("validation error"), "{stderr}");
    // --mode on a scene without a terrain is bad input before anything is drawn.
    let out = viewer_output(&["view", "demo", "--mode", "meshed", "--exit-after", "5"], &dir);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
}

/// Voxel editing in the viewer (`--edit-test`, `app::viewer::edit_script`): on the meshed
/// terrain, a box stroke through the Voxel edit tool's click action re-meshes exactly its
/// touched chunks and changes the frame; undo brings the frame back; save to `.vox`, redo and
/// load the file back bring it back again. Every wait is on the renderer's state, not on time.
#[test]
fn viewer_edits_voxels_undoes_and_round_trips_a_vox_validation_clean() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("viewer_edit");
    let _ = std::fs::remove_file(dir.join("edit-test.vox"));
    let (summary, stderr) = viewer_summary(&["view", "terrain", "--mode", "meshed", "--size", "320x180", "--edit-test", "--validate"], &dir, "edit test:");
    eprintln!("{summary}");
    assert!(summary.contains("12 steps") && summary.ends_with(", 0 failures"), "{summary}");
    assert!(!stderr.contains("validation error"), "{stderr}");
    let world = voxen::voxel::io::vox_world::load_world(&dir.join("edit-test.vox")).expect("the saved world loads");
    assert!(world.regions.len() >= 1 && !world.voxels.is_empty());
}

/// The same scripted edit on a MagicaVoxel model opened as a meshed world
/// (`voxen view model.vox --mode meshed`): the stroke lands on the model, undo and the `.vox`
/// round trip restore the frame; a `.vox` that does not load is bad input (exit 2, file named).
#[test]
fn viewer_edits_a_vox_model_opened_as_a_meshed_world() {
    if common::gpu().is_none() {
        return;
    }
    let Some(assets) = common::assets() else { return };
    let model = assets.join("vox/ephtracy_voxel-model/vox/monument/monu0.vox");
    let dir = common::temp_dir("viewer_edit_vox");
    let (summary, _) = viewer_summary(&["view", model.to_str().unwrap(), "--mode", "meshed", "--size", "320x180", "--edit-test", "--validate"], &dir, "edit test:");
    eprintln!("{summary}");
    assert!(summary.contains("12 steps") && summary.ends_with(", 0 failures"), "{summary}");
    let bad = dir.join("not-a-model.vox");
    std::fs::write(&bad, b"VOX junk").unwrap();
    let out = viewer_output(&["view", bad.to_str().unwrap(), "--mode", "meshed", "--exit-after", "5"], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("not-a-model.vox"), "{stderr}");
}

/// The developer UI in the viewer (`--ui-test`, `app::viewer::ui_script`): every tool window is
/// opened and laid out by egui; two frames with nothing edited agree; quartering the first
/// light's intensity and making the first material red (the writes the Lights and Materials
/// tools make, with the Materials tool's `MaterialsChanged`) each change at least 1 % of the
/// frame's pixels; validation stays clean. Every wait is on frame counts and read-backs.
#[test]
fn viewer_opens_every_tool_and_light_and_material_edits_change_the_frame() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("viewer_ui_test");
    let (summary, stderr) = viewer_summary(&["view", "demo", "--size", "320x180", "--ui-test", "--validate"], &dir, "ui test:");
    eprintln!("{summary}");
    let tools = voxen::ui::tools::ToolBox::default().names().len();
    assert!(summary.contains(&format!("{tools} of {tools} tool windows drawn")), "{summary}");
    assert!(summary.contains("shadow preview tiles") && !summary.contains(" 0 shadow preview tiles"), "the ShadowMap tool's preview was written: {summary}");
    assert!(summary.contains("11 steps") && summary.ends_with(", 0 failures"), "{summary}");
    assert!(!stderr.contains("validation error"), "{stderr}");
}

/// `--screenshot-after N FILE` writes the window as shown, UI included, and quits: with the
/// Profiler open the PNG has the window's size and shows the menu bar where the scene has sky
/// (F12's capture is the scene without the UI); bad arguments (and a `--select-node` the scene
/// does not have) are bad input (exit 2, flag named).
#[test]
fn screenshot_after_writes_the_window_with_the_ui() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("viewer_screenshot_after");
    let shot = dir.join("ui.png");
    let _ = std::fs::remove_file(&shot);
    let layout = dir.join("layout.json");
    std::fs::write(&layout, "{\"open\": [\"Profiler\"]}").unwrap();
    let out = viewer_output(&["view", "demo", "--size", "640x360", "--ui-layout", layout.to_str().unwrap(), "--screenshot-after", "5", shot.to_str().unwrap()], &dir);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "viewer failed:\n{stdout}\n{stderr}");
    assert!(stdout.contains("screenshot of frame 5 (640x360)"), "{stdout}");
    let img = image::open(&shot).unwrap_or_else(|e| panic!("{}: {e}", shot.display())).to_rgba8();
    assert_eq!(img.dimensions(), (640, 360));
    // The menu bar (egui's dark panel) spans the top rows, right of the Profiler window; the
    // scene there is sky (light blue).
    let bar = img.get_pixel(630, 5);
    assert!(bar[2] < 100 && bar[0] < 100, "the UI's menu bar expected at the top, got {bar:?}");
    for (args, what) in [(vec!["x", "a.png"], "FRAMES 'x'"), (vec!["5", "a.jpg"], ".png"), (vec!["5", "no-such-dir/a.png"], "no-such-dir")] {
        let mut all = vec!["view", "demo", "--screenshot-after"];
        all.extend(args);
        let out = viewer_output(&all, &dir);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("--screenshot-after") && stderr.contains(what), "{stderr}");
    }
    // A node the scene does not have is bad input too.
    let out = viewer_output(&["view", "demo", "--select-node", "99", "--exit-after", "2"], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--select-node 99"), "{stderr}");
}
