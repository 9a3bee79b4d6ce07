//! voxen: an interactive engine that renders polygon scenes and voxel data together on a
//! hand-written Vulkan backend. See DESIGN.md for the map.
pub mod graph;
pub mod shaders;
pub mod vk;
pub mod gpu_types;
pub mod render;
pub mod scene;
pub mod settings;
pub mod app;
pub mod ui;
pub mod voxel;
pub mod reference;
pub mod quality;
pub mod heap;
