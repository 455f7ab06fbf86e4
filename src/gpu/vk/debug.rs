//! The `VK_EXT_debug_utils` messenger that collects validation-layer warnings and errors.

use ash::vk;
use std::ffi::{c_void, CStr};
use std::sync::Mutex;

/// Warnings and errors the validation layer reported, in order.
#[derive(Default)]
pub struct Messages(Mutex<Vec<String>>);

impl Messages {
    /// The messages reported so far, emptying the list.
    pub fn take(&self) -> Vec<String> {
        std::mem::take(&mut self.0.lock().unwrap_or_else(|e| e.into_inner()))
    }
}

/// Create info for the messenger, chained into instance creation (so instance creation and
/// destruction are covered too) and used again for the standalone messenger.
pub fn create_info(messages: &Messages) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(callback))
        .user_data(messages as *const Messages as *mut c_void)
}

unsafe extern "system" fn callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data for the duration of the call, and `user` is
    // the `Messages` that the Context keeps boxed (at a stable address) until after the
    // messenger and instance are destroyed.
    let (text, messages) = unsafe {
        let data = &*data;
        let text = if data.p_message.is_null() {
            "(no message)".to_string()
        } else {
            CStr::from_ptr(data.p_message)
                .to_string_lossy()
                .into_owned()
        };
        (text, &*(user as *const Messages))
    };
    let level = if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        "error"
    } else {
        "warning"
    };
    let line = format!("vulkan validation {level}: {text}");
    eprintln!("{line}");
    messages
        .0
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(line);
    vk::FALSE
}
