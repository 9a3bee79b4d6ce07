mod common;
use common::*;
use voxen::voxel::cli::*;
use voxen::voxel::input::load_model;
use voxen::voxel::octree::Octree;
use voxen::voxel::voxelize::{voxelize, Resolution, VoxelizeOptions};
use voxen::voxel::{BrickMap, Voxel, VoxelRead, VoxelWrite};

#[test]
fn resolution_parsing() {
    assert_eq!(parse_resolution("64").ok(), Some(Resolution::Cube(64)));
    assert_eq!(parse_resolution("8x16x4").ok(), Some(Resolution::Dims([8, 16, 4])));
    assert!(parse_resolution("0").is_err());
    assert!(parse_resolution("8x8").is_err());
    assert!(parse_resolution("abc").is_err());
}

#[test]
fn voxelize_and_mesh_commands_write_files() {
    let dir = std::env::temp_dir().join(format!("voxen_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let (p, idx) = box_mesh([0.0; 3], [2.0, 1.0, 1.0]);
    let mut obj = String::new();
    for v in &p {
        obj += &format!("v {} {} {}\n", v[0], v[1], v[2]);
    }
    for t in idx.chunks(3) {
        obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    let model = dir.join("box.obj");
    std::fs::write(&model, obj).expect("write obj");
    for out in ["b.vox", "b.raw", "b.gltf", "b.obj"] {
        let args = VoxelizeArgs {
            model: model.clone(),
            res: "16".into(),
            solid: true,
            allow_open: false,
            out: Some(dir.join(out)),
            method: MeshMethod::Greedy,
        };
        run_voxelize(&args).expect(out);
        assert!(dir.join(out).exists());
    }
    assert_eq!(std::fs::metadata(dir.join("b.raw")).map(|m| m.len()).ok(), Some(16 * 8 * 8));
    assert!(dir.join("b.nhdr").exists());
    let g = voxen::voxel::io::raw::load_nrrd(&dir.join("b.nhdr")).expect("nhdr");
    assert_eq!(g.data.iter().filter(|&&v| v > 0.0).count(), 16 * 8 * 8);
    for m in [MeshMethod::Cubes, MeshMethod::Greedy, MeshMethod::SurfaceNets] {
        let a = MeshArgs { input: dir.join("b.vox"), method: m, out: dir.join("m.gltf"), iso: 128.0 };
        run_mesh(&a).expect("mesh");
    }
    let bad = VoxelizeArgs { model: dir.join("missing.obj"), res: "8".into(), solid: false, allow_open: false, out: None, method: MeshMethod::Cubes };
    let e = run_voxelize(&bad).expect_err("missing file");
    assert!(format!("{e:#}").contains("missing.obj"));
}

#[test]
fn gltf_input_with_base_colour_texture() {
    let Some(a) = assets() else { return };
    let input = load_model(&a.join("gltf_samples/BoxTextured/glTF/BoxTextured.gltf")).expect("gltf");
    assert!(input.iter().any(|m| m.texture.is_some() && m.uvs.is_some()));
    let v = voxelize(&input, &VoxelizeOptions { resolution: Resolution::Cube(24), ..Default::default() }).expect("voxelize");
    let mut colours = std::collections::HashSet::new();
    v.voxels.for_each_occupied(&mut |_, vx| {
        colours.insert(vx.rgba);
    });
    assert!(colours.len() > 3, "texture colours expected, got {colours:?}");
}

#[test]
fn octree_prunes_empty_space() {
    let mut m = BrickMap::new([64; 3]);
    m.set([1, 2, 3], Voxel::from_rgba([1; 4]));
    let t = Octree::build(&m, 1);
    assert_eq!(t.empty_extent([1, 2, 3]), 0);
    assert_eq!(t.empty_extent([40, 40, 40]), 32);
    assert!(t.node_count() <= 7);
    let empty = Octree::build(&BrickMap::new([16; 3]), 1);
    assert_eq!(empty.empty_extent([0, 0, 0]), 16);
}

#[test]
fn obj_with_map_kd_texture() {
    let dir = std::env::temp_dir().join(format!("voxen_objtex_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    // 2×2 texture: left column red, right column blue
    let img = image::RgbaImage::from_raw(2, 2, vec![255, 0, 0, 255, 0, 0, 255, 255, 255, 0, 0, 255, 0, 0, 255, 255]).expect("img");
    img.save(dir.join("tex.png")).expect("png");
    std::fs::write(dir.join("q.mtl"), "newmtl m\nKd 1 1 1\nmap_Kd tex.png\n").expect("mtl");
    let obj = "mtllib q.mtl\nv 0 0 0.5\nv 4 0 0.5\nv 4 4 0.5\nv 0 4 0.5\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
    std::fs::write(dir.join("q.obj"), obj).expect("obj");
    let input = voxen::voxel::input::load_model(&dir.join("q.obj")).expect("load");
    assert!(input[0].texture.is_some());
    let o = VoxelizeOptions { resolution: Resolution::Dims([4, 4, 1]), bounds: Some(([0.0; 3], [4.0, 4.0, 1.0])), solid: false, allow_open: false };
    let v = voxelize(&input, &o).expect("voxelize");
    assert_eq!(v.voxels.get([0, 1, 0]).map(|v| v.rgba), Some([255, 0, 0, 255]));
    assert_eq!(v.voxels.get([3, 2, 0]).map(|v| v.rgba), Some([0, 0, 255, 255]));
    std::fs::write(dir.join("q.mtl"), "newmtl m\nmap_Kd missing.png\n").expect("mtl");
    let e = voxen::voxel::input::load_model(&dir.join("q.obj")).expect_err("missing texture");
    assert!(e.to_string().contains("missing.png"), "{e}");
}
