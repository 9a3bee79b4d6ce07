//! Voxel volumes in the renderer: first-hit ray march, cube raster and accumulation. Goldens of
//! a voxelized Duck beside its mesh (both modes), a .vox scene and the hydrogen atom, plus
//! semantic checks: ray-march and cube coverage agree, first-hit depth equals the CPU DDA,
//! mesh/voxel depth compositing picks the nearer surface, far-from-origin renders match, axis
//! rays from inside a volume all hit, and no voxel pass exists without volumes or when off.
mod common;
use common::voxel::{coverage, iou};
use glam::{DVec3, Vec4Swizzles};
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::scene::{load_scene_blocking, Camera, Scene, SceneVolume};
use voxen::settings::{DebugChannel, DepthRange, RenderSettings, ScalarMode, View, VoxelRenderMode, VoxelRenderSettings};
use voxen::voxel::dda::{raycast, Ray};
use voxen::voxel::grid::DenseGrid;
use voxen::voxel::storage::{Voxel, VoxelWrite};
use voxen::vk::Gpu;

const W: u32 = 160;
const H: u32 = 120;

fn mode(m: VoxelRenderMode) -> RenderSettings {
    RenderSettings { voxel: VoxelRenderSettings { mode: m, ..Default::default() }, ..Default::default() }
}

fn depth_view(mut s: RenderSettings, range: f32) -> RenderSettings {
    s.view = View::Xray(DebugChannel::Depth);
    s.debug_depth_range = DepthRange(range);
    s
}

/// Inverse of the depth view's mapping (sRGB-encoded 1 - log2(1 + z) / log2(1 + range)).
fn view_distance(byte: u8, range: f32) -> f32 {
    let c = byte as f32 / 255.0;
    let lin = if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) };
    (2f32).powf((1.0 - lin) * (1.0 + range).log2()) - 1.0
}

fn render(gpu: &Gpu, scene: &Scene, s: &RenderSettings) -> (image::RgbaImage, Vec<PassId>) {
    common::render_with_passes(gpu, scene, s, (W, H))
}

/// Makes `cam` the camera in use (the Duck file brings its own).
fn use_camera(scene: &mut Scene, cam: Camera) {
    scene.cameras.push(cam);
    scene.active_camera = scene.cameras.len() - 1;
    scene.main_camera = scene.active_camera;
    scene.add_default_lighting_and_camera();
}

fn vox_scene(name: &str) -> Option<Scene> {
    let p = common::assets()?.join("vox/ephtracy_voxel-model/vox/character").join(name);
    let mut s = load_scene_blocking(&p).unwrap_or_else(|e| panic!("{e}"));
    s.add_default_lighting_and_camera();
    Some(s)
}

/// A hollow box of `n`^3 voxels (one-voxel walls) at `origin`, voxel size `vs`, colour `rgba`.
fn shell(n: u32, origin: DVec3, vs: f64, rgba: [u8; 4]) -> SceneVolume {
    let mut g = DenseGrid::new([n; 3]);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                if [x, y, z].iter().any(|&c| c == 0 || c == n - 1) {
                    g.set([x, y, z], Voxel::from_rgba(rgba));
                }
            }
        }
    }
    SceneVolume::from_voxels("shell", &g, origin, DVec3::splat(vs)).expect("volume")
}

