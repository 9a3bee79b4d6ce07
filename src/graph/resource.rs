//! Typed, versioned resource handles and descriptions: images of every shape (2D / 3D, mip
//! chains, array layers) and buffers, transient, imported or resident (history / persistent).
use ash::vk;
use std::marker::PhantomData;

/// Marker for image resources.
#[derive(Debug)]
pub enum Image {}

/// Marker for buffer resources (the graph's; the owned Vulkan wrapper is `crate::vk::Buffer`).
#[derive(Debug)]
pub enum Buffer {}

/// A graph resource at one version. Writing a handle (`&mut`) bumps its version, so a pass that
/// holds an old version cannot silently read data written after it.
#[derive(Debug)]
pub struct Handle<T> {
    pub(crate) id: u32,
    pub(crate) version: u32,
    pub(crate) _m: PhantomData<T>,
}

impl<T> Clone for Handle<T> {
    fn clone(&self) -> Self {
        Self { id: self.id, version: self.version, _m: PhantomData }
    }
}

impl<T> PartialEq for Handle<T> {
    fn eq(&self, o: &Self) -> bool {
        self.id == o.id && self.version == o.version
    }
}

impl<T> Handle<T> {
    pub(crate) fn new(id: u32) -> Self {
        Self { id, version: 0, _m: PhantomData }
    }
    pub fn id(&self) -> u32 {
        self.id
    }
    pub fn version(&self) -> u32 {
        self.version
    }
}

/// How big a transient image is: fixed (2D or 3D), or relative to the graph's output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SizeClass {
    Absolute { width: u32, height: u32 },
    /// A 3D image of this many texels per side.
    Absolute3D { width: u32, height: u32, depth: u32 },
    /// `scale` × the output extent (1.0 = full resolution, 0.5 = half).
    Relative { scale: f32 },
}

impl SizeClass {
    pub const FULL: SizeClass = SizeClass::Relative { scale: 1.0 };
    pub const HALF: SizeClass = SizeClass::Relative { scale: 0.5 };

    pub fn d3(extent: [u32; 3]) -> Self {
        SizeClass::Absolute3D { width: extent[0], height: extent[1], depth: extent[2] }
    }

    /// The 2D extent (width and height of a 3D size).
    pub fn resolve(&self, output: vk::Extent2D) -> vk::Extent2D {
        let e = self.resolve3(output);
        vk::Extent2D { width: e.width, height: e.height }
    }

    pub fn resolve3(&self, output: vk::Extent2D) -> vk::Extent3D {
        match *self {
            SizeClass::Absolute { width, height } => vk::Extent3D { width: width.max(1), height: height.max(1), depth: 1 },
            SizeClass::Absolute3D { width, height, depth } => vk::Extent3D { width: width.max(1), height: height.max(1), depth: depth.max(1) },
            SizeClass::Relative { scale } => vk::Extent3D {
                width: ((output.width as f32 * scale).round() as u32).max(1),
                height: ((output.height as f32 * scale).round() as u32).max(1),
                depth: 1,
            },
        }
    }

    pub fn is_3d(&self) -> bool {
        matches!(self, SizeClass::Absolute3D { .. })
    }
}

/// Mip levels of a full chain down to 1x1(x1).
pub fn full_mip_count(e: vk::Extent3D) -> u32 {
    32 - e.width.max(e.height).max(e.depth).max(1).leading_zeros()
}

/// Description of a graph-owned image: what it is, not how it is used (usage is inferred).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageDesc {
    pub format: vk::Format,
    pub size: SizeClass,
    /// Mip levels (1 = none; `u32::MAX` = the full chain for the resolved size).
    pub mip_levels: u32,
    /// Array layers (2D images only).
    pub layers: u32,
}

