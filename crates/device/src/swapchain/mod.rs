//! Presenting to a window (feature `window`): a [`Surface`] made from a window's raw handles
//! with `ash-window`, and a [`Swapchain`] on it with [`FRAMES_IN_FLIGHT`] frames in flight.
//!
//! A frame goes: [`Swapchain::acquire`] (waits until the frame slot's previous submission
//! finished, acquires an image, begins the slot's command buffer) → record into
//! [`Frame::cmd`], leaving the image in `PRESENT_SRC_KHR` → [`Swapchain::present`] (submits,
//! waiting on the slot's acquire semaphore and signalling the image's render-finished
//! semaphore and the slot's fence, then presents). The swapchain is recreated on
//! [`Swapchain::resize`], `VK_ERROR_OUT_OF_DATE_KHR` and `VK_SUBOPTIMAL_KHR`.
//!
//! The context must have been made with [`ContextDesc::for_window`] (the surface's instance
//! extensions and `VK_KHR_swapchain`).

mod build;
mod choice;
mod surface;

pub use choice::{
    choose_extent, choose_format, choose_image_count, choose_present_mode, SwapchainDesc,
};
pub use surface::{surface_extensions, Surface};

use crate::context::Context;
use crate::deferred::GPU_TIMEOUT;
use crate::error::{DeviceError, Result, VkResultExt};
use crate::live::ObjectKind;
use ash::vk;

/// How many frames the CPU records ahead of the GPU.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// One frame slot's synchronisation and command buffer.
struct FrameSlot {
    /// Signalled by the acquire, waited on by the submission.
    acquired: vk::Semaphore,
    /// Signalled when the slot's submission finished (created signalled).
    in_flight: vk::Fence,
    cmd: vk::CommandBuffer,
}

/// A swapchain image acquired for one frame, with the command buffer to record it into.
#[derive(Debug)]
#[must_use = "every acquired frame must be given to Swapchain::present"]
pub struct Frame {
    /// The frame slot's primary command buffer, begun (one-time submit). Record into it and
    /// leave [`Frame::image`] in `PRESENT_SRC_KHR`. The submission waits for the acquire at
    /// `ALL_COMMANDS`, so the first barrier on the image needs a non-empty source stage.
    pub cmd: vk::CommandBuffer,
    /// The swapchain image (in `UNDEFINED` or `PRESENT_SRC_KHR` layout; contents undefined).
    pub image: vk::Image,
    /// A view of it.
    pub view: vk::ImageView,
    /// The swapchain's format.
    pub format: vk::Format,
    /// The swapchain's extent.
    pub extent: vk::Extent2D,
    /// The image's index in the swapchain.
    pub index: u32,
    /// Signalled when this frame's submission has finished (e.g. to release an ashlight
    /// `FrameToken` after waiting on it with [`Swapchain::wait_for`]).
    pub fence: vk::Fence,
    slot: usize,
}

/// A swapchain on a [`Surface`], with [`FRAMES_IN_FLIGHT`] frame slots. Dropping it waits
/// for the device to be idle and destroys everything it created (and the surface).
pub struct Swapchain {
    ctx: Context,
    loader: ash::khr::swapchain::Device,
    desc: SwapchainDesc,
    raw: vk::SwapchainKHR,
    format: vk::SurfaceFormatKHR,
    present_mode: vk::PresentModeKHR,
    extent: vk::Extent2D,
    images: Vec<vk::Image>,
    views: Vec<vk::ImageView>,
    /// Per image: signalled by the frame's submission, waited on by its present.
    render_finished: Vec<vk::Semaphore>,
    pool: vk::CommandPool,
    slots: Vec<FrameSlot>,
    next_slot: usize,
    needs_recreate: bool,
    recreations: u32,
    presented: u64,
    /// Declared last: destroyed after the swapchain.
    surface: Surface,
}

impl std::fmt::Debug for Swapchain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Swapchain")
            .field("format", &self.format)
            .field("present_mode", &self.present_mode)
            .field("extent", &self.extent)
            .field("images", &self.images.len())
            .field("recreations", &self.recreations)
            .finish_non_exhaustive()
    }
}

