//! Voxel file formats: MagicaVoxel `.vox` ([`vox`]), raw / Inviwo `.dat` / NRRD scalar volumes
//! ([`raw`], [`nrrd`]), folders of PNG/TIFF slices ([`slices`]) and PLY point clouds ([`ply`]). Every error names the file and the byte offset or
//! header field at fault; malformed input never panics.

pub mod nrrd;
pub mod ply;
pub mod raw;
pub mod slices;
pub mod vox;
pub mod vox_world;

use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum IoError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: at byte {offset}: {message}")]
    Format { path: PathBuf, offset: u64, message: String },
    #[error("{path}: header field `{field}`: {message}")]
    Field { path: PathBuf, field: String, message: String },
    #[error("{path}: {message}")]
    Other { path: PathBuf, message: String },
    /// The file named inside `path` (the raw samples behind a `.dat` or `.nhdr` header) failed.
    #[error("{path}: {what}: {source}")]
    Referenced { path: PathBuf, what: String, source: Box<IoError> },
}

impl IoError {
    /// The top-level file the error belongs to.
    pub fn path(&self) -> &Path {
        match self {
            IoError::Io { path, .. } | IoError::Format { path, .. } | IoError::Field { path, .. } | IoError::Other { path, .. } | IoError::Referenced { path, .. } => path,
        }
    }
    /// Wraps an error about a file named inside `top` (no-op when it is about `top` itself).
    pub fn in_file(self, top: &Path, what: impl Into<String>) -> Self {
        if self.path() == top {
            return self;
        }
        IoError::Referenced { path: top.to_path_buf(), what: what.into(), source: Box::new(self) }
    }
    pub fn format(path: &Path, offset: u64, message: impl Into<String>) -> Self {
        IoError::Format { path: path.to_path_buf(), offset, message: message.into() }
    }
    pub fn field(path: &Path, field: &str, message: impl Into<String>) -> Self {
        IoError::Field { path: path.to_path_buf(), field: field.to_string(), message: message.into() }
    }
    pub fn other(path: &Path, message: impl Into<String>) -> Self {
        IoError::Other { path: path.to_path_buf(), message: message.into() }
    }
}

pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, IoError> {
    std::fs::read(path).map_err(|e| IoError::Io { path: path.to_path_buf(), source: e })
}

pub(crate) fn write_file(path: &Path, data: &[u8]) -> Result<(), IoError> {
    std::fs::write(path, data).map_err(|e| IoError::Io { path: path.to_path_buf(), source: e })
}
