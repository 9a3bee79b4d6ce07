//! Shaders: SPIR-V compiled by build.rs, the generated binding constants, and hot reload.
#![deny(unsafe_code)]
pub mod compile;
pub mod reload;

/// A descriptor binding as reflected from a shader: set, binding number and GLSL name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Binding {
    pub set: u32,
    pub binding: u32,
    pub name: &'static str,
}

/// The generated modules: `shaders::gen::<file>_<stage>::{FILE, SPIRV, <BINDING>...}`.
pub mod gen {
    include!(concat!(env!("OUT_DIR"), "/shaders_gen.rs"));
}

pub use reload::{ShaderLibrary, ShaderSource};
