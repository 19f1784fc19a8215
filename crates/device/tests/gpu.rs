//! GPU tests of ashlight-device on lavapipe (or whatever device `ASHLIGHT_DEVICE` picks),
//! each with the validation layer and synchronization validation on and asserting that it
//! reported nothing — including leaked objects, reported when the context is dropped.

use ashlight_device::{
    vk, Access, Buffer, BufferDesc, Context, ContextDesc, DeviceError, DeviceSelector, FrameRing,
    Image, ImageDesc, MemoryLocation, ObjectKind, Sampler, SamplerDesc, TimestampPool,
};

use ashlight_device::testing::with_clean_context;

fn context() -> Context {
    let _ = tracing_subscriber::fmt().with_test_writer().try_init();
    ashlight_device::testing::context()
}

fn clear_colour(ctx: &Context, image: &Image, value: vk::ClearColorValue) {
    ctx.submit_and_wait(|cmd| {
        ctx.cmd_image_transition(cmd, image, Access::Nothing, Access::TransferWrite);
        // SAFETY: the image is in TRANSFER_DST_OPTIMAL and has TRANSFER_DST usage.
        unsafe {
            ctx.device().cmd_clear_color_image(
                cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &value,
                &[image.full_range()],
            )
        };
        Ok(())
    })
    .unwrap();
}

const COPY: vk::ImageUsageFlags = vk::ImageUsageFlags::from_raw(
    vk::ImageUsageFlags::TRANSFER_SRC.as_raw() | vk::ImageUsageFlags::TRANSFER_DST.as_raw(),
);

#[test]
fn clear_and_read_back_exact_values_in_every_readback_format() {
    with_clean_context(|ctx| {
        let rgba8 = Image::new(
            ctx,
            &ImageDesc::d2("rgba8", vk::Format::R8G8B8A8_UNORM, 37, 19, COPY),
        )
        .unwrap();
        clear_colour(
            ctx,
            &rgba8,
            vk::ClearColorValue {
                float32: [1.0, 0.0, 0.2, 1.0],
            },
        );
        let back = ctx.read_image(&rgba8, Access::TransferWrite, 0, 0).unwrap();
        assert_eq!((back.width, back.height), (37, 19));
        assert!(back.row_pitch >= 37 * 4);
        for (x, y) in [(0, 0), (36, 18), (17, 9)] {
            assert_eq!(back.rgba8(x, y), [255, 0, 51, 255]);
        }
        assert_eq!(back.tight().len(), 37 * 19 * 4);

        let half = Image::new(
            ctx,
            &ImageDesc::d2("rgba16f", vk::Format::R16G16B16A16_SFLOAT, 8, 8, COPY),
        )
        .unwrap();
        clear_colour(
            ctx,
            &half,
            vk::ClearColorValue {
                float32: [0.25, 2.5, -1.0, 0.5],
            },
        );
        let back = ctx.read_image(&half, Access::TransferWrite, 0, 0).unwrap();
        assert_eq!(back.rgba_f32(3, 5), [0.25, 2.5, -1.0, 0.5]);

        let full = Image::new(
            ctx,
            &ImageDesc::d2("rgba32f", vk::Format::R32G32B32A32_SFLOAT, 5, 3, COPY),
        )
        .unwrap();
        clear_colour(
            ctx,
            &full,
            vk::ClearColorValue {
                float32: [0.1, 0.2, 1e6, -0.3],
            },
        );
        let back = ctx.read_image(&full, Access::TransferWrite, 0, 0).unwrap();
        assert_eq!(back.rgba_f32(4, 2), [0.1, 0.2, 1e6, -0.3]);

        let depth = Image::new(
            ctx,
            &ImageDesc::d2("depth", vk::Format::D32_SFLOAT, 6, 4, COPY),
        )
        .unwrap();
        ctx.submit_and_wait(|cmd| {
            ctx.cmd_image_transition(cmd, &depth, Access::Nothing, Access::TransferWrite);
            unsafe {
                ctx.device().cmd_clear_depth_stencil_image(
                    cmd,
                    depth.raw(),
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &vk::ClearDepthStencilValue {
                        depth: 0.375,
                        stencil: 0,
                    },
                    &[depth.full_range()],
                )
            };
            Ok(())
        })
        .unwrap();
        let back = ctx.read_image(&depth, Access::TransferWrite, 0, 0).unwrap();
        assert_eq!(back.depth(5, 3), 0.375);
    });
}

