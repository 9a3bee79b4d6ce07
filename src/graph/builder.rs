//! Building a frame's graph: resources (images, buffers, history and persistent images), passes
//! and the accesses they declare.
use super::execute::PassContext;
use super::pass_id::PassId;
use super::resident::ResidentSnapshot;
use super::resource::{
    Buffer, BufferDesc, Handle, Image, ImageDesc, ImageImport, ImageRange, ImageShape, ImportedBuffer, ResidentImage, ResidentKind, ResourceKind, ResourceNode,
};
use crate::shaders::Binding;
use crate::vk::{Access, Descriptor, GfxResult, PassKind, SamplerInfo};
use ash::vk;

/// Clear value of an attachment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Clear {
    Color([f32; 4]),
    Depth(f32),
}

/// One declared access of a pass to a graph image or buffer.
#[derive(Clone, Debug)]
pub struct PassAccess {
    pub resource: u32,
    /// The version read, or for writes the version this pass produces.
    pub version: u32,
    pub access: Access,
    /// Descriptor binding (sampled / storage images, storage / uniform buffers); None for
    /// attachments, copies, indirect / vertex / index reads.
    pub binding: Option<Binding>,
    pub sampler: SamplerInfo,
    /// A write that keeps the previous contents (load op, read-modify-write).
    pub preserves: bool,
    /// Attachment clear value.
    pub clear: Option<Clear>,
    /// The mips and layers accessed (images; `ALL` for buffers). A write of part of an image
    /// keeps the rest, so it depends on the previous version like a preserving write.
    pub range: ImageRange,
}

pub type RecordFn<'a> = Box<dyn FnOnce(&mut PassContext) -> GfxResult<()> + 'a>;

#[derive(Clone, Debug)]
pub struct PassNode {
    pub id: PassId,
    pub kind: PassKind,
    pub accesses: Vec<PassAccess>,
    /// Buffers bound as descriptors that the graph does not track (host-written per frame).
    pub buffers: Vec<(Binding, Descriptor)>,
    /// Kept even if nothing reads its outputs (readback, present copies).
    pub side_effect: bool,
    /// Render area of a graphics pass without attachments (e.g. the GPU voxelizer, whose area
    /// is the voxel resolution): dynamic rendering begins with no attachments and this extent.
    pub render_area: Option<vk::Extent2D>,
}

impl PassNode {
    /// The human-readable name (debug label).
    pub fn name(&self) -> String {
        self.id.to_string()
    }
}

/// Where an exported resource must be left when the graph ends.
#[derive(Clone, Copy, Debug)]
pub struct Export {
    pub resource: u32,
    pub version: u32,
    pub access: Access,
}

pub struct Graph<'a> {
    pub(crate) resources: Vec<ResourceNode>,
    pub(crate) passes: Vec<PassNode>,
    pub(crate) records: Vec<Option<RecordFn<'a>>>,
    pub(crate) exports: Vec<Export>,
    pub output: vk::Extent2D,
    /// What the executor's resident (history / persistent) images held when this graph was made.
    pub(crate) resident: ResidentSnapshot,
}

impl<'a> Graph<'a> {
    /// A graph whose relative size classes resolve against `output`. History and persistent
    /// resources of a graph made here look fresh; `Executor::graph` knows what they hold.
    pub fn new(output: vk::Extent2D) -> Self {
        Self::with_resident(output, ResidentSnapshot::default())
    }

    /// A graph that knows what the resident images hold (`Executor::graph`, tests).
    pub fn with_resident(output: vk::Extent2D, resident: ResidentSnapshot) -> Self {
        Self { resources: Vec::new(), passes: Vec::new(), records: Vec::new(), exports: Vec::new(), output, resident }
    }

    fn add(&mut self, name: &str, kind: ResourceKind) -> u32 {
        self.resources.push(ResourceNode { name: name.into(), kind, versions: 0 });
        self.resources.len() as u32 - 1
    }

    /// A transient image (pooled per frame in flight; aliased with others of the same shape).
    pub fn create(&mut self, name: &str, desc: ImageDesc) -> Handle<Image> {
        Handle::new(self.add(name, ResourceKind::Transient(desc)))
    }

    /// Brings an outside image in (a single-mip 2D `ImportedImage`, or an `ImageImport` of any
    /// shape); its contents at version 0 are whatever its initial layout holds.
    pub fn import(&mut self, name: &str, img: impl Into<ImageImport>) -> Handle<Image> {
        Handle::new(self.add(name, ResourceKind::Imported(img.into())))
    }

    /// The latest version of the imported image named `name`, for a pass added later that did
    /// not receive its handle (the UI pass reading an image shown as an egui user texture).
    pub fn latest_import(&self, name: &str) -> Option<Handle<Image>> {
        let id = self.resources.iter().position(|r| r.name == name && matches!(r.kind, ResourceKind::Imported(_)))?;
        Some(Handle { id: id as u32, version: self.resources[id].versions, _m: std::marker::PhantomData })
    }