#[test]
fn vox_scene_ray_march_and_cubes_agree_and_match_the_cpu_dda() {
    let Some(gpu) = common::gpu() else { return };
    let Some(scene) = vox_scene("chr_knight.vox") else { return };
    let (march, names) = render(&gpu, &scene, &mode(VoxelRenderMode::RayMarch));
    assert!(names.contains(&PassId::VolumeMarch) && !names.contains(&PassId::VoxelRaster(0)), "{names:?}");
    let (cubes, names) = render(&gpu, &scene, &mode(VoxelRenderMode::Cubes));
    assert!(names.contains(&PassId::VoxelRaster(0)) && !names.contains(&PassId::VolumeMarch), "{names:?}");
    common::golden::check("voxel_vox_knight_march", &march, 0.03).unwrap_or_else(|e| panic!("{e}"));
    common::golden::check("voxel_vox_knight_cubes", &cubes, 0.03).unwrap_or_else(|e| panic!("{e}"));
    // Same volume, same camera: the two methods cover the same pixels and look alike.
    let range = 20.0;
    let (dm, _) = render(&gpu, &scene, &depth_view(mode(VoxelRenderMode::RayMarch), range));
    let (dc, _) = render(&gpu, &scene, &depth_view(mode(VoxelRenderMode::Cubes), range));
    let (cm, cc) = (coverage(&dm), coverage(&dc));
    let n = cm.iter().filter(|&&c| c).count();
    assert!(n > 800, "the knight covers the view: {n} pixels");
    let j = iou(&cm, &cc);
    assert!(j > 0.97, "silhouette IoU ray march vs cubes {j:.4}");
    // Normal view: albedo = n * 0.5 + 0.5 of axis-aligned faces, so every channel is 0, 0.5 or 1
    // (0, 188 or 255 after sRGB encoding) wherever a voxel is drawn.
    for m in [VoxelRenderMode::RayMarch, VoxelRenderMode::Cubes] {
        let s = RenderSettings {
            view: View::Xray(DebugChannel::Albedo),
            voxel: VoxelRenderSettings { mode: m, show_normals: true, ..Default::default() },
            ..Default::default()
        };
        let (alb, _) = render(&gpu, &scene, &s);
        let ok = |c: u8| c <= 1 || (186..=190).contains(&c) || c >= 254;
        let drawn: Vec<_> = alb.pixels().zip(&cm).filter(|(_, &c)| c).map(|(p, _)| p).collect();
        let bad = drawn.iter().filter(|p| !(ok(p[0]) && ok(p[1]) && ok(p[2]))).count();
        assert!(bad <= drawn.len() / 50, "{m:?}: {bad} of {} drawn pixels are not axis-normal colours", drawn.len());
    }
    // max_steps is the accuracy knob: too few steps and rays stop before reaching the model.
    let few = RenderSettings { voxel: VoxelRenderSettings { max_steps: 3, ..Default::default() }, ..Default::default() };
    let (df, _) = render(&gpu, &scene, &depth_view(few, range));
    let nf = coverage(&df).iter().filter(|&&c| c).count();
    assert!(nf < n / 2, "3 steps cover {nf} of {n} pixels");
    let f = common::golden::flip_pair("voxel_vox_knight_march_vs_cubes", &march, &cubes);
    assert!(f.mean < 0.03, "ray march and cubes differ: FLIP {}", f.mean);
    // First-hit depth against the CPU DDA on the same grid for pixels across the model.
    let v = &scene.volumes[0];
    let cam = scene.active_camera().expect("camera").clone();
    let dense = v.to_dense(0.5);
    let inv = cam.view_proj_relative(W as f32 / H as f32).inverse();
    let fwd = cam.forward();
    let (mut checked, mut hits) = (0, 0);
    for py in (0..H).step_by(7) {
        for px in (0..W).step_by(7) {
            let ndc = glam::Vec4::new((px as f32 + 0.5) / W as f32 * 2.0 - 1.0, (py as f32 + 0.5) / H as f32 * 2.0 - 1.0, 1.0, 1.0);
            let p = inv * ndc;
            let dir = p.xyz() / p.w;
            let o = ((cam.position - v.origin) / v.voxel_size).as_vec3();
            let d = dir / v.voxel_size.as_vec3();
            let hit = raycast(&dense, &Ray { origin: o.to_array(), dir: d.to_array() }, 1.0, f32::INFINITY);
            let shown = dm.get_pixel(px, py)[0];
            checked += 1;
            match hit {
                None => assert_eq!(shown, 0, "pixel ({px},{py}): CPU DDA misses, GPU shows depth {shown}"),
                Some(h) => {
                    hits += 1;
                    let z = (dir * h.t).dot(fwd);
                    let got = view_distance(shown, range);
                    assert!((got - z).abs() < 0.02 * z + 0.05, "pixel ({px},{py}): CPU view distance {z:.3}, GPU {got:.3}");
                }
            }
        }
    }
    assert!(hits > 20 && hits < checked, "{hits} of {checked} sampled pixels hit");
    common::assert_clean(&gpu);
}

