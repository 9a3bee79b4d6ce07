//! What the meshed terrain's chunk LOD costs in accuracy: the terrain rendered with LOD rings
//! against the same terrain at full resolution out to the same distance (a level-0 window wide
//! enough to hold the view distance), from the same eye, in several directions. The error is
//! FLIP (mean / p95 / max) over the pixels where either image shows terrain nearer than the
//! view distance, the relative eye-distance error where both do, and the fraction where only
//! one does (silhouettes). Shadows are off: the static map fits the scene bounds, which differ
//! between the two windows, so it would measure the map's resolution, not the LOD.
#![deny(unsafe_code)]
use super::first_hit::eye_distance;
use super::metrics::{flip_errors, stats_of, to_rgb, FlipStats};
use crate::render::headless::Headless;
use crate::scene::{Camera, Scene, TerrainSource};
use crate::settings::RenderSettings;
use crate::vk::Gpu;
use glam::{DVec3, Vec2};

/// One LOD setting against the full-resolution reference.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct LodErrorRow {
    pub levels: u32,
    pub view_distance: u32,
    /// Chunks drawn and their quads, with LOD and in the reference.
    pub chunks: usize,
    pub quads: u64,
    pub reference_chunks: usize,
    pub reference_quads: u64,
    /// Wall ms per frame (median over the views), with LOD and in the reference.
    pub frame_ms: f64,
    pub reference_frame_ms: f64,
    /// Pixels counted (terrain nearer than the view distance in either image) and, of them,
    /// those beyond the window (where coarse chunks are drawn).
    pub pixels: usize,
    pub pixels_beyond_window: usize,
    pub flip: FlipStats,
    /// Relative eye-distance error where both hit: mean and p95.
    pub depth_rel_mean: f32,
    pub depth_rel_p95: f32,
    /// Counted pixels where exactly one image shows terrain.
    pub coverage_mismatch: f32,
    /// Mean FLIP by distance: (out to metres, pixels, mean FLIP); the first band is the window
    /// (full resolution in both), each next one out to twice the distance.
    pub bands: Vec<(f32, usize, f32)>,
}

/// The views: from `eye`, `n` directions around the vertical, `pitch` radians down.
pub fn views(eye: DVec3, n: u32, pitch: f64) -> Vec<Camera> {
    (0..n)
        .map(|k| {
            let yaw = k as f64 / n as f64 * std::f64::consts::TAU;
            let dir = DVec3::new(yaw.sin() * pitch.cos(), -pitch.sin(), -yaw.cos() * pitch.cos());
            Camera::look_at(format!("view{k}"), eye, eye + dir, 60f32.to_radians())
        })
        .collect()
}

/// A terrain rendered from every camera: the images, the depths, the chunks drawn and their
/// quads, and the median wall ms of a frame.
struct Rendered {
    images: Vec<image::RgbaImage>,
    depths: Vec<Vec<f32>>,
    chunks: usize,
    quads: u64,
    frame_ms: f64,
}

fn render(gpu: &Gpu, t: &TerrainSource, cameras: &[Camera], (w, h): (u32, u32), s: &RenderSettings) -> anyhow::Result<Rendered> {
    let scene_for = |c: &Camera| {
        let mut scene = Scene::new("terrain-lod");
        scene.cameras.push(c.clone());
        scene.terrain = Some(t.clone());
        scene.add_default_lighting_and_camera();
        scene
    };
    let mut hl = Headless::new(gpu, w, h)?;
    let first = scene_for(&cameras[0]);
    hl.renderer.set_scene(&first, s)?;
    let mut frames = 0;
    while !hl.renderer.terrain_mesh().is_some_and(|m| m.complete()) {
        hl.render(&first, s, 1)?;
        frames += 1;
        anyhow::ensure!(frames < 20_000, "the terrain did not finish streaming");
    }
    let m = hl.renderer.terrain_mesh().ok_or_else(|| anyhow::anyhow!("no meshed terrain"))?;
    anyhow::ensure!(m.stats.chunks_dropped == 0, "{} chunks did not fit the quad buffer", m.stats.chunks_dropped);
    let table = m.read_back_table(hl.renderer.gpu())?;
    let drawn: Vec<_> = table.iter().filter(|e| e.min[3] != 0).collect();
    let (chunks, quads) = (drawn.len(), drawn.iter().map(|e| e.counts[1..7].iter().map(|&c| c as u64).sum::<u64>()).sum());
    let (mut images, mut depths, mut ms) = (Vec::new(), Vec::new(), Vec::new());
    for c in cameras {
        let scene = scene_for(c);
        let (img, depth) = hl.render_with_depth(&scene, s, 2)?;
        let t0 = std::time::Instant::now();
        hl.render(&scene, s, 3)?;
        ms.push(t0.elapsed().as_secs_f64() * 1e3 / 3.0);
        images.push(img);
        depths.push(depth);
    }
    hl.finish()?;
    ms.sort_by(f64::total_cmp);
    Ok(Rendered { images, depths, chunks, quads, frame_ms: ms[ms.len() / 2] })
}