    /// A transient buffer (pooled per frame in flight); its first access must write it.
    pub fn create_buffer(&mut self, name: &str, desc: BufferDesc) -> Handle<Buffer> {
        Handle::new(self.add(name, ResourceKind::TransientBuffer(desc)))
    }

    /// Brings an engine-owned buffer in (its contents are version 0).
    pub fn import_buffer(&mut self, name: &str, b: ImportedBuffer) -> Handle<Buffer> {
        Handle::new(self.add(name, ResourceKind::ImportedBuffer(b)))
    }

    fn resident(&mut self, name: &str, kind: ResidentKind, desc: ImageDesc, index: u8, previous: bool) -> Handle<Image> {
        let shape = desc.shape(self.output);
        let valid = self.resident.valid(name, kind, &shape, index);
        let node = ResidentImage { key: name.into(), kind, desc, index, previous, valid, initial: Vec::new() };
        let label = if previous { format!("{name}.previous") } else { name.to_string() };
        Handle::new(self.add(&label, ResourceKind::Resident(node)))
    }

    /// A history resource: this frame's `current` (write it) and the last frame's contents
    /// (`previous`, read it). The executor owns both images and swaps them every frame that
    /// writes `current`; their layouts are carried from frame to frame. `previous` reads as
    /// zeros (every channel, depth 0) on the first frame, after a resize or a change of `desc`,
    /// and after `Executor::invalidate`. Writes to `current` are kept even when nothing reads
    /// it this frame (the next frame does).
    pub fn history(&mut self, name: &str, desc: ImageDesc) -> (Handle<Image>, Handle<Image>) {
        let shape = desc.shape(self.output);
        let (cur, prev) = self.resident.history_indices(name, &shape);
        let current = self.resident(name, ResidentKind::History, desc, cur, false);
        let previous = self.resident(name, ResidentKind::History, desc, prev, true);
        (current, previous)
    }

    /// A persistent image whose contents survive from frame to frame (owned by the executor,
    /// layout carried by the graph), and whether it is fresh: new, resized, re-described or
    /// invalidated. A fresh image reads as zeros if a pass reads it (or writes part of it)
    /// before overwriting it; a pass that fully overwrites it pays no clear. Its last write in a
    /// frame is kept even when nothing reads it in that frame.
    pub fn persistent(&mut self, name: &str, desc: ImageDesc) -> (Handle<Image>, bool) {
        let h = self.resident(name, ResidentKind::Persistent, desc, 0, false);
        let fresh = match &self.resources[h.id as usize].kind {
            ResourceKind::Resident(r) => !r.valid,
            _ => true,
        };
        (h, fresh)
    }

    /// Whether a resident (history / persistent) handle's contents are new this frame.
    pub fn is_fresh(&self, h: &Handle<Image>) -> bool {
        match &self.resources[h.id as usize].kind {
            ResourceKind::Resident(r) => !r.valid,
            _ => false,
        }
    }

    /// Keeps `h` (and everything it depends on) alive and leaves it in `access`'s state.
    pub fn export<T>(&mut self, h: &Handle<T>, access: Access) {
        self.exports.push(Export { resource: h.id, version: h.version, access });
    }

    pub fn pass(&mut self, id: impl Into<PassId>, kind: PassKind) -> PassBuilder<'_, 'a> {
        PassBuilder {
            graph: self,
            node: PassNode { id: id.into(), kind, accesses: Vec::new(), buffers: Vec::new(), side_effect: false, render_area: None },
        }
    }

    pub fn resource<T>(&self, h: &Handle<T>) -> &ResourceNode {
        &self.resources[h.id as usize]
    }

    pub fn extent(&self, h: &Handle<Image>) -> vk::Extent2D {
        self.resources[h.id as usize].extent(self.output)
    }

    /// The full shape of an image (extent incl. depth, mips, layers).
    pub fn shape(&self, h: &Handle<Image>) -> ImageShape {
        self.resources[h.id as usize].shape(self.output).unwrap_or(ImageShape::d2(vk::Format::UNDEFINED, vk::Extent2D::default()))
    }

    pub fn buffer_size(&self, h: &Handle<Buffer>) -> u64 {
        self.resources[h.id as usize].buffer_size().unwrap_or(0)
    }

    pub fn passes(&self) -> &[PassNode] {
        &self.passes
    }

    pub fn resources(&self) -> &[ResourceNode] {
        &self.resources
    }

    pub fn exports(&self) -> &[Export] {
        &self.exports
    }
}

