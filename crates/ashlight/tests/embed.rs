//! Embedding on lavapipe, as a host application does it: the test creates its own instance
//! (validation layer, synchronization validation, its own messenger) and device with what
//! `Context::requirements()` lists, hands them to ashlight, renders the unlit teapot into its
//! own images in both synchronisation modes, reads the pixels back with its own code, drops
//! the renderer, keeps using its device, and finally destroys device and instance with its
//! messenger alive: it must have received no message at all (leaked objects included).

use ashlight::device::{vk, Access, Requirements};
use ashlight::{Error, HostTarget, RenderOptions, RenderScene, Renderer, Tonemap};
use ashlight_testkit::test_host::{HostImage, TestHost};

const SIZE: vk::Extent2D = vk::Extent2D {
    width: 64,
    height: 64,
};

fn srgb8(linear: f32) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let e = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (e * 255.0).round() as u8
}

fn close(a: [u8; 4], b: [u8; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 1)
}

fn options() -> RenderOptions {
    RenderOptions {
        width: SIZE.width,
        height: SIZE.height,
        tonemap: Tonemap::None,
        ..RenderOptions::default()
    }
}

/// Checks a 64×64 render of the unlit teapot: corners are the background's sRGB encoding,
/// the centre and a good share of the pixels the unlit colour's, and nothing else appears.
fn check_teapot(texels: &[[u8; 4]], what: &str) {
    let opts = options();
    let bg = opts.background;
    let background = [srgb8(bg[0]), srgb8(bg[1]), srgb8(bg[2]), 255];
    // The scene's unlit colour (builtin.rs: ρ = (0.8, 0.35, 0.15), emitted).
    let teapot = [srgb8(0.8), srgb8(0.35), srgb8(0.15), 255];
    let w = SIZE.width as usize;
    let at = |x: usize, y: usize| texels[y * w + x];
    for (x, y) in [(0, 0), (w - 1, 0), (0, w - 1), (w - 1, w - 1)] {
        assert!(
            close(at(x, y), background),
            "{what}: corner ({x}, {y}) is {:?}, expected the background {background:?}",
            at(x, y)
        );
    }
    assert!(
        close(at(w / 2, w / 2), teapot),
        "{what}: the centre is {:?}, expected the teapot's {teapot:?}",
        at(w / 2, w / 2)
    );
    let on_teapot = texels.iter().filter(|t| close(**t, teapot)).count();
    let on_background = texels.iter().filter(|t| close(**t, background)).count();
    assert!(
        on_teapot > texels.len() / 8,
        "{what}: {on_teapot} teapot pixels"
    );
    assert_eq!(
        on_teapot + on_background,
        texels.len(),
        "{what}: unlit rendering without MSAA shows only two colours"
    );
}

fn target(image: &HostImage, host: &TestHost, before: Access, after: Access) -> HostTarget {
    HostTarget {
        image: image.image,
        view: image.view,
        format: image.format,
        extent: image.extent,
        before,
        after,
        queue_family: host.queue_family,
    }
}

fn semaphore(host: &TestHost, timeline: bool) -> vk::Semaphore {
    let mut kind = vk::SemaphoreTypeCreateInfo::default()
        .semaphore_type(vk::SemaphoreType::TIMELINE)
        .initial_value(0);
    let mut info = vk::SemaphoreCreateInfo::default();
    if timeline {
        info = info.push_next(&mut kind);
    }
    // SAFETY: the host's device is live; the semaphore is destroyed by the test.
    unsafe { host.device.create_semaphore(&info, None) }.unwrap()
}

#[test]
fn a_host_renders_into_its_own_images_in_both_modes_and_keeps_its_device() {
    let requirements = Requirements::get();
    let host = TestHost::new(&requirements.renderer_extensions, None)
        .unwrap_or_else(|e| panic!("GPU tests need a Vulkan 1.3 device with validation: {e}"));
    let scene = ashlight::builtin::load("teapot-unlit").unwrap();
    let usage = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC;
    let unorm = host
        .create_image(vk::Format::R8G8B8A8_UNORM, SIZE, usage)
        .unwrap();
    let bgra_srgb = host
        .create_image(vk::Format::B8G8R8A8_SRGB, SIZE, usage)
        .unwrap();

    // SAFETY: the host's handles are live and outlive the renderer (dropped below).
    let mut renderer = unsafe { Renderer::from_external(host.external()) }.unwrap();
    let ashlight_messages = renderer.context().validation();

    let reference = render_the_reference(&mut renderer, &scene);
    record_into_the_hosts_command_buffer(&host, &mut renderer, &scene, &unorm, &reference);
    abandon_a_recorded_frame(&host, &mut renderer, &scene, &unorm, &reference);
    let semaphores =
        submit_into_the_hosts_image(&host, &mut renderer, &scene, &bgra_srgb, &reference);

    // Drop the renderer: ashlight destroys what it made; its messenger saw nothing.
    drop(renderer);
    assert_eq!(
        ashlight_messages.errors() + ashlight_messages.warnings(),
        0,
        "{:?}",
        ashlight_messages.messages()
    );

    clear_and_read_back_without_ashlight(&host, &unorm);

    // SAFETY: the GPU is idle (every submission above was waited for).
    unsafe {
        for semaphore in semaphores {
            host.device.destroy_semaphore(semaphore, None);
        }
    }
    host.destroy_image(unorm);
    host.destroy_image(bgra_srgb);
    // Device and instance destroyed with the host's messenger alive: leaked objects of
    // ashlight's would be reported here.
    let messages = host.destroy();
    assert_eq!(
        messages.errors(),
        0,
        "the host's messenger received:\n{}",
        messages.messages().join("\n")
    );
}

