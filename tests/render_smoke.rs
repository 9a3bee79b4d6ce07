mod common;
use voxen::render::headless::Headless;
use voxen::settings::RenderSettings;

#[test]
fn box_textured_renders_validation_clean() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let mut scene = voxen::scene::load_scene_blocking(&assets.join("gltf_samples/BoxTextured/glTF/BoxTextured.gltf")).expect("loads");
    scene.add_default_lighting_and_camera();
    let mut h = Headless::new(&gpu, 96, 64).expect("headless");
    h.renderer.set_scene(&scene, &RenderSettings::default()).expect("upload");
    let img = h.render(&scene, &RenderSettings::default(), 2).expect("render");
    img.save(common::out_dir().join("smoke.png")).expect("save");
    h.finish().expect("finish");
    drop(h);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}

/// The renderer's culling count (the Scene tool's "instances: N total, V drawn, C culled"):
/// the demo seen by its main camera draws what `Scene::visible_instances` keeps; with the main
/// camera turned to the sky every instance is culled, even while the view uses another camera
/// that looks at them.
#[test]
fn frame_stats_count_the_instances_the_main_camera_culls() {
    let Some(gpu) = common::gpu() else { return };
    let mut scene = voxen::scene::demo::demo_scene();
    let s = RenderSettings::default();
    let (w, hgt) = (64u32, 48u32);
    let mut h = Headless::new(&gpu, w, hgt).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    h.render(&scene, &s, 1).expect("render");
    let total = scene.instances().len();
    let visible = scene.visible_instances(w as f32 / hgt as f32).len();
    let st = h.renderer.stats().clone();
    assert_eq!((st.total_instances, st.visible_instances), (total, visible));
    assert!(visible > 0 && visible <= total);
    eprintln!("demo at {w}x{hgt}: {total} instances, {visible} in the main camera frustum, {} culled", total - visible);
    // The main camera looks straight up (from below the floor); the view keeps a copy of the
    // old main camera.
    let viewer = scene.cameras[scene.main_camera].clone();
    scene.cameras.push(viewer);
    scene.active_camera = scene.cameras.len() - 1;
    let main = scene.main_camera;
    scene.cameras[main].position.y = -50.0;
    scene.cameras[main].point_at(glam::DVec3::new(0.0, -100.0, 0.0));
    h.render(&scene, &s, 1).expect("render");
    let st = h.renderer.stats().clone();
    assert_eq!((st.total_instances, st.visible_instances, st.draws), (total, 0, 0), "the main camera sees nothing");
    h.finish().expect("finish");
    drop(h);
    gpu.wait_idle().expect("idle");
    common::assert_clean(&gpu);
}
