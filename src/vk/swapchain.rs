//! Window surface and swapchain. OUT_OF_DATE / SUBOPTIMAL and a 0×0 (minimised) window are
//! states the caller handles by recreating or skipping frames, not errors.
use super::error::{GfxError, GfxResult, VkContext};
use super::gpu::Gpu;
use ash::{khr, vk};
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};

pub struct Swapchain {
    gpu: Gpu,
    surface_fn: khr::surface::Instance,
    pub surface: vk::SurfaceKHR,
    pub raw: vk::SwapchainKHR,
    pub format: vk::SurfaceFormatKHR,
    pub extent: vk::Extent2D,
    pub images: Vec<vk::Image>,
    pub views: Vec<vk::ImageView>,
    /// One per swapchain image (signalled by the submit that renders into it).
    pub rendered: Vec<vk::Semaphore>,
    pub vsync: bool,
}

/// Result of acquiring an image.
pub enum Acquire {
    Image { index: u32, suboptimal: bool },
    OutOfDate,
}

impl Swapchain {
    pub fn new(gpu: &Gpu, display: RawDisplayHandle, window: RawWindowHandle, extent: vk::Extent2D, vsync: bool) -> GfxResult<Self> {
        let inst = &gpu.shared.instance;
        // SAFETY: the handles come from a live winit window that outlives the swapchain (the
        // viewer drops the renderer before the window).
        let surface = unsafe { ash_window::create_surface(&inst.entry, &inst.raw, display, window, None) }.ctx("vkCreateSurfaceKHR")?;
        let surface_fn = khr::surface::Instance::new(&inst.entry, &inst.raw);
        let dev = gpu.device();
        // SAFETY: valid physical device and surface.
        let supported = unsafe { surface_fn.get_physical_device_surface_support(dev.physical, dev.queue_family, surface) }.ctx("vkGetPhysicalDeviceSurfaceSupportKHR")?;
        if !supported {
            // SAFETY: unused surface.
            unsafe { surface_fn.destroy_surface(surface, None) };
            return Err(GfxError::NoDevice("the device's queue cannot present to this window".into()));
        }
        // SAFETY: as above.
        let formats = unsafe { surface_fn.get_physical_device_surface_formats(dev.physical, surface) }.ctx("vkGetPhysicalDeviceSurfaceFormatsKHR")?;
        let format = formats
            .iter()
            .copied()
            .find(|f| f.format == vk::Format::B8G8R8A8_SRGB || f.format == vk::Format::R8G8B8A8_SRGB)
            .or_else(|| formats.first().copied())
            .ok_or_else(|| GfxError::NoDevice("surface has no formats".into()))?;
        let mut sc = Self {
            gpu: gpu.clone(),
            surface_fn,
            surface,
            raw: vk::SwapchainKHR::null(),
            format,
            extent,
            images: vec![],
            views: vec![],
            rendered: vec![],
            vsync,
        };
        sc.recreate(extent)?;
        Ok(sc)
    }

    fn loader(&self) -> GfxResult<&khr::swapchain::Device> {
        self.gpu.device().swapchain.as_ref().ok_or_else(|| GfxError::Invalid("device created without VK_KHR_swapchain".into()))
    }

