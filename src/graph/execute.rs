//! Graph execution: resolves physical images and buffers (per-frame pools, imports, resident
//! history / persistent images), then per live pass records one batched sync2 barrier (image
//! and buffer barriers together), a debug label, a timestamp pair, dynamic rendering for
//! attachments, and the pass's own commands. Carries the states of resident images and
//! tracked imported buffers from frame to frame.
use super::builder::{Clear, Graph, PassNode};
use super::compile::{compile, BarrierDesc, Compiled, SlotKind};
use super::pass_id::PassId;
use super::pool::ImagePool;
use super::report::GraphReport;
use super::resident::{ResidentSnapshot, ResidentTable};
use super::resource::{Buffer, BufferOrigin, Handle, Image, ImageRange, ImageShape, ResidentKind, ResourceKind, SubState};
use crate::shaders::Binding;
use crate::vk::{Access, Attachment, BufferRef, Descriptor, GfxError, GfxResult, Gpu, ImageView, Pipeline, Recorder, Sampler, SamplerInfo, TimestampPool, MAX_TIMED_PASSES};
use ash::vk;
use std::collections::HashMap;

/// A graph image as a pass sees it.
#[derive(Clone, Copy, Debug)]
pub struct ResolvedImage {
    pub image: vk::Image,
    /// A view of every subresource.
    pub view: vk::ImageView,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    pub shape: ImageShape,
}

pub struct PassContext<'r, 'g> {
    pub rec: &'r mut Recorder<'g>,
    pub pass: PassId,
    pub name: &'r str,
    images: &'r [Option<ResolvedImage>],
    buffers: &'r [Option<BufferRef>],
    descriptors: Vec<(Binding, Descriptor)>,
    /// Render area of the pass's attachments (or the graph output for compute passes).
    pub extent: vk::Extent2D,
}

impl<'r, 'g> PassContext<'r, 'g> {
    pub fn image(&self, h: &Handle<Image>) -> GfxResult<ResolvedImage> {
        self.images
            .get(h.id as usize)
            .copied()
            .flatten()
            .ok_or_else(|| GfxError::Invalid(format!("pass '{}' uses an image it did not declare", self.name)))
    }

    /// A graph buffer this pass declared (for indirect draws, copies, fills, vertex binds).
    pub fn buffer(&self, h: &Handle<Buffer>) -> GfxResult<BufferRef> {
        self.buffers
            .get(h.id as usize)
            .copied()
            .flatten()
            .ok_or_else(|| GfxError::Invalid(format!("pass '{}' uses a buffer it did not declare", self.name)))
    }

    /// A full-screen triangle with `p` (see `GraphicsDesc::fullscreen`): bind, push constants
    /// (if the shaders declare any), draw.
    pub fn draw_fullscreen(&mut self, p: &Pipeline, push: &[u8]) -> GfxResult<()> {
        self.bind(p)?;
        if p.interface.push_size > 0 || !push.is_empty() {
            self.rec.push_constants(p, push)?;
        }
        self.rec.draw(3, 1);
        Ok(())
    }

    /// Binds `p` and pushes set 0 from the pass's declared bindings, each checked against the
    /// pipeline's reflection (set, binding, GLSL name and descriptor type).
    pub fn bind(&mut self, p: &Pipeline) -> GfxResult<()> {
        self.rec.bind_pipeline(p);
        let Some(set0) = p.interface.sets.get(&0) else { return Ok(()) };
        let mut writes = Vec::new();
        for (b, d) in &self.descriptors {
            if b.set != 0 {
                continue;
            }
            match set0.get(&b.binding) {
                Some(r) if r.name == b.name => writes.push((b.binding, *d)),
                Some(r) => {
                    return Err(GfxError::Pipeline {
                        name: p.name.clone(),
                        reason: format!("pass '{}' binds '{}' at binding {}, the shader has '{}' there", self.name, b.name, b.binding, r.name),
                    })
                }
                None => {
                    return Err(GfxError::Pipeline {
                        name: p.name.clone(),
                        reason: format!("pass '{}' binds '{}' at binding {}, the shader has nothing there", self.name, b.name, b.binding),
                    })
                }
            }
        }
        self.rec.push_descriptors(p, 0, &writes)
    }
}

