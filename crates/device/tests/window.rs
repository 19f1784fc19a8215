//! The windowed test (feature `window`): opens a winit window on an X display, presents 60
//! cleared frames through [`Swapchain`], resizes the window 10 times (the swapchain must be
//! recreated exactly once per resize, at the new size), closes the window, and asserts that
//! the validation layer (synchronization validation on) reported nothing, leaks included.
//!
//! It needs an X server: CI runs it as
//! `xvfb-run -a cargo test -p ashlight-device --features window --test window`.
//! Without `DISPLAY` it fails — it never skips. `harness = false`: winit allows one event loop
//! per process, so this is a plain `main`.

#[path = "support/test_window.rs"]
mod test_window;

use ashlight_device::{vk, Context, ContextDesc, Frame, Surface, Swapchain, SwapchainDesc};
use std::time::Duration;
use test_window::{Resizes, TestWindow};

const FRAMES: u64 = 60;
const RESIZES: u32 = 10;
const FRAMES_PER_RESIZE: u64 = 3;

/// Records a clear of the frame's image to `colour`, leaving it ready to present.
fn record_clear(device: &ashlight_device::ash::Device, frame: &Frame, colour: [f32; 4]) {
    let range = vk::ImageSubresourceRange {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    };
    let barrier = |old, new, src: (_, _), dst: (_, _)| {
        vk::ImageMemoryBarrier2::default()
            .src_stage_mask(src.0)
            .src_access_mask(src.1)
            .dst_stage_mask(dst.0)
            .dst_access_mask(dst.1)
            .old_layout(old)
            .new_layout(new)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(frame.image)
            .subresource_range(range)
    };
    let clear = (
        vk::PipelineStageFlags2::CLEAR,
        vk::AccessFlags2::TRANSFER_WRITE,
    );
    // The acquire semaphore is waited on at ALL_COMMANDS: the first barrier chains to it.
    let to_clear = [barrier(
        vk::ImageLayout::UNDEFINED,
        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        (
            vk::PipelineStageFlags2::ALL_COMMANDS,
            vk::AccessFlags2::NONE,
        ),
        clear,
    )];
    let to_present = [barrier(
        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        vk::ImageLayout::PRESENT_SRC_KHR,
        clear,
        (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
    )];
    // SAFETY: the frame's command buffer is recording; its image is the acquired one.
    unsafe {
        device.cmd_pipeline_barrier2(
            frame.cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_clear),
        );
        device.cmd_clear_color_image(
            frame.cmd,
            frame.image,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            &vk::ClearColorValue { float32: colour },
            &[range],
        );
        device.cmd_pipeline_barrier2(
            frame.cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_present),
        );
    }
}

/// Handles pending events (a resize goes to the swapchain) and draws one frame.
fn frame(window: &mut TestWindow, ctx: &Context, swapchain: &mut Swapchain) -> bool {
    if let Some((width, height)) = window.pump() {
        swapchain.resize(width, height);
    }
    let Some(frame) = swapchain.acquire().expect("acquire") else {
        return false;
    };
    let t = (swapchain.presented() % 60) as f32 / 60.0;
    record_clear(ctx.device(), &frame, [t, 0.3, 1.0 - t, 1.0]);
    swapchain.present(frame).expect("present");
    true
}

fn run() {
    let mut window = TestWindow::open(
        "ashlight window test",
        320,
        240,
        "xvfb-run -a cargo test -p ashlight-device --features window --test window",
    );
    let (display, handle) = window.handles();
    let (width, height) = window.inner_size();

    let desc = ContextDesc {
        validation: true,
        ..ContextDesc::for_window(display).unwrap()
    };
    let ctx = Context::new(desc).unwrap_or_else(|e| {
        panic!("the window test needs a Vulkan 1.3 device with validation and a surface: {e}")
    });
    assert!(ctx.capabilities().swapchain);
    let counters = ctx.validation();
    // SAFETY: the window outlives the surface: the swapchain (which owns the surface) is
    // dropped before the window is closed.
    let surface = unsafe { Surface::new(&ctx, display, handle) }.unwrap();
    let mut swapchain = Swapchain::new(&ctx, surface, SwapchainDesc::new(width, height)).unwrap();
    println!(
        "swapchain: {:?} {:?} {}x{}, {} images",
        swapchain.format(),
        swapchain.present_mode(),
        swapchain.extent().width,
        swapchain.extent().height,
        swapchain.image_count()
    );
    assert!(
        matches!(
            swapchain.format(),
            vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB
        ),
        "an sRGB format is chosen where offered: {:?}",
        swapchain.format()
    );
    assert_eq!(swapchain.present_mode(), vk::PresentModeKHR::FIFO);

    while swapchain.presented() < FRAMES {
        frame(&mut window, &ctx, &mut swapchain);
    }
    let recreations_before = swapchain.recreations();

    let plan = Resizes {
        count: RESIZES,
        size: |i: u32| (320 + 24 * i, 240 + 16 * i),
        frames_each: FRAMES_PER_RESIZE,
        timeout: Duration::from_secs(20),
    };
    window.resize_repeatedly(&mut swapchain, plan, |w, s| {
        frame(w, &ctx, s);
    });
    let recreations = swapchain.recreations() - recreations_before;
    let presented = swapchain.presented();
    drop(swapchain);
    window.close();
    drop(ctx);
    println!(
        "presented {presented} frames, {RESIZES} resizes, {recreations} swapchain recreations; \
         validation: {} errors, {} warnings",
        counters.errors(),
        counters.warnings()
    );
    counters.assert_clean();
    assert_eq!(
        recreations, RESIZES,
        "the swapchain is recreated once per resize"
    );
}

fn main() {
    let _ = tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .try_init();
    // `cargo test` passes harness options (`--nocapture`, filters): there is one test.
    run();
    println!("test window_presents_resizes_and_closes_cleanly ... ok");
}
