//! Owned samplers.
use super::deletion::Deletable;
use super::error::{GfxResult, VkContext};
use super::gpu::{Gpu, Shared};
use ash::vk;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SamplerInfo {
    pub mag: vk::Filter,
    pub min: vk::Filter,
    pub mip: vk::SamplerMipmapMode,
    pub wrap_u: vk::SamplerAddressMode,
    pub wrap_v: vk::SamplerAddressMode,
    pub anisotropy: bool,
}

impl SamplerInfo {
    pub const LINEAR_CLAMP: Self = Self {
        mag: vk::Filter::LINEAR,
        min: vk::Filter::LINEAR,
        mip: vk::SamplerMipmapMode::LINEAR,
        wrap_u: vk::SamplerAddressMode::CLAMP_TO_EDGE,
        wrap_v: vk::SamplerAddressMode::CLAMP_TO_EDGE,
        anisotropy: false,
    };
    pub const NEAREST_CLAMP: Self = Self {
        mag: vk::Filter::NEAREST,
        min: vk::Filter::NEAREST,
        mip: vk::SamplerMipmapMode::NEAREST,
        ..Self::LINEAR_CLAMP
    };
}

pub struct Sampler {
    shared: Arc<Shared>,
    pub raw: vk::Sampler,
}

impl Sampler {
    pub fn new(gpu: &Gpu, name: &str, s: SamplerInfo) -> GfxResult<Self> {
        let aniso = s.anisotropy && gpu.device().features.sampler_anisotropy;
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(s.mag)
            .min_filter(s.min)
            .mipmap_mode(s.mip)
            .address_mode_u(s.wrap_u)
            .address_mode_v(s.wrap_v)
            .address_mode_w(s.wrap_v)
            .anisotropy_enable(aniso)
            .max_anisotropy(if aniso { 8.0 } else { 1.0 })
            .max_lod(vk::LOD_CLAMP_NONE);
        // SAFETY: valid device and create info.
        let raw = unsafe { gpu.raw().create_sampler(&info, None) }.ctx("vkCreateSampler")?;
        gpu.device().set_name(raw, name);
        Ok(Self { shared: gpu.shared.clone(), raw })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        self.shared.defer(Deletable::Sampler(self.raw));
    }
}
