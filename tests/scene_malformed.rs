//! Hand-made broken and edge-case files: errors name the file and the culprit, never panic.
mod common;
use common::loader::malformed_reason;

use std::path::Path;
use voxen::scene::*;

fn tri_bin(idx2: u32) -> Vec<u8> {
    let mut b = Vec::new();
    for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in p {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in [0u32, 1, idx2] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

/// A one-triangle glTF; `{POSCOUNT}`, `{MODE}`, `{IMAGES}`, `{MATERIAL}` are replaced.
const TEMPLATE: &str = r#"{
 "asset": {"version": "2.0"},
 "extensionsUsed": ["KHR_materials_emissive_strength"],
 "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"name": "root", "mesh": 0, "translation": [1, 2, 3]}],
 "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": {MODE}, "material": 0}]}],
 "materials": [{MATERIAL}],
 {IMAGES}
 "buffers": [{"uri": "tri.bin", "byteLength": 48}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 12}],
 "accessors": [
  {"bufferView": 0, "componentType": 5126, "count": {POSCOUNT}, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
  {"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}]
}"#;

const TEX_MATERIAL: &str = r#"{"name": "glow", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "roughnessFactor": 0.25},
  "emissiveFactor": [1, 0.5, 0], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 5.0}},
  "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": true}"#;

