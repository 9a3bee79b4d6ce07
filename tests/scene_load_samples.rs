//! Every glTF sample and Sponza load completely (textures decoded) with sane contents.
mod common;

use voxen::scene::*;

fn check_scene(name: &str, s: &Scene) {
    assert!(!s.meshes.is_empty(), "{name}: no meshes");
    for m in &s.meshes {
        m.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!m.vertices.is_empty() && m.triangle_count() > 0, "{name}/{}", m.name);
        assert!(m.material < s.materials.len(), "{name}/{}: material index", m.name);
        for v in &m.vertices {
            let t = glam::Vec3::from_slice(&v.tangent[..3]);
            assert!(v.tangent.iter().chain(&v.normal).all(|x| x.is_finite()), "{name}: non-finite vertex");
            assert!((t.length() - 1.0).abs() < 1e-2, "{name}/{}: tangent not unit: {:?}", m.name, v.tangent);
            assert!(v.tangent[3] == 1.0 || v.tangent[3] == -1.0);
        }
    }
    for mat in &s.materials {
        for (what, t) in mat.maps.iter() {
            assert!(t.texture < s.textures.len(), "{name}/{}: {what} texture index", mat.name);
        }
    }
    let inst = s.instances();
    assert!(!inst.is_empty(), "{name}: no instances");
    let b = s.bounds();
    assert!(!b.is_empty() && b.min.is_finite() && b.max.is_finite(), "{name}: bounds {b:?}");
}

#[test]
fn all_gltf_samples_load_with_textures() {
    let Some(assets) = common::assets() else { return };
    let dir = assets.join("gltf_samples");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut loaded = 0;
    for name in &names {
        let path = dir.join(name).join("glTF").join(format!("{name}.gltf"));
        if !path.exists() {
            eprintln!("notice: {} has no glTF/{name}.gltf", name);
            continue;
        }
        let scene = load_scene_blocking(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_scene(name, &scene);
        // counts match the JSON
        let doc = gltf::Gltf::open(&path).unwrap();
        let json_materials = doc.materials().len();
        assert!(
            scene.materials.len() == json_materials || scene.materials.len() == json_materials + 1,
            "{name}: {} materials vs {json_materials} in JSON",
            scene.materials.len()
        );
        assert_eq!(scene.textures.len(), doc.images().len(), "{name}: textures vs JSON images");
        let prims: usize = doc.meshes().map(|m| m.primitives().len()).sum();
        assert_eq!(scene.meshes.len(), prims, "{name}: one mesh per primitive");
        assert_eq!(scene.cameras.len(), doc.nodes().filter(|n| n.camera().is_some()).count(), "{name}: cameras");
        for (i, t) in scene.textures.iter().enumerate() {
            let t = t.as_ref().unwrap_or_else(|| panic!("{name}: texture {i} not decoded"));
            assert!(t.width > 0 && t.height > 0 && t.rgba8.len() == (t.width * t.height * 4) as usize);
        }
        match name.as_str() {
            "Duck" => {
                assert_eq!((scene.textures.len(), scene.materials.len(), scene.meshes.len()), (1, 1, 1));
                assert!(scene.materials[0].maps.base_color.is_some_and(|t| t.srgb));
                assert_eq!(scene.cameras.len(), 1);
            }
            "Box" => assert_eq!(scene.triangle_count(), 12),
            "AlphaBlendModeTest" => {
                assert!(scene.materials.iter().any(|m| matches!(m.alpha_mode, AlphaMode::Blend)));
                assert!(scene.materials.iter().any(|m| matches!(m.alpha_mode, AlphaMode::Mask { .. })));
            }
            "TextureSettingsTest" => {
                let wraps: Vec<Wrap> = scene
                    .materials
                    .iter()
                    .filter_map(|m| m.maps.base_color)
                    .flat_map(|t| [t.sampler.wrap_u, t.sampler.wrap_v])
                    .collect();
                assert!(wraps.contains(&Wrap::ClampToEdge) && wraps.contains(&Wrap::MirroredRepeat), "{wraps:?}");
            }
            "DamagedHelmet" => {
                let m = &scene.materials[0];
                assert!(m.maps.normal.is_some_and(|t| !t.srgb));
                assert!(m.maps.emissive.is_some_and(|t| t.srgb));
                assert!(m.maps.metallic_roughness.is_some() && m.maps.occlusion.is_some());
            }
            _ => {}
        }
        loaded += 1;
    }
    assert!(loaded >= 10, "only {loaded} samples found");
}

#[test]
fn sponza_obj() {
    let Some(assets) = common::assets() else { return };
    let path = assets.join("sponza_dabrovic_obj/sponza.obj");
    let (mut scene, pending) = load_scene(&path).unwrap();
    assert_eq!(scene.triangle_count(), 66_454);
    assert!(pending.is_empty());
    assert_eq!(scene.materials.len(), 1, "no MTL: one default material");
    check_scene("sponza", &scene);
    assert!(scene.lights.is_empty() && scene.cameras.is_empty());
    scene.add_default_lighting_and_camera();
    assert_eq!((scene.lights.len(), scene.cameras.len()), (1, 1));
    assert!(scene.lights[0].casts_shadow);
    let visible = scene.visible_instances(16.0 / 9.0);
    assert!(!visible.is_empty(), "the default camera sees the scene");
}

/// Generated tangents agree with the tangents the sample files supply (direction and sign).
#[test]
fn generated_tangents_match_supplied_ones() {
    let Some(assets) = common::assets() else { return };
    // (Suzanne's supplied tangents are u-mirrored — tangent and w both negated — so it is not a reference)
    for name in ["NormalTangentMirrorTest", "Avocado"] {
        let path = assets.join(format!("gltf_samples/{name}/glTF/{name}.gltf"));
        let Ok((scene, _)) = load_scene(&path) else { panic!("{name}") };
        let (mut agree, mut total) = (0usize, 0usize);
        for m in &scene.meshes {
            let mut copy = m.vertices.clone();
            generate_tangents(&mut copy, &m.indices);
            for (a, b) in m.vertices.iter().zip(&copy) {
                total += 1;
                let (ta, tb) = (glam::Vec3::from_slice(&a.tangent[..3]), glam::Vec3::from_slice(&b.tangent[..3]));
                if ta.dot(tb) > 0.7 && a.tangent[3] == b.tangent[3] {
                    agree += 1;
                }
            }
        }
        assert!(agree * 10 >= total * 9, "{name}: only {agree}/{total} tangents agree");
    }
}
