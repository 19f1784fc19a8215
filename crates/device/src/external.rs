//! A context over a host application's instance and device: what the host hands over
//! ([`ExternalDevice`]), adopting it, and the guard that pauses deferred destruction while
//! the host submits commands that use ashlight's objects.

use crate::context::Context;
use crate::device_setup::{capabilities_of, DeviceCapabilities, DeviceParts, QueueInfo};
use crate::error::{DeviceError, Result};
use crate::instance::{adapter_info, Handles, Ownership, UserData};
use crate::requirements::{DeviceFeatures, Requirements};
use crate::selection::AdapterInfo;
use ash::vk;
use std::ffi::{CStr, CString};
use std::sync::atomic::Ordering;

/// A host application's Vulkan objects for [`Context::from_external`]. ashlight borrows them:
/// it never destroys the instance or the device, and it loads its own function pointers for
/// them (nothing global).
#[derive(Clone)]
pub struct ExternalDevice {
    /// The loader entry points the host's instance was created through. With only a
    /// `vkGetInstanceProcAddr` pointer, use
    /// `ash::Entry::from_static_fn(ash::StaticFn { get_instance_proc_addr })`.
    pub entry: ash::Entry,
    /// The host's instance (created with API version [`ExternalDevice::api_version`]).
    pub instance: vk::Instance,
    /// The physical device `device` was created on.
    pub physical_device: vk::PhysicalDevice,
    /// The host's device.
    pub device: vk::Device,
    /// The family of `queue`; it must support graphics and compute.
    pub queue_family: u32,
    /// The queue ashlight records for and submits to. It is shared with the host; see
    /// [`Context::from_external`] for the rules.
    pub queue: vk::Queue,
    /// The API version the instance was created with (`VkApplicationInfo::apiVersion`);
    /// at least Vulkan 1.3.
    pub api_version: u32,
    /// The instance extensions the host enabled. With `VK_EXT_debug_utils` among them,
    /// ashlight creates its own messenger (see [`Context::validation`]) and names its objects.
    pub enabled_instance_extensions: Vec<CString>,
    /// The device extensions the host enabled. ashlight uses only these.
    pub enabled_extensions: Vec<CString>,
    /// The features the host enabled on `device`. ashlight uses only these.
    pub enabled_features: DeviceFeatures,
}

impl std::fmt::Debug for ExternalDevice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExternalDevice")
            .field("instance", &self.instance)
            .field("physical_device", &self.physical_device)
            .field("device", &self.device)
            .field("queue_family", &self.queue_family)
            .field("queue", &self.queue)
            .field("api_version", &self.api_version)
            .field(
                "enabled_instance_extensions",
                &self.enabled_instance_extensions,
            )
            .field("enabled_extensions", &self.enabled_extensions)
            .field("enabled_features", &self.enabled_features)
            .finish_non_exhaustive()
    }
}

/// Pauses the context's deferred destruction while commands that use ashlight's objects run
/// in a submission ashlight does not make (see [`Context::begin_external_submission`]).
/// Dropping it — once that submission has finished — resumes it.
#[must_use = "deferred destruction resumes as soon as the guard is dropped"]
pub struct ExternalSubmission {
    ctx: Context,
}

impl std::fmt::Debug for ExternalSubmission {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExternalSubmission").finish_non_exhaustive()
    }
}

impl Drop for ExternalSubmission {
    fn drop(&mut self) {
        self.ctx
            .shared
            .external_submissions
            .fetch_sub(1, Ordering::SeqCst);
    }
}

