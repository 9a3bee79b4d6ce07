//! One file per pass; see `render::frame` for how they are wired.
pub mod debug_image;
pub mod debug_view;
pub mod fxaa;
pub mod gbuffer;
pub mod lighting;
pub mod readback;
pub mod shadow;
pub mod ssao;
pub mod tonemap;
pub mod voxelize_gpu;
pub mod volume_accum;
pub mod volume_build;
pub mod volume_march;
pub mod voxel_raster;
pub mod voxel_shadow;
