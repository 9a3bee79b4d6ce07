//! PLY point clouds and meshes (issue 14): ASCII / binary little / big endian round trips with
//! colours and normals, faces → a scene mesh (normals computed when missing), points → a colour
//! volume (occupancy + average colour), `voxen voxelize` on the Stanford bunny, and the splat
//! pass drawing the bunny into the G-buffer (a golden plus semantic checks). CPU tests need no
//! GPU; the render test skips without one.
mod common;
use std::path::{Path, PathBuf};
use std::process::Command;

use voxen::graph::PassId;
use voxen::scene::point_cloud::{load_ply_scene, mesh_from_ply, points_to_volume, PlyAs, PointSize, ScenePointCloud};
use voxen::scene::{load_scene, Scene, VolumeData};
use voxen::settings::{DebugChannel, RenderSettings, View};
use voxen::voxel::io::ply::{parse_ply, PointCloud};

/// A file in this test binary's temp folder (created once, shared by the parallel tests: each
/// test uses its own file names).
fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("voxen_point_clouds_{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join(name)
}

#[derive(Clone, Copy, PartialEq)]
enum Fmt {
    Ascii,
    Le,
    Be,
}

/// Writes a PLY (float xyz, optional uchar rgb, float normals, int faces) in `fmt`.
fn ply_bytes(fmt: Fmt, pc: &PointCloud) -> Vec<u8> {
    let name = match fmt {
        Fmt::Ascii => "ascii",
        Fmt::Le => "binary_little_endian",
        Fmt::Be => "binary_big_endian",
    };
    let mut h = format!("ply\nformat {name} 1.0\ncomment voxen test\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n", pc.positions.len());
    if pc.colors.is_some() {
        h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    }
    if pc.normals.is_some() {
        h += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    if !pc.faces.is_empty() {
        h += &format!("element face {}\nproperty list uchar int vertex_indices\n", pc.faces.len());
    }
    h += "end_header\n";
    let mut b = h.into_bytes();
    let f32b = |v: f32| if fmt == Fmt::Be { v.to_be_bytes() } else { v.to_le_bytes() };
    let i32b = |v: i32| if fmt == Fmt::Be { v.to_be_bytes() } else { v.to_le_bytes() };
    for i in 0..pc.positions.len() {
        let mut floats: Vec<f32> = pc.positions[i].to_vec();
        let rgb = pc.colors.as_ref().map(|c| c[i]);
        let n = pc.normals.as_ref().map(|n| n[i]);
        if fmt == Fmt::Ascii {
            let mut line: Vec<String> = floats.iter().map(|v| format!("{v:?}")).collect();
            if let Some(c) = rgb {
                line.extend(c[..3].iter().map(|v| v.to_string()));
            }
            if let Some(n) = n {
                line.extend(n.iter().map(|v| format!("{v:?}")));
            }
            b.extend((line.join(" ") + "\n").into_bytes());
        } else {
            for v in floats.drain(..) {
                b.extend(f32b(v));
            }
            if let Some(c) = rgb {
                b.extend(&c[..3]);
            }
            if let Some(n) = n {
                for v in n {
                    b.extend(f32b(v));
                }
            }
        }
    }
    for f in &pc.faces {
        if fmt == Fmt::Ascii {
            b.extend(format!("3 {} {} {}\n", f[0], f[1], f[2]).into_bytes());
        } else {
            b.push(3);
            for &i in f {
                b.extend(i32b(i as i32));
            }
        }
    }
    b
}

fn sample_cloud(n: usize, colors: bool, normals: bool) -> PointCloud {
    let positions: Vec<[f32; 3]> = (0..n).map(|i| [i as f32 * 0.25 - 1.0, (i * i) as f32 * 0.125, -(i as f32) * 1.5]).collect();
    PointCloud {
        colors: colors.then(|| (0..n).map(|i| [(i * 40) as u8, 255 - i as u8, 7, 255]).collect()),
        normals: normals.then(|| (0..n).map(|i| [0.0, if i % 2 == 0 { 1.0 } else { -1.0 }, 0.0]).collect()),
        positions,
        faces: Vec::new(),
    }
}

#[test]
fn ply_round_trips_in_every_format_with_and_without_colours_and_normals() {
    for fmt in [Fmt::Ascii, Fmt::Le, Fmt::Be] {
        for (colors, normals) in [(false, false), (true, false), (false, true), (true, true)] {
            let pc = sample_cloud(6, colors, normals);
            let b = ply_bytes(fmt, &pc);
            let back = parse_ply(Path::new("rt.ply"), &b).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(back, pc, "format {} colours {colors} normals {normals}", fmt as u8);
            // a cut file is an error naming it (binary: any cut; ascii: inside the numbers)
            if fmt != Fmt::Ascii {
                let e = parse_ply(Path::new("rt.ply"), &b[..b.len() - 3]).expect_err("truncated");
                assert!(e.to_string().contains("rt.ply"), "{e}");
            }
        }
    }
    // float colours are 0..1
    let b = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float red\nproperty float green\nproperty float blue\nend_header\n0 0 0 1 0.5 0\n";
    assert_eq!(parse_ply(Path::new("f.ply"), b).expect("float rgb").colors, Some(vec![[255, 128, 0, 255]]));
}

#[test]
fn ply_faces_make_a_mesh_with_computed_normals_and_bad_indices_are_errors() {
    // a unit square in z = 0 as a quad (fanned into two triangles), no normals
    let mut b = b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n".to_vec();
    let pc = parse_ply(Path::new("q.ply"), &b).expect("quad");
    assert_eq!(pc.faces, vec![[0, 1, 2], [0, 2, 3]]);
    let m = mesh_from_ply("q", &pc).expect("mesh");
    assert_eq!(m.indices, vec![0, 1, 2, 0, 2, 3]);
    for v in &m.vertices {
        assert!((glam::Vec3::from(v.normal) - glam::Vec3::Z).length() < 1e-5, "counter-clockwise quad faces +z: {:?}", v.normal);
    }
    // through the scene loader: one mesh, drawn by the normal mesh path
    let p = tmp("quad.ply");
    std::fs::write(&p, &b).expect("write");
    let (s, _) = load_scene(&p).expect("scene");
    assert_eq!((s.meshes.len(), s.point_clouds.len(), s.instances().len()), (1, 0, 1));
    // binary round trip of a mesh with normals keeps them
    let mut pcn = sample_cloud(4, true, true);
    pcn.faces = vec![[0, 1, 2], [2, 3, 0]];
    for fmt in [Fmt::Le, Fmt::Be, Fmt::Ascii] {
        let back = parse_ply(Path::new("m.ply"), &ply_bytes(fmt, &pcn)).expect("mesh ply");
        assert_eq!(back, pcn);
        let m = mesh_from_ply("m", &back).expect("mesh");
        assert_eq!(m.vertices[1].normal, [0.0, -1.0, 0.0], "file normals are kept");
    }
    // an index past the vertices names the field
    b = b.replace_last("4 0 1 2 3", "3 0 1 9");
    let e = parse_ply(Path::new("bad.ply"), &b).expect_err("index");
    assert!(e.to_string().contains("bad.ply") && e.to_string().contains("out of range"), "{e}");
}

trait ReplaceLast {
    fn replace_last(&self, from: &str, to: &str) -> Vec<u8>;
}
impl ReplaceLast for Vec<u8> {
    fn replace_last(&self, from: &str, to: &str) -> Vec<u8> {
        let s = String::from_utf8(self.clone()).expect("text");
        let i = s.rfind(from).expect("found");
        format!("{}{}{}", &s[..i], to, &s[i + from.len()..]).into_bytes()
    }
}

#[test]
fn points_become_a_colour_volume_with_the_average_colour_per_voxel() {
    // two points in voxel 0 (red and blue), one in the far corner (green)
    let pc = PointCloud {
        positions: vec![[0.0, 0.0, 0.0], [0.1, 0.1, 0.1], [4.0, 2.0, 1.0]],
        colors: Some(vec![[255, 0, 0, 255], [0, 0, 255, 255], [0, 255, 0, 255]]),
        normals: None,
        faces: vec![],
    };
    let v = points_to_volume("p", &pc, 8).expect("volume");
    assert_eq!(v.dims, [8, 4, 2]);
    assert_eq!(v.voxel_size.x, 0.5);
    assert_eq!(v.occupied_count(0.5), 2);
    let VolumeData::Color(c) = &v.data else { panic!("colour volume") };
    // linear-light average of (1,0,0) and (0,0,1) is (0.5, 0, 0.5): sRGB 188
    assert_eq!(c[0], [188, 0, 188, 255]);
    assert_eq!(c[v.index([7, 3, 1])], [0, 255, 0, 255]);
    assert_eq!(v.bounds().min, glam::DVec3::ZERO);
    assert!(points_to_volume("p", &pc, 0).is_err() && points_to_volume("p", &pc, 5000).is_err());
    assert!(points_to_volume("p", &PointCloud { positions: vec![[f32::NAN; 3]], ..Default::default() }, 8).is_err());
}

fn bunny() -> Option<PathBuf> {
    Some(common::assets()?.join("pointcloud/stanford_bunny/bun000.ply"))
}

/// A CPU reference occupancy of `pc` at `res` along the longest side (each point's voxel).
fn reference_occupancy(pc: &PointCloud, res: u32) -> (std::collections::HashSet<[u32; 3]>, [u32; 3]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &pc.positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k] as f64);
            hi[k] = hi[k].max(p[k] as f64);
        }
    }
    let vs = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max) / res as f64;
    let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / vs).ceil() as u32).clamp(1, res));
    let set = pc.positions.iter().map(|p| [0, 1, 2].map(|k| (((p[k] as f64 - lo[k]) / vs) as u32).min(dims[k] - 1))).collect();
    (set, dims)
}

