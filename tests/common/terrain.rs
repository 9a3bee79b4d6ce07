//! Terrain test support: a scene around a streamed terrain, and rendering until it streamed in.
#![allow(dead_code)]
use glam::DVec3;
use voxen::render::headless::Headless;
use voxen::scene::{Camera, Scene, TerrainSource};
use voxen::settings::RenderSettings;

/// A scene holding only terrain `t`, its camera at `eye` looking along `look` (60 degrees),
/// with the default sun.
pub fn terrain_scene_with(t: TerrainSource, eye: DVec3, look: DVec3) -> Scene {
    let mut s = Scene::new("terrain-test");
    s.cameras.push(Camera::look_at("cam", eye, eye + look, 60f32.to_radians()));
    s.terrain = Some(t);
    s.add_default_lighting_and_camera();
    s
}

/// Renders until every chunk of the terrain (meshed: every ring) is drawn, into the shadow map
/// too (its time-sliced rebuild finished; bounded by 2000 frames); returns the frames it took.
pub fn until_terrain_complete(h: &mut Headless, scene: &Scene, s: &RenderSettings) -> u32 {
    until_terrain_complete_counting(h, scene, s).0
}

/// As `until_terrain_complete`; also returns the frames after which the shadow map was still
/// being rebuilt.
pub fn until_terrain_complete_counting(h: &mut Headless, scene: &Scene, s: &RenderSettings) -> (u32, u32) {
    let (mut n, mut rebuilding) = (0, 0);
    loop {
        h.render(scene, s, 1).expect("render");
        n += 1;
        rebuilding += h.renderer.shadow_rebuilding() as u32;
        let streamed = match (h.renderer.terrain_mesh(), h.renderer.terrain()) {
            (Some(t), _) => t.complete(),
            (None, Some(t)) => t.complete(),
            _ => panic!("no terrain"),
        };
        if streamed && !h.renderer.shadow_rebuilding() {
            // the last upload is recorded by this frame; one more draws it everywhere
            h.render(scene, s, 1).expect("render");
            return (n, rebuilding);
        }
        assert!(n < 2000, "terrain did not finish streaming");
    }
}