/// The GPU images of one resident resource (two for a history, one for a persistent image).
struct ResidentGpu {
    shape: ImageShape,
    usage: vk::ImageUsageFlags,
    images: Vec<crate::vk::Image>,
}

/// Owns what execution needs across frames: per-frame pools, samplers, timestamp pools, the
/// resident (history / persistent) images and the carried states of tracked buffers.
pub struct Executor {
    gpu: Gpu,
    pools: Vec<ImagePool>,
    samplers: HashMap<SamplerInfo, Sampler>,
    timestamps: Vec<TimestampPool>,
    /// Pass of each timestamp pair written per frame slot.
    labels: Vec<Vec<PassId>>,
    /// Per-range views made for each frame slot (released when the slot's fence signalled).
    views: Vec<Vec<ImageView>>,
    /// Per-pass GPU milliseconds of the last frame read back per slot.
    pub timings: Vec<(PassId, f64)>,
    /// Passes culled in the last executed graph.
    pub last_culled: Vec<PassId>,
    /// CPU milliseconds spent recording each pass of the last executed graph.
    pub cpu_timings: Vec<(PassId, f64)>,
    resident: ResidentTable,
    resident_gpu: HashMap<String, ResidentGpu>,
    buffer_states: HashMap<vk::Buffer, SubState>,
    /// Keep a `GraphReport` of every executed graph in `last_report` (`voxen graph`, the UI).
    pub capture: bool,
    pub last_report: Option<GraphReport>,
}

impl Executor {
    pub fn new(gpu: &Gpu, frames_in_flight: usize) -> GfxResult<Self> {
        let mut timestamps = Vec::new();
        for i in 0..frames_in_flight {
            timestamps.push(TimestampPool::new(gpu, &format!("graph.timestamps{i}"))?);
        }
        Ok(Self {
            gpu: gpu.clone(),
            pools: (0..frames_in_flight).map(|_| ImagePool::default()).collect(),
            samplers: HashMap::new(),
            timestamps,
            labels: vec![Vec::new(); frames_in_flight],
            views: (0..frames_in_flight).map(|_| Vec::new()).collect(),
            timings: Vec::new(),
            last_culled: Vec::new(),
            cpu_timings: Vec::new(),
            resident: ResidentTable::default(),
            resident_gpu: HashMap::new(),
            buffer_states: HashMap::new(),
            capture: false,
            last_report: None,
        })
    }

    /// A graph for this executor: its history / persistent resources know what they hold.
    pub fn graph<'a>(&self, output: vk::Extent2D) -> Graph<'a> {
        Graph::with_resident(output, self.snapshot())
    }

    pub fn snapshot(&self) -> ResidentSnapshot {
        self.resident.snapshot()
    }

    /// Forgets the contents of a history / persistent resource (a setting changed what it
    /// means): its next read gives zeros and `Graph::persistent` reports it fresh.
    pub fn invalidate(&mut self, name: &str) {
        self.resident.invalidate(name);
    }

    pub fn invalidate_all(&mut self) {
        self.resident.invalidate_all();
    }

    /// Releases a resident resource's images (destroyed once the frames using them are done).
    pub fn release(&mut self, name: &str) {
        self.resident.remove(name);
        self.resident_gpu.remove(name);
    }

    /// Call after the fence of the frame that last used `slot` signalled.
    pub fn frame_finished(&mut self, slot: usize, frame: u64) {
        if let (Some(t), Some(labels)) = (self.timestamps.get(slot), self.labels.get(slot)) {
            let ms = t.read_indexed(labels.len());
            if !ms.is_empty() {
                self.timings = ms.into_iter().map(|(i, ms)| (labels[i], ms)).collect();
            }
        }
        if let Some(p) = self.pools.get_mut(slot) {
            p.end_frame(frame);
        }
        if let Some(v) = self.views.get_mut(slot) {
            v.clear();
        }
    }

