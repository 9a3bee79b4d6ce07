//! The ShadowMap tool's preview of the shadow atlas (issue #13, `passes::shadow_preview`): one
//! tile per atlas cell (the sun's map, or each cascade), labelled, showing that cell's depths
//! (checked against the shadow_map xray, which draws the atlas itself), tiles past the last
//! cell black, following the light when it moves, and nothing added while the tool is closed.
mod common;
use voxen::graph::PassId;
use voxen::render::headless::Headless;
use voxen::render::passes::shadow_preview::{MAX_CELLS, TILE};
use voxen::scene::demo::demo_scene;
use voxen::scene::{LightKind, Scene};
use voxen::settings::{DebugChannel, RenderSettings, View};
use voxen::vk::{raw as vk, Gpu};

const SIZE: (u32, u32) = (160, 90);
/// Pixels of a tile that must show geometry (not the clear colour): the demo's floor and
/// objects (measured: the sun map and cascade 0 are all geometry, cascade 1 73 %, the far
/// cascade 2 6 %, beyond the floor's edge).
const MIN_GEOMETRY: usize = (TILE * TILE / 40) as usize;
/// Each cell's depths are stretched over the grey range: its tile spans at least this much.
const MIN_GREY_SPAN: u8 = 120;
/// Rank correlation of the preview's grey with the xray's depth over geometry pixels (the
/// preview shows near as bright: strongly negative when it shows the same texels).
const MAX_CORRELATION: f64 = -0.95;

fn settings(cascades: bool) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.shadow.enabled = true;
    s.cascades.enabled = cascades;
    s.cascades.count = 3;
    s
}

/// Renders two frames with the preview on; the preview's RGBA8 pixels and its tiles' labels.
fn preview(gpu: &Gpu, scene: &Scene, s: &RenderSettings) -> (Vec<u8>, Vec<String>) {
    let mut hl = Headless::new(gpu, SIZE.0, SIZE.1).expect("headless");
    hl.renderer.set_scene(scene, s).expect("scene");
    hl.renderer.set_shadow_preview(true).expect("preview");
    hl.render(scene, s, 2).expect("render");
    assert!(hl.renderer.stats().shadow_preview, "the frame wrote the preview");
    let p = hl.renderer.shadow_preview().expect("the preview image");
    assert!(p.written);
    let px = gpu.read_back_image(&p.image, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL).expect("read back");
    (px, p.labels.clone())
}

fn pixel(px: &[u8], tile: u32, x: u32, y: u32) -> [u8; 4] {
    let i = ((y * TILE * MAX_CELLS + tile * TILE + x) * 4) as usize;
    [px[i], px[i + 1], px[i + 2], px[i + 3]]
}

/// Grey pixels (geometry) of `tile`: (x, y, grey).
fn geometry(px: &[u8], tile: u32) -> Vec<(u32, u32, u8)> {
    let mut out = Vec::new();
    for y in 0..TILE {
        for x in 0..TILE {
            let [r, g, b, _] = pixel(px, tile, x, y);
            if r == g && g == b && r > 0 {
                out.push((x, y, r));
            }
        }
    }
    out
}

fn black(px: &[u8], tile: u32) -> bool {
    (0..TILE).all(|y| (0..TILE).all(|x| pixel(px, tile, x, y) == [0, 0, 0, 255]))
}

/// Spearman rank correlation of two samples.
fn rank_correlation(a: &[f64], b: &[f64]) -> f64 {
    let ranks = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        let mut k = 0;
        while k < idx.len() {
            let mut e = k;
            while e + 1 < idx.len() && v[idx[e + 1]] == v[idx[k]] {
                e += 1;
            }
            for &i in &idx[k..=e] {
                r[i] = (k + e) as f64 / 2.0;
            }
            k = e + 1;
        }
        r
    };
    let (ra, rb) = (ranks(a), ranks(b));
    let n = ra.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let cov: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = ra.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = rb.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

