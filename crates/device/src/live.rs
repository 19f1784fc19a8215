//! Bookkeeping of the Vulkan objects a [`crate::Context`] creates: a counter per kind, raised
//! where ashlight creates an object and lowered where it destroys one, so a long-running
//! loop can prove it ends each frame with the objects it started with
//! ([`crate::Context::live_objects`]).

use std::sync::atomic::{AtomicU64, Ordering};

/// The kinds of Vulkan object ashlight creates and destroys again while it runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[non_exhaustive]
pub enum ObjectKind {
    /// `VkBuffer` (with its memory allocation).
    Buffer,
    /// `VkImage` (with its memory allocation).
    Image,
    /// `VkImageView`.
    ImageView,
    /// `VkSampler`.
    Sampler,
    /// `VkPipeline`.
    Pipeline,
    /// `VkPipelineLayout`.
    PipelineLayout,
    /// `VkDescriptorSetLayout`.
    DescriptorSetLayout,
    /// `VkCommandPool`.
    CommandPool,
    /// `VkQueryPool`.
    QueryPool,
    /// `VkSemaphore`.
    Semaphore,
    /// `VkFence`.
    Fence,
    /// `VkSwapchainKHR`.
    Swapchain,
    /// `VkShaderModule` (alive while a pipeline is created).
    ShaderModule,
    /// `VkPipelineCache` (a temporary one, while saved data is merged in).
    PipelineCache,
}

impl ObjectKind {
    /// Every kind, in declaration order.
    pub const ALL: [ObjectKind; 14] = [
        ObjectKind::Buffer,
        ObjectKind::Image,
        ObjectKind::ImageView,
        ObjectKind::Sampler,
        ObjectKind::Pipeline,
        ObjectKind::PipelineLayout,
        ObjectKind::DescriptorSetLayout,
        ObjectKind::CommandPool,
        ObjectKind::QueryPool,
        ObjectKind::Semaphore,
        ObjectKind::Fence,
        ObjectKind::Swapchain,
        ObjectKind::ShaderModule,
        ObjectKind::PipelineCache,
    ];
}

/// A counter per [`ObjectKind`].
#[derive(Default)]
pub(crate) struct LiveCounters {
    counts: [AtomicU64; ObjectKind::ALL.len()],
}

impl LiveCounters {
    /// One more object of `kind` exists.
    pub(crate) fn created(&self, kind: ObjectKind) {
        self.counts[kind as usize].fetch_add(1, Ordering::Relaxed);
    }

    /// One object of `kind` was destroyed.
    pub(crate) fn destroyed(&self, kind: ObjectKind) {
        // Saturating: a miscount must not wrap around into an absurd number.
        let _ =
            self.counts[kind as usize].fetch_update(Ordering::Relaxed, Ordering::Relaxed, |n| {
                Some(n.saturating_sub(1))
            });
    }

    /// The current counts.
    pub(crate) fn snapshot(&self) -> [u64; ObjectKind::ALL.len()] {
        std::array::from_fn(|i| self.counts[i].load(Ordering::Relaxed))
    }
}

/// What a context holds at one moment: its live Vulkan objects by kind, those dropped but
/// not yet destroyed (the GPU may still use them), and its device memory.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LiveObjects {
    /// Objects created and not yet destroyed, by kind ([`ObjectKind::ALL`] order); dropped
    /// ones waiting for the GPU included. Read with [`LiveObjects::count`].
    pub(crate) counts: [u64; ObjectKind::ALL.len()],
    /// Of those, the ones dropped and waiting for the GPU to pass them.
    pub pending_destruction: u64,
    /// gpu-allocator's memory blocks (`vkAllocateMemory` calls alive).
    pub memory_blocks: u64,
    /// gpu-allocator's live sub-allocations.
    pub allocations: u64,
    /// Bytes of device memory allocated from the driver.
    pub memory_bytes: u64,
}

impl LiveObjects {
    /// The live objects of `kind`.
    pub fn count(&self, kind: ObjectKind) -> u64 {
        self.counts[kind as usize]
    }

    /// All live objects, of every kind.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// Whether this holds more than `earlier` of anything: objects of some kind, objects
    /// waiting for destruction, memory blocks, allocations or bytes. (Fewer is no growth: a
    /// pool frees what recent frames stopped using.)
    pub fn grew_since(&self, earlier: &LiveObjects) -> bool {
        self.counts
            .iter()
            .zip(earlier.counts)
            .any(|(now, then)| *now > then)
            || self.pending_destruction > earlier.pending_destruction
            || self.memory_blocks > earlier.memory_blocks
            || self.allocations > earlier.allocations
            || self.memory_bytes > earlier.memory_bytes
    }
}

impl std::fmt::Display for LiveObjects {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (kind, n) in ObjectKind::ALL.iter().zip(self.counts) {
            if n > 0 {
                write!(f, "{kind:?} {n}, ")?;
            }
        }
        write!(
            f,
            "{} pending destruction, {} memory blocks ({} bytes), {} allocations",
            self.pending_destruction, self.memory_blocks, self.memory_bytes, self.allocations
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counters_rise_and_fall_per_kind() {
        let c = LiveCounters::default();
        c.created(ObjectKind::Image);
        c.created(ObjectKind::Image);
        c.created(ObjectKind::Fence);
        c.destroyed(ObjectKind::Image);
        let live = LiveObjects {
            counts: c.snapshot(),
            ..LiveObjects::default()
        };
        assert_eq!(live.count(ObjectKind::Image), 1);
        assert_eq!(live.count(ObjectKind::Fence), 1);
        assert_eq!(live.count(ObjectKind::Sampler), 0);
        assert_eq!(live.total(), 2);
        assert!(live.to_string().starts_with("Image 1, Fence 1, "));
        let mut more = live.clone();
        assert!(!more.grew_since(&live));
        more.counts[ObjectKind::Sampler as usize] = 1;
        assert!(more.grew_since(&live) && !live.grew_since(&more));
        let mut bigger = live.clone();
        bigger.memory_bytes = 1;
        assert!(bigger.grew_since(&live));
    }
}
