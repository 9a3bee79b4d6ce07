//! Terrain chunks streamed to the GPU (`render::terrain_stream`): after streaming, the GPU volume
//! equals the CPU chunks; with a budget of one chunk per frame the terrain appears progressively
//! and converges to exactly the image of a non-streamed upload; moving the camera shifts the
//! window (kept chunks move, exposed ones are cleared, no stale chunk renders); a golden of the
//! `terrain` scene. Everything under validation + synchronization validation.
mod common;
use glam::DVec3;
use voxen::render::headless::Headless;
use voxen::scene::{terrain_scene, Camera, Scene, TerrainSource, VolumeData};
use voxen::settings::{DebugChannel, DepthRange, RenderSettings, View};
use voxen::voxel::terrain::TerrainParams;

const W: u32 = 160;
const H: u32 = 90;

/// A small terrain: 4x2x4 chunks of 16 voxels (64x32x64).
fn small(budget_chunks: u64) -> TerrainSource {
    let params = TerrainParams { chunk_size: 16, base_height: 12.0, amplitude: 8.0, frequency: 0.03, ..Default::default() };
    let mut t = TerrainSource { params, window: [4, 2, 4], voxel_size: 0.25, threads: 2, ..Default::default() };
    t.budget_bytes = budget_chunks * t.chunk_bytes();
    t
}

fn scene_with(t: Option<TerrainSource>, eye: DVec3) -> Scene {
    let mut s = Scene::new("terrain-test");
    s.cameras.push(Camera::look_at("cam", eye, eye + DVec3::new(0.0, -6.0, -8.0), 60f32.to_radians()));
    s.terrain = t;
    s.add_default_lighting_and_camera();
    s
}

fn depth() -> RenderSettings {
    RenderSettings { view: View::Xray(DebugChannel::Depth), debug_depth_range: DepthRange(40.0), ..Default::default() }
}

fn covered(img: &image::RgbaImage) -> usize {
    img.pixels().filter(|p| p[0] > 0).count()
}

