//! Facts about the texel formats ashlight uses: size, aspect, and how to read a texel back.

use ash::vk;

/// The aspect (colour, depth, depth+stencil) of a format.
pub fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D16_UNORM | vk::Format::D32_SFLOAT | vk::Format::X8_D24_UNORM_PACK32 => {
            vk::ImageAspectFlags::DEPTH
        }
        vk::Format::D16_UNORM_S8_UINT
        | vk::Format::D24_UNORM_S8_UINT
        | vk::Format::D32_SFLOAT_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        vk::Format::S8_UINT => vk::ImageAspectFlags::STENCIL,
        _ => vk::ImageAspectFlags::COLOR,
    }
}

/// Whether the format has a depth aspect.
pub fn is_depth(format: vk::Format) -> bool {
    aspect_of(format).contains(vk::ImageAspectFlags::DEPTH)
}

/// Whether the format has a stencil aspect.
pub fn has_stencil(format: vk::Format) -> bool {
    aspect_of(format).contains(vk::ImageAspectFlags::STENCIL)
}

/// Size facts of a format ashlight can upload and read back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FormatInfo {
    /// Bytes per texel of the aspect that is copied (depth only for depth/stencil formats).
    pub bytes_per_texel: u32,
    /// Channels per texel.
    pub channels: u32,
}

impl FormatInfo {
    /// The facts for `format`, or `None` for a format ashlight does not copy.
    pub fn of(format: vk::Format) -> Option<Self> {
        use vk::Format as F;
        let (bytes_per_texel, channels) = match format {
            F::R8_UNORM | F::R8_SRGB | F::R8_UINT => (1, 1),
            F::R8G8_UNORM => (2, 2),
            F::R8G8B8A8_UNORM | F::R8G8B8A8_SRGB | F::B8G8R8A8_UNORM | F::B8G8R8A8_SRGB => (4, 4),
            F::R16_SFLOAT | F::D16_UNORM => (2, 1),
            F::R16G16B16A16_SFLOAT | F::R16G16B16A16_UNORM => (8, 4),
            F::R32_SFLOAT | F::R32_UINT | F::D32_SFLOAT => (4, 1),
            F::R32G32_SFLOAT => (8, 2),
            F::R32G32B32A32_SFLOAT | F::R32G32B32A32_UINT => (16, 4),
            // Copies of the depth aspect of packed depth/stencil formats are 4 bytes a texel.
            F::X8_D24_UNORM_PACK32 | F::D24_UNORM_S8_UINT | F::D32_SFLOAT_S8_UINT => (4, 1),
            F::B10G11R11_UFLOAT_PACK32 | F::A2B10G10R10_UNORM_PACK32 => (4, 3),
            _ => return None,
        };
        Some(Self {
            bytes_per_texel,
            channels,
        })
    }
}

/// Layer 0 of mip level 0 of a colour image: the subresource of a plain 2D copy.
pub const COLOR_LAYER_0: vk::ImageSubresourceLayers = vk::ImageSubresourceLayers {
    aspect_mask: vk::ImageAspectFlags::COLOR,
    mip_level: 0,
    base_array_layer: 0,
    layer_count: 1,
};

/// A copy between a tightly packed buffer (from offset 0) and all of level 0 of a
/// `width × height` colour image.
pub fn color_copy_region(width: u32, height: u32) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default()
        .image_subresource(COLOR_LAYER_0)
        .image_extent(vk::Extent3D {
            width,
            height,
            depth: 1,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aspects() {
        assert_eq!(
            aspect_of(vk::Format::D32_SFLOAT),
            vk::ImageAspectFlags::DEPTH
        );
        assert_eq!(
            aspect_of(vk::Format::D24_UNORM_S8_UINT),
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        );
        assert_eq!(
            aspect_of(vk::Format::R16G16B16A16_SFLOAT),
            vk::ImageAspectFlags::COLOR
        );
        assert!(has_stencil(vk::Format::D32_SFLOAT_S8_UINT));
        assert!(!has_stencil(vk::Format::D32_SFLOAT));
    }

    #[test]
    fn sizes() {
        assert_eq!(
            FormatInfo::of(vk::Format::R8G8B8A8_SRGB)
                .unwrap()
                .bytes_per_texel,
            4
        );
        assert_eq!(
            FormatInfo::of(vk::Format::R16G16B16A16_SFLOAT)
                .unwrap()
                .bytes_per_texel,
            8
        );
        assert_eq!(
            FormatInfo::of(vk::Format::R32G32B32A32_SFLOAT)
                .unwrap()
                .bytes_per_texel,
            16
        );
        assert!(FormatInfo::of(vk::Format::BC1_RGB_UNORM_BLOCK).is_none());
    }
}
