//! Debug-utils messenger: counts and stores every validation message; never panics.
use ash::vk;
use std::ffi::CStr;
use std::sync::Mutex;

/// One message from the validation layer.
#[derive(Clone, Debug)]
pub struct ValidationMessage {
    pub severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    pub id_name: String,
    pub text: String,
}

/// Shared store the messenger callback writes into. Boxed so its address is stable.
#[derive(Default, Debug)]
pub struct ValidationLog {
    inner: Mutex<LogInner>,
}

#[derive(Default, Debug)]
struct LogInner {
    errors: usize,
    warnings: usize,
    messages: Vec<ValidationMessage>,
}

/// Messages kept in memory at most (the counters keep counting past it).
const KEEP: usize = 256;

impl ValidationLog {
    pub fn error_count(&self) -> usize {
        self.inner.lock().map(|l| l.errors).unwrap_or(0)
    }
    pub fn warning_count(&self) -> usize {
        self.inner.lock().map(|l| l.warnings).unwrap_or(0)
    }
    /// Messages of severity error (core or synchronization validation).
    pub fn errors(&self) -> Vec<ValidationMessage> {
        self.inner
            .lock()
            .map(|l| {
                l.messages
                    .iter()
                    .filter(|m| m.severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR))
                    .cloned()
                    .collect()
            })
            .unwrap_or_default()
    }
    pub fn messages(&self) -> Vec<ValidationMessage> {
        self.inner.lock().map(|l| l.messages.clone()).unwrap_or_default()
    }
    fn push(&self, m: ValidationMessage) {
        if let Ok(mut l) = self.inner.lock() {
            if m.severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
                l.errors += 1;
            } else if m.severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
                l.warnings += 1;
            }
            if l.messages.len() < KEEP {
                l.messages.push(m);
            }
        }
    }
}

/// The callback registered with `vkCreateDebugUtilsMessengerEXT`.
///
/// `user_data` points to the `ValidationLog` owned (boxed) by the `Instance`.
pub(crate) unsafe extern "system" fn messenger_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut std::ffi::c_void,
) -> vk::Bool32 {
    if data.is_null() || user_data.is_null() {
        return vk::FALSE;
    }
    // SAFETY: the layer passes a valid callback-data pointer for the duration of the call,
    // and user_data is the boxed ValidationLog that outlives the messenger.
    let (data, log) = unsafe { (&*data, &*(user_data as *const ValidationLog)) };
    // SAFETY: the strings are NUL-terminated and valid for the call when non-null.
    let text = unsafe { cstr_or_empty(data.p_message) };
    // SAFETY: as above.
    let id_name = unsafe { cstr_or_empty(data.p_message_id_name) };
    let msg = ValidationMessage { severity, id_name, text };
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        log::error!("validation: {} {}", msg.id_name, msg.text);
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        log::warn!("validation: {} {}", msg.id_name, msg.text);
    } else {
        log::debug!("validation: {} {}", msg.id_name, msg.text);
    }
    log.push(msg);
    vk::FALSE
}

/// # Safety
/// `p` is null or a valid NUL-terminated string.
unsafe fn cstr_or_empty(p: *const std::ffi::c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}
