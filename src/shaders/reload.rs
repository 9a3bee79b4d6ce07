//! The shader library: built-in SPIR-V from build time, replaced at run time when a source file
//! changes (hot reload). A failed recompile keeps the previous SPIR-V and reports the error.
//! A shader compiled in variants (`variants.rs`) is one entry holding every variant: a change
//! recompiles all of them, and only if all compile are they replaced.
use super::compile::compile_file;
use super::variants;
use crate::vk::{GfxError, GfxResult, Stage};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ShaderSource {
    BuiltIn,
    Reloaded(SystemTime),
}

struct Entry {
    /// (variant key, SPIR-V) of every valid key; key 0 first.
    stages: Vec<(u32, Stage)>,
    source: ShaderSource,
    /// Newest modification time seen for the file and its includes.
    seen: Option<SystemTime>,
    error: Option<String>,
}

pub struct ShaderLibrary {
    entries: HashMap<String, Entry>,
    /// `shaders/` of a source checkout, when present (enables hot reload).
    dir: Option<PathBuf>,
    /// Bumped whenever any shader changes; pipelines rebuild when it differs from theirs.
    pub generation: u64,
}

impl ShaderLibrary {
    pub fn builtin() -> GfxResult<Self> {
        let mut entries = HashMap::new();
        for (file, list) in super::gen::ALL {
            let stages = list.iter().map(|(key, bytes)| Ok((*key, Stage::from_bytes(&label(file, *key), bytes)?))).collect::<GfxResult<Vec<_>>>()?;
            entries.insert(file.to_string(), Entry { stages, source: ShaderSource::BuiltIn, seen: None, error: None });
        }
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
        let dir = dir.is_dir().then_some(dir);
        let mut lib = Self { entries, dir, generation: 0 };
        lib.mark_seen();
        Ok(lib)
    }

    /// Watches `dir` (a copy of `shaders/` with its `include/`) instead of the source checkout.
    pub fn set_dir(&mut self, dir: Option<PathBuf>) {
        self.dir = dir;
        self.mark_seen();
    }

    /// Newest modification time of `file` and of the includes it pulls in (transitively, by
    /// its `#include "..."` lines, resolved in `include/` as the compiler does), so editing an
    /// include recompiles only the shaders that use it.
    fn mtime(dir: &Path, file: &str) -> Option<SystemTime> {
        let mut newest = std::fs::metadata(dir.join(file)).and_then(|m| m.modified()).ok()?;
        let mut seen: Vec<String> = Vec::new();
        let mut todo = vec![dir.join(file)];
        while let Some(path) = todo.pop() {
            let Ok(text) = std::fs::read_to_string(&path) else { continue };
            for name in text.lines().filter_map(|l| l.trim().strip_prefix("#include")).filter_map(|r| r.trim().strip_prefix('"')?.split('"').next()) {
                let name = name.trim_start_matches("include/").to_string();
                if seen.contains(&name) {
                    continue;
                }
                let inc = dir.join("include").join(&name);
                if let Ok(t) = std::fs::metadata(&inc).and_then(|m| m.modified()) {
                    newest = newest.max(t);
                }
                seen.push(name);
                todo.push(inc);
            }
        }
        Some(newest)
    }

    fn mark_seen(&mut self) {
        let Some(dir) = self.dir.clone() else { return };
        for (file, e) in self.entries.iter_mut() {
            e.seen = Self::mtime(&dir, file);
        }
    }

    /// The shader `file` (its variant 0: no feature defines).
    pub fn get(&self, file: &str) -> GfxResult<Stage> {
        self.variant(file, 0)
    }

    /// Variant `key` of `file` (`variants.rs`: bit i defines `defines[i]`).
    pub fn variant(&self, file: &str, key: u32) -> GfxResult<Stage> {
        let e = self.entries.get(file).ok_or_else(|| GfxError::Shader { name: file.into(), reason: "no such shader".into() })?;
        e.stages.iter().find(|(k, _)| *k == key).map(|(_, s)| s.clone()).ok_or_else(|| GfxError::Shader {
            name: file.into(),
            reason: format!("no variant {key:#b} (valid keys: {:?})", e.stages.iter().map(|(k, _)| *k).collect::<Vec<_>>()),
        })
    }