#[test]
fn bunny_voxelizes_from_the_cli_and_matches_the_cpu_occupancy() {
    let Some(p) = bunny() else { return };
    let pc = voxen::voxel::io::ply::load_ply(&p).expect("bunny");
    assert!(!pc.is_mesh() && pc.positions.len() == 40256);
    let res = 64;
    let v = points_to_volume("bun", &pc, res).expect("volume");
    let (reference, dims) = reference_occupancy(&pc, res);
    assert_eq!(v.dims, dims);
    let ours: std::collections::HashSet<[u32; 3]> = (0..v.dims[2])
        .flat_map(|z| (0..v.dims[1]).flat_map(move |y| (0..v.dims[0]).map(move |x| [x, y, z])))
        .filter(|&q| v.occupied(q, 0.5))
        .collect();
    let inter = ours.intersection(&reference).count() as f64;
    let iou = inter / ours.union(&reference).count() as f64;
    eprintln!("bunny voxels vs CPU reference IoU {iou:.4}");
    assert!(iou > 0.999, "IoU against the CPU reference {iou:.4}");
    // bun000 is one range scan seen along z: a surface, so every (x, y) column the points
    // project to holds at least one voxel (lower bound), and a surface fills far less than a
    // tenth of its bounding grid (a solid bunny fills about a third)
    let columns: std::collections::HashSet<[u32; 2]> = ours.iter().map(|q| [q[0], q[1]]).collect();
    let n = ours.len();
    let grid = (v.dims[0] * v.dims[1] * v.dims[2]) as usize;
    assert!(n >= columns.len() && columns.len() > 1000 && n < grid / 10, "{n} voxels, {} columns, grid {grid}", columns.len());
    eprintln!("bunny at {res}: {n} voxels, {} columns, dims {:?}", columns.len(), v.dims);
    // the CLI: same count, exit 0, a .vox written
    let out = tmp("bunny.vox");
    let o = Command::new(env!("CARGO_BIN_EXE_voxen")).args(["voxelize", p.to_str().unwrap(), "--res", "64", "--out", out.to_str().unwrap()]).output().expect("voxen");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains(&format!("voxels {n},")) && stdout.contains("points 40256"), "{stdout}");
    let (map, _) = voxen::voxel::io::vox::load_vox(&out).expect("vox").flatten();
    use voxen::voxel::VoxelRead;
    assert_eq!(map.count(), n);
    // per-axis sizes make no sense for points: exit 2
    let o = Command::new(env!("CARGO_BIN_EXE_voxen")).args(["voxelize", p.to_str().unwrap(), "--res", "8x8x8"]).output().expect("voxen");
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn ply_modes_give_splats_points_or_a_volume() {
    let Some(p) = bunny() else { return };
    let s = load_ply_scene(&p, PlyAs::Points(None)).expect("splats");
    assert_eq!((s.point_clouds.len(), s.meshes.len(), s.volumes.len()), (1, 0, 0));
    let c = &s.point_clouds[0];
    assert_eq!(c.len(), 40256);
    let PointSize::World(w) = c.size else { panic!("default: world splats") };
    // the scan is ~0.15 wide with ~1 mm point spacing: splats of a few mm
    assert!(w > 5e-4 && w < 5e-3, "auto splat size {w}");
    assert!(c.bounds().radius() > 0.05 && c.bounds().radius() < 0.2);
    let s = load_ply_scene(&p, PlyAs::Points(Some(PointSize::Screen(3.0)))).expect("points");
    assert_eq!(s.point_clouds[0].size, PointSize::Screen(3.0));
    let s = load_ply_scene(&p, PlyAs::Voxels(32)).expect("voxels");
    assert_eq!((s.point_clouds.len(), s.volumes.len()), (0, 1));
    assert_eq!(s.volumes[0].dims.iter().copied().max(), Some(32));
}

