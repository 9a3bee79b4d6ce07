//! Shaders: SPIR-V compiled by build.rs, the generated binding constants, and hot reload.
#![deny(unsafe_code)]
pub mod compile;
pub mod reload;
pub mod variants;

/// A descriptor binding as reflected from a shader: set, binding number and GLSL name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Binding {
    pub set: u32,
    pub binding: u32,
    pub name: &'static str,
}

/// A shader's (variant key, SPIR-V bytes) list, key 0 first (`variants.rs`).
pub type Variants = &'static [(u32, &'static [u8])];

/// The generated modules: `shaders::gen::<file>_<stage>::{FILE, SPIRV, <BINDING>...}`.
pub mod gen {
    include!(concat!(env!("OUT_DIR"), "/shaders_gen.rs"));
}

pub use reload::{ShaderLibrary, ShaderSource};
