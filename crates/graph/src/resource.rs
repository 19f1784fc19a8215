//! Descriptions of the graph's resources: transients the graph allocates, and imports that
//! live elsewhere (a host's image, a swapchain image, a persistent shadow map).

use ash::vk;
use ashlight_device::{Access, ImageKind, MemoryLocation};

/// A transient image. Its usage flags are derived from how passes use it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ImageInfo {
    /// Debug name.
    pub name: String,
    /// Format.
    pub format: vk::Format,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Mip levels.
    pub mip_levels: u32,
    /// Array layers.
    pub array_layers: u32,
    /// Samples per texel.
    pub samples: u32,
    /// 2D or cube.
    pub kind: ImageKind,
}

impl ImageInfo {
    /// A single-level, single-layer, single-sample 2D image.
    pub fn d2(name: &str, format: vk::Format, width: u32, height: u32) -> Self {
        Self {
            name: name.into(),
            format,
            width,
            height,
            mip_levels: 1,
            array_layers: 1,
            samples: 1,
            kind: ImageKind::D2,
        }
    }

    /// The same image with `samples` samples per texel.
    pub fn with_samples(mut self, samples: u32) -> Self {
        self.samples = samples;
        self
    }
}

/// A transient buffer. Its usage flags are derived from how passes use it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct BufferInfo {
    /// Debug name.
    pub name: String,
    /// Size in bytes.
    pub size: u64,
    /// Memory location (`GpuOnly` unless the host maps it).
    pub location: MemoryLocation,
}

/// An image owned outside the graph.
#[derive(Clone, Debug)]
pub struct ImportedImage {
    /// Debug name.
    pub name: String,
    /// The image.
    pub image: vk::Image,
    /// A view of all of it (what attachments and shaders use).
    pub view: vk::ImageView,
    /// Its format.
    pub format: vk::Format,
    /// Its extent.
    pub extent: vk::Extent2D,
    /// Mip levels.
    pub mip_levels: u32,
    /// Array layers.
    pub array_layers: u32,
    /// Samples per texel.
    pub samples: u32,
    /// How it was last used before this frame (its layout and pending accesses).
    pub before: Access,
    /// How it must be left after the frame.
    pub after: Access,
}

impl ImportedImage {
    /// Describes an [`ashlight_device::Image`] for import.
    pub fn from_image(image: &ashlight_device::Image, before: Access, after: Access) -> Self {
        let d = image.desc();
        Self {
            name: d.name.clone(),
            image: image.raw(),
            view: image.view(),
            format: d.format,
            extent: image.extent(),
            mip_levels: d.mip_levels,
            array_layers: d.array_layers,
            samples: d.samples,
            before,
            after,
        }
    }
}

/// A buffer owned outside the graph.
#[derive(Clone, Debug)]
pub struct ImportedBuffer {
    /// Debug name.
    pub name: String,
    /// The buffer.
    pub buffer: vk::Buffer,
    /// Its size in bytes.
    pub size: u64,
    /// How it was last used before this frame.
    pub before: Access,
    /// How it must be left after the frame.
    pub after: Access,
}

impl ImportedBuffer {
    /// Describes an [`ashlight_device::Buffer`] for import.
    pub fn from_buffer(
        buffer: &ashlight_device::Buffer,
        name: &str,
        before: Access,
        after: Access,
    ) -> Self {
        Self {
            name: name.into(),
            buffer: buffer.raw(),
            size: buffer.size(),
            before,
            after,
        }
    }
}

/// Where a virtual resource comes from.
#[derive(Clone, Debug)]
pub(crate) enum Origin {
    TransientImage(ImageInfo),
    TransientBuffer(BufferInfo),
    ImportedImage(ImportedImage),
    ImportedBuffer(ImportedBuffer),
}

impl Origin {
    pub(crate) fn is_image(&self) -> bool {
        matches!(self, Origin::TransientImage(_) | Origin::ImportedImage(_))
    }

    pub(crate) fn is_imported(&self) -> bool {
        matches!(self, Origin::ImportedImage(_) | Origin::ImportedBuffer(_))
    }

    /// (format, extent, samples, mips, layers) of an image.
    pub(crate) fn image_shape(&self) -> Option<(vk::Format, vk::Extent2D, u32, u32, u32)> {
        match self {
            Origin::TransientImage(i) => Some((
                i.format,
                vk::Extent2D {
                    width: i.width,
                    height: i.height,
                },
                i.samples,
                i.mip_levels,
                i.array_layers,
            )),
            Origin::ImportedImage(i) => {
                Some((i.format, i.extent, i.samples, i.mip_levels, i.array_layers))
            }
            _ => None,
        }
    }

    /// The access an import arrives in and must leave in.
    pub(crate) fn import_accesses(&self) -> Option<(Access, Access)> {
        match self {
            Origin::ImportedImage(i) => Some((i.before, i.after)),
            Origin::ImportedBuffer(b) => Some((b.before, b.after)),
            _ => None,
        }
    }
}
