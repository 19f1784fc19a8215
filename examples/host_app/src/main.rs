//! `host_app`: a Vulkan application that embeds ashlight — the example to copy.
//!
//! The host owns everything Vulkan: it opens a winit window, creates its own instance,
//! surface, device (with what `Context::requirements()` lists, plus `VK_KHR_swapchain`),
//! swapchain, command buffer, fence and semaphores ([`host`], [`swapchain`]). It hands its
//! handles to ashlight with `Renderer::from_external` and, every frame, lets ashlight record
//! the scene into the host's command buffer, writing the acquired swapchain image
//! (`Renderer::record_into`, synchronisation mode (a)); the host submits and presents, and
//! gives the frame back with `Renderer::frame_finished` once its fence says it finished.
//!
//! ```text
//! host_app [SCENE] [--frames N [--resizes R]]
//! ```
//! SCENE is a built-in scene name (default `teapot-gouraud-specular`) or a `.gltf`/`.glb`
//! file. `--frames N` exits after N frames with status 0 — or 1 when anything failed or the
//! validation layer (on in debug builds; `ASHLIGHT_VALIDATION=0|1`) reported a message.
//! `--resizes R` also resizes the window R times along the way (each resize waits until the
//! swapchain has the new size) and fails unless the swapchain was recreated for each.

mod error;
mod host;
mod swapchain;

use ash::vk;
use ashlight::device::Access;
use ashlight::{CameraOptions, FrameToken, HostTarget, RenderOptions, RenderScene, Renderer};
use clap::Parser;
use error::{HostError, Result, VkExt};
use host::Host;
use std::sync::atomic::Ordering;
use swapchain::HostSwapchain;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::window::{Window, WindowId};

/// A host application embedding ashlight.
#[derive(Parser, Debug, Clone)]
struct Args {
    /// A built-in scene or a glTF file.
    #[arg(default_value = ashlight::builtin::DEFAULT)]
    scene: String,
    /// Exit after this many frames (automated mode).
    #[arg(long)]
    frames: Option<u64>,
    /// With --frames: resize the window this many times along the way.
    #[arg(long, default_value_t = 0, requires = "frames")]
    resizes: u32,
    /// The window's initial width.
    #[arg(long, default_value_t = 480)]
    width: u32,
    /// The window's initial height.
    #[arg(long, default_value_t = 360)]
    height: u32,
}

fn load(scene: &str) -> Result<RenderScene> {
    let path = std::path::Path::new(scene);
    let is_gltf = matches!(
        path.extension().and_then(|e| e.to_str()),
        Some("gltf" | "glb")
    );
    Ok(if is_gltf {
        ashlight::load_scene(path)?
    } else {
        ashlight::builtin::load(scene)?
    })
}

/// Everything that exists while the window is open. Dropping it waits for the device,
/// drops ashlight's renderer, then destroys the host's objects (the window goes last).
struct State {
    renderer: Option<Renderer>,
    /// The frame ashlight recorded last, until its fence is waited on.
    token: Option<FrameToken>,
    scene: RenderScene,
    swapchain: HostSwapchain,
    host: Host,
    window: Window,
    needs_recreate: bool,
    frames: u64,
    recreations: u32,
}

impl State {
    fn new(event_loop: &ActiveEventLoop, args: &Args) -> Result<Self> {
        let attributes = Window::default_attributes()
            .with_title(format!("ashlight host_app — {}", args.scene))
            .with_inner_size(PhysicalSize::new(args.width, args.height));
        let window = event_loop
            .create_window(attributes)
            .map_err(|e| HostError::Setup(format!("creating the window failed: {e}")))?;
        let handle_error = |e| HostError::Setup(format!("the window has no handle: {e}"));
        let display = window.display_handle().map_err(handle_error)?.as_raw();
        let raw_window = window.window_handle().map_err(handle_error)?.as_raw();
        let validation = ashlight::device::validation_from_env();
        // SAFETY: the window outlives the host (it is dropped after it, see `Drop`).
        let host = unsafe { Host::new(display, raw_window, validation) }?;
        let size = window.inner_size();
        let swapchain = HostSwapchain::new(
            &host,
            vk::Extent2D {
                width: size.width,
                height: size.height,
            },
            None,
        )?;
        // SAFETY: the host's handles are live and outlive the renderer (dropped first).
        let renderer = unsafe { Renderer::from_external(host.external()) }?;
        Ok(Self {
            renderer: Some(renderer),
            token: None,
            scene: load(&args.scene)?,
            swapchain,
            host,
            window,
            needs_recreate: false,
            frames: 0,
            recreations: 0,
        })
    }

