//! Golden-image comparison with NVIDIA FLIP (nv-flip).
//!
//! References live in `tests/golden/<name>.png` (RGB8, sRGB). A check passes when the FLIP
//! error against the reference stays within a [`Tolerance`] on the mean, the 99th percentile
//! *and* the maximum, so a small feature (a sun disc, a spot shadow) that vanishes fails even
//! when the mean hardly moves. On failure (or a missing reference) the render is written to
//! `target/test-out/<name>.actual.png` and, when a reference exists, the FLIP error map (magma
//! LUT) to `target/test-out/<name>.diff.png`.
//!
//! `VOXEN_BLESS=1` never overwrites a reference: it writes the render to
//! `target/test-out/proposed/<name>.png` and a side-by-side `<name>.review.png` (reference |
//! proposed | FLIP map) to look at; `scripts/accept-goldens.sh` copies the proposed images into
//! `tests/golden/` once reviewed. Blessing is refused when `CI` is set.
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
    /// Fraction of pixels whose error exceeds [`VISIBLE`] (a difference one notices).
    pub visible: f32,
}

/// Per-pixel FLIP error above which a difference counts as visible in [`FlipStats::visible`].
pub const VISIBLE: f32 = 0.1;

impl std::fmt::Display for FlipStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "FLIP mean {:.4}, median {:.4}, p99 {:.4}, max {:.4}, {:.2}% of pixels > {VISIBLE}",
            self.mean,
            self.median,
            self.p99,
            self.max,
            self.visible * 100.0
        )
    }
}

/// How far a render may be from its reference (FLIP, per statistic).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    pub mean: f32,
    pub p99: f32,
    pub max: f32,
}

/// Default p99 bound: lavapipe renders the references bit-exactly on the CI's Mesa; the
/// headroom covers small rasterisation / filtering differences of other Mesa versions on a
/// few edge pixels, far below a missing feature's error.
pub const DEFAULT_P99: f32 = 0.15;
/// Default max bound: a vanished sun disc or spot shadow gives per-pixel FLIP errors of 0.6+.
pub const DEFAULT_MAX: f32 = 0.5;

impl Tolerance {
    /// `mean` with the default p99 and max bounds.
    pub const fn mean(mean: f32) -> Self {
        Tolerance { mean, p99: DEFAULT_P99, max: DEFAULT_MAX }
    }
    pub fn exceeded_by(&self, s: &FlipStats) -> bool {
        s.mean.is_nan() || s.mean > self.mean || s.p99 > self.p99 || s.max > self.max
    }
}

impl std::fmt::Display for Tolerance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "mean {}, p99 {}, max {}", self.mean, self.p99, self.max)
    }
}

pub fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

pub fn reference_path(name: &str) -> PathBuf {
    golden_dir().join(format!("{name}.png"))
}

/// Whether `VOXEN_BLESS=1` asks for proposed references. Panics when `CI` is set as well:
/// references are never (re)made on CI.
pub fn blessing() -> bool {
    let bless = std::env::var("VOXEN_BLESS").map(|v| v == "1").unwrap_or(false);
    assert!(!(bless && std::env::var_os("CI").is_some()), "VOXEN_BLESS is refused when CI is set: bless locally, look at the proposed images, commit them");
    bless
}

