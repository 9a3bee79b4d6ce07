#![allow(clippy::same_item_push)]
mod common;
use common::*;
use std::path::{Path, PathBuf};
use voxen::voxel::io::ply::{load_ply, parse_ply, points_to_voxels};
use voxen::voxel::io::raw::{decode_raw, load_dat, load_nrrd, Endian, RawSpec, ScalarType};
use voxen::voxel::io::vox::{load_vox, save_vox, save_vox_scene, VoxScene};
use voxen::voxel::io::IoError;
use voxen::voxel::mesh::export::{write_gltf, write_obj};
use voxen::voxel::mesh::{mesh_volume, Method};
use voxen::voxel::VoxelRead;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("voxen_voxel_io_{}", std::process::id()));
    let _ = std::fs::create_dir_all(&d);
    d.join(name)
}

fn vox_files(dir: &Path, out: &mut Vec<PathBuf>) {
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                vox_files(&p, out);
            } else if p.extension().is_some_and(|e| e == "vox") {
                out.push(p);
            }
        }
    }
}

#[test]
fn every_vox_asset_round_trips_and_not_a_vox_fails() {
    let Some(a) = assets() else { return };
    let mut files = Vec::new();
    vox_files(&a.join("vox"), &mut files);
    files.sort();
    assert!(files.len() >= 30, "{}", files.len());
    let mut ok = 0;
    for f in &files {
        if f.file_name().is_some_and(|n| n == "not_a.vox") {
            let e = load_vox(f).expect_err("not_a.vox must fail");
            let msg = e.to_string();
            assert!(msg.contains("not_a.vox"), "{msg}");
            continue;
        }
        let scene = load_vox(f).unwrap_or_else(|e| panic!("{e}"));
        let (map, _) = scene.flatten();
        // scene-level round trip: models, palette, materials, instances
        let p = tmp("scene.vox");
        save_vox_scene(&p, &scene).expect("save scene");
        let back = load_vox(&p).expect("reload scene");
        assert_eq!(back.models, scene.models, "{}", f.display());
        assert_eq!(back.palette, scene.palette, "{}", f.display());
        assert_eq!(back.materials.len(), scene.materials.len(), "{}", f.display());
        assert_eq!(back.world_voxels(), scene.world_voxels(), "{}", f.display());
        // volume-level round trip: flattened voxels and colours
        let p2 = tmp("flat.vox");
        save_vox(&p2, &map).expect("save volume");
        let (map2, _) = load_vox(&p2).expect("reload volume").flatten();
        assert_eq!(map2.sorted_voxels(), map.sorted_voxels(), "{}", f.display());
        ok += 1;
    }
    assert!(ok >= 30);
}

#[test]
fn corrupt_and_truncated_vox_give_errors_not_panics() {
    let Some(a) = assets() else { return };
    let f = a.join("vox/ephtracy_voxel-model/vox/character/chr_knight.vox");
    let bytes = std::fs::read(&f).expect("read");
    for cut in [0usize, 3, 7, 11, 20, 57, bytes.len() / 2, bytes.len() - 1] {
        let r = VoxScene::from_bytes(&f, &bytes[..cut]);
        match r {
            Err(IoError::Format { offset, .. }) => assert!(offset as usize <= cut),
            Err(e) => panic!("cut {cut}: expected an offset, got {e}"),
            Ok(_) => panic!("cut {cut}: truncated file accepted"),
        }
    }
    let mut rng = Rng(3);
    for _ in 0..200 {
        let mut b = bytes.clone();
        for _ in 0..4 {
            let i = rng.below(b.len() as u32) as usize;
            b[i] = rng.next_u64() as u8;
        }
        // called directly: a panic fails the test with its message
        if let Err(e) = VoxScene::from_bytes(&f, &b).map(|s| s.flatten().0.count()) {
            assert!(e.to_string().contains("chr_knight.vox"), "{e}");
        }
    }
}