    pub fn images_created(&self) -> usize {
        self.pools.iter().map(ImagePool::created).sum()
    }

    /// GPU milliseconds of `pass` in the last read-back frame.
    pub fn timing(&self, pass: PassId) -> Option<f64> {
        self.timings.iter().find(|(p, _)| *p == pass).map(|(_, t)| *t)
    }

    fn sampler(&mut self, s: SamplerInfo) -> GfxResult<vk::Sampler> {
        if let Some(x) = self.samplers.get(&s) {
            return Ok(x.raw);
        }
        let x = Sampler::new(&self.gpu, &format!("graph.sampler{}", self.samplers.len()), s)?;
        let raw = x.raw;
        self.samplers.insert(s, x);
        Ok(raw)
    }

    /// Makes sure every resident resource the compiled graph uses has GPU images of its shape
    /// with the usage it needs. Returns whether an existing entry had to be recreated (its
    /// contents and states are gone: the graph must be compiled again).
    fn ensure_resident(&mut self, graph: &Graph, compiled: &Compiled) -> GfxResult<bool> {
        let mut needed: HashMap<String, (ResidentKind, ImageShape, vk::ImageUsageFlags)> = HashMap::new();
        for (r, res) in graph.resources.iter().enumerate() {
            let ResourceKind::Resident(node) = &res.kind else { continue };
            let shape = node.desc.shape(graph.output);
            let e = needed.entry(node.key.clone()).or_insert((node.kind, shape, vk::ImageUsageFlags::TRANSFER_DST));
            e.2 |= compiled.usage[r];
        }
        let mut recreated = false;
        for (key, (kind, shape, usage)) in needed {
            let ok = self.resident_gpu.get(&key).is_some_and(|g| g.shape == shape && g.usage.contains(usage));
            if ok {
                continue;
            }
            let old = self.resident_gpu.remove(&key);
            // Every usage the format supports: a later frame may use the image in another way,
            // and recreating it would lose its contents.
            let mut extra = self.gpu.supported_usage(shape.format);
            if shape.ty == vk::ImageType::TYPE_3D {
                extra &= !(vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT);
            }
            let usage = usage | extra | old.as_ref().filter(|g| g.shape == shape).map(|g| g.usage).unwrap_or_default();
            let n = if kind == ResidentKind::History { 2 } else { 1 };
            let mut images = Vec::new();
            for i in 0..n {
                let name = if n == 2 { format!("{key}.{i}") } else { key.clone() };
                images.push(crate::vk::Image::new(&self.gpu, &name, shape.info(usage))?);
            }
            if self.resident.get(&key).is_some_and(|e| e.shape == shape) {
                log::warn!("graph: resident '{key}' recreated for a new usage ({usage:?}): its contents are lost");
                recreated = true;
            }
            self.resident.remove(&key);
            self.resident_gpu.insert(key, ResidentGpu { shape, usage, images });
        }
        Ok(recreated)
    }

    /// Compiles `graph` as `execute` would (resident and tracked-buffer states filled in), for
    /// inspection without recording.
    pub fn compile(&self, graph: &mut Graph<'_>) -> GfxResult<Compiled> {
        self.prepare(graph);
        compile(&graph.resources, &graph.passes, &graph.exports, graph.output).map_err(|e| GfxError::Invalid(e.to_string()))
    }

    fn prepare(&self, graph: &mut Graph<'_>) {
        self.resident.prepare(&mut graph.resources, graph.output);
        for r in &mut graph.resources {
            if let ResourceKind::ImportedBuffer(b) = &mut r.kind {
                if b.origin == BufferOrigin::Tracked {
                    if let Some(st) = self.buffer_states.get(&b.buffer) {
                        b.origin = BufferOrigin::Carried(*st);
                    }
                }
            }
        }
    }

