//! Graph compilation: pure (no GPU). Culls passes nothing exported depends on, infers usage
//! flags, assigns physical resources (transients with equal shapes and disjoint lifetimes share
//! one), and derives one batch of sync2 barriers per pass: image barriers per subresource range
//! (mips x layers, tracked separately, so a pass can write mip N while sampling mip N-1) and
//! buffer barriers (RAW, WAR, WAW) for buffers.
use super::builder::{Export, PassAccess, PassNode};
use super::resource::{ImageShape, ResourceKind, ResourceNode, SubState};
use crate::vk::{Access, AccessInfo, PassKind};
use ash::vk;
use std::collections::HashMap;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GraphError {
    #[error("pass '{pass}' reads '{resource}' before any pass writes it")]
    ReadBeforeWrite { pass: String, resource: String },
    #[error("pass '{pass}' reads '{resource}' version {version}, but version {latest} was written before it")]
    StaleRead { pass: String, resource: String, version: u32, latest: u32 },
    #[error("pass '{pass}' accesses '{resource}' more than once (overlapping ranges)")]
    DuplicateAccess { pass: String, resource: String },
    #[error("pass '{pass}' accesses '{resource}' as {access:?}, which is not an access of a {what}")]
    WrongAccess { pass: String, resource: String, access: Access, what: &'static str },
    #[error("pass '{pass}' accesses an empty range of '{resource}'")]
    EmptyRange { pass: String, resource: String },
    #[error("graph resource '{0}' has an invalid size")]
    BadSize(String),
}

/// A barrier on one graph resource: an image subresource range (the executor turns it into a
/// `VkImageMemoryBarrier2`) or a whole buffer (`VkBufferMemoryBarrier2`; layouts UNDEFINED).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BarrierDesc {
    pub resource: u32,
    pub src_stages: vk::PipelineStageFlags2,
    pub src_access: vk::AccessFlags2,
    pub old_layout: vk::ImageLayout,
    pub dst_stages: vk::PipelineStageFlags2,
    pub dst_access: vk::AccessFlags2,
    pub new_layout: vk::ImageLayout,
    /// (base, count) of the mips and layers (images).
    pub mips: (u32, u32),
    pub layers: (u32, u32),
    pub buffer: bool,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SlotKind {
    Transient { shape: ImageShape },
    Imported { resource: u32 },
    Resident { resource: u32 },
    TransientBuffer { size: u64 },
    ImportedBuffer { resource: u32 },
}

/// A physical resource: one transient description (possibly shared by several resources) or
/// an imported / resident one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Slot {
    pub kind: SlotKind,
    pub usage: vk::ImageUsageFlags,
    pub buffer_usage: vk::BufferUsageFlags,
}

impl Slot {
    pub fn is_buffer(&self) -> bool {
        matches!(self.kind, SlotKind::TransientBuffer { .. } | SlotKind::ImportedBuffer { .. })
    }
    pub fn is_transient(&self) -> bool {
        matches!(self.kind, SlotKind::Transient { .. } | SlotKind::TransientBuffer { .. })
    }
}

#[derive(Clone, Debug)]
pub struct CompiledPass {
    pub pass: usize,
    /// Recorded as one `vkCmdPipelineBarrier2` before the pass.
    pub barriers: Vec<BarrierDesc>,
}

/// What a resident (history / persistent) image is left as at the end of the frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ResidentFinal {
    pub resource: u32,
    pub states: Vec<SubState>,
    /// A live pass wrote it.
    pub written: bool,
    /// The prologue cleared it.
    pub cleared: bool,
}

#[derive(Clone, Debug)]
pub struct Compiled {
    /// Live passes in submission order.
    pub passes: Vec<CompiledPass>,
    pub culled: Vec<usize>,
    /// Inferred usage per resource (empty for unused ones and buffers).
    pub usage: Vec<vk::ImageUsageFlags>,
    pub buffer_usage: Vec<vk::BufferUsageFlags>,
    /// Physical slot per resource (None when no live pass touches it).
    pub physical: Vec<Option<u32>>,
    pub slots: Vec<Slot>,
    /// Before the first pass: transitions of resident images that are cleared (`clears`).
    pub prologue: Vec<BarrierDesc>,
    /// Resident images cleared to zero before the first pass (invalid contents that a pass reads).
    pub clears: Vec<u32>,
    /// Transitions into the exported states, after the last pass.
    pub final_barriers: Vec<BarrierDesc>,
    pub resident_final: Vec<ResidentFinal>,
    /// End states of imported buffers (carried by the executor for `BufferOrigin::Tracked`).
    pub buffer_final: Vec<(u32, SubState)>,
}