#[test]
fn upload_then_read_back_round_trips_images_and_buffers() {
    with_clean_context(|ctx| {
        let texels: Vec<u8> = (0..16 * 8 * 4).map(|i| (i * 7 % 251) as u8).collect();
        let image = Image::new(
            ctx,
            &ImageDesc::d2(
                "uploaded",
                vk::Format::R8G8B8A8_UNORM,
                16,
                8,
                COPY | vk::ImageUsageFlags::SAMPLED,
            ),
        )
        .unwrap();
        ctx.upload_image(
            &image,
            &texels,
            Access::SampledRead(ashlight_device::ShaderStages::FRAGMENT),
        )
        .unwrap();
        let back = ctx
            .read_image(
                &image,
                Access::SampledRead(ashlight_device::ShaderStages::FRAGMENT),
                0,
                0,
            )
            .unwrap();
        assert_eq!(back.tight(), texels);

        let words: Vec<u8> = (0u32..1000).flat_map(|i| (i * 3).to_le_bytes()).collect();
        let buffer = ctx
            .create_buffer_with_data("data", &words, vk::BufferUsageFlags::TRANSFER_SRC)
            .unwrap();
        assert_eq!(
            ctx.read_buffer(&buffer, Access::TransferWrite).unwrap(),
            words
        );

        // lavapipe's device-local memory is host-coherent: the data went straight in.
        assert!(buffer.is_host_coherent());

        let wrong = ctx.upload_image(&image, &texels[..10], Access::TransferWrite);
        assert!(matches!(wrong, Err(DeviceError::InvalidArgument(_))));
    });
}

#[test]
fn images_uploaded_in_one_submission_round_trip() {
    with_clean_context(|ctx| {
        let sampled = Access::SampledRead(ashlight_device::ShaderStages::FRAGMENT);
        let image = |name: &str, format, width| {
            Image::new(
                ctx,
                &ImageDesc::d2(name, format, width, 3, COPY | vk::ImageUsageFlags::SAMPLED),
            )
            .unwrap()
        };
        // 5×3 RGBA8 texels end at byte 60: the float image after them must start aligned.
        let bytes = image("bytes", vk::Format::R8G8B8A8_UNORM, 5);
        let floats = image("floats", vk::Format::R32G32B32A32_SFLOAT, 7);
        let byte_texels: Vec<u8> = (0..5 * 3 * 4).map(|i| (i * 11 % 253) as u8).collect();
        let float_texels: Vec<u8> = (0..7 * 3 * 4)
            .flat_map(|i| (i as f32 * 0.25 - 3.0).to_le_bytes())
            .collect();
        let value = ctx
            .upload_images_submitted(&[(&bytes, &byte_texels), (&floats, &float_texels)], sampled)
            .unwrap();
        ctx.wait_for(value).unwrap();
        assert_eq!(
            ctx.read_image(&bytes, sampled, 0, 0).unwrap().tight(),
            byte_texels
        );
        assert_eq!(
            ctx.read_image(&floats, sampled, 0, 0).unwrap().tight(),
            float_texels
        );

        let short = ctx.upload_images_submitted(&[(&bytes, &byte_texels[..8])], sampled);
        assert!(matches!(short, Err(DeviceError::InvalidArgument(_))));
    });
}

#[test]
fn cube_maps_mips_layers_and_multisampled_images_are_created() {
    with_clean_context(|ctx| {
        let cube = Image::new(
            ctx,
            &ImageDesc {
                mip_levels: ImageDesc::full_mip_chain(64, 64),
                array_layers: 6,
                kind: ashlight_device::ImageKind::Cube,
                ..ImageDesc::d2(
                    "cube",
                    vk::Format::R16G16B16A16_SFLOAT,
                    64,
                    64,
                    COPY | vk::ImageUsageFlags::SAMPLED,
                )
            },
        )
        .unwrap();
        assert_eq!(cube.desc().mip_levels, 7);
        clear_colour(
            ctx,
            &cube,
            vk::ClearColorValue {
                float32: [0.5, 0.25, 0.125, 1.0],
            },
        );
        let face = ctx.read_image(&cube, Access::TransferWrite, 3, 4).unwrap();
        assert_eq!((face.width, face.height), (8, 8));
        assert_eq!(face.rgba_f32(7, 7), [0.5, 0.25, 0.125, 1.0]);
        let face_view = cube
            .create_view(
                vk::ImageViewType::TYPE_2D,
                vk::ImageSubresourceRange {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    base_mip_level: 0,
                    level_count: 1,
                    base_array_layer: 2,
                    layer_count: 1,
                },
            )
            .unwrap();
        assert_ne!(face_view.raw(), vk::ImageView::null());

        let msaa = Image::new(
            ctx,
            &ImageDesc {
                samples: 4,
                ..ImageDesc::d2(
                    "msaa",
                    vk::Format::R16G16B16A16_SFLOAT,
                    32,
                    32,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT,
                )
            },
        )
        .unwrap();
        assert_eq!(msaa.desc().samples, 4);
        let bad = Image::new(
            ctx,
            &ImageDesc {
                samples: 3,
                ..msaa.desc().clone()
            },
        );
        assert!(matches!(bad, Err(DeviceError::InvalidArgument(_))));
        let zero = Buffer::new(
            ctx,
            &BufferDesc {
                name: "zero",
                size: 0,
                usage: vk::BufferUsageFlags::STORAGE_BUFFER,
                location: MemoryLocation::GpuOnly,
            },
        );
        assert!(matches!(zero, Err(DeviceError::InvalidArgument(_))));
    });
}

