//! Transfer functions of scalar volumes (CPU side, no Vulkan): control points (colour points
//! and opacity points, each piecewise linear over a value range) → a float RGBA lookup table
//! ([`table`]), the built-in colour maps ([`colormap`]), the JSON file format ([`file`]), the
//! CT-style window / level ([`Window`]) and the pre-integrated 2D table ([`preintegrate`]).
//!
//! Values: the volume's scalars are normalised to 0..1 on load (`SceneVolume`); a transfer
//! function's `range` and point values are in those units. The table covers the TF's domain
//! `u` in 0..1, which the window maps onto data values (`u = (x - lo) / (hi - lo)`).
#![deny(unsafe_code)]
pub mod colormap;
pub mod file;
pub mod preintegrate;
pub mod table;

pub use colormap::Colormap;
pub use file::load_transfer_function;
pub use table::{TfTable, TF_TABLE_SIZE};

/// One colour control point: a value and a linear RGB colour (may exceed 1: HDR emission).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorPoint {
    pub value: f32,
    pub rgb: [f32; 3],
}

/// One opacity control point: a value and an opacity per voxel of travel (0..1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpacityPoint {
    pub value: f32,
    pub opacity: f32,
}

/// A transfer function: colour and opacity, each piecewise linear between its points (sorted by
/// value; constant beyond the first and last), over `range` (the data values mapped to the
/// table's ends unless a window overrides it).
#[derive(Clone, Debug, PartialEq)]
pub struct TransferFunction {
    pub range: (f32, f32),
    pub colors: Vec<ColorPoint>,
    pub opacity: Vec<OpacityPoint>,
}

/// CT-style window: the data values `level - width / 2 ..= level + width / 2` span the transfer
/// function (below: its first entry, above: its last). Normalised data units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Window {
    pub width: f32,
    pub level: f32,
}

impl Window {
    /// The window of the data values `lo..hi`.
    pub fn from_range(lo: f32, hi: f32) -> Self {
        Window { width: hi - lo, level: 0.5 * (lo + hi) }
    }

    /// (lo, hi), with a width of at least 1e-6 so the mapping never divides by zero.
    pub fn bounds(self) -> (f32, f32) {
        let w = self.width.abs().max(1e-6);
        (self.level - 0.5 * w, self.level + 0.5 * w)
    }

    /// The TF coordinate (0..1) of data value `x`.
    pub fn to_tf(self, x: f32) -> f32 {
        let (lo, hi) = self.bounds();
        ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
    }
}

/// sRGB-encoded component (0..1) to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl TransferFunction {
    /// The two-colour ramp of the legacy presets (`settings::TfPreset` Hot / Grayscale /
    /// Cool): colour `lo` .. `hi` and opacity 0 .. 1 between the values `start` and `end`.
    pub fn ramp(lo: [f32; 3], hi: [f32; 3], start: f32, end: f32) -> Self {
        let end = end.max(start + 1e-4);
        TransferFunction {
            range: (0.0, 1.0),
            colors: vec![ColorPoint { value: start, rgb: lo }, ColorPoint { value: end, rgb: hi }],
            opacity: vec![OpacityPoint { value: start, opacity: 0.0 }, OpacityPoint { value: end, opacity: 1.0 }],
        }
    }

    /// A colour map over the whole range 0..1 with the opacity ramp 0 .. 1 between `start` and
    /// `end` (the settings' ramp).
    pub fn colormap(map: Colormap, start: f32, end: f32) -> Self {
        let end = end.max(start + 1e-4);
        TransferFunction {
            range: (0.0, 1.0),
            colors: map.color_points(0.0, 1.0),
            opacity: vec![OpacityPoint { value: start, opacity: 0.0 }, OpacityPoint { value: end, opacity: 1.0 }],
        }
    }

    /// The window of the function's `range`.
    pub fn window(&self) -> Window {
        Window::from_range(self.range.0, self.range.1)
    }

    /// Linear RGB and opacity at data value `x` (direct evaluation of the control points; the
    /// table is its sampling).
    pub fn eval(&self, x: f32) -> [f32; 4] {
        let rgb = piecewise(&self.colors, x, |p| p.value, |p| p.rgb.to_vec(), 3);
        let a = piecewise(&self.opacity, x, |p| p.value, |p| vec![p.opacity], 1);
        [rgb[0], rgb[1], rgb[2], a[0]]
    }
}

/// Piecewise-linear interpolation of points sorted by `key` (constant beyond the ends; zeros
/// without points).
fn piecewise<P>(points: &[P], x: f32, key: impl Fn(&P) -> f32, val: impl Fn(&P) -> Vec<f32>, n: usize) -> Vec<f32> {
    let (Some(first), Some(last)) = (points.first(), points.last()) else { return vec![0.0; n] };
    if x <= key(first) {
        return val(first);
    }
    if x >= key(last) {
        return val(last);
    }
    let i = points.partition_point(|p| key(p) <= x).clamp(1, points.len() - 1);
    let (a, b) = (&points[i - 1], &points[i]);
    let (ka, kb) = (key(a), key(b));
    let s = if kb > ka { (x - ka) / (kb - ka) } else { 1.0 };
    val(a).iter().zip(val(b)).map(|(&p, q)| p + (q - p) * s).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_maps_level_and_width() {
        let w = Window { width: 0.4, level: 0.5 };
        assert_eq!(w.bounds(), (0.3, 0.7));
        assert!((w.to_tf(0.5) - 0.5).abs() < 1e-6 && w.to_tf(0.0) == 0.0 && w.to_tf(1.0) == 1.0);
        assert!((w.to_tf(0.4) - 0.25).abs() < 1e-6);
        let z = Window { width: 0.0, level: 0.2 };
        assert!(z.to_tf(0.2 + 1e-3) == 1.0 && z.to_tf(0.2 - 1e-3) == 0.0, "a zero width is a step, not NaN");
        assert_eq!(Window::from_range(0.1, 0.3).bounds().1, 0.3);
    }

    #[test]
    fn eval_is_piecewise_linear_and_clamped() {
        let tf = TransferFunction::ramp([1.0, 0.0, 0.0], [0.0, 0.0, 2.0], 0.2, 0.6);
        assert_eq!(tf.eval(0.0), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(tf.eval(1.0), [0.0, 0.0, 2.0, 1.0]);
        let m = tf.eval(0.4);
        assert!((m[0] - 0.5).abs() < 1e-6 && (m[2] - 1.0).abs() < 1e-6 && (m[3] - 0.5).abs() < 1e-6, "{m:?}");
        let empty = TransferFunction { range: (0.0, 1.0), colors: vec![], opacity: vec![] };
        assert_eq!(empty.eval(0.5), [0.0; 4]);
    }
}
