//! Graph compilation: pure (no GPU). Culls passes nothing exported depends on, infers usage
//! flags, assigns physical images (transients with equal descriptions and disjoint lifetimes
//! share one), and derives one batch of sync2 barriers per pass.
use super::builder::{Export, PassNode};
use super::resource::{ResourceKind, ResourceNode};
use ash::vk;
use std::collections::HashMap;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GraphError {
    #[error("pass '{pass}' reads '{resource}' before any pass writes it")]
    ReadBeforeWrite { pass: String, resource: String },
    #[error("pass '{pass}' reads '{resource}' version {version}, but version {latest} was written before it")]
    StaleRead { pass: String, resource: String, version: u32, latest: u32 },
    #[error("pass '{pass}' accesses '{resource}' more than once")]
    DuplicateAccess { pass: String, resource: String },
    #[error("graph resource '{0}' has an invalid size")]
    BadSize(String),
}

/// A barrier on one graph resource (the executor turns it into a `VkImageMemoryBarrier2`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BarrierDesc {
    pub resource: u32,
    pub src_stages: vk::PipelineStageFlags2,
    pub src_access: vk::AccessFlags2,
    pub old_layout: vk::ImageLayout,
    pub dst_stages: vk::PipelineStageFlags2,
    pub dst_access: vk::AccessFlags2,
    pub new_layout: vk::ImageLayout,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SlotKind {
    Transient { format: vk::Format, extent: vk::Extent2D },
    Imported { resource: u32 },
}

/// A physical image: one transient description (possibly shared by several resources) or an import.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Slot {
    pub kind: SlotKind,
    pub usage: vk::ImageUsageFlags,
}

#[derive(Clone, Debug)]
pub struct CompiledPass {
    pub pass: usize,
    /// Recorded as one `vkCmdPipelineBarrier2` before the pass.
    pub barriers: Vec<BarrierDesc>,
}

#[derive(Clone, Debug)]
pub struct Compiled {
    /// Live passes in submission order.
    pub passes: Vec<CompiledPass>,
    pub culled: Vec<usize>,
    /// Inferred usage per resource (empty for unused ones).
    pub usage: Vec<vk::ImageUsageFlags>,
    /// Physical slot per resource (None when no live pass touches it).
    pub physical: Vec<Option<u32>>,
    pub slots: Vec<Slot>,
    /// Transitions into the exported states, after the last pass.
    pub final_barriers: Vec<BarrierDesc>,
}

impl Compiled {
    pub fn is_live(&self, pass: usize) -> bool {
        self.passes.iter().any(|p| p.pass == pass)
    }

    /// Bytes of all transient physical images (after aliasing; one mip, no padding).
    pub fn transient_bytes(&self) -> u64 {
        self.slots
            .iter()
            .map(|s| match s.kind {
                SlotKind::Transient { format, extent } => extent.width as u64 * extent.height as u64 * crate::vk::image::format_bytes(format) as u64,
                SlotKind::Imported { .. } => 0,
            })
            .sum()
    }
}

#[derive(Clone, Copy, Default)]
struct State {
    owner: Option<u32>,
    layout: vk::ImageLayout,
    write_stages: vk::PipelineStageFlags2,
    write_access: vk::AccessFlags2,
    read_stages: vk::PipelineStageFlags2,
    /// Stages the last write has been made visible to.
    visible: vk::PipelineStageFlags2,
}

