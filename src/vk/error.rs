//! Errors of the Vulkan backend. Every variant says which call or object failed.
use ash::vk;

#[derive(Debug, thiserror::Error)]
pub enum GfxError {
    #[error("Vulkan loader not found ({0}); install the apt packages libvulkan1 mesa-vulkan-drivers vulkan-validationlayers")]
    Loader(String),
    #[error("{call} failed: {result:?}")]
    Vk { call: &'static str, result: vk::Result },
    #[error("no suitable Vulkan device: {0}")]
    NoDevice(String),
    #[error("memory allocation for '{name}' failed: {reason}")]
    Alloc { name: String, reason: String },
    #[error("shader '{name}': {reason}")]
    Shader { name: String, reason: String },
    #[error("pipeline '{name}': {reason}")]
    Pipeline { name: String, reason: String },
    #[error("{0}")]
    Invalid(String),
}

pub type GfxResult<T> = Result<T, GfxError>;

/// Attaches the name of the Vulkan call to a raw `vk::Result`.
pub trait VkContext<T> {
    fn ctx(self, call: &'static str) -> GfxResult<T>;
}

impl<T> VkContext<T> for Result<T, vk::Result> {
    fn ctx(self, call: &'static str) -> GfxResult<T> {
        self.map_err(|result| GfxError::Vk { call, result })
    }
}
