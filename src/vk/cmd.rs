//! `Recorder`: the safe command recorder passes use. It only takes owned wrappers (or handles the
//! graph resolved from them), so every handle it records is alive for the frame.
use super::buffer::Buffer;
use super::error::{GfxError, GfxResult};
use super::gpu::Gpu;
use super::pipeline::Pipeline;
use ash::vk;

/// One descriptor to push for a pipeline's set.
#[derive(Clone, Copy, Debug)]
pub enum Descriptor {
    SampledImage { view: vk::ImageView, sampler: vk::Sampler, layout: vk::ImageLayout },
    StorageImage { view: vk::ImageView },
    UniformBuffer { buffer: vk::Buffer, offset: u64, range: u64 },
    StorageBuffer { buffer: vk::Buffer, offset: u64, range: u64 },
}

impl Descriptor {
    fn ty(&self) -> vk::DescriptorType {
        match self {
            Descriptor::SampledImage { .. } => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            Descriptor::StorageImage { .. } => vk::DescriptorType::STORAGE_IMAGE,
            Descriptor::UniformBuffer { .. } => vk::DescriptorType::UNIFORM_BUFFER,
            Descriptor::StorageBuffer { .. } => vk::DescriptorType::STORAGE_BUFFER,
        }
    }
    pub fn uniform(b: &Buffer) -> Self {
        Descriptor::UniformBuffer { buffer: b.raw, offset: 0, range: b.size }
    }
    pub fn storage(b: &Buffer) -> Self {
        Descriptor::StorageBuffer { buffer: b.raw, offset: 0, range: b.size }
    }
    pub fn storage_ref(b: BufferRef) -> Self {
        Descriptor::StorageBuffer { buffer: b.raw, offset: b.offset, range: b.size }
    }
    pub fn uniform_ref(b: BufferRef) -> Self {
        Descriptor::UniformBuffer { buffer: b.raw, offset: b.offset, range: b.size }
    }
}

/// A buffer (or a range of one) to record commands on: from an owned `Buffer`, or resolved by
/// the render graph from a graph buffer. Only the crate makes them, so the handle is alive
/// for the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BufferRef {
    pub(crate) raw: vk::Buffer,
    pub offset: u64,
    pub size: u64,
}

impl BufferRef {
    pub(crate) fn new(raw: vk::Buffer, offset: u64, size: u64) -> Self {
        Self { raw, offset, size }
    }
    pub fn raw(&self) -> vk::Buffer {
        self.raw
    }
}

impl From<&Buffer> for BufferRef {
    fn from(b: &Buffer) -> Self {
        Self { raw: b.raw, offset: 0, size: b.size }
    }
}

impl From<&BufferRef> for BufferRef {
    fn from(b: &BufferRef) -> Self {
        *b
    }
}

/// A colour or depth attachment for dynamic rendering.
#[derive(Clone, Copy)]
pub struct Attachment {
    pub view: vk::ImageView,
    pub layout: vk::ImageLayout,
    /// `Some` clears, `None` loads.
    pub clear: Option<vk::ClearValue>,
}

pub struct Recorder<'a> {
    pub gpu: &'a Gpu,
    pub cmd: vk::CommandBuffer,
    bound: Option<(vk::PipelineBindPoint, vk::PipelineLayout)>,
}

impl<'a> Recorder<'a> {
    pub fn new(gpu: &'a Gpu, cmd: vk::CommandBuffer) -> Self {
        Self { gpu, cmd, bound: None }
    }

    fn dev(&self) -> &ash::Device {
        self.gpu.raw()
    }

    pub fn begin_label(&self, name: &str, color: [f32; 4]) {
        if let Some(du) = &self.gpu.device().debug_utils {
            let Ok(c) = std::ffi::CString::new(name.replace('\0', "")) else { return };
            let label = vk::DebugUtilsLabelEXT::default().label_name(&c).color(color);
            // SAFETY: recording command buffer; the label outlives the call.
            unsafe { du.cmd_begin_debug_utils_label(self.cmd, &label) };
        }
    }

    pub fn end_label(&self) {
        if let Some(du) = &self.gpu.device().debug_utils {
            // SAFETY: paired with begin_label.
            unsafe { du.cmd_end_debug_utils_label(self.cmd) };
        }
    }