impl ImageDesc {
    pub fn new(format: vk::Format, size: SizeClass) -> Self {
        Self { format, size, mip_levels: 1, layers: 1 }
    }
    /// A 3D image of `extent` texels.
    pub fn d3(format: vk::Format, extent: [u32; 3]) -> Self {
        Self::new(format, SizeClass::d3(extent))
    }
    pub fn rgba16f(size: SizeClass) -> Self {
        Self::new(vk::Format::R16G16B16A16_SFLOAT, size)
    }
    pub fn rgba8(size: SizeClass) -> Self {
        Self::new(vk::Format::R8G8B8A8_UNORM, size)
    }
    pub fn depth32(size: SizeClass) -> Self {
        Self::new(vk::Format::D32_SFLOAT, size)
    }
    pub fn r8(size: SizeClass) -> Self {
        Self::new(vk::Format::R8_UNORM, size)
    }
    pub fn mips(mut self, n: u32) -> Self {
        self.mip_levels = n.max(1);
        self
    }
    /// The full mip chain of the resolved size.
    pub fn full_mips(mut self) -> Self {
        self.mip_levels = u32::MAX;
        self
    }
    pub fn layers(mut self, n: u32) -> Self {
        self.layers = n.max(1);
        self
    }
    /// The concrete shape against the graph's output extent.
    pub fn shape(&self, output: vk::Extent2D) -> ImageShape {
        let extent = self.size.resolve3(output);
        let full = full_mip_count(extent);
        ImageShape {
            format: self.format,
            ty: if self.size.is_3d() { vk::ImageType::TYPE_3D } else { vk::ImageType::TYPE_2D },
            extent,
            mip_levels: self.mip_levels.clamp(1, full),
            layers: if self.size.is_3d() { 1 } else { self.layers.max(1) },
        }
    }
}

/// A resolved image shape: format, dimensionality, extent, mips and layers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ImageShape {
    pub format: vk::Format,
    pub ty: vk::ImageType,
    pub extent: vk::Extent3D,
    pub mip_levels: u32,
    pub layers: u32,
}

impl ImageShape {
    pub fn d2(format: vk::Format, extent: vk::Extent2D) -> Self {
        Self { format, ty: vk::ImageType::TYPE_2D, extent: vk::Extent3D { width: extent.width, height: extent.height, depth: 1 }, mip_levels: 1, layers: 1 }
    }
    pub fn extent2d(&self) -> vk::Extent2D {
        vk::Extent2D { width: self.extent.width, height: self.extent.height }
    }
    /// Extent of mip `level`.
    pub fn mip_extent(&self, level: u32) -> vk::Extent3D {
        let f = |x: u32| (x >> level).max(1);
        vk::Extent3D { width: f(self.extent.width), height: f(self.extent.height), depth: f(self.extent.depth) }
    }
    pub fn subresources(&self) -> usize {
        (self.mip_levels * self.layers) as usize
    }
    /// Bytes of all mips and layers (texel size × texels; no padding).
    pub fn bytes(&self) -> u64 {
        let per = crate::vk::image::format_bytes(self.format) as u64;
        (0..self.mip_levels)
            .map(|m| {
                let e = self.mip_extent(m);
                e.width as u64 * e.height as u64 * e.depth as u64
            })
            .sum::<u64>()
            * self.layers as u64
            * per
    }
    pub fn info(&self, usage: vk::ImageUsageFlags) -> crate::vk::ImageInfo {
        crate::vk::ImageInfo { format: self.format, extent: self.extent, mip_levels: self.mip_levels, layers: self.layers, usage, ty: self.ty }
    }
    pub fn from_info(i: &crate::vk::ImageInfo) -> Self {
        Self { format: i.format, ty: i.ty, extent: i.extent, mip_levels: i.mip_levels, layers: i.layers }
    }
}

/// A subresource range of an image: mips `base_mip .. base_mip + mips`, layers likewise.
/// `u32::MAX` counts mean "to the end".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ImageRange {
    pub base_mip: u32,
    pub mips: u32,
    pub base_layer: u32,
    pub layers: u32,
}

