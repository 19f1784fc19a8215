//! GPU resources backed by gpu-allocator: [`Buffer`], [`Image`] (2D or cube, mips, layers,
//! samples) with its default [`vk::ImageView`], and extra [`ImageView`]s (samplers:
//! `sampler.rs`).
//!
//! Each keeps its [`Context`] alive and, when dropped, hands its Vulkan objects to the
//! context's deferred-destruction queue: they are destroyed once the GPU has passed every
//! submission made before the drop.

use crate::context::Context;
use crate::deferred::Garbage;
use crate::error::{DeviceError, Result, VkResultExt};
use crate::format::{aspect_of, FormatInfo};
use crate::live::ObjectKind;
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
pub use gpu_allocator::MemoryLocation;

mod image_create;
use image_create::{create_bound_image, default_view, image_create_info, validate_image_desc};

/// How to create a [`Buffer`].
#[derive(Clone, Debug)]
pub struct BufferDesc<'a> {
    /// Debug name (shown by the validation layer).
    pub name: &'a str,
    /// Size in bytes (non-zero).
    pub size: u64,
    /// Usage flags.
    pub usage: vk::BufferUsageFlags,
    /// Where the memory lives: `GpuOnly`, `CpuToGpu` (uploads) or `GpuToCpu` (readback).
    pub location: MemoryLocation,
}

/// A buffer and its memory.
pub struct Buffer {
    ctx: Context,
    raw: vk::Buffer,
    allocation: Option<Allocation>,
    size: u64,
    usage: vk::BufferUsageFlags,
}

impl std::fmt::Debug for Buffer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Buffer")
            .field("raw", &self.raw)
            .field("size", &self.size)
            .finish()
    }
}

fn allocate(
    ctx: &Context,
    name: &str,
    requirements: vk::MemoryRequirements,
    location: MemoryLocation,
    linear: bool,
) -> Result<Allocation> {
    ctx.allocator()
        .allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })
        .map_err(|source| DeviceError::Allocation {
            what: name.to_owned(),
            source,
        })
}

impl Buffer {
    /// Creates a buffer and binds memory to it.
    pub fn new(ctx: &Context, desc: &BufferDesc<'_>) -> Result<Self> {
        if desc.size == 0 {
            return Err(DeviceError::InvalidArgument(format!(
                "buffer {:?} has size 0",
                desc.name
            )));
        }
        let device = ctx.device();
        let info = vk::BufferCreateInfo::default()
            .size(desc.size)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info; the buffer is destroyed through the deferred queue.
        let raw = unsafe { device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        let requirements = unsafe { device.get_buffer_memory_requirements(raw) };
        let allocation = match allocate(ctx, desc.name, requirements, desc.location, true) {
            Ok(a) => a,
            Err(e) => {
                unsafe { device.destroy_buffer(raw, None) };
                return Err(e);
            }
        };
        ctx.created(ObjectKind::Buffer);
        // SAFETY: the allocation satisfies the buffer's requirements and is unbound.
        if let Err(e) =
            unsafe { device.bind_buffer_memory(raw, allocation.memory(), allocation.offset()) }
        {
            ctx.defer(Garbage::Buffer(raw, allocation));
            return Err(e).vk("vkBindBufferMemory");
        }
        ctx.set_name(raw, desc.name);
        Ok(Self {
            ctx: ctx.clone(),
            raw,
            allocation: Some(allocation),
            size: desc.size,
            usage: desc.usage,
        })
    }

    /// The Vulkan handle.
    pub fn raw(&self) -> vk::Buffer {
        self.raw
    }

    /// Size in bytes.
    pub fn size(&self) -> u64 {
        self.size
    }

    /// Usage flags it was created with.
    pub fn usage(&self) -> vk::BufferUsageFlags {
        self.usage
    }

    /// Whether the host can write the buffer's memory and the device sees those writes
    /// without a flush (mapped and `HOST_COHERENT`): device-local memory is that on a
    /// unified-memory device such as lavapipe or an integrated GPU.
    pub fn is_host_coherent(&self) -> bool {
        self.allocation.as_ref().is_some_and(|a| {
            a.mapped_ptr().is_some()
                && a.memory_properties()
                    .contains(vk::MemoryPropertyFlags::HOST_COHERENT)
        })
    }

    /// The mapped memory of a host-visible buffer.
    pub fn mapped(&self) -> Option<&[u8]> {
        let a = self.allocation.as_ref()?;
        a.mapped_slice().map(|s| &s[..self.size as usize])
    }

    /// The mapped memory of a host-visible buffer, writable.
    pub fn mapped_mut(&mut self) -> Option<&mut [u8]> {
        let size = self.size as usize;
        let a = self.allocation.as_mut()?;
        a.mapped_slice_mut().map(|s| &mut s[..size])
    }

    /// Copies `data` into a host-visible buffer at `offset`.
    pub fn write(&mut self, offset: u64, data: &[u8]) -> Result<()> {
        let size = self.size;
        let mapped = self
            .mapped_mut()
            .ok_or_else(|| DeviceError::InvalidArgument("buffer is not host-visible".into()))?;
        let end = offset
            .checked_add(data.len() as u64)
            .filter(|&end| end <= size)
            .ok_or_else(|| {
                DeviceError::InvalidArgument(format!(
                    "{} bytes at offset {offset} do not fit a buffer of {size}",
                    data.len()
                ))
            })?;
        mapped[offset as usize..end as usize].copy_from_slice(data);
        Ok(())
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let Some(allocation) = self.allocation.take() {
            self.ctx.defer(Garbage::Buffer(self.raw, allocation));
        }
    }
}

/// The shape of an [`Image`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum ImageKind {
    /// A 2D image (or 2D array).
    #[default]
    D2,
    /// A cube map: `array_layers` is a multiple of 6 and the default view is a cube.
    Cube,
    /// A 2D array whose default view is a 2D array view even with one layer.
    D2Array,
    /// A cube array whose default view is a cube array view even with six layers.
    CubeArray,
}

