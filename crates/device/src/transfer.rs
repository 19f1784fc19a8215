//! Uploads through staging buffers and readback of images and buffers to host memory.

use crate::access::Access;
use crate::context::Context;
use crate::error::{DeviceError, Result};
use crate::format::{aspect_of, is_depth, FormatInfo};
use crate::resources::{Buffer, BufferDesc, Image, MemoryLocation};
use ash::vk;

/// An image level read back to host memory. Rows are `row_pitch` bytes apart (the device's
/// optimal copy pitch), which may be more than `width × bytes_per_texel`.
#[derive(Clone, Debug)]
pub struct ReadbackImage {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// The image's format (for depth/stencil formats: the depth aspect).
    pub format: vk::Format,
    /// Bytes per texel in `data`.
    pub bytes_per_texel: u32,
    /// Bytes from one row to the next in `data`.
    pub row_pitch: usize,
    /// The texels.
    pub data: Vec<u8>,
}

impl ReadbackImage {
    fn texel(&self, x: u32, y: u32) -> &[u8] {
        assert!(
            x < self.width && y < self.height,
            "texel ({x}, {y}) out of range"
        );
        let start = y as usize * self.row_pitch + (x * self.bytes_per_texel) as usize;
        &self.data[start..start + self.bytes_per_texel as usize]
    }

    /// The rows without padding: `height × width × bytes_per_texel` bytes.
    pub fn tight(&self) -> Vec<u8> {
        self.rows().flatten().copied().collect()
    }

    /// An 8-bit RGBA texel (`R8G8B8A8_*` or `B8G8R8A8_*`, returned as RGBA).
    pub fn rgba8(&self, x: u32, y: u32) -> [u8; 4] {
        let t = self.texel(x, y);
        match self.format {
            vk::Format::B8G8R8A8_UNORM | vk::Format::B8G8R8A8_SRGB => [t[2], t[1], t[0], t[3]],
            _ => [t[0], t[1], t[2], t[3]],
        }
    }

    /// Every texel as [`ReadbackImage::rgba8`] would return it, rows top first.
    pub fn rgba8_texels(&self) -> Vec<[u8; 4]> {
        let bgra = matches!(
            self.format,
            vk::Format::B8G8R8A8_UNORM | vk::Format::B8G8R8A8_SRGB
        );
        let mut texels = Vec::with_capacity((self.width * self.height) as usize);
        for row in self.rows() {
            texels.extend(row.chunks_exact(self.bytes_per_texel as usize).map(|t| {
                if bgra {
                    [t[2], t[1], t[0], t[3]]
                } else {
                    [t[0], t[1], t[2], t[3]]
                }
            }));
        }
        texels
    }

    /// Every texel as [`ReadbackImage::rgba_f32`] would return it, rows top first.
    pub fn rgba_f32_texels(&self) -> Vec<[f32; 4]> {
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .map(|(x, y)| self.rgba_f32(x, y))
            .collect()
    }

    /// The texel rows without their padding, top first.
    fn rows(&self) -> impl Iterator<Item = &[u8]> {
        let row = (self.width * self.bytes_per_texel) as usize;
        (0..self.height as usize).map(move |y| &self.data[y * self.row_pitch..][..row])
    }

    /// A texel as four floats: half and single floats as stored, 8-bit formats as raw
    /// `value / 255` (no sRGB decoding).
    pub fn rgba_f32(&self, x: u32, y: u32) -> [f32; 4] {
        let t = self.texel(x, y);
        match self.format {
            vk::Format::R16G16B16A16_SFLOAT => {
                std::array::from_fn(|i| half::f16::from_le_bytes([t[2 * i], t[2 * i + 1]]).to_f32())
            }
            vk::Format::R32G32B32A32_SFLOAT => std::array::from_fn(|i| {
                f32::from_le_bytes([t[4 * i], t[4 * i + 1], t[4 * i + 2], t[4 * i + 3]])
            }),
            _ => self.rgba8(x, y).map(|c| c as f32 / 255.0),
        }
    }

