//! Owned buffers: handle + allocation, debug-named, destroyed through the deletion queue.
use super::deletion::Deletable;
use super::error::{GfxError, GfxResult, VkContext};
use super::gpu::{Gpu, Shared};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

pub struct Buffer {
    shared: Arc<Shared>,
    pub raw: vk::Buffer,
    allocation: Option<Allocation>,
    pub size: u64,
    pub name: String,
}

impl Buffer {
    pub fn new(gpu: &Gpu, name: &str, size: u64, usage: vk::BufferUsageFlags, location: MemoryLocation) -> GfxResult<Self> {
        if size == 0 {
            return Err(GfxError::Invalid(format!("buffer '{name}': size 0")));
        }
        let dev = gpu.raw();
        let info = vk::BufferCreateInfo::default().size(size).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid device and create info.
        let raw = unsafe { dev.create_buffer(&info, None) }.ctx("vkCreateBuffer")?;
        // SAFETY: `raw` was just created on this device.
        let requirements = unsafe { dev.get_buffer_memory_requirements(raw) };
        let alloc = gpu.shared.allocator()?.allocate(&AllocationCreateDesc {
                name,
                requirements,
                location,
                linear: true,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            });
        let allocation = match alloc {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: the buffer is unused.
                unsafe { dev.destroy_buffer(raw, None) };
                let reason = e.to_string();
                return Err(GfxError::Alloc { name: name.into(), reason });
            }
        };
        // SAFETY: memory comes from the allocator for this buffer's requirements.
        unsafe { dev.bind_buffer_memory(raw, allocation.memory(), allocation.offset()) }.ctx("vkBindBufferMemory")?;
        gpu.device().set_name(raw, name);
        Ok(Self { shared: gpu.shared.clone(), raw, allocation: Some(allocation), size, name: name.into() })
    }

    /// A host-visible buffer filled with `data`.
    pub fn with_data(gpu: &Gpu, name: &str, data: &[u8], usage: vk::BufferUsageFlags) -> GfxResult<Self> {
        let mut b = Self::new(gpu, name, data.len().max(4) as u64, usage, MemoryLocation::CpuToGpu)?;
        b.write(0, data)?;
        Ok(b)
    }

    /// Writes into a mapped (host-visible) buffer.
    pub fn write(&mut self, offset: u64, data: &[u8]) -> GfxResult<()> {
        let name = self.name.clone();
        let slice = self
            .allocation
            .as_mut()
            .and_then(|a| a.mapped_slice_mut())
            .ok_or_else(|| GfxError::Invalid(format!("buffer '{name}' is not host visible")))?;
        let start = offset as usize;
        let end = start + data.len();
        if end > slice.len() {
            return Err(GfxError::Invalid(format!("write of {} bytes at {offset} past the end of '{name}' ({} bytes)", data.len(), slice.len())));
        }
        slice[start..end].copy_from_slice(data);
        Ok(())
    }

    /// Reads a mapped (host-visible) buffer.
    pub fn read(&self) -> GfxResult<&[u8]> {
        self.allocation
            .as_ref()
            .and_then(|a| a.mapped_slice())
            .map(|s| &s[..self.size as usize])
            .ok_or_else(|| GfxError::Invalid(format!("buffer '{}' is not host visible", self.name)))
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let Some(a) = self.allocation.take() {
            self.shared.defer(Deletable::Buffer(self.raw, a));
        }
    }
}