fn write_gltf(dir: &Path, poscount: u32, mode: u32, idx2: u32, image: Option<&str>) -> std::path::PathBuf {
    let (images, material) = match image {
        Some(uri) => (
            format!(
                r#""images": [{{"uri": "{uri}"}}], "textures": [{{"source": 0, "sampler": 0}}],
                   "samplers": [{{"magFilter": 9728, "minFilter": 9984, "wrapS": 33071, "wrapT": 33648}}],"#
            ),
            TEX_MATERIAL.to_string(),
        ),
        None => (String::new(), r#"{"name": "plain"}"#.to_string()),
    };
    let json = TEMPLATE
        .replace("{POSCOUNT}", &poscount.to_string())
        .replace("{MODE}", &mode.to_string())
        .replace("{IMAGES}", &images)
        .replace("{MATERIAL}", &material);
    std::fs::write(dir.join("tri.bin"), tri_bin(idx2)).unwrap();
    let p = dir.join("tri.gltf");
    std::fs::write(&p, json).unwrap();
    p
}

#[test]
fn valid_triangle_with_texture_and_extensions() {
    let dir = common::temp_dir("valid");
    image::RgbaImage::from_pixel(2, 2, image::Rgba([255, 0, 0, 255])).save(dir.join("tex.png")).unwrap();
    let p = write_gltf(&dir, 3, 4, 2, Some("tex.png"));
    let s = load_scene_blocking(&p).unwrap();
    assert_eq!(s.meshes.len(), 1);
    assert_eq!(s.meshes[0].triangle_count(), 1);
    // no normals in the file → flat normals (+Z for this CCW triangle)
    assert_eq!(s.meshes[0].vertices[0].normal, [0.0, 0.0, 1.0]);
    let m = &s.materials[0];
    assert_eq!(m.emissive_strength, 5.0);
    assert_eq!(m.alpha_mode, AlphaMode::Mask { cutoff: 0.3 });
    assert!(m.double_sided);
    assert!((m.shininess - 1024.0f32.min(2.0 / 0.25f32.powi(4) - 2.0)).abs() < 1e-3);
    let t = m.maps.base_color.unwrap();
    assert_eq!((t.sampler.wrap_u, t.sampler.wrap_v, t.sampler.mag), (Wrap::ClampToEdge, Wrap::MirroredRepeat, Filter::Nearest));
    assert_eq!((t.sampler.min, t.sampler.mip, t.sampler.mipmaps), (Filter::Nearest, Filter::Nearest, true));
    assert_eq!(s.textures[0].as_ref().map(|t| (t.width, t.rgba8[0])), Some((2, 255)));
    let inst = s.instances();
    assert_eq!(inst[0].world_bounds.min, glam::DVec3::new(1.0, 2.0, 3.0));
}

#[test]
fn malformed_json() {
    let dir = common::temp_dir("json");
    let p = dir.join("bad.gltf");
    std::fs::write(&p, "{ \"asset\": { \"version\": ").unwrap();
    let r = malformed_reason(load_scene(&p), &p);
    assert!(!r.is_empty());
    let e = load_scene(&p).err().unwrap().to_string();
    assert!(e.contains("bad.gltf"), "{e}");
}

#[test]
fn index_out_of_range() {
    let dir = common::temp_dir("index");
    let p = write_gltf(&dir, 3, 4, 7, None);
    let r = malformed_reason(load_scene(&p), &p);
    assert!(r.contains("tri") && r.contains("out of range") && r.contains("7"), "{r}");
}

#[test]
fn accessor_past_buffer() {
    let dir = common::temp_dir("accessor");
    let p = write_gltf(&dir, 100, 4, 2, None);
    let r = malformed_reason(load_scene(&p), &p);
    assert!(r.contains("accessor 0") && r.contains("tri"), "{r}");
}

#[test]
fn missing_bin() {
    let dir = common::temp_dir("bin");
    let p = write_gltf(&dir, 3, 4, 2, None);
    std::fs::remove_file(dir.join("tri.bin")).unwrap();
    let e = load_scene(&p).map(|_| ()).expect_err("missing .bin must fail");
    // the error names the glTF and the missing buffer file
    assert_eq!(e.path(), p);
    assert_eq!(e.referenced(), Some(dir.join("tri.bin").as_path()));
    assert!(matches!(e.root_cause(), LoadError::NotFound { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("tri.gltf") && msg.contains("tri.bin") && msg.contains("buffer 0"), "{msg}");
}

#[test]
fn missing_image_names_the_image() {
    let dir = common::temp_dir("noimg");
    let p = write_gltf(&dir, 3, 4, 2, Some("missing%20tex.png"));
    let (scene, pending) = load_scene(&p).unwrap();
    assert_eq!((scene.textures.len(), pending.len()), (1, 1));
    let img = dir.join("missing tex.png");
    let e = decode_texture(&pending[0]).map(|_| ()).expect_err("missing image must fail");
    assert_eq!((e.path(), e.referenced()), (p.as_path(), Some(img.as_path())));
    assert!(matches!(e.root_cause(), LoadError::NotFound { .. }), "{e:?}");
    let e = load_scene_blocking(&p).err().unwrap().to_string();
    assert!(e.contains("missing tex.png") && e.contains("tri.gltf"), "{e}");
}

#[test]
fn unsupported_image_format() {
    let dir = common::temp_dir("gif");
    std::fs::write(dir.join("tex.gif"), b"GIF89a\x01\x00\x01\x00\x00\x00\x00;").unwrap();
    let p = write_gltf(&dir, 3, 4, 2, Some("tex.gif"));
    let (_, pending) = load_scene(&p).unwrap();
    let e = decode_texture(&pending[0]).map(|_| ()).expect_err("gif must fail");
    assert_eq!(e.path(), p, "the error names the glTF first");
    match e.root_cause() {
        LoadError::Unsupported { path, reason } => {
            assert_eq!(path, &dir.join("tex.gif"));
            assert!(reason.contains("Gif"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // garbage bytes claiming to be PNG
    std::fs::write(dir.join("tex.gif"), b"not an image at all").unwrap();
    assert!(matches!(decode_texture(&pending[0]).map_err(|e| e.root_cause().to_string()), Err(m) if m.contains("not a recognised image")));
    std::fs::write(dir.join("tex.gif"), b"\x89PNG\r\n\x1a\n truncated").unwrap();
    assert!(matches!(decode_texture(&pending[0]).map_err(|e| e.root_cause().to_string()), Err(m) if m.contains("cannot decode Png")));
}

#[test]
fn primitive_modes() {
    let dir = common::temp_dir("modes");
    // lines are rejected, naming the primitive
    let p = write_gltf(&dir, 3, 1, 2, None);
    match load_scene(&p) {
        Err(LoadError::Unsupported { reason, .. }) => assert!(reason.contains("mesh 0 'tri' primitive 0"), "{reason}"),
        other => panic!("{:?}", other.map(|_| ())),
    }
    // strips and fans are converted
    for mode in [5, 6] {
        let p = write_gltf(&dir, 3, mode, 2, None);
        let (s, _) = load_scene(&p).unwrap();
        assert_eq!(s.meshes[0].triangle_count(), 1);
    }
}

#[test]
fn node_cycle_is_rejected_naming_the_node() {
    let dir = common::temp_dir("cycle");
    let p = write_gltf(&dir, 3, 4, 2, None);
    let json = std::fs::read_to_string(&p).unwrap().replace(
        r#""nodes": [{"name": "root", "mesh": 0, "translation": [1, 2, 3]}]"#,
        r#""nodes": [{"name": "root", "mesh": 0, "children": [1]}, {"name": "loop", "mesh": 0, "children": [0, 1]}]"#,
    );
    std::fs::write(&p, json).unwrap();
    // node 1 lists itself: rejected, naming it
    let r = malformed_reason(load_scene(&p), &p);
    assert!(r.contains("node 1 'loop'") && r.contains("forest"), "{r}");
}

#[test]
fn glb_container() {
    let dir = common::temp_dir("glb");
    let json = TEMPLATE
        .replace("{POSCOUNT}", "3")
        .replace("{MODE}", "4")
        .replace("{IMAGES}", "")
        .replace("{MATERIAL}", "{}")
        .replace(r#""uri": "tri.bin", "#, "");
    let mut j = json.into_bytes();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let bin = tri_bin(2);
    let mut glb = Vec::new();
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&((12 + 8 + j.len() + 8 + bin.len()) as u32).to_le_bytes());
    glb.extend_from_slice(&(j.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&j);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    let p = dir.join("tri.glb");
    std::fs::write(&p, &glb).unwrap();
    let s = load_scene_blocking(&p).unwrap();
    assert_eq!(s.triangle_count(), 1);
    // truncated GLB → error, no panic
    for cut in [0, 10, 30, glb.len() - 5] {
        std::fs::write(&p, &glb[..cut]).unwrap();
        assert!(load_scene(&p).is_err(), "cut {cut}");
    }
}

#[test]
fn truncations_and_garbage_never_panic() {
    let Some(assets) = common::assets() else { return };
    let src = assets.join("gltf_samples/BoxTextured/glTF");
    let dir = common::temp_dir("fuzz");
    for f in std::fs::read_dir(&src).unwrap().filter_map(|e| e.ok()) {
        std::fs::copy(f.path(), dir.join(f.file_name())).unwrap();
    }
    let p = dir.join("BoxTextured.gltf");
    let json = std::fs::read(&p).unwrap();
    let bin_name = std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()).find(|e| e.path().extension().is_some_and(|x| x == "bin")).unwrap().path();
    let bin = std::fs::read(&bin_name).unwrap();
    for i in 0..40 {
        let cut = json.len() * i / 40;
        std::fs::write(&p, &json[..cut]).unwrap();
        // a cut JSON document is never valid: an error naming the file (a panic fails the test:
        // test builds do not catch loader panics)
        match load_scene(&p) {
            Err(e) => assert_eq!(e.path(), p, "{e}"),
            Ok(_) => panic!("JSON cut at {cut} of {} bytes loaded", json.len()),
        }
    }
    std::fs::write(&p, &json).unwrap();
    for cut in [0, 1, bin.len() / 2, bin.len() - 1] {
        std::fs::write(&bin_name, &bin[..cut]).unwrap();
        assert!(load_scene(&p).is_err(), "truncated bin {cut}");
    }
    // corrupted index data: random bytes must give an error or a valid scene, never a panic
    let mut b = bin.clone();
    for (i, x) in b.iter_mut().enumerate() {
        *x = (i as u32).wrapping_mul(2654435761).to_le_bytes()[3];
    }
    std::fs::write(&bin_name, &b).unwrap();
    if let Ok((s, _)) = load_scene(&p) {
        for m in &s.meshes {
            m.validate().unwrap();
        }
    }
}

#[test]
fn extensions_and_missing_files() {
    let dir = common::temp_dir("ext");
    assert!(matches!(load_scene(&dir.join("nope.gltf")), Err(LoadError::NotFound { .. })));
    assert!(matches!(load_scene(&dir.join("nope.obj")), Err(LoadError::NotFound { .. })));
    std::fs::write(dir.join("x.fbx"), b"x").unwrap();
    assert!(matches!(load_scene(&dir.join("x.fbx")), Err(LoadError::Unsupported { .. })));
    assert!(matches!(load_scene(&dir.join("y.fbx")), Err(LoadError::NotFound { .. })));
}

#[test]
fn obj_with_and_without_mtl() {
    let dir = common::temp_dir("obj");
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl brick\nf 1/1 2/2 3/3 4/4\n";
    std::fs::write(dir.join("q.obj"), obj).unwrap();
    // no MTL yet: warning + default material
    let (s, pending) = load_scene(&dir.join("q.obj")).unwrap();
    assert_eq!((s.materials.len(), s.triangle_count(), pending.len()), (1, 2, 0));
    assert_eq!(s.meshes[0].vertices[0].normal, [0.0, 0.0, 1.0], "smooth normals generated");
    assert_eq!(s.meshes[0].vertices[0].uv, [0.0, 1.0], "v flipped to top-left origin");
    let mtl = "newmtl brick\nKa 0.1 0.1 0.1\nKd 0.8 0.4 0.2\nKs 0.5 0.5 0.5\nNs 64\nKe 0.2 0 0\nd 1\nmap_Kd brick.png\nmap_Bump -bm 0.7 brick_n.png\nmap_Ks spec.png\nmap_d brick.png\ndisp h.png\n";
    std::fs::write(dir.join("m.mtl"), mtl).unwrap();
    let (s, pending) = load_scene(&dir.join("q.obj")).unwrap();
    assert_eq!(s.materials.len(), 1);
    let m = &s.materials[0];
    assert_eq!((m.name.as_str(), m.diffuse, m.shininess, m.emissive), ("brick", [0.8, 0.4, 0.2], 64.0, [0.2, 0.0, 0.0]));
    assert_eq!(m.base_color[..3], [0.8, 0.4, 0.2]);
    assert!(m.maps.base_color.is_some_and(|t| t.srgb) && m.maps.normal.is_some_and(|t| !t.srgb));
    assert_eq!(m.normal_scale, 0.7);
    assert!(m.maps.specular.is_some() && m.maps.height.is_some());
    assert_eq!(m.maps.opacity.map(|t| t.texture), m.maps.base_color.map(|t| t.texture), "same file shared");
    assert_eq!((s.textures.len(), pending.len()), (4, 4));
    assert!(pending.iter().any(|p| p.source == TextureSource::File(dir.join("brick_n.png"))));
}