#[test]
fn frames_in_flight_ring_and_deferred_destruction() {
    with_clean_context(|ctx| {
        let mut ring = FrameRing::new(ctx, 2).unwrap();
        let target = Image::new(
            ctx,
            &ImageDesc::d2("target", vk::Format::R32G32B32A32_SFLOAT, 4, 4, COPY),
        )
        .unwrap();
        let mut values = Vec::new();
        for frame in 0..6u32 {
            let cmd = ring.begin().unwrap();
            // A per-frame transient image, dropped while its frame may still be in flight:
            // the deferred queue must keep it alive until the GPU is done.
            let scratch = Image::new(
                ctx,
                &ImageDesc::d2("scratch", vk::Format::R32G32B32A32_SFLOAT, 4, 4, COPY),
            )
            .unwrap();
            let before = if frame == 0 {
                Access::Nothing
            } else {
                Access::TransferWrite
            };
            ctx.cmd_image_transition(cmd, &scratch, Access::Nothing, Access::TransferWrite);
            let colour = vk::ClearColorValue {
                float32: [frame as f32, 0.0, 0.0, 1.0],
            };
            unsafe {
                ctx.device().cmd_clear_color_image(
                    cmd,
                    scratch.raw(),
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &colour,
                    &[scratch.full_range()],
                );
            }
            ctx.cmd_image_transition(cmd, &scratch, Access::TransferWrite, Access::TransferRead);
            ctx.cmd_image_transition(cmd, &target, before, Access::TransferWrite);
            let region = vk::ImageCopy::default()
                .src_subresource(ashlight_device::COLOR_LAYER_0)
                .dst_subresource(ashlight_device::COLOR_LAYER_0)
                .extent(vk::Extent3D {
                    width: 4,
                    height: 4,
                    depth: 1,
                });
            unsafe {
                ctx.device().cmd_copy_image(
                    cmd,
                    scratch.raw(),
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    target.raw(),
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[region],
                );
            }
            values.push(ring.end(&[], &[]).unwrap());
            drop(scratch);
        }
        assert!(values.windows(2).all(|w| w[1] > w[0]));
        ring.wait_all().unwrap();
        let back = ctx
            .read_image(&target, Access::TransferWrite, 0, 0)
            .unwrap();
        assert_eq!(back.rgba_f32(1, 1), [5.0, 0.0, 0.0, 1.0]);
    });
}

#[test]
fn live_objects_count_what_is_created_and_destroyed() {
    with_clean_context(|ctx| {
        let start = ctx.live_objects();
        assert_eq!(
            start.count(ObjectKind::Semaphore),
            1,
            "the context's timeline"
        );
        let buffer = Buffer::new(
            ctx,
            &BufferDesc {
                name: "counted",
                size: 64,
                usage: vk::BufferUsageFlags::TRANSFER_DST,
                location: MemoryLocation::GpuOnly,
            },
        )
        .unwrap();
        let usage = COPY | vk::ImageUsageFlags::SAMPLED;
        let image = Image::new(
            ctx,
            &ImageDesc::d2("counted", vk::Format::R8G8B8A8_UNORM, 4, 4, usage),
        )
        .unwrap();
        let sampler = Sampler::new(ctx, &SamplerDesc::default()).unwrap();
        let queries = TimestampPool::new(ctx, 4).unwrap();
        let ring = FrameRing::new(ctx, 2).unwrap();
        let held = ctx.live_objects();
        for (kind, more) in [
            (ObjectKind::Buffer, 1),
            (ObjectKind::Image, 1),
            (ObjectKind::ImageView, 1),
            (ObjectKind::Sampler, 1),
            (ObjectKind::QueryPool, 1),
            (ObjectKind::CommandPool, 2),
        ] {
            assert_eq!(held.count(kind), start.count(kind) + more, "{kind:?}");
        }
        assert!(held.grew_since(&start) && held.allocations >= start.allocations + 2);
        drop((buffer, image, sampler, queries, ring));
        let dropped = ctx.live_objects();
        assert_eq!(
            dropped.pending_destruction, 7,
            "dropped objects wait for the GPU"
        );
        ctx.wait_idle().unwrap();
        let end = ctx.live_objects();
        assert_eq!(end.pending_destruction, 0);
        // gpu-allocator keeps the memory block it made for reuse; everything else is gone.
        assert_eq!(
            (end.total(), end.allocations),
            (start.total(), start.allocations)
        );
        for kind in ObjectKind::ALL {
            assert_eq!(end.count(kind), start.count(kind), "{kind:?}");
        }
    });
}

