//! The split-screen xray's handle on the 3D view: a vertical line at the split (the final image
//! left of it, the channel right of it) with a grip that drags it (`debug.split`). Shown only
//! while the split applies (split on and an xray view). The image fills the window, so the
//! split's fraction of the image width is its fraction of the window width.
#![deny(unsafe_code)]
use crate::settings::RenderSettings;
use egui::{Color32, Pos2, Rect, Sense, Stroke};

/// Size of the grip in points.
pub const GRIP: egui::Vec2 = egui::vec2(14.0, 44.0);

/// Where the grip is drawn for `split` on `screen`.
pub fn grip_rect(screen: Rect, split: f32) -> Rect {
    Rect::from_center_size(Pos2::new(screen.left() + split * screen.width(), screen.center().y), GRIP)
}

/// Draws the line and the grip; a drag moves the split. Returns whether the grip has the pointer.
pub fn interact(ctx: &egui::Context, s: &mut RenderSettings) -> bool {
    let Some(split) = s.debug.split_for(s.view) else { return false };
    let screen = ctx.viewport_rect();
    let grip = grip_rect(screen, split);
    let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::new("voxen.xray_split.line")));
    painter.line_segment([Pos2::new(grip.center().x, screen.top()), Pos2::new(grip.center().x, screen.bottom())], Stroke::new(1.0, Color32::from_white_alpha(160)));
    let response = egui::Area::new(egui::Id::new("voxen.xray_split"))
        .fixed_pos(grip.min)
        .order(egui::Order::Middle)
        .show(ctx, |ui| {
            let (rect, r) = ui.allocate_exact_size(GRIP, Sense::drag());
            r.widget_info(|| egui::WidgetInfo::labeled(egui::WidgetType::Slider, true, "xray split handle"));
            let fill = if r.hovered() || r.dragged() { Color32::from_rgb(255, 190, 40) } else { Color32::from_gray(200) };
            ui.painter().rect_filled(rect, 3.0, fill);
            r
        })
        .inner;
    if let Some(p) = response.interact_pointer_pos().filter(|_| response.dragged()) {
        s.debug.split = ((p.x - screen.left()) / screen.width().max(1.0)).clamp(0.0, 1.0);
    }
    response.dragged() || response.hovered()
}
