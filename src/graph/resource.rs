//! Typed, versioned resource handles and descriptions.
use ash::vk;
use std::marker::PhantomData;

/// Marker for image resources.
#[derive(Debug)]
pub enum Image {}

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

/// How big a transient image is: fixed, or relative to the graph's output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SizeClass {
    Absolute { width: u32, height: u32 },
    /// `scale` × the output extent (1.0 = full resolution, 0.5 = half).
    Relative { scale: f32 },
}

impl SizeClass {
    pub const FULL: SizeClass = SizeClass::Relative { scale: 1.0 };
    pub const HALF: SizeClass = SizeClass::Relative { scale: 0.5 };

    pub fn resolve(&self, output: vk::Extent2D) -> vk::Extent2D {
        match *self {
            SizeClass::Absolute { width, height } => vk::Extent2D { width: width.max(1), height: height.max(1) },
            SizeClass::Relative { scale } => vk::Extent2D {
                width: ((output.width as f32 * scale).round() as u32).max(1),
                height: ((output.height as f32 * scale).round() as u32).max(1),
            },
        }
    }
}

/// Description of a transient image: what it is, not how it is used (usage is inferred).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageDesc {
    pub format: vk::Format,
    pub size: SizeClass,
}

impl ImageDesc {
    pub fn new(format: vk::Format, size: SizeClass) -> Self {
        Self { format, size }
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
}

/// An image owned outside the graph (swapchain image, readback target, persistent history).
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
    /// An engine-owned 2D image that enters the graph in `layout`, last touched by `stages` /
    /// `access` (layout UNDEFINED: its contents are discarded).
    pub fn owned(img: &crate::vk::Image, layout: vk::ImageLayout, stages: vk::PipelineStageFlags2, access: vk::AccessFlags2) -> Self {
        Self { image: img.raw, view: img.view, format: img.info.format, extent: img.extent2d(), initial_layout: layout, initial_stages: stages, initial_access: access }
    }
}

#[derive(Clone, Debug)]
pub enum ResourceKind {
    Transient(ImageDesc),
    Imported(ImportedImage),
}

#[derive(Clone, Debug)]
pub struct ResourceNode {
    pub name: String,
    pub kind: ResourceKind,
    /// Number of versions created so far (0 = never written).
    pub versions: u32,
}

impl ResourceNode {
    pub fn format(&self) -> vk::Format {
        match &self.kind {
            ResourceKind::Transient(d) => d.format,
            ResourceKind::Imported(i) => i.format,
        }
    }
    pub fn extent(&self, output: vk::Extent2D) -> vk::Extent2D {
        match &self.kind {
            ResourceKind::Transient(d) => d.size.resolve(output),
            ResourceKind::Imported(i) => i.extent,
        }
    }
}
