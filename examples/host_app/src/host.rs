//! The host's own Vulkan objects, made the way any Vulkan application makes them: an instance
//! with the window surface's extensions (and, when validation is on, the Khronos layer and
//! the host's own messenger), a surface, a device that can present and that has what
//! `ashlight::device::Context::requirements()` lists, a command buffer, a fence and a
//! semaphore. Nothing here comes from ashlight except the list of requirements.

use crate::error::{HostError, Result, VkExt};
use ash::vk;
use ashlight::device::{DeviceFeatures, ExternalDevice, Requirements};
use std::ffi::{c_void, CStr, CString};
use std::sync::atomic::{AtomicU32, Ordering};
use winit::raw_window_handle::{RawDisplayHandle, RawWindowHandle};

/// Validation errors and warnings the host's messenger received.
pub static VALIDATION_MESSAGES: AtomicU32 = AtomicU32::new(0);

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _: *mut c_void,
) -> vk::Bool32 {
    if !kind.contains(vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE) {
        VALIDATION_MESSAGES.fetch_add(1, Ordering::SeqCst);
        // SAFETY: the layer passes valid callback data for the duration of the call.
        let text = unsafe { data.as_ref() }
            .filter(|d| !d.p_message.is_null())
            .map(|d| unsafe { CStr::from_ptr(d.p_message) }.to_string_lossy())
            .unwrap_or_default();
        eprintln!("host_app: validation {severity:?}: {text}");
    }
    vk::FALSE
}

fn messenger_info() -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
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
        .pfn_user_callback(Some(on_message))
}

/// The host's Vulkan objects. [`Host::destroy`] destroys them.
pub struct Host {
    /// The loader.
    pub entry: ash::Entry,
    /// The host's instance.
    pub instance: ash::Instance,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    /// `VK_KHR_surface` functions.
    pub surface_fns: ash::khr::surface::Instance,
    /// The window's surface.
    pub surface: vk::SurfaceKHR,
    /// The physical device.
    pub physical_device: vk::PhysicalDevice,
    /// The host's device.
    pub device: ash::Device,
    /// The family of [`Host::queue`] (graphics, compute and present).
    pub queue_family: u32,
    /// The one queue, shared with ashlight.
    pub queue: vk::Queue,
    instance_extensions: Vec<CString>,
    device_extensions: Vec<CString>,
    features: DeviceFeatures,
    pool: vk::CommandPool,
    /// The frame's command buffer.
    pub cmd: vk::CommandBuffer,
    /// Signalled when the frame's submission finished (created signalled).
    pub frame_done: vk::Fence,
    /// Signalled by the acquire, waited on by the frame's submission.
    pub acquired: vk::Semaphore,
}

impl Host {
    /// Creates everything for the window with these handles.
    ///
    /// # Safety
    /// The handles belong to a live window that outlives the host.
    pub unsafe fn new(
        display: RawDisplayHandle,
        window: RawWindowHandle,
        validation: bool,
    ) -> Result<Self> {
        // SAFETY: loading the system loader; the entry outlives every handle made here.
        let entry = unsafe { ash::Entry::load() }
            .map_err(|e| HostError::Setup(format!("no Vulkan loader: {e}")))?;
        let requirements = Requirements::get();
        // SAFETY: `display` belongs to a live window (caller's guarantee).
        let (instance, instance_extensions) =
            unsafe { create_instance(&entry, display, validation, &requirements) }?;
        let debug = validation.then(|| {
            let fns = ash::ext::debug_utils::Instance::new(&entry, &instance);
            // SAFETY: the instance has VK_EXT_debug_utils; the callback uses only a static.
            let messenger = unsafe { fns.create_debug_utils_messenger(&messenger_info(), None) }
                .unwrap_or_default();
            (fns, messenger)
        });
        let surface_fns = ash::khr::surface::Instance::new(&entry, &instance);
        // SAFETY: the caller guarantees the window handles; the instance has the surface
        // extensions ash-window listed.
        let surface =
            unsafe { ash_window::create_surface(&entry, &instance, display, window, None) }
                .vk("vkCreate*SurfaceKHR")?;
        // From here on, a failure leaks the instance: the example exits on any error.
        // SAFETY: `surface` was just created on `instance`.
        let (physical_device, queue_family) =
            unsafe { pick_device(&instance, &surface_fns, surface, &requirements) }?;

        // SAFETY: the physical device belongs to the instance and `queue_family` is one of
        // its families.
        let (device, device_extensions, enabled) =
            unsafe { create_device(&instance, physical_device, queue_family, &requirements) }?;
        // SAFETY: the device was created with one queue in `queue_family`.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        // SAFETY: the device is live and has a queue in `queue_family`; the objects are
        // destroyed in `destroy`.
        let frame = unsafe { create_frame_objects(&device, queue_family) }?;
        Ok(Self {
            entry,
            instance,
            debug,
            surface_fns,
            surface,
            physical_device,
            device,
            queue_family,
            queue,
            instance_extensions,
            device_extensions,
            features: enabled,
            pool: frame.pool,
            cmd: frame.cmd,
            frame_done: frame.frame_done,
            acquired: frame.acquired,
        })
    }

