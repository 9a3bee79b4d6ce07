//! Graph execution: resolves physical images, then per live pass records one batched sync2
//! barrier, a debug label, a timestamp pair, dynamic rendering for attachments, and the pass's
//! own commands.
use super::builder::{Clear, Graph, PassNode};
use super::compile::{compile, BarrierDesc, Compiled, SlotKind};
use super::pool::ImagePool;
use super::resource::{Handle, Image, ResourceKind};
use crate::shaders::Binding;
use crate::vk::{Access, Attachment, Descriptor, GfxError, GfxResult, Gpu, Pipeline, Recorder, Sampler, SamplerInfo, TimestampPool, MAX_TIMED_PASSES};
use ash::vk;
use std::collections::HashMap;

/// A graph image as a pass sees it.
#[derive(Clone, Copy, Debug)]
pub struct ResolvedImage {
    pub image: vk::Image,
    pub view: vk::ImageView,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
}

pub struct PassContext<'r, 'g> {
    pub rec: &'r mut Recorder<'g>,
    pub name: &'r str,
    images: &'r [Option<ResolvedImage>],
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

/// Owns what execution needs across frames: per-frame image pools, samplers, timestamp pools.
pub struct Executor {
    gpu: Gpu,
    pools: Vec<ImagePool>,
    samplers: HashMap<SamplerInfo, Sampler>,
    timestamps: Vec<TimestampPool>,
    /// Per-pass GPU milliseconds of the last frame read back per slot.
    pub timings: Vec<(String, f64)>,
    /// Passes culled in the last executed graph (names).
    pub last_culled: Vec<String>,
    /// CPU milliseconds spent recording each pass of the last executed graph.
    pub cpu_timings: Vec<(String, f64)>,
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
            timings: Vec::new(),
            last_culled: Vec::new(),
            cpu_timings: Vec::new(),
        })
    }

    /// Call after the fence of the frame that last used `slot` signalled.
    pub fn frame_finished(&mut self, slot: usize, frame: u64) {
        if let Some(t) = self.timestamps.get(slot) {
            let ms = t.read_ms();
            if !ms.is_empty() {
                self.timings = ms;
            }
        }
        if let Some(p) = self.pools.get_mut(slot) {
            p.end_frame(frame);
        }
    }

    pub fn images_created(&self) -> usize {
        self.pools.iter().map(ImagePool::created).sum()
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

    /// Compiles and records `graph` into `rec`, using the image pool of frame `slot`.
    pub fn execute(&mut self, mut graph: Graph<'_>, rec: &mut Recorder, slot: usize) -> GfxResult<Compiled> {
        let compiled = compile(&graph.resources, &graph.passes, &graph.exports, graph.output).map_err(|e| GfxError::Invalid(e.to_string()))?;
        self.last_culled = compiled.culled.iter().map(|&i| graph.passes[i].name.clone()).collect();
        let gpu = self.gpu.clone();
        // Resolve physical images.
        let mut slot_images = Vec::with_capacity(compiled.slots.len());
        for s in &compiled.slots {
            let r = match s.kind {
                SlotKind::Imported { resource } => match &graph.resources[resource as usize].kind {
                    ResourceKind::Imported(i) => ResolvedImage { image: i.image, view: i.view, format: i.format, extent: i.extent },
                    ResourceKind::Transient(_) => return Err(GfxError::Invalid("imported slot on a transient".into())),
                },
                SlotKind::Transient { format, extent } => {
                    let name = graph.resources.iter().zip(&compiled.physical).find(|(_, p)| p.map(|p| compiled.slots[p as usize] == *s).unwrap_or(false)).map(|(r, _)| r.name.clone()).unwrap_or_default();
                    let (image, view) = self.pools[slot].acquire(&gpu, &name, format, extent, s.usage)?;
                    ResolvedImage { image, view, format, extent }
                }
            };
            slot_images.push(r);
        }
        let images: Vec<Option<ResolvedImage>> = compiled.physical.iter().map(|p| p.map(|s| slot_images[s as usize])).collect();
        let ts = self.timestamps.get_mut(slot).map(|t| {
            t.labels.clear();
            t.raw
        });
        let timed = self.gpu.device().features.timestamps;
        if let (Some(pool), true) = (ts, timed) {
            rec.reset_queries(pool, 0, MAX_TIMED_PASSES * 2);
        }
        let mut labels = Vec::new();
        self.cpu_timings.clear();
        for cp in &compiled.passes {
            let t0 = std::time::Instant::now();
            let node = graph.passes[cp.pass].clone();
            let record = graph.records[cp.pass].take();
            let barriers: Vec<_> = cp.barriers.iter().map(|b| image_barrier(b, &images)).collect();
            rec.barrier(&barriers, &[], &[]);
            rec.begin_label(&node.name, [0.3, 0.6, 0.9, 1.0]);
            let index = labels.len() as u32;
            let timed_pass = timed && index < MAX_TIMED_PASSES;
            if let (Some(pool), true) = (ts, timed_pass) {
                rec.write_timestamp(pool, index * 2);
            }
            let descriptors = self.descriptors(&node, &images)?;
            let (colors, depth, extent) = attachments(&node, &images, graph.output);
            let extent = node.render_area.unwrap_or(extent);
            let rendering = !colors.is_empty() || depth.is_some() || node.render_area.is_some();
            if rendering {
                rec.begin_rendering(extent, &colors, depth);
            }
            if let Some(f) = record {
                let mut ctx = PassContext { rec, name: &node.name, images: &images, descriptors, extent };
                f(&mut ctx)?;
            }
            if rendering {
                rec.end_rendering();
            }
            if let (Some(pool), true) = (ts, timed_pass) {
                rec.write_timestamp(pool, index * 2 + 1);
                labels.push(node.name.clone());
            }
            rec.end_label();
            self.cpu_timings.push((node.name.clone(), t0.elapsed().as_secs_f64() * 1e3));
        }
        let finals: Vec<_> = compiled.final_barriers.iter().map(|b| image_barrier(b, &images)).collect();
        rec.barrier(&finals, &[], &[]);
        if let Some(t) = self.timestamps.get_mut(slot) {
            t.labels = labels;
        }
        Ok(compiled)
    }

    fn descriptors(&mut self, node: &PassNode, images: &[Option<ResolvedImage>]) -> GfxResult<Vec<(Binding, Descriptor)>> {
        let mut out = node.buffers.clone();
        for a in &node.accesses {
            let (Some(b), Some(img)) = (a.binding, images[a.resource as usize]) else { continue };
            let d = match a.access {
                Access::Sampled => Descriptor::SampledImage {
                    view: img.view,
                    sampler: self.sampler(a.sampler)?,
                    layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                },
                Access::StorageRead | Access::StorageWrite => Descriptor::StorageImage { view: img.view },
                _ => continue,
            };
            out.push((b, d));
        }
        Ok(out)
    }
}