const W: u32 = 128;
const H: u32 = 96;

fn render(gpu: &voxen::vk::Gpu, scene: &Scene, s: &RenderSettings) -> (image::RgbaImage, Vec<PassId>) {
    common::render_with_passes(gpu, scene, s, (W, H))
}

fn bunny_scene(size: Option<PointSize>) -> Option<Scene> {
    let mut s = load_ply_scene(&bunny()?, PlyAs::Points(size)).expect("bunny");
    s.add_default_lighting_and_camera();
    Some(s)
}

#[test]
fn bunny_splats_render_into_the_gbuffer_and_match_the_golden() {
    let Some(gpu) = common::gpu() else { return };
    let Some(scene) = bunny_scene(None) else { return };
    let s = RenderSettings::default();
    let (img, names) = render(&gpu, &scene, &s);
    assert!(names.contains(&PassId::PointSplat(0)), "{names:?}");
    common::golden::check("points_bunny_splats", &img, 0.03).unwrap_or_else(|e| panic!("{e}"));
    // the splats are in the depth buffer: the depth view covers the bunny's silhouette
    let depth = RenderSettings { view: View::Xray(DebugChannel::Depth), ..Default::default() };
    let (d, _) = render(&gpu, &scene, &depth);
    let cov = common::voxel::coverage(&d);
    let n = cov.iter().filter(|&&c| c).count();
    assert!(n > (W * H) as usize / 10 && n < (W * H) as usize * 9 / 10, "bunny covers {n} of {} pixels", W * H);
    // the CPU projection of the points covers the same pixels (silhouette IoU)
    let cam = scene.active_camera().expect("camera").clone();
    let vp = cam.view_proj_relative(W as f32 / H as f32);
    let cloud: &ScenePointCloud = &scene.point_clouds[0];
    let mut cpu = vec![false; (W * H) as usize];
    for p in &cloud.positions {
        let rel = (cloud.origin + p.as_dvec3() - cam.position).as_vec3();
        let c = vp * rel.extend(1.0);
        let (x, y) = ((c.x / c.w * 0.5 + 0.5) * W as f32, (c.y / c.w * 0.5 + 0.5) * H as f32);
        if (0.0..W as f32).contains(&x) && (0.0..H as f32).contains(&y) {
            cpu[y as usize * W as usize + x as usize] = true;
        }
    }
    let j = common::voxel::iou(&cov, &cpu);
    eprintln!("splat silhouette vs projected points IoU {j:.3}, {n} pixels");
    assert!(j > 0.8, "splat silhouette vs projected points IoU {j:.3}");
    // normals view: lit like a surface, not flat (the sphere normals vary across the bunny)
    let nv = RenderSettings { view: View::Xray(DebugChannel::Normal), ..Default::default() };
    let (nimg, _) = render(&gpu, &scene, &nv);
    let distinct: std::collections::HashSet<[u8; 3]> = nimg.pixels().zip(&cov).filter(|(_, &c)| c).map(|(p, _)| [p[0] / 16, p[1] / 16, p[2] / 16]).collect();
    assert!(distinct.len() > 20, "{} distinct normals", distinct.len());
    // 1-pixel screen points land on the pixels the CPU projection of the points marks
    let Some(points) = bunny_scene(Some(PointSize::Screen(1.0))) else { return };
    let (dp, _) = render(&gpu, &points, &depth);
    let j1 = common::voxel::iou(&common::voxel::coverage(&dp), &cpu);
    eprintln!("1-pixel points vs projected points IoU {j1:.3}");
    assert!(j1 > 0.9, "1-pixel points vs projected points IoU {j1:.3}");
    // the effect-off image (no point clouds) differs
    let mut empty = scene.clone();
    empty.point_clouds.clear();
    let (off, names) = render(&gpu, &empty, &s);
    assert!(!names.contains(&PassId::PointSplat(0)));
    common::golden::assert_effect_visible("points_bunny_splats_vs_none", &img, &off, 0.05);
    common::assert_clean(&gpu);
}

