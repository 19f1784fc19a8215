//! What a swapchain is made with: the caller's [`SwapchainDesc`] and the choices made from
//! what the surface offers (format, present mode, extent, image count), pure functions
//! tested without a window.

use ash::vk;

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
