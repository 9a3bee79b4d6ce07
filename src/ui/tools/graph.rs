//! Render graph: the compiled graph of the last frame (`ui::graph_view`).
#![deny(unsafe_code)]
use super::{Tool, ToolModel};

pub struct RenderGraph;

impl Tool for RenderGraph {
    fn name(&self) -> &'static str {
        "Render graph"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        crate::ui::graph_view::show(ui, m.graph, m.graph_capture, m.actions);
    }
}
