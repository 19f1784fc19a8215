//! [`Context`]: the Vulkan instance, physical device, device, queues and allocator.
//!
//! A context either creates these handles itself ([`Context::new`]) or adopts a host
//! application's ([`Context::from_external`]). Which ones it must destroy is recorded in [`Ownership`], and
//! nothing here assumes more; all device function pointers live in the context's own
//! `ash::Device`, never in globals.

use crate::debug::{self, ValidationCounters};
use crate::deferred::{DeferredQueue, Garbage};
use crate::error::{DeviceError, Result, VkResultExt};
use crate::live::{LiveObjects, ObjectKind};
use crate::requirements::{DeviceFeatures, Requirements};
use crate::selection::{self, AdapterInfo, DeviceSelector};
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use std::ffi::{c_char, CStr, CString};
use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicUsize, Ordering};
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
    /// Instance extensions to enable besides ashlight's own, e.g. those a window surface
    /// needs (`ContextDesc::for_window` with the `window` feature fills them in). Creation
    /// fails with [`DeviceError::ExtensionMissing`] when one is not available.
    pub instance_extensions: Vec<&'static CStr>,
    /// Enable `VK_KHR_swapchain` on the device, for presenting to a window
    /// ([`DeviceCapabilities::swapchain`]). Creation fails with
    /// [`DeviceError::ExtensionMissing`] when the device does not have it.
    pub swapchain: bool,
}

