//! Creating what a [`Swapchain`] is made of: its frame slots, and the swapchain itself with
//! its image views and render-finished semaphores, made anew on every resize.

use super::choice::{choose_extent, choose_format, choose_image_count, choose_present_mode};
use super::{FrameSlot, Swapchain};
use crate::error::{DeviceError, Result, VkResultExt};
use crate::live::ObjectKind;
use ash::vk;

impl Swapchain {
    /// One frame slot: a primary command buffer, its acquire semaphore and its fence
    /// (created signalled).
    pub(super) fn create_slot(&self) -> Result<FrameSlot> {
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
    pub(super) fn build(&mut self) -> Result<()> {
        let caps = self.surface.capabilities()?;
        let extent = choose_extent(&caps, self.desc.extent);
        if extent.width == 0 || extent.height == 0 {
            self.needs_recreate = true;
            return Ok(());
        }
        let (format, present_mode) = self.choose_format_and_mode()?;
        if !caps.supported_usage_flags.contains(self.desc.usage) {
            return Err(DeviceError::InvalidArgument(format!(
                "the surface does not support image usage {:?} (it supports {:?})",
                self.desc.usage, caps.supported_usage_flags
            )));
        }
        let old = self.raw;
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface.raw)
            .min_image_count(choose_image_count(&caps))
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(self.desc.usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(composite_alpha(&caps))
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old);
        self.replace_swapchain(&info)?;
        self.create_views_and_semaphores(format.format)?;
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

    /// The surface format and present mode to use, from what the surface offers.
    fn choose_format_and_mode(&self) -> Result<(vk::SurfaceFormatKHR, vk::PresentModeKHR)> {
        let (pd, surface) = (self.ctx.physical_device(), self.surface.raw);
        let loader = &self.surface.loader;
        // SAFETY: plain queries on the context's physical device and surface.
        let (formats, modes) = unsafe {
            (
                loader
                    .get_physical_device_surface_formats(pd, surface)
                    .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                loader
                    .get_physical_device_surface_present_modes(pd, surface)
                    .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        let format = choose_format(&formats)
            .ok_or_else(|| DeviceError::InvalidArgument("the surface offers no format".into()))?;
        Ok((format, choose_present_mode(&modes, self.desc.present_mode)))
    }

    /// Creates the swapchain `info` describes (retiring `info.old_swapchain`), destroys the
    /// old one with its views and semaphores, and fetches the new images.
    fn replace_swapchain(&mut self, info: &vk::SwapchainCreateInfoKHR<'_>) -> Result<()> {
        // Nothing may still use the old images, views or semaphores: wait for the queue
        // (which also finishes the presents' semaphore waits).
        self.wait_queue_idle()?;
        let old = self.raw;
        // SAFETY: valid create info on the context's device and this surface; the old
        // swapchain is retired by this call and destroyed right after.
        let raw = unsafe { self.loader.create_swapchain(info, None) }.vk("vkCreateSwapchainKHR");
        // SAFETY: the queue is idle: nothing uses the old objects any more.
        unsafe { self.destroy_images(old) };
        self.raw = vk::SwapchainKHR::null();
        self.raw = raw?;
        self.ctx.created(ObjectKind::Swapchain);
        // SAFETY: the swapchain was just created.
        self.images =
            unsafe { self.loader.get_swapchain_images(self.raw) }.vk("vkGetSwapchainImagesKHR")?;
        Ok(())
    }

    /// A view and a render-finished semaphore for every swapchain image.
    fn create_views_and_semaphores(&mut self, format: vk::Format) -> Result<()> {
        let device = self.ctx.device();
        for (i, &image) in self.images.iter().enumerate() {
            let view_info = vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(format)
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
            // SAFETY: as above.
            let semaphore =
                unsafe { device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                    .vk("vkCreateSemaphore")?;
            self.ctx.created(ObjectKind::Semaphore);
            self.render_finished.push(semaphore);
            self.ctx
                .set_name(semaphore, &format!("swapchain render finished {i}"));
        }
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
    pub(super) unsafe fn destroy_images(&mut self, swapchain: vk::SwapchainKHR) {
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
}

/// The first composite-alpha mode the surface supports, opaque preferred.
fn composite_alpha(caps: &vk::SurfaceCapabilitiesKHR) -> vk::CompositeAlphaFlagsKHR {
    [
        vk::CompositeAlphaFlagsKHR::OPAQUE,
        vk::CompositeAlphaFlagsKHR::INHERIT,
        vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
        vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
    ]
    .into_iter()
    .find(|&a| caps.supported_composite_alpha.contains(a))
    .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE)
}
