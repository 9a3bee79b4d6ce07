//! Golden-image comparison with NVIDIA FLIP (nv-flip).
//!
//! References live in `tests/golden/<name>.png` (RGB8, sRGB). `VOXEN_BLESS=1` writes/overwrites
//! the reference instead of comparing. On failure (or a missing reference) the render is written
//! to `target/test-out/<name>.actual.png` and, when a reference exists, the FLIP error map
//! (magma LUT) to `target/test-out/<name>.diff.png`.
#![allow(dead_code)]
use std::path::PathBuf;

use image::{RgbImage, RgbaImage};

/// FLIP statistics of one comparison (error values are in [0, 1]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlipStats {
    pub mean: f32,
    /// Weighted median.
    pub median: f32,
    /// 99th (unweighted) percentile of the per-pixel error.
    pub p99: f32,
    pub max: f32,
}

impl std::fmt::Display for FlipStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FLIP mean {:.4}, median {:.4}, p99 {:.4}, max {:.4}", self.mean, self.median, self.p99, self.max)
    }
}

pub fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

pub fn reference_path(name: &str) -> PathBuf {
    golden_dir().join(format!("{name}.png"))
}

pub fn blessing() -> bool {
    std::env::var("VOXEN_BLESS").map(|v| v == "1").unwrap_or(false)
}

pub fn to_rgb(img: &RgbaImage) -> RgbImage {
    image::DynamicImage::ImageRgba8(img.clone()).into_rgb8()
}

/// FLIP of `test` against `reference` (same size): statistics and the error map as a magma image.
pub fn flip(reference: &RgbImage, test: &RgbImage) -> (FlipStats, RgbImage) {
    assert_eq!(reference.dimensions(), test.dimensions(), "FLIP needs equal sizes");
    let (w, h) = reference.dimensions();
    let r = nv_flip::FlipImageRgb8::with_data(w, h, reference.as_raw());
    let t = nv_flip::FlipImageRgb8::with_data(w, h, test.as_raw());
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&err);
    let stats = FlipStats {
        mean: pool.mean(),
        median: pool.get_percentile(0.5, true),
        p99: pool.get_percentile(0.99, false),
        max: pool.max_value(),
    };
    let vis = err.apply_color_lut(&nv_flip::magma_lut());
    let map = RgbImage::from_raw(vis.width(), vis.height(), vis.to_vec()).expect("flip map size");
    (stats, map)
}

/// Mean FLIP between two renders (no reference file), writing both and the error map to
/// `target/test-out/<name>.{a,b,diff}.png` for inspection.
pub fn flip_pair(name: &str, a: &RgbaImage, b: &RgbaImage) -> FlipStats {
    let (a, b) = (to_rgb(a), to_rgb(b));
    let (stats, map) = flip(&a, &b);
    let out = super::out_dir();
    let _ = a.save(out.join(format!("{name}.a.png")));
    let _ = b.save(out.join(format!("{name}.b.png")));
    let _ = map.save(out.join(format!("{name}.diff.png")));
    stats
}

/// Compares `img` with `tests/golden/<name>.png` (mean FLIP ≤ `max_mean`). With VOXEN_BLESS=1
/// writes the reference instead (printing the FLIP against the previous one, if any).
/// Returns the statistics, or an error message naming the files written.
pub fn check(name: &str, img: &RgbaImage, max_mean: f32) -> Result<FlipStats, String> {
    let actual = to_rgb(img);
    let reference = reference_path(name);
    let out = super::out_dir();
    let actual_path = out.join(format!("{name}.actual.png"));
    let diff_path = out.join(format!("{name}.diff.png"));
    let old = image::open(&reference).ok().map(|i| i.into_rgb8());
    if blessing() {
        let _ = std::fs::create_dir_all(golden_dir());
        actual.save(&reference).map_err(|e| format!("{name}: cannot write {}: {e}", reference.display()))?;
        let stats = match old.filter(|o| o.dimensions() == actual.dimensions()) {
            Some(o) => {
                let (s, _) = flip(&o, &actual);
                eprintln!("golden {name}: blessed {} (vs previous reference: {s})", reference.display());
                s
            }
            None => {
                eprintln!("golden {name}: blessed new reference {}", reference.display());
                FlipStats { mean: 0.0, median: 0.0, p99: 0.0, max: 0.0 }
            }
        };
        return Ok(stats);
    }
    let Some(old) = old else {
        let _ = actual.save(&actual_path);
        return Err(format!(
            "{name}: no reference image {} (render written to {}); create it with `VOXEN_BLESS=1 cargo test --test <this test>` and look at it before committing",
            reference.display(),
            actual_path.display()
        ));
    };
    if old.dimensions() != actual.dimensions() {
        let _ = actual.save(&actual_path);
        return Err(format!(
            "{name}: size {:?} differs from the reference's {:?} ({}); re-bless with VOXEN_BLESS=1",
            actual.dimensions(),
            old.dimensions(),
            reference.display()
        ));
    }
    let (stats, map) = flip(&old, &actual);
    eprintln!("golden {name}: {stats} (threshold mean {max_mean})");
    if stats.mean.is_nan() || stats.mean > max_mean {
        let _ = actual.save(&actual_path);
        let _ = map.save(&diff_path);
        return Err(format!(
            "{name}: {stats} exceeds mean {max_mean}; actual {}, FLIP map {}, reference {}",
            actual_path.display(),
            diff_path.display(),
            reference.display()
        ));
    }
    Ok(stats)
}

/// `check` that panics on failure.
pub fn assert_golden(name: &str, img: &RgbaImage, max_mean: f32) -> FlipStats {
    check(name, img, max_mean).unwrap_or_else(|e| panic!("{e}"))
}

/// Panics listing every failure (so a loop over many images reports all of them at once).
pub fn assert_all(results: &[Result<FlipStats, String>]) {
    let failures: Vec<&String> = results.iter().filter_map(|r| r.as_ref().err()).collect();
    assert!(failures.is_empty(), "{} golden image(s) failed:\n{}", failures.len(), failures.iter().map(|s| s.as_str()).collect::<Vec<_>>().join("\n"));
}
