//! The render-graph view (the Render graph tool): the last executed frame graph as the executor
//! compiled it — passes in submission order (culled ones greyed, with their barrier counts and
//! accesses) and resources (kind, format, extent, mips/layers, bytes, aliased transients marked).
//! The report is kept only while the view asks for it (`Renderer::capture_graph`), so a frame
//! without the view open builds no report.
#![deny(unsafe_code)]
use super::model::UiAction;
use crate::graph::report::ResourceReport;
use crate::graph::GraphReport;

/// One pass row: its label, whether it ran, and the accesses shown under it.
#[derive(Clone, Debug, PartialEq)]
pub struct PassRow {
    pub label: String,
    pub live: bool,
    pub accesses: Vec<String>,
}

/// Pass rows in submission order, culled passes last (as the compiler reports them).
pub fn pass_rows(r: &GraphReport) -> Vec<PassRow> {
    let name = |id: u32| r.resources.get(id as usize).map(|x| x.name.as_str()).unwrap_or("?");
    let mut rows: Vec<PassRow> = r
        .passes
        .iter()
        .map(|p| {
            let kind = if p.side_effect { format!("{}, side effect", p.kind) } else { p.kind.to_string() };
            let label = if p.live { format!("{}  ({kind}, {} barriers)", p.id, p.barriers) } else { format!("{}  (culled)", p.id) };
            let accesses = p
                .accesses
                .iter()
                .map(|a| {
                    let dir = if a.write { "writes" } else { "reads" };
                    let range = a.range.map(|[m, nm, l, nl]| format!(" mips {m}+{nm} layers {l}+{nl}")).unwrap_or_default();
                    format!("{dir} {} v{} as {}{range}", name(a.resource), a.version, a.access)
                })
                .collect();
            PassRow { label, live: p.live, accesses }
        })
        .collect();
    rows.sort_by_key(|r| !r.live);
    rows
}

/// One resource row (`None` for resources no live pass touched).
pub fn resource_row(r: &ResourceReport) -> Option<String> {
    r.slot?;
    let shape = match (r.format.as_deref(), r.extent) {
        (Some(f), Some([w, h, d])) => {
            let ext = if d > 1 { format!("{w}x{h}x{d}") } else { format!("{w}x{h}") };
            let sub = if r.mips > 1 || r.layers > 1 { format!(" mips {} layers {}", r.mips, r.layers) } else { String::new() };
            format!("{f} {ext}{sub}")
        }
        _ => "buffer".to_string(),
    };
    let alias = if r.aliased { ", aliased" } else { "" };
    Some(format!("{}  [{}{alias}] {shape}, {}", r.name, r.kind, bytes(r.bytes)))
}

fn bytes(b: u64) -> String {
    match b {
        b if b >= 1 << 20 => format!("{:.1} MiB", b as f64 / (1u64 << 20) as f64),
        b if b >= 1 << 10 => format!("{:.1} KiB", b as f64 / 1024.0),
        b => format!("{b} B"),
    }
}

pub fn show(ui: &mut egui::Ui, report: Option<&GraphReport>, capturing: bool, actions: &mut Vec<UiAction>) {
    {
        let mut on = capturing;
        if ui.checkbox(&mut on, "Capture each frame's graph").changed() {
            actions.push(UiAction::CaptureGraph(on));
        }
        let Some(r) = report.filter(|_| capturing) else {
            ui.small("Off: no report is built. `voxen graph --dot` writes the same graph as Graphviz.");
            return;
        };
        let live = r.passes.iter().filter(|p| p.live).count();
        ui.label(format!("{}x{}: {live} passes live, {} culled, transients {}", r.output[0], r.output[1], r.culled.len(), bytes(r.transient_bytes)));
        egui::CollapsingHeader::new("Passes").default_open(true).show(ui, |ui| {
            for p in pass_rows(r) {
                let text = if p.live { egui::RichText::new(&p.label) } else { egui::RichText::new(&p.label).weak() };
                egui::CollapsingHeader::new(text).id_salt(&p.label).default_open(false).show(ui, |ui| {
                    for a in &p.accesses {
                        ui.small(a);
                    }
                });
            }
        });
        egui::CollapsingHeader::new("Resources").default_open(false).show(ui, |ui| {
            for row in r.resources.iter().filter_map(resource_row) {
                ui.small(row);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::{compile, Graph, ImageDesc, PassId, SizeClass};
    use crate::vk::{raw as vk, Access, PassKind};

    fn report() -> GraphReport {
        let mut g = Graph::new(vk::Extent2D { width: 64, height: 32 });
        let mut a = g.create("a", ImageDesc::rgba16f(SizeClass::FULL));
        g.pass(PassId::Other("make_a"), PassKind::Graphics).color(&mut a, Some([0.0; 4])).finish();
        let mut unused = g.create("unused", ImageDesc::rgba16f(SizeClass::HALF));
        g.pass(PassId::Other("dead"), PassKind::Graphics).color(&mut unused, Some([0.0; 4])).finish();
        g.export(&a, Access::Sampled);
        let c = compile(&g.resources, &g.passes, &g.exports, g.output).expect("compile");
        GraphReport::new(&g, &c)
    }

    #[test]
    fn rows_show_live_and_culled_passes_and_the_live_resources() {
        let r = report();
        let rows = pass_rows(&r);
        assert_eq!(rows.len(), 2);
        assert!(rows[0].live && rows[0].label.starts_with("make_a"), "{rows:?}");
        assert!(!rows[1].live && rows[1].label.contains("culled"), "{rows:?}");
        assert!(rows[0].accesses.iter().any(|a| a.starts_with("writes a v1")), "{:?}", rows[0].accesses);
        let res: Vec<String> = r.resources.iter().filter_map(resource_row).collect();
        assert_eq!(res.len(), 1, "the culled pass's image is not listed: {res:?}");
        // 64 x 32 x 8 bytes (RGBA16F).
        assert!(res[0].starts_with("a  [transient]") && res[0].contains("64x32") && res[0].ends_with("16.0 KiB"), "{res:?}");
    }
}
