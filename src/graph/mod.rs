//! The render graph: passes declare typed, versioned accesses to images (any shape: 2D / 3D,
//! mip chains, array layers; whole or per subresource range) and buffers; `compile` (pure)
//! culls, infers usage, aliases transients and derives image and buffer barriers; `execute`
//! records it. History (ping-pong) and persistent images live in the executor across frames
//! with their states carried by the graph; `PassId` names passes for timings and reports.
pub mod builder;
pub mod compile;
pub mod execute;
pub mod pass_id;
pub mod pool;
pub mod report;
pub mod resident;
pub mod resource;
#[cfg(test)]
mod tests;

pub use builder::{Clear, Export, Graph, PassAccess, PassBuilder, PassNode};
pub use compile::{compile, BarrierDesc, Compiled, GraphError, ResidentFinal, Slot, SlotKind};
pub use execute::{Executor, PassContext, ResolvedImage};
pub use pass_id::PassId;
pub use report::GraphReport;
pub use resident::{ResidentSnapshot, ResidentTable};
pub use resource::{
    Buffer, BufferDesc, BufferOrigin, Handle, Image, ImageDesc, ImageImport, ImageRange, ImageShape, ImportedBuffer, ImportedImage, ResidentKind, ResourceNode, SizeClass, SubState,
};
