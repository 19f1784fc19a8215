//! [`Sampler`]: a `VkSampler` made from a [`SamplerDesc`], destroyed through the context's
//! deferred-destruction queue once the GPU has passed every submission made before the drop.

use crate::context::Context;
use crate::deferred::Garbage;
use crate::error::{Result, VkResultExt};
use crate::live::ObjectKind;
use ash::vk;

/// How to create a [`Sampler`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplerDesc {
    /// Magnification filter.
    pub mag_filter: vk::Filter,
    /// Minification filter.
    pub min_filter: vk::Filter,
    /// Filter between mip levels.
    pub mipmap_mode: vk::SamplerMipmapMode,
    /// Wrap mode along u, v and w.
    pub address_mode: [vk::SamplerAddressMode; 3],
    /// Anisotropic filtering (clamped to the device's maximum; ignored without support).
    pub max_anisotropy: Option<f32>,
    /// Depth comparison for shadow maps.
    pub compare: Option<vk::CompareOp>,
    /// Border colour for `CLAMP_TO_BORDER`.
    pub border_color: vk::BorderColor,
}

impl Default for SamplerDesc {
    /// Trilinear, repeat, no anisotropy.
    fn default() -> Self {
        Self {
            mag_filter: vk::Filter::LINEAR,
            min_filter: vk::Filter::LINEAR,
            mipmap_mode: vk::SamplerMipmapMode::LINEAR,
            address_mode: [vk::SamplerAddressMode::REPEAT; 3],
            max_anisotropy: None,
            compare: None,
            border_color: vk::BorderColor::FLOAT_OPAQUE_WHITE,
        }
    }
}

/// A sampler.
pub struct Sampler {
    ctx: Context,
    raw: vk::Sampler,
}

impl Sampler {
    /// Creates a sampler.
    pub fn new(ctx: &Context, desc: &SamplerDesc) -> Result<Self> {
        let anisotropy = match (desc.max_anisotropy, ctx.capabilities().max_anisotropy) {
            (Some(wanted), Some(max)) if wanted > 1.0 => Some(wanted.min(max)),
            _ => None,
        };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(desc.mag_filter)
            .min_filter(desc.min_filter)
            .mipmap_mode(desc.mipmap_mode)
            .address_mode_u(desc.address_mode[0])
            .address_mode_v(desc.address_mode[1])
            .address_mode_w(desc.address_mode[2])
            .anisotropy_enable(anisotropy.is_some())
            .max_anisotropy(anisotropy.unwrap_or(1.0))
            .compare_enable(desc.compare.is_some())
            .compare_op(desc.compare.unwrap_or(vk::CompareOp::ALWAYS))
            .min_lod(0.0)
            .max_lod(vk::LOD_CLAMP_NONE)
            .border_color(desc.border_color);
        // SAFETY: valid create info; destroyed through the deferred queue.
        let raw = unsafe { ctx.device().create_sampler(&info, None) }.vk("vkCreateSampler")?;
        ctx.created(ObjectKind::Sampler);
        Ok(Self {
            ctx: ctx.clone(),
            raw,
        })
    }

    /// The Vulkan handle.
    pub fn raw(&self) -> vk::Sampler {
        self.raw
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        self.ctx.defer(Garbage::Sampler(self.raw));
    }
}
