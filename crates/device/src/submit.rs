//! Command submission: one-shot [`Context::submit_and_wait`] and
//! [`Context::submit_recorded`], plain [`Context::submit`]
//! signalling the context's timeline semaphore, and a [`FrameRing`] of frames in flight.

use crate::context::Context;
use crate::deferred::Garbage;
use crate::error::{Result, VkResultExt};
use crate::live::ObjectKind;
use ash::vk;

/// A command pool with one primary command buffer.
struct PoolAndBuffer {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
}

impl PoolAndBuffer {
    fn new(ctx: &Context, transient: bool) -> Result<Self> {
        let device = ctx.device();
        let info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.graphics_queue().family)
            .flags(if transient {
                vk::CommandPoolCreateFlags::TRANSIENT
            } else {
                vk::CommandPoolCreateFlags::empty()
            });
        // SAFETY: valid create info; the pool is destroyed through the deferred queue.
        let pool = unsafe { device.create_command_pool(&info, None) }.vk("vkCreateCommandPool")?;
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        match unsafe { device.allocate_command_buffers(&alloc) } {
            Ok(buffers) => {
                ctx.created(ObjectKind::CommandPool);
                Ok(Self {
                    pool,
                    cmd: buffers[0],
                })
            }
            Err(e) => {
                unsafe { device.destroy_command_pool(pool, None) };
                Err(e).vk("vkAllocateCommandBuffers")
            }
        }
    }

    fn begin(&self, ctx: &Context) -> Result<()> {
        let info = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the buffer is in the initial state (new or its pool was reset).
        unsafe { ctx.device().begin_command_buffer(self.cmd, &info) }.vk("vkBeginCommandBuffer")
    }
}

impl Context {
    /// Submits a recorded command buffer on the graphics queue, waiting on and signalling the
    /// given semaphores, and also signalling the context's timeline. Returns the timeline
    /// value that marks this submission's completion.
    pub fn submit(
        &self,
        cmd: vk::CommandBuffer,
        waits: &[vk::SemaphoreSubmitInfo<'_>],
        signals: &[vk::SemaphoreSubmitInfo<'_>],
    ) -> Result<u64> {
        let deferred = &self.shared.deferred;
        let _queue = self
            .shared
            .queue_lock
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        let value = deferred.next_value();
        let mut all_signals = signals.to_vec();
        all_signals.push(
            vk::SemaphoreSubmitInfo::default()
                .semaphore(deferred.timeline())
                .value(value)
                .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS),
        );
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
        let submit = vk::SubmitInfo2::default()
            .wait_semaphore_infos(waits)
            .command_buffer_infos(&cmds)
            .signal_semaphore_infos(&all_signals);
        // SAFETY: the queue is externally synchronised by `queue_lock`; `cmd` is a finished
        // primary command buffer of this device whose resources outlive the submission
        // (they are destroyed through the deferred queue).
        let result = unsafe {
            self.device()
                .queue_submit2(self.graphics_queue().queue, &[submit], vk::Fence::null())
        };
        if let Err(e) = result {
            // Keep the timeline consistent: signal the reserved value from the host so later
            // waits do not hang on a submission that never happened.
            let info = vk::SemaphoreSignalInfo::default()
                .semaphore(deferred.timeline())
                .value(value);
            let _ = unsafe { self.device().signal_semaphore(&info) };
            return Err(e).vk("vkQueueSubmit2");
        }
        Ok(value)
    }

    /// Blocks until the submission that returned `value` has finished, then frees what the
    /// GPU no longer uses.
    pub fn wait_for(&self, value: u64) -> Result<()> {
        self.shared.deferred.wait(self.device(), value)?;
        self.collect_garbage()
    }

    /// Blocks until every submission so far has finished.
    pub fn wait_idle(&self) -> Result<()> {
        self.wait_for(self.shared.deferred.last_submitted())
    }

    /// Destroys dropped resources the GPU has finished with. Called by every wait; call it
    /// once per frame in long-running loops.
    /// Does nothing while an [`crate::ExternalSubmission`] is alive.
    pub fn collect_garbage(&self) -> Result<()> {
        if self.garbage_held() {
            return Ok(());
        }
        self.shared
            .deferred
            .collect(self.device(), &self.shared.allocator)
    }

    /// Records commands with `record`, submits them and waits for the GPU to finish.
    pub fn submit_and_wait(
        &self,
        record: impl FnOnce(vk::CommandBuffer) -> Result<()>,
    ) -> Result<()> {
        let value = self.submit_recorded(record)?;
        self.wait_for(value)
    }

    /// Records commands with `record` and submits them without waiting; returns the timeline
    /// value that marks their completion. Later submissions on the queue run after them (a
    /// barrier at the end of `record` makes their writes visible there). What the commands
    /// use must outlive them: ashlight's resources do, since dropping one defers its
    /// destruction until the GPU has finished.
    pub fn submit_recorded(
        &self,
        record: impl FnOnce(vk::CommandBuffer) -> Result<()>,
    ) -> Result<u64> {
        let pb = self.take_one_shot_pool()?;
        let result = (|| {
            pb.begin(self)?;
            record(pb.cmd)?;
            // SAFETY: the buffer is recording.
            unsafe { self.device().end_command_buffer(pb.cmd) }.vk("vkEndCommandBuffer")?;
            self.submit(pb.cmd, &[], &[])
        })();
        // Reused once the submission (or, on failure, everything before it) has finished.
        let value = *result
            .as_ref()
            .unwrap_or(&self.shared.deferred.last_submitted());
        self.keep_one_shot_pool(value, pb);
        result
    }

    /// A one-shot pool whose last submission the GPU has finished (reset), or a new one.
    /// Reusing them spares a pool per upload and readback — and, under the validation layer
    /// of Vulkan SDK 1.3.239, the 3 KiB it keeps of every command buffer ever allocated.
    fn take_one_shot_pool(&self) -> Result<PoolAndBuffer> {
        let deferred = &self.shared.deferred;
        let Some((pool, cmd)) = deferred.take_spare_pool(deferred.completed(self.device())?) else {
            return PoolAndBuffer::new(self, true);
        };
        let pb = PoolAndBuffer { pool, cmd };
        // SAFETY: the GPU has finished the pool's last submission (its value has passed).
        let reset = unsafe {
            self.device()
                .reset_command_pool(pb.pool, vk::CommandPoolResetFlags::empty())
        };
        if let Err(e) = reset {
            self.defer(Garbage::CommandPool(pb.pool));
            return Err(e).vk("vkResetCommandPool");
        }
        Ok(pb)
    }

    /// Keeps `pb`, last submitted with timeline `value`, for a later one-shot submission
    /// (or destroys it once the GPU has passed `value`, when enough are kept).
    fn keep_one_shot_pool(&self, value: u64, pb: PoolAndBuffer) {
        self.shared.deferred.keep_spare_pool(value, pb.pool, pb.cmd);
    }
}

/// A ring of command buffers for frames in flight on the context's timeline semaphore:
/// [`FrameRing::begin`] waits until the slot's previous frame has finished, so at most
/// `frames` frames are queued at once.
pub struct FrameRing {
    ctx: Context,
    slots: Vec<(PoolAndBuffer, u64)>,
    current: usize,
    recording: bool,
}

impl FrameRing {
    /// A ring of `frames` (at least 1) frames in flight.
    pub fn new(ctx: &Context, frames: usize) -> Result<Self> {
        let mut slots = Vec::with_capacity(frames.max(1));
        for _ in 0..frames.max(1) {
            match PoolAndBuffer::new(ctx, true) {
                Ok(pb) => slots.push((pb, 0)),
                Err(e) => {
                    for (pb, _) in slots {
                        ctx.defer(Garbage::CommandPool(pb.pool));
                    }
                    return Err(e);
                }
            }
        }
        Ok(Self {
            ctx: ctx.clone(),
            slots,
            current: 0,
            recording: false,
        })
    }

