//! Exit codes of the `voxen` binary and the error type for bad command-line input.
//!
//! | code | meaning |
//! |------|---------|
//! | 0 | success |
//! | 1 | internal failure: no usable Vulkan device, a Vulkan or validation error, an output file that cannot be written, a bug |
//! | 2 | bad input: a scene, volume, texture or other input file that is missing or malformed, an argument value that is out of range (clap's own usage errors also exit 2) |
#![deny(unsafe_code)]

/// Exit code for internal failures.
pub const EXIT_INTERNAL: u8 = 1;
/// Exit code for bad input (files and argument values).
pub const EXIT_BAD_INPUT: u8 = 2;

/// A problem with what the user gave (an argument value, an input file's type); exits 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// `Err(BadInput)` as an `anyhow::Error`.
pub fn bad_input<T>(msg: impl Into<String>) -> anyhow::Result<T> {
    Err(BadInput(msg.into()).into())
}

/// Whether an error (or anything in its chain) is about the user's input.
pub fn is_bad_input(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<BadInput>().is_some()
            || c.downcast_ref::<crate::scene::LoadError>().is_some()
            || c.downcast_ref::<crate::settings::file::SettingsFileError>().is_some()
            || c.downcast_ref::<crate::voxel::io::IoError>().is_some()
            || c.downcast_ref::<crate::voxel::input::InputError>().is_some()
            || c.downcast_ref::<crate::voxel::voxelize::VoxelizeError>().is_some()
    })
}

/// Writing an output file failed: an internal failure (exit 1) even though the error inside
/// may be a file error type.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct OutputFailed(pub String);

/// The exit code for an error returned by a command.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.chain().any(|c| c.downcast_ref::<OutputFailed>().is_some()) {
        EXIT_INTERNAL
    } else if is_bad_input(e) {
        EXIT_BAD_INPUT
    } else {
        EXIT_INTERNAL
    }
}