impl Compiled {
    pub fn is_live(&self, pass: usize) -> bool {
        self.passes.iter().any(|p| p.pass == pass)
    }

    /// Bytes of all transient physical images and buffers (after aliasing; every mip and
    /// layer, no padding).
    pub fn transient_bytes(&self) -> u64 {
        self.slots
            .iter()
            .map(|s| match s.kind {
                SlotKind::Transient { shape } => shape.bytes(),
                SlotKind::TransientBuffer { size } => size,
                _ => 0,
            })
            .sum()
    }

    /// Resources that share a physical slot with another resource (aliased transients).
    pub fn aliased(&self) -> Vec<u32> {
        let mut count = HashMap::new();
        for s in self.physical.iter().flatten() {
            *count.entry(*s).or_insert(0) += 1;
        }
        (0..self.physical.len() as u32).filter(|&r| self.physical[r as usize].is_some_and(|s| count[&s] > 1)).collect()
    }
}

/// Per physical slot: one state per subresource (layer-major), with the resource that owns it.
#[derive(Clone)]
struct SlotState {
    mips: u32,
    subs: Vec<(Option<u32>, SubState)>,
}

type Key = (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout, vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout);

fn is_image_access(a: Access) -> bool {
    !matches!(a, Access::IndirectRead | Access::VertexRead | Access::IndexRead | Access::UniformRead | Access::HostRead)
}

fn is_buffer_access(a: Access) -> bool {
    matches!(
        a,
        Access::StorageRead
            | Access::StorageWrite
            | Access::TransferSrc
            | Access::TransferDst
            | Access::IndirectRead
            | Access::VertexRead
            | Access::IndexRead
            | Access::UniformRead
            | Access::HostRead
            | Access::AnyRead
    )
}

/// The whole-image shape used for ranges of buffers (one subresource).
fn unit_shape() -> ImageShape {
    ImageShape::d2(vk::Format::UNDEFINED, vk::Extent2D { width: 1, height: 1 })
}

/// Whether a write access depends on the version before it (keeps contents outside its range
/// or reads them).
fn write_keeps(a: &PassAccess, shape: Option<&ImageShape>) -> bool {
    a.preserves || shape.is_some_and(|s| !a.range.is_full(s))
}

