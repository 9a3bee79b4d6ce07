//! Building a frame's graph: resources, passes and the accesses they declare.
use super::execute::PassContext;
use super::resource::{Handle, Image, ImageDesc, ImportedImage, ResourceKind, ResourceNode};
use crate::shaders::Binding;
use crate::vk::{Access, Buffer, Descriptor, GfxResult, PassKind, SamplerInfo};
use ash::vk;

/// Clear value of an attachment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Clear {
    Color([f32; 4]),
    Depth(f32),
}

/// One declared access of a pass to a graph image.
#[derive(Clone, Debug)]
pub struct PassAccess {
    pub resource: u32,
    /// The version read, or for writes the version this pass produces.
    pub version: u32,
    pub access: Access,
    /// Descriptor binding (sampled / storage images); None for attachments and copies.
    pub binding: Option<Binding>,
    pub sampler: SamplerInfo,
    /// A write that keeps the previous contents (load op, read-modify-write).
    pub preserves: bool,
    /// Attachment clear value.
    pub clear: Option<Clear>,
}

pub type RecordFn<'a> = Box<dyn FnOnce(&mut PassContext) -> GfxResult<()> + 'a>;

#[derive(Clone, Debug)]
pub struct PassNode {
    pub name: String,
    pub kind: PassKind,
    pub accesses: Vec<PassAccess>,
    /// Buffers bound as descriptors (host-written per frame; not tracked for barriers).
    pub buffers: Vec<(Binding, Descriptor)>,
    /// Kept even if nothing reads its outputs (readback, present copies).
    pub side_effect: bool,
    /// Render area of a graphics pass without attachments (e.g. the GPU voxelizer, whose area
    /// is the voxel resolution): dynamic rendering begins with no attachments and this extent.
    pub render_area: Option<vk::Extent2D>,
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
}

impl<'a> Graph<'a> {
    /// A graph whose relative size classes resolve against `output`.
    pub fn new(output: vk::Extent2D) -> Self {
        Self { resources: Vec::new(), passes: Vec::new(), records: Vec::new(), exports: Vec::new(), output }
    }

    pub fn create(&mut self, name: &str, desc: ImageDesc) -> Handle<Image> {
        self.resources.push(ResourceNode { name: name.into(), kind: ResourceKind::Transient(desc), versions: 0 });
        Handle::new(self.resources.len() as u32 - 1)
    }

    /// Brings an outside image in; its contents at version 0 are whatever `img.initial_layout` holds.
    pub fn import(&mut self, name: &str, img: ImportedImage) -> Handle<Image> {
        self.resources.push(ResourceNode { name: name.into(), kind: ResourceKind::Imported(img), versions: 0 });
        Handle::new(self.resources.len() as u32 - 1)
    }

    /// Keeps `h` (and everything it depends on) alive and leaves it in `access`'s state.
    pub fn export(&mut self, h: &Handle<Image>, access: Access) {
        self.exports.push(Export { resource: h.id, version: h.version, access });
    }

    pub fn pass(&mut self, name: &str, kind: PassKind) -> PassBuilder<'_, 'a> {
        PassBuilder {
            graph: self,
            node: PassNode { name: name.into(), kind, accesses: Vec::new(), buffers: Vec::new(), side_effect: false, render_area: None },
        }
    }

    pub fn resource(&self, h: &Handle<Image>) -> &ResourceNode {
        &self.resources[h.id as usize]
    }

    pub fn extent(&self, h: &Handle<Image>) -> vk::Extent2D {
        self.resources[h.id as usize].extent(self.output)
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
    fn read(mut self, h: &Handle<Image>, access: Access, binding: Option<Binding>, sampler: SamplerInfo) -> Self {
        self.node.accesses.push(PassAccess { resource: h.id, version: h.version, access, binding, sampler, preserves: false, clear: None });
        self
    }

    fn write(mut self, h: &mut Handle<Image>, access: Access, binding: Option<Binding>, preserves: bool, clear: Option<Clear>) -> Self {
        let res = &mut self.graph.resources[h.id as usize];
        res.versions += 1;
        h.version = res.versions;
        self.node.accesses.push(PassAccess {
            resource: h.id,
            version: h.version,
            access,
            binding,
            sampler: SamplerInfo::NEAREST_CLAMP,
            preserves,
            clear,
        });
        self
    }

    /// Colour attachment: cleared when `clear` is given, loaded otherwise.
    pub fn color(self, h: &mut Handle<Image>, clear: Option<[f32; 4]>) -> Self {
        let preserves = clear.is_none();
        self.write(h, Access::ColorWrite, None, preserves, clear.map(Clear::Color))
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

    pub fn storage_read(self, b: Binding, h: &Handle<Image>) -> Self {
        self.read(h, Access::StorageRead, Some(b), SamplerInfo::NEAREST_CLAMP)
    }

    /// Storage image fully overwritten by the pass.
    pub fn storage_write(self, b: Binding, h: &mut Handle<Image>) -> Self {
        self.write(h, Access::StorageWrite, Some(b), false, None)
    }

    /// Storage image read and written (keeps previous contents).
    pub fn storage_rw(self, b: Binding, h: &mut Handle<Image>) -> Self {
        self.write(h, Access::StorageWrite, Some(b), true, None)
    }

    /// A read of an image that the pass binds outside the graph (a pooled descriptor set):
    /// ordered and transitioned like any read, but bound by nothing.
    pub fn reads(self, h: &Handle<Image>, access: Access) -> Self {
        self.read(h, access, None, SamplerInfo::NEAREST_CLAMP)
    }

    pub fn transfer_src(self, h: &Handle<Image>) -> Self {
        self.read(h, Access::TransferSrc, None, SamplerInfo::NEAREST_CLAMP)
    }

    pub fn transfer_dst(self, h: &mut Handle<Image>) -> Self {
        self.write(h, Access::TransferDst, None, false, None)
    }

    /// A uniform buffer owned outside the graph (written by the host before submit).
    pub fn uniform(mut self, b: Binding, buf: &Buffer) -> Self {
        self.node.buffers.push((b, Descriptor::uniform(buf)));
        self
    }

    /// A storage buffer owned outside the graph (written by the host before submit).
    pub fn storage_buffer(mut self, b: Binding, buf: &Buffer) -> Self {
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