    pub fn barrier(&self, images: &[vk::ImageMemoryBarrier2], buffers: &[vk::BufferMemoryBarrier2], memory: &[vk::MemoryBarrier2]) {
        if images.is_empty() && buffers.is_empty() && memory.is_empty() {
            return;
        }
        // Stages the device does not have (geometry shaders where the feature is off) are
        // dropped from the masks: accesses name every stage of their pass kind.
        let unsupported = self.gpu.device().unsupported_stages();
        if !unsupported.is_empty() {
            let keep = !unsupported;
            let images: Vec<_> = images.iter().map(|b| b.src_stage_mask(b.src_stage_mask & keep).dst_stage_mask(b.dst_stage_mask & keep)).collect();
            let buffers: Vec<_> = buffers.iter().map(|b| b.src_stage_mask(b.src_stage_mask & keep).dst_stage_mask(b.dst_stage_mask & keep)).collect();
            let memory: Vec<_> = memory.iter().map(|b| b.src_stage_mask(b.src_stage_mask & keep).dst_stage_mask(b.dst_stage_mask & keep)).collect();
            let dep = vk::DependencyInfo::default().image_memory_barriers(&images).buffer_memory_barriers(&buffers).memory_barriers(&memory);
            // SAFETY: barriers reference live resources; the vectors outlive the call.
            unsafe { self.gpu.device().cmd_pipeline_barrier2(self.cmd, &dep) };
            return;
        }
        let dep = vk::DependencyInfo::default()
            .image_memory_barriers(images)
            .buffer_memory_barriers(buffers)
            .memory_barriers(memory);
        // SAFETY: barriers reference live resources; the slices outlive the call.
        unsafe { self.gpu.device().cmd_pipeline_barrier2(self.cmd, &dep) };
    }

    pub fn begin_rendering(&self, extent: vk::Extent2D, colors: &[Attachment], depth: Option<Attachment>) {
        let to_info = |a: &Attachment| {
            vk::RenderingAttachmentInfo::default()
                .image_view(a.view)
                .image_layout(a.layout)
                .load_op(if a.clear.is_some() { vk::AttachmentLoadOp::CLEAR } else { vk::AttachmentLoadOp::LOAD })
                .store_op(vk::AttachmentStoreOp::STORE)
                .clear_value(a.clear.unwrap_or_default())
        };
        let color_infos: Vec<_> = colors.iter().map(to_info).collect();
        let depth_info = depth.as_ref().map(to_info);
        let mut info = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .color_attachments(&color_infos);
        if let Some(d) = depth_info.as_ref() {
            info = info.depth_attachment(d);
        }
        // SAFETY: attachments are live views in the declared layouts (the graph put them there).
        unsafe { self.gpu.device().cmd_begin_rendering(self.cmd, &info) };
        self.set_viewport(extent);
    }

    pub fn end_rendering(&self) {
        // SAFETY: paired with begin_rendering.
        unsafe { self.gpu.device().cmd_end_rendering(self.cmd) };
    }

    /// Positive-height viewport: the projection matrices flip Y themselves.
    pub fn set_viewport(&self, extent: vk::Extent2D) {
        let vp = vk::Viewport { x: 0.0, y: 0.0, width: extent.width as f32, height: extent.height as f32, min_depth: 0.0, max_depth: 1.0 };
        let sc = vk::Rect2D { offset: vk::Offset2D::default(), extent };
        // SAFETY: recording command buffer with dynamic viewport/scissor pipelines.
        unsafe {
            self.dev().cmd_set_viewport(self.cmd, 0, &[vp]);
            self.dev().cmd_set_scissor(self.cmd, 0, &[sc]);
        }
    }

    /// Viewport and scissor on a sub-rectangle of the attachments (atlas cells).
    pub fn set_viewport_rect(&self, x: u32, y: u32, width: u32, height: u32) {
        let vp = vk::Viewport { x: x as f32, y: y as f32, width: width as f32, height: height as f32, min_depth: 0.0, max_depth: 1.0 };
        let sc = vk::Rect2D { offset: vk::Offset2D { x: x as i32, y: y as i32 }, extent: vk::Extent2D { width, height } };
        // SAFETY: recording command buffer with dynamic viewport/scissor pipelines.
        unsafe {
            self.dev().cmd_set_viewport(self.cmd, 0, &[vp]);
            self.dev().cmd_set_scissor(self.cmd, 0, &[sc]);
        }
    }

