//! A compiled graph as data: passes (live or culled), resources (shape, format, bytes, physical
//! slot, aliasing) and every access, for `voxen graph --json` and, as Graphviz DOT, `--dot`.
use super::builder::Graph;
use super::compile::Compiled;
use super::pass_id::PassId;
use super::resource::{ResidentKind, ResourceKind};
use crate::vk::PassKind;
use serde::Serialize;
use std::fmt::Write;

#[derive(Clone, Debug, Serialize)]
pub struct ResourceReport {
    pub id: u32,
    pub name: String,
    /// transient | imported | history | persistent | buffer | imported_buffer
    pub kind: &'static str,
    /// Vulkan format (images).
    pub format: Option<String>,
    /// Width, height, depth (images).
    pub extent: Option<[u32; 3]>,
    pub mips: u32,
    pub layers: u32,
    pub bytes: u64,
    /// Physical slot (None: no live pass uses it).
    pub slot: Option<u32>,
    /// Shares its slot with another transient.
    pub aliased: bool,
    pub versions: u32,
}

#[derive(Clone, Debug, Serialize)]
pub struct AccessReport {
    pub resource: u32,
    pub version: u32,
    pub access: String,
    pub write: bool,
    /// [base mip, mips, base layer, layers] when the access names a subresource range.
    pub range: Option<[u32; 4]>,
    pub binding: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct PassReport {
    pub index: usize,
    pub id: PassId,
    pub kind: &'static str,
    pub live: bool,
    pub side_effect: bool,
    /// Barriers recorded before the pass.
    pub barriers: usize,
    pub accesses: Vec<AccessReport>,
}

#[derive(Clone, Debug, Serialize)]
pub struct GraphReport {
    pub output: [u32; 2],
    pub passes: Vec<PassReport>,
    pub resources: Vec<ResourceReport>,
    pub culled: Vec<PassId>,
    /// Bytes of the transient images and buffers after aliasing.
    pub transient_bytes: u64,
}

impl GraphReport {
    pub fn new(g: &Graph<'_>, c: &Compiled) -> Self {
        let aliased = c.aliased();
        let resources = g
            .resources
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let shape = r.shape(g.output);
                let kind = match &r.kind {
                    ResourceKind::Transient(_) => "transient",
                    ResourceKind::Imported(_) => "imported",
                    ResourceKind::Resident(n) if n.kind == ResidentKind::History => "history",
                    ResourceKind::Resident(_) => "persistent",
                    ResourceKind::TransientBuffer(_) => "buffer",
                    ResourceKind::ImportedBuffer(_) => "imported_buffer",
                };
                ResourceReport {
                    id: i as u32,
                    name: r.name.clone(),
                    kind,
                    format: shape.map(|s| format!("{:?}", s.format)),
                    extent: shape.map(|s| [s.extent.width, s.extent.height, s.extent.depth]),
                    mips: shape.map(|s| s.mip_levels).unwrap_or(1),
                    layers: shape.map(|s| s.layers).unwrap_or(1),
                    bytes: r.bytes(g.output),
                    slot: c.physical.get(i).copied().flatten(),
                    aliased: aliased.contains(&(i as u32)),
                    versions: r.versions,
                }
            })
            .collect();
        let passes = g
            .passes
            .iter()
            .enumerate()
            .map(|(i, p)| PassReport {
                index: i,
                id: p.id,
                kind: match p.kind {
                    PassKind::Graphics => "graphics",
                    PassKind::Compute => "compute",
                    PassKind::Transfer => "transfer",
                },
                live: c.is_live(i),
                side_effect: p.side_effect,
                barriers: c.passes.iter().find(|cp| cp.pass == i).map(|cp| cp.barriers.len()).unwrap_or(0),
                accesses: p
                    .accesses
                    .iter()
                    .map(|a| {
                        let shape = g.resources[a.resource as usize].shape(g.output);
                        let range = shape.filter(|s| !a.range.is_full(s)).and_then(|s| a.range.resolve(&s)).map(|(m, mc, l, lc)| [m, mc, l, lc]);
                        AccessReport {
                            resource: a.resource,
                            version: a.version,
                            access: format!("{:?}", a.access),
                            write: a.access.is_write(),
                            range,
                            binding: a.binding.map(|b| b.name.to_string()),
                        }
                    })
                    .collect(),
            })
            .collect();
        Self {
            output: [g.output.width, g.output.height],
            passes,
            resources,
            culled: c.culled.iter().map(|&i| g.passes[i].id).collect(),
            transient_bytes: c.transient_bytes(),
        }
    }

    /// GPU bytes each live pass is answerable for: the graph-owned resources (transient images
    /// and buffers, history and persistent images) that it is the first live pass to write, in
    /// execution order. Imported resources belong to their owner and count nowhere. A transient
    /// that aliases another's memory still counts its own size, so the sum can exceed
    /// `transient_bytes` (the column the profiler shows says what the pass asks for).
    pub fn pass_bytes(&self) -> Vec<(PassId, u64)> {
        let mut owner: Vec<Option<usize>> = vec![None; self.resources.len()];
        for (i, p) in self.passes.iter().enumerate().filter(|(_, p)| p.live) {
            for a in p.accesses.iter().filter(|a| a.write) {
                let r = a.resource as usize;
                if r < owner.len() && owner[r].is_none() && !self.resources[r].kind.starts_with("imported") {
                    owner[r] = Some(i);
                }
            }
        }
        self.passes
            .iter()
            .enumerate()
            .filter(|(_, p)| p.live)
            .map(|(i, p)| (p.id, owner.iter().zip(&self.resources).filter(|(o, _)| **o == Some(i)).map(|(_, r)| r.bytes).sum()))
            .collect()
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// Graphviz DOT: passes are boxes (culled ones grey), resources are ellipses (images) or
    /// cylinders (buffers) labelled with format, size and bytes (aliased transients dashed),
    /// edges are accesses (resource -> pass for reads, pass -> resource for writes).
    pub fn to_dot(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "digraph frame {{");
        let _ = writeln!(s, "  rankdir=LR;");
        let _ = writeln!(s, "  label=\"frame graph {}x{}, transient {}\";", self.output[0], self.output[1], human_bytes(self.transient_bytes));
        let _ = writeln!(s, "  node [fontname=\"Helvetica\", fontsize=10];");
        let _ = writeln!(s, "  edge [fontname=\"Helvetica\", fontsize=8];");
        for p in &self.passes {
            let style = if p.live { "style=filled, fillcolor=\"#cfe3ff\"" } else { "style=\"filled,dashed\", fillcolor=\"#eeeeee\", fontcolor=\"#999999\", color=\"#aaaaaa\"" };
            let culled = if p.live { "" } else { "\\n(culled)" };
            let _ = writeln!(s, "  p{} [shape=box, {style}, label=\"{}\\n{}{}\"];", p.index, esc(&p.id.to_string()), p.kind, culled);
        }
        for r in &self.resources {
            let used = self.passes.iter().any(|p| p.accesses.iter().any(|a| a.resource == r.id));
            if !used {
                continue;
            }
            let shape = if r.kind.contains("buffer") { "cylinder" } else { "ellipse" };
            let mut label = format!("{}\\n{}", esc(&r.name), r.kind);
            if let (Some(f), Some(e)) = (&r.format, r.extent) {
                let size = if e[2] > 1 { format!("{}x{}x{}", e[0], e[1], e[2]) } else { format!("{}x{}", e[0], e[1]) };
                let _ = write!(label, "\\n{} {size}", esc(f));
                if r.mips > 1 {
                    let _ = write!(label, " mips {}", r.mips);
                }
                if r.layers > 1 {
                    let _ = write!(label, " layers {}", r.layers);
                }
            }
            let _ = write!(label, "\\n{}", human_bytes(r.bytes));
            let mut style = String::from("style=filled, fillcolor=\"#fff5d6\"");
            if r.aliased {
                let _ = write!(label, "\\naliased (slot {})", r.slot.unwrap_or(0));
                style = String::from("style=\"filled,dashed\", fillcolor=\"#ffe0c0\"");
            }
            if r.slot.is_none() {
                style = String::from("style=dashed, color=\"#aaaaaa\", fontcolor=\"#999999\"");
            }
            let _ = writeln!(s, "  r{} [shape={shape}, {style}, label=\"{label}\"];", r.id);
        }
        for p in &self.passes {
            let grey = if p.live { "" } else { ", color=\"#bbbbbb\", fontcolor=\"#bbbbbb\"" };
            for a in &p.accesses {
                let mut label = a.access.clone();
                if let Some([m, mc, l, lc]) = a.range {
                    let _ = write!(label, " mip {m}+{mc} layer {l}+{lc}");
                }
                let _ = write!(label, " v{}", a.version);
                if a.write {
                    let _ = writeln!(s, "  p{} -> r{} [label=\"{}\"{grey}];", p.index, a.resource, esc(&label));
                } else {
                    let _ = writeln!(s, "  r{} -> p{} [label=\"{}\"{grey}];", a.resource, p.index, esc(&label));
                }
            }
        }
        let _ = writeln!(s, "}}");
        s
    }
}