/// How to create an [`Image`].
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ImageDesc {
    /// Debug name.
    pub name: String,
    /// Texel format.
    pub format: vk::Format,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Mip levels (1 for none).
    pub mip_levels: u32,
    /// Array layers (6 for a cube).
    pub array_layers: u32,
    /// Samples per texel (1 or 4, ...).
    pub samples: u32,
    /// Usage flags.
    pub usage: vk::ImageUsageFlags,
    /// 2D or cube.
    pub kind: ImageKind,
    /// Views may use another format of the same size class (`R8G8B8A8_UNORM` views of an
    /// `_SRGB` image, say), with usages only that format supports, such as storage
    /// (`MUTABLE_FORMAT` and `EXTENDED_USAGE`).
    pub mutable_format: bool,
}

impl ImageDesc {
    /// A single-level, single-layer, single-sample 2D image.
    pub fn d2(
        name: &str,
        format: vk::Format,
        width: u32,
        height: u32,
        usage: vk::ImageUsageFlags,
    ) -> Self {
        Self {
            name: name.into(),
            format,
            width,
            height,
            mip_levels: 1,
            array_layers: 1,
            samples: 1,
            usage,
            kind: ImageKind::D2,
            mutable_format: false,
        }
    }

    /// The number of mip levels of a full chain for this size.
    pub fn full_mip_chain(width: u32, height: u32) -> u32 {
        32 - width.max(height).max(1).leading_zeros()
    }
}

/// An image, its memory and a default view of all its levels and layers.
pub struct Image {
    ctx: Context,
    raw: vk::Image,
    view: vk::ImageView,
    allocation: Option<Allocation>,
    desc: ImageDesc,
}

impl std::fmt::Debug for Image {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Image")
            .field("raw", &self.raw)
            .field("desc", &self.desc)
            .finish()
    }
}

impl Image {
    /// Creates an image, binds device-local memory and creates its default view.
    pub fn new(ctx: &Context, desc: &ImageDesc) -> Result<Self> {
        validate_image_desc(desc)?;
        let info = image_create_info(desc)?;
        let (raw, allocation) = create_bound_image(ctx, desc, &info)?;
        let view = match default_view(ctx, raw, desc) {
            Ok(v) => v,
            Err(e) => {
                ctx.defer(Garbage::Image(raw, allocation));
                return Err(e);
            }
        };
        Ok(Self {
            ctx: ctx.clone(),
            raw,
            view,
            allocation: Some(allocation),
            desc: desc.clone(),
        })
    }

