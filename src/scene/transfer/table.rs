//! The transfer function as a lookup table: `TF_TABLE_SIZE` linear-RGB + opacity entries over
//! the TF coordinate u = 0..1 (entry i at u = i / (N - 1)), uploaded as an N x 1 RGBA16F
//! texture sampled with linear filtering at `(u (N - 1) + 0.5) / N`.
#![deny(unsafe_code)]
use super::{TransferFunction, Window};

/// Entries of the 1D table.
pub const TF_TABLE_SIZE: usize = 256;

#[derive(Clone, Debug, PartialEq)]
pub struct TfTable {
    /// Linear RGB (HDR allowed) and opacity per voxel of travel (0..1), u = i / (len - 1).
    pub entries: Vec<[f32; 4]>,
}

impl TfTable {
    /// Samples `tf` over its `range` (u = 0 at range.0, 1 at range.1).
    pub fn from_tf(tf: &TransferFunction) -> Self {
        Self::from_tf_sized(tf, TF_TABLE_SIZE)
    }

    pub fn from_tf_sized(tf: &TransferFunction, n: usize) -> Self {
        let n = n.max(2);
        let (lo, hi) = tf.range;
        let entries = (0..n)
            .map(|i| {
                let u = i as f32 / (n - 1) as f32;
                let mut e = tf.eval(lo + u * (hi - lo));
                e[3] = e[3].clamp(0.0, 1.0);
                e.map(|c| if c.is_finite() { c } else { 0.0 })
            })
            .collect();
        TfTable { entries }
    }

    /// Linear interpolation of the table at TF coordinate `u` (clamped to 0..1), as the GPU's
    /// linear sampler does at the texel centres.
    pub fn sample(&self, u: f32) -> [f32; 4] {
        let n = self.entries.len();
        let x = u.clamp(0.0, 1.0) * (n - 1) as f32;
        let i = (x.floor() as usize).min(n - 2);
        let s = x - i as f32;
        let (a, b) = (self.entries[i], self.entries[i + 1]);
        [0, 1, 2, 3].map(|k| a[k] + (b[k] - a[k]) * s)
    }

    /// The largest data value below which every value is transparent through `window` (the
    /// empty-space skipping threshold of the march), or -1 when the first entry is not.
    pub fn empty_below(&self, window: Window) -> f32 {
        let Some(i) = self.entries.iter().position(|e| e[3] > 0.0) else { return 2.0 };
        if i == 0 {
            return -1.0;
        }
        let (lo, hi) = window.bounds();
        lo + (i - 1) as f32 / (self.entries.len() - 1) as f32 * (hi - lo)
    }

    /// The surface colour at data value `iso` (0..1 after dividing by its largest component
    /// above 1): the albedo of iso surfaces and cubes of a scalar volume.
    pub fn albedo_at(&self, iso: f32, window: Window) -> [f32; 3] {
        let c = self.sample(window.to_tf(iso));
        let m = c[0].max(c[1]).max(c[2]).max(1.0);
        [c[0] / m, c[1] / m, c[2] / m]
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ColorPoint, OpacityPoint};
    use super::*;

    fn tf() -> TransferFunction {
        TransferFunction {
            range: (0.2, 0.8),
            colors: vec![
                ColorPoint { value: 0.2, rgb: [0.0, 0.0, 0.0] },
                ColorPoint { value: 0.5, rgb: [1.0, 0.5, 0.0] },
                ColorPoint { value: 0.8, rgb: [1.0, 1.0, 1.0] },
            ],
            opacity: vec![OpacityPoint { value: 0.35, opacity: 0.0 }, OpacityPoint { value: 0.65, opacity: 0.9 }],
        }
    }

    #[test]
    fn table_equals_control_point_interpolation() {
        let f = tf();
        let t = TfTable::from_tf(&f);
        assert_eq!(t.entries.len(), TF_TABLE_SIZE);
        // Every entry is the control-point interpolation at its value (brute force, independent
        // formula: the points are linear in value between 0.2 / 0.5 / 0.8 and 0.35 / 0.65).
        for (i, e) in t.entries.iter().enumerate() {
            let x = 0.2 + 0.6 * i as f32 / 255.0;
            let r = if x < 0.5 { (x - 0.2) / 0.3 } else { 1.0 };
            let g = if x < 0.5 { 0.5 * (x - 0.2) / 0.3 } else { 0.5 + 0.5 * (x - 0.5) / 0.3 };
            let b = if x < 0.5 { 0.0 } else { (x - 0.5) / 0.3 };
            let a = (0.9 * (x - 0.35) / 0.3).clamp(0.0, 0.9);
            for (k, want) in [r, g, b, a].into_iter().enumerate() {
                assert!((e[k] - want).abs() < 1e-5, "entry {i} channel {k}: {} vs {want}", e[k]);
            }
        }
        // The ends are the end points exactly; sampling between entries interpolates them.
        assert_eq!(t.entries[0], [0.0, 0.0, 0.0, 0.0]);
        assert_eq!(t.entries[255], [1.0, 1.0, 1.0, 0.9]);
        let mid = t.sample(0.5 / 255.0);
        assert!((mid[0] - 0.5 * t.entries[1][0]).abs() < 1e-6);
    }

    #[test]
    fn skipping_threshold_and_iso_albedo() {
        let f = tf();
        let t = TfTable::from_tf(&f);
        let w = f.window();
        let e = t.empty_below(w);
        // Opacity starts at 0.35: the threshold is at most one table step below it, never above.
        assert!(e <= 0.35 + 1e-6 && e > 0.35 - 0.6 / 255.0 - 1e-6, "{e}");
        assert!(f.eval(e)[3] == 0.0);
        let opaque = TfTable::from_tf(&TransferFunction::ramp([1.0; 3], [1.0; 3], -1.0, -0.5));
        assert_eq!(opaque.empty_below(Window::from_range(0.0, 1.0)), -1.0);
        // HDR colours are scaled into 0..1 for the surface albedo.
        let hot = TfTable::from_tf(&TransferFunction::ramp([1.2, 0.15, 0.02], [3.0, 2.6, 1.4], 0.0, 1.0));
        let a = hot.albedo_at(1.0, Window::from_range(0.0, 1.0));
        assert!((a[0] - 1.0).abs() < 1e-6 && (a[1] - 2.6 / 3.0).abs() < 1e-5);
    }
}