/// Renders the teapot to memory with `Renderer::render` on the host's device and checks it
/// (and that only what was asked for is read back): the reference for both modes.
fn render_the_reference(renderer: &mut Renderer, scene: &RenderScene) -> Vec<[u8; 4]> {
    // What ashlight renders to memory on the same device: the reference for both modes.
    let reference = renderer
        .render(scene, &options(), ashlight::Readback::Ldr8)
        .unwrap();
    // Only what was asked for is read back; an EXR needs the HDR image and says so.
    assert!(reference.hdr.is_none() && reference.ldr16.is_none());
    let exr = std::env::temp_dir().join(format!("ashlight-no-hdr-{}.exr", std::process::id()));
    let refused = reference.write_exr(&exr, false).unwrap_err().to_string();
    assert!(refused.contains("no HDR image"), "{refused}");
    assert!(!exr.exists());
    let reference = reference.ldr8.unwrap();
    check_teapot(&reference, "Renderer::render");
    reference
}

/// Mode (a): ashlight records into the host's command buffer, writing `unorm`, and refuses
/// other renders while that frame is outstanding; the host submits and reads back.
fn record_into_the_hosts_command_buffer(
    host: &TestHost,
    renderer: &mut Renderer,
    scene: &RenderScene,
    unorm: &HostImage,
    reference: &[[u8; 4]],
) {
    // Mode (a): ashlight records into the host's command buffer; the host submits.
    let cmd = host.begin().unwrap();
    let t = target(unorm, host, Access::Nothing, Access::TransferRead);
    // SAFETY: `cmd` is the host's, recording; the image is the host's, unused elsewhere; the
    // host submits `cmd` once and releases the frame after its fence.
    let token = unsafe { renderer.record_into(cmd, scene, &options(), &t) }.unwrap();
    assert_eq!(token.id(), 1);
    // Nothing else renders while the recorded frame is outstanding.
    // SAFETY: as above; the renderer refuses before it submits anything.
    let busy = unsafe { renderer.submit_into(scene, &options(), &t, &[], &[]) };
    assert!(matches!(busy, Err(Error::FrameInFlight)), "{busy:?}");
    assert!(matches!(
        renderer.render(scene, &options(), ashlight::Readback::Ldr8),
        Err(Error::FrameInFlight)
    ));
    host.submit_and_wait(cmd, &[], &[]).unwrap();
    renderer.frame_finished(token).unwrap();
    let texels = host.read_back(unorm).unwrap();
    check_teapot(&texels, "record_into, R8G8B8A8_UNORM");
    assert_eq!(texels, reference, "record_into copies the PNG's bytes");
}

/// Records a frame into `unorm` that the host never submits and abandons it; the next
/// render (with finer shadow maps) still matches the reference.
fn abandon_a_recorded_frame(
    host: &TestHost,
    renderer: &mut Renderer,
    scene: &RenderScene,
    unorm: &HostImage,
    reference: &[[u8; 4]],
) {
    let t = target(unorm, host, Access::Nothing, Access::TransferRead);
    // A frame recorded and never submitted is abandoned: nothing it would have drawn counts
    // as drawn. (New shadow-map images for the finer map size: had they been taken as
    // drawn, the next frame would sample them undrawn, in the wrong layout, and validation
    // would say so.) The host leaves its command buffer unsubmitted; its pool frees it.
    let finer = RenderOptions {
        shadow_map_size: 512,
        ..options()
    };
    let abandoned = host.begin().unwrap();
    // SAFETY: as above; the host never submits `abandoned`.
    let token = unsafe { renderer.record_into(abandoned, scene, &finer, &t) }.unwrap();
    renderer.frame_abandoned(token).unwrap();
    let after = renderer
        .render(scene, &finer, ashlight::Readback::Ldr8)
        .unwrap();
    assert_eq!(
        after.ldr8.unwrap(),
        reference,
        "the frame after an abandoned one"
    );
}

