//! `Context::from_external` on lavapipe: a host creates its own instance (validation layer,
//! synchronization validation, its own debug messenger) and device, hands them to ashlight,
//! and keeps using its device after ashlight is gone. The host's messenger must report
//! nothing — in particular no object of ashlight's left behind at `vkDestroyDevice`.

use ashlight_device::{
    vk, Access, Context, DeviceError, DeviceFeatures, Image, ImageDesc, Ownership, Requirements,
};
use ashlight_testkit::test_host::{HostImage, TestHost};

fn host(extensions: &[&std::ffi::CStr], features: Option<DeviceFeatures>) -> TestHost {
    let _ = tracing_subscriber::fmt().with_test_writer().try_init();
    TestHost::new(extensions, features)
        .unwrap_or_else(|e| panic!("GPU tests need a Vulkan 1.3 device with validation: {e}"))
}

/// Ends the host: destroys its device and instance with its messenger alive and asserts it
/// received nothing.
fn finish(host: TestHost) {
    let messages = host.destroy();
    assert_eq!(
        messages.errors(),
        0,
        "the host's messenger received:\n{}",
        messages.messages().join("\n")
    );
}

/// The host clears its own image to `colour` and reads it back with its own code.
fn host_clear_and_read(host: &TestHost, image: &HostImage, colour: [f32; 4]) -> Vec<[u8; 4]> {
    let fresh = (
        vk::ImageLayout::UNDEFINED,
        (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
    );
    host.clear_and_read(image, fresh, colour).unwrap()
}

#[test]
fn an_external_context_uses_the_host_device_and_leaves_it_intact() {
    let requirements = Requirements::get();
    let host = host(&requirements.renderer_extensions, None);
    // SAFETY: the host's handles are live, and outlive the context (dropped below).
    let ctx = unsafe { Context::from_external(host.external()) }.unwrap();
    assert_eq!(
        ctx.ownership(),
        Ownership {
            instance: false,
            device: false
        }
    );
    assert_eq!(ctx.device().handle(), host.device.handle());
    assert_eq!(ctx.graphics_queue().queue, host.queue);
    assert!(ctx.transfer_queue().is_none());
    assert!(ctx.capabilities().push_descriptor);
    assert!(ctx.push_descriptor().is_some());
    // An optional extension the host did not enable stays off.
    assert!(!ctx.capabilities().stencil_export);
    assert_eq!(
        ctx.capabilities().wireframe,
        host.enabled_features.fill_mode_non_solid
    );
    let counters = ctx.validation();

    // ashlight's own objects on the host's device: an image cleared and read back.
    let image = Image::new(
        &ctx,
        &ImageDesc::d2(
            "ashlight image on a host device",
            vk::Format::R8G8B8A8_UNORM,
            9,
            7,
            vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC,
        ),
    )
    .unwrap();
    ctx.submit_and_wait(|cmd| {
        ctx.cmd_image_transition(cmd, &image, Access::Nothing, Access::TransferWrite);
        // SAFETY: the image is in TRANSFER_DST_OPTIMAL.
        unsafe {
            ctx.device().cmd_clear_color_image(
                cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &vk::ClearColorValue {
                    float32: [0.0, 1.0, 0.0, 1.0],
                },
                &[image.full_range()],
            )
        };
        Ok(())
    })
    .unwrap();
    let back = ctx.read_image(&image, Access::TransferWrite, 0, 0).unwrap();
    assert_eq!(back.rgba8(8, 6), [0, 255, 0, 255]);
    drop(image);
    drop(ctx);
    // ashlight's messenger (on the host's instance, which has VK_EXT_debug_utils) saw no
    // message either.
    counters.assert_clean();

    // The host's device still works.
    let mine = host
        .create_image(
            vk::Format::R8G8B8A8_UNORM,
            vk::Extent2D {
                width: 5,
                height: 3,
            },
            vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC,
        )
        .unwrap();
    let texels = host_clear_and_read(&host, &mine, [1.0, 0.0, 1.0, 1.0]);
    assert!(texels.iter().all(|t| *t == [255, 0, 255, 255]));
    host.destroy_image(mine);
    finish(host);
}

#[test]
fn a_required_feature_the_host_did_not_enable_is_a_typed_error() {
    let requirements = Requirements::get();
    let features = DeviceFeatures {
        synchronization2: false,
        ..requirements.required_features
    };
    let host = host(&requirements.renderer_extensions, Some(features));
    // SAFETY: the host's handles are live.
    let err = unsafe { Context::from_external(host.external()) }.unwrap_err();
    match &err {
        DeviceError::HostRequirementNotEnabled { missing, .. } => {
            assert_eq!(missing, "synchronization2", "{err}")
        }
        other => panic!("expected HostRequirementNotEnabled, got {other:?}"),
    }
    assert!(err.to_string().contains("Context::requirements"), "{err}");

    let mut wrong_api = host.external();
    wrong_api.api_version = vk::API_VERSION_1_2;
    let err = unsafe { Context::from_external(wrong_api) }.unwrap_err();
    assert!(err.to_string().contains("Vulkan 1.3"), "{err}");
    finish(host);
}

#[test]
fn an_optional_extension_the_host_did_not_enable_degrades_the_capabilities() {
    let host = host(&[], None);
    // SAFETY: the host's handles are live, and outlive the context.
    let ctx = unsafe { Context::from_external(host.external()) }.unwrap();
    assert!(!ctx.capabilities().push_descriptor);
    assert!(ctx.push_descriptor().is_none());
    assert!(!ctx.capabilities().stencil_export);
    // The context still records and submits.
    ctx.submit_and_wait(|_| Ok(())).unwrap();
    let counters = ctx.validation();
    drop(ctx);
    counters.assert_clean();
    finish(host);
}

#[test]
fn without_debug_utils_ashlight_makes_no_messenger_and_still_works() {
    let host = host(&Requirements::get().renderer_extensions, None);
    let mut external = host.external();
    external.enabled_instance_extensions.clear();
    // SAFETY: the host's handles are live, and outlive the context.
    let ctx = unsafe { Context::from_external(external) }.unwrap();
    ctx.set_name(ctx.device().handle(), "a no-op without debug utils");
    ctx.submit_and_wait(|_| Ok(())).unwrap();
    drop(ctx);
    finish(host);
}
