//! [`Context`]: the Vulkan instance, physical device, device, queues and allocator.
//!
//! A context either creates these handles itself ([`Context::new`]) or, in a later step,
//! adopts a host application's. Which ones it must destroy is recorded in [`Ownership`], and
//! nothing here assumes more; all device function pointers live in the context's own
//! `ash::Device`, never in globals.

use crate::debug::{self, ValidationCounters};
use crate::deferred::{DeferredQueue, Garbage};
use crate::error::{DeviceError, Result, VkResultExt};
use crate::selection::{self, AdapterInfo, DeviceSelector};
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use std::ffi::{c_char, CStr, CString};
use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex, MutexGuard};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// How to create a [`Context`].
#[derive(Clone, Debug)]
pub struct ContextDesc {
    /// The application name reported to the driver.
    pub application_name: String,
    /// Enable `VK_LAYER_KHRONOS_validation` with synchronization validation.
    pub validation: bool,
    /// Which physical device to use.
    pub device: DeviceSelector,
}

impl Default for ContextDesc {
    /// Validation from `ASHLIGHT_VALIDATION` (on in debug builds), the device from
    /// `ASHLIGHT_DEVICE`.
    fn default() -> Self {
        Self {
            application_name: "ashlight".into(),
            validation: debug::validation_from_env(),
            device: DeviceSelector::from_env(),
        }
    }
}

impl ContextDesc {
    /// The description every GPU test uses: validation and synchronization validation on
    /// regardless of the environment, the device from `ASHLIGHT_DEVICE`.
    pub fn for_tests() -> Self {
        Self {
            validation: true,
            ..Self::default()
        }
    }
}

/// Which of the context's Vulkan handles it created and therefore destroys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ownership {
    /// The context created (and destroys) the `VkInstance`.
    pub instance: bool,
    /// The context created (and destroys) the `VkDevice`.
    pub device: bool,
}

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
    /// Nanoseconds per timestamp tick.
    pub timestamp_period_ns: f32,
    /// The device's push-constant limit in bytes.
    pub max_push_constants_size: u32,
    /// Colour sample counts supported for framebuffers.
    pub framebuffer_color_sample_counts: vk::SampleCountFlags,
}

pub(crate) struct Shared {
    pub(crate) entry: ash::Entry,
    pub(crate) instance: ash::Instance,
    pub(crate) physical_device: vk::PhysicalDevice,
    pub(crate) device: ash::Device,
    pub(crate) adapter: AdapterInfo,
    pub(crate) capabilities: DeviceCapabilities,
    pub(crate) graphics: QueueInfo,
    pub(crate) transfer: Option<QueueInfo>,
    pub(crate) push_descriptor: Option<ash::khr::push_descriptor::Device>,
    debug_instance: Option<ash::ext::debug_utils::Instance>,
    pub(crate) debug_device: Option<ash::ext::debug_utils::Device>,
    messenger: vk::DebugUtilsMessengerEXT,
    counters: Arc<ValidationCounters>,
    /// The `Arc` reference handed to Vulkan as callback user data, as an address.
    user_data: usize,
    ownership: Ownership,
    /// `vkQueueSubmit` needs the queue externally synchronised; this lock also keeps
    /// timeline values signalled in increasing order.
    pub(crate) queue_lock: Mutex<()>,
    pub(crate) allocator: ManuallyDrop<Mutex<Allocator>>,
    pub(crate) deferred: DeferredQueue,
}

/// The Vulkan context: instance, device, queues, memory and deferred destruction.
///
/// Cheap to clone (a reference count). Resources created from it keep it alive, so the
/// device outlives every buffer and image; the last clone to go waits for the GPU and
/// destroys what ashlight created — and nothing it merely borrowed.
#[derive(Clone)]
pub struct Context {
    pub(crate) shared: Arc<Shared>,
}

impl std::fmt::Debug for Context {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Context")
            .field("device", &self.shared.adapter.name)
            .field("driver", &self.shared.adapter.driver_info)
            .finish_non_exhaustive()
    }
}