    /// (Re)creates for `want` (the window's size). Returns false when the surface is 0×0.
    pub fn recreate(&mut self, want: vk::Extent2D) -> GfxResult<bool> {
        let gpu = self.gpu.clone();
        let dev = gpu.device();
        // SAFETY: valid physical device and surface.
        let caps = unsafe { self.surface_fn.get_physical_device_surface_capabilities(dev.physical, self.surface) }.ctx("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?;
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: want.width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: want.height.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        if extent.width == 0 || extent.height == 0 {
            return Ok(false);
        }
        // SAFETY: the device is idle before images are replaced.
        unsafe { dev.raw.device_wait_idle() }.ctx("vkDeviceWaitIdle")?;
        self.gpu.frame_completed(self.gpu.shared.current_frame());
        // SAFETY: as above.
        let modes = unsafe { self.surface_fn.get_physical_device_surface_present_modes(dev.physical, self.surface) }.unwrap_or_default();
        let mode = if !self.vsync && modes.contains(&vk::PresentModeKHR::IMMEDIATE) {
            vk::PresentModeKHR::IMMEDIATE
        } else if !self.vsync && modes.contains(&vk::PresentModeKHR::MAILBOX) {
            vk::PresentModeKHR::MAILBOX
        } else {
            vk::PresentModeKHR::FIFO
        };
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let old = self.raw;
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface)
            .min_image_count(count)
            .image_format(self.format.format)
            .image_color_space(self.format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC | vk::ImageUsageFlags::TRANSFER_DST)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(mode)
            .clipped(true)
            .old_swapchain(old);
        let loader = self.loader()?.clone();
        // SAFETY: valid surface; the old swapchain is retired by this call.
        let raw = unsafe { loader.create_swapchain(&info, None) }.ctx("vkCreateSwapchainKHR")?;
        self.destroy_views();
        if old != vk::SwapchainKHR::null() {
            // SAFETY: device idle; the old swapchain's images are no longer used.
            unsafe { loader.destroy_swapchain(old, None) };
        }
        self.raw = raw;
        self.extent = extent;
        // SAFETY: swapchain just created.
        self.images = unsafe { loader.get_swapchain_images(raw) }.ctx("vkGetSwapchainImagesKHR")?;
        for (i, &img) in self.images.iter().enumerate() {
            let vi = vk::ImageViewCreateInfo::default()
                .image(img)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(self.format.format)
                .subresource_range(vk::ImageSubresourceRange { aspect_mask: vk::ImageAspectFlags::COLOR, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 });
            // SAFETY: image owned by the swapchain.
            let view = unsafe { dev.raw.create_image_view(&vi, None) }.ctx("vkCreateImageView")?;
            // SAFETY: valid device.
            let sem = unsafe { dev.raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }.ctx("vkCreateSemaphore")?;
            dev.set_name(img, &format!("swapchain.image{i}"));
            dev.set_name(view, &format!("swapchain.view{i}"));
            dev.set_name(sem, &format!("swapchain.rendered{i}"));
            self.views.push(view);
            self.rendered.push(sem);
        }
        Ok(true)
    }

    fn destroy_views(&mut self) {
        let dev = &self.gpu.device().raw;
        // SAFETY: callers wait for the device to be idle first.
        unsafe {
            for v in self.views.drain(..) {
                dev.destroy_image_view(v, None);
            }
            for s in self.rendered.drain(..) {
                dev.destroy_semaphore(s, None);
            }
        }
    }

    pub fn acquire(&self, signal: vk::Semaphore) -> GfxResult<Acquire> {
        let loader = self.loader()?;
        // SAFETY: valid swapchain; the semaphore is unsignalled (its previous wait completed).
        match unsafe { loader.acquire_next_image(self.raw, u64::MAX, signal, vk::Fence::null()) } {
            Ok((index, suboptimal)) => Ok(Acquire::Image { index, suboptimal }),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquire::OutOfDate),
            Err(e) => Err(GfxError::Vk { call: "vkAcquireNextImageKHR", result: e }),
        }
    }

    /// Presents image `index`; returns true when the swapchain should be recreated.
    pub fn present(&self, index: u32) -> GfxResult<bool> {
        let loader = self.loader()?;
        let waits = [self.rendered[index as usize]];
        let scs = [self.raw];
        let idx = [index];
        let info = vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&scs).image_indices(&idx);
        // SAFETY: the image was rendered by a submit that signals `rendered[index]`.
        match unsafe { loader.queue_present(self.gpu.device().queue, &info) } {
            Ok(suboptimal) => Ok(suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(true),
            Err(e) => Err(GfxError::Vk { call: "vkQueuePresentKHR", result: e }),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // SAFETY: idle device; everything here is owned by this struct.
        unsafe {
            let _ = self.gpu.raw().device_wait_idle();
        }
        self.destroy_views();
        // SAFETY: as above.
        unsafe {
            if let Ok(l) = self.loader() {
                l.destroy_swapchain(self.raw, None);
            }
            self.surface_fn.destroy_surface(self.surface, None);
        }
    }
}

/// Instance extensions a window on this display needs.
pub fn window_extensions(display: RawDisplayHandle) -> GfxResult<Vec<&'static std::ffi::CStr>> {
    let exts = ash_window::enumerate_required_extensions(display).ctx("ash_window::enumerate_required_extensions")?;
    // SAFETY: ash-window returns pointers to static NUL-terminated extension-name constants.
    Ok(exts.iter().map(|&p| unsafe { std::ffi::CStr::from_ptr(p) }).collect())
}