/// One point at distance 3 in front of the camera: a screen point of 20 px covers a disc of
/// radius 10 px, a world splat of 0.5 covers radius 0.25 * P11 / 3 * H / 2 px (pixel counts
/// within 15% of pi r^2; the disc is cut from the quad, not the quad itself).
#[test]
fn one_point_covers_the_disc_its_size_asks_for() {
    let Some(gpu) = common::gpu() else { return };
    let fov = 60f32.to_radians();
    let p11 = 1.0 / (fov as f64 * 0.5).tan();
    for (size, radius_px) in [(PointSize::Screen(20.0), 10.0), (PointSize::World(0.5), 0.25 * p11 / 3.0 * H as f64 / 2.0)] {
        let pc = PointCloud { positions: vec![[0.0, 0.0, 0.0]], ..Default::default() };
        let mut scene = Scene::new("one");
        scene.point_clouds.push(ScenePointCloud::from_points("one", &pc, Some(size)).expect("cloud"));
        scene.cameras.push(voxen::scene::Camera::look_at("c", glam::DVec3::new(0.0, 0.0, 3.0), glam::DVec3::ZERO, fov));
        scene.add_default_lighting_and_camera();
        let depth = RenderSettings { view: View::Xray(DebugChannel::Depth), ..Default::default() };
        let (d, _) = render(&gpu, &scene, &depth);
        let n = common::voxel::coverage(&d).iter().filter(|&&c| c).count() as f64;
        let want = std::f64::consts::PI * radius_px * radius_px;
        eprintln!("{size:?}: {n} pixels, disc {want:.0}");
        assert!((n - want).abs() < 0.15 * want, "{size:?}: {n} pixels, a disc of radius {radius_px:.2} px has {want:.0}");
    }
    common::assert_clean(&gpu);
}

