mod common;
use voxen::render::headless::Headless;
use voxen::settings::{RenderSettings, View, DebugChannel};

#[test]
fn explore() {
    let gpu = common::gpu().unwrap();
    let assets = common::assets().unwrap();
    let mut h = Headless::new(&gpu, 256, 256).unwrap();
    for name in ["Avocado", "DamagedHelmet", "Suzanne", "OrientationTest"] {
        let mut scene = voxen::scene::load_scene_blocking(&assets.join(format!("gltf_samples/{name}/glTF/{name}.gltf"))).expect("loads");
        scene.add_default_lighting_and_camera();
        let b = scene.bounds();
        eprintln!("{name}: bounds {b:?} cam {:?} mats {:?}", scene.cameras[0], scene.materials.iter().map(|m| (m.name.clone(), m.base_color, m.diffuse, m.metallic, m.roughness, m.specular, m.shininess)).collect::<Vec<_>>());
        h.finish().unwrap();
        let s = RenderSettings::default();
        h.renderer.set_scene(&scene, &s).unwrap();
        for v in [View::Final, View::Xray(DebugChannel::Albedo), View::Xray(DebugChannel::Normal), View::Xray(DebugChannel::Specular), View::Xray(DebugChannel::Shininess)] {
            let s = RenderSettings { view: v, ..Default::default() };
            let img = h.render(&scene, &s, 1).unwrap();
            let tag = match v { View::Final => "final".to_string(), View::Xray(c) => c.name().to_string() };
            img.save(common::out_dir().join(format!("explore_{name}_{tag}.png"))).unwrap();
        }
    }
    h.finish().unwrap();
    drop(h);
    gpu.wait_idle().unwrap();
    common::assert_clean(&gpu);
}
