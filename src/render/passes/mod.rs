//! One file per pass; see `render::frame` for how they are wired.
pub mod bloom;
pub mod debug_image;
pub mod debug_view;
pub mod exposure;
pub mod fxaa;
pub mod gbuffer;
pub mod lighting;
pub mod light_cull;
pub mod readback;
pub mod shadow;
pub mod sky;
pub mod ssao;
pub mod tonemap;
pub mod voxelize_gpu;