impl Context {
    /// Builds a context over a host application's instance and device (see
    /// [`ExternalDevice`]), for embedding ashlight in an application that already uses
    /// Vulkan. [`Context::requirements`] says what the device must have enabled.
    ///
    /// ashlight creates, and destroys when the last clone of the context goes, only its own
    /// objects: a gpu-allocator allocator, a timeline semaphore, command pools, pipelines,
    /// buffers and images, and a debug messenger when the instance has `VK_EXT_debug_utils`
    /// enabled. [`Context::ownership`] is `{ instance: false, device: false }`: the host's
    /// instance and device are never destroyed, and must outlive the context.
    ///
    /// Validation: ashlight cannot add the validation layer to an instance it did not make.
    /// If the host enabled it, the layer reports on ashlight's calls as on the host's — to
    /// the host's messenger, and, when `VK_EXT_debug_utils` is enabled, also to ashlight's
    /// own, whose counts [`Context::validation`] returns (they then include messages about
    /// the host's objects). Without `VK_EXT_debug_utils` the counters stay at zero.
    ///
    /// The queue is shared: `vkQueueSubmit*` and `vkQueuePresentKHR` on it need external
    /// synchronisation, so the host must not use it concurrently with an ashlight call that
    /// submits; the simplest way is to take [`Context::lock_queue`] around its own submits and
    /// presents. Every ashlight submission signals ashlight's own timeline semaphore (and the
    /// semaphores the caller passes); ashlight waits only on that semaphore, never on the
    /// queue or the device being idle (the one exception is documented on the `ashlight`
    /// `Renderer`'s drop, for a recorded frame the host never released).
    ///
    /// Errors: [`DeviceError::HostRequirementNotEnabled`] naming every required feature,
    /// extension or API version the host did not enable (or its queue's missing
    /// capabilities). Optional features and extensions that are not enabled only turn the
    /// matching [`crate::DeviceCapabilities`] off (e.g. `push_descriptor: false` without
    /// `VK_KHR_push_descriptor`).
    ///
    /// # Safety
    /// - Every handle in `external` is live and valid: `device` was created from
    ///   `physical_device`, which belongs to `instance`; `queue` is a queue of `device` in
    ///   `queue_family`; `entry` holds the loader functions `instance` was created through.
    /// - The extension and feature lists are exactly what the host enabled (or a subset).
    /// - The instance and the device outlive the context and every object made from it, and
    ///   the host keeps to the queue rules above.
    pub unsafe fn from_external(external: ExternalDevice) -> Result<Self> {
        let ExternalDevice {
            entry,
            instance,
            physical_device,
            device,
            queue_family,
            queue,
            api_version,
            enabled_instance_extensions,
            enabled_extensions,
            enabled_features,
        } = external;
        if instance == vk::Instance::null() || device == vk::Device::null() {
            return Err(DeviceError::InvalidArgument(
                "ExternalDevice: null instance or device".into(),
            ));
        }
        // SAFETY: the caller guarantees `instance` was created through `entry` and `device`
        // from it, on `physical_device`.
        let (handles, device) = unsafe {
            adopt_host_handles(
                entry,
                instance,
                physical_device,
                device,
                &enabled_instance_extensions,
            )
        };
        let instance = &handles.instance;
        // SAFETY: the physical device belongs to the instance (caller's guarantee).
        let adapter = unsafe { adapter_info(instance, physical_device, 0) };
        // SAFETY: the physical device belongs to the instance (caller's guarantee).
        let families =
            unsafe { instance.get_physical_device_queue_family_properties(physical_device) };
        let requirements = Requirements::get();
        let offer = HostOffer {
            physical_device,
            api_version,
            features: &enabled_features,
            extensions: enabled_extensions.iter().map(|e| e.as_c_str()).collect(),
            families,
            queue_family,
            queue,
        };
        let missing = offer.missing(&requirements, adapter.api_version);
        if !missing.is_empty() {
            return Err(DeviceError::HostRequirementNotEnabled {
                device: adapter.name,
                missing: missing.join(", "),
            });
        }
        for name in requirements
            .optional_features
            .missing_from(&enabled_features)
        {
            tracing::info!("host device without optional feature {name}: not used");
        }
        // SAFETY: the physical device belongs to the instance (caller's guarantee).
        let parts = unsafe { offer.device_parts(instance, adapter, device) };
        tracing::info!(
            device = %parts.adapter.name,
            queue_family,
            push_descriptor = parts.capabilities.push_descriptor,
            messenger = handles.debug_instance.is_some(),
            "adopted the host's Vulkan device"
        );
        Self::assemble(handles, parts)
    }

    /// Declares that commands using ashlight's objects were (or will be) recorded into a
    /// command buffer someone else submits — the host's, in the `ashlight` crate's
    /// `record_into` — whose completion ashlight's timeline semaphore does not track. Until
    /// the returned guard is dropped, deferred destruction is paused: objects dropped
    /// meanwhile are destroyed only after every guard is gone, so drop it only once that
    /// submission has finished.
    pub fn begin_external_submission(&self) -> ExternalSubmission {
        self.shared
            .external_submissions
            .fetch_add(1, Ordering::SeqCst);
        ExternalSubmission { ctx: self.clone() }
    }
}