/// Renders frames until the stream is complete (at most 30 s); returns the frames rendered.
fn stream_until_complete(h: &mut Headless, scene: &Scene, s: &RenderSettings) -> u32 {
    let t0 = std::time::Instant::now();
    let mut n = 0;
    // (the shadow map too: a window shift rebuilds it over several frames)
    while !h.renderer.terrain().expect("terrain").complete() || h.renderer.shadow_rebuilding() {
        assert!(t0.elapsed().as_secs() < 30, "terrain did not finish streaming");
        h.render(scene, s, 1).expect("render");
        n += 1;
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    n
}

fn gpu_voxels(h: &Headless) -> Vec<[u8; 4]> {
    let t = h.renderer.terrain().expect("terrain");
    t.read_back(h.renderer.gpu(), h.renderer.terrain_volume().expect("terrain volume")).expect("readback")
}

fn colors(v: &voxen::scene::SceneVolume) -> &[[u8; 4]] {
    match &v.data {
        VolumeData::Color(c) => c,
        VolumeData::Scalar(_) => panic!("terrain is colour"),
    }
}

#[test]
fn streamed_volume_equals_the_cpu_chunks_and_converges_to_the_plain_upload() {
    let Some(gpu) = common::gpu() else { return };
    let src = small(1);
    let eye = DVec3::new(3.0, 9.0, 2.0);
    let scene = scene_with(Some(src.clone()), eye);
    let s = depth();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let first = h.render(&scene, &s, 1).expect("frame 1");
    let frames = stream_until_complete(&mut h, &scene, &s);
    let last = h.render(&scene, &s, 1).expect("final");
    let t = h.renderer.terrain().expect("terrain");
    let st = t.stats.clone();
    let min = t.window();
    // Budget one chunk: never more than one per frame, so the solid chunks took as many frames.
    assert_eq!(st.chunks_uploaded, st.upload_frames, "{st:?}");
    assert!(st.chunks_uploaded >= 8 && st.chunks_uploaded + st.chunks_empty == 32, "{st:?}");
    assert!(frames as u64 >= st.chunks_uploaded - 1, "{frames} frames for {st:?}");
    // (a) the GPU volume holds exactly the CPU chunks.
    let reference = src.window_volume(min);
    let got = gpu_voxels(&h);
    assert_eq!(got.len(), colors(&reference).len());
    let diff = got.iter().zip(colors(&reference)).filter(|(a, b)| a != b).count();
    assert_eq!(diff, 0, "{diff} voxels differ from the CPU chunks");
    assert!(colors(&reference).iter().filter(|c| c[3] > 0).count() > 10_000);
    // (b) progressive: frame 1 shows less than the complete window ...
    let (c1, cn) = (covered(&first), covered(&last));
    assert!(c1 < cn && cn > (W * H / 3) as usize, "coverage frame 1 {c1}, final {cn}");
    h.finish().expect("finish");
    drop(h);
    // ... and the final image is the non-streamed upload of the same chunks, exactly.
    let mut plain = scene_with(None, eye);
    plain.volumes.push(reference);
    let mut h2 = Headless::new(&gpu, W, H).expect("headless");
    h2.renderer.set_scene(&plain, &s).expect("upload");
    let want = h2.render(&plain, &s, 1).expect("plain");
    h2.finish().expect("finish");
    let _ = last.save(common::out_dir().join("terrain_stream_final.png"));
    let px = last.pixels().zip(want.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(px, 0, "{px} pixels differ between the streamed and the plain upload");
    // Lit, too (shadows from the streamed face list).
    let lit = RenderSettings::default();
    let mut h3 = Headless::new(&gpu, W, H).expect("headless");
    h3.renderer.set_scene(&scene, &lit).expect("upload");
    stream_until_complete(&mut h3, &scene, &lit);
    let a = h3.render(&scene, &lit, 1).expect("lit");
    h3.finish().expect("finish");
    drop(h3);
    let mut h4 = Headless::new(&gpu, W, H).expect("headless");
    h4.renderer.set_scene(&plain, &lit).expect("upload");
    let b = h4.render(&plain, &lit, 1).expect("lit plain");
    h4.finish().expect("finish");
    let px = a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count();
    assert_eq!(px, 0, "{px} lit pixels differ");
    common::assert_clean(&gpu);
}

#[test]
fn moving_the_camera_shifts_the_window_without_stale_chunks() {
    let Some(gpu) = common::gpu() else { return };
    let src = small(2);
    let eye = DVec3::new(3.0, 9.0, 2.0);
    let mut scene = scene_with(Some(src.clone()), eye);
    let s = depth();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    stream_until_complete(&mut h, &scene, &s);
    let before = h.render(&scene, &s, 1).expect("before");
    let old = h.renderer.terrain().expect("terrain").window();
    // One chunk east (+x) stays within the hysteresis: no shift.
    let step = src.chunk_size() as f64 * src.voxel_size;
    scene.active_camera_mut().expect("camera").position += DVec3::new(step, 0.0, 0.0);
    h.render(&scene, &s, 1).expect("small move");
    assert_eq!(h.renderer.terrain().expect("terrain").window(), old, "within the hysteresis");
    // Two chunks east and one north (-z) in all: the window is re-centred, (+2, +1) terrain chunks.
    scene.active_camera_mut().expect("camera").position += DVec3::new(step, 0.0, -step);
    h.render(&scene, &s, 1).expect("shift frame");
    let t = h.renderer.terrain().expect("terrain");
    let min = t.window();
    assert_eq!(min, [old[0] + 2, old[1] + 1, old[2]]);
    assert_eq!(t.stats.shifts, 1);
    // Right after the shift: every chunk of the new window is either its true content (kept or
    // just uploaded) or empty; nothing from the old window is left in a new place.
    let reference = src.window_volume(min);
    let got = gpu_voxels(&h);
    let cs = src.chunk_size() as usize;
    let d = src.dims().map(|v| v as usize);
    let (mut kept, mut empty) = (0, 0);
    for k in src.window_chunks(min) {
        let o = src.chunk_offset(min, k).map(|v| v as usize);
        let resident = t.is_resident(k);
        for z in 0..cs {
            for y in 0..cs {
                for x in 0..cs {
                    let i = o[0] + x + d[0] * (o[1] + y + d[1] * (o[2] + z));
                    let want = if resident { colors(&reference)[i] } else { [0; 4] };
                    assert_eq!(got[i], want, "chunk {k:?} (resident {resident}) voxel {:?}", [x, y, z]);
                }
            }
        }
        if resident { kept += 1 } else { empty += 1 }
    }
    // (4 - 2) x (4 - 1) x 2 chunks stayed; some of the rest are still streaming in.
    assert!(kept >= 12 && empty > 0, "kept {kept}, empty {empty}");
    stream_until_complete(&mut h, &scene, &s);
    let after = h.render(&scene, &s, 1).expect("after");
    assert_eq!(gpu_voxels(&h), colors(&reference), "after streaming the new window");
    h.finish().expect("finish");
    drop(h);
    let mut plain = scene_with(None, eye);
    plain.cameras = scene.cameras.clone();
    plain.volumes.push(reference);
    let mut h2 = Headless::new(&gpu, W, H).expect("headless");
    h2.renderer.set_scene(&plain, &s).expect("upload");
    let want = h2.render(&plain, &s, 1).expect("plain");
    h2.finish().expect("finish");
    let px = after.pixels().zip(want.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(px, 0, "{px} pixels differ from the plain upload of the moved window");
    assert_ne!(before, after, "the view moved");
    common::assert_clean(&gpu);
}

#[test]
fn terrain_scene_golden_and_bad_window_sizes() {
    let Some(gpu) = common::gpu() else { return };
    let scene = terrain_scene();
    let s = RenderSettings::default();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    stream_until_complete(&mut h, &scene, &s);
    let img = h.render(&scene, &s, 1).expect("render");
    let t = h.renderer.terrain().expect("terrain");
    assert_eq!(t.resident_count(), 128);
    h.finish().expect("finish");
    // The sky is above the horizon, the terrain below it: the bottom row is green ground.
    let p = img.get_pixel(W / 2, H - 2);
    assert!(p[1] > p[0] && p[1] > p[2], "bottom pixel {p:?} is not grass");
    common::golden::check("terrain_stream", &img, 0.03).unwrap_or_else(|e| panic!("{e}"));
    // A window wider than the device's 3D image limit is refused with the sizes named.
    let mut bad = terrain_scene();
    let max = gpu.limits().max_image_dimension3_d;
    if let Some(t) = bad.terrain.as_mut() {
        t.window = [max / 32 + 1, 1, 1];
    }
    let mut h2 = Headless::new(&gpu, W, H).expect("headless");
    let e = h2.renderer.set_scene(&bad, &s).expect_err("too wide").to_string();
    assert!(e.contains("maxImageDimension3D") && e.contains("exceeds"), "{e}");
    common::assert_clean(&gpu);
}

#[test]
fn cli_renders_the_terrain_scene_and_rejects_a_bad_budget() {
    if common::gpu().is_none() {
        return;
    }
    let out = common::temp_dir("terrain_cli").join("terrain.png");
    let run = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_voxen"))
            .args(["render", "terrain", "--size", "160x90", "--out"])
            .arg(&out)
            .args(extra)
            .output()
            .expect("run voxen")
    };
    let ok = run(&["--terrain-budget", "2", "--frames", "2"]);
    let stdout = String::from_utf8_lossy(&ok.stdout);
    assert!(ok.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&ok.stderr));
    assert!(stdout.contains("terrain: 128 chunks resident") && !stdout.contains("incomplete"), "{stdout}");
    let img = image::open(&out).expect("output image").to_rgba8();
    assert_eq!(img.dimensions(), (160, 90));
    let bad = run(&["--terrain-budget", "nan"]);
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && stderr.contains("--terrain-budget"), "{stderr}");
}

