//! The instance side of a context: loading the Vulkan loader, creating the instance (with
//! the validation layer and ashlight's messenger when asked), listing the physical devices,
//! and the handles a context is built on with who owns them.

use crate::debug::{self, ValidationCounters};
use crate::error::{DeviceError, Result, VkResultExt};
use crate::requirements::{DeviceFeatures, Requirements};
use crate::selection::AdapterInfo;
use ash::vk;
use std::ffi::{c_char, CStr, CString};
use std::sync::Arc;

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// Which of the context's Vulkan handles it created and therefore destroys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ownership {
    /// The context created (and destroys) the `VkInstance`.
    pub instance: bool,
    /// The context created (and destroys) the `VkDevice`.
    pub device: bool,
}

/// The handles a context is built on and which of them it owns. Dropping it destroys, in
/// this order, the device (when owned), ashlight's messenger (when it made one) and the
/// instance (when owned), then releases the messenger's user data — on a failed build as at
/// the end of [`Shared`]'s teardown. Borrowed handles are never destroyed.
pub(crate) struct Handles {
    pub(crate) entry: ash::Entry,
    pub(crate) instance: ash::Instance,
    pub(crate) physical_device: vk::PhysicalDevice,
    /// Set once the device exists (created, or adopted from the host).
    pub(crate) device: Option<ash::Device>,
    pub(crate) debug_instance: Option<ash::ext::debug_utils::Instance>,
    pub(crate) messenger: vk::DebugUtilsMessengerEXT,
    pub(crate) ownership: Ownership,
    pub(crate) user_data: UserData,
}

impl Handles {
    /// Creates ashlight's own `VK_EXT_debug_utils` messenger on the instance (which must have
    /// the extension enabled). A failure leaves the context without one: names and message
    /// counts are a diagnostic, not a requirement.
    pub(crate) fn create_messenger(&mut self) {
        let debug = ash::ext::debug_utils::Instance::new(&self.entry, &self.instance);
        // SAFETY: the instance has VK_EXT_debug_utils enabled (callers check); the callback
        // and its user data stay valid until the messenger is destroyed in `Drop`.
        match unsafe {
            debug.create_debug_utils_messenger(&debug::messenger_info(self.user_data.ptr()), None)
        } {
            Ok(messenger) => {
                self.messenger = messenger;
                self.debug_instance = Some(debug);
            }
            Err(e) => tracing::warn!("vkCreateDebugUtilsMessengerEXT failed: {e}"),
        }
    }
}

impl Drop for Handles {
    fn drop(&mut self) {
        // SAFETY: reached on a failed build (nothing else uses the handles) or after
        // `Shared::drop` waited for the GPU and destroyed every object ashlight made. Only
        // owned handles are destroyed; the device goes first so that the layer's leak reports
        // still reach the messenger.
        unsafe {
            if let (Some(device), true) = (&self.device, self.ownership.device) {
                device.destroy_device(None);
            }
            if let Some(debug) = &self.debug_instance {
                debug.destroy_debug_utils_messenger(self.messenger, None);
            }
            if self.ownership.instance {
                self.instance.destroy_instance(None);
            }
        }
    }
}

/// The validation counters and the reference to them handed to Vulkan as callback user
/// data (kept as an address so the context stays `Send + Sync`). Released on drop, which
/// [`Handles`] orders after the instance and messenger that could call back with it.
pub(crate) struct UserData {
    pub(crate) counters: Arc<ValidationCounters>,
    pub(crate) address: usize,
}

impl UserData {
    pub(crate) fn new() -> Self {
        let counters = Arc::new(ValidationCounters::default());
        let address = debug::into_user_data(counters.clone()) as usize;
        Self { counters, address }
    }

    pub(crate) fn ptr(&self) -> *const ValidationCounters {
        self.address as *const ValidationCounters
    }
}

