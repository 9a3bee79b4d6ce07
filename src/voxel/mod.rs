//! CPU voxel domain of voxen (no Vulkan): storage, voxelizer, traversal, terrain, meshing, I/O.
#![deny(unsafe_code)]
// Index loops over fixed 3-component arrays read best as they are; `!(x > 0.0)` is used on
// purpose to reject NaN in the same test.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord, clippy::type_complexity)]

pub mod bricks;
pub mod chunk_store;
pub mod chunks;
pub mod cli;
pub mod dda;
pub mod edit;
pub mod grid;
pub mod input;
pub mod io;
pub mod mesh;
pub mod octree;
pub mod scene_export;
pub mod storage;
pub mod terrain;
pub mod tribox;
pub mod voxelize;

pub use bricks::BrickMap;
pub use grid::{DenseGrid, DensityGrid};
pub use input::{TextureRgba8, VoxelizeInput};
pub use storage::{Voxel, VoxelRead, VoxelWrite};
pub use voxelize::{voxelize, Resolution, VoxelizeOptions};
