//! `quality.csv` (one row per scene × knob × value), `quality.md` (tables, Pareto status of the
//! presets) and the Pareto front of a knob's sweep (GPU ms of its passes vs FLIP mean).
#![deny(unsafe_code)]
use super::sweep::Row;
use std::fmt::Write as _;

/// Where a point stands against the others of its sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pareto {
    /// No other point is both as fast and as accurate (and better in one).
    Front,
    /// Dominated, but within the measurement noise of a front point (10 % or 0.05 ms slower,
    /// 0.002 FLIP worse).
    Near,
    Dominated,
}

impl Pareto {
    pub fn name(self) -> &'static str {
        match self {
            Pareto::Front => "on front",
            Pareto::Near => "near front",
            Pareto::Dominated => "dominated",
        }
    }
}

/// Pareto status of each (ms, error) point.
pub fn pareto(points: &[(f64, f64)]) -> Vec<Pareto> {
    let dominates = |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1);
    let front: Vec<bool> = points.iter().map(|&p| !points.iter().any(|&o| dominates(o, p))).collect();
    points
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            if front[i] {
                return Pareto::Front;
            }
            let near = points.iter().zip(&front).any(|(&f, &on)| on && p.0 <= f.0 * 1.1 + 0.05 && p.1 <= f.1 + 0.002);
            if near {
                Pareto::Near
            } else {
                Pareto::Dominated
            }
        })
        .collect()
}

pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from("scene,knob,value,presets,pass_gpu_ms,frame_gpu_ms,flip_mean,flip_p95,flip_max,effect_metric,effect_value,depth_mean_vox,depth_p95_vox,silhouette_mismatch\n");
    for r in rows {
        let presets: Vec<&str> = r.presets.iter().map(|p| p.name()).collect();
        let _ = writeln!(
            s,
            "{},{},{},{},{:.4},{:.4},{:.5},{:.5},{:.5},{},{},{}",
            r.scene,
            r.knob,
            r.value,
            presets.join(" "),
            r.pass_ms,
            r.frame_ms,
            r.flip.mean,
            r.flip.p95,
            r.flip.max,
            r.metric.name(),
            r.effect.map(|e| format!("{e:.5}")).unwrap_or_default(),
            r.first_hit.map(|f| format!("{:.5},{:.5},{:.5}", f.mean, f.p95, f.mismatch)).unwrap_or_else(|| ",,".into())
        );
    }
    s
}

/// Groups of rows of one (scene, knob), in order.
pub fn groups(rows: &[Row]) -> Vec<Vec<&Row>> {
    let mut out: Vec<Vec<&Row>> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|g| g[0].scene == r.scene && g[0].knob == r.knob) {
            Some(g) => g.push(r),
            None => out.push(vec![r]),
        }
    }
    out
}

/// A figure that may be far below 1e-4 (the exact march's depth error): 4 decimals, or 2
/// significant digits in scientific notation below 0.001.
pub fn small(x: f32) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:.1e}")
    } else {
        format!("{x:.4}")
    }
}

pub fn markdown(rows: &[Row], header: &str) -> String {
    let mut s = format!("# voxen bench quality\n\n{header}\n\n");
    for g in groups(rows) {
        let pts: Vec<(f64, f64)> = g.iter().map(|r| (r.pass_ms, r.error())).collect();
        let par = pareto(&pts);
        let metric = g[0].metric.name();
        let _ = writeln!(s, "## {} — {}\n\nPareto front over (GPU ms of the knob's passes, {}).\n", g[0].scene, g[0].knob, g[0].error_name());
        let depth = g[0].metric == super::knobs::EffectMetric::FirstHitVoxels;
        let _ = writeln!(
            s,
            "| value | presets | GPU ms (knob's passes) | GPU ms (frame) | FLIP mean | FLIP p95 | FLIP max |{}{} Pareto |",
            if metric.is_empty() { String::new() } else { format!(" {metric} |") },
            if depth { " depth err mean (vox) | depth err p95 (vox) | silhouette mismatch |" } else { "" }
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|{}{}---|", if metric.is_empty() { "" } else { "---|" }, if depth { "---|---|---|" } else { "" });
        for (r, p) in g.iter().zip(&par) {
            let presets: Vec<&str> = r.presets.iter().map(|p| p.name()).collect();
            let _ = writeln!(
                s,
                "| {} | {} | {:.2} | {:.2} | {:.4} | {:.4} | {:.4} |{}{} {} |",
                r.value,
                presets.join(" "),
                r.pass_ms,
                r.frame_ms,
                r.flip.mean,
                r.flip.p95,
                r.flip.max,
                if metric.is_empty() { String::new() } else { format!(" {} |", r.effect.map(|e| if depth { small(e) } else { format!("{e:.4}") }).unwrap_or_default()) },
                match (depth, r.first_hit) {
                    (true, Some(f)) => format!(" {} | {} | {:.4} |", small(f.mean), small(f.p95), f.mismatch),
                    (true, None) => " | | |".into(),
                    _ => String::new(),
                },
                p.name()
            );
        }
        let off: Vec<String> = g.iter().zip(&par).filter(|(r, p)| !r.presets.is_empty() && **p == Pareto::Dominated).map(|(r, _)| format!("{} ({})", r.value, r.presets.iter().map(|p| p.name()).collect::<Vec<_>>().join(" "))).collect();
        if !off.is_empty() {
            let _ = writeln!(s, "\nPreset values off the Pareto front: {}.", off.join(", "));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn pareto_front_near_and_dominated() {
        // (ms, err): a fast+bad, b slow+good, c dominated by a, d just behind b (noise)
        let p = pareto(&[(1.0, 0.5), (3.0, 0.1), (2.0, 0.6), (3.05, 0.101)]);
        assert_eq!(p, vec![Pareto::Front, Pareto::Front, Pareto::Dominated, Pareto::Near]);
    }
}