    /// The Vulkan handle.
    pub fn raw(&self) -> vk::Image {
        self.raw
    }

    /// The default view: every level and layer (a cube view for cube images). Null for an
    /// image whose usage allows no views (transfer-only).
    pub fn view(&self) -> vk::ImageView {
        self.view
    }

    /// What the image was created with.
    pub fn desc(&self) -> &ImageDesc {
        &self.desc
    }

    /// Its format.
    pub fn format(&self) -> vk::Format {
        self.desc.format
    }

    /// Width and height of level 0.
    pub fn extent(&self) -> vk::Extent2D {
        vk::Extent2D {
            width: self.desc.width,
            height: self.desc.height,
        }
    }

    /// Every level and layer, with the aspect of its format.
    pub fn full_range(&self) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange {
            aspect_mask: aspect_of(self.desc.format),
            base_mip_level: 0,
            level_count: self.desc.mip_levels,
            base_array_layer: 0,
            layer_count: self.desc.array_layers,
        }
    }

    /// Size and aspect facts of its format.
    pub fn format_info(&self) -> Option<FormatInfo> {
        FormatInfo::of(self.desc.format)
    }

    /// Creates another view, e.g. one cube face or one mip level.
    pub fn create_view(
        &self,
        view_type: vk::ImageViewType,
        range: vk::ImageSubresourceRange,
    ) -> Result<ImageView> {
        let raw = create_view(
            &self.ctx,
            self.raw,
            self.desc.format,
            view_type,
            range,
            own_format_view_usage(&self.desc),
        )?;
        Ok(ImageView {
            ctx: self.ctx.clone(),
            raw,
        })
    }
}

/// The usages a view in the image's own format may have: all of the image's, except storage
/// for a mutable-format image (its storage views use another format of the class).
fn own_format_view_usage(desc: &ImageDesc) -> Option<vk::ImageUsageFlags> {
    desc.mutable_format
        .then(|| desc.usage & !vk::ImageUsageFlags::STORAGE)
}

fn create_view(
    ctx: &Context,
    image: vk::Image,
    format: vk::Format,
    view_type: vk::ImageViewType,
    range: vk::ImageSubresourceRange,
    usage: Option<vk::ImageUsageFlags>,
) -> Result<vk::ImageView> {
    let mut usage_info = vk::ImageViewUsageCreateInfo::default().usage(usage.unwrap_or_default());
    let mut info = vk::ImageViewCreateInfo::default()
        .image(image)
        .view_type(view_type)
        .format(format)
        .subresource_range(range);
    if usage.is_some() {
        info = info.push_next(&mut usage_info);
    }
    // SAFETY: `image` is a live image of this device; the view is destroyed before it.
    let view = unsafe { ctx.device().create_image_view(&info, None) }.vk("vkCreateImageView")?;
    ctx.created(ObjectKind::ImageView);
    Ok(view)
}

impl Drop for Image {
    fn drop(&mut self) {
        if self.view != vk::ImageView::null() {
            self.ctx.defer(Garbage::ImageView(self.view));
        }
        if let Some(allocation) = self.allocation.take() {
            self.ctx.defer(Garbage::Image(self.raw, allocation));
        }
    }
}

/// An extra view of an [`Image`]. Keep the image alive as long as the view is used.
pub struct ImageView {
    ctx: Context,
    raw: vk::ImageView,
}

impl ImageView {
    /// A view of any image of this device, including one owned elsewhere (an imported
    /// image). The image must outlive every use of the view.
    pub fn of_raw_image(
        ctx: &Context,
        image: vk::Image,
        format: vk::Format,
        view_type: vk::ImageViewType,
        range: vk::ImageSubresourceRange,
    ) -> Result<Self> {
        let raw = create_view(ctx, image, format, view_type, range, None)?;
        Ok(Self {
            ctx: ctx.clone(),
            raw,
        })
    }

    /// The Vulkan handle.
    pub fn raw(&self) -> vk::ImageView {
        self.raw
    }
}

impl Drop for ImageView {
    fn drop(&mut self) {
        self.ctx.defer(Garbage::ImageView(self.raw));
    }
}
