//! Issue 11 item 1: every class of malformed input to every loader ends in an error that names
//! the file (and the referenced file) and the reason. Test builds do not catch loader panics
//! (feature `no-panic-catch`), so a panic anywhere below fails the test.
mod common;
use common::loader::malformed_reason;

use std::path::{Path, PathBuf};
use voxen::scene::volume::{load_volume_scene, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS};
use voxen::scene::*;
use voxen::voxel::io::ply::parse_ply;
use voxen::voxel::io::raw::{load_dat, load_nrrd, load_volume_checked};
use voxen::voxel::io::vox::{load_vox_volume, VoxScene};
use voxen::voxel::io::IoError;
use voxen::voxel::VoxelRead;

#[test]
fn test_builds_do_not_catch_loader_panics() {
    assert!(!std::hint::black_box(voxen::scene::load::PANICS_CAUGHT), "the tests must be built with the no-panic-catch feature");
}

// ---------------------------------------------------------------- glTF

fn tri_bin() -> Vec<u8> {
    let mut b = Vec::new();
    for c in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        b.extend_from_slice(&c.to_le_bytes());
    }
    for i in [0u32, 1, 2] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

/// A valid one-triangle glTF with `nodes`, `scenes`, and extra top-level members spliced in.
fn gltf(dir: &Path, nodes: &str, scenes: &str, extra: &str, bin_uri: &str) -> PathBuf {
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": {scenes}, "nodes": {nodes},
 "meshes": [{{"name": "tri", "primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
 "buffers": [{{"uri": "{bin_uri}", "byteLength": 48}}],
 "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 12}}],
 "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]}},
               {{"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}}]{extra}}}"#
    );
    std::fs::write(dir.join("tri.bin"), tri_bin()).unwrap();
    let p = dir.join("tri.gltf");
    std::fs::write(&p, json).unwrap();
    p
}

#[test]
fn gltf_node_graph_must_be_a_forest() {
    let dir = common::temp_dir("forest");
    let ok = gltf(&dir, r#"[{"name": "a", "mesh": 0, "children": [1]}, {"name": "b", "mesh": 0}]"#, r#"[{"nodes": [0]}]"#, "", "tri.bin");
    assert_eq!(load_scene_blocking(&ok).expect("a tree loads").instances().len(), 2);
    let cases = [
        // node 2 has two parents: reachable twice
        (r#"[{"name": "a", "children": [2]}, {"name": "b", "children": [2]}, {"name": "shared", "mesh": 0}]"#, r#"[{"nodes": [0, 1]}]"#, "node 2 'shared'"),
        // listed twice by one parent
        (r#"[{"name": "a", "children": [1, 1]}, {"name": "twice", "mesh": 0}]"#, r#"[{"nodes": [0]}]"#, "node 1 'twice'"),
        // a cycle 0 -> 1 -> 0 (reachable from no root)
        (r#"[{"name": "x", "children": [1]}, {"name": "y", "mesh": 0, "children": [0]}]"#, r#"[{"nodes": []}]"#, "ancestor"),
        // its own child
        (r#"[{"name": "self", "mesh": 0, "children": [0]}]"#, r#"[{"nodes": [0]}]"#, "node 0 'self'"),
        // a scene root that is somebody's child
        (r#"[{"name": "p", "children": [1]}, {"name": "c", "mesh": 0}]"#, r#"[{"nodes": [0, 1]}]"#, "node 1 'c'"),
        // the same root twice
        (r#"[{"name": "r", "mesh": 0}]"#, r#"[{"nodes": [0, 0]}]"#, "twice"),
    ];
    for (nodes, scenes, needle) in cases {
        let p = gltf(&dir, nodes, scenes, "", "tri.bin");
        let r = malformed_reason(load_scene(&p), &p);
        assert!(r.contains(needle), "{nodes}: {r}");
    }
}

#[test]
fn gltf_indices_are_checked_naming_the_json_path() {
    let dir = common::temp_dir("indices");
    let bad_attr = r#"[{"name": "n", "mesh": 0}]"#;
    let cases: [(&str, &str, &str); 6] = [
        (bad_attr, r#", "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 4}}}]"#, "materials[0].pbrMetallicRoughness.baseColorTexture.index: texture 4"),
        (bad_attr, r#", "textures": [{"source": 3}]"#, "textures[0].source: image 3"),
        (bad_attr, r#", "images": [{"uri": "a.png"}], "textures": [{"source": 0, "sampler": 9}]"#, "textures[0].sampler: sampler 9"),
        (bad_attr, r#", "images": [{"bufferView": 7, "mimeType": "image/png"}]"#, "images[0].bufferView: bufferView 7"),
        (r#"[{"name": "n", "mesh": 5}]"#, "", "nodes[0].mesh: mesh 5"),
        (r#"[{"name": "n", "mesh": 0, "camera": 2}]"#, "", "nodes[0].camera: camera 2"),
    ];
    for (nodes, extra, needle) in cases {
        let p = gltf(&dir, nodes, r#"[{"nodes": [0]}]"#, extra, "tri.bin");
        let r = malformed_reason(load_scene(&p), &p);
        assert!(r.contains(needle) && r.contains("does not exist"), "{extra}: {r}");
    }
    // accessor and bufferView indices inside the mesh and accessors
    let p = gltf(&dir, bad_attr, r#"[{"nodes": [0]}]"#, "", "tri.bin");
    let json = std::fs::read_to_string(&p).unwrap();
    for (from, to, needle) in [
        (r#""POSITION": 0"#, r#""POSITION": 9"#, "meshes[0].primitives[0].attributes.POSITION: accessor 9"),
        (r#""indices": 1"#, r#""indices": 8"#, "meshes[0].primitives[0].indices: accessor 8"),
        (r#"{"bufferView": 1,"#, r#"{"bufferView": 6,"#, "accessors[1].bufferView: bufferView 6"),
        (r#"{"buffer": 0, "byteOffset": 36"#, r#"{"buffer": 3, "byteOffset": 36"#, "bufferViews[1].buffer: buffer 3"),
    ] {
        std::fs::write(&p, json.replace(from, to)).unwrap();
        let r = malformed_reason(load_scene(&p), &p);
        assert!(r.contains(needle), "{to}: {r}");
    }
}

#[test]
fn gltf_paths_outside_the_folder_are_refused() {
    let dir = common::temp_dir("outside");
    let sub = dir.join("model");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(dir.join("tri.bin"), tri_bin()).unwrap();
    let nodes = r#"[{"name": "n", "mesh": 0}]"#;
    let p = gltf(&sub, nodes, r#"[{"nodes": [0]}]"#, "", "../tri.bin");
    let r = malformed_reason(load_scene(&p), &p);
    assert!(r.contains("buffer 0") && r.contains("'../tri.bin' leaves the model's folder") && r.contains("--allow-outside-paths"), "{r}");
    let abs = dir.join("tri.bin");
    let p = gltf(&sub, nodes, r#"[{"nodes": [0]}]"#, "", abs.to_str().unwrap());
    let r = malformed_reason(load_scene(&p), &p);
    assert!(r.contains("absolute path"), "{r}");
    // an image URI escaping the folder
    let p = gltf(&sub, nodes, r#"[{"nodes": [0]}]"#, r#", "images": [{"uri": "../../secret.png"}]"#, "tri.bin");
    let r = malformed_reason(load_scene(&p), &p);
    assert!(r.contains("image 0") && r.contains("../../secret.png"), "{r}");
    // inside the folder is fine
    let p = gltf(&sub, nodes, r#"[{"nodes": [0]}]"#, "", "./tri.bin");
    assert!(load_scene(&p).is_ok());
}

// ---------------------------------------------------------------- OBJ and textures

#[test]
fn obj_mtl_and_texture_paths_outside_are_refused() {
    let dir = common::temp_dir("obj_outside");
    let sub = dir.join("m");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(dir.join("x.mtl"), "newmtl a\nKd 1 0 0\n").unwrap();
    let obj = sub.join("q.obj");
    std::fs::write(&obj, "mtllib ../x.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n").unwrap();
    let r = malformed_reason(load_scene(&obj), &obj);
    assert!(r.contains("mtllib") && r.contains("../x.mtl"), "{r}");
    std::fs::write(sub.join("y.mtl"), "newmtl a\nmap_Kd /etc/hostname\n").unwrap();
    std::fs::write(&obj, "mtllib y.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n").unwrap();
    let r = malformed_reason(load_scene(&obj), &obj);
    assert!(r.contains("texture") && r.contains("/etc/hostname") && r.contains("absolute"), "{r}");
}

#[test]
fn tga_textures_decode_and_errors_name_the_obj_and_the_image() {
    let dir = common::temp_dir("tga");
    // 2x1 TGA: red, blue (written by the image crate's encoder)
    let img = image::RgbaImage::from_raw(2, 1, vec![255, 0, 0, 255, 0, 0, 255, 255]).unwrap();
    img.save_with_format(dir.join("t.tga"), image::ImageFormat::Tga).unwrap();
    std::fs::write(dir.join("m.mtl"), "newmtl a\nmap_Kd t.tga\n").unwrap();
    let obj = dir.join("q.obj");
    std::fs::write(&obj, "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n").unwrap();
    let s = load_scene_blocking(&obj).expect("TGA texture");
    let t = s.textures[0].as_ref().expect("decoded");
    assert_eq!((t.width, t.height, &t.rgba8[..8]), (2, 1, &[255u8, 0, 0, 255, 0, 0, 255, 255][..]));
    // a broken TGA names the OBJ, the image and the decoder's reason
    std::fs::write(dir.join("t.tga"), [0u8, 0, 2, 0]).unwrap();
    let e = load_scene_blocking(&obj).expect_err("broken TGA");
    let msg = e.to_string();
    assert_eq!((e.path(), e.referenced()), (obj.as_path(), Some(dir.join("t.tga").as_path())));
    assert!(msg.contains("q.obj") && msg.contains("t.tga") && msg.contains("Tga"), "{msg}");
}

#[test]
fn texture_decoding_is_limited_and_the_limit_is_named() {
    let dir = common::temp_dir("limits");
    let wide = load::MAX_TEXTURE_SIDE + 1;
    image::GrayImage::new(wide, 1).save(dir.join("wide.png")).unwrap();
    let p = PendingTexture { index: 0, source: TextureSource::File(dir.join("wide.png")), name: "wide".into(), owner: dir.join("s.gltf") };
    let e = decode_texture(&p).expect_err("over the limit");
    match e.root_cause() {
        LoadError::Unsupported { reason, .. } => assert!(reason.contains("decoder limits") && reason.contains("16384x16384"), "{reason}"),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("s.gltf") && e.to_string().contains("wide.png"), "{e}");
    image::GrayImage::new(wide - 1, 1).save(dir.join("wide.png")).unwrap();
    assert_eq!(decode_texture(&p).expect("at the limit").width, wide - 1);
}

// ---------------------------------------------------------------- .vox

fn chunk(id: &[u8; 4], content: &[u8], children: &[u8]) -> Vec<u8> {
    let mut c = id.to_vec();
    c.extend_from_slice(&(content.len() as u32).to_le_bytes());
    c.extend_from_slice(&(children.len() as u32).to_le_bytes());
    c.extend_from_slice(content);
    c.extend_from_slice(children);
    c
}

fn u32s(v: &[u32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn dict(pairs: &[(&str, &str)]) -> Vec<u8> {
    let mut d = u32s(&[pairs.len() as u32]);
    for (k, v) in pairs {
        d.extend(u32s(&[k.len() as u32]));
        d.extend_from_slice(k.as_bytes());
        d.extend(u32s(&[v.len() as u32]));
        d.extend_from_slice(v.as_bytes());
    }
    d
}

/// A .vox file: models (size, voxels) and optionally translations for a group of transforms.
fn vox(models: &[([u32; 3], Vec<[u8; 4]>)], translations: Option<&[&str]>) -> Vec<u8> {
    let mut children = Vec::new();
    for (size, voxels) in models {
        children.extend(chunk(b"SIZE", &u32s(size), &[]));
        let mut x = u32s(&[voxels.len() as u32]);
        for v in voxels {
            x.extend_from_slice(v);
        }
        children.extend(chunk(b"XYZI", &x, &[]));
    }
    if let Some(ts) = translations {
        // 0: root transform -> 1: group -> (2k+2: transform -> 2k+3: shape of model k)
        let mut root = u32s(&[0]);
        root.extend(dict(&[]));
        root.extend(u32s(&[1, u32::MAX, 0, 1]));
        root.extend(dict(&[]));
        children.extend(chunk(b"nTRN", &root, &[]));
        let mut g = u32s(&[1]);
        g.extend(dict(&[]));
        g.extend(u32s(&[ts.len() as u32]));
        for k in 0..ts.len() as u32 {
            g.extend(u32s(&[2 * k + 2]));
        }
        children.extend(chunk(b"nGRP", &g, &[]));
        for (k, t) in ts.iter().enumerate() {
            let k = k as u32;
            let mut tr = u32s(&[2 * k + 2]);
            tr.extend(dict(&[]));
            tr.extend(u32s(&[2 * k + 3, u32::MAX, 0, 1]));
            tr.extend(dict(&[("_t", t)]));
            children.extend(chunk(b"nTRN", &tr, &[]));
            let mut sh = u32s(&[2 * k + 3]);
            sh.extend(dict(&[]));
            sh.extend(u32s(&[1, k]));
            sh.extend(dict(&[]));
            children.extend(chunk(b"nSHP", &sh, &[]));
        }
    }
    let mut f = b"VOX ".to_vec();
    f.extend(u32s(&[150]));
    f.extend(chunk(b"MAIN", &[], &children));
    f
}

#[test]
fn vox_counts_and_sizes_beyond_the_bytes_are_truncated_errors() {
    let p = Path::new("t.vox");
    let good = vox(&[([2, 2, 2], vec![[0, 0, 0, 1], [1, 1, 1, 2]])], None);
    let s = VoxScene::from_bytes(p, &good).expect("valid");
    assert_eq!(s.models[0].voxels.len(), 2);
    // XYZI declares 1000 voxels, holds 2
    let mut b = good.clone();
    let xyzi = b.windows(4).position(|w| w == b"XYZI").unwrap();
    b[xyzi + 12..xyzi + 16].copy_from_slice(&1000u32.to_le_bytes());
    let e = VoxScene::from_bytes(p, &b).expect_err("count beyond the chunk");
    assert!(e.to_string().contains("truncated") && e.to_string().contains("1000 voxels"), "{e}");
    // MAIN declares more children bytes than the file has
    let mut b = good.clone();
    b[16..20].copy_from_slice(&(10_000u32).to_le_bytes());
    let e = VoxScene::from_bytes(p, &b).expect_err("children beyond the file");
    assert!(e.to_string().contains("truncated"), "{e}");
    // every cut of the file is an error (never a silent empty model)
    for cut in 8..good.len() {
        assert!(VoxScene::from_bytes(p, &good[..cut]).is_err(), "cut {cut} accepted");
    }
    // a voxel outside its model and a zero / huge model size
    let e = VoxScene::from_bytes(p, &vox(&[([2, 2, 2], vec![[5, 0, 0, 1]])], None)).expect_err("outside");
    assert!(e.to_string().contains("outside its size"), "{e}");
    for size in [[0, 2, 2], [2, 100_000, 2]] {
        let e = VoxScene::from_bytes(p, &vox(&[(size, vec![])], None)).expect_err("size");
        assert!(e.to_string().contains("model size"), "{e}");
    }
}

#[test]
fn vox_translations_are_checked_and_extents_capped_before_allocating() {
    let p = Path::new("t.vox");
    let one = || ([1, 1, 1], vec![[0u8, 0, 0, 1]]);
    let s = VoxScene::from_bytes(p, &vox(&[one(), one()], Some(&["0 0 0", "5 0 0"]))).expect("two instances");
    assert_eq!(s.flatten().0.dims(), [6, 1, 1]);
    assert_eq!(s.extent(), [6, 1, 1]);
    // translations near i32::MAX used to overflow the position arithmetic
    let e = VoxScene::from_bytes(p, &vox(&[one()], Some(&["2147483647 0 0"]))).expect_err("huge translation");
    assert!(e.to_string().contains("nTRN _t") && e.to_string().contains("2147483647"), "{e}");
    // two voxels 2^24 apart: refused by the size check before any brick is built
    let far = VoxScene::from_bytes(p, &vox(&[one(), one()], Some(&["-8000000 0 0", "8000000 0 0"]))).expect("parses");
    let e = far.flatten_checked(MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS).expect_err("too wide");
    assert!(e.contains("16000001x1x1"), "{e}");
    let dir = common::temp_dir("vox_far");
    let f = dir.join("far.vox");
    std::fs::write(&f, vox(&[one(), one()], Some(&["-8000000 0 0", "8000000 0 0"]))).unwrap();
    let e = load_vox_volume(&f, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS).expect_err("guarded loader");
    assert!(e.to_string().contains("far.vox"), "{e}");
    let e = load_volume_scene(&f, 4.0).expect_err("render path");
    assert!(e.to_string().contains("far.vox") && e.to_string().contains("16000001"), "{e}");
}

// ---------------------------------------------------------------- .dat / NRRD / PLY

#[test]
fn volume_headers_name_the_header_and_the_raw_file() {
    let dir = common::temp_dir("dat");
    let dat = dir.join("v.dat");
    std::fs::write(&dat, "ObjectFileName: v.raw\nResolution: 4 4 4\nFormat: UCHAR\n").unwrap();
    // missing raw
    let e = load_dat(&dat).expect_err("missing raw");
    let msg = e.to_string();
    assert!(msg.starts_with(&dat.display().to_string()) && msg.contains("v.raw") && msg.contains("ObjectFileName"), "{msg}");
    let le = load_volume_scene(&dat, 4.0).expect_err("scene");
    assert_eq!((le.path(), le.referenced()), (dat.as_path(), Some(dir.join("v.raw").as_path())));
    assert!(matches!(le.root_cause(), LoadError::NotFound { .. }), "{le:?}");
    // truncated raw
    std::fs::write(dir.join("v.raw"), [0u8; 10]).unwrap();
    let e = load_dat(&dat).expect_err("truncated raw");
    assert!(matches!(&e, IoError::Referenced { source, .. } if matches!(**source, IoError::Format { offset: 10, .. })), "{e}");
    assert!(e.to_string().contains("v.dat") && e.to_string().contains("v.raw") && e.to_string().contains("truncated"), "{e}");
    // detached NRRD: same
    let nhdr = dir.join("w.nhdr");
    std::fs::write(&nhdr, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: w.raw\n").unwrap();
    let e = load_nrrd(&nhdr).expect_err("missing");
    assert!(e.to_string().contains("w.nhdr") && e.to_string().contains("w.raw") && e.to_string().contains("data file"), "{e}");
}

#[test]
fn volume_paths_outside_and_sizes_beyond_limits_are_refused_before_reading() {
    let dir = common::temp_dir("dat_outside");
    let dat = dir.join("o.dat");
    std::fs::write(&dat, "ObjectFileName: /etc/hostname\nResolution: 1 1 1\nFormat: UCHAR\n").unwrap();
    let e = load_dat(&dat).expect_err("absolute");
    assert!(e.to_string().contains("ObjectFileName") && e.to_string().contains("absolute"), "{e}");
    let nhdr = dir.join("o.nhdr");
    std::fs::write(&nhdr, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: raw\ndata file: ../x.raw\n").unwrap();
    let e = load_nrrd(&nhdr).expect_err("outside");
    assert!(e.to_string().contains("data file") && e.to_string().contains("../x.raw"), "{e}");
    // a header asking for more than the volume limit: refused naming the field, the raw
    // file (absent here) is never opened
    std::fs::write(&dat, "ObjectFileName: none.raw\nResolution: 2048 2048 2048\nFormat: UCHAR\n").unwrap();
    let e = load_volume_checked(&dat, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS).expect_err("too big");
    assert!(matches!(&e, IoError::Field { field, .. } if field == "Resolution"), "{e}");
    assert!(e.to_string().contains("2048x2048x2048"), "{e}");
}

#[test]
fn ply_counts_are_capped_by_the_bytes_present() {
    let p = Path::new("c.ply");
    // 2^60 vertices declared, a few bytes present: an error at once (no reservation, no loop)
    let b = b"ply\nformat binary_little_endian 1.0\nelement vertex 1152921504606846976\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0".to_vec();
    let e = parse_ply(p, &b).expect_err("count beyond the file");
    assert!(e.to_string().contains("truncated") && e.to_string().contains("'vertex'") && e.to_string().contains("c.ply"), "{e}");
    let a = b"ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n".to_vec();
    assert!(parse_ply(p, &a).expect_err("ascii").to_string().contains("truncated"));
    // an element with no properties and a huge count takes no time and no memory
    let z = b"ply\nformat ascii 1.0\nelement junk 18446744073709551615\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3".to_vec();
    assert_eq!(parse_ply(p, &z).expect("vertex after an empty element").positions, vec![[1.0, 2.0, 3.0]]);
}

#[test]
fn vox_chunks_dot_vox_cannot_parse_are_errors_not_missing_nodes() {
    let p = Path::new("t.vox");
    let one = || ([1, 1, 1], vec![[0u8, 0, 0, 1]]);
    let good = vox(&[one()], Some(&["0 0 0"]));
    assert_eq!(VoxScene::from_bytes(p, &good).expect("valid").instances.len(), 1);
    // corrupt the shape node's model count: dot_vox drops the chunk, which used to leave the
    // model unplaced (an empty scene)
    let mut b = good.clone();
    let shp = b.windows(4).position(|w| w == b"nSHP").unwrap();
    let n_models = shp + 12 + 4 + 4; // id, empty dict
    b[n_models..n_models + 4].copy_from_slice(&7u32.to_le_bytes());
    let e = VoxScene::from_bytes(p, &b).expect_err("corrupt nSHP");
    assert!(e.to_string().contains("nSHP") && e.to_string().contains("scene nodes parsed"), "{e}");
}

#[test]
fn vox_translation_text_and_shared_nodes_are_bounded() {
    let p = Path::new("t.vox");
    let one = || ([1, 1, 1], vec![[0u8, 0, 0, 1]]);
    // a translation that is not three 32-bit integers used to become (0, 0, 0) silently
    for t in ["99999999999 0 0", "1 2", "a b c"] {
        let e = VoxScene::from_bytes(p, &vox(&[one()], Some(&[t]))).expect_err(t);
        assert!(e.to_string().contains("not three 32-bit integers"), "{t}: {e}");
    }
    // group 1 lists 64 children; make every child transform point back at group 1 except the
    // last level: here simply a group whose children are all the same group (a DAG/cycle)
    let mut b = vox(&[one()], Some(&["0 0 0"; 64]));
    // nTRN k (ids 2, 4, ...) -> child 1 (the group) instead of its shape: 64^depth expansions
    let mut o = 0;
    while let Some(i) = b[o..].windows(4).position(|w| w == b"nTRN") {
        let at = o + i;
        let id = u32::from_le_bytes(b[at + 12..at + 16].try_into().unwrap());
        if id >= 2 {
            let child = at + 12 + 4 + 4; // id, empty dict
            b[child..child + 4].copy_from_slice(&1u32.to_le_bytes());
        }
        o = at + 4;
    }
    let e = VoxScene::from_bytes(p, &b).expect_err("expanding graph");
    assert!(e.to_string().contains("nGRP") || e.to_string().contains("deeper than 64"), "{e}");
}
