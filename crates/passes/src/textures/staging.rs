//! Batched transfers: one host-visible buffer holding the texels of many images (every level
//! and layer, tightly packed) and the copy regions between it and the images. Used by texture
//! upload, by the environment cache's upload and by its readback.

use super::error::TextureError;
use ash::vk;
use ashlight_device::{aspect_of, Buffer, BufferDesc, Context, FormatInfo, Image, MemoryLocation};
use std::ops::Range;

/// Offsets of regions in a staging buffer are aligned to this (a multiple of every texel
/// size ashlight copies, and of 4 as `vkCmdCopyBufferToImage` requires).
const ALIGN: u64 = 16;

/// Bytes per texel of the formats these transfers handle (`FormatInfo`'s, plus the BRDF
/// table's `R16G16_SFLOAT`, which `ashlight-device` does not list).
pub(crate) fn bytes_per_texel(format: vk::Format) -> Result<u64, TextureError> {
    match format {
        vk::Format::R16G16_SFLOAT => Ok(4),
        _ => FormatInfo::of(format)
            .map(|i| i.bytes_per_texel as u64)
            .ok_or(TextureError::UnsupportedFormat {
                format,
                missing: "a known texel size for copies".into(),
            }),
    }
}

/// Bytes of one level of one layer of an image, tightly packed.
pub(crate) fn level_bytes(image: &Image, level: u32) -> Result<u64, TextureError> {
    let desc = image.desc();
    let w = (desc.width >> level).max(1) as u64;
    let h = (desc.height >> level).max(1) as u64;
    Ok(w * h * bytes_per_texel(desc.format)?)
}

/// Bytes of `levels` of every layer, in the order the regions use: level-major, then layer.
pub(crate) fn levels_bytes(image: &Image, levels: Range<u32>) -> Result<u64, TextureError> {
    let mut total = 0;
    for level in levels {
        total += level_bytes(image, level)? * image.desc().array_layers as u64;
    }
    Ok(total)
}

/// One copy region per level of `levels` (all layers), starting at `offset` in the buffer.
pub(crate) fn regions(
    image: &Image,
    levels: Range<u32>,
    offset: u64,
) -> Result<Vec<vk::BufferImageCopy>, TextureError> {
    let desc = image.desc();
    let mut at = offset;
    let mut out = Vec::new();
    for level in levels {
        out.push(
            vk::BufferImageCopy::default()
                .buffer_offset(at)
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: aspect_of(desc.format),
                    mip_level: level,
                    base_array_layer: 0,
                    layer_count: desc.array_layers,
                })
                .image_extent(vk::Extent3D {
                    width: (desc.width >> level).max(1),
                    height: (desc.height >> level).max(1),
                    depth: 1,
                }),
        );
        at += level_bytes(image, level)? * desc.array_layers as u64;
    }
    Ok(out)
}

/// A host-visible buffer laid out as aligned slots.
pub(crate) struct Staging {
    /// The buffer.
    pub(crate) buffer: Buffer,
}

/// Where each slot of a [`Staging`] buffer starts, for `sizes` in order.
pub(crate) fn layout(sizes: &[u64]) -> (Vec<u64>, u64) {
    let mut offsets = Vec::with_capacity(sizes.len());
    let mut end = 0u64;
    for &s in sizes {
        let start = end.div_ceil(ALIGN) * ALIGN;
        offsets.push(start);
        end = start + s;
    }
    (offsets, end.max(ALIGN))
}

impl Staging {
    /// An upload buffer holding `chunks` at `offsets` (from [`layout`]).
    pub(crate) fn upload(
        ctx: &Context,
        chunks: &[&[u8]],
        offsets: &[u64],
        size: u64,
    ) -> Result<Self, TextureError> {
        let mut buffer = Buffer::new(
            ctx,
            &BufferDesc {
                name: "texture staging",
                size,
                usage: vk::BufferUsageFlags::TRANSFER_SRC,
                location: MemoryLocation::CpuToGpu,
            },
        )?;
        for (chunk, &offset) in chunks.iter().zip(offsets) {
            buffer.write(offset, chunk)?;
        }
        Ok(Self { buffer })
    }

    /// A readback buffer of `size` bytes.
    pub(crate) fn readback(ctx: &Context, size: u64) -> Result<Self, TextureError> {
        let buffer = Buffer::new(
            ctx,
            &BufferDesc {
                name: "texture readback",
                size,
                usage: vk::BufferUsageFlags::TRANSFER_DST,
                location: MemoryLocation::GpuToCpu,
            },
        )?;
        Ok(Self { buffer })
    }

    /// Records copies of `regions` from this buffer into `image` (in TRANSFER_DST_OPTIMAL).
    pub(crate) fn cmd_copy_to(
        &self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        image: &Image,
        regions: &[vk::BufferImageCopy],
    ) {
        // SAFETY: `cmd` is recording; the image is in TRANSFER_DST_OPTIMAL (the callers'
        // barriers put it there) and has TRANSFER_DST usage; every region lies inside the
        // buffer (sizes come from `levels_bytes` and `layout`).
        unsafe {
            ctx.device().cmd_copy_buffer_to_image(
                cmd,
                self.buffer.raw(),
                image.raw(),
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                regions,
            )
        };
    }

    /// Records copies of `regions` of `image` (in TRANSFER_SRC_OPTIMAL) into this buffer.
    pub(crate) fn cmd_copy_from(
        &self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        image: &Image,
        regions: &[vk::BufferImageCopy],
    ) {
        // SAFETY: as `cmd_copy_to`, with the image in TRANSFER_SRC_OPTIMAL and TRANSFER_SRC
        // usage, and this buffer created with TRANSFER_DST.
        unsafe {
            ctx.device().cmd_copy_image_to_buffer(
                cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                self.buffer.raw(),
                regions,
            )
        };
    }

    /// The mapped bytes of `range` (readback buffers, after the GPU finished).
    pub(crate) fn bytes(&self, range: Range<u64>) -> Result<&[u8], TextureError> {
        let mapped = self.buffer.mapped().ok_or_else(|| {
            ashlight_device::DeviceError::InvalidArgument("staging memory is not mapped".into())
        })?;
        Ok(&mapped[range.start as usize..range.end as usize])
    }
}