pub struct PassBuilder<'g, 'a> {
    graph: &'g mut Graph<'a>,
    node: PassNode,
}

impl<'g, 'a> PassBuilder<'g, 'a> {
    fn read_range(mut self, id: u32, version: u32, access: Access, binding: Option<Binding>, sampler: SamplerInfo, range: ImageRange) -> Self {
        self.node.accesses.push(PassAccess { resource: id, version, access, binding, sampler, preserves: false, clear: None, range });
        self
    }

    fn read<T>(self, h: &Handle<T>, access: Access, binding: Option<Binding>, sampler: SamplerInfo) -> Self {
        self.read_range(h.id, h.version, access, binding, sampler, ImageRange::ALL)
    }

    fn write_range<T>(mut self, h: &mut Handle<T>, access: Access, binding: Option<Binding>, preserves: bool, clear: Option<Clear>, range: ImageRange) -> Self {
        let res = &mut self.graph.resources[h.id as usize];
        res.versions += 1;
        h.version = res.versions;
        self.node.accesses.push(PassAccess { resource: h.id, version: h.version, access, binding, sampler: SamplerInfo::NEAREST_CLAMP, preserves, clear, range });
        self
    }

    fn write<T>(self, h: &mut Handle<T>, access: Access, binding: Option<Binding>, preserves: bool, clear: Option<Clear>) -> Self {
        self.write_range(h, access, binding, preserves, clear, ImageRange::ALL)
    }

    /// Colour attachment: cleared when `clear` is given, loaded otherwise.
    pub fn color(self, h: &mut Handle<Image>, clear: Option<[f32; 4]>) -> Self {
        let preserves = clear.is_none();
        self.write(h, Access::ColorWrite, None, preserves, clear.map(Clear::Color))
    }

    /// Colour attachment on one mip / layer (`range` must name a single subresource).
    pub fn color_range(self, h: &mut Handle<Image>, range: ImageRange, clear: Option<[f32; 4]>) -> Self {
        let preserves = clear.is_none();
        self.write_range(h, Access::ColorWrite, None, preserves, clear.map(Clear::Color), range)
    }

    /// Depth attachment, written: cleared when `clear` is given, loaded otherwise.
    pub fn depth(self, h: &mut Handle<Image>, clear: Option<f32>) -> Self {
        let preserves = clear.is_none();
        self.write(h, Access::DepthWrite, None, preserves, clear.map(Clear::Depth))
    }

    /// Depth attachment, tested only.
    pub fn depth_test(self, h: &Handle<Image>) -> Self {
        self.read(h, Access::DepthTest, None, SamplerInfo::NEAREST_CLAMP)
    }

    /// Sampled with a linear clamp sampler.
    pub fn sampled(self, b: Binding, h: &Handle<Image>) -> Self {
        self.read(h, Access::Sampled, Some(b), SamplerInfo::LINEAR_CLAMP)
    }

    pub fn sampled_with(self, b: Binding, h: &Handle<Image>, s: SamplerInfo) -> Self {
        self.read(h, Access::Sampled, Some(b), s)
    }

    /// Samples only `range` (e.g. mip N-1 while the pass writes mip N): bound through a view
    /// of that range.
    pub fn sampled_range(self, b: Binding, h: &Handle<Image>, range: ImageRange, s: SamplerInfo) -> Self {
        self.read_range(h.id, h.version, Access::Sampled, Some(b), s, range)
    }

    /// A storage image or storage buffer read.
    pub fn storage_read<T>(self, b: Binding, h: &Handle<T>) -> Self {
        self.read(h, Access::StorageRead, Some(b), SamplerInfo::NEAREST_CLAMP)
    }

    pub fn storage_read_range(self, b: Binding, h: &Handle<Image>, range: ImageRange) -> Self {
        self.read_range(h.id, h.version, Access::StorageRead, Some(b), SamplerInfo::NEAREST_CLAMP, range)
    }

    /// A storage image or buffer fully overwritten by the pass.
    pub fn storage_write<T>(self, b: Binding, h: &mut Handle<T>) -> Self {
        self.write(h, Access::StorageWrite, Some(b), false, None)
    }

    /// A storage image or buffer read and written (keeps previous contents).
    pub fn storage_rw<T>(self, b: Binding, h: &mut Handle<T>) -> Self {
        self.write(h, Access::StorageWrite, Some(b), true, None)
    }

    /// Writes only `range` of a storage image (one mip of a chain), bound through a view of it.
    pub fn storage_write_range(self, b: Binding, h: &mut Handle<Image>, range: ImageRange) -> Self {
        self.write_range(h, Access::StorageWrite, Some(b), false, None, range)
    }

    /// As `storage_write_range`, keeping what the pass does not write in `range` (one clipmap
    /// level of a stacked mip).
    pub fn storage_rw_range(self, b: Binding, h: &mut Handle<Image>, range: ImageRange) -> Self {
        self.write_range(h, Access::StorageWrite, Some(b), true, None, range)
    }

