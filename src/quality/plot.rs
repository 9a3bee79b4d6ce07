//! One PNG per (scene, knob): GPU ms of the knob's passes against its error (`Row::error`), each value
//! labelled, the Pareto front drawn as a line, preset values marked (plotters, bitmap backend;
//! text with the Ubuntu Light font that egui ships, so no system font is needed).
#![deny(unsafe_code)]
use super::report::{pareto, Pareto};
use super::sweep::Row;
use plotters::prelude::*;
use std::path::Path;

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT).is_err() {
            log::warn!("plot font could not be registered");
        }
    });
}

/// Draws `rows` (one scene × knob) measured on `device` to `path` (PNG, 640×420).
pub fn plot(rows: &[&Row], device: &str, path: &Path) -> anyhow::Result<()> {
    register_font();
    let (w, h) = (640u32, 420u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.pass_ms, r.error())).collect();
        let par = pareto(&pts);
        let (x0, x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
        let (y0, y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
        let pad = |a: f64, b: f64| {
            let d = ((b - a) * 0.15).max(1e-3 * b.abs().max(1e-3));
            ((a - d).max(0.0), b + d)
        };
        let (x0, x1) = pad(x0, x1);
        let (y0, y1) = pad(y0, y1);
        let name = rows.first().map(|r| format!("{} — {}", r.scene, r.knob)).unwrap_or_default();
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{name} ({device})"), ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| anyhow::anyhow!("plot {}: {e}", path.display()))?;
        chart
            .configure_mesh()
            .x_desc("GPU ms of the knob's passes")
            .y_desc(format!("{} vs reference", rows.first().map(|r| r.error_name()).unwrap_or("error")))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        let mut front: Vec<(f64, f64)> = pts.iter().zip(&par).filter(|(_, p)| **p == Pareto::Front).map(|(q, _)| *q).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(front, RGBColor(40, 160, 60).stroke_width(2))).map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        for (r, (p, st)) in rows.iter().zip(pts.iter().zip(&par)) {
            let color = if *st == Pareto::Front { RGBColor(40, 160, 60) } else { RGBColor(90, 90, 90) };
            chart.draw_series(std::iter::once(Circle::new(*p, 4, color.filled()))).map_err(|e| anyhow::anyhow!("plot: {e}"))?;
            let mut label = r.value.clone();
            if !r.presets.is_empty() {
                chart.draw_series(std::iter::once(Circle::new(*p, 8, RGBColor(200, 40, 40).stroke_width(2)))).map_err(|e| anyhow::anyhow!("plot: {e}"))?;
                label = format!("{label} [{}]", r.presets.iter().map(|q| q.name()).collect::<Vec<_>>().join(","));
            }
            chart.draw_series(std::iter::once(EmptyElement::at(*p) + Text::new(label, (9, -14), ("sans-serif", 12).into_font()))).map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        }
        root.present().map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    }
    let img = image::RgbImage::from_raw(w, h, buf).ok_or_else(|| anyhow::anyhow!("plot buffer size"))?;
    img.save(path)?;
    Ok(())
}
