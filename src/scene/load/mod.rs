//! File loading: glTF (.gltf/.glb) and OBJ (+MTL). Geometry and materials load immediately;
//! textures come back as [`PendingTexture`] jobs to decode (possibly on other threads).
#![deny(unsafe_code)]

pub mod gltf;
pub mod obj;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;

use super::scene::Scene;
use super::texture::TextureData;

#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{path}: file not found")]
    NotFound { path: PathBuf },
    #[error("{path}: {reason}")]
    Malformed { path: PathBuf, reason: String },
    #[error("{path}: unsupported: {reason}")]
    Unsupported { path: PathBuf, reason: String },
    #[error("{path}: I/O error: {source}")]
    Io { path: PathBuf, source: std::io::Error },
}

impl LoadError {
    pub fn path(&self) -> &Path {
        match self {
            LoadError::NotFound { path }
            | LoadError::Malformed { path, .. }
            | LoadError::Unsupported { path, .. }
            | LoadError::Io { path, .. } => path,
        }
    }

    pub(crate) fn malformed(path: &Path, reason: impl Into<String>) -> Self {
        LoadError::Malformed { path: path.to_path_buf(), reason: reason.into() }
    }

    pub(crate) fn unsupported(path: &Path, reason: impl Into<String>) -> Self {
        LoadError::Unsupported { path: path.to_path_buf(), reason: reason.into() }
    }

    /// Maps an I/O error on `path` (NotFound → [`LoadError::NotFound`]).
    pub(crate) fn io(path: &Path, e: std::io::Error) -> Self {
        if e.kind() == std::io::ErrorKind::NotFound {
            LoadError::NotFound { path: path.to_path_buf() }
        } else {
            LoadError::Io { path: path.to_path_buf(), source: e }
        }
    }
}

/// Where a texture's encoded bytes are.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureSource {
    File(PathBuf),
    /// Bytes inside the scene file (glTF buffer view, data: URI). `origin` is the scene file
    /// plus a label such as `#image3`, for error messages.
    Embedded { origin: PathBuf, bytes: Arc<[u8]>, mime: Option<String> },
}

impl TextureSource {
    /// The path named in errors.
    pub fn path(&self) -> &Path {
        match self {
            TextureSource::File(p) => p,
            TextureSource::Embedded { origin, .. } => origin,
        }
    }
}

/// A texture of `Scene::textures[index]` still to be decoded.
#[derive(Clone, Debug, PartialEq)]
pub struct PendingTexture {
    pub index: usize,
    pub source: TextureSource,
    /// Name for the decoded [`TextureData`] (added beyond the brief).
    pub name: String,
}

fn read_file(path: &Path) -> Result<Vec<u8>, LoadError> {
    std::fs::read(path).map_err(|e| LoadError::io(path, e))
}

/// Reads and decodes one pending texture to RGBA8. Only PNG and JPEG are supported.
pub fn decode_texture(p: &PendingTexture) -> Result<TextureData, LoadError> {
    let path = p.source.path();
    let owned;
    let (bytes, mime): (&[u8], Option<&str>) = match &p.source {
        TextureSource::File(f) => {
            owned = read_file(f)?;
            (&owned, None)
        }
        TextureSource::Embedded { bytes, mime, .. } => (bytes, mime.as_deref()),
    };
    let format = match image::guess_format(bytes) {
        Ok(f) => f,
        Err(_) => {
            return Err(match mime {
                Some(m) if m != "image/png" && m != "image/jpeg" => {
                    LoadError::unsupported(path, format!("image type '{m}' (only PNG and JPEG)"))
                }
                _ => LoadError::malformed(path, "not a recognised image (expected PNG or JPEG data)"),
            })
        }
    };
    if !matches!(format, image::ImageFormat::Png | image::ImageFormat::Jpeg) {
        return Err(LoadError::unsupported(path, format!("image format {format:?} (only PNG and JPEG)")));
    }
    let img = image::load_from_memory_with_format(bytes, format)
        .map_err(|e| LoadError::malformed(path, format!("cannot decode {format:?} image: {e}")))?;
    let rgba = img.into_rgba8();
    let (width, height) = rgba.dimensions();
    if width == 0 || height == 0 {
        return Err(LoadError::malformed(path, "image has zero size"));
    }
    Ok(TextureData { name: p.name.clone(), width, height, rgba8: rgba.into_raw() })
}

pub(crate) fn catch<T>(path: &Path, f: impl FnOnce() -> Result<T, LoadError>) -> Result<T, LoadError> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(_) => Err(LoadError::malformed(path, "the parser panicked on this input")),
    }
}

/// Loads geometry, materials, nodes and cameras by extension (.gltf, .glb, .obj, any case).
/// `Scene::textures` are all `None`; decode the returned jobs with [`decode_texture`].
/// Lights and cameras are NOT defaulted here (see `Scene::add_default_lighting_and_camera`).
pub fn load_scene(path: &Path) -> Result<(Scene, Vec<PendingTexture>), LoadError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    match ext.as_str() {
        "gltf" | "glb" => catch(path, || gltf::load(path)),
        "obj" => catch(path, || obj::load(path)),
        // Voxel volumes: a scene with one volume (about 4 units across), no meshes.
        "vox" | "dat" | "nrrd" | "nhdr" => catch(path, || super::volume::load_volume_scene(path, 4.0)).map(|s| (s, Vec::new())),
        _ => {
            if !path.exists() {
                return Err(LoadError::NotFound { path: path.to_path_buf() });
            }
            Err(LoadError::unsupported(path, format!("file type '.{ext}' (expected .gltf, .glb, .obj, .vox, .dat, .nrrd or .nhdr)")))
        }
    }
}

/// Decodes one pending texture without letting a decoder panic escape.
pub fn decode_texture_caught(p: &PendingTexture) -> Result<TextureData, LoadError> {
    catch(p.source.path(), || decode_texture(p))
}

/// Loads a scene and decodes all its textures in parallel (rayon). Fails on the first
/// texture that cannot be decoded.
pub fn load_scene_blocking(path: &Path) -> Result<Scene, LoadError> {
    let (mut scene, pending) = load_scene(path)?;
    let decoded: Vec<(usize, Result<TextureData, LoadError>)> =
        pending.par_iter().map(|p| (p.index, decode_texture_caught(p))).collect();
    for (i, t) in decoded {
        let t = t?;
        if let Some(slot) = scene.textures.get_mut(i) {
            *slot = Some(t);
        }
    }
    Ok(scene)
}

/// Percent-decodes a relative URI (`%20` → space); invalid escapes are kept verbatim.
pub(crate) fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            let hex = |c: u8| (c as char).to_digit(16);
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn percent() {
        assert_eq!(percent_decode("a%20b.png"), "a b.png");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%4"), "%4");
        assert_eq!(percent_decode("%zz%41"), "%zzA");
    }
}
