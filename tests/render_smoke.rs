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
