//! Textures: decoded pixels plus sampler state and colour space.

use std::sync::Arc;

/// Decoded image pixels, RGBA8, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImageData {
    /// The image's name or URI in the file, if any.
    pub name: Option<String>,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 4` bytes, RGBA, not premultiplied.
    pub pixels: Vec<u8>,
}

/// How texel values are to be interpreted, derived from how materials use the texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColorSpace {
    /// sRGB-encoded colour (base colour and emissive textures): upload as `_SRGB`.
    Srgb,
    /// Linear data (normal, metallic-roughness, occlusion, unused textures): upload as `_UNORM`.
    #[default]
    Linear,
}

/// Magnification / minification filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Filter {
    /// Nearest texel.
    Nearest,
    /// Bilinear.
    #[default]
    Linear,
}

/// How mip levels are chosen when minifying.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MipmapFilter {
    /// No mipmapping (glTF `NEAREST`/`LINEAR` min filters): sample level 0.
    None,
    /// The nearest mip level.
    Nearest,
    /// Blend the two nearest levels (the default when the file does not say).
    #[default]
    Linear,
}

/// Texture coordinate wrapping.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Wrap {
    /// Repeat (glTF default).
    #[default]
    Repeat,
    /// Mirrored repeat.
    MirroredRepeat,
    /// Clamp to edge.
    ClampToEdge,
}

/// Sampler state of a texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Sampler {
    /// Magnification filter.
    pub mag_filter: Filter,
    /// Minification filter within a level.
    pub min_filter: Filter,
    /// Mip level selection.
    pub mipmap_filter: MipmapFilter,
    /// Wrapping in U.
    pub wrap_s: Wrap,
    /// Wrapping in V.
    pub wrap_t: Wrap,
}

/// A texture: shared decoded pixels, sampler and colour space.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// The texture's name in the file, if any.
    pub name: Option<String>,
    /// The glTF image index the pixels came from.
    pub image_index: usize,
    /// The decoded pixels (shared between textures using the same image).
    pub image: Arc<ImageData>,
    /// Sampler state.
    pub sampler: Sampler,
    /// Colour space, from material usage (sRGB for base colour and emissive).
    pub color_space: ColorSpace,
}

impl Texture {
    /// A texture of `width × height` RGBA8 `pixels` (row-major, top row first) in
    /// `color_space`, with the glTF default sampler — for textures made in code rather
    /// than loaded. The pixels are not checked here; the upload refuses a wrong length.
    pub fn from_rgba8(
        name: &str,
        (width, height): (u32, u32),
        pixels: Vec<u8>,
        color_space: ColorSpace,
    ) -> Self {
        Self {
            name: Some(name.into()),
            image_index: 0,
            image: Arc::new(ImageData {
                name: None,
                width,
                height,
                pixels,
            }),
            sampler: Sampler::default(),
            color_space,
        }
    }
}