    pub fn bind_pipeline(&mut self, p: &Pipeline) {
        // SAFETY: the pipeline outlives the frame (deferred deletion).
        unsafe { self.dev().cmd_bind_pipeline(self.cmd, p.bind_point, p.raw) };
        self.bound = Some((p.bind_point, p.layout));
    }

    pub fn set_depth_bias(&self, constant: f32, slope: f32) {
        // SAFETY: the bound pipeline has dynamic depth bias.
        unsafe { self.dev().cmd_set_depth_bias(self.cmd, constant, 0.0, slope) };
    }

    /// Pushes constants; the size must match what the shaders reflect.
    pub fn push_constants(&self, p: &Pipeline, data: &[u8]) -> GfxResult<()> {
        if data.len() as u32 != p.interface.push_size {
            return Err(GfxError::Pipeline {
                name: p.name.clone(),
                reason: format!("push constants of {} bytes, shaders declare {}", data.len(), p.interface.push_size),
            });
        }
        // SAFETY: size checked against the layout's push range.
        unsafe { self.dev().cmd_push_constants(self.cmd, p.layout, p.interface.push_stages, 0, data) };
        Ok(())
    }

    /// Pushes descriptors of one set. Each binding is checked against reflection: it must exist
    /// and have the same descriptor type; every reflected binding of the set must be given.
    pub fn push_descriptors(&self, p: &Pipeline, set: u32, writes: &[(u32, Descriptor)]) -> GfxResult<()> {
        let reflected = p.interface.sets.get(&set).ok_or_else(|| GfxError::Pipeline {
            name: p.name.clone(),
            reason: format!("shaders declare no descriptor set {set}"),
        })?;
        for (binding, r) in reflected {
            match writes.iter().find(|(b, _)| b == binding) {
                None => {
                    return Err(GfxError::Pipeline {
                        name: p.name.clone(),
                        reason: format!("set {set} binding {binding} ('{}') not provided", r.name),
                    })
                }
                Some((_, d)) if d.ty() != r.ty => {
                    return Err(GfxError::Pipeline {
                        name: p.name.clone(),
                        reason: format!("set {set} binding {binding} ('{}') is {:?}, given {:?}", r.name, r.ty, d.ty()),
                    })
                }
                _ => {}
            }
        }
        let mut images = Vec::with_capacity(writes.len());
        let mut buffers = Vec::with_capacity(writes.len());
        for (_, d) in writes {
            match *d {
                Descriptor::SampledImage { view, sampler, layout } => {
                    images.push(vk::DescriptorImageInfo { sampler, image_view: view, image_layout: layout })
                }
                Descriptor::StorageImage { view } => images.push(vk::DescriptorImageInfo {
                    sampler: vk::Sampler::null(),
                    image_view: view,
                    image_layout: vk::ImageLayout::GENERAL,
                }),
                Descriptor::UniformBuffer { buffer, offset, range } | Descriptor::StorageBuffer { buffer, offset, range } => {
                    buffers.push(vk::DescriptorBufferInfo { buffer, offset, range })
                }
            }
        }
        let (mut ii, mut bi) = (0, 0);
        let mut vk_writes = Vec::with_capacity(writes.len());
        for (binding, d) in writes {
            if !reflected.contains_key(binding) {
                return Err(GfxError::Pipeline {
                    name: p.name.clone(),
                    reason: format!("set {set} binding {binding} given but not declared by the shaders"),
                });
            }
            let w = vk::WriteDescriptorSet::default().dst_binding(*binding).descriptor_type(d.ty());
            let w = match d {
                Descriptor::SampledImage { .. } | Descriptor::StorageImage { .. } => {
                    ii += 1;
                    w.image_info(std::slice::from_ref(&images[ii - 1]))
                }
                _ => {
                    bi += 1;
                    w.buffer_info(std::slice::from_ref(&buffers[bi - 1]))
                }
            };
            vk_writes.push(w);
        }
        // SAFETY: the writes match the set layout (checked above); resources outlive the frame.
        unsafe {
            self.gpu.device().push_descriptor.cmd_push_descriptor_set(self.cmd, p.bind_point, p.layout, set, &vk_writes)
        };
        Ok(())
    }

