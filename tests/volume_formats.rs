//! Scalar volume formats (issue 14): gzip NRRD, every NRRD scalar type and endianness
//! (normalised with the data's real range), decompression bombs and truncated streams, the
//! spacing / orientation fields (world bounds keep the header's proportions), `.dat`
//! `SliceThickness`, and folders of PNG/TIFF slices (natural order, mismatch errors). The test
//! files are written here, in a temp dir. No GPU needed.
mod common;
use std::io::Write;
use std::path::{Path, PathBuf};

use glam::DVec3;
use voxen::scene::volume::load_volume_scene;
use voxen::scene::{load_scene, LoadError, SceneVolume, VolumeData};
use voxen::voxel::io::raw::{load_nrrd, load_volume_with_geometry, parse_nrrd, Encoding, ScalarType};
use voxen::voxel::io::slices::{list_slices, load_slice_stack};

/// A file in this test binary's temp folder (created once, shared by the parallel tests: each
/// test uses its own file names).
fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("voxen_volume_formats_{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join(name)
}

fn gzip(b: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(b).expect("gzip");
    e.finish().expect("gzip")
}

fn header(ty: &str, sizes: [u32; 3], endian: &str, encoding: &str, extra: &str) -> Vec<u8> {
    format!("NRRD0004\n# voxen test\ntype: {ty}\ndimension: 3\nsizes: {} {} {}\nendian: {endian}\nencoding: {encoding}\n{extra}\n", sizes[0], sizes[1], sizes[2]).into_bytes()
}

fn write(name: &str, parts: &[&[u8]]) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, parts.concat()).expect("write");
    p
}

fn scalar(v: &SceneVolume) -> &[u16] {
    match &v.data {
        VolumeData::Scalar(s) => s,
        other => panic!("not scalar: {other:?}"),
    }
}

fn one_volume(p: &Path) -> SceneVolume {
    let mut s = load_volume_scene(p, 4.0).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.volumes.len(), 1);
    s.volumes.remove(0)
}

