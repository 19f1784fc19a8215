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

use crate::context::{Context, ContextDesc};
use crate::deferred::GPU_TIMEOUT;
use crate::error::{DeviceError, Result, VkResultExt};
use crate::live::ObjectKind;
use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::ffi::CStr;

/// How many frames the CPU records ahead of the GPU.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// The instance extensions a surface for a window on `display` needs.
pub fn surface_extensions(display: RawDisplayHandle) -> Result<Vec<&'static CStr>> {
    let names = ash_window::enumerate_required_extensions(display)
        .vk("ash_window::enumerate_required_extensions")?;
    // SAFETY: ash-window returns pointers to the `'static` extension names of ash's modules.
    Ok(names
        .iter()
        .map(|&p| unsafe { CStr::from_ptr(p) })
        .collect())
}

impl ContextDesc {
    /// The default description plus what presenting to a window on `display` needs: the
    /// surface's instance extensions and `VK_KHR_swapchain` on the device.
    pub fn for_window(display: RawDisplayHandle) -> Result<Self> {
        Ok(Self {
            instance_extensions: surface_extensions(display)?,
            swapchain: true,
            ..Self::default()
        })
    }
}

/// A `VkSurfaceKHR` for a window, destroyed on drop.
pub struct Surface {
    ctx: Context,
    loader: ash::khr::surface::Instance,
    raw: vk::SurfaceKHR,
}

impl std::fmt::Debug for Surface {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Surface").field("raw", &self.raw).finish()
    }
}

impl Surface {
    /// Creates a surface for the window with these handles and checks that the context's
    /// graphics queue can present to it.
    ///
    /// # Safety
    /// The handles belong to a live window that outlives the surface and every swapchain made
    /// on it; the context was made with the extensions of [`surface_extensions`] for
    /// `display` (e.g. with [`ContextDesc::for_window`]).
    pub unsafe fn new(
        ctx: &Context,
        display: RawDisplayHandle,
        window: RawWindowHandle,
    ) -> Result<Self> {
        if !ctx.capabilities().swapchain {
            return Err(DeviceError::ExtensionMissing {
                name: "VK_KHR_swapchain (make the context with ContextDesc::for_window)".into(),
            });
        }
        // SAFETY: the caller guarantees the handles and the instance extensions.
        let raw = unsafe {
            ash_window::create_surface(ctx.entry(), ctx.instance(), display, window, None)
        }
        .vk("vkCreate*SurfaceKHR")?;
        let surface = Self {
            ctx: ctx.clone(),
            loader: ash::khr::surface::Instance::new(ctx.entry(), ctx.instance()),
            raw,
        };
        let family = ctx.graphics_queue().family;
        // SAFETY: the surface and physical device belong to the context's instance.
        let can_present = unsafe {
            surface
                .loader
                .get_physical_device_surface_support(ctx.physical_device(), family, raw)
        }
        .vk("vkGetPhysicalDeviceSurfaceSupportKHR")?;
        if !can_present {
            return Err(DeviceError::InvalidArgument(format!(
                "queue family {family} of {:?} cannot present to this window",
                ctx.adapter().name
            )));
        }
        Ok(surface)
    }

    /// The surface handle.
    pub fn raw(&self) -> vk::SurfaceKHR {
        self.raw
    }

    fn capabilities(&self) -> Result<vk::SurfaceCapabilitiesKHR> {
        // SAFETY: the surface belongs to the context's instance.
        unsafe {
            self.loader
                .get_physical_device_surface_capabilities(self.ctx.physical_device(), self.raw)
        }
        .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: every swapchain made on the surface holds it and was destroyed first.
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}

/// How to make a [`Swapchain`].
#[derive(Clone, Debug)]
pub struct SwapchainDesc {
    /// The window's inner size in physical pixels: used when the surface leaves the extent to
    /// the swapchain (otherwise the surface's current extent wins).
    pub extent: vk::Extent2D,
    /// The preferred present mode (`MAILBOX`, `IMMEDIATE`); `FIFO` (the default, always
    /// available) when the surface does not offer it.
    pub present_mode: vk::PresentModeKHR,
    /// How the images are used. `COLOR_ATTACHMENT | TRANSFER_DST` by default (ashlight's
    /// embedding API writes with transfers).
    pub usage: vk::ImageUsageFlags,
}

impl SwapchainDesc {
    /// FIFO, colour attachment and transfer destination usage, at `width × height`.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            extent: vk::Extent2D { width, height },
            present_mode: vk::PresentModeKHR::FIFO,
            usage: vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_DST,
        }
    }
}