#[test]
fn hydrogen_atom_dat_loads_and_raw_errors() {
    let Some(a) = assets() else { return };
    let g = load_dat(&a.join("volumes/hydrogen_atom/hydrogenatom.dat")).expect("dat");
    assert_eq!(g.dims, [128; 3]);
    let (lo, hi) = g.range().expect("range");
    assert!(hi > lo && hi <= 255.0);
    // truncated raw: error names the file and the offset
    let p = Path::new("cut.raw");
    let spec = RawSpec { dims: [4, 4, 4], ty: ScalarType::U16, endian: Endian::Big, offset: 0 };
    let e = decode_raw(p, &[0u8; 100], &spec).expect_err("truncated");
    assert!(matches!(e, IoError::Format { offset: 100, .. }), "{e}");
    assert!(e.to_string().contains("cut.raw"));
    // big endian u16 decoding
    let mut b = vec![0u8; 128];
    b[0] = 1;
    b[1] = 2;
    let g = decode_raw(p, &b, &spec).expect("decode");
    assert_eq!(g.data[0], 258.0);
}

#[test]
fn nrrd_attached_and_header_errors() {
    let p = tmp("v.nrrd");
    let mut b = b"NRRD0004\n# test\ntype: float\ndimension: 3\nsizes: 2 3 4\nendian: little\nencoding: raw\n\n".to_vec();
    for i in 0..24 {
        b.extend_from_slice(&(i as f32 * 0.5).to_le_bytes());
    }
    std::fs::write(&p, &b).expect("write");
    let g = load_nrrd(&p).expect("nrrd");
    assert_eq!(g.dims, [2, 3, 4]);
    assert_eq!(g.data[23], 11.5);
    std::fs::write(&p, &b[..b.len() - 3]).expect("write");
    assert!(matches!(load_nrrd(&p), Err(IoError::Format { .. })));
    // bzip2 is refused naming the field (gzip is supported: tests/volume_formats.rs)
    let bad = b"NRRD0004\ntype: float\ndimension: 3\nsizes: 2 3 4\nencoding: bzip2\n\n".to_vec();
    std::fs::write(&p, &bad).expect("write");
    let e = load_nrrd(&p).expect_err("bzip2");
    assert!(e.to_string().contains("encoding"), "{e}");
}