pub fn compile(resources: &[ResourceNode], passes: &[PassNode], exports: &[Export], output: vk::Extent2D) -> Result<Compiled, GraphError> {
    let shapes: Vec<Option<ImageShape>> = resources.iter().map(|r| r.shape(output)).collect();
    // Validate: kinds, ranges, no overlapping accesses, reads of written versions only, no
    // stale reads. A pass's reads see the versions before its own writes.
    let mut latest = vec![0u32; resources.len()];
    let mut producer: HashMap<(u32, u32), usize> = HashMap::new();
    for (pi, p) in passes.iter().enumerate() {
        let name = || p.name();
        for (ai, a) in p.accesses.iter().enumerate() {
            let r = &resources[a.resource as usize];
            let rname = || r.name.clone();
            let buffer = r.is_buffer();
            if (buffer && !is_buffer_access(a.access)) || (!buffer && !is_image_access(a.access)) {
                return Err(GraphError::WrongAccess { pass: name(), resource: rname(), access: a.access, what: if buffer { "buffer" } else { "image" } });
            }
            let shape = shapes[a.resource as usize].unwrap_or_else(unit_shape);
            if a.range.resolve(&shape).is_none() {
                return Err(GraphError::EmptyRange { pass: name(), resource: rname() });
            }
            if p.accesses[..ai].iter().any(|b| b.resource == a.resource && (buffer || b.range.overlaps(&a.range, &shape))) {
                return Err(GraphError::DuplicateAccess { pass: name(), resource: rname() });
            }
            if !a.access.is_write() {
                if a.version == 0 && !r.external() {
                    return Err(GraphError::ReadBeforeWrite { pass: name(), resource: rname() });
                }
                if a.version != latest[a.resource as usize] {
                    return Err(GraphError::StaleRead { pass: name(), resource: rname(), version: a.version, latest: latest[a.resource as usize] });
                }
            }
        }
        for a in p.accesses.iter().filter(|a| a.access.is_write()) {
            latest[a.resource as usize] = a.version;
            producer.insert((a.resource, a.version), pi);
        }
    }
    // Cull: walk back from exports, side-effect passes and the last writes of resident images
    // (the next frame reads them).
    let mut live = vec![false; passes.len()];
    let mut work: Vec<usize> = passes.iter().enumerate().filter(|(_, p)| p.side_effect).map(|(i, _)| i).collect();
    for e in exports {
        if let Some(&p) = producer.get(&(e.resource, e.version)) {
            work.push(p);
        }
    }
    for (r, res) in resources.iter().enumerate() {
        if let ResourceKind::Resident(node) = &res.kind {
            if !node.previous {
                if let Some(&p) = producer.get(&(r as u32, latest[r])) {
                    work.push(p);
                }
            }
        }
    }
    while let Some(pi) = work.pop() {
        if std::mem::replace(&mut live[pi], true) {
            continue;
        }
        for a in &passes[pi].accesses {
            let needed = if a.access.is_write() {
                if write_keeps(a, shapes[a.resource as usize].as_ref()) { a.version.checked_sub(1) } else { None }
            } else {
                Some(a.version)
            };
            if let Some(v) = needed {
                if let Some(&p) = producer.get(&(a.resource, v)) {
                    if !live[p] {
                        work.push(p);
                    }
                }
            }
        }
    }
    let order: Vec<usize> = (0..passes.len()).filter(|&i| live[i]).collect();
    let culled: Vec<usize> = (0..passes.len()).filter(|&i| !live[i]).collect();

    // Usage inference and lifetimes (positions in `order`).
    let mut usage = vec![vk::ImageUsageFlags::empty(); resources.len()];
    let mut buffer_usage = vec![vk::BufferUsageFlags::empty(); resources.len()];
    let mut first = vec![usize::MAX; resources.len()];
    let mut last = vec![0usize; resources.len()];
    let add_usage = |r: usize, a: Access, usage: &mut Vec<vk::ImageUsageFlags>, bu: &mut Vec<vk::BufferUsageFlags>| {
        if resources[r].is_buffer() {
            bu[r] |= a.buffer_usage();
        } else {
            usage[r] |= a.image_usage();
        }
    };
    for (pos, &pi) in order.iter().enumerate() {
        for a in &passes[pi].accesses {
            let r = a.resource as usize;
            add_usage(r, a.access, &mut usage, &mut buffer_usage);
            first[r] = first[r].min(pos);
            last[r] = last[r].max(pos);
        }
    }
    for e in exports {
        let r = e.resource as usize;
        if first[r] != usize::MAX {
            add_usage(r, e.access, &mut usage, &mut buffer_usage);
            last[r] = usize::MAX;
        }
    }
    // Invalid resident images that a live pass reads (or writes in part) before overwriting
    // them are cleared in the prologue.
    let mut clears = Vec::new();
    for (r, res) in resources.iter().enumerate() {
        let ResourceKind::Resident(node) = &res.kind else { continue };
        if node.valid || first[r] == usize::MAX {
            continue;
        }
        let needs = order.iter().flat_map(|&pi| passes[pi].accesses.iter()).filter(|a| a.resource as usize == r).find_map(|a| {
            if a.access.is_write() {
                (a.version == 1).then(|| write_keeps(a, shapes[r].as_ref()))
            } else {
                (a.version == 0).then_some(true)
            }
        });
        if needs == Some(true) {
            usage[r] |= vk::ImageUsageFlags::TRANSFER_DST;
            clears.push(r as u32);
        }
    }

    // Physical slots: imports and residents keep their own; transients with the same shape (or
    // buffer size) share a slot when their lifetimes do not overlap.
    let mut physical = vec![None; resources.len()];
    let mut slots: Vec<Slot> = Vec::new();
    let mut slot_free_after: Vec<usize> = Vec::new();
    let mut by_first: Vec<usize> = (0..resources.len()).filter(|&r| first[r] != usize::MAX).collect();
    by_first.sort_by_key(|&r| first[r]);
    for r in by_first {
        let own = |kind| Slot { kind, usage: usage[r], buffer_usage: buffer_usage[r] };
        let shared = match &resources[r].kind {
            ResourceKind::Imported(_) => Err(own(SlotKind::Imported { resource: r as u32 })),
            ResourceKind::Resident(_) => Err(own(SlotKind::Resident { resource: r as u32 })),
            ResourceKind::ImportedBuffer(_) => Err(own(SlotKind::ImportedBuffer { resource: r as u32 })),
            ResourceKind::Transient(d) => {
                let shape = d.shape(output);
                if shape.extent.width == 0 || shape.extent.height == 0 || shape.extent.depth == 0 {
                    return Err(GraphError::BadSize(resources[r].name.clone()));
                }
                Ok(SlotKind::Transient { shape })
            }
            ResourceKind::TransientBuffer(d) => {
                if d.size == 0 {
                    return Err(GraphError::BadSize(resources[r].name.clone()));
                }
                Ok(SlotKind::TransientBuffer { size: d.size })
            }
        };
        match shared {
            Err(slot) => {
                physical[r] = Some(slots.len() as u32);
                slots.push(slot);
                slot_free_after.push(usize::MAX);
            }
            Ok(kind) => {
                let reuse = (0..slots.len()).find(|&s| slots[s].kind == kind && slot_free_after[s] < first[r]);
                let s = match reuse {
                    Some(s) => s,
                    None => {
                        slots.push(Slot { kind, usage: vk::ImageUsageFlags::empty(), buffer_usage: vk::BufferUsageFlags::empty() });
                        slot_free_after.push(0);
                        slots.len() - 1
                    }
                };
                slots[s].usage |= usage[r];
                slots[s].buffer_usage |= buffer_usage[r];
                slot_free_after[s] = last[r];
                physical[r] = Some(s as u32);
            }
        }
    }

    // Initial states, per physical slot and subresource.
    let mut state: Vec<SlotState> = slots
        .iter()
        .map(|slot| {
            let (mips, n) = match slot.kind {
                SlotKind::Transient { shape } => (shape.mip_levels, shape.subresources()),
                SlotKind::Imported { resource } | SlotKind::Resident { resource } => {
                    let s = shapes[resource as usize].unwrap_or_else(unit_shape);
                    (s.mip_levels, s.subresources())
                }
                _ => (1, 1),
            };
            SlotState { mips, subs: vec![(None, SubState::default()); n] }
        })
        .collect();
    for (s, slot) in slots.iter().enumerate() {
        match slot.kind {
            SlotKind::Imported { resource } => {
                if let ResourceKind::Imported(i) = &resources[resource as usize].kind {
                    let st = entry_state(i.initial_layout, i.initial_stages, i.initial_access);
                    state[s].subs.iter_mut().for_each(|x| *x = (Some(resource), st));
                }
            }
            SlotKind::ImportedBuffer { resource } => {
                if let ResourceKind::ImportedBuffer(b) = &resources[resource as usize].kind {
                    use super::resource::BufferOrigin;
                    let st = match b.origin {
                        BufferOrigin::Given { stages, access } => entry_state(vk::ImageLayout::UNDEFINED, stages, access),
                        BufferOrigin::Carried(st) => st,
                        // Unknown history: everything before may have written it.
                        BufferOrigin::Tracked => SubState { write_stages: vk::PipelineStageFlags2::ALL_COMMANDS, write_access: vk::AccessFlags2::MEMORY_WRITE, ..Default::default() },
                    };
                    state[s].subs[0] = (Some(resource), st);
                }
            }
            SlotKind::Resident { resource } => {
                if let ResourceKind::Resident(node) = &resources[resource as usize].kind {
                    for (i, sub) in state[s].subs.iter_mut().enumerate() {
                        let mut st = node.initial.get(i).copied().unwrap_or_default();
                        if !node.valid {
                            // Contents discarded; earlier accesses still have to finish first.
                            st.layout = vk::ImageLayout::UNDEFINED;
                        }
                        *sub = (Some(resource), st);
                    }
                }
            }
            _ => {}
        }
    }
    // Prologue: clear invalid resident images that are read.
    let mut prologue = Vec::new();
    let clear_info = AccessInfo { stages: vk::PipelineStageFlags2::CLEAR, access: vk::AccessFlags2::TRANSFER_WRITE, layout: vk::ImageLayout::TRANSFER_DST_OPTIMAL };
    for &r in &clears {
        let Some(s) = physical[r as usize] else { continue };
        let shape = shapes[r as usize].unwrap_or_else(unit_shape);
        prologue.extend(access_barriers(&mut state[s as usize], r, clear_info, true, true, (0, shape.mip_levels, 0, shape.layers), false));
    }
    // Barriers, tracked per physical slot and subresource.
    let mut compiled = Vec::with_capacity(order.len());
    for &pi in &order {
        let p = &passes[pi];
        let mut barriers = Vec::new();
        for a in &p.accesses {
            let Some(s) = physical[a.resource as usize] else { continue };
            let buffer = resources[a.resource as usize].is_buffer();
            let shape = shapes[a.resource as usize].unwrap_or_else(unit_shape);
            let Some(range) = a.range.resolve(&shape) else { continue };
            let info = access_info(a.access, p.kind, buffer);
            // A full overwrite discards the old contents (transition from UNDEFINED).
            let discard = a.access.is_write() && !write_keeps(a, shapes[a.resource as usize].as_ref());
            barriers.extend(access_barriers(&mut state[s as usize], a.resource, info, a.access.is_write(), discard, range, buffer));
        }
        compiled.push(CompiledPass { pass: pi, barriers });
    }
    let mut final_barriers = Vec::new();
    for e in exports {
        let Some(s) = physical[e.resource as usize] else { continue };
        let buffer = resources[e.resource as usize].is_buffer();
        let info = access_info(e.access, PassKind::Graphics, buffer);
        let shape = shapes[e.resource as usize].unwrap_or_else(unit_shape);
        // Exports change layouts and publish the last writes; the consumer (present engine,
        // next frame, host) synchronises through semaphores / fences, or is covered by the
        // export's own stages.
        let st = &mut state[s as usize];
        let mut runs: Vec<BarrierDesc> = Vec::new();
        for l in 0..shape.layers {
            for m in 0..shape.mip_levels {
                let i = (l * st.mips + m) as usize;
                let Some((_, sub)) = st.subs.get_mut(i) else { continue };
                let layout = if buffer { vk::ImageLayout::UNDEFINED } else { info.layout };
                if sub.layout == layout && sub.write_stages.is_empty() {
                    continue;
                }
                let b = BarrierDesc {
                    resource: e.resource,
                    src_stages: sub.write_stages | sub.read_stages,
                    src_access: sub.write_access,
                    old_layout: sub.layout,
                    dst_stages: info.stages,
                    dst_access: info.access,
                    new_layout: layout,
                    mips: (m, 1),
                    layers: (l, 1),
                    buffer,
                };
                // The export's consumer has seen the write; later reads in its stages need nothing.
                *sub = SubState { layout, read_stages: info.stages, ..Default::default() };
                push_merged(&mut runs, b);
            }
        }
        final_barriers.extend(runs);
    }
    // What resident images and imported buffers are left as.
    let mut resident_final = Vec::new();
    let mut buffer_final = Vec::new();
    for (r, res) in resources.iter().enumerate() {
        let Some(s) = physical[r] else { continue };
        match &res.kind {
            ResourceKind::Resident(_) => {
                let written = order.iter().any(|&pi| passes[pi].accesses.iter().any(|a| a.resource as usize == r && a.access.is_write()));
                resident_final.push(ResidentFinal {
                    resource: r as u32,
                    states: state[s as usize].subs.iter().map(|(_, st)| *st).collect(),
                    written,
                    cleared: clears.contains(&(r as u32)),
                });
            }
            ResourceKind::ImportedBuffer(_) => buffer_final.push((r as u32, state[s as usize].subs[0].1)),
            _ => {}
        }
    }
    Ok(Compiled { passes: compiled, culled, usage, buffer_usage, physical, slots, prologue, clears, final_barriers, resident_final, buffer_final })
}

