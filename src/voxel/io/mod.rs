//! Voxel file formats: MagicaVoxel `.vox` ([`vox`]), raw / Inviwo `.dat` / NRRD scalar volumes
//! ([`raw`]) and PLY point clouds ([`ply`]). Every error names the file and the byte offset or
//! header field at fault; malformed input never panics.

pub mod ply;
pub mod raw;
pub mod vox;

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
}

impl IoError {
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
