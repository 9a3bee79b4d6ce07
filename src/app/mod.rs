//! The application edge: CLI commands, the viewer loop, the headless runner.
pub mod bench;
pub mod info;
pub mod input;
pub mod post_args;
pub mod render_cmd;
pub mod scene_source;
pub mod viewer;
