//! Owned images and views, debug-named, destroyed through the deletion queue.
use super::deletion::Deletable;
use super::error::{GfxError, GfxResult, VkContext};
use super::gpu::{Gpu, Shared};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ImageInfo {
    pub format: vk::Format,
    pub extent: vk::Extent3D,
    pub mip_levels: u32,
    pub layers: u32,
    pub usage: vk::ImageUsageFlags,
    pub ty: vk::ImageType,
}

impl ImageInfo {
    pub fn d2(format: vk::Format, width: u32, height: u32, usage: vk::ImageUsageFlags) -> Self {
        Self { format, extent: vk::Extent3D { width, height, depth: 1 }, mip_levels: 1, layers: 1, usage, ty: vk::ImageType::TYPE_2D }
    }
    /// A 3D image (one mip, one layer).
    pub fn d3(format: vk::Format, extent: [u32; 3], usage: vk::ImageUsageFlags) -> Self {
        let [width, height, depth] = extent;
        Self { format, extent: vk::Extent3D { width, height, depth }, mip_levels: 1, layers: 1, usage, ty: vk::ImageType::TYPE_3D }
    }
    pub fn with_mips(mut self) -> Self {
        self.mip_levels = mip_count(self.extent.width, self.extent.height);
        self
    }
    pub fn aspect(&self) -> vk::ImageAspectFlags {
        aspect_of(self.format)
    }
    /// Bytes of memory this image would take at 1 byte granularity of its texels (estimate).
    pub fn approx_bytes(&self) -> u64 {
        let texels = self.extent.width as u64 * self.extent.height as u64 * self.extent.depth as u64 * self.layers as u64;
        let mips = if self.mip_levels > 1 { 4 } else { 3 };
        texels * format_bytes(self.format) as u64 * mips / 3
    }
}

pub fn mip_count(w: u32, h: u32) -> u32 {
    32 - w.max(h).max(1).leading_zeros()
}

pub fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D32_SFLOAT | vk::Format::D16_UNORM => vk::ImageAspectFlags::DEPTH,
        vk::Format::D24_UNORM_S8_UINT | vk::Format::D32_SFLOAT_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        _ => vk::ImageAspectFlags::COLOR,
    }
}

pub fn format_bytes(format: vk::Format) -> u32 {
    match format {
        vk::Format::R8_UNORM | vk::Format::R8_UINT => 1,
        vk::Format::R8G8_UNORM | vk::Format::R16_SFLOAT | vk::Format::R16_UNORM => 2,
        vk::Format::R16G16B16A16_SFLOAT | vk::Format::R32G32_SFLOAT => 8,
        vk::Format::R32G32B32A32_SFLOAT => 16,
        _ => 4,
    }
}

pub struct Image {
    shared: Arc<Shared>,
    pub raw: vk::Image,
    pub view: vk::ImageView,
    allocation: Option<Allocation>,
    pub info: ImageInfo,
    pub name: String,
}