/// `base` with `levels` LOD levels reaching `view_distance` voxels, against `base` without LOD
/// in a window wide enough for that distance, from every camera (all at one eye, so neither
/// window moves between views), at `size` with `settings` (shadows forced off).
pub fn measure(gpu: &Gpu, base: &TerrainSource, levels: u32, view_distance: u32, cameras: &[Camera], size: (u32, u32), settings: &RenderSettings) -> anyhow::Result<LodErrorRow> {
    anyhow::ensure!(!cameras.is_empty() && levels > 0, "LOD error: at least one view and one level");
    let mut s = *settings;
    s.shadow.enabled = false;
    let mut lod = base.clone();
    lod.meshed = true;
    lod.lod.levels = levels;
    lod.lod.view_distance = view_distance;
    let cs = base.chunk_size();
    let n = 2 * view_distance.div_ceil(cs) + 2;
    let reference = TerrainSource { meshed: true, window: [n, base.window[1], n], lod: crate::scene::terrain_source::TerrainLod { levels: 0, ..lod.lod }, ..base.clone() };
    let a = render(gpu, &lod, cameras, size, &s)?;
    let r = render(gpu, &reference, cameras, size, &s)?;
    let radius = view_distance as f32 * base.voxel_size as f32;
    let half_window = (base.window[0].min(base.window[2]) * cs) as f32 * 0.5 * base.voxel_size as f32;
    let (w, h) = size;
    let aspect = w as f32 / h as f32;
    let (mut errors, mut rel) = (Vec::new(), Vec::new());
    let (mut pixels, mut beyond, mut one_sided) = (0usize, 0usize, 0usize);
    // (out to metres, pixels, FLIP sum) per distance band
    let nbands = ((radius / half_window).log2().ceil().max(0.0) as usize + 1).min(16);
    let mut bands: Vec<(f32, usize, f64)> = (0..nbands).map(|b| (half_window * (1u32 << b) as f32, 0, 0.0)).collect();
    if let Some(last) = bands.last_mut() {
        last.0 = radius;
    }
    for (k, c) in cameras.iter().enumerate() {
        let inv = c.view_proj_relative(aspect).inverse();
        let flip = flip_errors(&to_rgb(&r.images[k]), &to_rgb(&a.images[k]));
        for (i, &fe) in flip.iter().enumerate() {
            let uv = Vec2::new(((i % w as usize) as f32 + 0.5) / w as f32, ((i / w as usize) as f32 + 0.5) / h as f32);
            let dr = eye_distance(&inv, uv, r.depths[k][i]);
            let dl = eye_distance(&inv, uv, a.depths[k][i]);
            let nearest = dr.unwrap_or(f32::INFINITY).min(dl.unwrap_or(f32::INFINITY));
            if nearest > radius {
                continue;
            }
            pixels += 1;
            beyond += (nearest > half_window) as usize;
            errors.push(fe);
            // band 0: inside the window; band b: out to 2^b half windows
            let band = if nearest <= half_window { 0 } else { ((nearest / half_window).log2().ceil() as usize).min(bands.len() - 1) };
            bands[band].1 += 1;
            bands[band].2 += fe as f64;
            match (dr, dl) {
                (Some(x), Some(y)) => rel.push((x - y).abs() / x.max(1e-6)),
                _ => one_sided += 1,
            }
        }
    }
    let depth = stats_of(&rel);
    Ok(LodErrorRow {
        levels,
        view_distance,
        chunks: a.chunks,
        quads: a.quads,
        reference_chunks: r.chunks,
        reference_quads: r.quads,
        frame_ms: a.frame_ms,
        reference_frame_ms: r.frame_ms,
        pixels,
        pixels_beyond_window: beyond,
        flip: stats_of(&errors),
        depth_rel_mean: depth.mean,
        depth_rel_p95: depth.p95,
        coverage_mismatch: if pixels == 0 { 0.0 } else { one_sided as f32 / pixels as f32 },
        bands: bands.into_iter().map(|(to, n, sum)| (to, n, if n == 0 { 0.0 } else { (sum / n as f64) as f32 })).collect(),
    })
}