#[test]
fn duck_voxelized_beside_its_mesh_in_both_modes() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let mut scene = load_scene_blocking(&assets.join("gltf_samples/Duck/glTF/Duck.gltf")).expect("duck");
    let inputs = voxen::voxel::input::from_scene(&scene);
    let vox = voxen::voxel::voxelize::voxelize(&inputs, &voxen::voxel::voxelize::VoxelizeOptions::default()).expect("voxelize");
    let b = scene.bounds();
    let shift = DVec3::new(b.extent().x * 1.15, 0.0, 0.0);
    let m = vox.mapping;
    let origin = DVec3::from(m.origin.map(f64::from)) + shift;
    scene.volumes.push(SceneVolume::from_voxels("duck64", &vox.voxels, origin, DVec3::from(m.voxel_size.map(f64::from))).expect("volume"));
    let c = scene.bounds().center();
    let r = scene.bounds().radius();
    use_camera(&mut scene, Camera::look_at("cam", c + DVec3::new(0.0, 0.5, 1.0).normalize() * r * 1.9, c, 60f32.to_radians()));
    let (march, _) = render(&gpu, &scene, &mode(VoxelRenderMode::RayMarch));
    let (cubes, _) = render(&gpu, &scene, &mode(VoxelRenderMode::Cubes));
    let (off, names) = render(&gpu, &scene, &mode(VoxelRenderMode::Off));
    assert!(!names.iter().any(|p| is_voxel_pass(*p)), "{names:?}");
    common::golden::check("voxel_duck_march", &march, 0.03).unwrap_or_else(|e| panic!("{e}"));
    common::golden::check("voxel_duck_cubes", &cubes, 0.03).unwrap_or_else(|e| panic!("{e}"));
    // The voxel duck appears on the right half only; the mesh duck (left) is unchanged.
    let diff = |a: &image::RgbaImage, x0: u32, x1: u32| {
        let mut n = 0;
        for y in 0..H {
            for x in x0..x1 {
                let (p, q) = (a.get_pixel(x, y), off.get_pixel(x, y));
                if (0..3).any(|k| (p[k] as i32 - q[k] as i32).abs() > 24) {
                    n += 1;
                }
            }
        }
        n
    };
    for (name, img) in [("march", &march), ("cubes", &cubes)] {
        let right = diff(img, W / 2, W);
        let left = diff(img, 0, W / 3);
        assert!(right > 600, "{name}: the voxel duck is drawn ({right} changed pixels)");
        assert!(left < right / 20, "{name}: the mesh side is untouched ({left} changed pixels)");
    }
    common::assert_clean(&gpu);
}

