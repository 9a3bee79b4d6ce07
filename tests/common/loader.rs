//! Shared loader-test support.
use std::path::Path;
use voxen::scene::{LoadError, PendingTexture, Scene};

/// The reason of a `LoadError::Malformed` about `path`; panics on success or any other error.
pub fn malformed_reason(r: Result<(Scene, Vec<PendingTexture>), LoadError>, path: &Path) -> String {
    match r {
        Err(LoadError::Malformed { path: p, reason }) => {
            assert_eq!(p, path);
            reason
        }
        other => panic!("expected Malformed, got {:?}", other.map(|_| ())),
    }
}
