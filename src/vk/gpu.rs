//! `Gpu`: the shared context (instance, device, allocator, deferred deletion) that every owned
//! wrapper keeps alive through an `Arc`. Shutdown order is fixed in `Shared::drop`.
use super::deletion::{Deletable, DeletionQueue};
use super::device::Device;
use super::error::{GfxError, GfxResult, VkContext};
use super::instance::{Instance, InstanceOptions};
use super::validation::ValidationLog;
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use std::sync::atomic::{AtomicU64, Ordering};
use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex, MutexGuard};

pub struct Shared {
    pub device: Device,
    /// Shared with the egui renderer (which must be dropped before the `Gpu`).
    allocator: ManuallyDrop<Arc<Mutex<Allocator>>>,
    deletion: Mutex<DeletionQueue>,
    /// Number of the frame being recorded; objects dropped now are tagged with it.
    frame: AtomicU64,
    /// Highest frame number known to have finished on the GPU.
    completed: AtomicU64,
    /// Names of the pipelines created on this device, in creation order (`voxen info SCENE`
    /// and the tests that check a scene builds only what it needs).
    pipelines: Mutex<Vec<String>>,
    // Declared last: dropped after the device.
    pub instance: Instance,
}

impl Shared {
    pub fn raw(&self) -> &ash::Device {
        &self.device.raw
    }

    pub fn allocator(&self) -> GfxResult<MutexGuard<'_, Allocator>> {
        self.allocator.lock().map_err(|_| GfxError::Invalid("allocator mutex poisoned".into()))
    }

    /// The allocator itself, for libraries that allocate on their own (egui-ash-renderer).
    pub fn allocator_arc(&self) -> Arc<Mutex<Allocator>> {
        Arc::clone(&self.allocator)
    }

    /// Hands an object to the deletion queue, tagged with the frame being recorded.
    pub fn defer(&self, item: Deletable) {
        let frame = self.frame.load(Ordering::Acquire);
        if let Ok(mut q) = self.deletion.lock() {
            q.push(frame, item);
        }
    }

    pub fn current_frame(&self) -> u64 {
        self.frame.load(Ordering::Acquire)
    }

    pub fn validation(&self) -> &Arc<ValidationLog> {
        &self.instance.log
    }

    /// Records that pipeline `name` was created (called by `Pipeline::compute` / `graphics`).
    pub(super) fn pipeline_created(&self, name: &str) {
        if let Ok(mut p) = self.pipelines.lock() {
            p.push(name.to_string());
        }
    }
}

impl Drop for Shared {
    fn drop(&mut self) {
        // SAFETY: shutting down; nothing records or submits any more.
        unsafe {
            let _ = self.device.raw.device_wait_idle();
        }
        if let (Ok(mut q), Ok(mut a)) = (self.deletion.lock(), self.allocator.lock()) {
            q.drain(&self.device.raw, &mut a);
            a.report_memory_leaks(log::Level::Warn);
        }
        // SAFETY: taken exactly once, here; the allocator (and its memory blocks) must go
        // before the device.
        let alloc = unsafe { ManuallyDrop::take(&mut self.allocator) };
        if Arc::strong_count(&alloc) > 1 {
            log::error!("GPU allocator still shared at shutdown (drop the UI renderer before the Gpu)");
        }
        drop(alloc);
        // SAFETY: every child object was destroyed above; the instance outlives the device.
        unsafe { self.device.raw.destroy_device(None) };
    }
}

/// The engine's handle to the GPU. Cheap to clone.
#[derive(Clone)]
pub struct Gpu {
    pub shared: Arc<Shared>,
}

