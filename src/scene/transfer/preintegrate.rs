//! Pre-integrated transfer function (K. Engel, M. Kraus, T. Ertl, "High-quality pre-integrated
//! volume rendering using hardware-accelerated pixel shading", Graphics Hardware 2001): the
//! colour and opacity of a ray segment of `step` voxels whose value runs linearly from s_front
//! to s_back, for every pair (s_front, s_back) of TF coordinates, so a large step still sees a
//! narrow opacity peak between its two samples. Computed by compositing `SUBSTEPS` sub-samples
//! of the segment front to back with the same model as the march (opacity per voxel of travel
//! `a` scaled by `opacity_scale`, step alpha `1 - (1 - a)^len`, colour weighted by alpha),
//! which includes the segment's self-attenuation.
#![deny(unsafe_code)]
use super::TfTable;
use rayon::prelude::*;

/// Entries per axis of the 2D table.
pub const PREINT_SIZE: usize = 256;
/// Sub-samples per segment.
pub const SUBSTEPS: usize = 64;

/// `PREINT_SIZE`² RGBA (premultiplied colour, alpha), row s_back, column s_front:
/// entry `back * PREINT_SIZE + front`.
pub fn preintegrate(table: &TfTable, step: f32, opacity_scale: f32) -> Vec<[f32; 4]> {
    let n = PREINT_SIZE;
    let sub = step.max(0.0) / SUBSTEPS as f32;
    let scale = opacity_scale.clamp(0.0, 1.0);
    let mut out = vec![[0.0f32; 4]; n * n];
    out.par_chunks_mut(n).enumerate().for_each(|(b, row)| {
        let sb = b as f32 / (n - 1) as f32;
        for (f, e) in row.iter_mut().enumerate() {
            let sf = f as f32 / (n - 1) as f32;
            *e = segment(table, sf, sb, sub, scale);
        }
    });
    out
}

/// One segment, front to back.
pub fn segment(table: &TfTable, sf: f32, sb: f32, sub: f32, scale: f32) -> [f32; 4] {
    let (mut c, mut a) = ([0.0f32; 3], 0.0f32);
    for k in 0..SUBSTEPS {
        let s = sf + (sb - sf) * (k as f32 + 0.5) / SUBSTEPS as f32;
        let t = table.sample(s);
        let alpha = 1.0 - (1.0 - (t[3] * scale).clamp(0.0, 0.999)).powf(sub);
        for i in 0..3 {
            c[i] += (1.0 - a) * alpha * t[i];
        }
        a += (1.0 - a) * alpha;
    }
    [c[0], c[1], c[2], a]
}

#[cfg(test)]
mod tests {
    use super::super::{ColorPoint, OpacityPoint, TransferFunction};
    use super::*;

    #[test]
    fn segments_see_a_peak_between_their_ends() {
        // Opacity only in a narrow band around 0.5.
        let tf = TransferFunction {
            range: (0.0, 1.0),
            colors: vec![ColorPoint { value: 0.0, rgb: [1.0, 1.0, 1.0] }],
            opacity: vec![
                OpacityPoint { value: 0.48, opacity: 0.0 },
                OpacityPoint { value: 0.5, opacity: 1.0 },
                OpacityPoint { value: 0.52, opacity: 0.0 },
            ],
        };
        let t = TfTable::from_tf(&tf);
        let p = preintegrate(&t, 4.0, 0.5);
        let at = |f: usize, b: usize| p[b * PREINT_SIZE + f];
        // Both ends transparent, the peak between: opaque-ish; a point sample would see nothing.
        assert!(t.sample(0.0)[3] == 0.0 && t.sample(1.0)[3] == 0.0);
        assert!(at(0, 255)[3] > 0.01 && at(255, 0)[3] > 0.01, "{:?}", at(0, 255));
        // Symmetric in opacity; a constant segment equals the step formula.
        assert!((at(0, 255)[3] - at(255, 0)[3]).abs() < 1e-4);
        let mid = at(128, 128)[3];
        let a = t.sample(128.0 / 255.0)[3] * 0.5;
        assert!((mid - (1.0 - (1.0 - a).powf(4.0))).abs() < 1e-3, "{mid} vs {a}");
        assert_eq!(at(10, 20), [0.0; 4], "nothing between transparent values");
    }
}
