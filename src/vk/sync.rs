//! The access table: what a declared access means in pipeline stages, access masks, image
//! layouts and usage flags, for images and buffers. The render graph derives every barrier
//! from it (buffer accesses ignore the layout column).
use ash::vk;

/// How a pass touches a resource.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Access {
    /// Colour attachment written (load or clear, then store).
    ColorWrite,
    /// Depth attachment written (and tested).
    DepthWrite,
    /// Depth attachment tested but not written.
    DepthTest,
    /// Sampled (texture fetch) in the pass's shader stages.
    Sampled,
    /// Storage image / buffer read.
    StorageRead,
    /// Storage image / buffer written (possibly read too).
    StorageWrite,
    /// Copy source.
    TransferSrc,
    /// Copy destination.
    TransferDst,
    /// Handed to the presentation engine.
    Present,
    /// Buffer read as indirect draw / dispatch arguments.
    IndirectRead,
    /// Buffer read as vertex attributes.
    VertexRead,
    /// Buffer read as indices.
    IndexRead,
    /// Buffer read as a uniform buffer in the pass's shader stages.
    UniformRead,
    /// Read by the host after the frame's fence (readbacks).
    HostRead,
    /// Read by anything later (a resource left for passes that bind it outside the graph:
    /// pooled descriptor sets, later submissions). Images end in SHADER_READ_ONLY_OPTIMAL.
    AnyRead,
}

/// Which shader stages a pass runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PassKind {
    Graphics,
    Compute,
    Transfer,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AccessInfo {
    pub stages: vk::PipelineStageFlags2,
    pub access: vk::AccessFlags2,
    pub layout: vk::ImageLayout,
}

impl Access {
    pub fn is_write(self) -> bool {
        matches!(self, Access::ColorWrite | Access::DepthWrite | Access::StorageWrite | Access::TransferDst)
    }

    pub fn info(self, kind: PassKind) -> AccessInfo {
        let shader_stages = match kind {
            PassKind::Compute => vk::PipelineStageFlags2::COMPUTE_SHADER,
            PassKind::Graphics => {
                vk::PipelineStageFlags2::VERTEX_SHADER
                    | vk::PipelineStageFlags2::GEOMETRY_SHADER
                    | vk::PipelineStageFlags2::FRAGMENT_SHADER
            }
            PassKind::Transfer => vk::PipelineStageFlags2::ALL_TRANSFER,
        };
        use vk::AccessFlags2 as A;
        use vk::ImageLayout as L;
        use vk::PipelineStageFlags2 as S;
        let (stages, access, layout) = match self {
            Access::ColorWrite => (S::COLOR_ATTACHMENT_OUTPUT, A::COLOR_ATTACHMENT_WRITE | A::COLOR_ATTACHMENT_READ, L::COLOR_ATTACHMENT_OPTIMAL),
            Access::DepthWrite => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::DEPTH_ATTACHMENT_OPTIMAL,
            ),
            Access::DepthTest => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::DEPTH_READ_ONLY_OPTIMAL,
            ),
            Access::Sampled => (shader_stages, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL),
            Access::StorageRead => (shader_stages, A::SHADER_STORAGE_READ, L::GENERAL),
            Access::StorageWrite => (shader_stages, A::SHADER_STORAGE_WRITE | A::SHADER_STORAGE_READ, L::GENERAL),
            Access::TransferSrc => (S::COPY | S::BLIT, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL),
            Access::TransferDst => (S::COPY | S::BLIT | S::CLEAR, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL),
            Access::Present => (S::NONE, A::NONE, L::PRESENT_SRC_KHR),
            Access::IndirectRead => (S::DRAW_INDIRECT, A::INDIRECT_COMMAND_READ, L::UNDEFINED),
            Access::VertexRead => (S::VERTEX_ATTRIBUTE_INPUT, A::VERTEX_ATTRIBUTE_READ, L::UNDEFINED),
            Access::IndexRead => (S::INDEX_INPUT, A::INDEX_READ, L::UNDEFINED),
            Access::UniformRead => (shader_stages, A::UNIFORM_READ, L::UNDEFINED),
            Access::HostRead => (S::HOST, A::HOST_READ, L::UNDEFINED),
            Access::AnyRead => (S::ALL_COMMANDS, A::MEMORY_READ, L::SHADER_READ_ONLY_OPTIMAL),
        };
        AccessInfo { stages, access, layout }
    }

    /// The image usage flag this access needs.
    pub fn image_usage(self) -> vk::ImageUsageFlags {
        use vk::ImageUsageFlags as U;
        match self {
            Access::ColorWrite => U::COLOR_ATTACHMENT,
            Access::DepthWrite | Access::DepthTest => U::DEPTH_STENCIL_ATTACHMENT,
            Access::Sampled => U::SAMPLED,
            Access::StorageRead | Access::StorageWrite => U::STORAGE,
            Access::TransferSrc => U::TRANSFER_SRC,
            Access::TransferDst => U::TRANSFER_DST,
            Access::Present | Access::AnyRead => U::empty(),
            Access::IndirectRead | Access::VertexRead | Access::IndexRead | Access::UniformRead | Access::HostRead => U::empty(),
        }
    }

    /// The buffer usage flag this access needs.
    pub fn buffer_usage(self) -> vk::BufferUsageFlags {
        use vk::BufferUsageFlags as U;
        match self {
            Access::StorageRead | Access::StorageWrite => U::STORAGE_BUFFER,
            Access::UniformRead => U::UNIFORM_BUFFER,
            Access::IndirectRead => U::INDIRECT_BUFFER,
            Access::VertexRead => U::VERTEX_BUFFER,
            Access::IndexRead => U::INDEX_BUFFER,
            Access::TransferSrc => U::TRANSFER_SRC,
            Access::TransferDst => U::TRANSFER_DST,
            _ => U::empty(),
        }
    }
}