impl Gpu {
    pub fn new(opts: &InstanceOptions, need_swapchain: bool) -> GfxResult<Self> {
        let instance = Instance::new(opts)?;
        let device = Device::new(&instance, need_swapchain, &opts.masked_features)?;
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.raw.clone(),
            device: device.raw.clone(),
            physical_device: device.physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })
        .map_err(|e| GfxError::Alloc { name: "allocator".into(), reason: e.to_string() })?;
        Ok(Self {
            shared: Arc::new(Shared {
                device,
                allocator: ManuallyDrop::new(Arc::new(Mutex::new(allocator))),
                deletion: Mutex::new(DeletionQueue::default()),
                frame: AtomicU64::new(1),
                completed: AtomicU64::new(0),
                pipelines: Mutex::new(Vec::new()),
                instance,
            }),
        })
    }

    /// Headless, with validation (and synchronization validation) as the environment asks:
    /// always in debug builds and tests, or when `validate` is set.
    pub fn headless(validate: bool) -> GfxResult<Self> {
        Self::new(&InstanceOptions { validation: validate, sync_validation: validate, window_extensions: vec![], masked_features: vec![] }, false)
    }

    pub fn device(&self) -> &Device {
        &self.shared.device
    }

    pub fn raw(&self) -> &ash::Device {
        &self.shared.device.raw
    }

    pub fn validation(&self) -> &Arc<ValidationLog> {
        self.shared.validation()
    }

    /// Starts recording frame `n` (monotonic).
    pub fn begin_frame(&self, n: u64) {
        self.shared.frame.store(n, Ordering::Release);
    }

    /// Frame `n` has finished on the GPU: destroy what was dropped up to it.
    pub fn frame_completed(&self, n: u64) {
        self.shared.completed.fetch_max(n, Ordering::AcqRel);
        let done = self.shared.completed.load(Ordering::Acquire);
        if let (Ok(mut q), Ok(mut a)) = (self.shared.deletion.lock(), self.shared.allocator.lock()) {
            q.collect(done, &self.shared.device.raw, &mut a);
        }
    }

    /// Waits for the device to be idle and destroys everything pending.
    pub fn wait_idle(&self) -> GfxResult<()> {
        // SAFETY: plain wait on a valid device.
        unsafe { self.raw().device_wait_idle() }.ctx("vkDeviceWaitIdle")?;
        self.frame_completed(self.shared.current_frame());
        Ok(())
    }

    pub fn pending_deletions(&self) -> usize {
        self.shared.deletion.lock().map(|q| q.len()).unwrap_or(0)
    }

    /// What the device can do with `format` in optimal tiling.
    pub fn format_features(&self, format: vk::Format) -> vk::FormatFeatureFlags {
        // SAFETY: valid physical device of this instance.
        unsafe { self.shared.instance.raw.get_physical_device_format_properties(self.shared.device.physical, format) }.optimal_tiling_features
    }

    /// The largest image of `format`, `ty` and `usage` (optimal tiling) the device accepts, in
    /// bytes (`VkImageFormatProperties::maxResourceSize`); `None` if the combination is not
    /// supported at all.
    pub fn max_image_resource_size(&self, format: vk::Format, ty: vk::ImageType, usage: vk::ImageUsageFlags) -> Option<u64> {
        // SAFETY: valid physical device of this instance; plain query.
        let props = unsafe {
            self.shared.instance.raw.get_physical_device_image_format_properties(self.shared.device.physical, format, ty, vk::ImageTiling::OPTIMAL, usage, vk::ImageCreateFlags::empty())
        };
        props.ok().map(|p| p.max_resource_size)
    }

    /// Every image usage `format` supports (images whose later uses are not known yet).
    pub fn supported_usage(&self, format: vk::Format) -> vk::ImageUsageFlags {
        use vk::FormatFeatureFlags as F;
        use vk::ImageUsageFlags as U;
        let f = self.format_features(format);
        let mut u = U::empty();
        for (feature, usage) in [
            (F::SAMPLED_IMAGE, U::SAMPLED),
            (F::STORAGE_IMAGE, U::STORAGE),
            (F::COLOR_ATTACHMENT, U::COLOR_ATTACHMENT),
            (F::DEPTH_STENCIL_ATTACHMENT, U::DEPTH_STENCIL_ATTACHMENT),
            (F::TRANSFER_SRC, U::TRANSFER_SRC),
            (F::TRANSFER_DST, U::TRANSFER_DST),
        ] {
            if f.contains(feature) {
                u |= usage;
            }
        }
        u
    }

    /// Names of every pipeline created on this device so far (rebuilt ones repeat).
    pub fn pipelines_created(&self) -> Vec<String> {
        self.shared.pipelines.lock().map(|p| p.clone()).unwrap_or_default()
    }

    /// The live GPU allocations (name and bytes) and the bytes of device memory blocks the
    /// allocator holds, from gpu-allocator's report.
    pub fn memory_report(&self) -> GfxResult<MemoryReport> {
        let r = self.shared.allocator()?.generate_report();
        Ok(MemoryReport {
            allocations: r.allocations.iter().map(|a| (a.name.clone(), a.size)).collect(),
            allocated_bytes: r.total_allocated_bytes,
            reserved_bytes: r.total_capacity_bytes,
        })
    }

    pub fn limits(&self) -> &vk::PhysicalDeviceLimits {
        &self.shared.device.properties.limits
    }
}

/// What the GPU allocator holds (`Gpu::memory_report`).
#[derive(Clone, Debug, Default)]
pub struct MemoryReport {
    /// Each live allocation's name (the buffer or image name given at creation) and size.
    pub allocations: Vec<(String, u64)>,
    /// Bytes of all live allocations.
    pub allocated_bytes: u64,
    /// Bytes of the device memory blocks backing them.
    pub reserved_bytes: u64,
}

impl MemoryReport {
    /// Bytes of the allocations whose name starts with one of `prefixes`.
    pub fn bytes_named(&self, prefixes: &[&str]) -> u64 {
        self.allocations.iter().filter(|(n, _)| prefixes.iter().any(|p| n.starts_with(p))).map(|(_, b)| b).sum()
    }
}
