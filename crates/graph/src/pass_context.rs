//! [`PassContext`]: what a pass's recording closure gets — the command buffer, the context
//! and the physical resources behind its handles. The seam between the graph a pass is
//! declared in (graph.rs) and the executor that records it (executor.rs).

use crate::error::GraphError;
use crate::handle::{Buffer, Handle, Image};
use ash::vk;
use ashlight_device::Context;

/// An image as a pass sees it.
#[derive(Clone, Copy, Debug)]
pub struct ResolvedImage {
    /// The image.
    pub image: vk::Image,
    /// A view of all of it.
    pub view: vk::ImageView,
    /// Its format.
    pub format: vk::Format,
    /// Its extent.
    pub extent: vk::Extent2D,
}

/// A buffer as a pass sees it.
#[derive(Clone, Copy, Debug)]
pub struct ResolvedBuffer {
    /// The buffer.
    pub buffer: vk::Buffer,
    /// Its size.
    pub size: u64,
}

#[derive(Clone, Copy, Debug)]
pub(crate) enum Resolved {
    Image(ResolvedImage),
    Buffer(ResolvedBuffer),
    Unused,
}

/// What a pass's closure gets: the command buffer, the context and its resources.
pub struct PassContext<'r> {
    /// The command buffer being recorded. For graphics passes, dynamic rendering has begun
    /// on the declared attachments, with the viewport set to their extent and the scissor to
    /// the render area (all of them unless the pass was confined: `PassBuilder::render_area`).
    pub cmd: vk::CommandBuffer,
    pub(crate) ctx: &'r Context,
    pub(crate) resolved: &'r [Resolved],
    pub(crate) graph: u32,
    pub(crate) pass: &'r str,
    pub(crate) extent: Option<vk::Extent2D>,
}

impl PassContext<'_> {
    /// The Vulkan context.
    pub fn context(&self) -> &Context {
        self.ctx
    }

    /// The device functions.
    pub fn device(&self) -> &ash::Device {
        self.ctx.device()
    }

    /// The pass's name.
    pub fn name(&self) -> &str {
        self.pass
    }

    /// The render area of a graphics pass.
    pub fn extent(&self) -> Option<vk::Extent2D> {
        self.extent
    }

    fn foreign(&self) -> GraphError {
        GraphError::ForeignHandle {
            pass: self.pass.to_owned(),
        }
    }

    /// The physical image behind `h`.
    pub fn image(&self, h: Handle<Image>) -> Result<ResolvedImage, GraphError> {
        match (h.graph == self.graph)
            .then(|| self.resolved.get(h.index as usize))
            .flatten()
        {
            Some(Resolved::Image(i)) => Ok(*i),
            _ => Err(self.foreign()),
        }
    }

    /// The physical buffer behind `h`.
    pub fn buffer(&self, h: Handle<Buffer>) -> Result<ResolvedBuffer, GraphError> {
        match (h.graph == self.graph)
            .then(|| self.resolved.get(h.index as usize))
            .flatten()
        {
            Some(Resolved::Buffer(b)) => Ok(*b),
            _ => Err(self.foreign()),
        }
    }
}
