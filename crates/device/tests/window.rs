//! The windowed test (feature `window`): opens a winit window on an X display, presents 60
//! cleared frames through [`Swapchain`], resizes the window 10 times (the swapchain must be
//! recreated exactly once per resize, at the new size), closes the window, and asserts that
//! the validation layer (synchronization validation on) reported nothing, leaks included.
//!
//! It needs an X server: CI runs it as
//! `xvfb-run -a cargo test -p ashlight-device --features window --test window`.
//! Without `DISPLAY` it fails — it never skips. `harness = false`: winit allows one event loop
//! per process, so this is a plain `main`.

use ashlight_device::{vk, Context, ContextDesc, Frame, Surface, Swapchain, SwapchainDesc};
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::platform::pump_events::EventLoopExtPumpEvents;
use winit::platform::x11::EventLoopBuilderExtX11;
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::window::{Window, WindowId};

const FRAMES: u64 = 60;
const RESIZES: u32 = 10;
const FRAMES_PER_RESIZE: u64 = 3;

/// The window and what its events said.
#[derive(Default)]
struct App {
    window: Option<Window>,
    resized: Option<PhysicalSize<u32>>,
    error: Option<String>,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let attributes = Window::default_attributes()
            .with_title("ashlight window test")
            .with_inner_size(PhysicalSize::new(320, 240));
        match event_loop.create_window(attributes) {
            Ok(window) => self.window = Some(window),
            Err(e) => self.error = Some(format!("creating the window failed: {e}")),
        }
    }

    fn window_event(&mut self, _: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        if let WindowEvent::Resized(size) = event {
            self.resized = Some(size);
        }
    }
}

/// Handles the events that arrived, without blocking.
fn pump(event_loop: &mut EventLoop<()>, app: &mut App) {
    let _ = event_loop.pump_app_events(Some(Duration::ZERO), app);
}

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
fn frame(
    event_loop: &mut EventLoop<()>,
    app: &mut App,
    ctx: &Context,
    swapchain: &mut Swapchain,
) -> bool {
    pump(event_loop, app);
    if let Some(size) = app.resized.take() {
        swapchain.resize(size.width, size.height);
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
    assert!(
        std::env::var_os("DISPLAY").is_some(),
        "the window test needs an X display and DISPLAY is not set: run it under \
         `xvfb-run -a cargo test -p ashlight-device --features window --test window`"
    );
    let mut event_loop = EventLoop::builder()
        .with_any_thread(true)
        .build()
        .unwrap_or_else(|e| panic!("no winit event loop on DISPLAY: {e}"));
    let mut app = App::default();
    let start = Instant::now();
    while app.window.is_none() && app.error.is_none() {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "no window after 10 s"
        );
        pump(&mut event_loop, &mut app);
        std::thread::sleep(Duration::from_millis(5));
    }
    if let Some(e) = &app.error {
        panic!("{e}");
    }
    let window = app.window.as_ref().unwrap();
    let display = window.display_handle().unwrap().as_raw();
    let handle = window.window_handle().unwrap().as_raw();
    let size = window.inner_size();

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
    // dropped before the window.
    let surface = unsafe { Surface::new(&ctx, display, handle) }.unwrap();
    let mut swapchain =
        Swapchain::new(&ctx, surface, SwapchainDesc::new(size.width, size.height)).unwrap();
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
        frame(&mut event_loop, &mut app, &ctx, &mut swapchain);
    }
    let recreations_before = swapchain.recreations();

    for i in 1..=RESIZES {
        let wanted = PhysicalSize::new(320 + 24 * i, 240 + 16 * i);
        let _ = app.window.as_ref().unwrap().request_inner_size(wanted);
        let target = swapchain.presented() + FRAMES_PER_RESIZE;
        let start = Instant::now();
        let wanted_extent = vk::Extent2D {
            width: wanted.width,
            height: wanted.height,
        };
        while swapchain.presented() < target || swapchain.extent() != wanted_extent {
            assert!(
                start.elapsed() < Duration::from_secs(20),
                "resize {i}: the swapchain is {:?} after 20 s, expected {wanted_extent:?}",
                swapchain.extent()
            );
            frame(&mut event_loop, &mut app, &ctx, &mut swapchain);
        }
    }
    let recreations = swapchain.recreations() - recreations_before;
    let presented = swapchain.presented();
    drop(swapchain);
    app.window = None;
    pump(&mut event_loop, &mut app);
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