    /// How many frames may be in flight.
    pub fn frames_in_flight(&self) -> usize {
        self.slots.len()
    }

    /// Index of the slot the current (or next) frame uses.
    pub fn slot(&self) -> usize {
        self.current
    }

    /// Waits for this slot's previous frame, resets its pool and returns its command buffer,
    /// ready for recording.
    pub fn begin(&mut self) -> Result<vk::CommandBuffer> {
        let (pb, value) = &self.slots[self.current];
        self.ctx.wait_for(*value)?;
        // SAFETY: the GPU has finished with every command buffer from this pool.
        unsafe {
            self.ctx
                .device()
                .reset_command_pool(pb.pool, vk::CommandPoolResetFlags::empty())
        }
        .vk("vkResetCommandPool")?;
        pb.begin(&self.ctx)?;
        self.recording = true;
        Ok(pb.cmd)
    }

    /// Ends and submits the current frame; returns its timeline value and advances the ring.
    pub fn end(
        &mut self,
        waits: &[vk::SemaphoreSubmitInfo<'_>],
        signals: &[vk::SemaphoreSubmitInfo<'_>],
    ) -> Result<u64> {
        let cmd = self.slots[self.current].0.cmd;
        self.recording = false;
        // SAFETY: `begin` put the buffer in the recording state.
        unsafe { self.ctx.device().end_command_buffer(cmd) }.vk("vkEndCommandBuffer")?;
        let value = self.ctx.submit(cmd, waits, signals)?;
        self.slots[self.current].1 = value;
        self.current = (self.current + 1) % self.slots.len();
        Ok(value)
    }

    /// Waits for every frame of the ring to finish.
    pub fn wait_all(&self) -> Result<()> {
        let last = self.slots.iter().map(|(_, v)| *v).max().unwrap_or(0);
        self.ctx.wait_for(last)
    }
}

impl Drop for FrameRing {
    fn drop(&mut self) {
        if self.recording {
            // An abandoned recording: end it so the pool can be destroyed cleanly.
            let cmd = self.slots[self.current].0.cmd;
            let _ = unsafe { self.ctx.device().end_command_buffer(cmd) };
        }
        for (pb, _) in self.slots.drain(..) {
            self.ctx.defer(Garbage::CommandPool(pb.pool));
        }
    }
}