impl Default for ContextDesc {
    /// Validation from `ASHLIGHT_VALIDATION` (on in debug builds), the device from
    /// `ASHLIGHT_DEVICE`.
    fn default() -> Self {
        Self {
            application_name: "ashlight".into(),
            validation: debug::validation_from_env(),
            device: DeviceSelector::from_env(),
            instance_extensions: Vec::new(),
            swapchain: false,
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
    /// `VK_KHR_swapchain` is enabled (asked for with [`ContextDesc::swapchain`], or enabled
    /// by the host of an external device).
    pub swapchain: bool,
}

/// The handles a context is built on and which of them it owns. Dropping it destroys, in
/// this order, the device (when owned), ashlight's messenger (when it made one) and the
/// instance (when owned), then releases the messenger's user data — on a failed build as at
/// the end of [`Shared`]'s teardown. Borrowed handles are never destroyed.
struct Handles {
    entry: ash::Entry,
    instance: ash::Instance,
    physical_device: vk::PhysicalDevice,
    /// Set once the device exists (created, or adopted from the host).
    device: Option<ash::Device>,
    debug_instance: Option<ash::ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    ownership: Ownership,
    user_data: UserData,
}

impl Handles {
    /// Creates ashlight's own `VK_EXT_debug_utils` messenger on the instance (which must have
    /// the extension enabled). A failure leaves the context without one: names and message
    /// counts are a diagnostic, not a requirement.
    fn create_messenger(&mut self) {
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
struct UserData {
    counters: Arc<ValidationCounters>,
    address: usize,
}

impl UserData {
    fn new() -> Self {
        let counters = Arc::new(ValidationCounters::default());
        let address = debug::into_user_data(counters.clone()) as usize;
        Self { counters, address }
    }

    fn ptr(&self) -> *const ValidationCounters {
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

pub(crate) struct Shared {
    pub(crate) device: ash::Device,
    adapter: AdapterInfo,
    capabilities: DeviceCapabilities,
    graphics: QueueInfo,
    transfer: Option<QueueInfo>,
    push_descriptor: Option<ash::khr::push_descriptor::Device>,
    debug_device: Option<ash::ext::debug_utils::Device>,
    /// `vkQueueSubmit` needs the queue externally synchronised; this lock also keeps
    /// timeline values signalled in increasing order.
    pub(crate) queue_lock: Mutex<()>,
    pub(crate) allocator: ManuallyDrop<Mutex<Allocator>>,
    pub(crate) deferred: DeferredQueue,
    /// Every pipeline is created through it (`pipeline_cache.rs`).
    pub(crate) pipeline_cache: vk::PipelineCache,
    /// Held shared while pipelines are created through the cache, alone while data is merged
    /// into it (`vkMergePipelineCaches` needs its destination externally synchronized).
    pub(crate) pipeline_cache_lock: std::sync::RwLock<()>,
    /// Live [`ExternalSubmission`]s: while non-zero, deferred destruction is paused.
    external_submissions: AtomicUsize,
    /// Declared last: dropped after `Shared::drop` has destroyed what ashlight made.
    handles: Handles,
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
    let instance = create_instance(&entry, "ashlight", false, None, &[])?;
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
unsafe fn adapter_info(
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
unsafe fn adapters_of(instance: &ash::Instance) -> Result<Vec<(vk::PhysicalDevice, AdapterInfo)>> {
    let devices = instance
        .enumerate_physical_devices()
        .vk("vkEnumeratePhysicalDevices")?;
    Ok(devices
        .into_iter()
        .enumerate()
        .map(|(index, pd)| (pd, adapter_info(instance, pd, index)))
        .collect())
}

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

/// What the owned and external paths hand to [`Context::assemble`].
struct DeviceParts {
    device: ash::Device,
    adapter: AdapterInfo,
    capabilities: DeviceCapabilities,
    graphics: QueueInfo,
    transfer: Option<QueueInfo>,
}

impl Context {
    /// ashlight's requirements of a device, for a host that creates the device it passes to
    /// [`Context::from_external`].
    pub fn requirements() -> Requirements {
        Requirements::get()
    }

    /// Creates an instance, picks a physical device and creates a headless device on it
    /// (no surface is needed), with the validation layer when `desc.validation` is set.
    pub fn new(desc: ContextDesc) -> Result<Self> {
        let entry = load_entry()?;
        let user_data = UserData::new();
        let instance = create_instance(
            &entry,
            &desc.application_name,
            desc.validation,
            Some(user_data.ptr()),
            &desc.instance_extensions,
        )?;
        let mut handles = Handles {
            entry,
            instance,
            physical_device: vk::PhysicalDevice::null(),
            device: None,
            debug_instance: None,
            messenger: vk::DebugUtilsMessengerEXT::null(),
            ownership: Ownership {
                instance: true,
                device: true,
            },
            user_data,
        };
        handles.create_messenger();
        // From here on an early return drops `handles`, destroying what was made.
        // SAFETY: the instance is live.
        let adapters = unsafe { adapters_of(&handles.instance) }?;
        let infos: Vec<AdapterInfo> = adapters.iter().map(|(_, a)| a.clone()).collect();
        let chosen = selection::choose(&infos, &desc.device)?.clone();
        handles.physical_device = adapters[chosen.index].0;
        tracing::info!(
            device = %chosen.name,
            driver = %chosen.driver_name,
            driver_info = %chosen.driver_info,
            api = %chosen.api_version_string(),
            validation = desc.validation,
            "Vulkan device chosen"
        );
        // SAFETY: the physical device belongs to the instance and meets the requirements
        // (`choose` only returns devices with nothing missing).
        let parts = unsafe {
            create_device(
                &handles.instance,
                handles.physical_device,
                chosen,
                desc.swapchain,
            )
        }?;
        Self::assemble(handles, parts)
    }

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
    /// matching [`DeviceCapabilities`] off (e.g. `push_descriptor: false` without
    /// `VK_KHR_push_descriptor`).
    ///
    /// # Safety
    /// - Every handle in `external` is live and valid: `device` was created from
    ///   `physical_device`, which belongs to `instance`; `queue` is a queue of `device` in
    ///   `queue_family`; `entry` holds the loader functions `instance` was created through.
    /// - The extension and feature lists are exactly what the host enabled (or a subset).
    /// - The instance and the device outlive the context and every object made from it, and
    ///   the host keeps to the queue rules above.
    #[expect(clippy::too_many_lines, reason = "to be split")]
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
        // from it; the tables hold function pointers for these handles only.
        let instance = unsafe { ash::Instance::load(entry.static_fn(), instance) };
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
        let instance = &handles.instance;
        // SAFETY: the physical device belongs to the instance (caller's guarantee).
        let adapter = unsafe { adapter_info(instance, physical_device, 0) };
        let families =
            unsafe { instance.get_physical_device_queue_family_properties(physical_device) };
        let requirements = Requirements::get();
        let extensions: Vec<&CStr> = enabled_extensions.iter().map(|e| e.as_c_str()).collect();
        let mut missing = requirements.missing(
            api_version.min(adapter.api_version),
            &enabled_features,
            &extensions,
        );
        match families.get(queue_family as usize) {
            Some(f) if f.queue_flags.contains(requirements.queue_flags) => {}
            Some(_) => missing.push(format!(
                "a graphics and compute queue (family {queue_family} lacks one of them)"
            )),
            None => missing.push(format!("queue family {queue_family} (it does not exist)")),
        }
        if queue == vk::Queue::null() {
            missing.push("a queue (the handle is null)".into());
        }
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
        let push_descriptor = extensions.contains(&ash::khr::push_descriptor::NAME);
        let stencil_export = extensions.contains(&ash::ext::shader_stencil_export::NAME);
        let swapchain = extensions.contains(&ash::khr::swapchain::NAME);
        // SAFETY: the physical device belongs to the instance.
        let properties = unsafe { instance.get_physical_device_properties(physical_device) };
        let parts = DeviceParts {
            capabilities: capabilities_of(
                &properties,
                &enabled_features,
                push_descriptor,
                stencil_export,
                swapchain,
            ),
            graphics: QueueInfo {
                family: queue_family,
                queue,
                timestamp_valid_bits: families[queue_family as usize].timestamp_valid_bits,
            },
            transfer: None,
            adapter,
            device,
        };
        tracing::info!(
            device = %parts.adapter.name,
            queue_family,
            push_descriptor,
            messenger = handles.debug_instance.is_some(),
            "adopted the host's Vulkan device"
        );
        Self::assemble(handles, parts)
    }

    /// The setup both paths share once a device exists: the allocator, the deferred
    /// destruction queue with its timeline semaphore, and the extension loaders. A failure
    /// drops `handles`, which destroys the owned handles only.
    fn assemble(mut handles: Handles, parts: DeviceParts) -> Result<Self> {
        let DeviceParts {
            device,
            adapter,
            capabilities,
            graphics,
            transfer,
        } = parts;
        handles.device = Some(device.clone());
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: handles.instance.clone(),
            device: device.clone(),
            physical_device: handles.physical_device,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })
        .map_err(|source| DeviceError::Allocation {
            what: "allocator".into(),
            source,
        })?;
        // On failure the allocator (which owns no Vulkan memory yet) drops first.
        let deferred = DeferredQueue::new(&device)?;
        let debug_device = handles
            .debug_instance
            .is_some()
            .then(|| ash::ext::debug_utils::Device::new(&handles.instance, &device));
        let push_descriptor = capabilities
            .push_descriptor
            .then(|| ash::khr::push_descriptor::Device::new(&handles.instance, &device));
        let pipeline_cache = match crate::pipeline_cache::create(&device) {
            Ok(cache) => cache,
            Err(e) => {
                // SAFETY: the semaphore is unused; nothing else was made on the device yet.
                unsafe { deferred.destroy_semaphore(&device) };
                return Err(e);
            }
        };
        Ok(Context {
            shared: Arc::new(Shared {
                device,
                adapter,
                capabilities,
                graphics,
                transfer,
                push_descriptor,
                debug_device,
                queue_lock: Mutex::new(()),
                allocator: ManuallyDrop::new(Mutex::new(allocator)),
                deferred,
                pipeline_cache,
                pipeline_cache_lock: std::sync::RwLock::new(()),
                external_submissions: AtomicUsize::new(0),
                handles,
            }),
        })
    }

    /// The `ash` entry (loader functions).
    pub fn entry(&self) -> &ash::Entry {
        &self.shared.handles.entry
    }

    /// The instance and its function pointers.
    pub fn instance(&self) -> &ash::Instance {
        &self.shared.handles.instance
    }

    /// The device and its function pointers (loaded for this device only).
    pub fn device(&self) -> &ash::Device {
        &self.shared.device
    }

    /// The physical device.
    pub fn physical_device(&self) -> vk::PhysicalDevice {
        self.shared.handles.physical_device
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

    /// A separate transfer-only queue, when the device has one (never for an external
    /// device: ashlight uses only the queue it is given).
    pub fn transfer_queue(&self) -> Option<QueueInfo> {
        self.shared.transfer
    }

    /// The `VK_KHR_push_descriptor` functions, when enabled.
    pub fn push_descriptor(&self) -> Option<&ash::khr::push_descriptor::Device> {
        self.shared.push_descriptor.as_ref()
    }

    /// Which handles this context created and destroys.
    pub fn ownership(&self) -> Ownership {
        self.shared.handles.ownership
    }

    /// The validation counters. They outlive the context: keep a clone, drop the context
    /// (the layer reports leaked objects then) and check them afterwards.
    pub fn validation(&self) -> Arc<ValidationCounters> {
        self.shared.handles.user_data.counters.clone()
    }

    /// Takes the lock ashlight holds around every `vkQueueSubmit2` on the graphics queue.
    /// A host sharing the queue ([`Context::from_external`]) holds it around its own submits
    /// and presents on that queue, so they never race with ashlight's. Do not call an
    /// ashlight function that submits while holding it (it would deadlock).
    pub fn lock_queue(&self) -> MutexGuard<'_, ()> {
        self.shared
            .queue_lock
            .lock()
            .unwrap_or_else(|p| p.into_inner())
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

    /// Whether an [`ExternalSubmission`] guard is alive (deferred destruction paused).
    pub(crate) fn garbage_held(&self) -> bool {
        self.shared.external_submissions.load(Ordering::SeqCst) > 0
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

    /// Counts an object ashlight just created (see [`Context::live_objects`]).
    pub(crate) fn created(&self, kind: ObjectKind) {
        self.shared.deferred.live.created(kind);
    }

    /// Counts an object destroyed without the deferred queue (which counts its own).
    pub(crate) fn destroyed(&self, kind: ObjectKind) {
        self.shared.deferred.live.destroyed(kind);
    }

    /// The Vulkan objects this context has created and not destroyed yet, by kind (those
    /// dropped and waiting for the GPU included), and gpu-allocator's memory. A loop that
    /// renders frame after frame should hold the same after each frame once warm: compare
    /// two snapshots taken after [`Context::wait_idle`].
    pub fn live_objects(&self) -> LiveObjects {
        let report = self.allocator().generate_report();
        LiveObjects {
            counts: self.shared.deferred.live.snapshot(),
            pending_destruction: self.shared.deferred.pending_count(),
            memory_blocks: report.blocks.len() as u64,
            allocations: report.allocations.len() as u64,
            memory_bytes: report.total_capacity_bytes,
        }
    }
}

/// The capabilities a device with `properties` and the `enabled` features offers.
fn capabilities_of(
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
unsafe fn create_device(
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

impl Drop for Shared {
    fn drop(&mut self) {
        // SAFETY: this is the last reference to the context: every resource made from it is
        // already dropped (they hold the context, as does every `ExternalSubmission`), so
        // after the GPU finishes ashlight's submitted work nothing uses these objects any
        // more. The handles themselves are destroyed (if owned) when `handles` drops next.
        unsafe {
            self.deferred.wait_all(&self.device);
            self.deferred.destroy_all(
                &self.device,
                &mut self.allocator.lock().unwrap_or_else(|p| p.into_inner()),
            );
            ManuallyDrop::drop(&mut self.allocator);
            self.deferred.destroy_semaphore(&self.device);
            self.device
                .destroy_pipeline_cache(self.pipeline_cache, None);
        }
    }
}