#[test]
fn a_deliberate_misuse_is_counted_as_a_validation_error() {
    let ctx = context();
    let counters = ctx.validation();
    // No TRANSFER_DST usage: clearing it is invalid (VUID-vkCmdClearColorImage-image-00002).
    let image = Image::new(
        ctx_ref(&ctx),
        &ImageDesc::d2(
            "misused",
            vk::Format::R8G8B8A8_UNORM,
            4,
            4,
            vk::ImageUsageFlags::TRANSFER_SRC,
        ),
    )
    .unwrap();
    clear_colour(&ctx, &image, vk::ClearColorValue { float32: [1.0; 4] });
    drop(image);
    drop(ctx);
    assert!(
        counters.errors() >= 1,
        "the validation layer did not notice the misuse"
    );
    assert!(
        counters
            .messages()
            .iter()
            .any(|m| m.contains("TRANSFER_DST")),
        "{:?}",
        counters.messages()
    );
}

fn ctx_ref(ctx: &Context) -> &Context {
    ctx
}

#[test]
fn device_selection_by_name_picks_llvmpipe_and_unknown_names_are_typed_errors() {
    let _ = tracing_subscriber::fmt().with_test_writer().try_init();
    let ctx = Context::new(ContextDesc {
        device: DeviceSelector::parse("llvmpipe"),
        ..ContextDesc::for_tests()
    })
    .unwrap();
    assert!(
        ctx.adapter().name.contains("llvmpipe"),
        "{}",
        ctx.adapter().name
    );
    assert_eq!(ctx.adapter().driver_name, "llvmpipe");
    assert!(
        ctx.adapter().driver_info.contains("Mesa"),
        "{}",
        ctx.adapter().driver_info
    );
    assert!(ctx.ownership().instance && ctx.ownership().device);
    let counters = ctx.validation();
    drop(ctx);
    counters.assert_clean();

    let err = Context::new(ContextDesc {
        device: DeviceSelector::parse("no-such-gpu-42"),
        ..ContextDesc::for_tests()
    })
    .unwrap_err();
    assert!(matches!(err, DeviceError::NoMatchingDevice { .. }), "{err}");
    assert!(
        err.to_string().contains("llvmpipe"),
        "the error lists the devices there are: {err}"
    );
}

#[test]
fn adapters_are_listed_without_creating_a_device() {
    let adapters = ashlight_device::enumerate_adapters().unwrap();
    assert!(!adapters.is_empty());
    let chosen = ashlight_device::choose(&adapters, &DeviceSelector::Best).unwrap();
    assert!(chosen.missing.is_empty());
    assert!(chosen.api_version >= vk::API_VERSION_1_3);
}

#[test]
fn requested_extensions_and_the_optional_ones_the_device_has_are_enabled() {
    let err = Context::new(ContextDesc {
        instance_extensions: vec![c"VK_KHR_no_such_extension"],
        ..ContextDesc::for_tests()
    })
    .unwrap_err();
    assert!(
        matches!(&err, DeviceError::ExtensionMissing { name } if name == "VK_KHR_no_such_extension"),
        "{err}"
    );
    assert!(!ashlight_device::testing::context().capabilities().swapchain);
    // lavapipe has VK_EXT_shader_stencil_export, an optional extension a context of its own
    // enables.
    assert!(
        ashlight_device::testing::context()
            .capabilities()
            .stencil_export
    );
    let ctx = Context::new(ContextDesc {
        instance_extensions: vec![c"VK_KHR_surface"],
        swapchain: true,
        ..ContextDesc::for_tests()
    })
    .unwrap();
    assert!(ctx.capabilities().swapchain);
    let counters = ctx.validation();
    drop(ctx);
    counters.assert_clean();
}