/// `voxen voxelize` takes a PLY with faces through the mesh voxelizer: the same box as PLY and
/// as OBJ gives the same voxels.
#[test]
fn ply_mesh_voxelizes_like_the_same_obj() {
    let (p, idx) = common::voxel::box_mesh([0.0, 0.0, 0.0], [1.0, 0.5, 0.75]);
    let ply = tmp("box.ply");
    let pc = PointCloud { positions: p.clone(), faces: idx.chunks(3).map(|t| [t[0], t[1], t[2]]).collect(), ..Default::default() };
    std::fs::write(&ply, ply_bytes(Fmt::Le, &pc)).expect("ply");
    let obj = tmp("box.obj");
    let mut text: String = p.iter().map(|v| format!("v {} {} {}\n", v[0], v[1], v[2])).collect();
    for t in idx.chunks(3) {
        text += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(&obj, text).expect("obj");
    let voxels = |f: &Path| {
        let o = Command::new(env!("CARGO_BIN_EXE_voxen")).args(["voxelize", f.to_str().unwrap(), "--res", "16", "--solid"]).output().expect("voxen");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        out.split(',').next().unwrap_or("").to_string()
    };
    let (a, b) = (voxels(&ply), voxels(&obj));
    assert_eq!(a, b);
    assert!(a.starts_with("voxels ") && a != "voxels 0", "{a}");
}

/// `--point-voxels`: the bunny as a colour volume (drawn by the voxel ray march) covers the
/// same silhouette as its splats from the same camera.
#[test]
fn bunny_as_voxels_covers_the_splat_silhouette() {
    let Some(gpu) = common::gpu() else { return };
    let Some(p) = bunny() else { return };
    let Some(splats) = bunny_scene(None) else { return };
    let mut voxels = load_ply_scene(&p, PlyAs::Voxels(96)).expect("voxels");
    voxels.cameras = splats.cameras.clone();
    voxels.add_default_lighting_and_camera();
    let depth = RenderSettings { view: View::Xray(DebugChannel::Depth), ..Default::default() };
    let (a, _) = render(&gpu, &splats, &depth);
    let (b, names) = render(&gpu, &voxels, &depth);
    assert!(names.contains(&PassId::VolumeMarch) && !names.contains(&PassId::PointSplat(0)), "{names:?}");
    let (ca, cb) = (common::voxel::coverage(&a), common::voxel::coverage(&b));
    let j = common::voxel::iou(&ca, &cb);
    eprintln!("voxel vs splat silhouette IoU {j:.3}");
    assert!(j > 0.8, "voxel vs splat silhouette IoU {j:.3}");
    common::assert_clean(&gpu);
}

/// Point clouds cast shadows: the bunny on a ground quad under a low sun from the side darkens
/// the ground beside it; with `casts_shadow` off those pixels are lit. Shadows only darken, so
/// no pixel gets brighter.
#[test]
fn bunny_splats_cast_shadows_on_the_ground() {
    let Some(gpu) = common::gpu() else { return };
    let Some(p) = bunny() else { return };
    let mut scene = load_ply_scene(&p, PlyAs::Points(None)).expect("bunny");
    let b = scene.point_clouds[0].bounds();
    let (lo, hi, c) = (b.min.as_vec3(), b.max.as_vec3(), b.center().as_vec3());
    let e = (hi - lo).max_element() * 1.5;
    let y = lo.y;
    let v = |x: f32, z: f32| voxen::scene::Vertex::new([c.x + x, y, c.z + z], [0.0, 1.0, 0.0], [0.0, 0.0]);
    let ground = voxen::scene::Mesh::new("ground", vec![v(-e, -e), v(-e, e), v(e, e), v(e, -e)], vec![0, 1, 2, 0, 2, 3], 0);
    scene.materials.push(voxen::scene::Material::default());
    scene.meshes.push(ground);
    let mut node = voxen::scene::Node::new("ground", glam::DAffine3::IDENTITY);
    node.meshes.push(0);
    scene.nodes.push(node);
    scene.models.push(voxen::scene::Model::new("ground", vec![0]));
    let mut sun = voxen::scene::Light::directional("sun", glam::Vec3::new(-1.0, -0.6, -0.2), glam::Vec3::ONE, 3.0);
    sun.casts_shadow = true;
    scene.lights.push(sun);
    scene.add_default_lighting_and_camera();
    let s = RenderSettings::default();
    let (on, names) = render(&gpu, &scene, &s);
    assert!(names.contains(&PassId::PointShadow(0)), "{names:?}");
    scene.point_clouds[0].casts_shadow = false;
    let (off, names) = render(&gpu, &scene, &s);
    assert!(!names.contains(&PassId::PointShadow(0)), "{names:?}");
    let lum = |p: &image::Rgba<u8>| p[0] as f32 + p[1] as f32 + p[2] as f32;
    let (mut darker, mut brighter) = (0, 0);
    for (a, b) in on.pixels().zip(off.pixels()) {
        if lum(a) < lum(b) * 0.85 {
            darker += 1;
        }
        if lum(a) > lum(b) * 1.15 + 6.0 {
            brighter += 1;
        }
    }
    eprintln!("point shadows: {darker} pixels darker, {brighter} brighter");
    let _ = on.save(common::out_dir().join("points_shadow_on.png"));
    let _ = off.save(common::out_dir().join("points_shadow_off.png"));
    // the shadow beside the bunny covers about 100 pixels at 128x96 (seen: points_shadow_on.png)
    assert!(darker > 50, "the bunny's shadow: only {darker} pixels darker");
    assert!(brighter < 20, "{brighter} pixels brighter with shadows on");
    common::assert_clean(&gpu);
}
