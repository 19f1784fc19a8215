//! Making the logical device: which required and optional features and extensions it gets,
//! and what the context then knows it can do.

use crate::error::{DeviceError, Result, VkResultExt};
use crate::requirements::{DeviceFeatures, Requirements};
use crate::selection::AdapterInfo;
use ash::vk;
use std::ffi::{c_char, CStr};

/// A queue and the family it belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QueueInfo {
    /// The queue family index.
    pub family: u32,
    /// The queue.
    pub queue: vk::Queue,
    /// Valid bits of timestamps written on this queue (0: no timestamps).
    pub timestamp_valid_bits: u32,
}

/// Optional device capabilities the context probed and enabled.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeviceCapabilities {
    /// `VK_KHR_push_descriptor` is enabled.
    pub push_descriptor: bool,
    /// Anisotropic filtering is enabled; the maximum anisotropy.
    pub max_anisotropy: Option<f32>,
    /// `fillModeNonSolid` (wireframe) is enabled.
    pub wireframe: bool,
    /// `geometryShader` is enabled: fragment shaders may read the primitive index.
    pub primitive_id: bool,
    /// `VK_EXT_shader_stencil_export` is enabled: fragment shaders may write the stencil
    /// reference (the classification pass of deferred multisampled shading).
    pub stencil_export: bool,
    /// Nanoseconds per timestamp tick.
    pub timestamp_period_ns: f32,
    /// The device's push-constant limit in bytes.
    pub max_push_constants_size: u32,
    /// Uniform-buffer descriptor offsets must be multiples of this
    /// (`minUniformBufferOffsetAlignment`).
    pub min_uniform_buffer_offset_alignment: u64,
    /// The largest width or height of a 2D image (`maxImageDimension2D`).
    pub max_image_dimension_2d: u32,
    /// Colour sample counts supported for framebuffers.
    pub framebuffer_color_sample_counts: vk::SampleCountFlags,
    /// `VK_KHR_swapchain` is enabled (asked for with [`crate::ContextDesc::swapchain`], or enabled
    /// by the host of an external device).
    pub swapchain: bool,
}

/// What the owned and external paths hand to [`Context::assemble`].
pub(crate) struct DeviceParts {
    pub(crate) device: ash::Device,
    pub(crate) adapter: AdapterInfo,
    pub(crate) capabilities: DeviceCapabilities,
    pub(crate) graphics: QueueInfo,
    pub(crate) transfer: Option<QueueInfo>,
}

/// The capabilities a device with `properties` and the `enabled` features offers.
pub(crate) fn capabilities_of(
    properties: &vk::PhysicalDeviceProperties,
    enabled: &DeviceFeatures,
    push_descriptor: bool,
    stencil_export: bool,
    swapchain: bool,
) -> DeviceCapabilities {
    let limits = &properties.limits;
    DeviceCapabilities {
        push_descriptor,
        max_anisotropy: enabled
            .sampler_anisotropy
            .then_some(limits.max_sampler_anisotropy),
        wireframe: enabled.fill_mode_non_solid,
        primitive_id: enabled.geometry_shader,
        stencil_export,
        timestamp_period_ns: limits.timestamp_period,
        max_push_constants_size: limits.max_push_constants_size,
        min_uniform_buffer_offset_alignment: limits.min_uniform_buffer_offset_alignment,
        framebuffer_color_sample_counts: limits.framebuffer_color_sample_counts,
        max_image_dimension_2d: limits.max_image_dimension2_d,
        swapchain,
    }
}

/// Creates the logical device with ashlight's required features and the optional ones the
/// device offers, and `VK_KHR_swapchain` when `swapchain` is set.
///
/// # Safety
/// `physical_device` belongs to `instance` and satisfies `adapter.missing.is_empty()`.
pub(crate) unsafe fn create_device(
    instance: &ash::Instance,
    physical_device: vk::PhysicalDevice,
    adapter: AdapterInfo,
    swapchain: bool,
) -> Result<DeviceParts> {
    let requirements = Requirements::get();
    let families = instance.get_physical_device_queue_family_properties(physical_device);
    let gc = requirements.queue_flags;
    let graphics_family = families
        .iter()
        .position(|f| f.queue_flags.contains(gc))
        .ok_or_else(|| DeviceError::NoGraphicsComputeQueue {
            device: adapter.name.clone(),
        })? as u32;
    let transfer_family = families
        .iter()
        .position(|f| {
            f.queue_flags.contains(vk::QueueFlags::TRANSFER)
                && !f.queue_flags.intersects(gc)
                && f.queue_count > 0
        })
        .map(|i| i as u32);
    let priorities = [1.0f32];
    let mut queue_infos = vec![vk::DeviceQueueCreateInfo::default()
        .queue_family_index(graphics_family)
        .queue_priorities(&priorities)];
    if let Some(t) = transfer_family {
        queue_infos.push(
            vk::DeviceQueueCreateInfo::default()
                .queue_family_index(t)
                .queue_priorities(&priorities),
        );
    }

    let available = instance
        .enumerate_device_extension_properties(physical_device)
        .vk("vkEnumerateDeviceExtensionProperties")?;
    let has_ext = |name: &CStr| {
        available
            .iter()
            .any(|e| e.extension_name_as_c_str() == Ok(name))
    };
    let mut extensions: Vec<*const c_char> = requirements
        .required_extensions
        .iter()
        .map(|e| e.as_ptr())
        .collect();
    let push_descriptor = has_ext(ash::khr::push_descriptor::NAME);
    if push_descriptor {
        extensions.push(ash::khr::push_descriptor::NAME.as_ptr());
    }
    let optional: Vec<&CStr> = requirements
        .optional_extensions
        .iter()
        .copied()
        .filter(|e| has_ext(e))
        .collect();
    extensions.extend(optional.iter().map(|e| e.as_ptr()));
    let stencil_export = optional.contains(&ash::ext::shader_stencil_export::NAME);
    if swapchain {
        if !has_ext(ash::khr::swapchain::NAME) {
            return Err(DeviceError::ExtensionMissing {
                name: "VK_KHR_swapchain".into(),
            });
        }
        extensions.push(ash::khr::swapchain::NAME.as_ptr());
    }

    let enabled =
        requirements.features_to_enable(&DeviceFeatures::supported(instance, physical_device));
    let core = enabled.core();
    let mut v12 = enabled.vulkan12();
    let mut v13 = enabled.vulkan13();
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queue_infos)
        .enabled_extension_names(&extensions)
        .enabled_features(&core)
        .push_next(&mut v12)
        .push_next(&mut v13);
    let device = instance
        .create_device(physical_device, &info, None)
        .vk("vkCreateDevice")?;
    let queue = |family: u32| QueueInfo {
        family,
        queue: device.get_device_queue(family, 0),
        timestamp_valid_bits: families[family as usize].timestamp_valid_bits,
    };
    let properties = instance.get_physical_device_properties(physical_device);
    Ok(DeviceParts {
        capabilities: capabilities_of(
            &properties,
            &enabled,
            push_descriptor,
            stencil_export,
            swapchain,
        ),
        graphics: queue(graphics_family),
        transfer: transfer_family.map(queue),
        adapter,
        device,
    })
}
