//! Asynchronous loading: geometry first, then textures, then Done; failures name the path.
mod common;

use std::time::Duration;
use voxen::scene::*;

#[test]
fn duck_scene_before_texture_then_done() {
    let Some(assets) = common::assets() else { return };
    let path = assets.join("gltf_samples/Duck/glTF/Duck.gltf");
    let loader = AssetLoader::new(2);
    let missing = assets.join("gltf_samples/NoSuchModel.gltf");
    let bad = loader.request(missing.clone());
    let r = loader.request(path.clone());
    assert!(loader.wait_idle(Duration::from_secs(60)), "loader did not finish");
    let events = loader.poll();
    let mine: Vec<&AssetEvent> = events.iter().filter(|e| e.request() == r).collect();
    assert_eq!(mine.len(), 3, "{mine:?}");
    let mut scene = match mine[0] {
        AssetEvent::SceneLoaded { path: p, scene, .. } => {
            assert_eq!(p, &path);
            assert!(scene.textures.iter().all(Option::is_none), "geometry arrives without textures");
            scene.clone()
        }
        other => panic!("first event must be SceneLoaded, got {other:?}"),
    };
    assert!(matches!(mine[1], AssetEvent::TextureLoaded { index: 0, .. }));
    assert!(apply_texture(&mut scene, mine[1]));
    assert_eq!(scene.pending_textures(), 0);
    assert!(matches!(mine[2], AssetEvent::Done { .. }));
    let failed: Vec<&AssetEvent> = events.iter().filter(|e| e.request() == bad).collect();
    assert!(matches!(failed[0], AssetEvent::Failed { path, error, .. } if *path == missing && error.contains("NoSuchModel.gltf")));
    assert!(matches!(failed[1], AssetEvent::Done { .. }));
}

#[test]
fn texture_failure_is_reported_and_done_still_arrives() {
    let dir = common::temp_dir("async_tex");
    std::fs::write(dir.join("q.obj"), "mtllib q.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n").unwrap();
    std::fs::write(dir.join("q.mtl"), "newmtl a\nmap_Kd gone.png\n").unwrap();
    let loader = AssetLoader::new(1);
    let r = loader.request(dir.join("q.obj"));
    assert!(loader.wait_idle(Duration::from_secs(30)));
    let ev = loader.poll();
    assert!(matches!(ev[0], AssetEvent::SceneLoaded { .. }));
    assert!(matches!(&ev[1], AssetEvent::Failed { path, error, .. } if *path == dir.join("gone.png") && error.contains("q.obj") && error.contains("gone.png")), "{:?}", ev[1]);
    assert!(matches!(ev[2], AssetEvent::Done { request } if request == r));
    drop(loader); // joins workers
}