    fn renderer(&mut self) -> &mut Renderer {
        self.renderer
            .as_mut()
            .expect("the renderer lives as long as the state")
    }

    /// Waits for the previous frame and gives it back to ashlight.
    fn finish_previous_frame(&mut self) -> Result<()> {
        // SAFETY: the host's own fence.
        unsafe {
            self.host
                .device
                .wait_for_fences(&[self.host.frame_done], true, u64::MAX)
        }
        .vk("vkWaitForFences")?;
        if let Some(token) = self.token.take() {
            self.renderer().frame_finished(token)?;
        }
        Ok(())
    }

    fn wait_idle(&self) -> Result<()> {
        let renderer = self.renderer.as_ref().expect("renderer");
        let _queue = renderer.context().lock_queue();
        // SAFETY: the queue is shared with ashlight only, and its lock is held.
        unsafe { self.host.device.device_wait_idle() }.vk("vkDeviceWaitIdle")
    }

    fn recreate_swapchain(&mut self) -> Result<()> {
        self.wait_idle()?;
        let size = self.window.inner_size();
        let wanted = vk::Extent2D {
            width: size.width,
            height: size.height,
        };
        let new = HostSwapchain::new(&self.host, wanted, Some(&mut self.swapchain))?;
        self.swapchain = new;
        self.needs_recreate = false;
        self.recreations += 1;
        Ok(())
    }

    /// One frame: acquire, let ashlight record into the host's command buffer, submit,
    /// present.
    fn draw(&mut self) -> Result<()> {
        self.finish_previous_frame()?;
        let size = self.window.inner_size();
        if size.width == 0 || size.height == 0 {
            return Ok(()); // minimised
        }
        if self.needs_recreate {
            self.recreate_swapchain()?;
        }
        let Some(index) = self.acquire_image()? else {
            return Ok(());
        };
        let image = self.swapchain.images[index as usize];
        self.begin_commands(image)?;
        self.record_scene(image)?;
        self.submit_and_present(index)?;
        self.frames += 1;
        Ok(())
    }

    /// Acquires the next swapchain image and returns its index, or `None` when the swapchain
    /// is out of date (then it is recreated before the next frame).
    fn acquire_image(&mut self) -> Result<Option<u32>> {
        // SAFETY: the acquire semaphore has no pending operation: the submission that waited
        // on it has finished (its fence was waited on above).
        match unsafe {
            self.swapchain.fns.acquire_next_image(
                self.swapchain.raw,
                u64::MAX,
                self.host.acquired,
                vk::Fence::null(),
            )
        } {
            Ok((index, suboptimal)) => {
                self.needs_recreate |= suboptimal;
                Ok(Some(index))
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.needs_recreate = true;
                Ok(None)
            }
            Err(e) => Err(e).vk("vkAcquireNextImageKHR"),
        }
    }

