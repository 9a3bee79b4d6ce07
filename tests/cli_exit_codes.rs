//! Exit codes (issue 11): 2 for every kind of bad input, naming the file and the reason; 1 for
//! internal failures (here: an output that cannot be written). No GPU needed.
mod common;
use std::path::Path;
use std::process::{Command, Output};

fn voxen(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_voxen")).args(args).output().expect("run voxen")
}

fn run(args: &[&str]) -> Output {
    voxen(&args.iter().map(std::ffi::OsStr::new).collect::<Vec<_>>())
}

fn assert_code(out: &Output, code: i32, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "stderr lacks '{n}': {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

fn write_box_obj(p: &Path) {
    let mut obj = String::new();
    for v in [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]] {
        obj += &format!("v {} {} {}\n", v[0], v[1], v[2]);
    }
    for f in ["1 3 2", "1 4 3", "5 6 7", "5 7 8", "1 2 6", "1 6 5", "2 3 7", "2 7 6", "3 4 8", "3 8 7", "4 1 5", "4 5 8"] {
        obj += &format!("f {f}\n");
    }
    std::fs::write(p, obj).expect("write obj");
}

#[test]
fn unknown_benchmark_exits_2() {
    assert_code(&run(&["bench", "nonsense"]), 2, &["unknown benchmark 'nonsense'"]);
}

#[test]
fn voxelize_bad_input_exits_2() {
    let dir = common::temp_dir("exit_voxelize");
    let empty = dir.join("empty.obj");
    std::fs::write(&empty, "v 0 0 0\nv 1 0 0\n").unwrap();
    assert_code(&run(&["voxelize", s(&empty), "--res", "8"]), 2, &["no finite triangles to voxelize"]);
    let boxp = dir.join("box.obj");
    write_box_obj(&boxp);
    assert_code(&run(&["voxelize", s(&boxp), "--res", "abc"]), 2, &["--res 'abc'"]);
    assert_code(&run(&["voxelize", s(&boxp), "--res", "8", "--out", s(&dir.join("x.xyz"))]), 2, &["x.xyz", "unknown output format"]);
    assert_code(&run(&["voxelize", s(&dir.join("missing.obj"))]), 2, &["missing.obj", "not found"]);
    let fbx = dir.join("m.fbx");
    std::fs::write(&fbx, "x").unwrap();
    assert_code(&run(&["voxelize", s(&fbx)]), 2, &["m.fbx", "unsupported"]);
    // the same box voxelizes fine (the failures above are about the input)
    let ok = run(&["voxelize", s(&boxp), "--res", "8", "--out", s(&dir.join("b.vox"))]);
    assert_eq!(ok.status.code(), Some(0), "{}", String::from_utf8_lossy(&ok.stderr));
}

#[test]
fn mesh_bad_input_exits_2_and_an_unwritable_output_exits_1() {
    let dir = common::temp_dir("exit_mesh");
    let boxp = dir.join("box.obj");
    write_box_obj(&boxp);
    let vox = dir.join("b.vox");
    let ok = run(&["voxelize", s(&boxp), "--res", "8", "--out", s(&vox)]);
    assert_eq!(ok.status.code(), Some(0), "{}", String::from_utf8_lossy(&ok.stderr));
    let good = std::fs::read(&vox).unwrap();
    let ok = run(&["mesh", s(&vox), "--out", s(&dir.join("m.gltf"))]);
    assert_eq!(ok.status.code(), Some(0), "{}", String::from_utf8_lossy(&ok.stderr));
    // truncated .vox
    let cut = dir.join("cut.vox");
    std::fs::write(&cut, &good[..good.len() / 2]).unwrap();
    assert_code(&run(&["mesh", s(&cut), "--out", s(&dir.join("m.gltf"))]), 2, &["cut.vox", "truncated"]);
    // unknown input and output types
    assert_code(&run(&["mesh", s(&boxp), "--out", s(&dir.join("m.gltf"))]), 2, &["box.obj", "unknown input format"]);
    assert_code(&run(&["mesh", s(&vox), "--out", s(&dir.join("m.stl"))]), 2, &["m.stl", "unknown output format"]);
    // an output in a folder that does not exist: internal failure, exit 1
    let out = dir.join("no/such/dir/m.gltf");
    assert_code(&run(&["mesh", s(&vox), "--out", s(&out)]), 1, &["m.gltf"]);
}

