//! `voxen render --reference` and `voxen bench quality` from the command line: outputs,
//! reports and plots, bad input (exit code 2).
mod common;
use std::process::Command;

fn voxen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_voxen"))
}

#[test]
fn render_reference_writes_hdr_and_components() {
    let dir = common::temp_dir("reference_cli");
    let out = voxen().args(["render", "demo", "--reference", "--spp", "2", "--size", "40x24", "--out"]).arg(dir.join("r.png")).output().expect("run");
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    for f in ["r.png", "r.exr", "r.direct.png", "r.direct.exr", "r.indirect.png", "r.indirect.exr", "r.ao.png", "r.ao.exr"] {
        assert!(dir.join(f).is_file(), "{f} missing; stdout {}", String::from_utf8_lossy(&out.stdout));
    }
    let hdr = image::open(dir.join("r.exr")).expect("exr").into_rgb32f();
    assert_eq!(hdr.dimensions(), (40, 24));
    assert!(hdr.pixels().all(|p| p.0.iter().all(|c| c.is_finite() && *c >= 0.0)));
    assert!(hdr.pixels().any(|p| p.0[0] > 1.0), "HDR values above 1 survive in the EXR");
    let png = image::open(dir.join("r.png")).expect("png").into_rgb8();
    assert_eq!(png.dimensions(), (40, 24));
    let bad = voxen().args(["render", "demo", "--reference", "--spp", "0", "--out"]).arg(dir.join("x.png")).output().expect("run");
    assert_eq!(bad.status.code(), Some(2), "{}", String::from_utf8_lossy(&bad.stderr));
}

#[test]
fn bench_quality_rejects_unknown_knobs() {
    let out = voxen().args(["bench", "quality", "--knobs", "ssao.nonsense"]).output().expect("run");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("ssao.nonsense") && err.contains("ssao.samples"), "{err}");
    let out = voxen().args(["bench", "quality", "--size", "12by4"]).output().expect("run");
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn bench_quality_writes_csv_markdown_and_plots() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("bench_quality");
    let out = voxen()
        .args(["bench", "quality", "--scenes", "demo", "--knobs", "fxaa", "shadow.pcf", "--size", "64x36", "--frames", "1", "--ref-spp", "4", "--validate", "--out"])
        .arg(&dir)
        .output()
        .expect("run");
    assert!(out.status.success(), "stdout {}\nstderr: {}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("quality.csv")).expect("csv");
    let lines: Vec<&str> = csv.lines().collect();
    // header + fxaa (2 values) + shadow.pcf (5) + 4 presets + 4 presets without bloom/parallax
    assert_eq!(lines.len(), 1 + 2 + 5 + 4 + 4, "{csv}");
    assert!(lines[0].starts_with("scene,knob,value,presets,pass_gpu_ms,frame_gpu_ms,flip_mean,flip_p95,flip_max"));
    for l in &lines[1..] {
        let f: Vec<&str> = l.split(',').collect();
        let flip: f32 = f[6].parse().expect("flip mean");
        assert!(flip > 0.0 && flip < 1.0, "{l}");
        if f[1] == "shadow.pcf" {
            let m: f32 = f[10].parse().expect("shadow mismatch");
            assert!((0.0..=1.0).contains(&m), "{l}");
        }
    }
    let md = std::fs::read_to_string(dir.join("quality.md")).expect("md");
    assert!(md.contains("## demo — fxaa") && md.contains("shadow_mismatch"), "{md}");
    for p in ["demo_fxaa.png", "demo_shadow.pcf.png", "demo_preset.png"] {
        let img = image::open(dir.join(p)).unwrap_or_else(|e| panic!("{p}: {e}"));
        assert_eq!(img.width(), 640);
    }
}