    /// A read of a resource that the pass binds outside the graph (a pooled descriptor set):
    /// ordered and transitioned like any read, but bound by nothing.
    pub fn reads<T>(self, h: &Handle<T>, access: Access) -> Self {
        self.read(h, access, None, SamplerInfo::NEAREST_CLAMP)
    }

    /// As `reads`, for a range of an image.
    pub fn reads_range(self, h: &Handle<Image>, access: Access, range: ImageRange) -> Self {
        self.read_range(h.id, h.version, access, None, SamplerInfo::NEAREST_CLAMP, range)
    }

    /// A write of a resource that the pass binds outside the graph (or writes with commands
    /// the graph does not bind: fills, clears). `preserves`: keeps what it does not overwrite.
    pub fn writes<T>(self, h: &mut Handle<T>, access: Access, preserves: bool) -> Self {
        self.write(h, access, None, preserves, None)
    }

    /// Copy source (image or buffer).
    pub fn transfer_src<T>(self, h: &Handle<T>) -> Self {
        self.read(h, Access::TransferSrc, None, SamplerInfo::NEAREST_CLAMP)
    }

    pub fn transfer_src_range(self, h: &Handle<Image>, range: ImageRange) -> Self {
        self.read_range(h.id, h.version, Access::TransferSrc, None, SamplerInfo::NEAREST_CLAMP, range)
    }

    /// Copy / clear / fill destination, fully overwritten.
    pub fn transfer_dst<T>(self, h: &mut Handle<T>) -> Self {
        self.write(h, Access::TransferDst, None, false, None)
    }

    /// Copy destination that keeps what the copies do not cover (sub-region uploads).
    pub fn transfer_dst_keep<T>(self, h: &mut Handle<T>) -> Self {
        self.write(h, Access::TransferDst, None, true, None)
    }

    pub fn transfer_dst_range(self, h: &mut Handle<Image>, range: ImageRange) -> Self {
        self.write_range(h, Access::TransferDst, None, false, None, range)
    }

    /// Indirect draw / dispatch arguments (produced on the GPU by an earlier pass, or imported).
    pub fn indirect(self, h: &Handle<Buffer>) -> Self {
        self.read(h, Access::IndirectRead, None, SamplerInfo::NEAREST_CLAMP)
    }

    pub fn vertex_buffer(self, h: &Handle<Buffer>) -> Self {
        self.read(h, Access::VertexRead, None, SamplerInfo::NEAREST_CLAMP)
    }

    pub fn index_buffer(self, h: &Handle<Buffer>) -> Self {
        self.read(h, Access::IndexRead, None, SamplerInfo::NEAREST_CLAMP)
    }

    /// A tracked uniform buffer (written by an earlier pass or imported).
    pub fn uniform_read(self, b: Binding, h: &Handle<Buffer>) -> Self {
        self.read(h, Access::UniformRead, Some(b), SamplerInfo::NEAREST_CLAMP)
    }

    /// The host reads `h` after this frame's fence (readback): the pass is kept, and the
    /// barrier before it makes the buffer's last write visible to the host.
    pub fn host_read(mut self, h: &Handle<Buffer>) -> Self {
        self.node.side_effect = true;
        self.read(h, Access::HostRead, None, SamplerInfo::NEAREST_CLAMP)
    }

    /// A uniform buffer owned outside the graph (written by the host before submit).
    pub fn uniform(mut self, b: Binding, buf: &crate::vk::Buffer) -> Self {
        self.node.buffers.push((b, Descriptor::uniform(buf)));
        self
    }

    /// A storage buffer owned outside the graph and written by the host before submit (never by
    /// the GPU: GPU-written buffers are graph buffers).
    pub fn storage_buffer(mut self, b: Binding, buf: &crate::vk::Buffer) -> Self {
        self.node.buffers.push((b, Descriptor::storage(buf)));
        self
    }

    /// Begins dynamic rendering with this render area even when the pass has no attachments.
    pub fn render_area(mut self, extent: vk::Extent2D) -> Self {
        self.node.render_area = Some(extent);
        self
    }

    pub fn side_effect(mut self) -> Self {
        self.node.side_effect = true;
        self
    }

    /// Finishes the pass with the closure that records its commands.
    pub fn record(self, f: impl FnOnce(&mut PassContext) -> GfxResult<()> + 'a) {
        self.graph.passes.push(self.node);
        self.graph.records.push(Some(Box::new(f)));
    }

    /// Finishes a pass with no commands (used by tests of the compiler).
    pub fn finish(self) {
        self.graph.passes.push(self.node);
        self.graph.records.push(None);
    }
}
