//! Vulkan instance with the Khronos validation layer, synchronization validation and a
//! debug-utils messenger feeding a [`ValidationLog`].
use super::error::{GfxError, GfxResult, VkContext};
use super::validation::{messenger_callback, ValidationLog};
use ash::{ext, vk};
use std::ffi::{c_char, CStr};
use std::sync::Arc;

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// How the instance is created.
#[derive(Clone, Debug, Default)]
pub struct InstanceOptions {
    /// Enable the Khronos validation layer (core validation). Required when set.
    pub validation: bool,
    /// Also enable synchronization validation (needs `validation`).
    pub sync_validation: bool,
    /// Surface extensions required by a window (from ash-window); empty when headless.
    pub window_extensions: Vec<&'static CStr>,
    /// Device features to treat as missing (`vk::device::MASKABLE_FEATURES`; the environment
    /// variable `VOXEN_MASK_FEATURES` adds to them): tests of the degraded paths.
    pub masked_features: Vec<String>,
}

pub struct Instance {
    pub entry: ash::Entry,
    pub raw: ash::Instance,
    debug: Option<(ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    pub log: Arc<ValidationLog>,
    pub validation: bool,
}

impl Instance {
    pub fn new(opts: &InstanceOptions) -> GfxResult<Self> {
        // SAFETY: loading the system Vulkan loader; the Entry keeps the library alive.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| GfxError::Loader(e.to_string()))?;
        // SAFETY: plain enumeration calls on a loaded entry.
        let layers = unsafe { entry.enumerate_instance_layer_properties() }
            .ctx("vkEnumerateInstanceLayerProperties")?;
        let has_layer = layers
            .iter()
            .any(|l| l.layer_name_as_c_str().map(|n| n == VALIDATION_LAYER).unwrap_or(false));
        if opts.validation && !has_layer {
            return Err(GfxError::NoDevice(
                "validation requested but VK_LAYER_KHRONOS_validation is not installed \
                 (apt-get install vulkan-validationlayers)"
                    .into(),
            ));
        }
        // SAFETY: as above.
        let available = unsafe { entry.enumerate_instance_extension_properties(None) }
            .ctx("vkEnumerateInstanceExtensionProperties")?;
        let has_ext = |name: &CStr| {
            available.iter().any(|e| e.extension_name_as_c_str().map(|n| n == name).unwrap_or(false))
        };
        let mut exts: Vec<*const c_char> = opts.window_extensions.iter().map(|e| e.as_ptr()).collect();
        for e in &opts.window_extensions {
            if !has_ext(e) {
                return Err(GfxError::NoDevice(format!(
                    "instance extension {} missing",
                    e.to_string_lossy()
                )));
            }
        }
        let debug_utils = has_ext(ext::debug_utils::NAME);
        if debug_utils {
            exts.push(ext::debug_utils::NAME.as_ptr());
        }
        let validation_features = opts.validation && opts.sync_validation && has_ext(ext::validation_features::NAME);
        if validation_features {
            exts.push(ext::validation_features::NAME.as_ptr());
        }
        let app = vk::ApplicationInfo::default()
            .application_name(c"voxen")
            .engine_name(c"voxen")
            .api_version(vk::API_VERSION_1_3);
        let layer_ptrs: Vec<*const c_char> =
            if opts.validation { vec![VALIDATION_LAYER.as_ptr()] } else { vec![] };
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut vf = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        let log = Arc::new(ValidationLog::default());
        let mut messenger_info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(
                vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
                    | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                    | vk::DebugUtilsMessageSeverityFlagsEXT::INFO,
            )
            .message_type(
                vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                    | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                    | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
            )
            .pfn_user_callback(Some(messenger_callback))
            .user_data(Arc::as_ptr(&log) as *mut std::ffi::c_void);
        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layer_ptrs)
            .enabled_extension_names(&exts);
        if validation_features {
            info = info.push_next(&mut vf);
        }
        if debug_utils && opts.validation {
            // Also catches messages from vkCreateInstance/vkDestroyInstance themselves.
            info = info.push_next(&mut messenger_info);
        }
        // SAFETY: every pointer in `info` refers to locals that live until the call returns.
        let raw = unsafe { entry.create_instance(&info, None) }.ctx("vkCreateInstance")?;
        let debug = if debug_utils {
            let loader = ext::debug_utils::Instance::new(&entry, &raw);
            let info = vk::DebugUtilsMessengerCreateInfoEXT { p_next: std::ptr::null(), ..messenger_info };
            // SAFETY: the callback's user data (the log) is kept alive by `self.log`.
            match unsafe { loader.create_debug_utils_messenger(&info, None) } {
                Ok(m) => Some((loader, m)),
                Err(e) => {
                    // SAFETY: nothing else was created from this instance yet.
                    unsafe { raw.destroy_instance(None) };
                    return Err(GfxError::Vk { call: "vkCreateDebugUtilsMessengerEXT", result: e });
                }
            }
        } else {
            None
        };
        Ok(Self { entry, raw, debug, log, validation: opts.validation })
    }

    pub fn has_debug_utils(&self) -> bool {
        self.debug.is_some()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the device and every child object were destroyed before (see Shared::drop).
        unsafe {
            if let Some((loader, m)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(m, None);
            }
            self.raw.destroy_instance(None);
        }
    }
}