    /// The handles ashlight borrows, and what the host enabled on them.
    pub fn external(&self) -> ExternalDevice {
        ExternalDevice {
            entry: self.entry.clone(),
            instance: self.instance.handle(),
            physical_device: self.physical_device,
            device: self.device.handle(),
            queue_family: self.queue_family,
            queue: self.queue,
            api_version: Requirements::get().api_version,
            enabled_instance_extensions: self.instance_extensions.clone(),
            enabled_extensions: self.device_extensions.clone(),
            enabled_features: self.features,
        }
    }

    /// Destroys the host's objects.
    ///
    /// # Safety
    /// The device is idle and nothing else uses it (ashlight's renderer and the swapchain are
    /// gone).
    pub unsafe fn destroy(&mut self) {
        unsafe {
            self.device.destroy_semaphore(self.acquired, None);
            self.device.destroy_fence(self.frame_done, None);
            self.device.destroy_command_pool(self.pool, None);
            self.device.destroy_device(None);
            self.surface_fns.destroy_surface(self.surface, None);
            if let Some((fns, messenger)) = &self.debug {
                fns.destroy_debug_utils_messenger(*messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

/// Creates the host's instance with the extensions the window surface needs and, with
/// `validation`, the Khronos layer (with synchronisation validation) and `VK_EXT_debug_utils`.
/// Returns it with the instance extensions it enabled.
///
/// # Safety
/// `display` belongs to a live window.
unsafe fn create_instance(
    entry: &ash::Entry,
    display: RawDisplayHandle,
    validation: bool,
    requirements: &Requirements,
) -> Result<(ash::Instance, Vec<CString>)> {
    let mut instance_extensions: Vec<CString> = ash_window::enumerate_required_extensions(display)
        .vk("ash_window::enumerate_required_extensions")?
        .iter()
        // SAFETY: ash-window returns pointers to static, NUL-terminated names.
        .map(|&p| unsafe { CStr::from_ptr(p) }.to_owned())
        .collect();
    let layers = if validation {
        instance_extensions.push(ash::ext::debug_utils::NAME.to_owned());
        vec![c"VK_LAYER_KHRONOS_validation".as_ptr()]
    } else {
        vec![]
    };
    let extension_ptrs: Vec<_> = instance_extensions.iter().map(|e| e.as_ptr()).collect();
    let app = vk::ApplicationInfo::default()
        .application_name(c"ashlight host_app")
        .api_version(requirements.api_version);
    let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
    let mut messenger = messenger_info();
    let mut info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_layer_names(&layers)
        .enabled_extension_names(&extension_ptrs);
    if validation {
        info = info.push_next(&mut features).push_next(&mut messenger);
    }
    // SAFETY: the create info points at locals that outlive the call.
    let instance = unsafe { entry.create_instance(&info, None) }.vk("vkCreateInstance")?;
    Ok((instance, instance_extensions))
}

/// Creates the host's device with one queue of `queue_family`, the features `requirements`
/// asks for (those the device supports), its renderer extensions and `VK_KHR_swapchain`.
/// Returns it with the device extensions and the features it enabled.
///
/// # Safety
/// `physical_device` belongs to `instance`, and `queue_family` is one of its families.
unsafe fn create_device(
    instance: &ash::Instance,
    physical_device: vk::PhysicalDevice,
    queue_family: u32,
    requirements: &Requirements,
) -> Result<(ash::Device, Vec<CString>, DeviceFeatures)> {
    // SAFETY: the physical device belongs to the instance.
    let supported = unsafe { DeviceFeatures::supported(instance, physical_device) };
    let enabled = requirements.features_to_enable(&supported);
    let core = enabled.core();
    let mut v12 = enabled.vulkan12();
    let mut v13 = enabled.vulkan13();
    let mut device_extensions: Vec<CString> = requirements
        .renderer_extensions
        .iter()
        .map(|e| (*e).to_owned())
        .collect();
    device_extensions.push(ash::khr::swapchain::NAME.to_owned());
    let device_ptrs: Vec<_> = device_extensions.iter().map(|e| e.as_ptr()).collect();
    let priorities = [1.0f32];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(queue_family)
        .queue_priorities(&priorities)];
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&device_ptrs)
        .enabled_features(&core)
        .push_next(&mut v12)
        .push_next(&mut v13);
    // SAFETY: the create info points at locals that outlive the call; the device is
    // destroyed in `Host::destroy`.
    let device =
        unsafe { instance.create_device(physical_device, &info, None) }.vk("vkCreateDevice")?;
    Ok((device, device_extensions, enabled))
}

/// The host's per-frame objects: a command pool with its one command buffer, the frame's
/// fence and the acquire semaphore.
struct FrameObjects {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    frame_done: vk::Fence,
    acquired: vk::Semaphore,
}

/// Creates the frame's command pool (for `queue_family`) and command buffer, its fence
/// (signalled) and the acquire semaphore, in that order.
///
/// # Safety
/// `device` is live and has a queue in `queue_family`; the caller destroys the objects.
unsafe fn create_frame_objects(device: &ash::Device, queue_family: u32) -> Result<FrameObjects> {
    // SAFETY: plain creations on the live device; `Host::destroy` destroys them.
    unsafe {
        let pool = device
            .create_command_pool(
                &vk::CommandPoolCreateInfo::default()
                    .queue_family_index(queue_family)
                    .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER),
                None,
            )
            .vk("vkCreateCommandPool")?;
        let cmd = device
            .allocate_command_buffers(
                &vk::CommandBufferAllocateInfo::default()
                    .command_pool(pool)
                    .level(vk::CommandBufferLevel::PRIMARY)
                    .command_buffer_count(1),
            )
            .vk("vkAllocateCommandBuffers")?[0];
        let frame_done = device
            .create_fence(
                &vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED),
                None,
            )
            .vk("vkCreateFence")?;
        let acquired = device
            .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
            .vk("vkCreateSemaphore")?;
        Ok(FrameObjects {
            pool,
            cmd,
            frame_done,
            acquired,
        })
    }
}

/// The first Vulkan 1.3 device with a graphics + compute queue family that can present to
/// `surface`.
///
/// # Safety
/// `surface` belongs to `instance`.
unsafe fn pick_device(
    instance: &ash::Instance,
    surface_fns: &ash::khr::surface::Instance,
    surface: vk::SurfaceKHR,
    requirements: &Requirements,
) -> Result<(vk::PhysicalDevice, u32)> {
    // SAFETY: plain queries on the live instance and surface.
    unsafe {
        for pd in instance
            .enumerate_physical_devices()
            .vk("vkEnumeratePhysicalDevices")?
        {
            if instance.get_physical_device_properties(pd).api_version < requirements.api_version {
                continue;
            }
            let families = instance.get_physical_device_queue_family_properties(pd);
            for (i, family) in families.iter().enumerate() {
                let i = i as u32;
                if family.queue_flags.contains(requirements.queue_flags)
                    && surface_fns
                        .get_physical_device_surface_support(pd, i, surface)
                        .unwrap_or(false)
                {
                    return Ok((pd, i));
                }
            }
        }
    }
    Err(HostError::Setup(
        "no Vulkan 1.3 device with a graphics + compute queue that can present".into(),
    ))
}
