//! ashlight into a window (feature `window`): a winit window on an X display, ashlight-device's
//! swapchain, and the unlit teapot rendered into every acquired image with
//! `Renderer::record_into` — 60 frames, then 50 more and 500 that must add no Vulkan object
//! and at most 2 MiB of resident memory, then 10 resizes (the swapchain recreated exactly once
//! each, ashlight rendering at each new size). Every frame the presented image is also copied
//! to a buffer and its centre and corner checked (the teapot's and the background's colour).
//! The validation layer (synchronization validation on) must report nothing, leaks included.
//!
//! It needs an X server: `xvfb-run -a cargo test -p ashlight --features window --test window`.
//! Without `DISPLAY` it fails. `harness = false`: one winit event loop per process.

#[path = "../../device/tests/support/test_window.rs"]
mod test_window;

#[path = "support/steady.rs"]
mod steady;

use ashlight::device::{
    vk, Access, Buffer, BufferDesc, Context, ContextDesc, Frame, MemoryLocation, Surface,
    Swapchain, SwapchainDesc,
};
use ashlight::{HostTarget, RenderOptions, Renderer, Tonemap};
use std::time::Duration;
use test_window::{Resizes, TestWindow};

const FRAMES: u64 = 60;
const RESIZES: u32 = 10;
const FRAMES_PER_RESIZE: u64 = 2;

fn srgb8(linear: f32) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let e = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (e * 255.0).round() as u8
}

/// A texel of the B8G8R8A8 swapchain image as RGBA.
fn rgba(bgra: &[u8]) -> [u8; 4] {
    [bgra[2], bgra[1], bgra[0], bgra[3]]
}

fn close(a: [u8; 4], b: [u8; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 1)
}

const COLOUR: vk::ImageSubresourceRange = vk::ImageSubresourceRange {
    aspect_mask: vk::ImageAspectFlags::COLOR,
    base_mip_level: 0,
    level_count: 1,
    base_array_layer: 0,
    layer_count: 1,
};

fn image_barrier(
    image: vk::Image,
    layouts: (vk::ImageLayout, vk::ImageLayout),
    src: (vk::PipelineStageFlags2, vk::AccessFlags2),
    dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(src.0)
        .src_access_mask(src.1)
        .dst_stage_mask(dst.0)
        .dst_access_mask(dst.1)
        .old_layout(layouts.0)
        .new_layout(layouts.1)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(COLOUR)
}

/// Records ashlight's rendering of the frame, a copy of the result into `readback` and the
/// transition to present.
fn record(
    ctx: &Context,
    renderer: &mut Renderer,
    scene: &ashlight::RenderScene,
    frame: &Frame,
    readback: &Buffer,
) -> ashlight::FrameToken {
    // The acquired image's transition, chained to the acquire wait (ALL_COMMANDS).
    let to_transfer = image_barrier(
        frame.image,
        (
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        ),
        (
            vk::PipelineStageFlags2::ALL_COMMANDS,
            vk::AccessFlags2::NONE,
        ),
        (
            vk::PipelineStageFlags2::ALL_TRANSFER,
            vk::AccessFlags2::TRANSFER_WRITE,
        ),
    );
    ctx.cmd_barriers(frame.cmd, &[to_transfer], &[]);
    let target = HostTarget {
        image: frame.image,
        view: frame.view,
        format: frame.format,
        extent: frame.extent,
        before: Access::TransferWrite,
        after: Access::TransferRead,
        queue_family: ctx.graphics_queue().family,
    };
    let options = RenderOptions {
        tonemap: Tonemap::None,
        ..RenderOptions::default()
    };
    // SAFETY: the frame's command buffer is recording; the image is the acquired one, in
    // TRANSFER_DST_OPTIMAL; `Swapchain::present` submits it once to the context's queue, and
    // the token is given back after the frame's fence.
    let token = unsafe { renderer.record_into(frame.cmd, scene, &options, &target) }.unwrap();
    let region = ashlight_device::color_copy_region(frame.extent.width, frame.extent.height);
    // SAFETY: ashlight left the image in TRANSFER_SRC_OPTIMAL with its writes visible to
    // transfer reads; the buffer is large enough and unused by other commands.
    unsafe {
        ctx.device().cmd_copy_image_to_buffer(
            frame.cmd,
            frame.image,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            readback.raw(),
            &[region],
        )
    };
    let to_present = image_barrier(
        frame.image,
        (
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            vk::ImageLayout::PRESENT_SRC_KHR,
        ),
        (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::NONE),
        (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
    );
    let to_host = vk::BufferMemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::COPY)
        .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::HOST)
        .dst_access_mask(vk::AccessFlags2::HOST_READ)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(readback.raw())
        .size(vk::WHOLE_SIZE);
    ctx.cmd_barriers(frame.cmd, &[to_present], &[to_host]);
    token
}

