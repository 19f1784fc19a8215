//! The synchronisation table: every way a pass can touch a resource, mapped once to the
//! `(PipelineStageFlags2, AccessFlags2, ImageLayout)` triple that synchronization2 barriers
//! need. The render graph derives all of its barriers from this table, so getting an entry
//! right here fixes it everywhere.

use ash::vk;

/// The shader stages an access happens in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct ShaderStages(u8);

impl ShaderStages {
    /// The vertex shader.
    pub const VERTEX: Self = Self(1);
    /// The fragment shader.
    pub const FRAGMENT: Self = Self(2);
    /// A compute shader.
    pub const COMPUTE: Self = Self(4);
    /// Vertex and fragment shaders.
    pub const GRAPHICS: Self = Self(1 | 2);

    /// Whether every stage in `other` is also in `self`.
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether no stage is set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The union of two sets of stages.
    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// The synchronization2 pipeline stages these shader stages run in.
    pub fn pipeline_stages(self) -> vk::PipelineStageFlags2 {
        let mut flags = vk::PipelineStageFlags2::NONE;
        if self.contains(Self::VERTEX) {
            flags |= vk::PipelineStageFlags2::VERTEX_SHADER;
        }
        if self.contains(Self::FRAGMENT) {
            flags |= vk::PipelineStageFlags2::FRAGMENT_SHADER;
        }
        if self.contains(Self::COMPUTE) {
            flags |= vk::PipelineStageFlags2::COMPUTE_SHADER;
        }
        flags
    }

    /// The `VkShaderStageFlags` for descriptor-set layouts and push constants.
    pub fn shader_stage_flags(self) -> vk::ShaderStageFlags {
        let mut flags = vk::ShaderStageFlags::empty();
        if self.contains(Self::VERTEX) {
            flags |= vk::ShaderStageFlags::VERTEX;
        }
        if self.contains(Self::FRAGMENT) {
            flags |= vk::ShaderStageFlags::FRAGMENT;
        }
        if self.contains(Self::COMPUTE) {
            flags |= vk::ShaderStageFlags::COMPUTE;
        }
        flags
    }
}

impl std::ops::BitOr for ShaderStages {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        self.union(rhs)
    }
}

/// One way of using a buffer or an image. Buffer accesses have no image layout
/// ([`vk::ImageLayout::UNDEFINED`] in [`AccessInfo::layout`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Access {
    /// Nothing: the resource's contents are undefined (a transient's first use) or it is not
    /// used. As the state before a barrier it discards image contents.
    Nothing,
    /// Read as indirect draw or dispatch arguments.
    IndirectRead,
    /// Read as a vertex buffer.
    VertexBufferRead,
    /// Read as an index buffer.
    IndexBufferRead,
    /// Read as a uniform buffer in the given stages.
    UniformRead(ShaderStages),
    /// Read through a sampler (or as a sampled image) in the given stages.
    SampledRead(ShaderStages),
    /// Read as a storage buffer or storage image in the given stages.
    StorageRead(ShaderStages),
    /// Written as a storage buffer or storage image in the given stages.
    StorageWrite(ShaderStages),
    /// Read and written as a storage buffer or image in the given stages.
    StorageReadWrite(ShaderStages),
    /// Written as a colour attachment (also the resolve target of a multisampled pass).
    ColorAttachmentWrite,
    /// Read and written as a colour attachment (load op `LOAD`, blending).
    ColorAttachmentReadWrite,
    /// Depth/stencil test and write.
    DepthStencilAttachmentWrite,
    /// Depth/stencil test only, attachment bound read-only.
    DepthStencilAttachmentRead,
    /// Read by a fragment shader as a depth texture (shadow-map lookup).
    DepthSampledRead(ShaderStages),
    /// Source of a copy or blit.
    TransferRead,
    /// Destination of a copy, blit or clear.
    TransferWrite,
    /// Read by the host after the GPU wrote it (readback).
    HostRead,
    /// Written by the host before the GPU reads it.
    HostWrite,
    /// Handed to the presentation engine.
    Present,
    /// Any access in the `GENERAL` layout (used for images shared with a host application
    /// that asks for it).
    General,
}

/// The synchronization2 description of an [`Access`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AccessInfo {
    /// Pipeline stages that perform the access.
    pub stages: vk::PipelineStageFlags2,
    /// Memory accesses performed.
    pub access: vk::AccessFlags2,
    /// The layout an image must be in (`UNDEFINED` for buffer-only accesses).
    pub layout: vk::ImageLayout,
}