fn cstr_lossy(c: std::result::Result<&CStr, std::ffi::FromBytesUntilNulError>) -> String {
    c.map(|c| c.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Loads the Vulkan loader, or says clearly that there is none.
fn load_entry() -> Result<ash::Entry> {
    // SAFETY: loading the system Vulkan loader runs its initialisation; ashlight keeps the
    // `Entry` (and so the library) alive as long as any handle made through it.
    unsafe { ash::Entry::load() }.map_err(|e| DeviceError::NoVulkanDriver {
        detail: e.to_string(),
    })
}

/// Lists the physical devices with what ashlight knows of them, without creating a device.
/// Used by `ashlight devices` and by [`Context::new`].
pub fn enumerate_adapters() -> Result<Vec<AdapterInfo>> {
    let entry = load_entry()?;
    let instance = create_instance(&entry, "ashlight", false, None)?;
    // SAFETY: the instance was just created and is destroyed before returning.
    let result = unsafe { adapters_of(&instance) };
    unsafe { instance.destroy_instance(None) };
    Ok(result?.into_iter().map(|(_, a)| a).collect())
}

fn create_instance(
    entry: &ash::Entry,
    application_name: &str,
    validation: bool,
    user_data: Option<*const ValidationCounters>,
) -> Result<ash::Instance> {
    // SAFETY: plain queries on a loaded entry.
    let version = unsafe { entry.try_enumerate_instance_version() }
        .vk("vkEnumerateInstanceVersion")?
        .unwrap_or(vk::API_VERSION_1_0);
    if version < vk::API_VERSION_1_3 {
        return Err(DeviceError::UnsuitableDevice {
            device: "the Vulkan loader".into(),
            missing: "Vulkan 1.3".into(),
        });
    }
    let layers = unsafe { entry.enumerate_instance_layer_properties() }
        .vk("vkEnumerateInstanceLayerProperties")?;
    let extensions = unsafe { entry.enumerate_instance_extension_properties(None) }
        .vk("vkEnumerateInstanceExtensionProperties")?;
    let has_layer = layers
        .iter()
        .any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER));
    let has_debug_utils = extensions
        .iter()
        .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::debug_utils::NAME));
    if validation && !has_layer {
        return Err(DeviceError::ValidationLayerMissing);
    }
    let want_debug = user_data.is_some();
    if want_debug && !has_debug_utils && validation {
        return Err(DeviceError::ExtensionMissing {
            name: "VK_EXT_debug_utils".into(),
        });
    }
    let app_name = CString::new(application_name.replace('\0', "")).unwrap_or_default();
    let app = vk::ApplicationInfo::default()
        .application_name(&app_name)
        .engine_name(c"ashlight")
        .engine_version(vk::make_api_version(0, 0, 1, 0))
        .api_version(vk::API_VERSION_1_3);
    let layer_names: Vec<*const c_char> = if validation {
        vec![VALIDATION_LAYER.as_ptr()]
    } else {
        vec![]
    };
    let extension_names: Vec<*const c_char> = if want_debug && has_debug_utils {
        vec![ash::ext::debug_utils::NAME.as_ptr()]
    } else {
        vec![]
    };
    let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
    let mut messenger = user_data.map(debug::messenger_info);
    let mut info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_layer_names(&layer_names)
        .enabled_extension_names(&extension_names);
    if validation {
        info = info.push_next(&mut features);
    }
    if let (Some(m), true) = (messenger.as_mut(), has_debug_utils) {
        info = info.push_next(m);
    }
    // SAFETY: every pointer in `info` refers to locals that outlive the call.
    unsafe { entry.create_instance(&info, None) }.map_err(|result| match result {
        vk::Result::ERROR_INCOMPATIBLE_DRIVER => DeviceError::NoVulkanDriver {
            detail: "vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER".into(),
        },
        result => DeviceError::Vulkan {
            call: "vkCreateInstance",
            result,
        },
    })
}

/// What ashlight requires of a device and does not find, by name.
///
/// # Safety
/// `physical_device` belongs to `instance`.
unsafe fn missing_requirements(
    instance: &ash::Instance,
    physical_device: vk::PhysicalDevice,
    api_version: u32,
) -> Vec<String> {
    let mut missing = Vec::new();
    if api_version < vk::API_VERSION_1_3 {
        missing.push("Vulkan 1.3".to_owned());
        return missing;
    }
    let mut v12 = vk::PhysicalDeviceVulkan12Features::default();
    let mut v13 = vk::PhysicalDeviceVulkan13Features::default();
    let mut features = vk::PhysicalDeviceFeatures2::default()
        .push_next(&mut v12)
        .push_next(&mut v13);
    instance.get_physical_device_features2(physical_device, &mut features);
    if v13.synchronization2 == vk::FALSE {
        missing.push("synchronization2".into());
    }
    if v13.dynamic_rendering == vk::FALSE {
        missing.push("dynamicRendering".into());
    }
    if v12.timeline_semaphore == vk::FALSE {
        missing.push("timelineSemaphore".into());
    }
    missing
}