impl Drop for UserData {
    fn drop(&mut self) {
        // SAFETY: the pointer came from `into_user_data`; `Handles` drops this field after
        // destroying every instance and messenger that was given it.
        unsafe { debug::release_user_data(self.ptr()) };
    }
}

pub(crate) fn cstr_lossy(
    c: std::result::Result<&CStr, std::ffi::FromBytesUntilNulError>,
) -> String {
    c.map(|c| c.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Loads the Vulkan loader, or says clearly that there is none.
pub(crate) fn load_entry() -> Result<ash::Entry> {
    // SAFETY: loading the system Vulkan loader runs its initialisation; ashlight keeps the
    // `Entry` (and so the library) alive as long as any handle made through it.
    unsafe { ash::Entry::load() }.map_err(|e| DeviceError::NoVulkanDriver {
        detail: e.to_string(),
    })
}

/// Lists the physical devices with what ashlight knows of them, without creating a device.
/// Used by `ashlight devices` and by [`crate::Context::new`].
pub fn enumerate_adapters() -> Result<Vec<AdapterInfo>> {
    let entry = load_entry()?;
    let instance = create_instance(&entry, "ashlight", false, None, &[])?;
    // SAFETY: the instance was just created and is destroyed before returning.
    let result = unsafe { adapters_of(&instance) };
    unsafe { instance.destroy_instance(None) };
    Ok(result?.into_iter().map(|(_, a)| a).collect())
}

pub(crate) fn create_instance(
    entry: &ash::Entry,
    application_name: &str,
    validation: bool,
    user_data: Option<*const ValidationCounters>,
    extra_extensions: &[&'static CStr],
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
    let mut enabled: Vec<&CStr> = if want_debug && has_debug_utils {
        vec![ash::ext::debug_utils::NAME]
    } else {
        vec![]
    };
    for &name in extra_extensions {
        if !extensions
            .iter()
            .any(|e| e.extension_name_as_c_str() == Ok(name))
        {
            return Err(DeviceError::ExtensionMissing {
                name: name.to_string_lossy().into_owned(),
            });
        }
        if !enabled.contains(&name) {
            enabled.push(name);
        }
    }
    let extension_names: Vec<*const c_char> = enabled.iter().map(|e| e.as_ptr()).collect();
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

/// What ashlight knows of one physical device, including what it lacks.
///
/// # Safety
/// `physical_device` belongs to `instance`, a live instance.
pub(crate) unsafe fn adapter_info(
    instance: &ash::Instance,
    physical_device: vk::PhysicalDevice,
    index: usize,
) -> AdapterInfo {
    let properties = instance.get_physical_device_properties(physical_device);
    let modern = properties.api_version >= vk::API_VERSION_1_2;
    let (driver_name, driver_info) = if modern {
        let mut driver = vk::PhysicalDeviceDriverProperties::default();
        let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
        instance.get_physical_device_properties2(physical_device, &mut props2);
        (
            cstr_lossy(driver.driver_name_as_c_str()),
            cstr_lossy(driver.driver_info_as_c_str()),
        )
    } else {
        (String::new(), String::new())
    };
    let features = if modern {
        DeviceFeatures::supported(instance, physical_device)
    } else {
        DeviceFeatures::default()
    };
    AdapterInfo {
        index,
        name: cstr_lossy(properties.device_name_as_c_str()),
        device_type: properties.device_type,
        api_version: properties.api_version,
        driver_name,
        driver_info,
        missing: Requirements::get().missing(properties.api_version, &features, &[]),
    }
}

/// # Safety
/// `instance` is a live instance.
pub(crate) unsafe fn adapters_of(
    instance: &ash::Instance,
) -> Result<Vec<(vk::PhysicalDevice, AdapterInfo)>> {
    let devices = instance
        .enumerate_physical_devices()
        .vk("vkEnumeratePhysicalDevices")?;
    Ok(devices
        .into_iter()
        .enumerate()
        .map(|(index, pd)| (pd, adapter_info(instance, pd, index)))
        .collect())
}
