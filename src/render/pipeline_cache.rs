//! Feature-keyed compute pipelines: one pipeline per variant key of a shader compiled in
//! variants (`shaders::variants`), created on first use and cached by key. The SPIR-V of every
//! valid key is taken from the shader library when the cache is built (at start-up and after
//! a hot reload, which builds new passes and so a new, empty cache), and each variant's
//! interface is reflected then, so a reload that breaks one variant's bindings keeps the
//! previous passes instead of failing in a later frame.
#![deny(unsafe_code)]
use crate::shaders::variants::VariantSpec;
use crate::shaders::ShaderLibrary;
use crate::vk::{pipeline::reflect, raw as vk, GfxError, GfxResult, Gpu, Pipeline, Stage};
use std::sync::OnceLock;

struct Variant {
    key: u32,
    stage: Stage,
    pipeline: OnceLock<Pipeline>,
}

pub struct ComputeVariants {
    gpu: Gpu,
    name: &'static str,
    spec: &'static VariantSpec,
    variants: Vec<Variant>,
}

impl ComputeVariants {
    /// The variants of `spec`'s shader, named `name` (the pass) plus their defines.
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary, spec: &'static VariantSpec, name: &'static str) -> GfxResult<Self> {
        let mut variants = Vec::new();
        for key in spec.keys() {
            let stage = shaders.variant(spec.file, key)?;
            reflect(&[(vk::ShaderStageFlags::COMPUTE, &stage)])?;
            variants.push(Variant { key, stage, pipeline: OnceLock::new() });
        }
        Ok(Self { gpu: gpu.clone(), name, spec, variants })
    }

    /// The pipeline of `key`, created now if this is its first use.
    pub fn get(&self, key: u32) -> GfxResult<&Pipeline> {
        let v = self.variants.iter().find(|v| v.key == key).ok_or_else(|| GfxError::Shader {
            name: self.spec.file.into(),
            reason: format!("{}: no variant {}", self.name, self.spec.label(key)),
        })?;
        if let Some(p) = v.pipeline.get() {
            return Ok(p);
        }
        let defines = self.spec.defines_of(key).join(",");
        let p = Pipeline::compute(&self.gpu, &format!("{}[{defines}]", self.name), &v.stage)?;
        // Another thread may have won the race; its pipeline is kept and this one deferred-destroyed.
        Ok(v.pipeline.get_or_init(|| p))
    }

    /// The keys whose pipeline exists (created by a frame that used it), ascending.
    /// Binds variant `key`, pushes `push` and dispatches 4x4x4 groups over `dims` voxels (the
    /// GI volume passes' local size).
    pub fn dispatch_voxels(&self, ctx: &mut crate::graph::PassContext, key: u32, push: &[u8], dims: [u32; 3]) -> GfxResult<()> {
        let p = self.get(key)?;
        ctx.bind(p)?;
        ctx.rec.push_constants(p, push)?;
        ctx.rec.dispatch(dims[0].div_ceil(4), dims[1].div_ceil(4), dims[2].div_ceil(4));
        Ok(())
    }

    pub fn created(&self) -> Vec<u32> {
        self.variants.iter().filter(|v| v.pipeline.get().is_some()).map(|v| v.key).collect()
    }
}