pub fn compile(resources: &[ResourceNode], passes: &[PassNode], exports: &[Export], output: vk::Extent2D) -> Result<Compiled, GraphError> {
    // Validate: no duplicate access, reads of written versions only, no stale reads.
    let mut latest = vec![0u32; resources.len()];
    let mut producer: HashMap<(u32, u32), usize> = HashMap::new();
    for (pi, p) in passes.iter().enumerate() {
        for (ai, a) in p.accesses.iter().enumerate() {
            if p.accesses[..ai].iter().any(|b| b.resource == a.resource) {
                return Err(GraphError::DuplicateAccess { pass: p.name.clone(), resource: resources[a.resource as usize].name.clone() });
            }
            let r = &resources[a.resource as usize];
            if a.access.is_write() {
                latest[a.resource as usize] = a.version;
                producer.insert((a.resource, a.version), pi);
            } else {
                let imported = matches!(r.kind, ResourceKind::Imported(_));
                if a.version == 0 && !imported {
                    return Err(GraphError::ReadBeforeWrite { pass: p.name.clone(), resource: r.name.clone() });
                }
                if a.version != latest[a.resource as usize] {
                    return Err(GraphError::StaleRead {
                        pass: p.name.clone(),
                        resource: r.name.clone(),
                        version: a.version,
                        latest: latest[a.resource as usize],
                    });
                }
            }
        }
    }
    // Cull: walk back from exports and side-effect passes.
    let mut live = vec![false; passes.len()];
    let mut work: Vec<usize> = passes.iter().enumerate().filter(|(_, p)| p.side_effect).map(|(i, _)| i).collect();
    for e in exports {
        if let Some(&p) = producer.get(&(e.resource, e.version)) {
            work.push(p);
        }
    }
    while let Some(pi) = work.pop() {
        if std::mem::replace(&mut live[pi], true) {
            continue;
        }
        for a in &passes[pi].accesses {
            let needed = if a.access.is_write() {
                if a.preserves { a.version.checked_sub(1) } else { None }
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
    let mut first = vec![usize::MAX; resources.len()];
    let mut last = vec![0usize; resources.len()];
    for (pos, &pi) in order.iter().enumerate() {
        for a in &passes[pi].accesses {
            let r = a.resource as usize;
            usage[r] |= a.access.image_usage();
            first[r] = first[r].min(pos);
            last[r] = last[r].max(pos);
        }
    }
    for e in exports {
        let r = e.resource as usize;
        if first[r] != usize::MAX {
            usage[r] |= e.access.image_usage();
            last[r] = usize::MAX;
        }
    }

    // Physical slots: imports keep their own; transients with the same format and extent share a
    // slot when their lifetimes do not overlap.
    let mut physical = vec![None; resources.len()];
    let mut slots: Vec<Slot> = Vec::new();
    let mut slot_free_after: Vec<usize> = Vec::new();
    let mut by_first: Vec<usize> = (0..resources.len()).filter(|&r| first[r] != usize::MAX).collect();
    by_first.sort_by_key(|&r| first[r]);
    for r in by_first {
        match &resources[r].kind {
            ResourceKind::Imported(_) => {
                physical[r] = Some(slots.len() as u32);
                slots.push(Slot { kind: SlotKind::Imported { resource: r as u32 }, usage: usage[r] });
                slot_free_after.push(usize::MAX);
            }
            ResourceKind::Transient(d) => {
                let extent = d.size.resolve(output);
                if extent.width == 0 || extent.height == 0 {
                    return Err(GraphError::BadSize(resources[r].name.clone()));
                }
                let kind = SlotKind::Transient { format: d.format, extent };
                let reuse = (0..slots.len()).find(|&s| slots[s].kind == kind && slot_free_after[s] < first[r]);
                let s = match reuse {
                    Some(s) => s,
                    None => {
                        slots.push(Slot { kind, usage: vk::ImageUsageFlags::empty() });
                        slot_free_after.push(0);
                        slots.len() - 1
                    }
                };
                slots[s].usage |= usage[r];
                slot_free_after[s] = last[r];
                physical[r] = Some(s as u32);
            }
        }
    }

    // Barriers, tracked per physical slot.
    let mut state = vec![State::default(); slots.len()];
    for (s, slot) in slots.iter().enumerate() {
        if let SlotKind::Imported { resource } = slot.kind {
            if let ResourceKind::Imported(i) = &resources[resource as usize].kind {
                state[s] = State {
                    owner: Some(resource),
                    layout: i.initial_layout,
                    write_stages: i.initial_stages,
                    write_access: i.initial_access,
                    read_stages: vk::PipelineStageFlags2::empty(),
                    visible: vk::PipelineStageFlags2::empty(),
                };
            }
        }
    }
    let mut compiled = Vec::with_capacity(order.len());
    for &pi in &order {
        let p = &passes[pi];
        let mut barriers = Vec::new();
        for a in &p.accesses {
            let Some(s) = physical[a.resource as usize] else { continue };
            let info = a.access.info(p.kind);
            if let Some(b) = transition(&mut state[s as usize], a.resource, info, a.access.is_write()) {
                barriers.push(b);
            }
        }
        compiled.push(CompiledPass { pass: pi, barriers });
    }
    let mut final_barriers = Vec::new();
    for e in exports {
        let Some(s) = physical[e.resource as usize] else { continue };
        let info = e.access.info(crate::vk::PassKind::Graphics);
        let st = &mut state[s as usize];
        // Exports only change layout or publish the last write; the consumer (present engine,
        // next frame) synchronises through semaphores/fences.
        if st.layout != info.layout || !st.write_stages.is_empty() {
            final_barriers.push(BarrierDesc {
                resource: e.resource,
                src_stages: st.write_stages | st.read_stages,
                src_access: st.write_access,
                old_layout: st.layout,
                dst_stages: info.stages,
                dst_access: info.access,
                new_layout: info.layout,
            });
            st.layout = info.layout;
        }
    }
    Ok(Compiled { passes: compiled, culled, usage, physical, slots, final_barriers })
}

fn transition(st: &mut State, resource: u32, info: crate::vk::AccessInfo, write: bool) -> Option<BarrierDesc> {
    let new_owner = st.owner != Some(resource);
    let old_layout = if new_owner { vk::ImageLayout::UNDEFINED } else { st.layout };
    st.owner = Some(resource);
    let layout_change = new_owner || old_layout != info.layout;
    let barrier = |_st: &State, src_stages, src_access| BarrierDesc {
        resource,
        src_stages,
        src_access,
        old_layout,
        dst_stages: info.stages,
        dst_access: info.access,
        new_layout: info.layout,
    };
    if write || layout_change {
        // WAW / WAR / layout transition: wait for the last write and every read since.
        let b = barrier(st, st.write_stages | st.read_stages, st.write_access);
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
        return Some(b);
    }
    // Read in the same layout: a barrier only if the last write is not yet visible to these stages.
    let needs = !st.write_stages.is_empty() && !st.visible.contains(info.stages);
    let b = needs.then(|| barrier(st, st.write_stages, st.write_access));
    st.visible |= info.stages;
    st.read_stages |= info.stages;
    b
}
