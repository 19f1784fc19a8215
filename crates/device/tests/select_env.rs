//! `ASHLIGHT_DEVICE` in the environment picks the device. Its own test binary (its own
//! process), because it sets an environment variable.

use ashlight_device::{Context, ContextDesc, DeviceError};

#[test]
fn ashlight_device_environment_variable_selects_by_name() {
    std::env::set_var("ASHLIGHT_DEVICE", "llvmpipe");
    let ctx = Context::new(ContextDesc::for_tests()).unwrap();
    assert!(ctx.adapter().name.contains("llvmpipe"));
    let counters = ctx.validation();
    drop(ctx);
    counters.assert_clean();

    std::env::set_var("ASHLIGHT_DEVICE", "definitely-not-a-gpu");
    let err = Context::new(ContextDesc::for_tests()).unwrap_err();
    assert!(matches!(err, DeviceError::NoMatchingDevice { .. }), "{err}");
    std::env::remove_var("ASHLIGHT_DEVICE");
}