impl ImageRange {
    pub const ALL: ImageRange = ImageRange { base_mip: 0, mips: u32::MAX, base_layer: 0, layers: u32::MAX };
    /// One mip level, every layer.
    pub fn mip(level: u32) -> Self {
        Self { base_mip: level, mips: 1, ..Self::ALL }
    }
    /// `count` mips from `base`, every layer.
    pub fn mips(base: u32, count: u32) -> Self {
        Self { base_mip: base, mips: count, ..Self::ALL }
    }
    /// One array layer, every mip.
    pub fn layer(layer: u32) -> Self {
        Self { base_layer: layer, layers: 1, ..Self::ALL }
    }
    /// One mip of one layer.
    pub fn mip_layer(level: u32, layer: u32) -> Self {
        Self { base_mip: level, mips: 1, base_layer: layer, layers: 1 }
    }
    /// Clamped to `shape`: (base mip, mip count, base layer, layer count); None when empty.
    pub fn resolve(&self, shape: &ImageShape) -> Option<(u32, u32, u32, u32)> {
        let cm = shape.mip_levels.saturating_sub(self.base_mip).min(self.mips);
        let cl = shape.layers.saturating_sub(self.base_layer).min(self.layers);
        (cm > 0 && cl > 0).then_some((self.base_mip, cm, self.base_layer, cl))
    }
    /// Whether this range covers every subresource of `shape`.
    pub fn is_full(&self, shape: &ImageShape) -> bool {
        self.resolve(shape) == Some((0, shape.mip_levels, 0, shape.layers))
    }
    pub fn overlaps(&self, o: &ImageRange, shape: &ImageShape) -> bool {
        match (self.resolve(shape), o.resolve(shape)) {
            (Some((m0, mc, l0, lc)), Some((n0, nc, k0, kc))) => m0 < n0 + nc && n0 < m0 + mc && l0 < k0 + kc && k0 < l0 + lc,
            _ => false,
        }
    }
}

/// A single-mip 2D image owned outside the graph (swapchain image, readback target). Kept as a
/// plain struct for the frame targets; any other shape is an [`ImageImport`].
#[derive(Clone, Copy, Debug)]
pub struct ImportedImage {
    pub image: vk::Image,
    pub view: vk::ImageView,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    /// State the image is in when the graph starts (layout UNDEFINED discards contents).
    pub initial_layout: vk::ImageLayout,
    pub initial_stages: vk::PipelineStageFlags2,
    pub initial_access: vk::AccessFlags2,
}

impl ImportedImage {
    /// An engine-owned image (any shape) that enters the graph in `layout` (every subresource),
    /// last touched by `stages` / `access` (layout UNDEFINED: its contents are discarded).
    pub fn owned(img: &crate::vk::Image, layout: vk::ImageLayout, stages: vk::PipelineStageFlags2, access: vk::AccessFlags2) -> ImageImport {
        ImageImport { image: img.raw, view: img.view, shape: ImageShape::from_info(&img.info), initial_layout: layout, initial_stages: stages, initial_access: access }
    }

    /// An engine-owned image a graph writes and later work samples outside it (the UI's
    /// textures): once `written`, last sampled in `stages` in SHADER_READ_ONLY_OPTIMAL (the
    /// write after it waits for those reads); before that, contents undefined.
    pub fn sampled_before(img: &crate::vk::Image, written: bool, stages: vk::PipelineStageFlags2) -> ImageImport {
        match written {
            true => Self::owned(img, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, stages, vk::AccessFlags2::SHADER_SAMPLED_READ),
            false => Self::owned(img, vk::ImageLayout::UNDEFINED, vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
        }
    }
}

/// An image of any shape owned outside the graph. Every subresource starts in the same state.
#[derive(Clone, Copy, Debug)]
pub struct ImageImport {
    pub image: vk::Image,
    /// A view of every subresource (3D, 2D or 2D array); per-range views are made by the executor.
    pub view: vk::ImageView,
    pub shape: ImageShape,
    pub initial_layout: vk::ImageLayout,
    pub initial_stages: vk::PipelineStageFlags2,
    pub initial_access: vk::AccessFlags2,
}

impl From<ImportedImage> for ImageImport {
    fn from(i: ImportedImage) -> Self {
        Self {
            image: i.image,
            view: i.view,
            shape: ImageShape::d2(i.format, i.extent),
            initial_layout: i.initial_layout,
            initial_stages: i.initial_stages,
            initial_access: i.initial_access,
        }
    }
}

/// A graph-owned (transient) buffer: pooled per frame in flight, usage inferred, contents
/// undefined at the start of the frame (the first access must write it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BufferDesc {
    pub size: u64,
}

impl BufferDesc {
    pub fn new(size: u64) -> Self {
        Self { size }
    }
}

/// Where an imported buffer's previous accesses come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BufferOrigin {
    /// Carried by the executor from the last frame that used this buffer (a persistent,
    /// engine-owned buffer: face lists, indirect arguments). A buffer the executor has not
    /// seen yet is assumed written by anything before (a full memory dependency).
    Tracked,
    /// Last written by `stages` / `access` (`NONE`: nothing pending, e.g. uploaded and
    /// published before the frame).
    Given { stages: vk::PipelineStageFlags2, access: vk::AccessFlags2 },
    /// The full state the executor carried from the last frame (filled in for `Tracked`).
    Carried(SubState),
}