impl Swapchain {
    /// Creates the swapchain on `surface` (which it keeps), its image views, a command pool
    /// with one command buffer per frame slot, and the semaphores and fences.
    pub fn new(ctx: &Context, surface: Surface, desc: SwapchainDesc) -> Result<Self> {
        let device = ctx.device();
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.graphics_queue().family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: valid create info; destroyed in `Drop` (on a later failure too, since the
        // struct exists from here on).
        let pool =
            unsafe { device.create_command_pool(&pool_info, None) }.vk("vkCreateCommandPool")?;
        ctx.created(ObjectKind::CommandPool);
        let mut swapchain = Self {
            ctx: ctx.clone(),
            loader: ash::khr::swapchain::Device::new(ctx.instance(), device),
            desc,
            raw: vk::SwapchainKHR::null(),
            format: vk::SurfaceFormatKHR::default(),
            present_mode: vk::PresentModeKHR::FIFO,
            extent: vk::Extent2D::default(),
            images: Vec::new(),
            views: Vec::new(),
            render_finished: Vec::new(),
            pool,
            slots: Vec::new(),
            next_slot: 0,
            needs_recreate: false,
            recreations: 0,
            presented: 0,
            surface,
        };
        for i in 0..FRAMES_IN_FLIGHT {
            let slot = swapchain.create_slot()?;
            ctx.set_name(slot.acquired, &format!("swapchain acquired {i}"));
            ctx.set_name(slot.in_flight, &format!("swapchain frame fence {i}"));
            swapchain.slots.push(slot);
        }
        swapchain.build()?;
        Ok(swapchain)
    }

    /// Asks for a new swapchain of `width × height` before the next frame (when it differs
    /// from the current one). Call it on the window's resize event.
    pub fn resize(&mut self, width: u32, height: u32) {
        let extent = vk::Extent2D { width, height };
        self.desc.extent = extent;
        if extent != self.extent {
            self.needs_recreate = true;
        }
    }

    /// Waits until the frame slot's previous submission finished, acquires an image
    /// (recreating the swapchain first when it was resized, out of date or suboptimal) and
    /// begins the slot's command buffer. `None` while the window has a zero extent
    /// (minimised): skip the frame.
    pub fn acquire(&mut self) -> Result<Option<Frame>> {
        if self.needs_recreate {
            self.build()?;
            if self.needs_recreate {
                return Ok(None);
            }
        }
        let slot = self.next_slot;
        let (acquired, fence, cmd) = {
            let s = &self.slots[slot];
            (s.acquired, s.in_flight, s.cmd)
        };
        self.wait_for(fence)?;
        let mut tries = 0;
        let index = loop {
            // SAFETY: the semaphore is unsignalled with no pending operation: its last
            // signal was waited on by the slot's submission, which the fence says finished.
            match unsafe {
                self.loader.acquire_next_image(
                    self.raw,
                    GPU_TIMEOUT.as_nanos() as u64,
                    acquired,
                    vk::Fence::null(),
                )
            } {
                Ok((index, suboptimal)) => {
                    // Presented as is, recreated before the next frame.
                    self.needs_recreate |= suboptimal;
                    break index;
                }
                Err(vk::Result::ERROR_OUT_OF_DATE_KHR) if tries < 3 => {
                    tries += 1;
                    self.build()?;
                    if self.needs_recreate {
                        return Ok(None);
                    }
                }
                Err(vk::Result::TIMEOUT | vk::Result::NOT_READY) => {
                    return Err(DeviceError::Timeout {
                        what: "acquiring a swapchain image",
                    })
                }
                Err(e) => return Err(e).vk("vkAcquireNextImageKHR"),
            }
        };
        let device = self.ctx.device();
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the slot's command buffer finished executing (its fence is signalled).
        unsafe {
            device
                .reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            device
                .begin_command_buffer(cmd, &begin)
                .vk("vkBeginCommandBuffer")?;
        }
        Ok(Some(Frame {
            cmd,
            image: self.images[index as usize],
            view: self.views[index as usize],
            format: self.format.format,
            extent: self.extent,
            index,
            fence,
            slot,
        }))
    }

    /// Ends the frame's command buffer, submits it (waiting on the acquire, signalling the
    /// image's render-finished semaphore and the frame's fence) and presents the image.
    /// An out-of-date or suboptimal swapchain is recreated before the next frame.
    pub fn present(&mut self, frame: Frame) -> Result<()> {
        let device = self.ctx.device();
        let slot = &self.slots[frame.slot];
        let render_finished = self.render_finished[frame.index as usize];
        let waits = [vk::SemaphoreSubmitInfo::default()
            .semaphore(slot.acquired)
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let signals = [vk::SemaphoreSubmitInfo::default()
            .semaphore(render_finished)
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(frame.cmd)];
        let submit = vk::SubmitInfo2::default()
            .wait_semaphore_infos(&waits)
            .command_buffer_infos(&cmds)
            .signal_semaphore_infos(&signals);
        let swapchains = [self.raw];
        let indices = [frame.index];
        let present_waits = [render_finished];
        let present = vk::PresentInfoKHR::default()
            .wait_semaphores(&present_waits)
            .swapchains(&swapchains)
            .image_indices(&indices);
        let result = {
            let _queue = self.ctx.lock_queue();
            let queue = self.ctx.graphics_queue().queue;
            // SAFETY: `frame` came from `acquire` on this swapchain: its command buffer is
            // recording, its fence unused since it was waited on; the queue is locked.
            unsafe {
                device
                    .end_command_buffer(frame.cmd)
                    .vk("vkEndCommandBuffer")?;
                device.reset_fences(&[frame.fence]).vk("vkResetFences")?;
                device
                    .queue_submit2(queue, &[submit], frame.fence)
                    .vk("vkQueueSubmit2")?;
                self.loader.queue_present(queue, &present)
            }
        };
        self.next_slot = (frame.slot + 1) % FRAMES_IN_FLIGHT;
        match result {
            Ok(suboptimal) => self.needs_recreate |= suboptimal,
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.needs_recreate = true,
            Err(e) => return Err(e).vk("vkQueuePresentKHR"),
        }
        self.presented += 1;
        Ok(())
    }

    /// Blocks until `fence` (a [`Frame::fence`]) is signalled.
    pub fn wait_for(&self, fence: vk::Fence) -> Result<()> {
        // SAFETY: the fence is one of this swapchain's.
        match unsafe {
            self.ctx
                .device()
                .wait_for_fences(&[fence], true, GPU_TIMEOUT.as_nanos() as u64)
        } {
            Err(vk::Result::TIMEOUT) => Err(DeviceError::Timeout {
                what: "waiting for a frame's fence",
            }),
            r => r.vk("vkWaitForFences"),
        }
    }

    /// The images' format.
    pub fn format(&self) -> vk::Format {
        self.format.format
    }

    /// The present mode in use.
    pub fn present_mode(&self) -> vk::PresentModeKHR {
        self.present_mode
    }

    /// The images' extent.
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// The number of swapchain images.
    pub fn image_count(&self) -> usize {
        self.images.len()
    }

    /// How many times the swapchain was recreated (resize, out of date, suboptimal).
    pub fn recreations(&self) -> u32 {
        self.recreations
    }

    /// How many frames were presented.
    pub fn presented(&self) -> u64 {
        self.presented
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        let ctx = self.ctx.clone();
        let _queue = ctx.lock_queue();
        // SAFETY: the queue lock is held and the swapchain's users are gone (it is being
        // dropped); after the device is idle nothing uses its objects.
        unsafe {
            let device = self.ctx.device();
            let _ = device.device_wait_idle();
            for slot in self.slots.drain(..) {
                device.destroy_semaphore(slot.acquired, None);
                device.destroy_fence(slot.in_flight, None);
                self.ctx.destroyed(ObjectKind::Semaphore);
                self.ctx.destroyed(ObjectKind::Fence);
            }
            device.destroy_command_pool(self.pool, None);
            self.ctx.destroyed(ObjectKind::CommandPool);
            let raw = std::mem::replace(&mut self.raw, vk::SwapchainKHR::null());
            self.destroy_images(raw);
        }
    }
}
