//! The `VK_EXT_debug_utils` messenger: validation messages go to `tracing`, and errors and
//! warnings are counted so tests can assert that a run was clean.

use ash::vk;
use std::ffi::{c_void, CStr};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};

/// How many messages to keep verbatim for a test's failure report.
const KEPT_MESSAGES: usize = 32;

/// Counts of the validation messages a context received. Shared: it outlives the context,
/// so a test can drop the context (which reports leaked objects) and check afterwards.
#[derive(Debug, Default)]
pub struct ValidationCounters {
    errors: AtomicU32,
    warnings: AtomicU32,
    kept: Mutex<Vec<String>>,
}

impl ValidationCounters {
    /// Validation errors received so far.
    pub fn errors(&self) -> u32 {
        self.errors.load(Ordering::SeqCst)
    }

    /// Validation warnings received so far (performance warnings excluded).
    pub fn warnings(&self) -> u32 {
        self.warnings.load(Ordering::SeqCst)
    }

    /// The first error and warning messages, for a failure report.
    pub fn messages(&self) -> Vec<String> {
        self.kept.lock().map(|m| m.clone()).unwrap_or_default()
    }

    /// Panics, listing the messages, unless no error and no warning was received. For tests.
    #[track_caller]
    pub fn assert_clean(&self) {
        let (errors, warnings) = (self.errors(), self.warnings());
        assert!(
            errors == 0 && warnings == 0,
            "validation reported {errors} error(s) and {warnings} warning(s):\n{}",
            self.messages().join("\n")
        );
    }

    fn record(&self, severity: vk::DebugUtilsMessageSeverityFlagsEXT, text: &str) {
        let counter = if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
            &self.errors
        } else {
            &self.warnings
        };
        counter.fetch_add(1, Ordering::SeqCst);
        if let Ok(mut kept) = self.kept.lock() {
            if kept.len() < KEPT_MESSAGES {
                kept.push(text.to_owned());
            }
        }
    }
}

/// The messenger create-info used both for the instance's `pNext` (messages during
/// `vkCreateInstance`/`vkDestroyInstance`) and for the messenger object itself.
///
/// `counters` must stay alive (as the raw `Arc` pointer) until the instance is destroyed.
pub(crate) fn messenger_info(
    counters: *const ValidationCounters,
) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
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
        .pfn_user_callback(Some(callback))
        .user_data(counters as *mut c_void)
}

/// Converts the shared counters into the raw pointer handed to Vulkan as user data.
pub(crate) fn into_user_data(counters: Arc<ValidationCounters>) -> *const ValidationCounters {
    Arc::into_raw(counters)
}

/// Releases the reference taken by [`into_user_data`].
///
/// # Safety
/// `ptr` came from [`into_user_data`], and no instance or messenger that could still call
/// back with it exists.
pub(crate) unsafe fn release_user_data(ptr: *const ValidationCounters) {
    drop(Arc::from_raw(ptr));
}

unsafe extern "system" fn callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data for the duration of the call.
    let message = data
        .as_ref()
        .and_then(|d| (!d.p_message.is_null()).then(|| CStr::from_ptr(d.p_message)))
        .map(|m| m.to_string_lossy().into_owned())
        .unwrap_or_default();
    let counted = severity.intersects(
        vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
            | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING,
    ) && !kind.contains(vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE);
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        tracing::error!(target: "vulkan", "{message}");
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        tracing::warn!(target: "vulkan", "{message}");
    } else {
        tracing::debug!(target: "vulkan", "{message}");
    }
    if counted {
        // SAFETY: user data is the pointer from `into_user_data`, alive until the instance
        // and messenger are destroyed.
        if let Some(counters) = (user_data as *const ValidationCounters).as_ref() {
            counters.record(severity, &message);
        }
    }
    vk::FALSE
}

/// Whether validation should be on: `ASHLIGHT_VALIDATION=0|1` overrides; otherwise on in
/// debug builds (and so in tests), off in release builds.
pub fn validation_from_env() -> bool {
    match std::env::var("ASHLIGHT_VALIDATION").ok().as_deref() {
        Some("0") | Some("false") | Some("off") => false,
        Some("1") | Some("true") | Some("on") => true,
        _ => cfg!(debug_assertions),
    }
}
