//! The host's swapchain: the minimum a Vulkan application writes — an sRGB format when there
//! is one, FIFO, one render-finished semaphore per image — recreated (after the device is
//! idle) when the window is resized or the swapchain is out of date or suboptimal.

use crate::error::{HostError, Result, VkExt};
use crate::host::Host;
use ash::vk;

/// The swapchain and its per-image semaphores.
pub struct HostSwapchain {
    /// `VK_KHR_swapchain` functions.
    pub fns: ash::khr::swapchain::Device,
    /// The swapchain.
    pub raw: vk::SwapchainKHR,
    /// The images' format.
    pub format: vk::Format,
    /// The images' extent.
    pub extent: vk::Extent2D,
    /// The images.
    pub images: Vec<vk::Image>,
    /// Per image: signalled by the frame's submission, waited on by its present.
    pub render_finished: Vec<vk::Semaphore>,
}

impl HostSwapchain {
    /// Creates a swapchain of `wanted` size (the surface's current extent wins when it has
    /// one), retiring `old`.
    pub fn new(host: &Host, wanted: vk::Extent2D, old: Option<&mut HostSwapchain>) -> Result<Self> {
        let (pd, surface) = (host.physical_device, host.surface);
        // SAFETY: plain queries on the host's physical device and surface.
        let (caps, formats) = unsafe {
            (
                host.surface_fns
                    .get_physical_device_surface_capabilities(pd, surface)
                    .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?,
                host.surface_fns
                    .get_physical_device_surface_formats(pd, surface)
                    .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
            )
        };
        let format = formats
            .iter()
            .find(|f| {
                matches!(
                    f.format,
                    vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB
                ) && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR
            })
            .or(formats.first())
            .copied()
            .ok_or_else(|| HostError::Setup("the surface offers no format".into()))?;
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: wanted
                    .width
                    .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: wanted
                    .height
                    .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let fns = ash::khr::swapchain::Device::new(&host.instance, &host.device);
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            // ashlight writes the host's image with transfer commands.
            .image_usage(vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::COLOR_ATTACHMENT)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(vk::PresentModeKHR::FIFO)
            .clipped(true)
            .old_swapchain(old.as_ref().map_or(vk::SwapchainKHR::null(), |o| o.raw));
        // SAFETY: valid create info; the old swapchain (retired here) is destroyed right after,
        // the caller having waited for the device to be idle.
        unsafe {
            let raw = fns
                .create_swapchain(&info, None)
                .vk("vkCreateSwapchainKHR")?;
            if let Some(old) = old {
                old.destroy(&host.device);
            }
            let images = fns
                .get_swapchain_images(raw)
                .vk("vkGetSwapchainImagesKHR")?;
            let render_finished = images
                .iter()
                .map(|_| {
                    host.device
                        .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
                        .vk("vkCreateSemaphore")
                })
                .collect::<Result<_>>()?;
            Ok(Self {
                fns,
                raw,
                format: format.format,
                extent,
                images,
                render_finished,
            })
        }
    }

    /// Destroys the semaphores and the swapchain.
    ///
    /// # Safety
    /// The device is idle.
    pub unsafe fn destroy(&mut self, device: &ash::Device) {
        unsafe {
            for s in self.render_finished.drain(..) {
                device.destroy_semaphore(s, None);
            }
            self.fns.destroy_swapchain(self.raw, None);
        }
        self.raw = vk::SwapchainKHR::null();
    }
}