#[test]
fn mesh_and_voxels_composite_by_depth() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    // The Duck mesh and a voxel wall cutting through it: each hides the other where nearer.
    let mut mesh = load_scene_blocking(&assets.join("gltf_samples/Duck/glTF/Duck.gltf")).expect("duck");
    let b = mesh.bounds();
    let c = b.center();
    let r = b.radius();
    let n = 24;
    let vs = b.extent().max_element() * 1.2 / n as f64;
    let origin = c - DVec3::new(n as f64 * vs * 0.5, n as f64 * vs * 0.5, vs - b.extent().z * 0.2);
    let mut g = DenseGrid::new([n, n, 2]);
    for y in 0..n {
        for x in 0..n {
            for z in 0..2 {
                g.set([x, y, z], Voxel::from_rgba([200, 40, 40, 255]));
            }
        }
    }
    let vol = SceneVolume::from_voxels("wall", &g, origin, DVec3::splat(vs)).expect("volume");
    use_camera(&mut mesh, Camera::look_at("cam", c + DVec3::new(0.6, 0.4, 1.0).normalize() * r * 2.6, c, 60f32.to_radians()));
    let mut both = mesh.clone();
    both.volumes.push(vol.clone());
    let mut only_vol = Scene::new("vol");
    only_vol.volumes.push(vol);
    only_vol.cameras = mesh.cameras.clone();
    (only_vol.active_camera, only_vol.main_camera) = (mesh.active_camera, mesh.main_camera);
    only_vol.lights = mesh.lights.clone();
    for m in [VoxelRenderMode::RayMarch, VoxelRenderMode::Cubes] {
        let range = 30.0;
        let s = depth_view(mode(m), range);
        let (dm, _) = render(&gpu, &mesh, &s);
        let (dv, _) = render(&gpu, &only_vol, &s);
        let (db, _) = render(&gpu, &both, &s);
        db.save(common::out_dir().join(format!("voxel_composite_depth_{m:?}.png"))).expect("save");
        dv.save(common::out_dir().join(format!("voxel_composite_vol_{m:?}.png"))).expect("save");
        let (mut mesh_wins, mut vol_wins, mut bad) = (0, 0, 0);
        for (i, p) in db.pixels().enumerate() {
            let (a, v, got) = (dm.as_raw()[i * 4], dv.as_raw()[i * 4], p[0]);
            // Brighter = nearer in the depth view; the composite shows the nearer of the two.
            let want = a.max(v);
            if (got as i32 - want as i32).abs() > 2 {
                bad += 1;
            }
            if a > 0 && v > 0 {
                if a > v + 3 {
                    mesh_wins += 1;
                } else if v > a + 3 {
                    vol_wins += 1;
                }
            }
        }
        assert!(bad <= (W * H / 200) as usize, "{m:?}: {bad} pixels are not the nearer of mesh and voxels");
        assert!(mesh_wins > 50 && vol_wins > 50, "{m:?}: both occlude: mesh nearer {mesh_wins}, voxels nearer {vol_wins}");
    }
    let (lit, _) = render(&gpu, &both, &mode(VoxelRenderMode::RayMarch));
    common::golden::check("voxel_duck_wall_march", &lit, 0.03).unwrap_or_else(|e| panic!("{e}"));
    common::assert_clean(&gpu);
}