/// The state an import enters with: last touched by `stages`; with no `access` to make
/// visible, they were readers (later reads need nothing, writes and layout changes wait for them).
fn entry_state(layout: vk::ImageLayout, stages: vk::PipelineStageFlags2, access: vk::AccessFlags2) -> SubState {
    if access.is_empty() {
        SubState { layout, read_stages: stages, ..Default::default() }
    } else {
        SubState { layout, write_stages: stages, write_access: access, ..Default::default() }
    }
}

/// Stages, access mask and layout of an access (buffers have no layout).
fn access_info(a: Access, kind: PassKind, buffer: bool) -> AccessInfo {
    let mut info = a.info(kind);
    if buffer {
        info.layout = vk::ImageLayout::UNDEFINED;
    }
    info
}

/// Merges `b` into the last barrier when it continues it along the mips of one layer, or into
/// an earlier one when it repeats the same mips on the next layer.
fn push_merged(out: &mut Vec<BarrierDesc>, b: BarrierDesc) {
    let same = |x: &BarrierDesc| {
        (x.resource, x.src_stages, x.src_access, x.old_layout, x.dst_stages, x.dst_access, x.new_layout)
            == (b.resource, b.src_stages, b.src_access, b.old_layout, b.dst_stages, b.dst_access, b.new_layout)
    };
    if let Some(x) = out.last_mut() {
        if same(x) && x.layers == b.layers && x.mips.0 + x.mips.1 == b.mips.0 {
            x.mips.1 += b.mips.1;
            return;
        }
    }
    out.push(b);
}

