//! How [`super::load_scene`] turns a `.ply` without faces into scene content, for every loader
//! in this process (set once by the command line: `--point-voxels`, `--point-size`,
//! `--splat-size`). Tests call `scene::point_cloud::load_ply_scene` with an explicit mode.
#![deny(unsafe_code)]

use std::sync::Mutex;

use crate::scene::point_cloud::PlyAs;

static MODE: Mutex<PlyAs> = Mutex::new(PlyAs::Points(None));

/// Sets the mode (default: world splats sized from the point spacing).
pub fn set_ply_mode(mode: PlyAs) {
    *MODE.lock().unwrap_or_else(|p| p.into_inner()) = mode;
}

/// The mode [`set_ply_mode`] set.
pub fn ply_mode() -> PlyAs {
    *MODE.lock().unwrap_or_else(|p| p.into_inner())
}