/// Loads ashlight's own function tables for the host's `instance` and `device`, and wraps
/// them in [`Handles`] that own neither; creates ashlight's messenger when the host enabled
/// `VK_EXT_debug_utils`. Returns the handles and the device (not yet in the handles).
///
/// # Safety
/// `instance` was created through `entry`, and `device` from it on `physical_device`; both
/// are live.
unsafe fn adopt_host_handles(
    entry: ash::Entry,
    instance: vk::Instance,
    physical_device: vk::PhysicalDevice,
    device: vk::Device,
    enabled_instance_extensions: &[CString],
) -> (Handles, ash::Device) {
    // SAFETY: the caller guarantees `instance` was created through `entry` and `device`
    // from it; the tables hold function pointers for these handles only.
    let instance = unsafe { ash::Instance::load(entry.static_fn(), instance) };
    // SAFETY: as above: `device` was created from `instance`.
    let device = unsafe { ash::Device::load(instance.fp_v1_0(), device) };
    let mut handles = Handles {
        entry,
        instance,
        physical_device,
        device: None,
        debug_instance: None,
        messenger: vk::DebugUtilsMessengerEXT::null(),
        ownership: Ownership {
            instance: false,
            device: false,
        },
        user_data: UserData::new(),
    };
    let has_instance_ext = |name: &CStr| {
        enabled_instance_extensions
            .iter()
            .any(|e| e.as_c_str() == name)
    };
    if has_instance_ext(ash::ext::debug_utils::NAME) {
        handles.create_messenger();
    }
    (handles, device)
}

/// What the host enabled on its device and which queue it hands over, to check against
/// [`Requirements`] and to derive the context's capabilities from.
struct HostOffer<'a> {
    physical_device: vk::PhysicalDevice,
    /// The API version the host's instance was created with.
    api_version: u32,
    features: &'a DeviceFeatures,
    extensions: Vec<&'a CStr>,
    /// The queue families of `physical_device`.
    families: Vec<vk::QueueFamilyProperties>,
    queue_family: u32,
    queue: vk::Queue,
}

impl HostOffer<'_> {
    /// What `requirements` need that the host did not enable, or its queue lacks, on a
    /// device of `device_api_version`; empty when nothing is missing.
    fn missing(&self, requirements: &Requirements, device_api_version: u32) -> Vec<String> {
        let queue_family = self.queue_family;
        let mut missing = requirements.missing(
            self.api_version.min(device_api_version),
            self.features,
            &self.extensions,
        );
        match self.families.get(queue_family as usize) {
            Some(f) if f.queue_flags.contains(requirements.queue_flags) => {}
            Some(_) => missing.push(format!(
                "a graphics and compute queue (family {queue_family} lacks one of them)"
            )),
            None => missing.push(format!("queue family {queue_family} (it does not exist)")),
        }
        if self.queue == vk::Queue::null() {
            missing.push("a queue (the handle is null)".into());
        }
        missing
    }

    /// The capabilities the enabled features and extensions give on this device.
    ///
    /// # Safety
    /// `self.physical_device` belongs to `instance`, a live instance.
    unsafe fn capabilities(&self, instance: &ash::Instance) -> DeviceCapabilities {
        let push_descriptor = self.extensions.contains(&ash::khr::push_descriptor::NAME);
        let stencil_export = self
            .extensions
            .contains(&ash::ext::shader_stencil_export::NAME);
        let swapchain = self.extensions.contains(&ash::khr::swapchain::NAME);
        // SAFETY: the physical device belongs to the instance (caller's guarantee).
        let properties = unsafe { instance.get_physical_device_properties(self.physical_device) };
        capabilities_of(
            &properties,
            self.features,
            push_descriptor,
            stencil_export,
            swapchain,
        )
    }

    /// The adopted `device` (on the device `adapter` describes) with the capabilities the
    /// host enabled and its queue as the only one.
    ///
    /// # Safety
    /// `self.physical_device` belongs to `instance`, a live instance; the host's queue family
    /// exists (checked by [`HostOffer::missing`]).
    unsafe fn device_parts(
        &self,
        instance: &ash::Instance,
        adapter: AdapterInfo,
        device: ash::Device,
    ) -> DeviceParts {
        DeviceParts {
            // SAFETY: the physical device belongs to the instance (caller's guarantee).
            capabilities: unsafe { self.capabilities(instance) },
            graphics: self.graphics_queue(),
            transfer: None,
            adapter,
            device,
        }
    }

    /// The host's queue, as the context's graphics queue; its family exists (checked by
    /// [`HostOffer::missing`]).
    fn graphics_queue(&self) -> QueueInfo {
        QueueInfo {
            family: self.queue_family,
            queue: self.queue,
            timestamp_valid_bits: self.families[self.queue_family as usize].timestamp_valid_bits,
        }
    }
}