/// Every NRRD type name (and aliases), both endiannesses, raw and gzip: the samples decode to
/// the values written, and the scene volume normalises them with the real min/max.
#[test]
fn every_scalar_type_and_alias_decodes_and_normalises_with_the_real_range() {
    // (names, size, encoder of a value)
    type Enc = fn(f64, bool) -> Vec<u8>;
    macro_rules! enc {
        ($t:ty) => {
            (|v: f64, be: bool| if be { (v as $t).to_be_bytes().to_vec() } else { (v as $t).to_le_bytes().to_vec() }) as Enc
        };
    }
    let types: &[(&[&str], ScalarType, Enc, [f64; 2])] = &[
        (&["signed char", "int8", "int8_t"], ScalarType::I8, enc!(i8), [-100.0, 27.0]),
        (&["uchar", "unsigned char", "uint8", "uint8_t"], ScalarType::U8, enc!(u8), [3.0, 250.0]),
        (&["short", "short int", "signed short", "signed short int", "int16", "int16_t"], ScalarType::I16, enc!(i16), [-30000.0, 1234.0]),
        (&["ushort", "unsigned short", "unsigned short int", "uint16", "uint16_t"], ScalarType::U16, enc!(u16), [100.0, 65000.0]),
        (&["int", "signed int", "int32", "int32_t"], ScalarType::I32, enc!(i32), [-2_000_000_000.0, 5.0]),
        (&["uint", "unsigned int", "uint32", "uint32_t"], ScalarType::U32, enc!(u32), [7.0, 4_000_000_000.0]),
        (&["longlong", "long long", "long long int", "signed long long", "signed long long int", "int64", "int64_t"], ScalarType::I64, enc!(i64), [-1e15, 3e15]),
        (&["ulonglong", "unsigned long long", "unsigned long long int", "uint64", "uint64_t"], ScalarType::U64, enc!(u64), [0.0, 1.8e19]),
        (&["float"], ScalarType::F32, enc!(f32), [-2.5, 0.75]),
        (&["double"], ScalarType::F64, enc!(f64), [1e-3, 9.5]),
    ];
    let dims = [3u32, 2, 2];
    let n = 12;
    for (names, ty, enc, [lo, hi]) in types {
        // lo at voxel 0, hi at voxel 11, the rest in between (exactly representable steps)
        let vals: Vec<f64> = (0..n).map(|i| if i == n - 1 { *hi } else { lo + (hi - lo) * (i as f64 / (n - 1) as f64 * 0.5) }).collect();
        for name in names.iter() {
            assert_eq!(ScalarType::parse(name), Some(*ty), "{name}");
            for (endian, be) in [("little", false), ("big", true)] {
                let body: Vec<u8> = vals.iter().flat_map(|&v| enc(v, be)).collect();
                for encoding in ["raw", "gzip", "gz"] {
                    let data = if encoding == "raw" { body.clone() } else { gzip(&body) };
                    let p = write(&format!("t_{}_{endian}_{encoding}.nrrd", name.replace(' ', "_")), &[&header(name, dims, endian, encoding, ""), &data]);
                    let g = load_nrrd(&p).unwrap_or_else(|e| panic!("{name} {endian} {encoding}: {e}"));
                    assert_eq!(g.dims, dims);
                    // the decoded values are the written ones (as f32)
                    for (i, (&got, &want)) in g.data.iter().zip(&vals).enumerate() {
                        let want = enc_round_trip(*ty, want);
                        assert!((got as f64 - want).abs() <= want.abs() * 1e-6 + 1e-6, "{name} {endian} {encoding} [{i}]: {got} != {want}");
                    }
                    let v = one_volume(&p);
                    let s = scalar(&v);
                    let (rlo, rhi) = v.value_range;
                    let (wlo, whi) = (enc_round_trip(*ty, *lo), enc_round_trip(*ty, *hi));
                    assert!((rlo - wlo).abs() <= wlo.abs() * 1e-6 + 1e-6 && (rhi - whi).abs() <= whi.abs() * 1e-6 + 1e-6, "{name}: range {rlo}..{rhi}, wrote {wlo}..{whi}");
                    assert_eq!(s[0], 0, "{name}: the minimum normalises to 0");
                    assert_eq!(s[n - 1], 65535, "{name}: the maximum normalises to 1");
                    // a middle sample: (v - lo) / (hi - lo), to one 16-bit step
                    let want = ((g.data[4] as f64 - rlo) / (rhi - rlo) * 65535.0).round();
                    assert!((s[4] as f64 - want).abs() <= 1.0, "{name}: voxel 4 is {} not {want}", s[4]);
                    assert!((v.value([1, 1, 0]).unwrap_or(f64::NAN) - g.data[4] as f64).abs() <= (rhi - rlo) / 65535.0 + 1e-9);
                }
            }
        }
    }
}

/// The value as the file stores it, then as the loader's f32.
fn enc_round_trip(ty: ScalarType, v: f64) -> f64 {
    let stored = match ty {
        ScalarType::I8 => v as i8 as f64,
        ScalarType::U8 => v as u8 as f64,
        ScalarType::I16 => v as i16 as f64,
        ScalarType::U16 => v as u16 as f64,
        ScalarType::I32 => v as i32 as f64,
        ScalarType::U32 => v as u32 as f64,
        ScalarType::I64 => v as i64 as f64,
        ScalarType::U64 => v as u64 as f64,
        ScalarType::F32 => v as f32 as f64,
        ScalarType::F64 => v,
    };
    stored as f32 as f64
}

