//! The Vulkan backend: the only module that calls ash. Owned wrappers destroy themselves through
//! a deferred deletion queue; `Recorder` is the safe command interface passes use.
pub mod buffer;
pub mod capture;
pub mod cmd;
pub mod deletion;
pub mod descriptors;
pub mod device;
pub mod error;
pub mod frame;
pub mod gpu;
pub mod image;
pub mod instance;
pub mod pipeline;
pub mod query;
pub mod sampler;
pub mod swapchain;
pub mod sync;
pub mod upload;
pub mod validation;

pub use buffer::Buffer;
pub use capture::Capture;
pub use cmd::{Attachment, Descriptor, Recorder};
pub use descriptors::DescriptorPool;
pub use device::Device;
pub use error::{GfxError, GfxResult, VkContext};
pub use frame::{FrameRing, FRAMES_IN_FLIGHT};
pub use gpu::Gpu;
pub use image::{aspect_of, Image, ImageInfo};
pub use instance::InstanceOptions;
pub use pipeline::{GraphicsDesc, Interface, Pipeline, Stage};
pub use query::{TimestampPool, MAX_TIMED_PASSES};
pub use sampler::{Sampler, SamplerInfo};
pub use swapchain::Swapchain;
pub use sync::{Access, AccessInfo, PassKind};
pub use validation::{ValidationLog, ValidationMessage};
pub use ash::vk as raw;
pub use gpu_allocator::MemoryLocation;
