//! Paths written inside files (glTF URIs, MTL texture names, `.dat` `ObjectFileName`, NRRD
//! `data file`): resolved against the folder of the file that names them, and refused when
//! they are absolute or climb out of that folder, unless outside paths are allowed
//! (`voxen --allow-outside-paths`). The check is lexical (on the written path's components):
//! a symbolic link inside the folder is followed as the operating system does.
#![deny(unsafe_code)]

use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

static ALLOW_OUTSIDE: AtomicBool = AtomicBool::new(false);

/// Allows (or again refuses) referenced paths that are absolute or leave the model's folder,
/// for every loader in this process. Off by default.
pub fn set_allow_outside_paths(allow: bool) {
    ALLOW_OUTSIDE.store(allow, Ordering::Relaxed);
}

/// Whether [`set_allow_outside_paths`] allowed outside paths.
pub fn allow_outside_paths() -> bool {
    ALLOW_OUTSIDE.load(Ordering::Relaxed)
}

/// Why a referenced path was refused (the message names the written path).
pub fn outside_reason(written: &str) -> Option<String> {
    let p = Path::new(written);
    let mut depth = 0i32;
    for c in p.components() {
        match c {
            Component::Prefix(_) | Component::RootDir => {
                return Some(format!("'{written}' is an absolute path (refused; pass --allow-outside-paths to allow it)"));
            }
            Component::ParentDir => {
                depth -= 1;
                if depth < 0 {
                    return Some(format!("'{written}' leaves the model's folder (refused; pass --allow-outside-paths to allow it)"));
                }
            }
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
        }
    }
    None
}

/// `written` (a path inside `file`) resolved against `file`'s folder, or the reason it is
/// refused (see the module docs).
pub fn resolve(file: &Path, written: &str) -> Result<PathBuf, String> {
    if !allow_outside_paths() {
        if let Some(r) = outside_reason(written) {
            return Err(r);
        }
    }
    Ok(file.parent().unwrap_or(Path::new(".")).join(written))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn inside_outside_and_absolute() {
        assert_eq!(outside_reason("a.bin"), None);
        assert_eq!(outside_reason("tex/a b.png"), None);
        assert_eq!(outside_reason("tex/../a.png"), None);
        assert_eq!(outside_reason("./a.png"), None);
        assert!(outside_reason("../a.png").is_some_and(|r| r.contains("leaves") && r.contains("../a.png")));
        assert!(outside_reason("tex/../../a.png").is_some());
        assert!(outside_reason("/etc/passwd").is_some_and(|r| r.contains("absolute")));
        assert_eq!(resolve(Path::new("/m/s.gltf"), "a.bin"), Ok(PathBuf::from("/m/a.bin")));
        assert!(resolve(Path::new("/m/s.gltf"), "/etc/passwd").is_err());
    }
}