    /// A depth value in 0..1 (`D16_UNORM`, `D32_SFLOAT`, `D24` in its 4-byte copy form).
    pub fn depth(&self, x: u32, y: u32) -> f32 {
        let t = self.texel(x, y);
        match self.format {
            vk::Format::D16_UNORM => u16::from_le_bytes([t[0], t[1]]) as f32 / 65535.0,
            vk::Format::X8_D24_UNORM_PACK32 | vk::Format::D24_UNORM_S8_UINT => {
                (u32::from_le_bytes([t[0], t[1], t[2], t[3]]) & 0x00ff_ffff) as f32 / 16_777_215.0
            }
            _ => f32::from_le_bytes([t[0], t[1], t[2], t[3]]),
        }
    }
}

pub(crate) fn copyable(format: vk::Format) -> Result<FormatInfo> {
    FormatInfo::of(format).ok_or_else(|| {
        DeviceError::InvalidArgument(format!("format {format:?} cannot be copied by ashlight"))
    })
}

/// Only the depth aspect of a depth/stencil image is copied.
pub(crate) fn copy_aspect(format: vk::Format) -> vk::ImageAspectFlags {
    if is_depth(format) {
        vk::ImageAspectFlags::DEPTH
    } else {
        aspect_of(format)
    }
}

impl Context {
    /// A host-visible buffer holding `data`, for staging.
    fn staging_with(&self, name: &str, data: &[u8]) -> Result<Buffer> {
        let mut staging = Buffer::new(
            self,
            &BufferDesc {
                name,
                size: data.len() as u64,
                usage: vk::BufferUsageFlags::TRANSFER_SRC,
                location: MemoryLocation::CpuToGpu,
            },
        )?;
        staging.write(0, data)?;
        Ok(staging)
    }

    /// Creates a device-local buffer holding `data` (usage gets `TRANSFER_DST` added). Where
    /// the host can write device-local memory coherently (unified memory) the data goes
    /// straight in; otherwise through a staging buffer and a copy that this waits for.
    pub fn create_buffer_with_data(
        &self,
        name: &str,
        data: &[u8],
        usage: vk::BufferUsageFlags,
    ) -> Result<Buffer> {
        let mut buffer = Buffer::new(
            self,
            &BufferDesc {
                name,
                size: data.len() as u64,
                usage: usage | vk::BufferUsageFlags::TRANSFER_DST,
                location: MemoryLocation::GpuOnly,
            },
        )?;
        if buffer.is_host_coherent() {
            // Host writes made before a submission are visible to its commands.
            buffer.write(0, data)?;
            return Ok(buffer);
        }
        let staging = self.staging_with("staging", data)?;
        self.submit_and_wait(|cmd| {
            let region = vk::BufferCopy::default().size(data.len() as u64);
            // SAFETY: both buffers are live, large enough and have the transfer usages.
            unsafe {
                self.device()
                    .cmd_copy_buffer(cmd, staging.raw(), buffer.raw(), &[region])
            };
            Ok(())
        })?;
        Ok(buffer)
    }

    /// Uploads tightly packed texels of mip level 0, every layer one after the other, and
    /// leaves the image ready for `after` (its other levels are transitioned too); waits.
    pub fn upload_image(&self, image: &Image, data: &[u8], after: Access) -> Result<()> {
        let value = self.upload_images_submitted(&[(image, data)], after)?;
        self.wait_for(value)
    }

