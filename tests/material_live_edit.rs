//! Live material edits (issue 13, Materials tool): `Renderer::update_materials` re-uploads the
//! material table of the scene already on the GPU — the next frame shows the edit without
//! `set_scene`, validation (and synchronization validation) clean, and an unchanged table is
//! not re-uploaded.
mod common;
use voxen::render::headless::Headless;
use voxen::scene::demo::demo_scene;
use voxen::settings::RenderSettings;

#[test]
fn a_material_edit_reaches_the_next_frame_without_a_reload() {
    let Some(gpu) = common::gpu() else { return };
    let mut scene = demo_scene();
    let s = RenderSettings::default();
    let mut hl = Headless::new(&gpu, 96, 64).expect("headless");
    hl.renderer.set_scene(&scene, &s).expect("upload");
    let before = hl.render(&scene, &s, 1).expect("render");
    assert!(!hl.renderer.update_materials(&scene, &s).expect("update"), "nothing changed: no upload");
    for m in &mut scene.materials {
        m.base_color = [1.0, 0.0, 1.0, 1.0];
        m.diffuse = [1.0, 0.0, 1.0];
        m.emissive = [1.0, 0.0, 1.0];
        m.emissive_strength = 4.0;
    }
    // Without the update the GPU still has the old table: the frame is unchanged.
    let stale = hl.render(&scene, &s, 1).expect("render");
    assert_eq!(common::changed_pixels(&before, &stale, 2), 0, "material data reached the GPU without update_materials");
    assert!(hl.renderer.update_materials(&scene, &s).expect("update"));
    let after = hl.render(&scene, &s, 1).expect("render");
    let changed = common::changed_pixels(&before, &after, 8);
    assert!(changed > (96 * 64) / 10, "the edit changed only {changed} pixels");
    hl.finish().expect("finish");
    common::assert_clean(&gpu);
}