/// The surface format to use: `B8G8R8A8_SRGB` or `R8G8B8A8_SRGB` with the sRGB non-linear
/// colour space when offered, otherwise the first one.
pub fn choose_format(formats: &[vk::SurfaceFormatKHR]) -> Option<vk::SurfaceFormatKHR> {
    [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB]
        .iter()
        .find_map(|&wanted| {
            formats
                .iter()
                .copied()
                .find(|f| f.format == wanted && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
        })
        .or_else(|| formats.first().copied())
}

/// `wanted` when offered, otherwise FIFO (which every surface supports).
pub fn choose_present_mode(
    available: &[vk::PresentModeKHR],
    wanted: vk::PresentModeKHR,
) -> vk::PresentModeKHR {
    if available.contains(&wanted) {
        wanted
    } else {
        vk::PresentModeKHR::FIFO
    }
}

/// The surface's current extent, or `wanted` clamped to its limits when it leaves the choice
/// to the swapchain (current extent `0xFFFFFFFF`).
pub fn choose_extent(caps: &vk::SurfaceCapabilitiesKHR, wanted: vk::Extent2D) -> vk::Extent2D {
    if caps.current_extent.width != u32::MAX {
        return caps.current_extent;
    }
    vk::Extent2D {
        width: wanted
            .width
            .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
        height: wanted
            .height
            .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
    }
}

/// One more image than the minimum, within the maximum (0: no maximum).
pub fn choose_image_count(caps: &vk::SurfaceCapabilitiesKHR) -> u32 {
    let count = caps.min_image_count + 1;
    if caps.max_image_count > 0 {
        count.min(caps.max_image_count)
    } else {
        count
    }
}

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

    fn create_slot(&self) -> Result<FrameSlot> {
        let device = self.ctx.device();
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(self.pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is this swapchain's; the objects are destroyed in `Drop`.
        unsafe {
            let cmd = device
                .allocate_command_buffers(&alloc)
                .vk("vkAllocateCommandBuffers")?[0];
            let acquired = device
                .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
                .vk("vkCreateSemaphore")?;
            let fence_info = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
            let in_flight = match device.create_fence(&fence_info, None) {
                Ok(f) => f,
                Err(e) => {
                    device.destroy_semaphore(acquired, None);
                    return Err(e).vk("vkCreateFence");
                }
            };
            self.ctx.created(ObjectKind::Semaphore);
            self.ctx.created(ObjectKind::Fence);
            Ok(FrameSlot {
                acquired,
                in_flight,
                cmd,
            })
        }
    }

    /// (Re)creates the swapchain for the surface's current extent, replacing the old one.
    /// Leaves `needs_recreate` set (and the old swapchain in place) while the surface has a
    /// zero extent (a minimised window).
    #[expect(clippy::too_many_lines, reason = "to be split")]
    fn build(&mut self) -> Result<()> {
        let caps = self.surface.capabilities()?;
        let extent = choose_extent(&caps, self.desc.extent);
        if extent.width == 0 || extent.height == 0 {
            self.needs_recreate = true;
            return Ok(());
        }
        let (pd, surface) = (self.ctx.physical_device(), self.surface.raw);
        // SAFETY: plain queries on the context's physical device and surface.
        let (formats, modes) = unsafe {
            (
                self.surface
                    .loader
                    .get_physical_device_surface_formats(pd, surface)
                    .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                self.surface
                    .loader
                    .get_physical_device_surface_present_modes(pd, surface)
                    .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        let format = choose_format(&formats)
            .ok_or_else(|| DeviceError::InvalidArgument("the surface offers no format".into()))?;
        let present_mode = choose_present_mode(&modes, self.desc.present_mode);
        if !caps.supported_usage_flags.contains(self.desc.usage) {
            return Err(DeviceError::InvalidArgument(format!(
                "the surface does not support image usage {:?} (it supports {:?})",
                self.desc.usage, caps.supported_usage_flags
            )));
        }
        let composite_alpha = [
            vk::CompositeAlphaFlagsKHR::OPAQUE,
            vk::CompositeAlphaFlagsKHR::INHERIT,
            vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
            vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
        ]
        .into_iter()
        .find(|&a| caps.supported_composite_alpha.contains(a))
        .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE);
        let old = self.raw;
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface)
            .min_image_count(choose_image_count(&caps))
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(self.desc.usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(composite_alpha)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old);

        // Nothing may still use the old images, views or semaphores: wait for the queue
        // (which also finishes the presents' semaphore waits).
        self.wait_queue_idle()?;
        // SAFETY: valid create info on the context's device and this surface; the old
        // swapchain is retired by this call and destroyed right after.
        let raw = unsafe { self.loader.create_swapchain(&info, None) }.vk("vkCreateSwapchainKHR");
        // SAFETY: the queue is idle: nothing uses the old objects any more.
        unsafe { self.destroy_images(old) };
        self.raw = vk::SwapchainKHR::null();
        self.raw = raw?;
        self.ctx.created(ObjectKind::Swapchain);
        // SAFETY: the swapchain was just created.
        self.images =
            unsafe { self.loader.get_swapchain_images(self.raw) }.vk("vkGetSwapchainImagesKHR")?;
        let device = self.ctx.device();
        for (i, &image) in self.images.iter().enumerate() {
            let view_info = vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(format.format)
                .subresource_range(vk::ImageSubresourceRange {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    base_mip_level: 0,
                    level_count: 1,
                    base_array_layer: 0,
                    layer_count: 1,
                });
            // SAFETY: the image is a live swapchain image; the view and semaphore are
            // destroyed in `destroy_images`.
            let view =
                unsafe { device.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
            self.ctx.created(ObjectKind::ImageView);
            self.views.push(view);
            let semaphore =
                unsafe { device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                    .vk("vkCreateSemaphore")?;
            self.ctx.created(ObjectKind::Semaphore);
            self.render_finished.push(semaphore);
            self.ctx
                .set_name(semaphore, &format!("swapchain render finished {i}"));
        }
        if old != vk::SwapchainKHR::null() {
            self.recreations += 1;
        }
        tracing::debug!(
            width = extent.width,
            height = extent.height,
            format = ?format.format,
            present_mode = ?present_mode,
            images = self.images.len(),
            recreations = self.recreations,
            "swapchain created"
        );
        self.format = format;
        self.present_mode = present_mode;
        self.extent = extent;
        self.needs_recreate = false;
        Ok(())
    }

    fn wait_queue_idle(&self) -> Result<()> {
        let _queue = self.ctx.lock_queue();
        // SAFETY: the queue is externally synchronised by the lock.
        unsafe {
            self.ctx
                .device()
                .queue_wait_idle(self.ctx.graphics_queue().queue)
        }
        .vk("vkQueueWaitIdle")
    }

    /// Destroys the views and render-finished semaphores and `swapchain` (when not null).
    ///
    /// # Safety
    /// The GPU and the presentation engine are done with them.
    unsafe fn destroy_images(&mut self, swapchain: vk::SwapchainKHR) {
        let device = self.ctx.device();
        for view in self.views.drain(..) {
            device.destroy_image_view(view, None);
            self.ctx.destroyed(ObjectKind::ImageView);
        }
        for semaphore in self.render_finished.drain(..) {
            device.destroy_semaphore(semaphore, None);
            self.ctx.destroyed(ObjectKind::Semaphore);
        }
        self.images.clear();
        if swapchain != vk::SwapchainKHR::null() {
            self.loader.destroy_swapchain(swapchain, None);
            self.ctx.destroyed(ObjectKind::Swapchain);
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn format(format: vk::Format) -> vk::SurfaceFormatKHR {
        vk::SurfaceFormatKHR {
            format,
            color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR,
        }
    }

    #[test]
    fn srgb_formats_are_preferred() {
        let unorm = format(vk::Format::B8G8R8A8_UNORM);
        let bgra = format(vk::Format::B8G8R8A8_SRGB);
        let rgba = format(vk::Format::R8G8B8A8_SRGB);
        assert_eq!(choose_format(&[unorm, rgba, bgra]), Some(bgra));
        assert_eq!(choose_format(&[unorm, rgba]), Some(rgba));
        assert_eq!(choose_format(&[unorm]), Some(unorm));
        assert_eq!(choose_format(&[]), None);
    }

    #[test]
    fn fifo_is_the_fallback_present_mode() {
        use vk::PresentModeKHR as M;
        assert_eq!(
            choose_present_mode(&[M::FIFO, M::MAILBOX], M::MAILBOX),
            M::MAILBOX
        );
        assert_eq!(choose_present_mode(&[M::FIFO], M::IMMEDIATE), M::FIFO);
    }

    #[test]
    fn extent_and_image_count_follow_the_surface() {
        let mut caps = vk::SurfaceCapabilitiesKHR {
            current_extent: vk::Extent2D {
                width: 640,
                height: 480,
            },
            min_image_extent: vk::Extent2D {
                width: 1,
                height: 1,
            },
            max_image_extent: vk::Extent2D {
                width: 1000,
                height: 1000,
            },
            min_image_count: 2,
            max_image_count: 0,
            ..Default::default()
        };
        let wanted = vk::Extent2D {
            width: 2000,
            height: 300,
        };
        assert_eq!(choose_extent(&caps, wanted), caps.current_extent);
        assert_eq!(choose_image_count(&caps), 3);
        caps.current_extent.width = u32::MAX;
        caps.max_image_count = 2;
        assert_eq!(
            choose_extent(&caps, wanted),
            vk::Extent2D {
                width: 1000,
                height: 300
            }
        );
        assert_eq!(choose_image_count(&caps), 2);
    }
}