impl Access {
    /// The stage, access and layout of this access: the table itself.
    pub fn info(self) -> AccessInfo {
        use vk::AccessFlags2 as A;
        use vk::ImageLayout as L;
        use vk::PipelineStageFlags2 as S;
        let (stages, access, layout) = match self {
            Access::Nothing => (S::NONE, A::NONE, L::UNDEFINED),
            Access::IndirectRead => (S::DRAW_INDIRECT, A::INDIRECT_COMMAND_READ, L::UNDEFINED),
            Access::VertexBufferRead => (S::VERTEX_INPUT, A::VERTEX_ATTRIBUTE_READ, L::UNDEFINED),
            Access::IndexBufferRead => (S::INDEX_INPUT, A::INDEX_READ, L::UNDEFINED),
            Access::UniformRead(s) => (s.pipeline_stages(), A::UNIFORM_READ, L::UNDEFINED),
            Access::SampledRead(s) => (
                s.pipeline_stages(),
                A::SHADER_SAMPLED_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
            ),
            Access::StorageRead(s) => (s.pipeline_stages(), A::SHADER_STORAGE_READ, L::GENERAL),
            Access::StorageWrite(s) => (s.pipeline_stages(), A::SHADER_STORAGE_WRITE, L::GENERAL),
            Access::StorageReadWrite(s) => (
                s.pipeline_stages(),
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
                L::GENERAL,
            ),
            Access::ColorAttachmentWrite => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_WRITE,
                L::COLOR_ATTACHMENT_OPTIMAL,
            ),
            Access::ColorAttachmentReadWrite => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
                L::COLOR_ATTACHMENT_OPTIMAL,
            ),
            Access::DepthStencilAttachmentWrite => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
                L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
            ),
            Access::DepthStencilAttachmentRead => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
            ),
            Access::DepthSampledRead(s) => (
                s.pipeline_stages(),
                A::SHADER_SAMPLED_READ,
                L::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
            ),
            Access::TransferRead => (S::ALL_TRANSFER, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL),
            Access::TransferWrite => (S::ALL_TRANSFER, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL),
            Access::HostRead => (S::HOST, A::HOST_READ, L::GENERAL),
            Access::HostWrite => (S::HOST, A::HOST_WRITE, L::GENERAL),
            // The presentation engine synchronises through the acquire/present semaphores;
            // the barrier only needs the layout.
            Access::Present => (S::NONE, A::NONE, L::PRESENT_SRC_KHR),
            Access::General => (
                S::ALL_COMMANDS,
                A::MEMORY_READ | A::MEMORY_WRITE,
                L::GENERAL,
            ),
        };
        AccessInfo {
            stages,
            access,
            layout,
        }
    }

    /// Whether this access writes memory (and so needs a barrier before any later access).
    pub fn is_write(self) -> bool {
        let write = vk::AccessFlags2::SHADER_STORAGE_WRITE
            | vk::AccessFlags2::COLOR_ATTACHMENT_WRITE
            | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE
            | vk::AccessFlags2::TRANSFER_WRITE
            | vk::AccessFlags2::HOST_WRITE
            | vk::AccessFlags2::MEMORY_WRITE;
        self.info().access.intersects(write)
    }

    /// The image usage flag this access requires of an image.
    pub fn image_usage(self) -> vk::ImageUsageFlags {
        use vk::ImageUsageFlags as U;
        match self {
            Access::SampledRead(_) => U::SAMPLED,
            // DEPTH_STENCIL_READ_ONLY_OPTIMAL needs the attachment usage as well (the
            // validation layer enforces VUID-VkImageMemoryBarrier2-oldLayout-01210).
            Access::DepthSampledRead(_) => U::SAMPLED | U::DEPTH_STENCIL_ATTACHMENT,
            Access::StorageRead(_) | Access::StorageWrite(_) | Access::StorageReadWrite(_) => {
                U::STORAGE
            }
            Access::ColorAttachmentWrite | Access::ColorAttachmentReadWrite => U::COLOR_ATTACHMENT,
            Access::DepthStencilAttachmentWrite | Access::DepthStencilAttachmentRead => {
                U::DEPTH_STENCIL_ATTACHMENT
            }
            Access::TransferRead => U::TRANSFER_SRC,
            Access::TransferWrite => U::TRANSFER_DST,
            _ => U::empty(),
        }
    }

    /// The buffer usage flag this access requires of a buffer.
    pub fn buffer_usage(self) -> vk::BufferUsageFlags {
        use vk::BufferUsageFlags as U;
        match self {
            Access::IndirectRead => U::INDIRECT_BUFFER,
            Access::VertexBufferRead => U::VERTEX_BUFFER,
            Access::IndexBufferRead => U::INDEX_BUFFER,
            Access::UniformRead(_) => U::UNIFORM_BUFFER,
            Access::StorageRead(_) | Access::StorageWrite(_) | Access::StorageReadWrite(_) => {
                U::STORAGE_BUFFER
            }
            Access::TransferRead => U::TRANSFER_SRC,
            Access::TransferWrite => U::TRANSFER_DST,
            _ => U::empty(),
        }
    }
}

/// What a barrier after `before` makes available: its writes. A read before a write needs
/// an execution dependency only (write-after-read).
fn available(before: Access) -> vk::AccessFlags2 {
    if before.is_write() {
        before.info().access
    } else {
        vk::AccessFlags2::NONE
    }
}

/// A barrier between two accesses of one image subresource range, or `None` when the second
/// access can follow the first without one (read after read in the same layout).
pub fn image_barrier(
    before: Access,
    after: Access,
    image: vk::Image,
    range: vk::ImageSubresourceRange,
) -> Option<vk::ImageMemoryBarrier2<'static>> {
    let (b, a) = (before.info(), after.info());
    let layout_change = b.layout != a.layout;
    if !layout_change && !before.is_write() && !after.is_write() {
        return None;
    }
    Some(
        vk::ImageMemoryBarrier2::default()
            .src_stage_mask(b.stages)
            .src_access_mask(available(before))
            .dst_stage_mask(a.stages)
            .dst_access_mask(a.access)
            .old_layout(b.layout)
            .new_layout(a.layout)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(image)
            .subresource_range(range),
    )
}

/// A barrier between two accesses of a whole buffer, or `None` when none is needed
/// (read after read).
pub fn buffer_barrier(
    before: Access,
    after: Access,
    buffer: vk::Buffer,
) -> Option<vk::BufferMemoryBarrier2<'static>> {
    if !before.is_write() && !after.is_write() {
        return None;
    }
    let (b, a) = (before.info(), after.info());
    Some(
        vk::BufferMemoryBarrier2::default()
            .src_stage_mask(b.stages)
            .src_access_mask(available(before))
            .dst_stage_mask(a.stages)
            .dst_access_mask(a.access)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .buffer(buffer)
            .offset(0)
            .size(vk::WHOLE_SIZE),
    )
}

#[cfg(test)]
mod tests;