#[test]
fn ply_ascii_bunny_and_binary_variants() {
    let Some(a) = assets() else { return };
    let pc = load_ply(&a.join("pointcloud/stanford_bunny/bun000.ply")).expect("bunny");
    assert_eq!(pc.positions.len(), 40256);
    let (m, _) = points_to_voxels(&pc, 0.002).expect("voxels");
    assert!(m.count() > 1000 && m.count() <= 40256);
    // binary little / big endian with an unknown list element in between
    for (fmt, be) in [("binary_little_endian", false), ("binary_big_endian", true)] {
        let mut b = format!(
            "ply\nformat {fmt} 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        )
        .into_bytes();
        for i in 0..3 {
            for c in [i as f32, 2.0 * i as f32, -1.0] {
                b.extend_from_slice(&if be { c.to_be_bytes() } else { c.to_le_bytes() });
            }
            b.extend_from_slice(&[10 * i as u8, 20, 30]);
        }
        b.push(3);
        for i in 0..3i32 {
            b.extend_from_slice(&if be { i.to_be_bytes() } else { i.to_le_bytes() });
        }
        let pc = parse_ply(Path::new("t.ply"), &b).expect("binary ply");
        assert_eq!(pc.positions, vec![[0.0, 0.0, -1.0], [1.0, 2.0, -1.0], [2.0, 4.0, -1.0]]);
        assert_eq!(pc.colors.as_ref().map(|c| c[2]), Some([20, 20, 30, 255]));
        let e = parse_ply(Path::new("t.ply"), &b[..b.len() - 5]).expect_err("truncated");
        assert!(matches!(e, IoError::Format { .. }) && e.to_string().contains("t.ply"), "{e}");
    }
    let e = parse_ply(Path::new("a.ply"), b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5").expect_err("short ascii");
    assert!(e.to_string().contains("a.ply"), "{e}");
    assert!(parse_ply(Path::new("b.ply"), b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n").is_err());
}

const VALIDATE_JS: &str = r#"
const fs = require('fs');
const validator = require('gltf-validator');
const file = process.argv[1];
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), { uri: file })
  .then((r) => { console.log(JSON.stringify(r.issues.messages)); console.log('errors=' + r.issues.numErrors); process.exit(r.issues.numErrors === 0 ? 0 : 1); })
  .catch((e) => { console.error(e); process.exit(2); });
"#;

/// Runs the Khronos glTF-Validator (npm `gltf-validator`) through node. `None` when node or the
/// package is unavailable (panics instead when `CI` is set).
fn khronos_validate(file: &Path) -> Option<bool> {
    let root = std::process::Command::new("npm").args(["root", "-g"]).output().ok().map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let out = std::process::Command::new("node")
        .env("NODE_PATH", root.unwrap_or_default())
        .args(["-e", VALIDATE_JS, file.to_str().unwrap_or_default()])
        .output();
    match out {
        Ok(o) if o.status.code() == Some(0) || o.status.code() == Some(1) => {
            println!("{}", String::from_utf8_lossy(&o.stdout));
            Some(o.status.code() == Some(0))
        }
        other => {
            let msg = format!("gltf-validator not runnable (npm install -g gltf-validator): {other:?}");
            if std::env::var_os("CI").is_some() {
                panic!("{msg}");
            }
            eprintln!("notice: {msg}");
            None
        }
    }
}

#[test]
fn exported_gltf_passes_khronos_validator_and_obj_writes() {
    use voxen::voxel::{DenseGrid, Voxel, VoxelWrite};
    let mut g = DenseGrid::new([10, 10, 10]);
    for z in 2..7 {
        for y in 1..8 {
            for x in 3..9 {
                if (x + y + z) % 5 != 0 {
                    g.set([x, y, z], Voxel::from_rgba([(x * 20) as u8, (y * 20) as u8, 200, 255]));
                }
            }
        }
    }
    for (m, ext) in [(Method::Cubes, "gltf"), (Method::Greedy, "glb"), (Method::SurfaceNets, "gltf")] {
        let mesh = mesh_volume(&g, m);
        let p = tmp(&format!("mesh_{m:?}.{ext}"));
        write_gltf(&p, &mesh).expect("write gltf");
        let (doc, _, _) = gltf::import(&p).expect("gltf crate re-import");
        assert_eq!(doc.meshes().count(), 1);
        if let Some(valid) = khronos_validate(&p) {
            assert!(valid, "{m:?} {ext}: validator reported errors");
        }
        let o = tmp(&format!("mesh_{m:?}.obj"));
        write_obj(&o, &mesh).expect("obj");
        let text = std::fs::read_to_string(&o).expect("read obj");
        assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), mesh.triangle_count());
    }
}

#[test]
fn corrupt_ply_and_headers_never_panic() {
    let mut base = b"ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
    for i in 0..12 {
        base.extend_from_slice(&(i as f32).to_le_bytes());
    }
    for _ in 0..2 {
        base.push(3);
        for i in 0..3i32 {
            base.extend_from_slice(&i.to_le_bytes());
        }
    }
    assert_eq!(parse_ply(Path::new("f.ply"), &base).map(|p| p.positions.len()).ok(), Some(4));
    let mut rng = Rng(11);
    for _ in 0..500 {
        let mut b = base.clone();
        for _ in 0..3 {
            let i = rng.below(b.len() as u32) as usize;
            b[i] = rng.next_u64() as u8;
        }
        let cut = rng.below(b.len() as u32 + 1) as usize;
        // called directly: a panic fails the test with its message
        if let Err(e) = parse_ply(Path::new("f.ply"), &b[..cut]).map(|p| p.positions.len()) {
            assert!(e.to_string().contains("f.ply"), "{e}");
        }
    }
    // NRRD / .dat headers with garbage
    for (name, text) in [("g.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 99999999 99999999 99999999\nencoding: raw\n\n"),
                         ("h.nrrd", "NRRD0004\ntype: quaternion\n\n"),
                         ("i.dat", "ObjectFileName: nothing.raw\nResolution: 1 2\nFormat: UCHAR\n")] {
        let p = tmp(name);
        std::fs::write(&p, text).expect("write");
        let r = voxen::voxel::io::raw::load_volume(&p);
        let e = r.expect_err(name);
        assert!(e.to_string().contains(name), "{e}");
    }
}