    /// Binds a pool-allocated set (sets ≥ 1).
    pub fn bind_set(&self, p: &Pipeline, set: u32, ds: vk::DescriptorSet) {
        // SAFETY: the set was allocated with this pipeline's layout for `set` and is never updated
        // while in use (new sets are allocated instead).
        unsafe { self.dev().cmd_bind_descriptor_sets(self.cmd, p.bind_point, p.layout, set, &[ds], &[]) };
    }

    pub fn bind_vertex_buffer(&self, b: impl Into<BufferRef>) {
        let b = b.into();
        // SAFETY: live buffer created with VERTEX_BUFFER usage.
        unsafe { self.dev().cmd_bind_vertex_buffers(self.cmd, 0, &[b.raw], &[b.offset]) };
    }

    pub fn bind_index_buffer(&self, b: impl Into<BufferRef>) {
        let b = b.into();
        // SAFETY: live buffer created with INDEX_BUFFER usage.
        unsafe { self.dev().cmd_bind_index_buffer(self.cmd, b.raw, b.offset, vk::IndexType::UINT32) };
    }

    pub fn draw(&self, vertices: u32, instances: u32) {
        // SAFETY: a graphics pipeline is bound inside dynamic rendering.
        unsafe { self.dev().cmd_draw(self.cmd, vertices, instances, 0, 0) };
    }

    pub fn draw_indexed(&self, count: u32, first_index: u32, vertex_offset: i32) {
        // SAFETY: as draw(), with an index buffer bound.
        unsafe { self.dev().cmd_draw_indexed(self.cmd, count, 1, first_index, vertex_offset, 0) };
    }

    /// One indirect draw whose `VkDrawIndirectCommand` is at the start of `args`.
    pub fn draw_indirect(&self, args: impl Into<BufferRef>) {
        let args = args.into();
        // SAFETY: a graphics pipeline is bound inside dynamic rendering; `args` was created
        // with INDIRECT_BUFFER usage and holds one command (callers' buffers are 16+ bytes).
        unsafe { self.dev().cmd_draw_indirect(self.cmd, args.raw, args.offset, 1, 16) };
    }

    pub fn dispatch(&self, x: u32, y: u32, z: u32) {
        // SAFETY: a compute pipeline is bound.
        unsafe { self.dev().cmd_dispatch(self.cmd, x.max(1), y.max(1), z.max(1)) };
    }

    /// A dispatch whose `VkDispatchIndirectCommand` is at the start of `args` (written by an
    /// earlier pass).
    pub fn dispatch_indirect(&self, args: impl Into<BufferRef>) {
        let args = args.into();
        // SAFETY: a compute pipeline is bound; `args` has INDIRECT_BUFFER usage and 12+ bytes.
        unsafe { self.dev().cmd_dispatch_indirect(self.cmd, args.raw, args.offset) };
    }

    /// Copies `size` bytes between two buffers.
    pub fn copy_buffer(&self, src: impl Into<BufferRef>, dst: impl Into<BufferRef>, src_offset: u64, dst_offset: u64, size: u64) {
        let (s, d) = (src.into(), dst.into());
        let region = vk::BufferCopy { src_offset: s.offset + src_offset, dst_offset: d.offset + dst_offset, size };
        // SAFETY: TRANSFER_SRC / TRANSFER_DST buffers; the caller keeps the range inside both.
        unsafe { self.dev().cmd_copy_buffer(self.cmd, s.raw, d.raw, &[region]) };
    }