#[test]
fn hydrogen_atom_accumulates_through_the_transfer_function() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let mut scene = load_scene_blocking(&assets.join("volumes/hydrogen_atom/hydrogenatom.dat")).expect("hydrogen");
    assert!(scene.volumes[0].is_scalar());
    scene.cameras.push(Camera::look_at("cam", DVec3::new(0.0, 1.2, 5.0), DVec3::ZERO, 50f32.to_radians()));
    scene.add_default_lighting_and_camera();
    let acc = VoxelRenderSettings { mode: VoxelRenderMode::RayMarch, scalar: ScalarMode::Accumulate, ramp_start: 0.02, ramp_end: 0.5, max_opacity: 0.6, ..Default::default() };
    let s = RenderSettings { voxel: acc, ..Default::default() };
    let (img, names) = render(&gpu, &scene, &s);
    assert!(names.contains(&PassId::VolumeAccum) && !names.contains(&PassId::VolumeMarch), "{names:?}");
    let (off, _) = render(&gpu, &scene, &mode(VoxelRenderMode::Off));
    common::golden::check("voxel_hydrogen_accumulate", &img, 0.03).unwrap_or_else(|e| panic!("{e}"));
    // The "Hot" ramp adds red: the glow is where the volume is, and nowhere outside its box.
    let redder = |p: &image::Rgba<u8>, q: &image::Rgba<u8>| p[0] as i32 - q[0] as i32 > 20;
    let glow = img.pixels().zip(off.pixels()).filter(|(p, q)| redder(p, q)).count();
    assert!(glow > 300, "accumulated glow: {glow} pixels");
    let corners = [(0, 0), (W - 1, 0), (0, H - 1), (W - 1, H - 1)];
    assert!(corners.iter().all(|&(x, y)| img.get_pixel(x, y) == off.get_pixel(x, y)), "outside the volume nothing changes");
    // Opacity grows with the opacity setting (front-to-back compositing, not a constant).
    let thin = RenderSettings { voxel: VoxelRenderSettings { max_opacity: 0.05, ..acc }, ..Default::default() };
    let (faint, _) = render(&gpu, &scene, &thin);
    let glow_faint = faint.pixels().zip(off.pixels()).filter(|(p, q)| redder(p, q)).count();
    assert!(glow_faint < glow, "lower opacity, less glow: {glow_faint} vs {glow}");
    // Presets change the colour ramp: Cool is bluer than Hot.
    let cool = RenderSettings { voxel: VoxelRenderSettings { transfer: voxen::settings::TfPreset::Cool, ..acc }, ..Default::default() };
    let (blue, _) = render(&gpu, &scene, &cool);
    let bias = |img: &image::RgbaImage| img.pixels().map(|p| p[2] as i64 - p[0] as i64).sum::<i64>();
    assert!(bias(&blue) > bias(&img) + 1000, "Cool preset is bluer: {} vs {}", bias(&blue), bias(&img));
    // Cubes of the scalar volume follow the iso value (the face list is rebuilt when it changes).
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    let cubes = |iso: f32| RenderSettings { voxel: VoxelRenderSettings { mode: VoxelRenderMode::Cubes, iso, ..Default::default() }, ..depth_view(RenderSettings::default(), 20.0) };
    h.renderer.set_scene(&scene, &cubes(0.1)).expect("upload");
    let wide = coverage(&h.render(&scene, &cubes(0.1), 1).expect("render")).iter().filter(|c| **c).count();
    let narrow = coverage(&h.render(&scene, &cubes(0.2), 1).expect("render")).iter().filter(|c| **c).count();
    let again = coverage(&h.render(&scene, &cubes(0.1), 1).expect("render")).iter().filter(|c| **c).count();
    h.finish().expect("finish");
    drop(h);
    assert!(narrow > 50 && narrow < wide * 9 / 10 && again == wide, "iso 0.1: {wide} px, 0.2: {narrow} px, 0.1 again: {again} px");
    // Iso mode on the same volume: a lit surface instead.
    let iso = RenderSettings { voxel: VoxelRenderSettings { iso: 0.1, ..Default::default() }, ..Default::default() };
    let (surf, names) = render(&gpu, &scene, &iso);
    assert!(names.contains(&PassId::VolumeMarch), "{names:?}");
    common::golden::check("voxel_hydrogen_iso", &surf, 0.03).unwrap_or_else(|e| panic!("{e}"));
    common::assert_clean(&gpu);
}

