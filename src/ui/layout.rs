//! The developer UI's layout between runs: which tools are open and egui's memory (window
//! positions, sizes, collapsed state), as JSON in `$XDG_CONFIG_HOME/voxen/ui-layout.json`
//! (or `~/.config/voxen/`), overridable with `VOXEN_UI_LAYOUT` or `voxen view --ui-layout`.
#![deny(unsafe_code)]
use super::tools::ToolBox;
use std::path::{Path, PathBuf};

#[derive(serde::Serialize)]
struct LayoutFile {
    /// Names of the open tools.
    open: Vec<String>,
    /// `egui::Memory` (window areas and other widget state) as RON text: its maps have
    /// non-string keys, which JSON cannot hold.
    #[serde(default)]
    egui_memory: Option<String>,
}

#[derive(Debug, thiserror::Error)]
pub enum LayoutError {
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{}: {message}", path.display())]
    Malformed { path: PathBuf, message: String },
}

/// `VOXEN_UI_LAYOUT`, else `$XDG_CONFIG_HOME/voxen/ui-layout.json`, else
/// `$HOME/.config/voxen/ui-layout.json`; `None` without any of them.
pub fn default_path() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("VOXEN_UI_LAYOUT") {
        return Some(PathBuf::from(p));
    }
    let config = std::env::var_os("XDG_CONFIG_HOME").map(PathBuf::from).or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(config.join("voxen").join("ui-layout.json"))
}

/// Writes the open tools and egui's memory to `path` (creating its folder).
pub fn save(path: &Path, ctx: &egui::Context, tools: &ToolBox) -> Result<(), LayoutError> {
    let io = |source| LayoutError::Io { path: path.into(), source };
    let memory = ctx.memory(ron::to_string).map_err(|e| LayoutError::Malformed { path: path.into(), message: format!("egui_memory: {e}") })?;
    let memory = Some(memory);
    let text = serde_json::to_string_pretty(&LayoutFile { open: tools.open_names(), egui_memory: memory }).map_err(|e| LayoutError::Malformed { path: path.into(), message: e.to_string() })?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    std::fs::write(path, text).map_err(io)
}

/// Restores a saved layout. A missing file is not an error (`Ok(false)`: first run); names
/// that are not tools (a layout from another version) are skipped with a warning.
pub fn load(path: &Path, ctx: &egui::Context, tools: &mut ToolBox) -> Result<bool, LayoutError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(source) => return Err(LayoutError::Io { path: path.into(), source }),
    };
    let bad = |message: String| LayoutError::Malformed { path: path.into(), message };
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    let obj = v.as_object().ok_or_else(|| bad("not a JSON object".into()))?;
    if let Some(k) = obj.keys().find(|k| !["open", "egui_memory"].contains(&k.as_str())) {
        return Err(bad(format!("unknown key '{k}' (expected open, egui_memory)")));
    }
    let open: Vec<String> = obj
        .get("open")
        .and_then(|o| o.as_array())
        .and_then(|a| a.iter().map(|x| x.as_str().map(String::from)).collect::<Option<Vec<_>>>())
        .ok_or_else(|| bad("open: must be a list of tool names".into()))?;
    let memory: Option<egui::Memory> = match obj.get("egui_memory") {
        None | Some(serde_json::Value::Null) => None,
        Some(serde_json::Value::String(r)) => Some(ron::from_str(r).map_err(|e| bad(format!("egui_memory: {e}")))?),
        Some(_) => return Err(bad("egui_memory: must be a string (RON)".into())),
    };
    let unknown = tools.set_open(&open);
    if !unknown.is_empty() {
        log::warn!("{}: not tools (ignored): {}", path.display(), unknown.join(", "));
    }
    if let Some(m) = memory {
        ctx.memory_mut(|x| *x = m);
    }
    Ok(true)
}