/// CPU brick occupancy of a colour volume (volume_occupancy.comp): the maximum alpha over each
/// 8^3 brick dilated by one voxel, clipped to the volume.
fn cpu_bricks(v: &[[u8; 4]], d: [u32; 3]) -> Vec<f32> {
    let d = d.map(|x| x as i32);
    let at = |p: [i32; 3]| -> u8 {
        if (0..3).any(|i| p[i] < 0 || p[i] >= d[i]) {
            return 0;
        }
        v[(p[0] + d[0] * (p[1] + d[1] * p[2])) as usize][3]
    };
    let b = d.map(|x| x / 8);
    let mut out = Vec::new();
    for bz in 0..b[2] {
        for by in 0..b[1] {
            for bx in 0..b[0] {
                let mut m = 0u8;
                for z in bz * 8 - 1..bz * 8 + 9 {
                    for y in by * 8 - 1..by * 8 + 9 {
                        for x in bx * 8 - 1..bx * 8 + 9 {
                            m = m.max(at([x, y, z]));
                        }
                    }
                }
                out.push(m as f32 / 255.0);
            }
        }
    }
    out
}

/// CPU visible faces of a colour volume (voxel_faces.comp): (position, face flags) of every
/// solid voxel with an empty (or outside) neighbour.
fn cpu_faces(v: &[[u8; 4]], d: [u32; 3]) -> std::collections::HashSet<([u32; 3], u32)> {
    let d = d.map(|x| x as i32);
    let solid = |p: [i32; 3]| (0..3).all(|i| p[i] >= 0 && p[i] < d[i]) && v[(p[0] + d[0] * (p[1] + d[1] * p[2])) as usize][3] > 0;
    let offs = [[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]];
    let mut out = std::collections::HashSet::new();
    for z in 0..d[2] {
        for y in 0..d[1] {
            for x in 0..d[0] {
                if !solid([x, y, z]) {
                    continue;
                }
                let mut mask = 0;
                for (f, o) in offs.iter().enumerate() {
                    if !solid([x + o[0], y + o[1], z + o[2]]) {
                        mask |= 1 << f;
                    }
                }
                if mask != 0 {
                    out.insert(([x as u32, y as u32, z as u32], mask));
                }
            }
        }
    }
    out
}

