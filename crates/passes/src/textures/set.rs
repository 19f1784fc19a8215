//! [`TextureSet`]: every texture of a scene on the GPU, indexed like `Scene::textures`, plus
//! 1×1 default textures for material slots without a texture.

use super::error::TextureError;
use super::upload::{upload_textures_submitted, GpuTexture, TextureBinding, UploadStats};
use ashlight_device::Context;
use ashlight_scene::{ColorSpace, ImageData, Sampler, Scene, Texture, TextureRef};
use std::sync::Arc;

/// A 1×1 texture standing in for a missing material texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DefaultTexture {
    /// White, sRGB: base colour and emissive (the factor alone decides).
    WhiteSrgb,
    /// (128, 128, 255) linear: the flat tangent-space normal (0, 0, 1) (to 8-bit precision).
    FlatNormal,
    /// White, linear: metallic-roughness and occlusion (the factors alone decide).
    WhiteLinear,
}

impl DefaultTexture {
    /// Every default texture, in the order the set stores them.
    pub const ALL: [DefaultTexture; 3] = [
        DefaultTexture::WhiteSrgb,
        DefaultTexture::FlatNormal,
        DefaultTexture::WhiteLinear,
    ];

    /// The texel and colour space.
    pub fn texel(self) -> ([u8; 4], ColorSpace) {
        match self {
            DefaultTexture::WhiteSrgb => ([255; 4], ColorSpace::Srgb),
            DefaultTexture::FlatNormal => ([128, 128, 255, 255], ColorSpace::Linear),
            DefaultTexture::WhiteLinear => ([255; 4], ColorSpace::Linear),
        }
    }

    fn texture(self) -> Texture {
        let (texel, color_space) = self.texel();
        Texture {
            name: Some(format!("default {self:?}")),
            image_index: usize::MAX,
            image: Arc::new(ImageData {
                name: None,
                width: 1,
                height: 1,
                pixels: texel.to_vec(),
            }),
            sampler: Sampler::default(),
            color_space,
        }
    }
}

/// The GPU textures of a scene and the default textures, uploaded in one submission.
pub struct TextureSet {
    textures: Vec<GpuTexture>,
    defaults: Vec<GpuTexture>,
    stats: UploadStats,
}

impl TextureSet {
    /// Uploads every texture of `scene` (each texture index once; textures sharing pixels and
    /// colour space share an image) and the default textures.
    pub fn upload(ctx: &Context, scene: &Scene) -> Result<Self, TextureError> {
        Self::from_textures(ctx, &scene.textures)
    }

    /// Uploads `textures` (indexed as given) and the default textures. The copies and mip
    /// generation are submitted, not waited for ([`upload_textures_submitted`]): later
    /// submissions on the queue see finished textures.
    pub fn from_textures(ctx: &Context, textures: &[Texture]) -> Result<Self, TextureError> {
        let defaults: Vec<Texture> = DefaultTexture::ALL.iter().map(|d| d.texture()).collect();
        let all: Vec<&Texture> = textures.iter().chain(&defaults).collect();
        let (mut uploaded, stats) = upload_textures_submitted(ctx, &all)?;
        let defaults = uploaded.split_off(textures.len());
        Ok(Self {
            textures: uploaded,
            defaults,
            stats,
        })
    }

    /// The texture with this index in the scene's texture list.
    pub fn get(&self, index: usize) -> Option<&GpuTexture> {
        self.textures.get(index)
    }

    /// A default texture.
    pub fn default_texture(&self, which: DefaultTexture) -> &GpuTexture {
        let i = DefaultTexture::ALL
            .iter()
            .position(|&d| d == which)
            .unwrap_or_default();
        &self.defaults[i]
    }

    /// What to bind for a material slot: the referenced texture, or `fallback` when the slot
    /// has no texture or its index is out of range.
    pub fn binding(&self, slot: Option<&TextureRef>, fallback: DefaultTexture) -> TextureBinding {
        slot.and_then(|r| self.get(r.texture))
            .unwrap_or_else(|| self.default_texture(fallback))
            .binding()
    }

    /// The number of scene textures (defaults not counted).
    pub fn len(&self) -> usize {
        self.textures.len()
    }

    /// Whether the scene had no textures.
    pub fn is_empty(&self) -> bool {
        self.textures.is_empty()
    }

    /// What the upload did.
    pub fn stats(&self) -> &UploadStats {
        &self.stats
    }
}
