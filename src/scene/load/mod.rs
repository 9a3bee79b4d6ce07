//! File loading: glTF (.gltf/.glb), OBJ (+MTL), PLY (meshes, point clouds), voxel and scalar
//! volumes (.vox, .dat, .nrrd, .nhdr, folders of slices). Geometry and materials load immediately;
//! textures come back as [`PendingTexture`] jobs to decode (possibly on other threads).
#![deny(unsafe_code)]

pub mod fuzz;
pub mod gltf;
pub mod obj;
pub mod paths;
pub mod ply_mode;

pub use paths::{allow_outside_paths, set_allow_outside_paths};
pub use ply_mode::{ply_mode, set_ply_mode};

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
    /// A file named inside `path` (a glTF buffer or image, an MTL texture, the raw samples
    /// behind a volume header) could not be used: `source` names the referenced file.
    #[error("{path}: {what}: {source}")]
    Referenced { path: PathBuf, what: String, source: Box<LoadError> },
}

impl LoadError {
    /// The top-level file the error belongs to.
    pub fn path(&self) -> &Path {
        match self {
            LoadError::NotFound { path }
            | LoadError::Malformed { path, .. }
            | LoadError::Unsupported { path, .. }
            | LoadError::Io { path, .. }
            | LoadError::Referenced { path, .. } => path,
        }
    }

    /// For an error about a referenced file: that file (the innermost one).
    pub fn referenced(&self) -> Option<&Path> {
        match self {
            LoadError::Referenced { source, .. } => Some(source.referenced().unwrap_or(source.path())),
            _ => None,
        }
    }

    /// The innermost error (itself unless this is [`LoadError::Referenced`]).
    pub fn root_cause(&self) -> &LoadError {
        match self {
            LoadError::Referenced { source, .. } => source.root_cause(),
            e => e,
        }
    }

    pub(crate) fn malformed(path: &Path, reason: impl Into<String>) -> Self {
        LoadError::Malformed { path: path.to_path_buf(), reason: reason.into() }
    }

    pub(crate) fn unsupported(path: &Path, reason: impl Into<String>) -> Self {
        LoadError::Unsupported { path: path.to_path_buf(), reason: reason.into() }
    }

