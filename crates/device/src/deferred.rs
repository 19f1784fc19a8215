//! Deferred destruction on a timeline semaphore.
//!
//! Every submission the context makes signals the next value of one timeline semaphore.
//! An object dropped by its owner is tagged with the last value submitted at that moment
//! and destroyed only once the semaphore has reached it — the GPU can no longer be using it.

use crate::error::{DeviceError, Result, VkResultExt};
use crate::live::{LiveCounters, ObjectKind};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, Allocator};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Duration;

/// How long any wait for the GPU may take before it is reported as an error rather than
/// hanging the process.
pub const GPU_TIMEOUT: Duration = Duration::from_secs(120);

/// An object waiting for the GPU to finish with it.
pub(crate) enum Garbage {
    Buffer(vk::Buffer, Allocation),
    Image(vk::Image, Allocation),
    ImageView(vk::ImageView),
    Sampler(vk::Sampler),
    Pipeline(vk::Pipeline),
    PipelineLayout(vk::PipelineLayout),
    DescriptorSetLayout(vk::DescriptorSetLayout),
    CommandPool(vk::CommandPool),
    QueryPool(vk::QueryPool),
}

impl Garbage {
    /// What kind of object it is.
    fn kind(&self) -> ObjectKind {
        match self {
            Garbage::Buffer(..) => ObjectKind::Buffer,
            Garbage::Image(..) => ObjectKind::Image,
            Garbage::ImageView(_) => ObjectKind::ImageView,
            Garbage::Sampler(_) => ObjectKind::Sampler,
            Garbage::Pipeline(_) => ObjectKind::Pipeline,
            Garbage::PipelineLayout(_) => ObjectKind::PipelineLayout,
            Garbage::DescriptorSetLayout(_) => ObjectKind::DescriptorSetLayout,
            Garbage::CommandPool(_) => ObjectKind::CommandPool,
            Garbage::QueryPool(_) => ObjectKind::QueryPool,
        }
    }

    /// # Safety
    /// The object belongs to `device` and the GPU no longer uses it.
    unsafe fn destroy(self, device: &ash::Device, allocator: &mut Allocator) {
        match self {
            Garbage::Buffer(b, a) => {
                device.destroy_buffer(b, None);
                let _ = allocator.free(a);
            }
            Garbage::Image(i, a) => {
                device.destroy_image(i, None);
                let _ = allocator.free(a);
            }
            Garbage::ImageView(v) => device.destroy_image_view(v, None),
            Garbage::Sampler(s) => device.destroy_sampler(s, None),
            Garbage::Pipeline(p) => device.destroy_pipeline(p, None),
            Garbage::PipelineLayout(p) => device.destroy_pipeline_layout(p, None),
            Garbage::DescriptorSetLayout(l) => device.destroy_descriptor_set_layout(l, None),
            Garbage::CommandPool(p) => device.destroy_command_pool(p, None),
            Garbage::QueryPool(p) => device.destroy_query_pool(p, None),
        }
    }
}

/// The timeline semaphore, the last value submitted on it, the objects to destroy, and the
/// count of every object the context created and has not destroyed yet.
pub(crate) struct DeferredQueue {
    timeline: vk::Semaphore,
    submitted: AtomicU64,
    pending: Mutex<Vec<(u64, Garbage)>>,
    /// Command pools (each with its one command buffer) kept for reuse, with the timeline
    /// value of their last submission (`Context::submit_recorded`).
    spare_pools: Mutex<Vec<(u64, vk::CommandPool, vk::CommandBuffer)>>,
    pub(crate) live: LiveCounters,
}

/// How many command pools the queue keeps for reuse; more are destroyed.
const SPARE_POOLS: usize = 4;

impl DeferredQueue {
    pub(crate) fn new(device: &ash::Device) -> Result<Self> {
        let mut kind = vk::SemaphoreTypeCreateInfo::default()
            .semaphore_type(vk::SemaphoreType::TIMELINE)
            .initial_value(0);
        let info = vk::SemaphoreCreateInfo::default().push_next(&mut kind);
        // SAFETY: `device` is live; the semaphore is destroyed in `destroy_semaphore`.
        let timeline = unsafe { device.create_semaphore(&info, None) }.vk("vkCreateSemaphore")?;
        let live = LiveCounters::default();
        live.created(ObjectKind::Semaphore);
        Ok(Self {
            timeline,
            submitted: AtomicU64::new(0),
            pending: Mutex::new(Vec::new()),
            spare_pools: Mutex::new(Vec::new()),
            live,
        })
    }

    /// The timeline semaphore every context submission signals.
    pub(crate) fn timeline(&self) -> vk::Semaphore {
        self.timeline
    }

    /// Reserves the value the next submission signals. Call with the queue lock held, so
    /// values reach the queue in increasing order.
    pub(crate) fn next_value(&self) -> u64 {
        self.submitted.fetch_add(1, Ordering::SeqCst) + 1
    }

    /// The last value handed to a submission.
    pub(crate) fn last_submitted(&self) -> u64 {
        self.submitted.load(Ordering::SeqCst)
    }

