//! `voxen bench lod`: the meshed terrain's chunk LOD, accuracy against cost. For 1..=`--lod`
//! levels reaching `--view-distance` voxels, the terrain is rendered from one eye in four
//! directions and compared with the same terrain at full resolution out to that distance
//! (`quality::terrain_lod`): FLIP, eye-distance error and silhouette mismatch over the pixels
//! nearer than the view distance, beside the chunks, quads and frame time of each.
#![deny(unsafe_code)]
use crate::quality::terrain_lod::{measure, views, LodErrorRow};
use crate::scene::TerrainSource;
use crate::settings::RenderSettings;
use crate::vk::Gpu;
use glam::DVec3;

/// The largest view distance the full-resolution reference is built for (a window of
/// 2 x 1024 / 32 + 2 = 66 x 66 columns of chunks).
pub const MAX_VIEW_DISTANCE: u32 = 1024;

pub fn run(size: (u32, u32), levels: Option<u32>, view_distance: Option<u32>, json: Option<&std::path::Path>, validate: bool) -> anyhow::Result<()> {
    let levels = levels.unwrap_or(super::terrain_args::DEFAULT_LOD_LEVELS);
    let max = crate::render::terrain_lod::MAX_LEVELS;
    if !(1..=max).contains(&levels) {
        return super::exit::bad_input(format!("--lod {levels}: bench lod measures 1..={max} levels"));
    }
    let vd = view_distance.unwrap_or(512);
    if !(64..=MAX_VIEW_DISTANCE).contains(&vd) {
        return super::exit::bad_input(format!("--view-distance {vd}: bench lod builds a full-resolution reference out to it, 64..={MAX_VIEW_DISTANCE} voxels"));
    }
    let gpu = Gpu::headless(validate)?;
    // The fly-through's terrain and eye (`terrain_scene`), the uploads unthrottled (not measured).
    let base = TerrainSource { budget_bytes: 8 << 20, ..TerrainSource::default() };
    let eye = DVec3::new(0.0, base.params.base_height * base.voxel_size + 14.0, 0.0);
    let cameras = views(eye, 4, 0.55);
    let settings = RenderSettings::default();
    let mut rows = Vec::new();
    for l in 1..=levels {
        rows.push(measure(&gpu, &base, l, vd, &cameras, size, &settings)?);
    }
    match json {
        Some(p) if p.as_os_str() == "-" => println!("{}", serde_json::to_string_pretty(&rows)?),
        Some(p) => {
            print_table(&gpu, &rows, size);
            std::fs::write(p, serde_json::to_string_pretty(&rows)?)?;
            println!("wrote {}", p.display());
        }
        None => print_table(&gpu, &rows, size),
    }
    Ok(())
}

fn print_table(gpu: &Gpu, rows: &[LodErrorRow], (w, h): (u32, u32)) {
    println!("device: {}; {w}x{h}, 4 views, shadows off; error against the full-resolution terrain out to the view distance", gpu.device().name());
    println!(
        "{:>6} {:>6} {:>7} {:>9} {:>8} {:>9} {:>8} {:>8} {:>9} {:>7} {:>7} {:>7} {:>8} {:>8} {:>8}",
        "levels", "dist", "chunks", "quads", "ms", "ref chnk", "ref quads", "ref ms", "pixels", "beyond", "FLIP", "p95", "max", "depth%", "silh%"
    );
    for r in rows {
        println!(
            "{:>6} {:>6} {:>7} {:>9} {:>8.1} {:>9} {:>8} {:>8.1} {:>9} {:>7} {:>7.4} {:>7.4} {:>8.4} {:>8.2} {:>8.2}",
            r.levels,
            r.view_distance,
            r.chunks,
            r.quads,
            r.frame_ms,
            r.reference_chunks,
            r.reference_quads,
            r.reference_frame_ms,
            r.pixels,
            r.pixels_beyond_window,
            r.flip.mean,
            r.flip.p95,
            r.flip.max,
            r.depth_rel_mean * 100.0,
            r.coverage_mismatch * 100.0
        );
        let bands: Vec<String> = r.bands.iter().map(|(to, n, f)| format!("<= {to:.0} m: {f:.4} ({n} px)")).collect();
        println!("       mean FLIP by distance: {}", bands.join(", "));
    }
}
