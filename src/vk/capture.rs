//! RenderDoc in-app capture. The RenderDoc library must be loaded before the Vulkan instance is
//! created: either the program runs under `renderdoccmd capture`, or `Capture::preload()` finds
//! `librenderdoc.so` (Debian package `librenderdoc`) and loads it.
use renderdoc::{RenderDoc, V141};

pub struct Capture {
    rd: RenderDoc<V141>,
}

/// Keeps the preloaded library mapped for the process lifetime.
static PRELOADED: std::sync::OnceLock<Option<libloading::Library>> = std::sync::OnceLock::new();

impl Capture {
    /// Loads librenderdoc.so (if installed) so its layer hooks the instance created next.
    pub fn preload() -> Result<(), String> {
        // RenderDoc's Vulkan layer is implicit but only enabled with this variable; the Vulkan
        // loader reads it when the instance is created (after this call).
        std::env::set_var("ENABLE_VULKAN_RENDERDOC_CAPTURE", "1");
        let lib = PRELOADED.get_or_init(|| {
            for name in ["librenderdoc.so", "/usr/lib/x86_64-linux-gnu/librenderdoc.so", "/usr/lib/librenderdoc.so"] {
                // SAFETY: loading RenderDoc's library runs its initialisers, which only install
                // API hooks; it is kept loaded for the rest of the process.
                if let Ok(l) = unsafe { libloading::Library::new(name) } {
                    return Some(l);
                }
            }
            None
        });
        lib.as_ref().map(|_| ()).ok_or_else(|| "librenderdoc.so not found (apt-get install librenderdoc renderdoccmd)".to_string())
    }

    /// Connects to the loaded RenderDoc; captures are written with `path_template` as prefix.
    pub fn new(path_template: &str) -> Result<Self, String> {
        let mut rd: RenderDoc<V141> = RenderDoc::new().map_err(|e| format!("RenderDoc not loaded: {e}"))?;
        rd.set_capture_file_path_template(path_template);
        Ok(Self { rd })
    }

    pub fn start(&mut self) {
        self.rd.start_frame_capture(std::ptr::null(), std::ptr::null());
    }

    pub fn end(&mut self) -> bool {
        self.rd.end_frame_capture(std::ptr::null(), std::ptr::null());
        self.rd.get_num_captures() > 0
    }

    /// Path of the most recent capture.
    pub fn last_capture(&self) -> Option<String> {
        let n = self.rd.get_num_captures();
        if n == 0 {
            return None;
        }
        self.rd.get_capture(n - 1).map(|(p, _)| p.display().to_string())
    }
}