#[test]
fn camera_inside_axis_rays_and_far_from_the_origin() {
    let Some(gpu) = common::gpu() else { return };
    // Inside a closed shell, looking exactly along -z: every ray hits a wall.
    let far = DVec3::new(3.0e6, -2.0e5, 1.0e6);
    let mut scenes = Vec::new();
    for base in [DVec3::ZERO, far] {
        let mut s = Scene::new("inside");
        s.volumes.push(shell(32, base + DVec3::splat(-1.6), 0.1, [180, 180, 220, 255]));
        s.cameras.push(Camera::look_at("cam", base + DVec3::new(0.0, 0.0, 0.7), base + DVec3::new(0.0, 0.0, -1.0), 70f32.to_radians()));
        s.add_default_lighting_and_camera();
        scenes.push(s);
    }
    for m in [VoxelRenderMode::RayMarch, VoxelRenderMode::Cubes] {
        let (d, _) = render(&gpu, &scenes[0], &depth_view(mode(m), 10.0));
        let holes = coverage(&d).iter().filter(|c| !**c).count();
        assert_eq!(holes, 0, "{m:?}: {holes} rays escaped the closed shell");
        // The centre ray is axis-parallel and hits the far wall at view distance 0.7 + 1.5.
        let z = view_distance(d.get_pixel(W / 2, H / 2)[0], 10.0);
        assert!((z - 2.2).abs() < 0.08, "{m:?}: centre distance {z}");
        let (near_img, _) = render(&gpu, &scenes[0], &mode(m));
        let (far_img, _) = render(&gpu, &scenes[1], &mode(m));
        let f = common::golden::flip_pair(&format!("voxel_far_origin_{m:?}"), &near_img, &far_img);
        assert!(f.mean < 0.01, "{m:?}: 1e6 from the origin differs: FLIP {}", f.mean);
    }
    // Just outside a wall (closer than the near-plane margin: full screen) and further out (the
    // box's back faces): the wall fills the view either way.
    for gap in [0.02, 0.3] {
        let mut s = Scene::new("outside");
        s.volumes.push(shell(32, DVec3::splat(-1.6), 0.1, [180, 180, 220, 255]));
        let eye = DVec3::new(0.0, 0.0, 1.6 + gap);
        s.cameras.push(Camera::look_at("cam", eye, DVec3::new(0.0, 0.0, -1.0), 40f32.to_radians()));
        s.add_default_lighting_and_camera();
        let (d, _) = render(&gpu, &s, &depth_view(mode(VoxelRenderMode::RayMarch), 10.0));
        let holes = coverage(&d).iter().filter(|c| !**c).count();
        assert_eq!(holes, 0, "gap {gap}: {holes} pixels miss the wall");
    }
    common::assert_clean(&gpu);
}

#[test]
fn no_voxel_pass_without_volumes_or_when_off() {
    let Some(gpu) = common::gpu() else { return };
    let demo = voxen::scene::demo::demo_scene();
    for m in [VoxelRenderMode::RayMarch, VoxelRenderMode::Cubes] {
        let (_, names) = render(&gpu, &demo, &mode(m));
        assert!(!names.iter().any(|p| is_voxel_pass(*p)), "{m:?}: {names:?}");
    }
    let mut s = demo.clone();
    s.volumes.push(shell(8, DVec3::new(0.0, 2.0, 0.0), 0.1, [255, 0, 0, 255]));
    let (_, names) = render(&gpu, &s, &mode(VoxelRenderMode::Off));
    assert!(!names.iter().any(|p| is_voxel_pass(*p)), "{names:?}");
    let (_, names) = render(&gpu, &s, &mode(VoxelRenderMode::RayMarch));
    let at = |n: PassId| names.iter().position(|x| *x == n).unwrap_or_else(|| panic!("{n} missing: {names:?}"));
    assert!(at(PassId::Gbuffer) < at(PassId::VolumeMarch) && at(PassId::VolumeMarch) < at(PassId::Lighting), "{names:?}");
    common::assert_clean(&gpu);
}

