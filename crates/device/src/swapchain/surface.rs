//! The window's side of presenting: the instance extensions a surface needs, and the
//! [`Surface`] made from a window's raw handles with `ash-window`.

use crate::context::{Context, ContextDesc};
use crate::error::{DeviceError, Result, VkResultExt};
use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::ffi::CStr;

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
    pub(super) loader: ash::khr::surface::Instance,
    pub(super) raw: vk::SurfaceKHR,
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

    /// What the surface allows now (extent, image counts, usages, transforms).
    pub(super) fn capabilities(&self) -> Result<vk::SurfaceCapabilitiesKHR> {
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