    /// Clears every mip and layer of an image to zero (colour) or depth 0 / stencil 0.
    pub fn clear_image_zero(&self, image: vk::Image, format: vk::Format, mips: u32, layers: u32) {
        let aspect = super::image::aspect_of(format);
        let range = vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: 0, level_count: mips, base_array_layer: 0, layer_count: layers };
        // SAFETY: image in TRANSFER_DST_OPTIMAL (graph barrier), created with TRANSFER_DST.
        unsafe {
            if aspect.contains(vk::ImageAspectFlags::COLOR) {
                self.dev().cmd_clear_color_image(self.cmd, image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &vk::ClearColorValue { uint32: [0; 4] }, &[range]);
            } else {
                let v = vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 };
                self.dev().cmd_clear_depth_stencil_image(self.cmd, image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &v, &[range]);
            }
        }
    }

    pub fn copy_image_to_buffer(&self, image: vk::Image, layout: vk::ImageLayout, extent: vk::Extent2D, buffer: impl Into<BufferRef>) {
        let buffer = buffer.into();
        let region = vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 })
            .buffer_offset(buffer.offset)
            .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 });
        // SAFETY: image in TRANSFER_SRC layout (graph barrier), buffer large enough (caller).
        unsafe { self.dev().cmd_copy_image_to_buffer(self.cmd, image, layout, buffer.raw, &[region]) };
    }

    /// Copies the depth aspect of a single-mip 2D depth image into `buffer`, tightly packed
    /// (D32_SFLOAT: 4 bytes per texel).
    pub fn copy_depth_to_buffer(&self, image: vk::Image, layout: vk::ImageLayout, extent: vk::Extent2D, buffer: impl Into<BufferRef>) {
        let buffer = buffer.into();
        let region = vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::DEPTH, mip_level: 0, base_array_layer: 0, layer_count: 1 })
            .buffer_offset(buffer.offset)
            .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 });
        // SAFETY: depth image in TRANSFER_SRC layout (graph barrier), buffer large enough (caller).
        unsafe { self.dev().cmd_copy_image_to_buffer(self.cmd, image, layout, buffer.raw, &[region]) };
    }

    /// Copies a whole single-mip colour image (2D or 3D) into `buffer`, tightly packed.
    pub fn copy_image3d_to_buffer(&self, image: vk::Image, layout: vk::ImageLayout, extent: vk::Extent3D, buffer: impl Into<BufferRef>) {
        let buffer = buffer.into();
        let region = vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 })
            .buffer_offset(buffer.offset)
            .image_extent(extent);
        // SAFETY: image in TRANSFER_SRC layout (graph barrier), buffer large enough (caller).
        unsafe { self.dev().cmd_copy_image_to_buffer(self.cmd, image, layout, buffer.raw, &[region]) };
    }

    /// Copies mip `mip` (layer 0, `extent` texels) of a colour image into `buffer`, tightly packed.
    pub fn copy_image_mip_to_buffer(&self, image: vk::Image, layout: vk::ImageLayout, mip: u32, extent: vk::Extent3D, buffer: impl Into<BufferRef>) {
        let buffer = buffer.into();
        let region = vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: mip, base_array_layer: 0, layer_count: 1 })
            .buffer_offset(buffer.offset)
            .image_extent(extent);
        // SAFETY: that mip in TRANSFER_SRC layout (graph barrier), buffer large enough (caller).
        unsafe { self.dev().cmd_copy_image_to_buffer(self.cmd, image, layout, buffer.raw, &[region]) };
    }

    /// Clears every texel of a single-mip, single-layer colour image (e.g. an R32_UINT storage
    /// volume) to `value` in all channels, with vkCmdClearColorImage.
    pub fn clear_color_image_u32(&self, image: vk::Image, layout: vk::ImageLayout, value: u32) {
        let color = vk::ClearColorValue { uint32: [value; 4] };
        let range = vk::ImageSubresourceRange { aspect_mask: vk::ImageAspectFlags::COLOR, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 };
        // SAFETY: image in TRANSFER_DST_OPTIMAL or GENERAL (graph barrier), created with TRANSFER_DST.
        unsafe { self.dev().cmd_clear_color_image(self.cmd, image, layout, &color, &[range]) };
    }

    /// Makes this command buffer's copies visible to the host once its fence has signalled
    /// (readbacks).
    pub fn host_read_barrier(&self) {
        let mb = vk::MemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::COPY)
            .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::HOST)
            .dst_access_mask(vk::AccessFlags2::HOST_READ);
        self.barrier(&[], &[], &[mb]);
    }

    pub fn write_timestamp(&self, pool: vk::QueryPool, index: u32) {
        // SAFETY: the query was reset this frame.
        unsafe { self.gpu.device().cmd_write_timestamp2(self.cmd, vk::PipelineStageFlags2::ALL_COMMANDS, pool, index) };
    }

    pub fn reset_queries(&self, pool: vk::QueryPool, first: u32, count: u32) {
        // SAFETY: outside any render pass instance.
        unsafe { self.dev().cmd_reset_query_pool(self.cmd, pool, first, count) };
    }
}