#[test]
fn gpu_voxelizer_output_renders_like_the_cpu_voxelization() {
    use voxen::render::passes::voxelize_gpu::{VoxelizeGpuPass, VoxelizeGpuSettings};
    use voxen::render::voxel_volume::VoxelVolume;
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let mut scene = load_scene_blocking(&assets.join("gltf_samples/Duck/glTF/Duck.gltf")).expect("duck");
    let inputs = voxen::voxel::input::from_scene(&scene);
    let cpu = voxen::voxel::voxelize::voxelize(&inputs, &voxen::voxel::voxelize::VoxelizeOptions::default()).expect("voxelize");
    let shaders = voxen::shaders::ShaderLibrary::builtin().expect("shaders");
    let pass = VoxelizeGpuPass::new(&gpu, &shaders).expect("pass");
    let geometry = pass.upload(&gpu, &inputs).expect("upload");
    let mut exec = voxen::graph::Executor::new(&gpu, 1).expect("executor");
    let volume = VoxelVolume::new(&gpu, "t.volume", cpu.mapping.dims).expect("volume");
    let run = pass.run_blocking(&gpu, &mut exec, &geometry, &volume, cpu.mapping, &VoxelizeGpuSettings::default(), true).expect("gpu voxelize");
    let from_gpu = run.readback.expect("readback").to_scene_volume("duck_gpu", &cpu.mapping).expect("volume");
    let m = cpu.mapping;
    let from_cpu = SceneVolume::from_voxels("duck_cpu", &cpu.voxels, DVec3::from(m.origin.map(f64::from)), DVec3::from(m.voxel_size.map(f64::from))).expect("volume");
    let b = scene.bounds();
    use_camera(&mut scene, Camera::look_at("cam", b.center() + DVec3::new(0.3, 0.4, 1.0).normalize() * b.radius() * 2.2, b.center(), 60f32.to_radians()));
    scene.meshes.clear();
    scene.models.clear();
    let mut masks = Vec::new();
    for v in [from_cpu, from_gpu] {
        let mut s = scene.clone();
        s.volumes = vec![v];
        let (d, _) = render(&gpu, &s, &depth_view(mode(VoxelRenderMode::RayMarch), 20.0));
        masks.push(coverage(&d));
    }
    let n = masks[0].iter().filter(|&&c| c).count();
    let j = iou(&masks[0], &masks[1]);
    assert!(n > 1500 && j > 0.95, "GPU-voxelized vs CPU-voxelized duck: {n} pixels, IoU {j:.4}");
    drop(volume);
    common::assert_clean(&gpu);
}

#[test]
fn cli_renders_volume_files_and_explains_bad_ones() {
    if common::gpu().is_none() {
        return;
    }
    let Some(assets) = common::assets() else { return };
    let dir = common::temp_dir("voxel_cli");
    let voxen = || std::process::Command::new(env!("CARGO_BIN_EXE_voxen"));
    for (file, mode) in [
        ("vox/ephtracy_voxel-model/vox/character/chr_knight.vox", "cubes"),
        ("volumes/hydrogen_atom/hydrogenatom.dat", "accumulate"),
    ] {
        let out_png = dir.join(format!("{mode}.png"));
        let out = voxen().arg("render").arg(assets.join(file)).args(["--size", "64x48", "--voxel-mode", mode, "--out"]).arg(&out_png).output().expect("run");
        assert!(out.status.success(), "{file}: {}", String::from_utf8_lossy(&out.stderr));
        let stdout = String::from_utf8_lossy(&out.stdout);
        let pass = if mode == "cubes" { "voxel_raster" } else { "volume_accum" };
        assert!(stdout.contains(pass), "{file}: {stdout}");
        let img = image::open(&out_png).expect("png").to_rgba8();
        assert_eq!(img.dimensions(), (64, 48));
    }
    // A file that is not a .vox, and a truncated one: exit 2 naming the file, no panic.
    let truncated = dir.join("truncated.vox");
    let bytes = std::fs::read(assets.join("vox/ephtracy_voxel-model/vox/character/chr_knight.vox")).expect("read");
    std::fs::write(&truncated, &bytes[..bytes.len() / 3]).expect("write");
    for f in [assets.join("vox/dot_vox_test_resources/not_a.vox"), truncated] {
        let out = voxen().arg("render").arg(&f).args(["--size", "32x32", "--out"]).arg(dir.join("bad.png")).output().expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", f.display());
        assert!(err.contains(f.file_name().and_then(|n| n.to_str()).unwrap_or("?")) && !err.contains("panicked"), "{err}");
    }
    // A .dat header whose raw file is missing, and one with an absurd size.
    let dat = dir.join("missing.dat");
    std::fs::write(&dat, "ObjectFileName: nothere.raw\nResolution: 8 8 8\nFormat: UCHAR\n").expect("write");
    let huge = dir.join("huge.dat");
    std::fs::write(dir.join("huge.raw"), [0u8; 16]).expect("write");
    std::fs::write(&huge, "ObjectFileName: huge.raw\nResolution: 100000 100000 100000\nFormat: UCHAR\n").expect("write");
    for (f, what) in [(&dat, "nothere.raw"), (&huge, "huge")] {
        let out = voxen().arg("render").arg(f).args(["--size", "32x32", "--out"]).arg(dir.join("bad.png")).output().expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", f.display());
        assert!(err.contains(what) && !err.contains("panicked"), "{err}");
    }
    let out = voxen().args(["render", "x.vox", "--voxel-mode", "sideways"]).output().expect("run");
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("raymarch, accumulate, cubes, off"));
}

