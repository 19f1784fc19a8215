//! Small, safe wrappers for the commands ashlight records everywhere: synchronization2
//! barriers built from the [`Access`] table.

use crate::access::{buffer_barrier, image_barrier, Access};
use crate::context::Context;
use crate::resources::{Buffer, Image};
use ash::vk;

impl Context {
    /// Records one `vkCmdPipelineBarrier2` with the given barriers (nothing when both lists
    /// are empty).
    pub fn cmd_barriers(
        &self,
        cmd: vk::CommandBuffer,
        images: &[vk::ImageMemoryBarrier2<'_>],
        buffers: &[vk::BufferMemoryBarrier2<'_>],
    ) {
        if images.is_empty() && buffers.is_empty() {
            return;
        }
        let info = vk::DependencyInfo::default()
            .image_memory_barriers(images)
            .buffer_memory_barriers(buffers);
        // SAFETY: `cmd` is a command buffer of this device in the recording state (callers
        // pass the buffer they are recording), and the barriers name live resources.
        unsafe { self.device().cmd_pipeline_barrier2(cmd, &info) };
    }

    /// Transitions every subresource of `image` from `before` to `after`.
    pub fn cmd_image_transition(
        &self,
        cmd: vk::CommandBuffer,
        image: &Image,
        before: Access,
        after: Access,
    ) {
        if let Some(b) = image_barrier(before, after, image.raw(), image.full_range()) {
            self.cmd_barriers(cmd, &[b], &[]);
        }
    }

    /// Orders a later access of `buffer` after an earlier one.
    pub fn cmd_buffer_barrier(
        &self,
        cmd: vk::CommandBuffer,
        buffer: &Buffer,
        before: Access,
        after: Access,
    ) {
        if let Some(b) = buffer_barrier(before, after, buffer.raw()) {
            self.cmd_barriers(cmd, &[], &[b]);
        }
    }
}
