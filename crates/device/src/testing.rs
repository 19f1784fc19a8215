//! Helpers for GPU tests in every ashlight crate: a context with validation and
//! synchronization validation on, and a wrapper that fails the test on any validation
//! message — including objects the layer finds leaked when the context is destroyed.

use crate::context::{Context, ContextDesc};

/// A context for a GPU test: validation on whatever the environment says, the device from
/// `ASHLIGHT_DEVICE`. Panics with the reason when there is no usable Vulkan device — GPU
/// tests fail rather than skip.
pub fn context() -> Context {
    Context::new(ContextDesc::for_tests()).unwrap_or_else(|e| {
        panic!("GPU tests need a Vulkan 1.3 device with validation layers: {e}")
    })
}

/// Runs `body` with a fresh test context, drops the context, then asserts the validation
/// layer reported no error and no warning at any point (leaks are reported at drop).
pub fn with_clean_context<R>(body: impl FnOnce(&Context) -> R) -> R {
    let ctx = context();
    let counters = ctx.validation();
    let result = body(&ctx);
    drop(ctx);
    counters.assert_clean();
    result
}
