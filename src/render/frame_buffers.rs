//! Host-written buffers of one frame in flight: constants, lights, instances. Grown on demand.
#![deny(unsafe_code)]
use super::extract::FrameData;
use crate::vk::{raw as vk, Buffer, GfxResult, Gpu, MemoryLocation};

pub struct FrameBuffers {
    pub constants: Buffer,
    pub lights: Buffer,
    pub instances: Buffer,
    pub shadow: Buffer,
    pub shadow_instances: Buffer,
    pub ssao: Buffer,
    /// The GI clipmap's level corners (`gi::clipmap::GiClipConstants`), written on clipmap frames.
    pub gi_clip: Buffer,
    slot: usize,
}

fn ensure(gpu: &Gpu, b: &mut Buffer, name: &str, bytes: &[u8], usage: vk::BufferUsageFlags) -> GfxResult<()> {
    if (bytes.len() as u64) > b.size {
        *b = Buffer::new(gpu, name, (bytes.len() as u64).next_power_of_two(), usage, MemoryLocation::CpuToGpu)?;
    }
    if !bytes.is_empty() {
        b.write(0, bytes)?;
    }
    Ok(())
}

impl FrameBuffers {
    pub fn new(gpu: &Gpu, slot: usize) -> GfxResult<Self> {
        let ssbo = vk::BufferUsageFlags::STORAGE_BUFFER;
        Ok(Self {
            constants: Buffer::new(gpu, &format!("frame{slot}.constants"), 512, vk::BufferUsageFlags::UNIFORM_BUFFER, MemoryLocation::CpuToGpu)?,
            lights: Buffer::new(gpu, &format!("frame{slot}.lights"), 96 * 16, ssbo, MemoryLocation::CpuToGpu)?,
            instances: Buffer::new(gpu, &format!("frame{slot}.instances"), 128 * 64, ssbo, MemoryLocation::CpuToGpu)?,
            shadow: Buffer::new(gpu, &format!("frame{slot}.shadow"), 1024, vk::BufferUsageFlags::UNIFORM_BUFFER, MemoryLocation::CpuToGpu)?,
            shadow_instances: Buffer::new(gpu, &format!("frame{slot}.shadow_instances"), 128 * 64, ssbo, MemoryLocation::CpuToGpu)?,
            ssao: Buffer::new(gpu, &format!("frame{slot}.ssao"), 1024, vk::BufferUsageFlags::UNIFORM_BUFFER, MemoryLocation::CpuToGpu)?,
            gi_clip: Buffer::new(gpu, &format!("frame{slot}.gi_clip"), std::mem::size_of::<crate::render::gi::clipmap::GiClipConstants>() as u64, vk::BufferUsageFlags::UNIFORM_BUFFER, MemoryLocation::CpuToGpu)?,
            slot,
        })
    }

    pub fn write(&mut self, gpu: &Gpu, d: &FrameData) -> GfxResult<()> {
        let s = self.slot;
        self.constants.write(0, bytemuck::bytes_of(&d.constants))?;
        ensure(gpu, &mut self.lights, &format!("frame{s}.lights"), bytemuck::cast_slice(&d.lights), vk::BufferUsageFlags::STORAGE_BUFFER)?;
        ensure(gpu, &mut self.instances, &format!("frame{s}.instances"), bytemuck::cast_slice(&d.instances), vk::BufferUsageFlags::STORAGE_BUFFER)?;
        self.ssao.write(0, bytemuck::bytes_of(&d.ssao))?;
        if let Some(sh) = &d.shadow {
            self.shadow.write(0, bytemuck::bytes_of(&sh.constants))?;
            ensure(gpu, &mut self.shadow_instances, &format!("frame{s}.shadow_instances"), bytemuck::cast_slice(&sh.instances), vk::BufferUsageFlags::STORAGE_BUFFER)?;
        }
        Ok(())
    }
}