    /// Compiles and records `graph` into `rec`, using the pools of frame `slot`.
    pub fn execute(&mut self, mut graph: Graph<'_>, rec: &mut Recorder, slot: usize) -> GfxResult<Compiled> {
        let mut compiled = self.compile(&mut graph)?;
        if self.ensure_resident(&graph, &compiled)? {
            compiled = self.compile(&mut graph)?;
            self.ensure_resident(&graph, &compiled)?;
        }
        self.last_culled = compiled.culled.iter().map(|&i| graph.passes[i].id).collect();
        if self.capture {
            self.last_report = Some(GraphReport::new(&graph, &compiled));
        }
        let gpu = self.gpu.clone();
        // Resolve physical resources.
        let mut slot_images: Vec<Option<ResolvedImage>> = Vec::with_capacity(compiled.slots.len());
        let mut slot_buffers: Vec<Option<BufferRef>> = Vec::with_capacity(compiled.slots.len());
        for (si, s) in compiled.slots.iter().enumerate() {
            let first_name = || graph.resources.iter().zip(&compiled.physical).find(|(_, p)| **p == Some(si as u32)).map(|(r, _)| r.name.clone()).unwrap_or_default();
            let (img, buf) = match s.kind {
                SlotKind::Imported { resource } => match &graph.resources[resource as usize].kind {
                    ResourceKind::Imported(i) => (Some(ResolvedImage { image: i.image, view: i.view, format: i.shape.format, extent: i.shape.extent2d(), shape: i.shape }), None),
                    _ => return Err(GfxError::Invalid("imported slot on another resource".into())),
                },
                SlotKind::Resident { resource } => match &graph.resources[resource as usize].kind {
                    ResourceKind::Resident(node) => {
                        let g = self.resident_gpu.get(&node.key).ok_or_else(|| GfxError::Invalid(format!("resident '{}' has no images", node.key)))?;
                        let i = &g.images[(node.index as usize).min(g.images.len() - 1)];
                        (Some(ResolvedImage { image: i.raw, view: i.view, format: g.shape.format, extent: g.shape.extent2d(), shape: g.shape }), None)
                    }
                    _ => return Err(GfxError::Invalid("resident slot on another resource".into())),
                },
                SlotKind::Transient { shape } => {
                    let (image, view) = self.pools[slot].acquire(&gpu, &first_name(), shape, s.usage)?;
                    (Some(ResolvedImage { image, view, format: shape.format, extent: shape.extent2d(), shape }), None)
                }
                SlotKind::TransientBuffer { size } => {
                    let raw = self.pools[slot].acquire_buffer(&gpu, &first_name(), size, s.buffer_usage)?;
                    (None, Some(BufferRef::new(raw, 0, size)))
                }
                SlotKind::ImportedBuffer { resource } => match &graph.resources[resource as usize].kind {
                    ResourceKind::ImportedBuffer(b) => (None, Some(BufferRef::new(b.buffer, 0, b.size))),
                    _ => return Err(GfxError::Invalid("imported buffer slot on another resource".into())),
                },
            };
            slot_images.push(img);
            slot_buffers.push(buf);
        }
        let images: Vec<Option<ResolvedImage>> = compiled.physical.iter().map(|p| p.and_then(|s| slot_images[s as usize])).collect();
        let buffers: Vec<Option<BufferRef>> = compiled.physical.iter().map(|p| p.and_then(|s| slot_buffers[s as usize])).collect();
        let ts = self.timestamps.get(slot).map(|t| t.raw);
        let timed = self.gpu.device().features.timestamps;
        if let (Some(pool), true) = (ts, timed) {
            rec.reset_queries(pool, 0, MAX_TIMED_PASSES * 2);
        }
        // Prologue: clear resident images whose contents are invalid and read.
        if !compiled.clears.is_empty() {
            let (ib, bb) = barriers(&compiled.prologue, &images, &buffers);
            rec.barrier(&ib, &bb, &[]);
            rec.begin_label(&PassId::HistoryClear.to_string(), [0.5, 0.5, 0.5, 1.0]);
            for &r in &compiled.clears {
                if let Some(img) = images[r as usize] {
                    rec.clear_image_zero(img.image, img.format, img.shape.mip_levels, img.shape.layers);
                }
            }
            rec.end_label();
        }
        let mut labels = Vec::new();
        self.cpu_timings.clear();
        for cp in &compiled.passes {
            let t0 = std::time::Instant::now();
            let node = graph.passes[cp.pass].clone();
            let name = node.name();
            let record = graph.records[cp.pass].take();
            let (ib, bb) = barriers(&cp.barriers, &images, &buffers);
            rec.barrier(&ib, &bb, &[]);
            rec.begin_label(&name, [0.3, 0.6, 0.9, 1.0]);
            let index = labels.len() as u32;
            let timed_pass = timed && index < MAX_TIMED_PASSES;
            if let (Some(pool), true) = (ts, timed_pass) {
                rec.write_timestamp(pool, index * 2);
            }
            let descriptors = self.descriptors(&node, &images, &buffers, slot)?;
            let (colors, depth, extent) = self.attachments(&node, &images, graph.output, slot)?;
            let extent = node.render_area.unwrap_or(extent);
            let rendering = !colors.is_empty() || depth.is_some() || node.render_area.is_some();
            if rendering {
                rec.begin_rendering(extent, &colors, depth);
            }
            if let Some(f) = record {
                let mut ctx = PassContext { rec, pass: node.id, name: &name, images: &images, buffers: &buffers, descriptors, extent };
                f(&mut ctx)?;
            }
            if rendering {
                rec.end_rendering();
            }
            if let (Some(pool), true) = (ts, timed_pass) {
                rec.write_timestamp(pool, index * 2 + 1);
                labels.push(node.id);
            }
            rec.end_label();
            self.cpu_timings.push((node.id, t0.elapsed().as_secs_f64() * 1e3));
        }
        let (ib, bb) = barriers(&compiled.final_barriers, &images, &buffers);
        rec.barrier(&ib, &bb, &[]);
        if let Some(l) = self.labels.get_mut(slot) {
            *l = labels;
        }
        // Carry states to the next frame.
        for name in self.resident.finish(&graph.resources, &compiled, graph.output) {
            self.resident_gpu.remove(&name);
        }
        for (r, st) in &compiled.buffer_final {
            if let ResourceKind::ImportedBuffer(b) = &graph.resources[*r as usize].kind {
                self.buffer_states.insert(b.buffer, *st);
            }
        }
        if self.buffer_states.len() > 4096 {
            self.buffer_states.clear();
        }
        Ok(compiled)
    }