#[test]
fn voxels_cast_shadows_on_meshes() {
    let Some(gpu) = common::gpu() else { return };
    // A voxel slab floating over the demo scene's floor, in the sun.
    let mut scene = voxen::scene::demo::demo_scene();
    let mut g = DenseGrid::new([24, 2, 24]);
    for z in 0..24 {
        for x in 0..24 {
            for y in 0..2 {
                g.set([x, y, z], Voxel::from_rgba([90, 160, 90, 255]));
            }
        }
    }
    scene.volumes.push(SceneVolume::from_voxels("slab", &g, DVec3::new(-1.2, 2.0, 0.8), DVec3::splat(0.1)).expect("volume"));
    // Also into cascaded shadow maps (one atlas cell per cascade, each with its own matrix).
    for (m, cascades) in [(VoxelRenderMode::RayMarch, false), (VoxelRenderMode::Cubes, false), (VoxelRenderMode::RayMarch, true)] {
        let with = |mut s: RenderSettings| {
            s.cascades.enabled = cascades;
            s
        };
        let (lit, names) = render(&gpu, &scene, &with(mode(m)));
        assert!(names.contains(&PassId::VoxelShadow(0)), "{m:?}: {names:?}");
        lit.save(common::out_dir().join(format!("voxel_shadow_{m:?}_{cascades}.png"))).expect("save");
        let (off, names) = render(&gpu, &scene, &with(mode(VoxelRenderMode::Off)));
        assert!(!names.contains(&PassId::VoxelShadow(0)), "{names:?}");
        let (d_on, _) = render(&gpu, &scene, &depth_view(mode(m), 100.0));
        let (d_off, _) = render(&gpu, &scene, &depth_view(mode(VoxelRenderMode::Off), 100.0));
        let lum = |p: &image::Rgba<u8>| 0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32;
        // Pixels where no voxel is drawn (same depth) but the light is blocked by the slab.
        let (mut shadowed, mut brighter) = (0, 0);
        for i in 0..(W * H) as usize {
            let (x, y) = (i as u32 % W, i as u32 / W);
            if d_on.get_pixel(x, y) != d_off.get_pixel(x, y) {
                continue;
            }
            let (a, b) = (lum(lit.get_pixel(x, y)), lum(off.get_pixel(x, y)));
            if a + 8.0 < b {
                shadowed += 1;
            } else if a > b + 8.0 {
                brighter += 1;
            }
        }
        assert!(shadowed > 150, "{m:?} (cascades {cascades}): the slab's shadow darkens {shadowed} mesh pixels");
        assert!(brighter < shadowed / 10, "{m:?}: shadows only remove light ({brighter} brighter)");
    }
    common::assert_clean(&gpu);
}

/// A pass that draws or builds voxels (none of them exists in a frame without volumes).
fn is_voxel_pass(p: PassId) -> bool {
    use PassId::*;
    matches!(p, VolumeMarch | VolumeAccum | VoxelRaster(_) | VoxelShadow(_) | VolumeOccupancy(_) | VolumeOccupancyCoarse(_) | VoxelFacesReset(_) | VoxelFaces(_) | VoxelConvert)
}
