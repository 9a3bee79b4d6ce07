//! One file per pass; see `render::frame` for how they are wired.
pub mod debug_view;
pub mod gbuffer;
pub mod lighting;
pub mod readback;
pub mod tonemap;