/// # Safety
/// `instance` is a live instance.
unsafe fn adapters_of(instance: &ash::Instance) -> Result<Vec<(vk::PhysicalDevice, AdapterInfo)>> {
    let devices = instance
        .enumerate_physical_devices()
        .vk("vkEnumeratePhysicalDevices")?;
    let mut out = Vec::with_capacity(devices.len());
    for (index, pd) in devices.into_iter().enumerate() {
        let properties = instance.get_physical_device_properties(pd);
        let (driver_name, driver_info) = if properties.api_version >= vk::API_VERSION_1_2 {
            let mut driver = vk::PhysicalDeviceDriverProperties::default();
            let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
            instance.get_physical_device_properties2(pd, &mut props2);
            (
                cstr_lossy(driver.driver_name_as_c_str()),
                cstr_lossy(driver.driver_info_as_c_str()),
            )
        } else {
            (String::new(), String::new())
        };
        out.push((
            pd,
            AdapterInfo {
                index,
                name: cstr_lossy(properties.device_name_as_c_str()),
                device_type: properties.device_type,
                api_version: properties.api_version,
                driver_name,
                driver_info,
                missing: missing_requirements(instance, pd, properties.api_version),
            },
        ));
    }
    Ok(out)
}

impl Context {
    /// Creates an instance, picks a physical device and creates a headless device on it
    /// (no surface is needed), with the validation layer when `desc.validation` is set.
    pub fn new(desc: ContextDesc) -> Result<Self> {
        let entry = load_entry()?;
        let counters = Arc::new(ValidationCounters::default());
        let user_data = debug::into_user_data(counters.clone());
        let built = Self::build(entry, &desc, counters, user_data);
        if built.is_err() {
            // SAFETY: on failure every instance/messenger made with the pointer is gone.
            unsafe { debug::release_user_data(user_data) };
        }
        built
    }