    /// The view of `range` of `img` (the image's own view when the range covers it).
    fn view(&mut self, img: &ResolvedImage, range: ImageRange, slot: usize) -> GfxResult<vk::ImageView> {
        if range.is_full(&img.shape) {
            return Ok(img.view);
        }
        let Some((m0, mc, l0, lc)) = range.resolve(&img.shape) else { return Ok(img.view) };
        let r = vk::ImageSubresourceRange { aspect_mask: crate::vk::aspect_of(img.format), base_mip_level: m0, level_count: mc, base_array_layer: l0, layer_count: lc };
        let v = ImageView::new(&self.gpu, "graph.view", img.image, img.shape.ty, img.format, r)?;
        let raw = v.raw;
        let n = self.views.len() - 1;
        self.views[slot.min(n)].push(v);
        Ok(raw)
    }

    fn descriptors(&mut self, node: &PassNode, images: &[Option<ResolvedImage>], buffers: &[Option<BufferRef>], slot: usize) -> GfxResult<Vec<(Binding, Descriptor)>> {
        let mut out = node.buffers.clone();
        for a in &node.accesses {
            let Some(b) = a.binding else { continue };
            if let Some(buf) = buffers[a.resource as usize] {
                let d = match a.access {
                    Access::StorageRead | Access::StorageWrite => Descriptor::storage_ref(buf),
                    Access::UniformRead => Descriptor::uniform_ref(buf),
                    _ => continue,
                };
                out.push((b, d));
                continue;
            }
            let Some(img) = images[a.resource as usize] else { continue };
            let d = match a.access {
                Access::Sampled => Descriptor::SampledImage {
                    view: self.view(&img, a.range, slot)?,
                    sampler: self.sampler(a.sampler)?,
                    layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                },
                Access::StorageRead | Access::StorageWrite => Descriptor::StorageImage { view: self.view(&img, a.range, slot)? },
                _ => continue,
            };
            out.push((b, d));
        }
        Ok(out)
    }

