//! GLSL → SPIR-V with shaderc. Shared by `build.rs` (every shader at build time) and the
//! viewer's hot reload (a changed file at run time), so both see the same rules:
//! Vulkan 1.3 / SPIR-V 1.5, warnings as errors, `#include` relative to the including file and
//! then `shaders/include/`, errors as `file:line: message`. A variant (`variants.rs`) is the same
//! file compiled with extra `#define`s.
#![allow(dead_code)]
use std::cell::RefCell;
use std::path::{Path, PathBuf};

pub struct CompiledShader {
    pub spirv: Vec<u32>,
    /// Every file pulled in through `#include` (for rerun-if-changed and hot reload).
    pub includes: Vec<PathBuf>,
}

pub fn stage_of(path: &Path) -> Option<shaderc::ShaderKind> {
    Some(match path.extension()?.to_str()? {
        "vert" => shaderc::ShaderKind::Vertex,
        "geom" => shaderc::ShaderKind::Geometry,
        "frag" => shaderc::ShaderKind::Fragment,
        "comp" => shaderc::ShaderKind::Compute,
        _ => return None,
    })
}

pub fn compile_file(path: &Path, include_dir: &Path, defines: &[&str]) -> Result<CompiledShader, String> {
    let source = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    compile_source(path, &source, include_dir, defines)
}

pub fn compile_source(path: &Path, source: &str, include_dir: &Path, defines: &[&str]) -> Result<CompiledShader, String> {
    // Debug info embeds the source text; the SPIR-V reflection parser rejects non-ASCII in it.
    for (i, line) in source.lines().enumerate() {
        if !line.is_ascii() {
            return Err(format!("{}:{}: non-ASCII character in shader source", path.display(), i + 1));
        }
    }
    let kind = stage_of(path).ok_or_else(|| format!("{}: unknown shader stage (extension)", path.display()))?;
    let includes = RefCell::new(Vec::new());
    let inc_dir = include_dir.to_path_buf();
    let compiler = shaderc::Compiler::new().map_err(|e| format!("shaderc: {e}"))?;
    let mut opts = shaderc::CompileOptions::new().map_err(|e| format!("shaderc options: {e}"))?;
    opts.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_3 as u32);
    // SPIR-V 1.5: 1.6 emits LocalSizeId, which the reflection parser cannot read yet.
    opts.set_target_spirv(shaderc::SpirvVersion::V1_5);
    opts.set_warnings_as_errors();
    opts.set_generate_debug_info();
    opts.set_optimization_level(shaderc::OptimizationLevel::Zero);
    for d in defines {
        opts.add_macro_definition(d, None);
    }
    opts.set_include_callback(|name, _ty, from, _depth| {
        let from_dir = Path::new(from).parent().map(Path::to_path_buf).unwrap_or_default();
        let candidates = [from_dir.join(name), inc_dir.join(name)];
        for c in candidates {
            if let Ok(content) = std::fs::read_to_string(&c) {
                includes.borrow_mut().push(c.clone());
                return Ok(shaderc::ResolvedInclude { resolved_name: c.display().to_string(), content });
            }
        }
        Err(format!("{from}: cannot find include \"{name}\" (looked beside it and in {})", inc_dir.display()))
    });
    let file_name = path.display().to_string();
    let artifact = compiler
        .compile_into_spirv(source, kind, &file_name, "main", Some(&opts))
        .map_err(|e| if defines.is_empty() { e.to_string() } else { format!("{e} (with {})", defines.join(", ")) })?;
    drop(opts);
    Ok(CompiledShader { spirv: artifact.as_binary().to_vec(), includes: includes.into_inner() })
}