    /// Resets and begins the host's command buffer and records the host's transition of the
    /// acquired `image` into `TRANSFER_DST_OPTIMAL`.
    fn begin_commands(&self, image: vk::Image) -> Result<()> {
        let (device, cmd) = (&self.host.device, self.host.cmd);
        let range = vk::ImageSubresourceRange {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            base_mip_level: 0,
            level_count: 1,
            base_array_layer: 0,
            layer_count: 1,
        };
        // The host's transition of the fresh image, chained to the acquire semaphore's wait
        // (at ALL_COMMANDS); ashlight continues from `TransferWrite`.
        let to_transfer = [vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
            .dst_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
            .dst_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .old_layout(vk::ImageLayout::UNDEFINED)
            .new_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(image)
            .subresource_range(range)];
        // SAFETY: the command buffer's last submission finished (fence above).
        unsafe {
            device
                .reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            device
                .begin_command_buffer(
                    cmd,
                    &vk::CommandBufferBeginInfo::default()
                        .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
                )
                .vk("vkBeginCommandBuffer")?;
            device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().image_memory_barriers(&to_transfer),
            );
        }
        Ok(())
    }

    /// Lets ashlight record the scene (its camera turning with the frame count) into the
    /// host's command buffer, writing `image`, and keeps the frame's token.
    fn record_scene(&mut self, image: vk::Image) -> Result<()> {
        let cmd = self.host.cmd;
        let target = HostTarget {
            image,
            view: vk::ImageView::null(),
            format: self.swapchain.format,
            extent: self.swapchain.extent,
            before: Access::TransferWrite,
            after: Access::Present,
            queue_family: self.host.queue_family,
        };
        let options = RenderOptions {
            camera: CameraOptions {
                azimuth_deg: Some((self.frames as f32 * 3.0) % 360.0),
                ..CameraOptions::default()
            },
            ..RenderOptions::default()
        };
        let renderer = self.renderer.as_mut().expect("renderer");
        // SAFETY: `cmd` is the host's, recording, outside any rendering; the image is the
        // acquired swapchain image in TRANSFER_DST_OPTIMAL; the host submits `cmd` once, to
        // the shared queue under ashlight's queue lock, and gives the token back only after
        // waiting on the submission's fence (`finish_previous_frame`).
        let token = unsafe { renderer.record_into(cmd, &self.scene, &options, &target) }?;
        self.token = Some(token);
        Ok(())
    }

    /// Ends the command buffer, submits it (after the acquire, signalling the image's
    /// render-finished semaphore and the frame's fence) and presents swapchain image `index`.
    fn submit_and_present(&mut self, index: u32) -> Result<()> {
        let (device, cmd) = (&self.host.device, self.host.cmd);
        let renderer = self.renderer.as_ref().expect("renderer");
        let render_finished = self.swapchain.render_finished[index as usize];
        let waits = [vk::SemaphoreSubmitInfo::default()
            .semaphore(self.host.acquired)
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let signals = [vk::SemaphoreSubmitInfo::default()
            .semaphore(render_finished)
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
        let submit = vk::SubmitInfo2::default()
            .wait_semaphore_infos(&waits)
            .command_buffer_infos(&cmds)
            .signal_semaphore_infos(&signals);
        let swapchains = [self.swapchain.raw];
        let indices = [index];
        let present_waits = [render_finished];
        let present = vk::PresentInfoKHR::default()
            .wait_semaphores(&present_waits)
            .swapchains(&swapchains)
            .image_indices(&indices);
        let presented = {
            let _queue = renderer.context().lock_queue();
            // SAFETY: the command buffer is complete; the fence is unused (waited on above);
            // the queue is locked against ashlight's own submissions.
            unsafe {
                device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
                device
                    .reset_fences(&[self.host.frame_done])
                    .vk("vkResetFences")?;
                device
                    .queue_submit2(self.host.queue, &[submit], self.host.frame_done)
                    .vk("vkQueueSubmit2")?;
                self.swapchain.fns.queue_present(self.host.queue, &present)
            }
        };
        match presented {
            Ok(suboptimal) => self.needs_recreate |= suboptimal,
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.needs_recreate = true,
            Err(e) => return Err(e).vk("vkQueuePresentKHR"),
        }
        Ok(())
    }
}

impl Drop for State {
    fn drop(&mut self) {
        if let Err(e) = self.finish_previous_frame().and_then(|()| self.wait_idle()) {
            eprintln!("host_app: {e}");
        }
        // ashlight goes first: it destroys its own objects and none of the host's.
        self.renderer = None;
        // SAFETY: the device is idle and ashlight is gone.
        unsafe {
            let _ = self.host.device.device_wait_idle();
            self.swapchain.destroy(&self.host.device);
            self.host.destroy();
        }
    }
}

/// The winit application: the state once resumed, and the first error.
struct App {
    args: Args,
    state: Option<State>,
    error: Option<HostError>,
    frames: u64,
    recreations: u32,
    /// Resizes requested so far (automated mode), and the size asked for last.
    resizes: u32,
    requested: Option<vk::Extent2D>,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: HostError) {
        self.error.get_or_insert(e);
        event_loop.exit();
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_none() {
            match State::new(event_loop, &self.args) {
                Ok(state) => self.state = Some(state),
                Err(e) => self.fail(event_loop, e),
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(state) = self.state.as_mut() else {
            return;
        };
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                // Already matched when an out-of-date swapchain was recreated first.
                state.needs_recreate |= (size.width, size.height)
                    != (state.swapchain.extent.width, state.swapchain.extent.height);
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = state.draw() {
                    return self.fail(event_loop, e);
                }
                self.frames = state.frames;
                self.recreations = state.recreations;
                let Some(n) = self.args.frames else {
                    return;
                };
                // Automated mode: the next resize once the last one reached the swapchain.
                let landed = self.requested.is_none_or(|r| r == state.swapchain.extent);
                let due = u64::from(self.resizes + 1) * n / u64::from(self.args.resizes + 1);
                if landed && self.resizes < self.args.resizes && state.frames >= due {
                    self.resizes += 1;
                    let size = PhysicalSize::new(
                        self.args.width + 16 * self.resizes,
                        self.args.height + 12 * self.resizes,
                    );
                    self.requested = Some(vk::Extent2D {
                        width: size.width,
                        height: size.height,
                    });
                    let _ = state.window.request_inner_size(size);
                }
                if state.frames >= n && self.resizes == self.args.resizes && landed {
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn exiting(&mut self, _: &ActiveEventLoop) {
        // Vulkan objects go while the window system connection is certainly alive.
        self.state = None;
    }

    fn about_to_wait(&mut self, _: &ActiveEventLoop) {
        if let Some(state) = &self.state {
            state.window.request_redraw();
        }
    }
}

fn main() {
    // Colour only on a terminal, and never with NO_COLOR.
    let colour = std::io::IsTerminal::is_terminal(&std::io::stderr())
        && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    let _ = tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .with_ansi(colour)
        .try_init();
    let args = Args::parse();
    let event_loop = match EventLoop::new() {
        Ok(l) => l,
        Err(e) => {
            eprintln!("host_app: no window system (is DISPLAY set?): {e}");
            std::process::exit(1);
        }
    };
    let mut app = App {
        args,
        state: None,
        error: None,
        frames: 0,
        recreations: 0,
        resizes: 0,
        requested: None,
    };
    if let Err(e) = event_loop.run_app(&mut app) {
        app.error
            .get_or_insert(HostError::Setup(format!("event loop: {e}")));
    }
    app.state = None;
    let messages = host::VALIDATION_MESSAGES.load(Ordering::SeqCst);
    println!(
        "host_app: presented {} frames, {} resizes, {} swapchain recreations; {messages} \
         validation message(s)",
        app.frames, app.resizes, app.recreations
    );
    if app.recreations < app.args.resizes {
        app.error.get_or_insert(HostError::Setup(format!(
            "{} resizes but only {} swapchain recreations",
            app.args.resizes, app.recreations
        )));
    }
    if let Some(e) = app.error {
        eprintln!("host_app: {e}");
        std::process::exit(1);
    }
    if messages > 0 {
        eprintln!("host_app: the validation layer reported {messages} message(s)");
        std::process::exit(1);
    }
}
