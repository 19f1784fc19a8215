//! Textures and environment maps on the GPU (docs/textures.md §3, §6, §7).
//!
//! - **Textures**: [`upload_textures`] / [`TextureSet`] turn scene textures into
//!   `R8G8B8A8_SRGB` (sRGB colour) or `R8G8B8A8_UNORM` (linear data) images whose mip chain
//!   is generated on the GPU by a compute shader, or by linear blits where the device cannot
//!   (sRGB averaged in linear light either way; `mipmaps.rs` says why compute), with samplers
//!   from the glTF sampler state ([`sampler_desc`]), anisotropic filtering when offered, and
//!   1×1 [`DefaultTexture`]s for material slots without a texture.
//! - **Environment**: [`EquirectImage`] loads a Radiance `.hdr`; [`EnvironmentMaps`] converts
//!   it to a cube map ([`cube`] documents the face convention) and computes the image-based
//!   lighting maps — diffuse irradiance, prefiltered specular per roughness, split-sum BRDF
//!   table — by compute passes, cached on disk ([`cache`] documents the file and folder).
//!
//! Everything is uploaded and computed with one-shot submissions at load time and left in
//! [`TEXTURE_ACCESS`] (`SHADER_READ_ONLY_OPTIMAL`), so the per-frame passes bind the views
//! and samplers (push descriptors) without barriers.

mod bake;
pub mod cache;
pub(crate) mod compute;
pub mod cube;
mod environment;
mod equirect;
mod error;
pub(crate) mod hash;
mod host_mips;
mod mipmaps;
mod params;
mod sampler;
mod set;
mod staging;
mod upload;

pub use cache::{CacheDir, CACHE_DIR_ENV};
pub use cube::{cube_direction, cube_texel_direction, direction_to_cube};
pub use environment::{
    CacheStatus, EnvironmentMaps, EnvironmentOptions, EnvironmentStats, BRDF_LUT_FORMAT,
    ENVIRONMENT_FORMAT,
};
pub use equirect::{direction_to_equirect_uv, EquirectImage};
pub use error::TextureError;
pub use mipmaps::{check_blit_support, check_format_features, BLIT_FEATURES};
pub use params::{EnvironmentParams, MAX_ENVIRONMENT_SIZE};
pub use sampler::{sampler_desc, uses_mipmaps, MAX_ANISOTROPY};
pub use set::{DefaultTexture, TextureSet};
pub use upload::{
    texture_format, upload_textures, upload_textures_submitted, upload_textures_with, GpuTexture,
    MipGeneration, TextureBinding, UploadStats, TEXTURE_ACCESS,
};