#[test]
fn one_tile_per_cascade_the_rest_black() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let (px, labels) = preview(&gpu, &scene, &settings(true));
    assert_eq!(labels, ["cascade 0", "cascade 1", "cascade 2"]);
    let img = image::RgbaImage::from_raw(TILE * MAX_CELLS, TILE, px.clone()).expect("rgba8");
    img.save(common::out_dir().join("shadow_preview_cascades.png")).expect("save");
    for t in 0..3 {
        let g = geometry(&px, t);
        let span = g.iter().map(|p| p.2).max().unwrap_or(0) - g.iter().map(|p| p.2).min().unwrap_or(0);
        println!("cascade {t}: {} geometry pixels, grey span {span}", g.len());
        assert!(g.len() >= MIN_GEOMETRY, "cascade {t}: {} geometry pixels", g.len());
        assert!(span >= MIN_GREY_SPAN, "cascade {t}: grey span {span}");
    }
    for t in 3..MAX_CELLS {
        assert!(black(&px, t), "tile {t} has no cell: black");
    }
    common::assert_clean(&gpu);
}

/// The sun's single map: its tile shows the atlas's texels (the xray draws the same atlas).
#[test]
fn sun_map_tile_shows_the_atlas() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let s = settings(false);
    let (px, labels) = preview(&gpu, &scene, &s);
    assert_eq!(labels, ["sun map"]);
    assert!(black(&px, 1));
    // The xray of the atlas (one cell) at the tile's size: grey = depth (sRGB-encoded: monotone).
    let xs = RenderSettings { view: View::Xray(DebugChannel::ShadowMap), ..s.clone() };
    let mut hl = Headless::new(&gpu, TILE, TILE).expect("headless");
    hl.renderer.set_scene(&scene, &xs).expect("scene");
    let xray = hl.render(&scene, &xs, 1).expect("xray");
    let g = geometry(&px, 0);
    assert!(g.len() >= MIN_GEOMETRY, "{} geometry pixels", g.len());
    let grey: Vec<f64> = g.iter().map(|p| p.2 as f64).collect();
    let depth: Vec<f64> = g.iter().map(|&(x, y, _)| xray.get_pixel(x, y)[0] as f64).collect();
    let rho = rank_correlation(&grey, &depth);
    println!("sun map: {} geometry pixels, rank correlation with the xray depth {rho:.4}", g.len());
    assert!(rho <= MAX_CORRELATION, "the tile's grey follows the atlas's depth: {rho}");
    // Pixels the tile shows as empty (the blue clear colour) are empty (depth 1: white) in the xray.
    let empty: Vec<(u32, u32)> = (0..TILE).flat_map(|y| (0..TILE).map(move |x| (x, y))).filter(|&(x, y)| { let [r, _, b, _] = pixel(&px, 0, x, y); b > r }).collect();
    let white = empty.iter().filter(|&&(x, y)| xray.get_pixel(x, y)[0] == 255).count();
    println!("sun map: {} empty pixels, {white} of them white in the xray", empty.len());
    assert!(empty.is_empty() || white * 100 >= empty.len() * 95, "{white} of {} empty pixels", empty.len());
    common::assert_clean(&gpu);
}

#[test]
fn follows_the_light_and_is_added_only_when_asked() {
    let Some(gpu) = common::gpu() else { return };
    let mut scene = demo_scene();
    let s = settings(false);
    let (before, _) = preview(&gpu, &scene, &s);
    for l in &mut scene.lights {
        if let LightKind::Directional { direction } = &mut l.kind {
            *direction = glam::Vec3::new(-direction.x, direction.y, direction.z * 0.5).normalize();
        }
    }
    let (after, _) = preview(&gpu, &scene, &s);
    let changed = (0..TILE).flat_map(|y| (0..TILE).map(move |x| (x, y))).filter(|&(x, y)| pixel(&before, 0, x, y) != pixel(&after, 0, x, y)).count();
    println!("moving the sun changed {changed} of {} preview pixels", TILE * TILE);
    assert!(changed * 10 >= (TILE * TILE) as usize, "the preview follows the map: {changed} pixels changed");
    // Closed tool: no preview passes.
    let (_, passes) = common::render_with_passes(&gpu, &scene, &s, SIZE);
    assert!(!passes.iter().any(|p| matches!(p, PassId::ShadowPreview | PassId::ShadowPreviewRange)), "{passes:?}");
    common::assert_clean(&gpu);
}