/// Mode (b): ashlight submits into `bgra_srgb`, waiting on the host's binary semaphore
/// (signalled once the host cleared the image) and signalling its timeline semaphore; the
/// host waits and reads back. Returns both semaphores, for the host to destroy.
fn submit_into_the_hosts_image(
    host: &TestHost,
    renderer: &mut Renderer,
    scene: &RenderScene,
    bgra_srgb: &HostImage,
    reference: &[[u8; 4]],
) -> [vk::Semaphore; 2] {
    // Mode (b): ashlight submits, waiting on the host's binary semaphore (signalled after
    // the host cleared the image) and signalling the host's timeline semaphore.
    let cleared = semaphore(host, false);
    let done = semaphore(host, true);
    clear_to_white_and_signal(host, bgra_srgb, cleared);
    let t = target(bgra_srgb, host, Access::TransferWrite, Access::TransferRead);
    let waits = [vk::SemaphoreSubmitInfo::default()
        .semaphore(cleared)
        .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
    let signals = [vk::SemaphoreSubmitInfo::default()
        .semaphore(done)
        .value(1)
        .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
    // SAFETY: the semaphores are the host's; `cleared` has a pending signal; `done` is at 0.
    let value = unsafe { renderer.submit_into(scene, &options(), &t, &waits, &signals) }.unwrap();
    assert!(value > 0);
    let semaphores = [done];
    let values = [1];
    // SAFETY: the host waits on its own timeline semaphore.
    unsafe {
        host.device.wait_semaphores(
            &vk::SemaphoreWaitInfo::default()
                .semaphores(&semaphores)
                .values(&values),
            60_000_000_000,
        )
    }
    .unwrap();
    let texels: Vec<[u8; 4]> = host
        .read_back(bgra_srgb)
        .unwrap()
        .into_iter()
        .map(|[b, g, r, a]| [r, g, b, a])
        .collect();
    check_teapot(&texels, "submit_into, B8G8R8A8_SRGB");
    assert!(
        texels.iter().zip(reference).all(|(a, b)| close(*a, *b)),
        "submit_into into B8G8R8A8_SRGB matches the PNG's bytes within 1/255"
    );
    renderer.wait(value).unwrap();
    [cleared, done]
}

/// The host clears `image` (fresh, in any layout) to white in TRANSFER_DST_OPTIMAL with its
/// own commands, and its submission signals the binary semaphore `cleared`.
fn clear_to_white_and_signal(host: &TestHost, image: &HostImage, cleared: vk::Semaphore) {
    let cmd = host.begin().unwrap();
    host.cmd_clear(
        cmd,
        image.image,
        (
            vk::ImageLayout::UNDEFINED,
            (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
        ),
        [1.0; 4],
    );
    let signal_cleared = [vk::SemaphoreSubmitInfo::default()
        .semaphore(cleared)
        .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
    host.submit_and_wait(cmd, &[], &signal_cleared).unwrap();
}

/// Once the renderer is gone, the host keeps using its device: it clears `unorm` (left in
/// TRANSFER_SRC_OPTIMAL) to blue and reads it back with its own commands.
fn clear_and_read_back_without_ashlight(host: &TestHost, unorm: &HostImage) {
    let last_read = (
        vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        (
            vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_READ,
        ),
    );
    let texels = host
        .clear_and_read(unorm, last_read, [0.0, 0.0, 1.0, 1.0])
        .unwrap();
    assert!(texels.iter().all(|t| *t == [0, 0, 255, 255]));
}

#[test]
fn a_host_device_without_push_descriptors_is_refused_by_the_renderer() {
    let host = TestHost::new(&[], None).unwrap();
    // SAFETY: the host's handles are live and outlive the attempt.
    let err = unsafe { Renderer::from_external(host.external()) }
        .err()
        .expect("the renderer needs VK_KHR_push_descriptor");
    assert!(err.to_string().contains("VK_KHR_push_descriptor"), "{err}");
    let bad = HostTarget {
        image: vk::Image::null(),
        view: vk::ImageView::null(),
        format: vk::Format::R8G8B8A8_UNORM,
        extent: SIZE,
        before: Access::Nothing,
        after: Access::TransferRead,
        queue_family: host.queue_family,
    };
    // A renderer on a proper device refuses a null image with a typed error.
    let proper = TestHost::new(&Requirements::get().renderer_extensions, None).unwrap();
    // SAFETY: the host's handles are live and outlive the renderer.
    let mut renderer = unsafe { Renderer::from_external(proper.external()) }.unwrap();
    let scene = ashlight::builtin::load("teapot-unlit").unwrap();
    let cmd = proper.begin().unwrap();
    let result = unsafe { renderer.record_into(cmd, &scene, &options(), &bad) };
    assert!(matches!(result, Err(Error::InvalidTarget(_))), "{result:?}");
    let wrong_family = HostTarget {
        queue_family: 7,
        ..bad
    };
    let result = unsafe { renderer.submit_into(&scene, &options(), &wrong_family, &[], &[]) };
    assert!(matches!(result, Err(Error::InvalidTarget(_))), "{result:?}");
    drop(renderer);
    proper.submit_and_wait(cmd, &[], &[]).unwrap();
    for h in [host, proper] {
        let messages = h.destroy();
        assert_eq!(messages.errors(), 0, "{}", messages.messages().join("\n"));
    }
}