#[test]
fn big_endian_uint16_gzip_normalises_to_the_expected_values() {
    let vals: [u16; 8] = [1000, 1000, 2000, 3000, 4000, 5000, 6000, 9000];
    let body: Vec<u8> = vals.iter().flat_map(|v| v.to_be_bytes()).collect();
    let p = write("be16.nrrd", &[&header("unsigned short", [2, 2, 2], "big", "gzip", ""), &gzip(&body)]);
    let v = one_volume(&p);
    assert_eq!(v.value_range, (1000.0, 9000.0));
    let want: Vec<u16> = vals.iter().map(|&x| ((x as f64 - 1000.0) / 8000.0 * 65535.0).round() as u16).collect();
    assert_eq!(scalar(&v), &want[..]);
    // read as little endian the same bytes give other values: the field is honoured
    let p2 = write("be16_as_le.nrrd", &[&header("unsigned short", [2, 2, 2], "little", "gzip", ""), &gzip(&body)]);
    assert_ne!(scalar(&one_volume(&p2)), &want[..]);
}

#[test]
fn detached_gzip_header_with_byte_skip_reads_the_data_file() {
    let mut body = vec![0xAAu8; 5]; // 5 bytes skipped in the decompressed stream
    body.extend([1u8, 2, 3, 4, 5, 6, 7, 8]);
    std::fs::write(tmp("det.raw.gz"), gzip(&body)).expect("write");
    let p = write("det.nhdr", &[&header("uchar", [2, 2, 2], "little", "gzip", "byte skip: 5\ndata file: det.raw.gz\n")]);
    let h = parse_nrrd(&p, &std::fs::read(&p).expect("read")).expect("header");
    assert_eq!(h.encoding, Encoding::Gzip { start: 0 });
    assert_eq!(load_nrrd(&p).expect("detached gzip").data, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
}

#[test]
fn decompression_bombs_truncated_gzip_and_other_encodings_are_errors_naming_the_file() {
    // a bomb: 64 MiB of zeros for a 2x2x2 uchar header
    let bomb = gzip(&vec![0u8; 64 << 20]);
    assert!(bomb.len() < 1 << 20);
    let p = write("bomb.nrrd", &[&header("uchar", [2, 2, 2], "little", "gzip", ""), &bomb]);
    let e = load_nrrd(&p).expect_err("bomb");
    let msg = e.to_string();
    assert!(msg.contains("bomb.nrrd") && msg.contains("more than the 8 bytes"), "{msg}");
    // one byte more than the header describes is refused too (exact size)
    let p = write("plus1.nrrd", &[&header("uchar", [2, 2, 2], "little", "gzip", ""), &gzip(&[7u8; 9])]);
    assert!(load_nrrd(&p).expect_err("9 bytes for 8").to_string().contains("more than the 8 bytes"));
    // too little data
    let p = write("short.nrrd", &[&header("uchar", [2, 2, 2], "little", "gzip", ""), &gzip(&[7u8; 7])]);
    let msg = load_nrrd(&p).expect_err("7 bytes for 8").to_string();
    assert!(msg.contains("short.nrrd") && msg.contains("truncated") && msg.contains("7 bytes"), "{msg}");
    // a cut gzip stream
    let z = gzip(&(0..4096u32).map(|i| (i * 7 % 251) as u8).collect::<Vec<_>>());
    let p = write("cut.nrrd", &[&header("uchar", [16, 16, 16], "little", "gzip", ""), &z[..z.len() / 2]]);
    let msg = load_nrrd(&p).expect_err("cut stream").to_string();
    assert!(msg.contains("cut.nrrd") && (msg.contains("corrupt or truncated") || msg.contains("truncated")), "{msg}");
    // not gzip at all
    let p = write("notgz.nrrd", &[&header("uchar", [2, 2, 2], "little", "gzip", ""), b"plainbytes"]);
    assert!(load_nrrd(&p).expect_err("not gzip").to_string().contains("notgz.nrrd"));
    // bzip2 and other encodings: a clear error naming the field
    for enc in ["bzip2", "bz2", "hex", "ascii", "text"] {
        let p = write("bz.nrrd", &[&header("uchar", [2, 2, 2], "little", enc, ""), b"BZh9"]);
        let msg = load_nrrd(&p).expect_err(enc).to_string();
        assert!(msg.contains("bz.nrrd") && msg.contains("`encoding`") && msg.contains(enc), "{msg}");
    }
    let p = write("endian.nrrd", &[&header("ushort", [2, 2, 2], "middle", "raw", ""), &[0u8; 16]]);
    assert!(load_nrrd(&p).expect_err("endian").to_string().contains("`endian`"));
    // through the scene loader: Malformed naming the file (the CLI exits 2 on it)
    let p = write("bomb2.nrrd", &[&header("uchar", [2, 2, 2], "little", "gzip", ""), &bomb]);
    match load_scene(&p) {
        Err(e @ LoadError::Malformed { .. }) => assert!(e.to_string().contains("bomb2.nrrd"), "{e}"),
        other => panic!("{other:?}"),
    }
}

/// Extent along each world axis of a loaded volume.
fn world_size(v: &SceneVolume) -> DVec3 {
    let b = v.bounds();
    b.max - b.min
}

#[test]
fn spacing_fields_make_the_world_bounds_anisotropic_by_the_headers_ratio() {
    let body = vec![0u8; 8 * 8 * 4];
    let cases: [(&str, &str, [f64; 3]); 3] = [
        ("spacings.nrrd", "spacings: 1 1 4\n", [8.0, 8.0, 16.0]),
        ("dirs.nrrd", "space: right-anterior-superior\nspace directions: (0.5,0,0) (0,0.5,0) (0,0,3)\nspace origin: (10,20,30)\n", [4.0, 4.0, 12.0]),
        ("iso.nrrd", "", [8.0, 8.0, 4.0]),
    ];
    for (name, extra, physical) in cases {
        let p = write(name, &[&header("uchar", [8, 8, 4], "little", "raw", extra), &body]);
        let v = one_volume(&p);
        let size = world_size(&v);
        let longest = physical.iter().cloned().fold(0.0, f64::max);
        for k in 0..3 {
            let want = physical[k] / longest * 4.0;
            assert!((size[k] - want).abs() < 1e-9, "{name}: world size {size:?}, want {want} on axis {k}");
        }
        assert!((v.voxel_size.z / v.voxel_size.x - (physical[2] / 4.0) / (physical[0] / 8.0)).abs() < 1e-9, "{name}: {:?}", v.voxel_size);
        if extra.contains("space origin") {
            // The centre of sample (0,0,0) is at the header's (10,20,30), in the world scaled
            // as the spacing: 4 world units over the longest physical side (12).
            let s = 4.0 / longest;
            let first = v.origin + v.voxel_size * 0.5;
            assert!((first - DVec3::new(10.0, 20.0, 30.0) * s).length() < 1e-9, "{name}: space origin ignored, first sample at {first:?}");
        } else {
            assert!(v.bounds().center().length() < 1e-9, "{name}: centred, {:?}", v.bounds().center());
        }
        assert_eq!(v.rotation, glam::DMat3::IDENTITY);
    }
    // the header geometry itself
    let p = tmp("dirs.nrrd");
    let (_, geo) = load_volume_with_geometry(&p, 1024, 1 << 27).expect("geometry");
    assert_eq!(geo.spacing, [0.5, 0.5, 3.0]);
    assert_eq!(geo.origin, Some(DVec3::new(10.0, 20.0, 30.0)));
    // .dat SliceThickness
    std::fs::write(tmp("st.raw"), &body).expect("raw");
    let p = write("st.dat", &[b"ObjectFileName: st.raw\nResolution: 8 8 4\nSliceThickness: 1 2 2\nFormat: UCHAR\n"]);
    let size = world_size(&one_volume(&p));
    assert!((size - DVec3::new(2.0, 4.0, 2.0)).length() < 1e-9, "{size:?}");
    // bad spacing values name the field
    for (extra, field) in [("spacings: 1 0 1\n", "`spacings`"), ("space directions: (1,0,0) (0,1,0)\n", "`space directions`"), ("space directions: (1,0,0) (2,0,0) (0,0,1)\n", "`space directions`"), ("space origin: (1,2)\n", "`space origin`")] {
        let p = write("badsp.nrrd", &[&header("uchar", [8, 8, 4], "little", "raw", extra), &body]);
        let msg = load_nrrd(&p).expect_err(extra).to_string();
        assert!(msg.contains(field) && msg.contains("badsp.nrrd"), "{msg}");
    }
}

#[test]
fn rotated_space_directions_set_the_rotation_and_the_turned_bounds() {
    // i along world y, j along -x, k along z (a 90 degree turn about z), spacing 1 1 2
    let p = write("rot.nrrd", &[&header("uchar", [8, 4, 2], "little", "raw", "space directions: (0,1,0) (-1,0,0) (0,0,2)\n"), &[0u8; 64]]);
    let v = one_volume(&p);
    let r = v.rotation;
    assert!((r.x_axis - DVec3::Y).length() < 1e-12 && (r.y_axis + DVec3::X).length() < 1e-12 && (r.z_axis - DVec3::Z).length() < 1e-12, "{r:?}");
    // physical 8 x 4 x 4 along i j k: scaled to 4 along i; in world i is y, j is x
    let size = world_size(&v);
    assert!((size - DVec3::new(2.0, 4.0, 2.0)).length() < 1e-9, "{size:?}");
    assert!(v.bounds().center().length() < 1e-9);
}

fn save_gray(path: &Path, w: u32, h: u32, v: impl Fn(u32, u32) -> u16, sixteen: bool) {
    if sixteen {
        let img = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(w, h, |x, y| image::Luma([v(x, y)]));
        img.save(path).expect("save");
    } else {
        let img = image::GrayImage::from_fn(w, h, |x, y| image::Luma([v(x, y) as u8]));
        img.save(path).expect("save");
    }
}

#[test]
fn slice_stacks_load_in_natural_order_with_y_up() {
    for (ext, sixteen) in [("png", false), ("png", true), ("tif", false), ("tiff", true)] {
        let dir = tmp(&format!("stack_{ext}_{sixteen}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("dir");
        // slice z has value 10 * (z + 1) + row marker; written in shuffled order, names that
        // sort wrongly as plain strings (img10 before img2)
        for z in [10u32, 2, 1, 0, 3, 4, 5, 6, 7, 8, 9] {
            save_gray(&dir.join(format!("img{z}.{ext}")), 3, 2, |x, y| (10 * (z + 1) + if y == 0 { 5 } else { 0 } + x) as u16, sixteen);
        }
        std::fs::write(dir.join("notes.txt"), "not a slice").expect("txt");
        let names: Vec<String> = list_slices(&dir).expect("list").iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(names[..3], [format!("img0.{ext}"), format!("img1.{ext}"), format!("img2.{ext}")]);
        assert_eq!(names[10], format!("img10.{ext}"));
        let g = load_slice_stack(&dir, 1024, 1 << 27).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.dims, [3, 2, 11]);
        for z in 0..11u32 {
            // image row 0 (marker +5) is the top: y = 1
            assert_eq!(g.get([0, 1, z]), Some((10 * (z + 1) + 5) as f32), "{ext} slice {z}");
            assert_eq!(g.get([2, 0, z]), Some((10 * (z + 1) + 2) as f32), "{ext} slice {z}");
        }
        // the scene path: `voxen render FOLDER` / the viewer load folders as volumes
        let (s, _) = load_scene(&dir).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.volumes.len(), 1);
        assert_eq!(s.volumes[0].dims, [3, 2, 11]);
        assert_eq!(s.volumes[0].value_range, (10.0, 117.0));
    }
}

#[test]
fn slice_stack_mismatches_and_bad_slices_are_errors_naming_the_file() {
    let dir = tmp("stack_bad");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let f = |n: &str| dir.join(n);
    save_gray(&f("s1.png"), 4, 4, |x, _| x as u16, false);
    save_gray(&f("s2.png"), 4, 3, |x, _| x as u16, false);
    let msg = load_slice_stack(&dir, 1024, 1 << 27).expect_err("size").to_string();
    assert!(msg.contains("s2.png") && msg.contains("4x3") && msg.contains("4x4"), "{msg}");
    save_gray(&f("s2.png"), 4, 4, |x, _| x as u16, true);
    let msg = load_slice_stack(&dir, 1024, 1 << 27).expect_err("layout").to_string();
    assert!(msg.contains("s2.png") && msg.contains("L16") && msg.contains("L8"), "{msg}");
    image::RgbImage::new(4, 4).save(f("s2.png")).expect("rgb");
    let msg = load_slice_stack(&dir, 1024, 1 << 27).expect_err("rgb").to_string();
    assert!(msg.contains("s2.png") && msg.contains("grey"), "{msg}");
    std::fs::write(f("s2.png"), b"\x89PNG\r\n\x1a\nbroken").expect("broken");
    let msg = load_slice_stack(&dir, 1024, 1 << 27).expect_err("broken").to_string();
    assert!(msg.contains("s2.png"), "{msg}");
    std::fs::remove_file(f("s2.png")).expect("rm");
    let msg = load_slice_stack(&dir, 3, 1 << 27).expect_err("limit").to_string();
    assert!(msg.contains("stack_bad") && msg.contains("4x4x1"), "{msg}");
    let empty = tmp("stack_empty");
    std::fs::create_dir_all(&empty).expect("dir");
    let msg = load_slice_stack(&empty, 1024, 1 << 27).expect_err("empty").to_string();
    assert!(msg.contains("stack_empty") && msg.contains("no .png"), "{msg}");
    match load_scene(&empty) {
        Err(e @ LoadError::Malformed { .. }) => assert!(e.to_string().contains("stack_empty")),
        other => panic!("{other:?}"),
    }
}

/// Users see the real value range: `voxen render` prints each volume's size, voxel size and
/// values before rendering.
#[test]
fn render_prints_the_real_value_range_and_spacing() {
    let vals: [u16; 8] = [1000, 1500, 2000, 3000, 4000, 5000, 6000, 9000];
    let body: Vec<u8> = vals.iter().flat_map(|v| v.to_be_bytes()).collect();
    let p = write("printed.nrrd", &[&header("ushort", [2, 2, 2], "big", "gzip", "spacings: 1 1 3\n"), &gzip(&body)]);
    let v = one_volume(&p);
    let line = v.summary();
    assert!(line.contains("values 1000 .. 9000") && line.contains("2x2x2") && line.contains("0.6667x0.6667x2.0000"), "{line}");
    if common::gpu().is_none() {
        return;
    }
    let out = tmp("printed.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_voxen"))
        .args(["render", p.to_str().unwrap(), "--size", "64x48", "--out", out.to_str().unwrap()])
        .output()
        .expect("voxen");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains(&line), "{stdout}");
}

/// `voxen mesh FOLDER`: a slice stack thresholded at --iso; a 2x2x2 bright block in a 4x4x4
/// stack meshes (greedy) to one box: 12 triangles.
#[test]
fn mesh_command_takes_a_slice_folder() {
    let dir = tmp("mesh_stack");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    for z in 0..4u32 {
        save_gray(&dir.join(format!("z{z}.png")), 4, 4, |x, y| if (1..3).contains(&x) && (1..3).contains(&y) && (1..3).contains(&z) { 200 } else { 0 }, false);
    }
    let out = tmp("mesh_stack.obj");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_voxen"))
        .args(["mesh", dir.to_str().unwrap(), "--method", "greedy", "--iso", "128", "--out", out.to_str().unwrap()])
        .output()
        .expect("voxen");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("voxels 8,") && stdout.contains("triangles 12"), "{stdout}");
}
