//! Descriptor pools for long-lived sets (material textures). Per-pass bindings use push
//! descriptors (set 0); only one push set is allowed per layout, so other sets are allocated here.
use super::deletion::Deletable;
use super::error::{GfxResult, VkContext};
use super::gpu::{Gpu, Shared};
use ash::vk;
use std::sync::Arc;

pub struct DescriptorPool {
    shared: Arc<Shared>,
    pub raw: vk::DescriptorPool,
}

impl DescriptorPool {
    /// A pool for `max_sets` sets of up to `images_per_set` combined image samplers.
    pub fn new(gpu: &Gpu, name: &str, max_sets: u32, images_per_set: u32) -> GfxResult<Self> {
        Self::with_flags(gpu, name, max_sets, images_per_set, vk::DescriptorPoolCreateFlags::empty())
    }

    /// As `new`, for sets freed one by one (`free`).
    pub fn freeable(gpu: &Gpu, name: &str, max_sets: u32, images_per_set: u32) -> GfxResult<Self> {
        Self::with_flags(gpu, name, max_sets, images_per_set, vk::DescriptorPoolCreateFlags::FREE_DESCRIPTOR_SET)
    }

    fn with_flags(gpu: &Gpu, name: &str, max_sets: u32, images_per_set: u32, flags: vk::DescriptorPoolCreateFlags) -> GfxResult<Self> {
        let sizes = [vk::DescriptorPoolSize { ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER, descriptor_count: (max_sets * images_per_set).max(1) }];
        let info = vk::DescriptorPoolCreateInfo::default().flags(flags).max_sets(max_sets.max(1)).pool_sizes(&sizes);
        // SAFETY: valid device and create info.
        let raw = unsafe { gpu.raw().create_descriptor_pool(&info, None) }.ctx("vkCreateDescriptorPool")?;
        gpu.device().set_name(raw, name);
        Ok(Self { shared: gpu.shared.clone(), raw })
    }

    /// Returns a set of a `freeable` pool (no command buffer in flight may still use it).
    pub fn free(&self, set: vk::DescriptorSet) -> GfxResult<()> {
        // SAFETY: the pool was created with FREE_DESCRIPTOR_SET; the caller guarantees the set
        // is no longer in use.
        unsafe { self.shared.raw().free_descriptor_sets(self.raw, &[set]) }.ctx("vkFreeDescriptorSets")
    }

    /// Allocates one set of `layout` and writes combined image samplers into it.
    pub fn allocate_images(&self, layout: vk::DescriptorSetLayout, images: &[(u32, vk::ImageView, vk::Sampler)]) -> GfxResult<vk::DescriptorSet> {
        let layouts = [layout];
        let info = vk::DescriptorSetAllocateInfo::default().descriptor_pool(self.raw).set_layouts(&layouts);
        let dev = self.shared.raw();
        // SAFETY: pool and layout are live; the pool was sized for this use.
        let set = unsafe { dev.allocate_descriptor_sets(&info) }.ctx("vkAllocateDescriptorSets")?[0];
        let infos: Vec<vk::DescriptorImageInfo> = images
            .iter()
            .map(|&(_, view, sampler)| vk::DescriptorImageInfo { sampler, image_view: view, image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL })
            .collect();
        let writes: Vec<vk::WriteDescriptorSet> = images
            .iter()
            .zip(&infos)
            .map(|(&(binding, _, _), info)| {
                vk::WriteDescriptorSet::default()
                    .dst_set(set)
                    .dst_binding(binding)
                    .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                    .image_info(std::slice::from_ref(info))
            })
            .collect();
        // SAFETY: the set was just allocated and is not in use by any command buffer.
        unsafe { dev.update_descriptor_sets(&writes, &[]) };
        Ok(set)
    }
}

impl Drop for DescriptorPool {
    fn drop(&mut self) {
        self.shared.defer(Deletable::DescriptorPool(self.raw));
    }
}
