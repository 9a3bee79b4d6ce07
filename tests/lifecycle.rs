//! Object lifetimes and shader hot reload: deferred deletion, no Vulkan objects leaked at
//! shutdown (the validation layer reports leaks when the device is destroyed), a broken shader
//! keeps the previous pipeline and reports the error.
mod common;
use voxen::render::headless::Headless;
use voxen::scene::demo::demo_scene;
use voxen::settings::RenderSettings;
use voxen::vk::{raw as vk, Buffer, MemoryLocation};

#[test]
fn nothing_leaks_at_shutdown_and_deletion_is_deferred() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let settings = RenderSettings::default();
    let mut h = Headless::new(&gpu, 64, 48).expect("headless");
    h.renderer.set_scene(&scene, &settings).expect("upload");
    h.render(&scene, &settings, 3).expect("render");
    // Replacing the scene defers destruction of the old GPU copy until its frames finished.
    h.renderer.set_scene(&scene, &settings).expect("re-upload");
    assert!(gpu.pending_deletions() > 0, "old scene resources are queued, not destroyed at once");
    h.render(&scene, &settings, 2).expect("render");
    h.finish().expect("finish");
    gpu.wait_idle().expect("idle");
    assert_eq!(gpu.pending_deletions(), 0, "everything queued was destroyed once its frame finished");
    // A buffer dropped mid-frame is also deferred.
    gpu.begin_frame(1_000_000);
    drop(Buffer::new(&gpu, "transient", 256, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::CpuToGpu).expect("buffer"));
    assert_eq!(gpu.pending_deletions(), 1);
    gpu.wait_idle().expect("idle");
    assert_eq!(gpu.pending_deletions(), 0);
    drop(h);
    assert_eq!(std::sync::Arc::strong_count(&gpu.shared), 1, "the last handle: dropping it destroys the device");
    let log = gpu.validation().clone();
    drop(gpu); // destroys the device: the layer reports any object still alive
    assert_eq!(log.error_count(), 0, "{:?}", log.errors().iter().map(|m| m.text.clone()).collect::<Vec<_>>());
}

#[test]
fn broken_shader_keeps_the_previous_pipeline_and_reports_file_and_line() {
    let Some(gpu) = common::gpu() else { return };
    let dir = common::shader_copy("hot_reload");
    let scene = demo_scene();
    let settings = RenderSettings::default();
    let mut h = Headless::new(&gpu, 48, 32).expect("headless");
    h.renderer.set_scene(&scene, &settings).expect("upload");
    h.renderer.shaders_mut().set_dir(Some(dir.clone()));
    let before = h.render(&scene, &settings, 1).expect("render");

    // Break the tone-mapping body (an include shared by the four tonemap variants): every
    // variant reports the include's file and line, the old pipelines stay.
    let tonemap = dir.join("include/tonemap_main.glsl");
    let good = std::fs::read_to_string(&tonemap).expect("read");
    assert!(good.contains("o_color = vec4(c, 1.0);"), "tonemap_main.glsl changed: update this test");
    write_newer(&tonemap, &good.replace("o_color = vec4(c, 1.0);", "o_color = vec4(c, 1.0) + undefined_symbol;"), 1);
    let changed = h.renderer.hot_reload();
    assert!(changed.is_empty(), "{changed:?}");
    let errors = h.renderer.shaders().errors();
    assert!(errors.iter().any(|e| e.0 == "tonemap.frag"), "{errors:?}");
    assert!(errors.iter().all(|e| e.1.contains("tonemap_main.glsl:") && e.1.contains("undefined_symbol")), "{errors:?}");
    let still = h.render(&scene, &settings, 1).expect("render with the previous pipeline");
    assert_eq!(before.as_raw(), still.as_raw());

    // A valid change is picked up: output everything black.
    write_newer(&tonemap, &good.replace("o_color = vec4(c, 1.0);", "o_color = vec4(0.0, 0.0, 0.0, 1.0);"), 2);
    let changed = h.renderer.hot_reload();
    assert!(changed.contains(&"tonemap.frag".to_string()), "{changed:?}");
    assert!(h.renderer.shaders().errors().is_empty());
    let black = h.render(&scene, &settings, 1).expect("render");
    assert!(black.pixels().all(|p| p[0] == 0 && p[1] == 0 && p[2] == 0));
    h.finish().expect("finish");
    drop(h);
    common::assert_clean(&gpu);
}

/// Writes `text` and stamps the file `step` minutes in the future, so the hot reloader sees a
/// strictly newer modification time for every step without sleeping (file systems with coarse
/// timestamps would otherwise hide a quick second write).
fn write_newer(path: &std::path::Path, text: &str, step: u64) {
    std::fs::write(path, text).expect("write");
    let t = std::time::SystemTime::now() + std::time::Duration::from_secs(60 * step);
    std::fs::File::options().write(true).open(path).and_then(|f| f.set_modified(t)).expect("set mtime");
}