    fn attachments(&mut self, node: &PassNode, images: &[Option<ResolvedImage>], output: vk::Extent2D, slot: usize) -> GfxResult<(Vec<Attachment>, Option<Attachment>, vk::Extent2D)> {
        let mut colors = Vec::new();
        let mut depth = None;
        let mut extent = None;
        for a in &node.accesses {
            let Some(img) = images[a.resource as usize] else { continue };
            let layout = match a.access {
                Access::ColorWrite => vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                Access::DepthWrite => vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
                Access::DepthTest => vk::ImageLayout::DEPTH_READ_ONLY_OPTIMAL,
                _ => continue,
            };
            let att = Attachment {
                view: self.view(&img, a.range, slot)?,
                layout,
                clear: a.clear.map(|c| match c {
                    Clear::Color(c) => vk::ClearValue { color: vk::ClearColorValue { float32: c } },
                    Clear::Depth(d) => vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: d, stencil: 0 } },
                }),
            };
            if a.access == Access::ColorWrite {
                colors.push(att);
            } else {
                depth = Some(att);
            }
            let m = a.range.resolve(&img.shape).map(|r| r.0).unwrap_or(0);
            let e = img.shape.mip_extent(m);
            extent.get_or_insert(vk::Extent2D { width: e.width, height: e.height });
        }
        Ok((colors, depth, extent.unwrap_or(output)))
    }
}

/// The sync2 image and buffer barriers of `list`.
fn barriers(list: &[BarrierDesc], images: &[Option<ResolvedImage>], buffers: &[Option<BufferRef>]) -> (Vec<vk::ImageMemoryBarrier2<'static>>, Vec<vk::BufferMemoryBarrier2<'static>>) {
    let mut ib = Vec::new();
    let mut bb = Vec::new();
    for b in list {
        if b.buffer {
            let Some(buf) = buffers[b.resource as usize] else { continue };
            bb.push(
                vk::BufferMemoryBarrier2::default()
                    .src_stage_mask(b.src_stages)
                    .src_access_mask(b.src_access)
                    .dst_stage_mask(b.dst_stages)
                    .dst_access_mask(b.dst_access)
                    .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .buffer(buf.raw())
                    .offset(buf.offset)
                    .size(buf.size),
            );
            continue;
        }
        let Some(img) = images[b.resource as usize] else { continue };
        ib.push(
            vk::ImageMemoryBarrier2::default()
                .src_stage_mask(b.src_stages)
                .src_access_mask(b.src_access)
                .old_layout(b.old_layout)
                .dst_stage_mask(b.dst_stages)
                .dst_access_mask(b.dst_access)
                .new_layout(b.new_layout)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .image(img.image)
                .subresource_range(vk::ImageSubresourceRange {
                    aspect_mask: crate::vk::aspect_of(img.format),
                    base_mip_level: b.mips.0,
                    level_count: b.mips.1,
                    base_array_layer: b.layers.0,
                    layer_count: b.layers.1,
                }),
        );
    }
    (ib, bb)
}