/// Checks the presented frame: the teapot in the centre, the background in a corner.
fn check(texels: &[u8], extent: vk::Extent2D, frame: u64) {
    let bg = RenderOptions::default().background;
    let background = [srgb8(bg[0]), srgb8(bg[1]), srgb8(bg[2]), 255];
    // The scene's unlit colour (builtin.rs: ρ = (0.8, 0.35, 0.15), emitted).
    let teapot = [srgb8(0.8), srgb8(0.35), srgb8(0.15), 255];
    let (w, h) = (extent.width as usize, extent.height as usize);
    let at = |x: usize, y: usize| rgba(&texels[(y * w + x) * 4..][..4]);
    assert!(
        close(at(w / 2, h / 2), teapot),
        "frame {frame} at {w}x{h}: the centre is {:?}, expected the teapot's {teapot:?}",
        at(w / 2, h / 2)
    );
    assert!(
        close(at(0, 0), background),
        "frame {frame} at {w}x{h}: the corner is {:?}, expected the background {background:?}",
        at(0, 0)
    );
}

fn run() {
    let mut window = TestWindow::open(
        "ashlight window test",
        160,
        120,
        "xvfb-run -a cargo test -p ashlight --features window --test window",
    );
    let (display, handle) = window.handles();
    let (width, height) = window.inner_size();
    let ctx = Context::new(ContextDesc {
        validation: true,
        ..ContextDesc::for_window(display).unwrap()
    })
    .unwrap_or_else(|e| panic!("the window test needs Vulkan 1.3 with validation: {e}"));
    let counters = ctx.validation();
    let mut renderer = Renderer::with_context(ctx.clone()).unwrap();
    let scene = ashlight::builtin::load("teapot-unlit").unwrap();
    // SAFETY: the window outlives the surface (the swapchain owning it is dropped first).
    let surface = unsafe { Surface::new(&ctx, display, handle) }.unwrap();
    let mut desc = SwapchainDesc::new(width, height);
    desc.usage |= vk::ImageUsageFlags::TRANSFER_SRC;
    let mut swapchain = Swapchain::new(&ctx, surface, desc).unwrap();
    let mut readback: Option<Buffer> = None;
    let mut checked = 0u64;

    let mut frame = |window: &mut TestWindow, swapchain: &mut Swapchain| {
        if let Some((width, height)) = window.pump() {
            swapchain.resize(width, height);
        }
        let Some(frame) = swapchain.acquire().expect("acquire") else {
            return;
        };
        let extent = frame.extent;
        let size = u64::from(extent.width * extent.height * 4);
        if readback.as_ref().is_none_or(|b| b.size() != size) {
            let desc = BufferDesc {
                name: "window test readback",
                size,
                usage: vk::BufferUsageFlags::TRANSFER_DST,
                location: MemoryLocation::GpuToCpu,
            };
            readback = Some(Buffer::new(&ctx, &desc).unwrap());
        }
        let buffer = readback.as_ref().unwrap();
        let token = record(&ctx, &mut renderer, &scene, &frame, buffer);
        let fence = frame.fence;
        swapchain.present(frame).expect("present");
        swapchain.wait_for(fence).unwrap();
        renderer.frame_finished(token).unwrap();
        check(buffer.mapped().unwrap(), extent, swapchain.presented());
        checked += 1;
    };

    while swapchain.presented() < FRAMES {
        frame(&mut window, &mut swapchain);
    }
    // The window loop holds steady: after a warm-up, 500 more frames add no Vulkan object
    // (the swapchain's included) and at most 2 MiB of resident memory.
    steady::assert_steady("the window loop", &ctx, |_| {
        frame(&mut window, &mut swapchain)
    });
    let recreations_before = swapchain.recreations();
    let plan = Resizes {
        count: RESIZES,
        size: |i: u32| (160 + 16 * i, 120 + 8 * i),
        frames_each: FRAMES_PER_RESIZE,
        timeout: Duration::from_secs(30),
    };
    window.resize_repeatedly(&mut swapchain, plan, &mut frame);
    let recreations = swapchain.recreations() - recreations_before;
    let presented = swapchain.presented();
    drop(swapchain);
    drop(readback);
    drop(renderer);
    window.close();
    drop(ctx);
    println!(
        "ashlight rendered and presented {presented} frames ({checked} checked), {RESIZES} \
         resizes, {recreations} swapchain recreations; validation: {} errors, {} warnings",
        counters.errors(),
        counters.warnings()
    );
    counters.assert_clean();
    assert_eq!(
        recreations, RESIZES,
        "the swapchain is recreated once per resize"
    );
    assert_eq!(checked, presented);
}

fn main() {
    let _ = tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .try_init();
    run();
    println!("test ashlight_renders_into_a_resized_window ... ok");
}