#[test]
fn outside_paths_exit_2_unless_allowed() {
    let dir = common::temp_dir("exit_outside");
    let sub = dir.join("v");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(dir.join("x.raw"), [255u8; 8]).unwrap();
    let nhdr = sub.join("x.nhdr");
    std::fs::write(&nhdr, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: ../x.raw\n").unwrap();
    let out = dir.join("m.obj");
    assert_code(&run(&["mesh", s(&nhdr), "--out", s(&out)]), 2, &["x.nhdr", "data file", "../x.raw", "--allow-outside-paths"]);
    let ok = run(&["mesh", s(&nhdr), "--out", s(&out), "--allow-outside-paths"]);
    assert_eq!(ok.status.code(), Some(0), "{}", String::from_utf8_lossy(&ok.stderr));
    assert!(out.exists());
    let help = run(&["--help"]);
    let h = String::from_utf8_lossy(&help.stdout);
    assert!(h.contains("--allow-outside-paths") && h.contains("2 bad input") && h.contains("1 internal failure"), "{h}");
}

/// The formats of issue 14: malformed gzip NRRD, PLY and slice folders exit 2 from `render`
/// (the scene loads before any GPU work), `voxelize` and `mesh`, naming the file.
#[test]
fn new_volume_and_point_formats_exit_2_when_malformed() {
    use std::io::Write;
    let dir = common::temp_dir("exit_formats");
    let out = dir.join("o.png");
    // gzip NRRD: a cut stream, a bomb, bzip2
    let mut z = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(&vec![0u8; 1 << 20]).unwrap();
    let z = z.finish().unwrap();
    let hdr = |enc: &str| format!("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: {enc}\n\n").into_bytes();
    let bomb = dir.join("bomb.nrrd");
    std::fs::write(&bomb, [hdr("gzip"), z.clone()].concat()).unwrap();
    assert_code(&run(&["render", s(&bomb), "--out", s(&out)]), 2, &["bomb.nrrd", "more than the 64 bytes"]);
    assert_code(&run(&["mesh", s(&bomb), "--out", s(&dir.join("m.obj"))]), 2, &["bomb.nrrd"]);
    let cut = dir.join("cut.nrrd");
    std::fs::write(&cut, [hdr("gzip"), z[..z.len() / 3].to_vec()].concat()).unwrap();
    assert_code(&run(&["render", s(&cut), "--out", s(&out)]), 2, &["cut.nrrd", "gzip"]);
    let bz = dir.join("bz.nrrd");
    std::fs::write(&bz, [hdr("bzip2"), b"BZh91AY".to_vec()].concat()).unwrap();
    assert_code(&run(&["render", s(&bz), "--out", s(&out)]), 2, &["bz.nrrd", "encoding", "bzip2"]);
    // PLY: truncated binary, bad face index, no vertices
    let ply = dir.join("bad.ply");
    std::fs::write(&ply, b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0").unwrap();
    assert_code(&run(&["render", s(&ply), "--out", s(&out)]), 2, &["bad.ply", "truncated"]);
    assert_code(&run(&["voxelize", s(&ply), "--res", "8"]), 2, &["bad.ply", "truncated"]);
    let face = dir.join("face.ply");
    std::fs::write(&face, b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n").unwrap();
    assert_code(&run(&["render", s(&face), "--out", s(&out)]), 2, &["face.ply", "out of range"]);
    assert_code(&run(&["voxelize", s(&face), "--res", "8"]), 2, &["face.ply", "out of range"]);
    let nan = dir.join("nan.ply");
    std::fs::write(&nan, b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\nnan nan nan\n").unwrap();
    assert_code(&run(&["render", s(&nan), "--out", s(&out)]), 2, &["nan.ply", "no finite points"]);
    assert_code(&run(&["render", s(&nan), "--out", s(&out), "--point-size=-3"]), 2, &["point-size", "positive"]);
    // a slice folder with a mismatched slice, and an empty one
    let stack = dir.join("stack");
    std::fs::create_dir_all(&stack).unwrap();
    image::GrayImage::new(4, 4).save(stack.join("a1.png")).unwrap();
    image::GrayImage::new(5, 4).save(stack.join("a2.png")).unwrap();
    assert_code(&run(&["render", s(&stack), "--out", s(&out)]), 2, &["stack", "a2.png", "5x4"]);
    let empty = dir.join("empty_stack");
    std::fs::create_dir_all(&empty).unwrap();
    assert_code(&run(&["render", s(&empty), "--out", s(&out)]), 2, &["empty_stack", "no .png"]);
    assert!(!out.exists(), "no image for bad input");
}

#[test]
fn unknown_anti_aliasing_mode_exits_2() {
    // `--aa` takes off, fxaa or taa (issue 12); anything else is bad input, not a panic.
    assert_code(&run(&["render", "--aa", "msaa", "--out", "/nonexistent/x.png"]), 2, &["unknown anti-aliasing mode 'msaa'", "off, fxaa or taa"]);
}