    fn build(
        entry: ash::Entry,
        desc: &ContextDesc,
        counters: Arc<ValidationCounters>,
        user_data: *const ValidationCounters,
    ) -> Result<Self> {
        let instance = create_instance(
            &entry,
            &desc.application_name,
            desc.validation,
            Some(user_data),
        )?;
        // From here on, failures must destroy the instance.
        let guard = InstanceGuard(Some(instance.clone()));
        let debug_instance = ash::ext::debug_utils::Instance::new(&entry, &instance);
        // SAFETY: the create-info's callback and user data stay valid until the messenger is
        // destroyed in `Shared::drop`.
        let messenger = unsafe {
            debug_instance.create_debug_utils_messenger(&debug::messenger_info(user_data), None)
        }
        .unwrap_or(vk::DebugUtilsMessengerEXT::null());
        let result = (|| {
            // SAFETY: `instance` is live.
            let adapters = unsafe { adapters_of(&instance) }?;
            let infos: Vec<AdapterInfo> = adapters.iter().map(|(_, a)| a.clone()).collect();
            let chosen = selection::choose(&infos, &desc.device)?.clone();
            let physical_device = adapters[chosen.index].0;
            tracing::info!(
                device = %chosen.name,
                driver = %chosen.driver_name,
                driver_info = %chosen.driver_info,
                api = %chosen.api_version_string(),
                validation = desc.validation,
                "Vulkan device chosen"
            );
            // SAFETY: `physical_device` belongs to `instance`.
            unsafe { create_device(&instance, physical_device, &chosen) }
                .map(|d| (physical_device, chosen, d))
        })();
        let (physical_device, adapter, made) = match result {
            Ok(v) => v,
            Err(e) => {
                if messenger != vk::DebugUtilsMessengerEXT::null() {
                    unsafe { debug_instance.destroy_debug_utils_messenger(messenger, None) };
                }
                return Err(e);
            }
        };
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.clone(),
            device: made.device.clone(),
            physical_device,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })
        .map_err(|source| DeviceError::Allocation {
            what: "allocator".into(),
            source,
        });
        let allocator = match allocator {
            Ok(a) => a,
            Err(e) => {
                unsafe {
                    made.device.destroy_device(None);
                    if messenger != vk::DebugUtilsMessengerEXT::null() {
                        debug_instance.destroy_debug_utils_messenger(messenger, None);
                    }
                }
                return Err(e);
            }
        };
        let deferred = match DeferredQueue::new(&made.device) {
            Ok(d) => d,
            Err(e) => {
                drop(allocator);
                unsafe {
                    made.device.destroy_device(None);
                    if messenger != vk::DebugUtilsMessengerEXT::null() {
                        debug_instance.destroy_debug_utils_messenger(messenger, None);
                    }
                }
                return Err(e);
            }
        };
        std::mem::forget(guard);
        let debug_device = (messenger != vk::DebugUtilsMessengerEXT::null())
            .then(|| ash::ext::debug_utils::Device::new(&instance, &made.device));
        let push_descriptor = made
            .capabilities
            .push_descriptor
            .then(|| ash::khr::push_descriptor::Device::new(&instance, &made.device));
        Ok(Context {
            shared: Arc::new(Shared {
                entry,
                instance,
                physical_device,
                device: made.device,
                adapter,
                capabilities: made.capabilities,
                graphics: made.graphics,
                transfer: made.transfer,
                push_descriptor,
                debug_instance: (messenger != vk::DebugUtilsMessengerEXT::null())
                    .then_some(debug_instance),
                debug_device,
                messenger,
                counters,
                user_data: user_data as usize,
                ownership: Ownership {
                    instance: true,
                    device: true,
                },
                queue_lock: Mutex::new(()),
                allocator: ManuallyDrop::new(Mutex::new(allocator)),
                deferred,
            }),
        })
    }

    /// The `ash` entry (loader functions).
    pub fn entry(&self) -> &ash::Entry {
        &self.shared.entry
    }

    /// The instance and its function pointers.
    pub fn instance(&self) -> &ash::Instance {
        &self.shared.instance
    }

    /// The device and its function pointers (loaded for this device only).
    pub fn device(&self) -> &ash::Device {
        &self.shared.device
    }

    /// The physical device.
    pub fn physical_device(&self) -> vk::PhysicalDevice {
        self.shared.physical_device
    }

    /// The chosen device's name, type, driver name and driver info.
    pub fn adapter(&self) -> &AdapterInfo {
        &self.shared.adapter
    }

    /// Optional capabilities that were probed and enabled.
    pub fn capabilities(&self) -> &DeviceCapabilities {
        &self.shared.capabilities
    }

    /// The graphics + compute queue.
    pub fn graphics_queue(&self) -> QueueInfo {
        self.shared.graphics
    }

    /// A separate transfer-only queue, when the device has one.
    pub fn transfer_queue(&self) -> Option<QueueInfo> {
        self.shared.transfer
    }

    /// The `VK_KHR_push_descriptor` functions, when enabled.
    pub fn push_descriptor(&self) -> Option<&ash::khr::push_descriptor::Device> {
        self.shared.push_descriptor.as_ref()
    }

    /// Which handles this context created and destroys.
    pub fn ownership(&self) -> Ownership {
        self.shared.ownership
    }

    /// The validation counters. They outlive the context: keep a clone, drop the context
    /// (the layer reports leaked objects then) and check them afterwards.
    pub fn validation(&self) -> Arc<ValidationCounters> {
        self.shared.counters.clone()
    }

    pub(crate) fn allocator(&self) -> MutexGuard<'_, Allocator> {
        // A panic while holding the lock leaves the allocator consistent (gpu-allocator
        // updates its bookkeeping before returning), so a poisoned lock is still usable.
        self.shared
            .allocator
            .lock()
            .unwrap_or_else(|poison| poison.into_inner())
    }

    /// Names a Vulkan object for validation messages and debuggers (no-op without
    /// debug utils).
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(debug) = &self.shared.debug_device else {
            return;
        };
        let Ok(name) = CString::new(name.replace('\0', "")) else {
            return;
        };
        let info = vk::DebugUtilsObjectNameInfoEXT::default()
            .object_handle(handle)
            .object_name(&name);
        // SAFETY: `handle` is a live object of this device (callers name what they create).
        let _ = unsafe { debug.set_debug_utils_object_name(&info) };
    }

    /// Queues an object for destruction once the GPU has finished all work submitted so far.
    pub(crate) fn defer(&self, garbage: Garbage) {
        self.shared.deferred.push(garbage);
    }
}