/// `voxel.steps` ranks by the first-hit depth error: its rows carry `depth_err_vox` and the
/// depth columns; 8 steps lose silhouette pixels that 512 steps keep, where both hit the error is
/// far below a voxel (the march is an exact DDA), and the markdown shows the depth columns.
#[test]
fn bench_quality_voxel_steps_reports_the_first_hit_depth_error() {
    if common::gpu().is_none() {
        return;
    }
    let Some(assets) = common::assets() else { return };
    let knight = assets.join("vox/ephtracy_voxel-model/vox/character/chr_knight.vox");
    let dir = common::temp_dir("bench_quality_depth");
    let out = voxen()
        .args(["bench", "quality", "--knobs", "voxel.steps", "--size", "96x54", "--frames", "1", "--ref-spp", "2", "--validate", "--scenes"])
        .arg(&knight)
        .arg("--out")
        .arg(&dir)
        .output()
        .expect("run");
    assert!(out.status.success(), "stdout {}\nstderr: {}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("quality.csv")).expect("csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].ends_with("effect_metric,effect_value,depth_mean_vox,depth_p95_vox,silhouette_mismatch"), "{}", lines[0]);
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect::<Vec<_>>()).filter(|f| f[1] == "voxel.steps").collect();
    assert_eq!(rows.len(), 5, "{csv}");
    let fig = |f: &Vec<&str>, k: usize| -> f32 { f[k].parse().unwrap_or_else(|_| panic!("column {k} of {f:?}")) };
    for f in &rows {
        assert_eq!(f[9], "depth_err_vox", "{f:?}");
        assert!(fig(f, 11) < 0.05 && fig(f, 12) < 0.1, "both-hit error below a voxel: {f:?}");
    }
    let (eight, full) = (&rows[0], &rows[4]);
    assert_eq!((eight[2], full[2]), ("8", "512"));
    assert!(fig(full, 13) < 0.02 && fig(eight, 13) > fig(full, 13) + 0.005, "8 steps lose silhouette pixels: {eight:?} vs {full:?}");
    assert!(fig(eight, 10) > 2.0 * fig(full, 10) + 0.04, "ranked figure: {eight:?} vs {full:?}");
    let md = std::fs::read_to_string(dir.join("quality.md")).expect("md");
    assert!(md.contains("voxel.steps") && md.contains("depth_err_vox") && md.contains("silhouette mismatch"), "{md}");
}

#[test]
fn ctrl_c_keeps_the_samples_so_far() {
    use std::io::Read;
    let dir = common::temp_dir("reference_interrupt");
    let mut child = voxen()
        .args(["render", "demo", "--reference", "--spp", "100000", "--size", "32x18", "--out"])
        .arg(dir.join("i.png"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    // Let it take some samples (it would need minutes for all of them), then SIGINT.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill");
    assert!(status.success());
    let started = std::time::Instant::now();
    let code = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        assert!(started.elapsed().as_secs() < 60, "did not stop after Ctrl+C");
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    let mut out = String::new();
    child.stdout.take().expect("stdout").read_to_string(&mut out).expect("read");
    assert!(code.success(), "exit {code:?}; stdout {out}");
    assert!(out.contains("interrupted"), "{out}");
    let spp: u32 = out.split(" spp").next().and_then(|s| s.rsplit(' ').next()).and_then(|n| n.parse().ok()).unwrap_or_else(|| panic!("spp in {out}"));
    assert!((1..100_000).contains(&spp), "{out}");
    assert!(dir.join("i.png").is_file() && dir.join("i.exr").is_file());
}

#[test]
fn voxel_set_metric_compares_the_gpu_voxelizer_with_the_exact_one() {
    let Some(gpu) = common::gpu() else { return };
    let scene = voxen::scene::demo::demo_scene();
    let a = voxen::quality::voxel_set::agreement(&gpu, &scene, 32).expect("agreement");
    // The GPU set is a conservative superset of the exact set (tests/gpu_voxelize.rs): no
    // false negatives, a few false positives (measured 0.02-0.05% on the demo at 64-256).
    assert!(a.cpu > 500 && a.gpu >= a.cpu, "{a:?}");
    assert_eq!(a.false_negative_rate(), 0.0, "{a:?}");
    assert!(a.iou() > 0.99 && a.iou() <= 1.0, "{a:?}");
    // A different resolution is a different set: the metric compares like with like.
    let b = voxen::quality::voxel_set::agreement(&gpu, &scene, 64).expect("agreement 64");
    assert!(b.cpu > 2 * a.cpu, "{a:?} {b:?}");
    common::assert_clean(&gpu);
}

/// `bench quality --extremes NAME` prints each figure against its tolerance and exits 0 when
/// all are within it; an unknown case name is bad input (exit 2) listing the cases.
#[test]
fn bench_quality_extremes_prints_figures_and_tolerances() {
    if common::gpu().is_none() {
        return;
    }
    let out = voxen().args(["bench", "quality", "--extremes", "precision.near_plane"]).output().expect("run");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "stdout {stdout}\nstderr {}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("nearer quad share") && stdout.contains(">= 0.9900") && stdout.contains("all extremes cases within tolerance"), "{stdout}");
    assert!(!stdout.contains("FAIL"), "{stdout}");
    let bad = voxen().args(["bench", "quality", "--extremes", "nope"]).output().expect("run");
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("nope") && err.contains("precision.far_from_origin"), "{err}");
}
