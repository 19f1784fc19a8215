//! The steps of [`Image::new`](super::Image::new): checking the description, the create
//! info, the image with its bound memory, and the default view.

use super::{allocate, create_view, own_format_view_usage, ImageDesc, ImageKind};
use crate::context::Context;
use crate::deferred::Garbage;
use crate::error::{DeviceError, Result, VkResultExt};
use crate::format::aspect_of;
use crate::live::ObjectKind;
use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;

/// Rejects an image description with a zero dimension, more mips than its full chain, or
/// cube faces that are not square or not a multiple of 6 layers.
pub(super) fn validate_image_desc(desc: &ImageDesc) -> Result<()> {
    if desc.width == 0 || desc.height == 0 || desc.mip_levels == 0 || desc.array_layers == 0 {
        return Err(DeviceError::InvalidArgument(format!(
            "image {:?} has a zero dimension: {}x{}, {} mips, {} layers",
            desc.name, desc.width, desc.height, desc.mip_levels, desc.array_layers
        )));
    }
    if desc.mip_levels > ImageDesc::full_mip_chain(desc.width, desc.height) {
        return Err(DeviceError::InvalidArgument(format!(
            "image {:?}: {} mip levels exceed the full chain of {}x{}",
            desc.name, desc.mip_levels, desc.width, desc.height
        )));
    }
    if matches!(desc.kind, ImageKind::Cube | ImageKind::CubeArray)
        && (!desc.array_layers.is_multiple_of(6) || desc.width != desc.height)
    {
        return Err(DeviceError::InvalidArgument(format!(
            "cube image {:?} needs square faces and a multiple of 6 layers",
            desc.name
        )));
    }
    Ok(())
}

/// The create info of an optimally tiled 2D image as `desc` describes it; fails on a sample
/// count Vulkan does not have.
pub(super) fn image_create_info(desc: &ImageDesc) -> Result<vk::ImageCreateInfo<'static>> {
    Ok(vk::ImageCreateInfo::default()
        .flags(
            match desc.kind {
                ImageKind::Cube | ImageKind::CubeArray => vk::ImageCreateFlags::CUBE_COMPATIBLE,
                ImageKind::D2 | ImageKind::D2Array => vk::ImageCreateFlags::empty(),
            } | if desc.mutable_format {
                vk::ImageCreateFlags::MUTABLE_FORMAT | vk::ImageCreateFlags::EXTENDED_USAGE
            } else {
                vk::ImageCreateFlags::empty()
            },
        )
        .image_type(vk::ImageType::TYPE_2D)
        .format(desc.format)
        .extent(vk::Extent3D {
            width: desc.width,
            height: desc.height,
            depth: 1,
        })
        .mip_levels(desc.mip_levels)
        .array_layers(desc.array_layers)
        .samples(sample_count(desc.samples)?)
        .tiling(vk::ImageTiling::OPTIMAL)
        .usage(desc.usage)
        .sharing_mode(vk::SharingMode::EXCLUSIVE)
        .initial_layout(vk::ImageLayout::UNDEFINED))
}

/// The Vulkan sample count of `samples` samples per texel, or an error for a count Vulkan
/// lacks.
fn sample_count(samples: u32) -> Result<vk::SampleCountFlags> {
    Ok(match samples {
        1 => vk::SampleCountFlags::TYPE_1,
        2 => vk::SampleCountFlags::TYPE_2,
        4 => vk::SampleCountFlags::TYPE_4,
        8 => vk::SampleCountFlags::TYPE_8,
        16 => vk::SampleCountFlags::TYPE_16,
        n => {
            return Err(DeviceError::InvalidArgument(format!(
                "{n} samples per texel is not a Vulkan sample count"
            )))
        }
    })
}

/// Creates the image of `info`, allocates device-local memory for it, binds it and names the
/// image. On failure nothing is left behind (the image is destroyed, or deferred once it
/// has memory).
pub(super) fn create_bound_image(
    ctx: &Context,
    desc: &ImageDesc,
    info: &vk::ImageCreateInfo<'_>,
) -> Result<(vk::Image, Allocation)> {
    let device = ctx.device();
    // SAFETY: valid create info; destroyed through the deferred queue.
    let raw = unsafe { device.create_image(info, None) }.vk("vkCreateImage")?;
    // SAFETY: `raw` is a live image of this device.
    let requirements = unsafe { device.get_image_memory_requirements(raw) };
    let allocation = match allocate(
        ctx,
        &desc.name,
        requirements,
        MemoryLocation::GpuOnly,
        false,
    ) {
        Ok(a) => a,
        Err(e) => {
            // SAFETY: `raw` was just created, has no memory and nothing uses it.
            unsafe { device.destroy_image(raw, None) };
            return Err(e);
        }
    };
    ctx.created(ObjectKind::Image);
    // SAFETY: `raw` has no memory bound yet and `allocation` was made for its requirements.
    if let Err(e) =
        unsafe { device.bind_image_memory(raw, allocation.memory(), allocation.offset()) }
    {
        ctx.defer(Garbage::Image(raw, allocation));
        return Err(e).vk("vkBindImageMemory");
    }
    ctx.set_name(raw, &desc.name);
    Ok((raw, allocation))
}

/// The default view of every level and layer of `image` (a cube view for a cube), or a null
/// view when its usage allows none (transfer-only).
pub(super) fn default_view(
    ctx: &Context,
    image: vk::Image,
    desc: &ImageDesc,
) -> Result<vk::ImageView> {
    let view_type = match (desc.kind, desc.array_layers) {
        (ImageKind::Cube, 6) => vk::ImageViewType::CUBE,
        (ImageKind::Cube, _) => vk::ImageViewType::CUBE_ARRAY,
        (ImageKind::D2, 1) => vk::ImageViewType::TYPE_2D,
        (ImageKind::D2, _) | (ImageKind::D2Array, _) => vk::ImageViewType::TYPE_2D_ARRAY,
        (ImageKind::CubeArray, _) => vk::ImageViewType::CUBE_ARRAY,
    };
    let range = vk::ImageSubresourceRange {
        aspect_mask: aspect_of(desc.format),
        base_mip_level: 0,
        level_count: desc.mip_levels,
        base_array_layer: 0,
        layer_count: desc.array_layers,
    };
    // Views need a usage that reads or renders the image; transfer-only images have none.
    let viewable = desc.usage.intersects(
        vk::ImageUsageFlags::SAMPLED
            | vk::ImageUsageFlags::STORAGE
            | vk::ImageUsageFlags::COLOR_ATTACHMENT
            | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
            | vk::ImageUsageFlags::INPUT_ATTACHMENT
            | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
    );
    if !viewable {
        return Ok(vk::ImageView::null());
    }
    create_view(
        ctx,
        image,
        desc.format,
        view_type,
        range,
        own_format_view_usage(desc),
    )
}