    /// Recompiles every shader whose file (or an include) changed. Returns the files that
    /// changed successfully; compile errors are kept per file (see `errors`).
    pub fn poll_changes(&mut self) -> Vec<String> {
        let Some(dir) = self.dir.clone() else { return Vec::new() };
        let mut changed = Vec::new();
        for (file, e) in self.entries.iter_mut() {
            let t = Self::mtime(&dir, file);
            if t.is_none() || t == e.seen {
                continue;
            }
            e.seen = t;
            let path = dir.join(file.as_str());
            let compiled: Result<Vec<(u32, Stage)>, String> = variants::keys_of(file)
                .into_iter()
                .map(|key| compile_file(&path, &dir.join("include"), &variants::defines_of(file, key)).map(|c| (key, Stage { file: label(file, key), spirv: c.spirv })))
                .collect();
            match compiled {
                Ok(stages) => {
                    e.stages = stages;
                    e.source = ShaderSource::Reloaded(t.unwrap_or(SystemTime::UNIX_EPOCH));
                    e.error = None;
                    changed.push(file.clone());
                }
                Err(msg) => {
                    log::error!("shader reload failed, keeping the previous version: {msg}");
                    e.error = Some(msg);
                }
            }
        }
        if !changed.is_empty() {
            self.generation += 1;
        }
        changed
    }

    /// Forces every shader to recompile from source on the next poll.
    pub fn recompile_all(&mut self) -> Vec<String> {
        for e in self.entries.values_mut() {
            e.seen = None;
        }
        self.poll_changes()
    }

    /// Recompiles `file` from source now (whether or not it changed). Returns whether it
    /// compiled; a failure keeps the previous version and its message is in `errors`.
    pub fn recompile(&mut self, file: &str) -> GfxResult<bool> {
        if self.dir.is_none() {
            return Err(GfxError::Shader { name: file.into(), reason: "no shader source folder (built-in shaders only; see --shader-dir)".into() });
        }
        let e = self.entries.get_mut(file).ok_or_else(|| GfxError::Shader { name: file.into(), reason: "no such shader".into() })?;
        e.seen = None;
        // Only this entry is unseen, so the poll compiles just it (and any file edited since).
        let changed = self.poll_changes();
        Ok(changed.iter().any(|f| f == file))
    }

    /// The folder hot reload watches (None: built-in shaders only).
    pub fn dir(&self) -> Option<&Path> {
        self.dir.as_deref()
    }

    /// The source file of `file` that hot reload watches (None: built-in shaders only).
    pub fn path_of(&self, file: &str) -> Option<PathBuf> {
        self.dir.as_ref().map(|d| d.join(file)).filter(|_| self.entries.contains_key(file))
    }

    pub fn errors(&self) -> Vec<(String, String)> {
        let mut v: Vec<_> = self.entries.iter().filter_map(|(f, e)| e.error.clone().map(|m| (f.clone(), m))).collect();
        v.sort();
        v
    }

    pub fn files(&self) -> Vec<(String, ShaderSource)> {
        let mut v: Vec<_> = self.entries.iter().map(|(f, e)| (f.clone(), e.source.clone())).collect();
        v.sort_by(|a, b| a.0.cmp(&b.0));
        v
    }
}

/// The name of one variant (debug names, errors): the file, plus its defines.
fn label(file: &str, key: u32) -> String {
    variants::spec_of(file).map(|s| s.label(key)).unwrap_or_else(|| file.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A copy of the shader sources where one file is edited: recompiling that file alone
    /// reports its error (keeping the old SPIR-V), then picks up the fix; the others stay built in.
    #[test]
    fn one_shader_recompiles_alone() {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
        let dir = std::env::temp_dir().join(format!("voxen_shader_recompile_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("include")).unwrap();
        for d in [&src, &src.join("include")] {
            for f in std::fs::read_dir(d).unwrap().flatten().filter(|f| f.path().is_file()) {
                let to = if d == &src { dir.join(f.file_name()) } else { dir.join("include").join(f.file_name()) };
                std::fs::copy(f.path(), to).unwrap();
            }
        }
        let mut lib = ShaderLibrary::builtin().unwrap();
        lib.set_dir(Some(dir.clone()));
        let file = "fxaa.frag";
        assert_eq!(lib.path_of(file), Some(dir.join(file)));
        let good = std::fs::read_to_string(dir.join(file)).unwrap();
        std::fs::write(dir.join(file), format!("{good}\nthis is not glsl;\n")).unwrap();
        let before = lib.get(file).unwrap().spirv;
        assert!(!lib.recompile(file).unwrap(), "a broken shader does not compile");
        let errors = lib.errors();
        assert!(errors.len() == 1 && errors[0].0 == file, "{errors:?}");
        assert_eq!(lib.get(file).unwrap().spirv, before, "the previous SPIR-V is kept");
        std::fs::write(dir.join(file), &good).unwrap();
        let generation = lib.generation;
        assert!(lib.recompile(file).unwrap());
        assert!(lib.errors().is_empty() && lib.generation > generation);
        let reloaded: Vec<_> = lib.files().into_iter().filter(|(_, s)| *s != ShaderSource::BuiltIn).map(|(f, _)| f).collect();
        assert_eq!(reloaded, [file], "only the one shader was recompiled");
        assert!(lib.recompile("nope.frag").is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
