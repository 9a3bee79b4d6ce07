//! The transfer-function editor of the Volume tool: the scalar volume's value histogram (log
//! counts, over the transfer function's range) under the opacity curve, whose points are
//! dragged with the pointer (value along x between its neighbours, opacity along y), added
//! ("add opacity point": halfway along the widest gap) and removed (secondary click).
#![deny(unsafe_code)]
use crate::scene::transfer::{OpacityPoint, TransferFunction};
use crate::scene::SceneVolume;

/// Bins of the histogram.
pub const HISTOGRAM_BINS: usize = 128;

/// Counts of `v`'s normalised 16-bit samples in `HISTOGRAM_BINS` bins over 0..1 (None for
/// colour volumes).
pub fn histogram(v: &SceneVolume) -> Option<Vec<u32>> {
    let crate::scene::VolumeData::Scalar(data) = &v.data else { return None };
    let mut bins = vec![0u32; HISTOGRAM_BINS];
    for &x in data {
        bins[(x as usize * HISTOGRAM_BINS) >> 16] += 1;
    }
    Some(bins)
}

/// Draws the editor for `tf` over `bins` (a histogram over the data's 0..1); returns whether
/// `tf` changed. Each point is an accessible widget labelled "opacity point N".
pub fn tf_editor(ui: &mut egui::Ui, tf: &mut TransferFunction, bins: &[u32]) -> bool {
    let size = egui::vec2(ui.available_width().clamp(200.0, 480.0), 120.0);
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, ui.visuals().extreme_bg_color);
    let (lo, hi) = tf.range;
    let span = if hi > lo { hi - lo } else { 1.0 };
    // Bars over the TF's range (the data's 0..1 mapped through it).
    let peak = bins.iter().copied().max().unwrap_or(0).max(1) as f32;
    for (i, &c) in bins.iter().enumerate() {
        let (a, b) = (i as f32 / bins.len() as f32, (i + 1) as f32 / bins.len() as f32);
        let (xa, xb) = ((a - lo) / span, (b - lo) / span);
        if c == 0 || xb < 0.0 || xa > 1.0 {
            continue;
        }
        let h = (1.0 + c as f32).ln() / (1.0 + peak).ln();
        let bar = egui::Rect::from_min_max(egui::pos2(rect.left() + xa.max(0.0) * rect.width(), rect.bottom() - h * rect.height()), egui::pos2(rect.left() + xb.min(1.0) * rect.width(), rect.bottom()));
        painter.rect_filled(bar, 0.0, egui::Color32::from_gray(90));
    }
    let to_screen = |p: &OpacityPoint| egui::pos2(rect.left() + ((p.value - lo) / span).clamp(0.0, 1.0) * rect.width(), rect.bottom() - p.opacity.clamp(0.0, 1.0) * rect.height());
    let line: Vec<egui::Pos2> = tf.opacity.iter().map(to_screen).collect();
    painter.add(egui::Shape::line(line, egui::Stroke::new(2.0, egui::Color32::WHITE)));
    let mut changed = false;
    let mut remove = None;
    let n = tf.opacity.len();
    for i in 0..n {
        let centre = to_screen(&tf.opacity[i]);
        let hit = egui::Rect::from_center_size(centre, egui::vec2(12.0, 12.0));
        let id = ui.id().with(("opacity point", i));
        let r = ui.interact(hit, id, egui::Sense::click_and_drag());
        let label = format!("opacity point {}", i + 1);
        r.widget_info(|| egui::WidgetInfo::labeled(egui::WidgetType::Slider, true, &label));
        if r.dragged() {
            let d = r.drag_delta();
            let left = if i > 0 { tf.opacity[i - 1].value } else { lo };
            let right = if i + 1 < n { tf.opacity[i + 1].value } else { hi };
            let p = &mut tf.opacity[i];
            p.value = (p.value + d.x / rect.width() * span).clamp(left, right);
            p.opacity = (p.opacity - d.y / rect.height()).clamp(0.0, 1.0);
            changed |= d != egui::Vec2::ZERO;
        }
        if r.secondary_clicked() && n > 1 {
            remove = Some(i);
        }
        let colour = if r.hovered() || r.dragged() { egui::Color32::YELLOW } else { egui::Color32::LIGHT_BLUE };
        painter.circle_filled(centre, 5.0, colour);
    }
    if let Some(i) = remove {
        tf.opacity.remove(i);
        changed = true;
    }
    if ui.button("add opacity point").clicked() {
        // Halfway along the widest gap between points (or the range's ends).
        let mut edges: Vec<f32> = vec![lo];
        edges.extend(tf.opacity.iter().map(|p| p.value));
        edges.push(hi);
        let k = (0..edges.len() - 1).max_by(|&a, &b| (edges[a + 1] - edges[a]).total_cmp(&(edges[b + 1] - edges[b]))).unwrap_or(0);
        let value = 0.5 * (edges[k] + edges[k + 1]);
        let opacity = tf.eval(value)[3];
        tf.opacity.insert(k.min(tf.opacity.len()), OpacityPoint { value, opacity });
        changed = true;
    }
    changed
}
