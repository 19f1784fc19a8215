//! Copying images back to the host: where a level and layer of an image lands in a host
//! buffer ([`CopyLayout`]), the copy recorded into a command buffer, and [`ImageReadback`] —
//! a host buffer kept from frame to frame that a frame's own command buffer copies its
//! output into, so reading a frame back costs no allocation and no submission of its own.

use crate::access::Access;
use crate::context::Context;
use crate::error::{DeviceError, Result};
use crate::resources::{Buffer, BufferDesc, Image, MemoryLocation};
use crate::transfer::{copy_aspect, copyable, ReadbackImage};
use ash::vk;

/// Where one level and layer of an image lands in a host buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct CopyLayout {
    format: vk::Format,
    aspect: vk::ImageAspectFlags,
    mip_level: u32,
    layer: u32,
    width: u32,
    height: u32,
    bytes_per_texel: u32,
    /// Bytes from one row to the next (a whole number of texels, aligned as the device
    /// prefers).
    row_pitch: usize,
    /// Bytes in all.
    pub(crate) size: usize,
}

impl CopyLayout {
    /// The texels a finished copy left in `buffer`.
    pub(crate) fn read(&self, buffer: &Buffer) -> Result<ReadbackImage> {
        let data = buffer
            .mapped()
            .and_then(|m| m.get(..self.size))
            .ok_or_else(|| DeviceError::InvalidArgument("readback memory is not mapped".into()))?
            .to_vec();
        Ok(ReadbackImage {
            width: self.width,
            height: self.height,
            format: self.format,
            bytes_per_texel: self.bytes_per_texel,
            row_pitch: self.row_pitch,
            data,
        })
    }
}

impl Context {
    /// Where level `mip_level` of layer `layer` of `image` lands in a host buffer; fails for
    /// a level or layer it lacks, a multisampled image or a format ashlight does not copy.
    pub(crate) fn copy_layout(
        &self,
        image: &Image,
        mip_level: u32,
        layer: u32,
    ) -> Result<CopyLayout> {
        let desc = image.desc();
        if mip_level >= desc.mip_levels || layer >= desc.array_layers || desc.samples != 1 {
            return Err(DeviceError::InvalidArgument(format!(
                "cannot read back level {mip_level} layer {layer} of {:?} ({} levels, {} layers, {} samples)",
                desc.name, desc.mip_levels, desc.array_layers, desc.samples
            )));
        }
        let info = copyable(desc.format)?;
        let width = (desc.width >> mip_level).max(1);
        let height = (desc.height >> mip_level).max(1);
        // SAFETY: the instance and physical device are alive as long as the context.
        let limits = unsafe {
            self.instance()
                .get_physical_device_properties(self.physical_device())
        }
        .limits;
        let align = (limits.optimal_buffer_copy_row_pitch_alignment as usize).max(1);
        let bpt = info.bytes_per_texel as usize;
        let row_pitch = (width as usize * bpt).div_ceil(align) * align;
        // bufferRowLength is in texels, so the pitch must be a whole number of texels.
        let row_pitch = row_pitch.div_ceil(bpt) * bpt;
        Ok(CopyLayout {
            format: desc.format,
            aspect: copy_aspect(desc.format),
            mip_level,
            layer,
            width,
            height,
            bytes_per_texel: info.bytes_per_texel,
            row_pitch,
            size: row_pitch * height as usize,
        })
    }

    /// Records into `cmd` the copy of `image` (last used as `current`, and left so again)
    /// into `buffer` as `layout` says, made visible to the host once `cmd` has finished.
    pub(crate) fn cmd_copy_to_host(
        &self,
        cmd: vk::CommandBuffer,
        (image, current): (&Image, Access),
        buffer: &Buffer,
        layout: &CopyLayout,
    ) {
        self.cmd_image_transition(cmd, image, current, Access::TransferRead);
        let region = vk::BufferImageCopy::default()
            .buffer_row_length((layout.row_pitch / layout.bytes_per_texel as usize) as u32)
            .image_subresource(vk::ImageSubresourceLayers {
                aspect_mask: layout.aspect,
                mip_level: layout.mip_level,
                base_array_layer: layout.layer,
                layer_count: 1,
            })
            .image_extent(vk::Extent3D {
                width: layout.width,
                height: layout.height,
                depth: 1,
            });
        // SAFETY: `cmd` is recording; the image is in TRANSFER_SRC_OPTIMAL and the buffer
        // (TRANSFER_DST usage) holds the region, `layout` having been made for this image.
        unsafe {
            self.device().cmd_copy_image_to_buffer(
                cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw(),
                &[region],
            )
        };
        self.cmd_buffer_barrier(cmd, buffer, Access::TransferWrite, Access::HostRead);
        let restore = if current == Access::Nothing {
            Access::TransferRead
        } else {
            current
        };
        self.cmd_image_transition(cmd, image, Access::TransferRead, restore);
    }
}

/// A host buffer that frames copy an output image into within their own command buffer:
/// [`ImageReadback::record`] after the frame's passes, [`ImageReadback::read`] once the
/// submission has finished. It grows to the largest image recorded and is then reused.
#[derive(Default)]
pub struct ImageReadback {
    buffer: Option<Buffer>,
    layout: Option<CopyLayout>,
}

impl ImageReadback {
    /// An empty readback (its buffer is made by the first [`ImageReadback::record`]).
    pub fn new() -> Self {
        Self::default()
    }

    /// Records into `cmd` the copy of level 0, layer 0 of `image` (last used as `current`,
    /// and left so again). The previous copy must have been read, or its frame finished.
    pub fn record(
        &mut self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        (image, current): (&Image, Access),
    ) -> Result<()> {
        let layout = ctx.copy_layout(image, 0, 0)?;
        let fits = self
            .buffer
            .as_ref()
            .is_some_and(|b| b.size() >= layout.size as u64);
        if !fits {
            // The old buffer goes through the context's deferred destruction.
            self.buffer = Some(Buffer::new(
                ctx,
                &BufferDesc {
                    name: "frame readback",
                    size: layout.size as u64,
                    usage: vk::BufferUsageFlags::TRANSFER_DST,
                    location: MemoryLocation::GpuToCpu,
                },
            )?);
        }
        if let Some(buffer) = &self.buffer {
            ctx.cmd_copy_to_host(cmd, (image, current), buffer, &layout);
        }
        self.layout = Some(layout);
        Ok(())
    }

    /// The texels of the last recorded copy; its command buffer must have finished.
    pub fn read(&self) -> Result<ReadbackImage> {
        match (&self.buffer, &self.layout) {
            (Some(buffer), Some(layout)) => layout.read(buffer),
            _ => Err(DeviceError::InvalidArgument(
                "no image copy was recorded to read back".into(),
            )),
        }
    }
}