impl Image {
    pub fn new(gpu: &Gpu, name: &str, info: ImageInfo) -> GfxResult<Self> {
        let e = info.extent;
        let (max, max_depth, limit) = if info.ty == vk::ImageType::TYPE_3D {
            let m = gpu.limits().max_image_dimension3_d;
            (m, m, "maxImageDimension3D")
        } else {
            (gpu.limits().max_image_dimension2_d, 1, "maxImageDimension2D")
        };
        if e.width == 0 || e.height == 0 || e.depth == 0 || e.width > max || e.height > max || e.depth > max_depth {
            return Err(GfxError::Invalid(format!(
                "image '{name}': size {}x{}x{} outside 1..={max} (the device's {limit})",
                e.width, e.height, e.depth
            )));
        }
        let dev = gpu.raw();
        let ci = vk::ImageCreateInfo::default()
            .image_type(info.ty)
            .format(info.format)
            .extent(e)
            .mip_levels(info.mip_levels)
            .array_layers(info.layers)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(info.usage)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid device and create info.
        let raw = unsafe { dev.create_image(&ci, None) }.ctx("vkCreateImage")?;
        // SAFETY: `raw` belongs to this device.
        let requirements = unsafe { dev.get_image_memory_requirements(raw) };
        let alloc = gpu.shared.allocator()?.allocate(&AllocationCreateDesc {
                name,
                requirements,
                location: MemoryLocation::GpuOnly,
                linear: false,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            });
        let allocation = match alloc {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: the image is unused.
                unsafe { dev.destroy_image(raw, None) };
                let reason = e.to_string();
                return Err(GfxError::Alloc { name: name.into(), reason });
            }
        };
        // SAFETY: memory from the allocator for these requirements.
        unsafe { dev.bind_image_memory(raw, allocation.memory(), allocation.offset()) }.ctx("vkBindImageMemory")?;
        let view_ty = match info.ty {
            vk::ImageType::TYPE_3D => vk::ImageViewType::TYPE_3D,
            _ if info.layers > 1 => vk::ImageViewType::TYPE_2D_ARRAY,
            _ => vk::ImageViewType::TYPE_2D,
        };
        let vi = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(view_ty)
            .format(info.format)
            .subresource_range(full_range(&info));
        // A view needs a usage that views allow (a copy-only image has none: null view).
        use vk::ImageUsageFlags as U;
        let viewable = info.usage.intersects(U::SAMPLED | U::STORAGE | U::COLOR_ATTACHMENT | U::DEPTH_STENCIL_ATTACHMENT | U::INPUT_ATTACHMENT | U::TRANSIENT_ATTACHMENT);
        let view = if viewable {
            // SAFETY: the image is bound to memory.
            unsafe { dev.create_image_view(&vi, None) }.ctx("vkCreateImageView")?
        } else {
            vk::ImageView::null()
        };
        gpu.device().set_name(raw, name);
        if viewable {
            gpu.device().set_name(view, &format!("{name}.view"));
        }
        Ok(Self { shared: gpu.shared.clone(), raw, view, allocation: Some(allocation), info, name: name.into() })
    }

    pub fn extent2d(&self) -> vk::Extent2D {
        vk::Extent2D { width: self.info.extent.width, height: self.info.extent.height }
    }
}

pub fn full_range(info: &ImageInfo) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: info.aspect(),
        base_mip_level: 0,
        level_count: info.mip_levels,
        base_array_layer: 0,
        layer_count: info.layers,
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        if self.view != vk::ImageView::null() {
            self.shared.defer(Deletable::ImageView(self.view));
        }
        if let Some(a) = self.allocation.take() {
            self.shared.defer(Deletable::Image(self.raw, a));
        }
    }
}

/// An extra view of part of an image (one mip, one layer), destroyed through the deletion queue.
pub struct ImageView {
    shared: Arc<Shared>,
    pub raw: vk::ImageView,
}

impl ImageView {
    /// A view of `range` of `image` (2D, 2D array or 3D, as `ty` and the layer count say).
    pub fn new(gpu: &Gpu, name: &str, image: vk::Image, ty: vk::ImageType, format: vk::Format, range: vk::ImageSubresourceRange) -> GfxResult<Self> {
        let view_ty = match ty {
            vk::ImageType::TYPE_3D => vk::ImageViewType::TYPE_3D,
            _ if range.layer_count > 1 => vk::ImageViewType::TYPE_2D_ARRAY,
            _ => vk::ImageViewType::TYPE_2D,
        };
        let vi = vk::ImageViewCreateInfo::default().image(image).view_type(view_ty).format(format).subresource_range(range);
        // SAFETY: the caller's image is alive (the graph holds it for the frame); valid range.
        let raw = unsafe { gpu.raw().create_image_view(&vi, None) }.ctx("vkCreateImageView")?;
        gpu.device().set_name(raw, name);
        Ok(Self { shared: gpu.shared.clone(), raw })
    }
}

impl Drop for ImageView {
    fn drop(&mut self) {
        self.shared.defer(Deletable::ImageView(self.raw));
    }
}