    /// [`Context::upload_image`] for several images at once, through one staging buffer and
    /// one submission that this does not wait for: returns its timeline value (later
    /// submissions on the queue see the images ready for `after`).
    pub fn upload_images_submitted(
        &self,
        images: &[(&Image, &[u8])],
        after: Access,
    ) -> Result<u64> {
        let mut offsets = Vec::with_capacity(images.len());
        let mut total = 0usize;
        for (image, data) in images {
            let desc = image.desc();
            let info = copyable(desc.format)?;
            let expected = desc.width as u64
                * desc.height as u64
                * info.bytes_per_texel as u64
                * desc.array_layers as u64;
            if data.len() as u64 != expected {
                return Err(DeviceError::InvalidArgument(format!(
                    "image {:?} needs {expected} bytes of texels, got {}",
                    desc.name,
                    data.len()
                )));
            }
            // Buffer offsets of image copies must be multiples of the texel size and of 4.
            let align = (info.bytes_per_texel as usize).max(4).next_power_of_two();
            let offset = total.div_ceil(align) * align;
            offsets.push(offset);
            total = offset + data.len();
        }
        let mut staging = Buffer::new(
            self,
            &BufferDesc {
                name: "image staging",
                size: total.max(4) as u64,
                usage: vk::BufferUsageFlags::TRANSFER_SRC,
                location: MemoryLocation::CpuToGpu,
            },
        )?;
        for ((_, data), &offset) in images.iter().zip(&offsets) {
            staging.write(offset as u64, data)?;
        }
        // The staging buffer is dropped at the end: its destruction waits for the submission.
        self.submit_recorded(|cmd| {
            for ((image, _), &offset) in images.iter().zip(&offsets) {
                let desc = image.desc();
                self.cmd_image_transition(cmd, image, Access::Nothing, Access::TransferWrite);
                let region = vk::BufferImageCopy::default()
                    .buffer_offset(offset as u64)
                    .image_subresource(vk::ImageSubresourceLayers {
                        aspect_mask: copy_aspect(desc.format),
                        mip_level: 0,
                        base_array_layer: 0,
                        layer_count: desc.array_layers,
                    })
                    .image_extent(vk::Extent3D {
                        width: desc.width,
                        height: desc.height,
                        depth: 1,
                    });
                // SAFETY: the image is in TRANSFER_DST_OPTIMAL; the staging buffer holds the
                // region's texels at `offset`.
                unsafe {
                    self.device().cmd_copy_buffer_to_image(
                        cmd,
                        staging.raw(),
                        image.raw(),
                        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                        &[region],
                    )
                };
                self.cmd_image_transition(cmd, image, Access::TransferWrite, after);
            }
            Ok(())
        })
    }

    /// Reads back one mip level of one layer. `current` is how the image was last used; it
    /// is left in that state again.
    pub fn read_image(
        &self,
        image: &Image,
        current: Access,
        mip_level: u32,
        layer: u32,
    ) -> Result<ReadbackImage> {
        let layout = self.copy_layout(image, mip_level, layer)?;
        let readback = Buffer::new(
            self,
            &BufferDesc {
                name: "readback",
                size: layout.size as u64,
                usage: vk::BufferUsageFlags::TRANSFER_DST,
                location: MemoryLocation::GpuToCpu,
            },
        )?;
        self.submit_and_wait(|cmd| {
            self.cmd_copy_to_host(cmd, (image, current), &readback, &layout);
            Ok(())
        })?;
        layout.read(&readback)
    }

    /// Reads a buffer's contents back to the host (`current` is how it was last written).
    pub fn read_buffer(&self, buffer: &Buffer, current: Access) -> Result<Vec<u8>> {
        let readback = Buffer::new(
            self,
            &BufferDesc {
                name: "readback",
                size: buffer.size(),
                usage: vk::BufferUsageFlags::TRANSFER_DST,
                location: MemoryLocation::GpuToCpu,
            },
        )?;
        self.submit_and_wait(|cmd| {
            self.cmd_buffer_barrier(cmd, buffer, current, Access::TransferRead);
            let region = vk::BufferCopy::default().size(buffer.size());
            // SAFETY: both buffers are live and large enough; the source has TRANSFER_SRC
            // usage (checked by the validation layer in tests).
            unsafe {
                self.device()
                    .cmd_copy_buffer(cmd, buffer.raw(), readback.raw(), &[region])
            };
            self.cmd_buffer_barrier(cmd, &readback, Access::TransferWrite, Access::HostRead);
            Ok(())
        })?;
        Ok(readback
            .mapped()
            .ok_or_else(|| DeviceError::InvalidArgument("readback memory is not mapped".into()))?
            .to_vec())
    }
}