    /// Wraps an error about a file referenced from `top` (no-op when it is about `top` itself).
    pub(crate) fn in_file(self, top: &Path, what: impl Into<String>) -> Self {
        if self.path() == top {
            return self;
        }
        LoadError::Referenced { path: top.to_path_buf(), what: what.into(), source: Box::new(self) }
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
    /// The scene file that names this texture (errors name both).
    pub owner: PathBuf,
}

fn read_file(path: &Path) -> Result<Vec<u8>, LoadError> {
    std::fs::read(path).map_err(|e| LoadError::io(path, e))
}

/// Largest texture side the decoders accept (Vulkan's guaranteed `maxImageDimension2D` is
/// 4096; current desktop devices and lavapipe allow 16384).
pub const MAX_TEXTURE_SIDE: u32 = 16384;
/// Most memory one texture decode may allocate (the `image` crate's `max_alloc` limit).
pub const MAX_TEXTURE_BYTES: u64 = 512 << 20;

/// The decoder limits every texture is read with.
pub fn texture_limits() -> image::Limits {
    let mut l = image::Limits::default();
    l.max_image_width = Some(MAX_TEXTURE_SIDE);
    l.max_image_height = Some(MAX_TEXTURE_SIDE);
    l.max_alloc = Some(MAX_TEXTURE_BYTES);
    l
}

fn limits_text() -> String {
    format!("{MAX_TEXTURE_SIDE}x{MAX_TEXTURE_SIDE} pixels and {} MiB", MAX_TEXTURE_BYTES >> 20)
}

/// The format of encoded image bytes: PNG and JPEG by their signature, TGA (which has none) by
/// the file extension or MIME type.
fn texture_format(path: &Path, bytes: &[u8], mime: Option<&str>) -> Result<image::ImageFormat, LoadError> {
    use image::ImageFormat as F;
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let tga = ext.as_deref() == Some("tga") || matches!(mime, Some("image/tga" | "image/x-tga" | "image/x-targa"));
    match image::guess_format(bytes) {
        Ok(f @ (F::Png | F::Jpeg)) => Ok(f),
        Ok(f) => Err(LoadError::unsupported(path, format!("image format {f:?} (only PNG, JPEG and TGA)"))),
        Err(_) if tga => Ok(F::Tga),
        Err(_) => Err(match mime {
            Some(m) if m != "image/png" && m != "image/jpeg" => {
                LoadError::unsupported(path, format!("image type '{m}' (only PNG, JPEG and TGA)"))
            }
            _ => LoadError::malformed(path, "not a recognised image (expected PNG, JPEG or TGA data)"),
        }),
    }
}

/// Decodes encoded image bytes (PNG, JPEG, TGA) to RGBA8 within [`texture_limits`]. `path`
/// names the source in errors (and gives a TGA file away by its extension).
pub fn decode_image_bytes(path: &Path, bytes: &[u8], mime: Option<&str>) -> Result<image::RgbaImage, LoadError> {
    let format = texture_format(path, bytes, mime)?;
    let mut reader = image::ImageReader::with_format(std::io::Cursor::new(bytes), format);
    reader.limits(texture_limits());
    let img = reader.decode().map_err(|e| match e {
        image::ImageError::Limits(l) => LoadError::unsupported(
            path,
            format!("{format:?} image exceeds the decoder limits ({}): {l}", limits_text()),
        ),
        e => LoadError::malformed(path, format!("cannot decode {format:?} image: {e}")),
    })?;
    let rgba = img.into_rgba8();
    if rgba.width() == 0 || rgba.height() == 0 {
        return Err(LoadError::malformed(path, "image has zero size"));
    }
    Ok(rgba)
}

/// Reads and decodes one pending texture to RGBA8 (PNG, JPEG or TGA, within
/// [`texture_limits`]). An error about a texture file names the scene file too.
pub fn decode_texture(p: &PendingTexture) -> Result<TextureData, LoadError> {
    let path = p.source.path();
    let owned;
    let (bytes, mime): (&[u8], Option<&str>) = match &p.source {
        TextureSource::File(f) => {
            owned = read_file(f).map_err(|e| e.in_file(&p.owner, format!("texture '{}'", p.name)))?;
            (&owned, None)
        }
        TextureSource::Embedded { bytes, mime, .. } => (bytes, mime.as_deref()),
    };
    let rgba = decode_image_bytes(path, bytes, mime).map_err(|e| e.in_file(&p.owner, format!("texture '{}'", p.name)))?;
    let (width, height) = rgba.dimensions();
    Ok(TextureData { name: p.name.clone(), width, height, rgba8: rgba.into_raw() })
}

/// Whether [`load_scene`] and the texture decoders turn a panic into an error (false in builds
/// with the `no-panic-catch` feature, which every test build has).
pub const PANICS_CAUGHT: bool = !cfg!(feature = "no-panic-catch");

/// Runs a loader, turning a panic into [`LoadError::Malformed`] naming the panic message: a
/// last line of defence so that the viewer survives a loader bug. Built with the
/// `no-panic-catch` feature (as every test build is) the panic propagates, so a test sees it.
pub(crate) fn catch<T>(path: &Path, f: impl FnOnce() -> Result<T, LoadError>) -> Result<T, LoadError> {
    if !PANICS_CAUGHT {
        return f();
    }
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => Err(LoadError::malformed(path, format!("internal error: the loader panicked ({}); please report this file", panic_message(&*payload)))),
    }
}

/// The text of a panic payload (`panic!` with a message gives `&str` or `String`).
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "no message".into())
}

/// Loads geometry, materials, nodes and cameras by extension (.gltf, .glb, .obj, .ply, any
/// case), a volume (.vox, .dat, .nrrd, .nhdr) or a folder of PNG/TIFF slices (a volume).
/// `Scene::textures` are all `None`; decode the returned jobs with [`decode_texture`].
/// Lights and cameras are NOT defaulted here (see `Scene::add_default_lighting_and_camera`).
pub fn load_scene(path: &Path) -> Result<(Scene, Vec<PendingTexture>), LoadError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    if path.is_dir() {
        return catch(path, || super::volume::load_volume_scene(path, 4.0)).map(|s| (s, Vec::new()));
    }
    match ext.as_str() {
        "gltf" | "glb" => catch(path, || gltf::load(path)),
        "ply" => catch(path, || super::point_cloud::load_ply_scene(path, ply_mode())).map(|s| (s, Vec::new())),
        "obj" => catch(path, || obj::load(path)),
        // Voxel volumes: a scene with one volume (about 4 units across), no meshes.
        "vox" | "dat" | "nrrd" | "nhdr" => catch(path, || super::volume::load_volume_scene(path, 4.0)).map(|s| (s, Vec::new())),
        _ => {
            if !path.exists() {
                return Err(LoadError::NotFound { path: path.to_path_buf() });
            }
            Err(LoadError::unsupported(path, format!("file type '.{ext}' (expected .gltf, .glb, .obj, .ply, .vox, .dat, .nrrd, .nhdr or a folder of slices)")))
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
