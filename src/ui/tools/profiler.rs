//! Profiler: frame time and per-pass GPU / CPU milliseconds, now and as history plots over the
//! last N frames (drawn with the egui painter), with pause.
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::graph::report::human_bytes;
use crate::graph::PassId;
use std::collections::VecDeque;

/// Per-series history of the last `len` samples.
#[derive(Debug, Default)]
pub struct History {
    pub len: usize,
    /// Frame time in ms.
    pub frame: VecDeque<f32>,
    /// GPU ms per pass (a pass missing from a frame records 0).
    pub passes: Vec<(PassId, VecDeque<f32>)>,
}

impl History {
    pub fn new(len: usize) -> Self {
        Self { len, ..Default::default() }
    }

    pub fn push(&mut self, frame_ms: f32, gpu: &[(PassId, f64)]) {
        push(&mut self.frame, frame_ms, self.len);
        for (p, _) in gpu {
            if !self.passes.iter().any(|(q, _)| q == p) {
                self.passes.push((*p, VecDeque::new()));
            }
        }
        for (p, h) in &mut self.passes {
            let ms = gpu.iter().find(|(q, _)| q == p).map(|(_, ms)| *ms as f32).unwrap_or(0.0);
            push(h, ms, self.len);
        }
    }
}

fn push(h: &mut VecDeque<f32>, v: f32, len: usize) {
    h.push_back(v);
    while h.len() > len.max(1) {
        h.pop_front();
    }
}

pub struct Profiler {
    pub history: History,
    pub paused: bool,
}

impl Default for Profiler {
    fn default() -> Self {
        Self { history: History::new(240), paused: false }
    }
}

/// A line plot of `h` scaled to its maximum, with the maximum and last value as text.
fn plot(ui: &mut egui::Ui, label: &str, h: &VecDeque<f32>) {
    let max = h.iter().copied().fold(0.0f32, f32::max).max(1e-3);
    let last = h.back().copied().unwrap_or(0.0);
    ui.label(format!("{label}: {last:.3} ms (max {max:.3})"));
    let (resp, painter) = ui.allocate_painter(egui::vec2(ui.available_width().max(100.0), 36.0), egui::Sense::hover());
    let r = resp.rect;
    painter.rect_filled(r, 2.0, ui.visuals().extreme_bg_color);
    let n = h.len().max(2) as f32 - 1.0;
    let pts: Vec<egui::Pos2> = h.iter().enumerate().map(|(i, v)| egui::pos2(r.left() + r.width() * i as f32 / n, r.bottom() - r.height() * (v / max).clamp(0.0, 1.0))).collect();
    painter.add(egui::Shape::line(pts, egui::Stroke::new(1.5, ui.visuals().hyperlink_color)));
}

impl Tool for Profiler {
    fn name(&self) -> &'static str {
        "Profiler"
    }

    fn update(&mut self, m: &ToolModel) {
        if !self.paused {
            self.history.push(m.frame_ms, m.gpu_timings);
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        ui.label(format!("{:.0} fps   {:.2} ms   draws {} / {}", m.fps, m.frame_ms, m.draws, m.instances));
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.paused, "pause");
            ui.add(egui::Slider::new(&mut self.history.len, 16..=2000).logarithmic(true).text("frames"));
        });
        // Per-pass memory comes from the captured frame graph (the Render graph tool's capture).
        let bytes = m.graph.map(|g| g.pass_bytes());
        egui::Grid::new("voxen.timings").striped(true).show(ui, |ui| {
            ui.label("pass");
            ui.label("GPU ms");
            ui.label("CPU ms");
            ui.label("GPU memory");
            ui.end_row();
            for (pass, gpu) in m.gpu_timings {
                ui.label(pass.to_string());
                ui.label(format!("{gpu:.3}"));
                let cpu = m.cpu_timings.iter().find(|(n, _)| n == pass).map(|(_, c)| format!("{c:.3}")).unwrap_or_default();
                ui.label(cpu);
                let mem = bytes.as_ref().and_then(|b| b.iter().find(|(n, _)| n == pass)).map(|&(_, b)| human_bytes(b)).unwrap_or_default();
                ui.label(mem);
                ui.end_row();
            }
        });
        match &bytes {
            Some(b) => ui.small(format!("graph-owned memory: {} (transient after aliasing: {})", human_bytes(b.iter().map(|(_, b)| b).sum()), human_bytes(m.graph.map_or(0, |g| g.transient_bytes)))),
            None => ui.small("GPU memory per pass: turn on capture in the Render graph tool"),
        };
        if !m.culled.is_empty() {
            let names: Vec<String> = m.culled.iter().map(PassId::to_string).collect();
            ui.small(format!("culled: {}", names.join(", ")));
        }
        ui.separator();
        plot(ui, "frame", &self.history.frame);
        for (p, h) in &self.history.passes {
            plot(ui, &p.to_string(), h);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_keeps_the_last_n_frames_per_pass() {
        let mut h = History::new(3);
        let a = PassId::Other("a");
        let b = PassId::Other("b");
        h.push(10.0, &[(a, 1.0)]);
        h.push(11.0, &[(a, 2.0), (b, 5.0)]);
        h.push(12.0, &[(b, 6.0)]);
        h.push(13.0, &[(a, 4.0), (b, 7.0)]);
        assert_eq!(h.frame, [11.0, 12.0, 13.0]);
        assert_eq!(h.passes[0].1, [2.0, 0.0, 4.0], "a pass missing from a frame records 0");
        assert_eq!(h.passes[1].1, [5.0, 6.0, 7.0]);
    }
}