/// Checks the streamed window against the CPU build of the same window: colour voxel for
/// voxel, brick occupancy brick for brick, and the face lists (all slots together) face for face.
fn assert_window_matches(h: &Headless, src: &TerrainSource, what: &str) {
    let t = h.renderer.terrain().expect("terrain");
    let v = h.renderer.terrain_volume().expect("terrain volume");
    let reference = src.window_volume(t.window());
    let want = colors(&reference);
    let got = t.read_back(h.renderer.gpu(), v).expect("readback");
    let diff = got.iter().zip(want).filter(|(a, b)| a != b).count();
    assert_eq!(diff, 0, "{what}: {diff} voxels differ from the CPU window");
    let bricks = t.read_back_bricks(h.renderer.gpu(), v).expect("bricks");
    let cpu = cpu_bricks(want, src.dims());
    let bad: Vec<usize> = (0..cpu.len()).filter(|&i| (bricks[i] - cpu[i]).abs() > 1e-6).collect();
    assert!(bad.is_empty(), "{what}: {} of {} bricks differ (first {:?}: GPU {} CPU {})", bad.len(), cpu.len(), bad.first(), bricks[bad[0]], cpu[bad[0]]);
    let faces = t.read_back_faces(h.renderer.gpu(), v).expect("faces");
    let set: std::collections::HashSet<([u32; 3], u32)> = faces.iter().copied().collect();
    assert_eq!(set.len(), faces.len(), "{what}: a face is listed twice");
    let cpu = cpu_faces(want, src.dims());
    let missing = cpu.difference(&set).count();
    let extra = set.difference(&cpu).count();
    assert!(missing == 0 && extra == 0, "{what}: face lists differ from the CPU: {missing} missing, {extra} extra of {}", cpu.len());
}

#[test]
fn flying_through_the_terrain_keeps_the_window_voxel_for_voxel() {
    // Three chunks per frame: each one's bricks updated by adding its voxels.
    fly_through(3);
}

#[test]
fn flying_through_with_a_large_budget_keeps_the_window_voxel_for_voxel() {
    // Twelve chunks per frame: the bricks around them merged into boxes and recomputed.
    fly_through(12);
}

