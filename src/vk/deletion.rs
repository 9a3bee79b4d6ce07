//! Deferred destruction: objects dropped while frame N may still use them are destroyed once
//! frame N's fence has signalled.
use ash::vk;
use gpu_allocator::vulkan::{Allocation, Allocator};

pub enum Deletable {
    Buffer(vk::Buffer, Allocation),
    Image(vk::Image, Allocation),
    ImageView(vk::ImageView),
    Sampler(vk::Sampler),
    Pipeline(vk::Pipeline),
    PipelineLayout(vk::PipelineLayout),
    SetLayout(vk::DescriptorSetLayout),
    ShaderModule(vk::ShaderModule),
    DescriptorPool(vk::DescriptorPool),
}

#[derive(Default)]
pub struct DeletionQueue {
    pending: Vec<(u64, Deletable)>,
}

impl DeletionQueue {
    pub fn push(&mut self, frame: u64, item: Deletable) {
        self.pending.push((frame, item));
    }

    pub fn len(&self) -> usize {
        self.pending.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// Destroys everything tagged with a frame `<= completed`.
    pub fn collect(&mut self, completed: u64, device: &ash::Device, allocator: &mut Allocator) {
        let (done, keep): (Vec<_>, Vec<_>) = std::mem::take(&mut self.pending).into_iter().partition(|(f, _)| *f <= completed);
        self.pending = keep;
        for (_, item) in done {
            destroy(item, device, allocator);
        }
    }

    /// Destroys everything (the device must be idle).
    pub fn drain(&mut self, device: &ash::Device, allocator: &mut Allocator) {
        for (_, item) in std::mem::take(&mut self.pending) {
            destroy(item, device, allocator);
        }
    }
}

fn destroy(item: Deletable, device: &ash::Device, allocator: &mut Allocator) {
    // SAFETY: the object's last use was in a frame whose fence has signalled (or the device is
    // idle), and each object is pushed exactly once by its owner's Drop.
    unsafe {
        match item {
            Deletable::Buffer(b, a) => {
                device.destroy_buffer(b, None);
                let _ = allocator.free(a);
            }
            Deletable::Image(i, a) => {
                device.destroy_image(i, None);
                let _ = allocator.free(a);
            }
            Deletable::ImageView(v) => device.destroy_image_view(v, None),
            Deletable::Sampler(s) => device.destroy_sampler(s, None),
            Deletable::Pipeline(p) => device.destroy_pipeline(p, None),
            Deletable::PipelineLayout(p) => device.destroy_pipeline_layout(p, None),
            Deletable::SetLayout(l) => device.destroy_descriptor_set_layout(l, None),
            Deletable::ShaderModule(m) => device.destroy_shader_module(m, None),
            Deletable::DescriptorPool(p) => device.destroy_descriptor_pool(p, None),
        }
    }
}
