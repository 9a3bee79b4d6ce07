//! The render graph: passes declare typed, versioned accesses; `compile` (pure) culls, infers
//! usage, aliases transients and derives barriers; `execute` records it.
pub mod builder;
pub mod compile;
pub mod execute;
pub mod pool;
pub mod resource;
#[cfg(test)]
mod tests;

pub use builder::{Clear, Export, Graph, PassAccess, PassBuilder, PassNode};
pub use compile::{compile, BarrierDesc, Compiled, GraphError, Slot, SlotKind};
pub use execute::{Executor, PassContext, ResolvedImage};
pub use resource::{Handle, Image, ImageDesc, ImportedImage, ResourceNode, SizeClass};