fn fly_through(budget_chunks: u64) {
    let Some(gpu) = common::gpu() else { return };
    let src = small(budget_chunks);
    let eye = DVec3::new(3.0, 9.0, 2.0);
    let mut scene = scene_with(Some(src.clone()), eye);
    let s = depth();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    stream_until_complete(&mut h, &scene, &s);
    assert_window_matches(&h, &src, "after the fill");
    // Fly north-east without waiting for the stream: the window shifts while chunks are still
    // arriving (kept chunks move, exposed ones are cleared, uploads land in the moved volume).
    let step = src.chunk_size() as f64 * src.voxel_size;
    let mut shifts_seen = 0;
    for i in 0..40 {
        let dir = if i % 3 == 2 { DVec3::new(0.0, 0.0, -1.0) } else { DVec3::new(1.0, 0.0, 0.0) };
        scene.active_camera_mut().expect("camera").position += dir * step * 0.35;
        h.render(&scene, &s, 1).expect("fly frame");
        let t = h.renderer.terrain().expect("terrain");
        if t.stats.shifts > shifts_seen {
            shifts_seen = t.stats.shifts;
            // Right after a shift: resident chunks hold their true voxels, the rest are empty.
            let min = t.window();
            let reference = src.window_volume(min);
            let got = gpu_voxels(&h);
            let cs = src.chunk_size() as usize;
            let d = src.dims().map(|v| v as usize);
            for k in src.window_chunks(min) {
                let o = src.chunk_offset(min, k).map(|v| v as usize);
                let resident = t.is_resident(k);
                for z in 0..cs {
                    for y in 0..cs {
                        let i = o[0] + d[0] * (o[1] + y + d[1] * (o[2] + z));
                        let want = if resident { &colors(&reference)[i..i + cs] } else { &[[0u8; 4]; 64][..cs] };
                        assert_eq!(&got[i..i + cs], want, "shift {shifts_seen}: chunk {k:?} (resident {resident}) row {y} {z}");
                    }
                }
            }
        }
    }
    let st = h.renderer.terrain().expect("terrain").stats.clone();
    assert!(st.shifts >= 3, "the path shifts the window at least three times: {st:?}");
    stream_until_complete(&mut h, &scene, &s);
    assert_window_matches(&h, &src, "after the fly-through");
    h.finish().expect("finish");
    common::assert_clean(&gpu);
}

/// The camera moves between `set_scene` and the first frame (the soak found this): the first
/// update both initialises and shifts the window. Nothing is kept, the old images were never
/// written, and the next shifts (which do copy from them) must see defined layouts.
#[test]
fn a_shift_in_the_first_frame_keeps_validation_clean() {
    let Some(gpu) = common::gpu() else { return };
    let src = small(64);
    let eye = DVec3::new(3.0, 9.0, 2.0);
    let mut scene = scene_with(Some(src.clone()), eye);
    let s = depth();
    let mut h = Headless::new(&gpu, W, H).expect("headless");
    h.renderer.set_scene(&scene, &s).expect("upload");
    let step = src.chunk_size() as f64 * src.voxel_size;
    scene.active_camera_mut().expect("camera").position += DVec3::new(8.0 * step, 0.0, 0.0);
    h.render(&scene, &s, 1).expect("first frame");
    assert_eq!(h.renderer.terrain().expect("terrain").stats.shifts, 1, "the first frame shifted");
    stream_until_complete(&mut h, &scene, &s);
    assert_window_matches(&h, &src, "after a first-frame shift");
    // Two more shifts: the first copies from the images the first frame left unwritten.
    for _ in 0..2 {
        scene.active_camera_mut().expect("camera").position += DVec3::new(3.0 * step, 0.0, 0.0);
        h.render(&scene, &s, 1).expect("shift");
        stream_until_complete(&mut h, &scene, &s);
    }
    assert_eq!(h.renderer.terrain().expect("terrain").stats.shifts, 3);
    assert_window_matches(&h, &src, "after two more shifts");
    common::assert_clean(&gpu);
}