/// A buffer owned outside the graph.
#[derive(Clone, Copy, Debug)]
pub struct ImportedBuffer {
    pub buffer: vk::Buffer,
    pub size: u64,
    pub origin: BufferOrigin,
}

impl ImportedBuffer {
    /// An engine-owned buffer whose state the executor carries between frames.
    pub fn owned(b: &crate::vk::Buffer) -> Self {
        Self { buffer: b.raw, size: b.size, origin: BufferOrigin::Tracked }
    }
    /// An engine-owned buffer entering in the given state.
    pub fn with_state(b: &crate::vk::Buffer, stages: vk::PipelineStageFlags2, access: vk::AccessFlags2) -> Self {
        Self { buffer: b.raw, size: b.size, origin: BufferOrigin::Given { stages, access } }
    }
}

/// The access state of one subresource (or of a buffer), as the compiler tracks it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SubState {
    pub layout: vk::ImageLayout,
    pub write_stages: vk::PipelineStageFlags2,
    pub write_access: vk::AccessFlags2,
    pub read_stages: vk::PipelineStageFlags2,
    /// Stages the last write has been made visible to.
    pub visible: vk::PipelineStageFlags2,
}

/// History (ping-pong pair) or persistent (one image) resources, owned by the executor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ResidentKind {
    History,
    Persistent,
}

/// One image of a resident resource as this frame's graph sees it.
#[derive(Clone, Debug)]
pub struct ResidentImage {
    /// The name the resource is registered under (shared by both images of a history).
    pub key: String,
    pub kind: ResidentKind,
    pub desc: ImageDesc,
    /// Which image of the pair (always 0 for persistent resources).
    pub index: u8,
    /// This handle is a history's `previous` (read-only by convention).
    pub previous: bool,
    /// The contents are valid (written or cleared by an earlier frame); otherwise the image is
    /// cleared to zero before its first read this frame.
    pub valid: bool,
    /// Per-subresource state at the start of the frame (layer-major: layer * mips + mip);
    /// empty when the image is new.
    pub initial: Vec<SubState>,
}

#[derive(Clone, Debug)]
pub enum ResourceKind {
    Transient(ImageDesc),
    Imported(ImageImport),
    Resident(ResidentImage),
    TransientBuffer(BufferDesc),
    ImportedBuffer(ImportedBuffer),
}

#[derive(Clone, Debug)]
pub struct ResourceNode {
    pub name: String,
    pub kind: ResourceKind,
    /// Number of versions created so far (0 = never written).
    pub versions: u32,
}

impl ResourceNode {
    pub fn is_buffer(&self) -> bool {
        matches!(self.kind, ResourceKind::TransientBuffer(_) | ResourceKind::ImportedBuffer(_))
    }
    /// Whether version 0 holds data (imports and resident images).
    pub fn external(&self) -> bool {
        matches!(self.kind, ResourceKind::Imported(_) | ResourceKind::Resident(_) | ResourceKind::ImportedBuffer(_))
    }
    /// The image shape (None for buffers).
    pub fn shape(&self, output: vk::Extent2D) -> Option<ImageShape> {
        match &self.kind {
            ResourceKind::Transient(d) => Some(d.shape(output)),
            ResourceKind::Resident(r) => Some(r.desc.shape(output)),
            ResourceKind::Imported(i) => Some(i.shape),
            _ => None,
        }
    }
    pub fn buffer_size(&self) -> Option<u64> {
        match &self.kind {
            ResourceKind::TransientBuffer(d) => Some(d.size),
            ResourceKind::ImportedBuffer(b) => Some(b.size),
            _ => None,
        }
    }
    pub fn format(&self) -> vk::Format {
        self.shape(vk::Extent2D { width: 1, height: 1 }).map(|s| s.format).unwrap_or(vk::Format::UNDEFINED)
    }
    pub fn extent(&self, output: vk::Extent2D) -> vk::Extent2D {
        self.shape(output).map(|s| s.extent2d()).unwrap_or_default()
    }
    /// Bytes of the resource (all mips and layers of an image).
    pub fn bytes(&self, output: vk::Extent2D) -> u64 {
        self.shape(output).map(|s| s.bytes()).or(self.buffer_size()).unwrap_or(0)
    }
}