/// Barriers for one access to `range` (base mip, mips, base layer, layers) of a slot.
fn access_barriers(st: &mut SlotState, resource: u32, info: AccessInfo, write: bool, discard: bool, range: (u32, u32, u32, u32), buffer: bool) -> Vec<BarrierDesc> {
    let (m0, mc, l0, lc) = range;
    let mut per_layer: Vec<Vec<BarrierDesc>> = Vec::new();
    for l in l0..l0 + lc {
        let mut runs = Vec::new();
        for m in m0..m0 + mc {
            let i = (l * st.mips + m) as usize;
            let Some((owner, sub)) = st.subs.get_mut(i) else { continue };
            if let Some(k) = transition(sub, owner, resource, info, write, discard, buffer) {
                push_merged(
                    &mut runs,
                    BarrierDesc {
                        resource,
                        src_stages: k.0,
                        src_access: k.1,
                        old_layout: k.2,
                        dst_stages: k.3,
                        dst_access: k.4,
                        new_layout: k.5,
                        mips: (m, 1),
                        layers: (l, 1),
                        buffer,
                    },
                );
            }
        }
        per_layer.push(runs);
    }
    // Merge identical mip runs of consecutive layers.
    let mut out: Vec<BarrierDesc> = Vec::new();
    for runs in per_layer {
        for b in runs {
            let found = out.iter_mut().find(|x| {
                (x.src_stages, x.src_access, x.old_layout, x.dst_stages, x.dst_access, x.new_layout, x.mips) == (b.src_stages, b.src_access, b.old_layout, b.dst_stages, b.dst_access, b.new_layout, b.mips)
                    && x.layers.0 + x.layers.1 == b.layers.0
            });
            match found {
                Some(x) => x.layers.1 += 1,
                None => out.push(b),
            }
        }
    }
    out
}

