//! [`Context`]: the Vulkan instance, physical device, device, queues and allocator.
//!
//! A context either creates these handles itself ([`Context::new`]) or adopts a host
//! application's ([`Context::from_external`]). Which ones it must destroy is recorded in [`Ownership`], and
//! nothing here assumes more; all device function pointers live in the context's own
//! `ash::Device`, never in globals.

use crate::debug::{self, ValidationCounters};
use crate::deferred::{DeferredQueue, Garbage};
use crate::device_setup::{create_device, DeviceCapabilities, DeviceParts, QueueInfo};
use crate::error::{DeviceError, Result};
use crate::instance::{adapters_of, create_instance, load_entry, Handles, Ownership, UserData};
use crate::live::{LiveObjects, ObjectKind};
use crate::pipeline_cache::{self, PipelineCache};
use crate::requirements::Requirements;
use crate::selection::{self, AdapterInfo, DeviceSelector};
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use std::ffi::{CStr, CString};
use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, RwLockReadGuard};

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
    pipeline_cache: PipelineCache,
    /// Live [`ExternalSubmission`]s: while non-zero, deferred destruction is paused.
    pub(crate) external_submissions: AtomicUsize,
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

    /// The setup both paths share once a device exists: the allocator, the deferred
    /// destruction queue with its timeline semaphore, and the extension loaders. A failure
    /// drops `handles`, which destroys the owned handles only.
    pub(crate) fn assemble(mut handles: Handles, parts: DeviceParts) -> Result<Self> {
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
        let pipeline_cache = match PipelineCache::new(&device) {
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

impl Context {
    /// The pipeline cache every pipeline of this context is created through, and a shared
    /// hold on it to keep while creating (several threads may create at once; merging data
    /// into it waits for them).
    pub(crate) fn pipeline_cache(&self) -> (vk::PipelineCache, RwLockReadGuard<'_, ()>) {
        self.shared.pipeline_cache.hold()
    }

    /// This device's properties (vendor, device, `pipelineCacheUUID`).
    fn device_properties(&self) -> vk::PhysicalDeviceProperties {
        // SAFETY: the physical device is live.
        unsafe {
            self.instance()
                .get_physical_device_properties(self.physical_device())
        }
    }

    /// Names this device and driver for a cache file: vendor and device IDs and the
    /// driver's `pipelineCacheUUID`, in hex (data saved by another pairing does not load).
    pub fn pipeline_cache_id(&self) -> String {
        pipeline_cache::cache_id(&self.device_properties())
    }

    /// What the pipeline cache holds now, to store for a later context
    /// ([`Context::merge_pipeline_cache_data`]). Some drivers keep nothing but the header
    /// (lavapipe before Mesa 23.1).
    pub fn pipeline_cache_data(&self) -> Result<Vec<u8>> {
        self.shared.pipeline_cache.data(self.device())
    }

    /// Adds pipeline-cache data a context on this device saved before. Returns `false`, and
    /// adds nothing, when the data's header is not this device's and driver's (the reason is
    /// logged); callers should have checked the data's integrity (see `pipeline_cache.rs`).
    pub fn merge_pipeline_cache_data(&self, data: &[u8]) -> Result<bool> {
        self.shared.pipeline_cache.merge(
            self.device(),
            &self.device_properties(),
            &self.shared.deferred.live,
            data,
        )
    }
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
            self.pipeline_cache.destroy(&self.device);
        }
    }
}