fn esc(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

/// Bytes as B / KiB / MiB (the DOT labels, the profiler's memory column).
pub fn human_bytes(b: u64) -> String {
    if b >= 1 << 20 {
        format!("{:.1} MiB", b as f64 / (1u64 << 20) as f64)
    } else if b >= 1 << 10 {
        format!("{:.1} KiB", b as f64 / 1024.0)
    } else {
        format!("{b} B")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::{compile, Graph, ImageDesc, SizeClass};
    use crate::vk::{raw as vk, Access, PassKind};

    #[test]
    fn pass_bytes_charge_each_owned_resource_to_its_first_live_writer() {
        let mut g = Graph::new(vk::Extent2D { width: 64, height: 32 });
        let mut a = g.create("a", ImageDesc::rgba16f(SizeClass::FULL));
        g.pass(PassId::Other("make_a"), PassKind::Graphics).color(&mut a, Some([0.0; 4])).finish();
        let mut b = g.create("b", ImageDesc::rgba16f(SizeClass::HALF));
        g.pass(PassId::Other("a_to_b"), PassKind::Graphics).color(&mut b, Some([0.0; 4])).reads(&a, Access::Sampled).finish();
        // Rewriting `a` later does not charge it again.
        g.pass(PassId::Other("touch_a"), PassKind::Graphics).color(&mut a, None).reads(&b, Access::Sampled).finish();
        let mut dead = g.create("dead", ImageDesc::rgba16f(SizeClass::FULL));
        g.pass(PassId::Other("dead"), PassKind::Graphics).color(&mut dead, Some([0.0; 4])).finish();
        g.export(&a, Access::Sampled);
        let c = compile(&g.resources, &g.passes, &g.exports, g.output).expect("compile");
        let r = GraphReport::new(&g, &c);
        // 64x32 and 32x16 RGBA16F: 16 KiB and 4 KiB; the culled pass is not listed.
        let got = r.pass_bytes();
        assert_eq!(got, vec![(PassId::Other("make_a"), 16384), (PassId::Other("a_to_b"), 4096), (PassId::Other("touch_a"), 0)], "{got:?}");
    }
}