    /// The value the GPU has reached.
    pub(crate) fn completed(&self, device: &ash::Device) -> Result<u64> {
        // SAFETY: the semaphore is live for the queue's lifetime.
        unsafe { device.get_semaphore_counter_value(self.timeline) }
            .vk("vkGetSemaphoreCounterValue")
    }

    /// Blocks until the GPU reaches `value` (or [`GPU_TIMEOUT`] passes).
    pub(crate) fn wait(&self, device: &ash::Device, value: u64) -> Result<()> {
        let semaphores = [self.timeline];
        let values = [value];
        let info = vk::SemaphoreWaitInfo::default()
            .semaphores(&semaphores)
            .values(&values);
        // SAFETY: the semaphore is live; the info's arrays outlive the call.
        match unsafe { device.wait_semaphores(&info, GPU_TIMEOUT.as_nanos() as u64) } {
            Ok(()) => Ok(()),
            Err(vk::Result::TIMEOUT) => Err(DeviceError::Timeout {
                what: "waiting for the GPU",
            }),
            Err(e) => Err(e).vk("vkWaitSemaphores"),
        }
    }

    /// How many objects wait for the GPU before they are destroyed.
    pub(crate) fn pending_count(&self) -> u64 {
        self.pending.lock().unwrap_or_else(|p| p.into_inner()).len() as u64
    }

    /// A kept command pool (and its command buffer) whose last submission the GPU has
    /// passed (`completed`), for reuse after a reset.
    pub(crate) fn take_spare_pool(
        &self,
        completed: u64,
    ) -> Option<(vk::CommandPool, vk::CommandBuffer)> {
        let mut spare = self.spare_pools.lock().unwrap_or_else(|p| p.into_inner());
        let ready = spare.iter().position(|(value, ..)| *value <= completed)?;
        let (_, pool, cmd) = spare.swap_remove(ready);
        Some((pool, cmd))
    }

    /// Keeps `pool`, last submitted with timeline `value`, for reuse — or, when enough are
    /// kept, queues it for destruction.
    pub(crate) fn keep_spare_pool(
        &self,
        value: u64,
        pool: vk::CommandPool,
        cmd: vk::CommandBuffer,
    ) {
        let mut spare = self.spare_pools.lock().unwrap_or_else(|p| p.into_inner());
        if spare.len() < SPARE_POOLS {
            spare.push((value, pool, cmd));
        } else {
            drop(spare);
            self.push(Garbage::CommandPool(pool));
        }
    }

    /// Queues `garbage` behind everything submitted so far.
    pub(crate) fn push(&self, garbage: Garbage) {
        let value = self.last_submitted();
        self.pending
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push((value, garbage));
    }

    /// Destroys every queued object the GPU has finished with.
    pub(crate) fn collect(&self, device: &ash::Device, allocator: &Mutex<Allocator>) -> Result<()> {
        let completed = self.completed(device)?;
        let ready: Vec<Garbage> = {
            let mut pending = self.pending.lock().unwrap_or_else(|p| p.into_inner());
            let (ready, waiting): (Vec<_>, Vec<_>) = pending
                .drain(..)
                .partition(|(value, _)| *value <= completed);
            *pending = waiting;
            ready.into_iter().map(|(_, g)| g).collect()
        };
        if !ready.is_empty() {
            let mut allocator = allocator.lock().unwrap_or_else(|p| p.into_inner());
            for garbage in ready {
                self.live.destroyed(garbage.kind());
                // SAFETY: tagged with a value the GPU has passed.
                unsafe { garbage.destroy(device, &mut allocator) };
            }
        }
        Ok(())
    }

    /// Waits for all submitted work (errors are logged: this runs during teardown).
    ///
    /// # Safety
    /// `device` is the device the semaphore belongs to.
    pub(crate) unsafe fn wait_all(&self, device: &ash::Device) {
        if let Err(e) = self.wait(device, self.last_submitted()) {
            tracing::error!("while tearing down the Vulkan context: {e}");
            let _ = device.device_wait_idle();
        }
    }

    /// Destroys everything still queued.
    ///
    /// # Safety
    /// The GPU has finished all work ([`Self::wait_all`]).
    pub(crate) unsafe fn destroy_all(&self, device: &ash::Device, allocator: &mut Allocator) {
        let spare =
            std::mem::take(&mut *self.spare_pools.lock().unwrap_or_else(|p| p.into_inner()));
        for (_, pool, _) in spare {
            self.live.destroyed(ObjectKind::CommandPool);
            device.destroy_command_pool(pool, None);
        }
        let pending = std::mem::take(&mut *self.pending.lock().unwrap_or_else(|p| p.into_inner()));
        for (_, garbage) in pending {
            self.live.destroyed(garbage.kind());
            garbage.destroy(device, allocator);
        }
    }

    /// # Safety
    /// No submission may signal or wait on the semaphore any more.
    pub(crate) unsafe fn destroy_semaphore(&self, device: &ash::Device) {
        device.destroy_semaphore(self.timeline, None);
        self.live.destroyed(ObjectKind::Semaphore);
    }
}