/// Where blessing puts proposed references and their review images.
pub fn proposed_dir() -> PathBuf {
    super::out_dir().join("proposed")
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
    let values = err.to_vec();
    let visible = values.iter().filter(|&&v| v > VISIBLE).count() as f32 / values.len().max(1) as f32;
    let stats = FlipStats {
        mean: pool.mean(),
        median: pool.get_percentile(0.5, true),
        p99: pool.get_percentile(0.99, false),
        max: pool.max_value(),
        visible,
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

/// Images side by side on one row (for review), heights padded with black.
fn side_by_side(images: &[&RgbImage]) -> RgbImage {
    let w: u32 = images.iter().map(|i| i.width()).sum::<u32>() + 4 * (images.len() as u32).saturating_sub(1);
    let h = images.iter().map(|i| i.height()).max().unwrap_or(1);
    let mut out = RgbImage::new(w, h);
    let mut x0 = 0;
    for img in images {
        image::imageops::replace(&mut out, *img, x0 as i64, 0);
        x0 += img.width() + 4;
    }
    out
}

/// Writes a proposed reference and its review image (reference | proposed | FLIP map).
fn propose(name: &str, actual: &RgbImage, old: Option<&RgbImage>) -> Result<FlipStats, String> {
    let dir = proposed_dir();
    let _ = std::fs::create_dir_all(&dir);
    let proposed = dir.join(format!("{name}.png"));
    let review = dir.join(format!("{name}.review.png"));
    actual.save(&proposed).map_err(|e| format!("{name}: cannot write {}: {e}", proposed.display()))?;
    let stats = match old.filter(|o| o.dimensions() == actual.dimensions()) {
        Some(o) => {
            let (s, map) = flip(o, actual);
            let _ = side_by_side(&[o, actual, &map]).save(&review);
            s
        }
        None => {
            let _ = actual.save(&review);
            FlipStats { mean: f32::NAN, median: f32::NAN, p99: f32::NAN, max: f32::NAN, visible: f32::NAN }
        }
    };
    eprintln!(
        "golden {name}: PROPOSED {} (vs the current reference: {stats}); review {} then run scripts/accept-goldens.sh",
        proposed.display(),
        review.display()
    );
    Ok(stats)
}

/// Compares `img` with `tests/golden/<name>.png` within `tol` (mean, p99 and max FLIP). With
/// VOXEN_BLESS=1 writes a proposed reference instead (see the module docs).
/// Returns the statistics, or an error message naming the files written.
pub fn check_with(name: &str, img: &RgbaImage, tol: Tolerance) -> Result<FlipStats, String> {
    let actual = to_rgb(img);
    let reference = reference_path(name);
    let out = super::out_dir();
    let actual_path = out.join(format!("{name}.actual.png"));
    let diff_path = out.join(format!("{name}.diff.png"));
    let old = image::open(&reference).ok().map(|i| i.into_rgb8());
    if blessing() {
        return propose(name, &actual, old.as_ref());
    }
    let Some(old) = old else {
        let _ = actual.save(&actual_path);
        return Err(format!(
            "{name}: no reference image {} (render written to {}); propose one with `VOXEN_BLESS=1 cargo test --test <this test>`, look at it, then scripts/accept-goldens.sh",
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
    eprintln!("golden {name}: {stats} (tolerance {tol})");
    if tol.exceeded_by(&stats) {
        let _ = actual.save(&actual_path);
        let _ = map.save(&diff_path);
        return Err(format!(
            "{name}: {stats} exceeds the tolerance ({tol}); actual {}, FLIP map {}, reference {}",
            actual_path.display(),
            diff_path.display(),
            reference.display()
        ));
    }
    Ok(stats)
}

/// [`check_with`] with `max_mean` and the default p99 / max bounds.
pub fn check(name: &str, img: &RgbaImage, max_mean: f32) -> Result<FlipStats, String> {
    check_with(name, img, Tolerance::mean(max_mean))
}

/// The effect a golden is meant to show is in it: FLIP between the render with the effect
/// (`on`) and without it (`off`) marks at least `min_visible` of the pixels as visibly
/// different (FLIP > [`VISIBLE`]). Panics naming the effect otherwise; returns the statistics.
pub fn assert_effect_visible(name: &str, on: &RgbaImage, off: &RgbaImage, min_visible: f32) -> FlipStats {
    let s = flip_pair(&format!("{name}.effect"), off, on);
    eprintln!("golden {name}: effect on vs off: {s} (needs >= {:.2}% visible)", min_visible * 100.0);
    assert!(
        s.visible >= min_visible,
        "{name}: the effect is not visible enough: {:.3}% of pixels differ from the effect-off render, at least {:.3}% expected ({s})",
        s.visible * 100.0,
        min_visible * 100.0
    );
    s
}

/// [`assert_effect_visible`], then the golden check of `on`.
pub fn check_effect(name: &str, on: &RgbaImage, off: &RgbaImage, min_visible: f32, max_mean: f32) -> Result<FlipStats, String> {
    assert_effect_visible(name, on, off, min_visible);
    check(name, on, max_mean)
}

/// Two renders are identical pixel for pixel (e.g. an xray view that falls back to the final
/// image when its intermediate does not exist).
pub fn assert_identical(what: &str, a: &RgbaImage, b: &RgbaImage) {
    assert_eq!(a.dimensions(), b.dimensions(), "{what}: sizes differ");
    let differ = a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count();
    if differ > 0 {
        let _ = flip_pair(what, a, b);
    }
    assert_eq!(differ, 0, "{what}: {differ} pixels differ (written to target/test-out/{what}.{{a,b,diff}}.png)");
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
