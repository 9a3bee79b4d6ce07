//! The application edge: CLI commands, the viewer loop, the headless runner.
pub mod bench;
pub mod bench_quality;
pub mod bench_soak;
pub mod bench_stream;
pub mod bench_volume;
pub mod exit;
pub mod graph_cmd;
pub mod info;
pub mod input;
pub mod point_args;
pub mod post_args;
pub mod reference_cmd;
pub mod render_cmd;
pub mod scene_source;
pub mod settings_cmd;
pub mod viewer;
pub mod volume_args;