fn transition(st: &mut SubState, owner: &mut Option<u32>, resource: u32, info: AccessInfo, write: bool, discard: bool, buffer: bool) -> Option<Key> {
    let new_owner = *owner != Some(resource);
    let old_layout = if new_owner || buffer || discard { vk::ImageLayout::UNDEFINED } else { st.layout };
    *owner = Some(resource);
    let layout_change = !buffer && (new_owner || old_layout != info.layout);
    if write || layout_change {
        // WAW / WAR / layout transition: wait for the last write and every read since.
        let src_stages = st.write_stages | st.read_stages;
        let src_access = st.write_access;
        st.layout = info.layout;
        if write {
            st.write_stages = info.stages;
            st.write_access = info.access;
            st.read_stages = vk::PipelineStageFlags2::empty();
            st.visible = vk::PipelineStageFlags2::empty();
        } else {
            st.read_stages |= info.stages;
            st.visible |= info.stages;
        }
        if !layout_change && src_stages.is_empty() {
            return None;
        }
        return Some((src_stages, src_access, old_layout, info.stages, info.access, info.layout));
    }
    // Read in the same layout: a barrier only if the last write is not yet visible to these stages.
    let needs = !st.write_stages.is_empty() && !st.visible.contains(info.stages);
    let b = needs.then_some((st.write_stages, st.write_access, old_layout, info.stages, info.access, info.layout));
    st.visible |= info.stages;
    st.read_stages |= info.stages;
    b
}
