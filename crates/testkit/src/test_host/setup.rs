//! The steps of [`TestHost::new`](super::TestHost::new): the instance with its validation
//! layer and messenger, the physical device and queue family, the device and the command
//! pool — each with the host's own calls, none of ashlight's helpers.

use super::{host_callback, vk_err, HostResult};
use ash::vk;
use ashlight_device::{DeviceFeatures, Requirements};
use std::ffi::{c_void, CStr};

/// The host messenger's create info: errors and warnings of every message type, passed to
/// [`host_callback`] with `user_data` (the host's `HostMessages`).
pub(super) fn messenger_info(
    user_data: *mut c_void,
) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
                | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(host_callback))
        .user_data(user_data)
}

/// Creates the instance with the Khronos validation layer (synchronization validation on),
/// `VK_EXT_debug_utils` and a messenger chained to report on its creation and destruction.
pub(super) fn create_instance(
    entry: &ash::Entry,
    requirements: &Requirements,
    user_data: *mut c_void,
) -> HostResult<ash::Instance> {
    let app = vk::ApplicationInfo::default()
        .application_name(c"ashlight test host")
        .api_version(requirements.api_version);
    let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
    let extensions = [ash::ext::debug_utils::NAME.as_ptr()];
    let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut validation = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
    let mut instance_messenger = messenger_info(user_data);
    let info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_layer_names(&layers)
        .enabled_extension_names(&extensions)
        .push_next(&mut validation)
        .push_next(&mut instance_messenger);
    // SAFETY: the info points at locals that outlive the call.
    unsafe { entry.create_instance(&info, None) }.map_err(vk_err(
        "vkCreateInstance (with VK_LAYER_KHRONOS_validation)",
    ))
}

/// A physical device's name and API version.
fn name_and_version(instance: &ash::Instance, pd: vk::PhysicalDevice) -> (String, u32) {
    // SAFETY: a plain query on a physical device of the live instance.
    let p = unsafe { instance.get_physical_device_properties(pd) };
    (
        p.device_name_as_c_str()
            .map(|c| c.to_string_lossy().into_owned())
            .unwrap_or_default(),
        p.api_version,
    )
}

/// Picks llvmpipe when present, else the first device of the required API version, and its
/// first queue family with the required capabilities.
pub(super) fn choose_physical_device(
    instance: &ash::Instance,
    requirements: &Requirements,
) -> HostResult<(vk::PhysicalDevice, u32)> {
    // SAFETY: plain queries on the live instance.
    let devices = unsafe { instance.enumerate_physical_devices() }
        .map_err(vk_err("vkEnumeratePhysicalDevices"))?;
    let physical_device = devices
        .iter()
        .copied()
        .find(|&pd| name_and_version(instance, pd).0.contains("llvmpipe"))
        .or_else(|| {
            devices
                .iter()
                .copied()
                .find(|&pd| name_and_version(instance, pd).1 >= requirements.api_version)
        })
        .ok_or_else(|| String::from("no Vulkan 1.3 device"))?;
    // SAFETY: a plain query on a physical device of the live instance.
    let families = unsafe { instance.get_physical_device_queue_family_properties(physical_device) };
    let queue_family = families
        .iter()
        .position(|f| f.queue_flags.contains(requirements.queue_flags))
        .ok_or_else(|| String::from("no graphics + compute queue"))? as u32;
    Ok((physical_device, queue_family))
}

/// Creates the device with one queue of `queue_family`, `extensions` and `features`.
pub(super) fn create_device(
    instance: &ash::Instance,
    physical_device: vk::PhysicalDevice,
    queue_family: u32,
    extensions: &[&CStr],
    features: &DeviceFeatures,
) -> HostResult<ash::Device> {
    let core = features.core();
    let mut v12 = features.vulkan12();
    let mut v13 = features.vulkan13();
    let priorities = [1.0f32];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(queue_family)
        .queue_priorities(&priorities)];
    let extension_ptrs: Vec<_> = extensions.iter().map(|e| e.as_ptr()).collect();
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&extension_ptrs)
        .enabled_features(&core)
        .push_next(&mut v12)
        .push_next(&mut v13);
    // SAFETY: the info points at locals that outlive the call.
    unsafe { instance.create_device(physical_device, &info, None) }
        .map_err(vk_err("vkCreateDevice"))
}

/// Creates the host's command pool, whose command buffers can be reset one by one.
pub(super) fn create_command_pool(
    device: &ash::Device,
    queue_family: u32,
) -> HostResult<vk::CommandPool> {
    let pool_info = vk::CommandPoolCreateInfo::default()
        .queue_family_index(queue_family)
        .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
    // SAFETY: a valid create info on the live device; the pool is destroyed with the host.
    unsafe { device.create_command_pool(&pool_info, None) }.map_err(vk_err("vkCreateCommandPool"))
}