fn attachments(node: &PassNode, images: &[Option<ResolvedImage>], output: vk::Extent2D) -> (Vec<Attachment>, Option<Attachment>, vk::Extent2D) {
    let mut colors = Vec::new();
    let mut depth = None;
    let mut extent = None;
    for a in &node.accesses {
        let Some(img) = images[a.resource as usize] else { continue };
        let att = |layout| Attachment {
            view: img.view,
            layout,
            clear: a.clear.map(|c| match c {
                Clear::Color(c) => vk::ClearValue { color: vk::ClearColorValue { float32: c } },
                Clear::Depth(d) => vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: d, stencil: 0 } },
            }),
        };
        match a.access {
            Access::ColorWrite => colors.push(att(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)),
            Access::DepthWrite => depth = Some(att(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)),
            Access::DepthTest => depth = Some(att(vk::ImageLayout::DEPTH_READ_ONLY_OPTIMAL)),
            _ => continue,
        }
        extent.get_or_insert(img.extent);
    }
    (colors, depth, extent.unwrap_or(output))
}

fn image_barrier(b: &BarrierDesc, images: &[Option<ResolvedImage>]) -> vk::ImageMemoryBarrier2<'static> {
    let img = images[b.resource as usize];
    let (image, aspect) = img
        .map(|i| (i.image, crate::vk::aspect_of(i.format)))
        .unwrap_or((vk::Image::null(), vk::ImageAspectFlags::COLOR));
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(b.src_stages)
        .src_access_mask(b.src_access)
        .old_layout(b.old_layout)
        .dst_stage_mask(b.dst_stages)
        .dst_access_mask(b.dst_access)
        .new_layout(b.new_layout)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(vk::ImageSubresourceRange {
            aspect_mask: aspect,
            base_mip_level: 0,
            level_count: vk::REMAINING_MIP_LEVELS,
            base_array_layer: 0,
            layer_count: vk::REMAINING_ARRAY_LAYERS,
        })
}
