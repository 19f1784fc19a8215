//! [`TimestampPool`]: GPU timestamps for per-pass timing.

use crate::context::Context;
use crate::deferred::Garbage;
use crate::error::{Result, VkResultExt};
use crate::live::ObjectKind;
use ash::vk;

/// A pool of timestamp queries.
pub struct TimestampPool {
    ctx: Context,
    raw: vk::QueryPool,
    count: u32,
}

impl TimestampPool {
    /// A pool of `count` timestamp queries.
    pub fn new(ctx: &Context, count: u32) -> Result<Self> {
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(count.max(1));
        // SAFETY: valid create info; destroyed through the deferred queue.
        let raw = unsafe { ctx.device().create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
        ctx.created(ObjectKind::QueryPool);
        Ok(Self {
            ctx: ctx.clone(),
            raw,
            count: count.max(1),
        })
    }

    /// Whether the graphics queue writes timestamps at all.
    pub fn supported(ctx: &Context) -> bool {
        ctx.graphics_queue().timestamp_valid_bits > 0
    }

    /// Number of queries.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// Records a reset of every query (outside any rendering).
    pub fn cmd_reset(&self, cmd: vk::CommandBuffer) {
        // SAFETY: `cmd` is recording, outside a render pass instance.
        unsafe {
            self.ctx
                .device()
                .cmd_reset_query_pool(cmd, self.raw, 0, self.count)
        };
    }

    /// Records a timestamp into query `index` once all earlier commands have completed.
    pub fn cmd_write(&self, cmd: vk::CommandBuffer, index: u32) {
        debug_assert!(index < self.count);
        // SAFETY: `cmd` is recording and the query was reset in it.
        unsafe {
            self.ctx.device().cmd_write_timestamp2(
                cmd,
                vk::PipelineStageFlags2::ALL_COMMANDS,
                self.raw,
                index,
            )
        };
    }

    /// The first `n` timestamps in nanoseconds, or `None` for a query that has no result
    /// (never written). Call after the submission that wrote them has finished.
    pub fn read_ns(&self, n: u32) -> Result<Vec<Option<f64>>> {
        let n = n.min(self.count);
        let mut data = vec![[0u64; 2]; n as usize];
        if n == 0 {
            return Ok(Vec::new());
        }
        // SAFETY: `data` has room for `n` results with availability.
        unsafe {
            self.ctx.device().get_query_pool_results(
                self.raw,
                0,
                &mut data,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WITH_AVAILABILITY,
            )
        }
        .or_else(|e| {
            if e == vk::Result::NOT_READY {
                Ok(())
            } else {
                Err(e)
            }
        })
        .vk("vkGetQueryPoolResults")?;
        let period = self.ctx.capabilities().timestamp_period_ns as f64;
        let bits = self.ctx.graphics_queue().timestamp_valid_bits;
        let mask = if bits >= 64 {
            u64::MAX
        } else {
            (1u64 << bits) - 1
        };
        Ok(data
            .iter()
            .map(|[value, available]| (*available != 0).then(|| (value & mask) as f64 * period))
            .collect())
    }
}

impl Drop for TimestampPool {
    fn drop(&mut self) {
        self.ctx.defer(Garbage::QueryPool(self.raw));
    }
}