/// Destroys a half-built context's instance on early return.
struct InstanceGuard(Option<ash::Instance>);

impl Drop for InstanceGuard {
    fn drop(&mut self) {
        if let Some(instance) = self.0.take() {
            // SAFETY: reached only on a failed build, when nothing else uses the instance.
            unsafe { instance.destroy_instance(None) };
        }
    }
}

struct MadeDevice {
    device: ash::Device,
    capabilities: DeviceCapabilities,
    graphics: QueueInfo,
    transfer: Option<QueueInfo>,
}

/// Creates the logical device with ashlight's required features and the optional ones the
/// device offers.
///
/// # Safety
/// `physical_device` belongs to `instance` and satisfies `adapter.missing.is_empty()`.
unsafe fn create_device(
    instance: &ash::Instance,
    physical_device: vk::PhysicalDevice,
    adapter: &AdapterInfo,
) -> Result<MadeDevice> {
    let families = instance.get_physical_device_queue_family_properties(physical_device);
    let gc = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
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
    let push_descriptor = has_ext(ash::khr::push_descriptor::NAME);
    let mut extensions: Vec<*const c_char> = Vec::new();
    if push_descriptor {
        extensions.push(ash::khr::push_descriptor::NAME.as_ptr());
    }

    let supported = instance.get_physical_device_features(physical_device);
    let properties = instance.get_physical_device_properties(physical_device);
    let core = vk::PhysicalDeviceFeatures::default()
        .sampler_anisotropy(supported.sampler_anisotropy == vk::TRUE)
        .fill_mode_non_solid(supported.fill_mode_non_solid == vk::TRUE)
        .depth_clamp(supported.depth_clamp == vk::TRUE)
        .depth_bias_clamp(supported.depth_bias_clamp == vk::TRUE)
        .image_cube_array(supported.image_cube_array == vk::TRUE)
        .shader_storage_image_write_without_format(
            supported.shader_storage_image_write_without_format == vk::TRUE,
        );
    let mut v12 = vk::PhysicalDeviceVulkan12Features::default().timeline_semaphore(true);
    let mut v13 = vk::PhysicalDeviceVulkan13Features::default()
        .synchronization2(true)
        .dynamic_rendering(true);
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
    let limits = properties.limits;
    Ok(MadeDevice {
        capabilities: DeviceCapabilities {
            push_descriptor,
            max_anisotropy: (supported.sampler_anisotropy == vk::TRUE)
                .then_some(limits.max_sampler_anisotropy),
            wireframe: supported.fill_mode_non_solid == vk::TRUE,
            timestamp_period_ns: limits.timestamp_period,
            max_push_constants_size: limits.max_push_constants_size,
            framebuffer_color_sample_counts: limits.framebuffer_color_sample_counts,
        },
        graphics: queue(graphics_family),
        transfer: transfer_family.map(queue),
        device,
    })
}

impl Drop for Shared {
    fn drop(&mut self) {
        // SAFETY: this is the last reference to the context: every resource made from it is
        // already dropped (they hold the context), so after the GPU finishes the submitted
        // work nothing uses these objects any more.
        unsafe {
            self.deferred.wait_all(&self.device);
            self.deferred.destroy_all(
                &self.device,
                &mut self.allocator.lock().unwrap_or_else(|p| p.into_inner()),
            );
            ManuallyDrop::drop(&mut self.allocator);
            self.deferred.destroy_semaphore(&self.device);
            if self.ownership.device {
                self.device.destroy_device(None);
            }
            if let Some(debug) = &self.debug_instance {
                debug.destroy_debug_utils_messenger(self.messenger, None);
            }
            if self.ownership.instance {
                self.instance.destroy_instance(None);
            }
            debug::release_user_data(self.user_data as *const ValidationCounters);
        }
    }
}
