//! [`EnvironmentMaps`]: an equirectangular environment as a cube map plus its image-based
//! lighting maps (diffuse irradiance, prefiltered specular, split-sum BRDF table), computed
//! by compute passes once and then taken from the disk cache.

use super::bake::{bake, shader_hash};
pub use super::bake::{BRDF_LUT_FORMAT, ENVIRONMENT_FORMAT};
use super::cache::{cache_file, decode, encode, store, CacheDir, CachedImage, FORMAT_VERSION};
use super::equirect::EquirectImage;
use super::error::TextureError;
use super::hash::Fnv128;
use super::mipmaps::{check_blit_support, check_format_features};
use super::params::EnvironmentParams;
use super::staging::{layout, levels_bytes, regions, Staging};
use super::upload::TEXTURE_ACCESS;
use ash::vk;
use ashlight_device::{
    buffer_barrier, image_barrier, Access, Context, Image, ImageDesc, ImageKind, Sampler,
    SamplerDesc,
};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to load an environment.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct EnvironmentOptions {
    /// Sizes and sample counts.
    pub params: EnvironmentParams,
    /// Where the computed maps are cached.
    pub cache: CacheDir,
}

/// Where the maps of the last load came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CacheStatus {
    /// Uploaded from the cache file; no compute pass ran.
    Hit,
    /// No cache file: computed (and stored unless storing failed, see
    /// [`EnvironmentStats::store_error`]).
    Miss,
    /// A cache file existed but was unusable (the reason): computed and rewritten.
    Rejected(String),
    /// Caching disabled (or no cache folder could be determined): computed.
    Disabled,
}

/// What loading the environment did.
#[derive(Clone, Debug)]
pub struct EnvironmentStats {
    /// Hit, miss, rejected file or disabled.
    pub cache: CacheStatus,
    /// The cache file used or written, if any.
    pub cache_file: Option<PathBuf>,
    /// Compute dispatches recorded (0 on a cache hit).
    pub compute_dispatches: u32,
    /// Wall time of the GPU work: upload and the compute passes and mips (miss), or the
    /// upload from the cache (hit), waiting included.
    pub gpu_time: Duration,
    /// Why storing the cache file failed, when it did (loading still succeeds).
    pub store_error: Option<String>,
}

/// The GPU environment maps, every image left in [`TEXTURE_ACCESS`]
/// (`SHADER_READ_ONLY_OPTIMAL`, sampled by graphics and compute shaders).
///
/// | map | image | sample with |
/// |---|---|---|
/// | environment (skybox, mirror reflections) | cube, [`ENVIRONMENT_FORMAT`], full mip chain | [`Self::cube_sampler`], direction `d` |
/// | diffuse irradiance `E(n)/π` | cube, one level | [`Self::cube_sampler`], normal `n`; Lambert = albedo × value |
/// | prefiltered specular | cube, level `k` ↔ roughness `k/(levels−1)` | [`Self::cube_sampler`], `r = reflect(−v, n)`, `lod = roughness · (levels − 1)` |
/// | split-sum BRDF | 2D, [`BRDF_LUT_FORMAT`] | [`Self::lut_sampler`], `uv = (n·v, roughness)`; specular = prefiltered · (F0·R + G) |
pub struct EnvironmentMaps {
    cube: Image,
    irradiance: Image,
    prefiltered: Image,
    brdf_lut: Image,
    cube_sampler: Sampler,
    lut_sampler: Sampler,
    params: EnvironmentParams,
    stats: EnvironmentStats,
}

fn usage() -> vk::ImageUsageFlags {
    vk::ImageUsageFlags::SAMPLED
        | vk::ImageUsageFlags::STORAGE
        | vk::ImageUsageFlags::TRANSFER_SRC
        | vk::ImageUsageFlags::TRANSFER_DST
}

fn cube_image(ctx: &Context, name: &str, size: u32, levels: u32) -> Result<Image, TextureError> {
    Ok(Image::new(
        ctx,
        &ImageDesc {
            mip_levels: levels,
            array_layers: 6,
            kind: ImageKind::Cube,
            ..ImageDesc::d2(name, ENVIRONMENT_FORMAT, size, size, usage())
        },
    )?)
}

/// The cache key: the source's hash, every parameter, the formats and the passes' SPIR-V.
fn cache_key(source: &EquirectImage, params: &EnvironmentParams) -> u128 {
    let mut h = Fnv128::default();
    h.write(b"ashlight environment")
        .write_u32(FORMAT_VERSION)
        .write(&source.content_hash().to_le_bytes())
        .write_u32(ENVIRONMENT_FORMAT.as_raw() as u32)
        .write_u32(BRDF_LUT_FORMAT.as_raw() as u32)
        .write(&shader_hash().to_le_bytes());
    params.hash_into(&mut h);
    h.finish()
}

impl EnvironmentMaps {
    /// Loads a Radiance `.hdr` file and prepares its maps (from the cache when possible).
    pub fn load(
        ctx: &Context,
        path: impl AsRef<Path>,
        options: &EnvironmentOptions,
    ) -> Result<Self, TextureError> {
        Self::from_equirect(ctx, &EquirectImage::load(path)?, options)
    }

    /// Prepares the maps of an equirectangular image: from the cache file when one with the
    /// same key is usable, else by the compute passes (then stored in the cache).
    pub fn from_equirect(
        ctx: &Context,
        source: &EquirectImage,
        options: &EnvironmentOptions,
    ) -> Result<Self, TextureError> {
        let params = options.params;
        params.validate()?;
        check_blit_support(ctx, ENVIRONMENT_FORMAT)?;
        check_format_features(
            ctx,
            ENVIRONMENT_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE,
            "the environment passes write it as a storage image",
        )?;
        check_format_features(
            ctx,
            BRDF_LUT_FORMAT,
            vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR,
            "the BRDF lookup table is filtered",
        )?;
        let p = &params;
        let lut_desc = ImageDesc::d2(
            "brdf lut",
            BRDF_LUT_FORMAT,
            p.brdf_lut_size,
            p.brdf_lut_size,
            vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_SRC
                | vk::ImageUsageFlags::TRANSFER_DST,
        );
        let mut maps = Self {
            cube: cube_image(ctx, "environment", p.cube_size, p.cube_levels())?,
            irradiance: cube_image(ctx, "irradiance", p.irradiance_size, 1)?,
            prefiltered: cube_image(ctx, "prefiltered", p.prefiltered_size, p.prefiltered_levels)?,
            brdf_lut: Image::new(ctx, &lut_desc)?,
            cube_sampler: Sampler::new(
                ctx,
                &SamplerDesc {
                    address_mode: [vk::SamplerAddressMode::CLAMP_TO_EDGE; 3],
                    ..SamplerDesc::default()
                },
            )?,
            lut_sampler: Sampler::new(
                ctx,
                &SamplerDesc {
                    mipmap_mode: vk::SamplerMipmapMode::NEAREST,
                    address_mode: [vk::SamplerAddressMode::CLAMP_TO_EDGE; 3],
                    ..SamplerDesc::default()
                },
            )?,
            params,
            stats: EnvironmentStats {
                cache: CacheStatus::Disabled,
                cache_file: None,
                compute_dispatches: 0,
                gpu_time: Duration::ZERO,
                store_error: None,
            },
        };
        let key = cache_key(source, &params);
        let file = options.cache.resolve().map(|dir| cache_file(&dir, key));
        maps.stats.cache_file = file.clone();
        if let Some(file) = &file {
            match std::fs::read(file) {
                Ok(bytes) => match maps.upload_cached(ctx, &bytes, key) {
                    Ok(()) => {
                        maps.stats.cache = CacheStatus::Hit;
                        return Ok(maps);
                    }
                    Err(CachedError::Unusable(reason)) => {
                        tracing::warn!("ignoring environment cache {}: {reason}", file.display());
                        maps.stats.cache = CacheStatus::Rejected(reason);
                    }
                    Err(CachedError::Gpu(e)) => return Err(e),
                },
                Err(_) => maps.stats.cache = CacheStatus::Miss,
            }
        }
        let start = Instant::now();
        maps.stats.compute_dispatches = bake(ctx, &maps.targets(), source, &params)?;
        maps.stats.gpu_time = start.elapsed();
        if let Some(file) = &file {
            let images = read_images(ctx, &maps.images())?;
            if let Err(e) = store(file, &encode(key, &images)) {
                tracing::warn!("cannot store environment cache {}: {e}", file.display());
                maps.stats.store_error = Some(e.to_string());
            }
        }
        Ok(maps)
    }

    fn images(&self) -> [&Image; 4] {
        [
            &self.cube,
            &self.irradiance,
            &self.prefiltered,
            &self.brdf_lut,
        ]
    }

    fn targets(&self) -> super::bake::Targets<'_> {
        super::bake::Targets {
            cube: &self.cube,
            irradiance: &self.irradiance,
            prefiltered: &self.prefiltered,
            brdf_lut: &self.brdf_lut,
            cube_sampler: &self.cube_sampler,
        }
    }

    /// Uploads a cache file's images, after checking they are exactly the expected ones.
    fn upload_cached(&mut self, ctx: &Context, bytes: &[u8], key: u128) -> Result<(), CachedError> {
        let cached = decode(bytes, key).map_err(CachedError::Unusable)?;
        let images = self.images();
        if cached.len() != images.len() {
            return Err(CachedError::Unusable(format!(
                "{} images, expected {}",
                cached.len(),
                images.len()
            )));
        }
        let mut sizes = Vec::new();
        for (c, i) in cached.iter().zip(images) {
            let d = i.desc();
            let want = levels_bytes(i, 0..d.mip_levels).map_err(CachedError::Gpu)?;
            if (
                c.format,
                c.width,
                c.height,
                c.levels,
                c.layers,
                c.data.len() as u64,
            ) != (
                d.format.as_raw(),
                d.width,
                d.height,
                d.mip_levels,
                d.array_layers,
                want,
            ) {
                return Err(CachedError::Unusable(format!(
                    "image {:?} does not match the expected format or size",
                    d.name
                )));
            }
            sizes.push(want);
        }
        let (offsets, total) = layout(&sizes);
        let copies = images
            .iter()
            .zip(&offsets)
            .map(|(i, &o)| regions(i, 0..i.desc().mip_levels, o))
            .collect::<Result<Vec<_>, _>>()
            .map_err(CachedError::Gpu)?;
        let chunks: Vec<&[u8]> = cached.iter().map(|c| c.data.as_slice()).collect();
        let staging = Staging::upload(ctx, &chunks, &offsets, total).map_err(CachedError::Gpu)?;
        let start = Instant::now();
        ctx.submit_and_wait(|cmd| {
            let to_dst: Vec<_> = images
                .iter()
                .filter_map(|i| {
                    image_barrier(
                        Access::Nothing,
                        Access::TransferWrite,
                        i.raw(),
                        i.full_range(),
                    )
                })
                .collect();
            ctx.cmd_barriers(cmd, &to_dst, &[]);
            for (i, r) in images.iter().zip(&copies) {
                staging.cmd_copy_to(ctx, cmd, i, r);
            }
            let ready: Vec<_> = images
                .iter()
                .filter_map(|i| {
                    image_barrier(
                        Access::TransferWrite,
                        TEXTURE_ACCESS,
                        i.raw(),
                        i.full_range(),
                    )
                })
                .collect();
            ctx.cmd_barriers(cmd, &ready, &[]);
            Ok(())
        })
        .map_err(|e| CachedError::Gpu(e.into()))?;
        self.stats.gpu_time = start.elapsed();
        Ok(())
    }

    /// The environment cube (full mip chain): skybox and mirror reflections.
    pub fn cube(&self) -> &Image {
        &self.cube
    }

    /// The diffuse irradiance cube, holding `E(n)/π`.
    pub fn irradiance(&self) -> &Image {
        &self.irradiance
    }

    /// The prefiltered specular cube; level `k` is roughness `k / (levels − 1)`.
    pub fn prefiltered(&self) -> &Image {
        &self.prefiltered
    }

    /// The split-sum BRDF lookup table: `uv = (n·v, roughness)`, R = scale, G = bias.
    pub fn brdf_lut(&self) -> &Image {
        &self.brdf_lut
    }

    /// Trilinear, clamp-to-edge sampler for the three cubes.
    pub fn cube_sampler(&self) -> vk::Sampler {
        self.cube_sampler.raw()
    }

    /// Bilinear, clamp-to-edge sampler for the lookup table.
    pub fn lut_sampler(&self) -> vk::Sampler {
        self.lut_sampler.raw()
    }

    /// The largest LOD of the prefiltered cube (`levels − 1`): `lod = roughness · this`.
    pub fn max_reflection_lod(&self) -> f32 {
        (self.params.prefiltered_levels - 1) as f32
    }

    /// Reads the BRDF table back: `(scale, bias)` per texel, row-major, row = roughness.
    pub fn brdf_lut_texels(&self, ctx: &Context) -> Result<Vec<[f32; 2]>, TextureError> {
        let data = read_images(ctx, &[&self.brdf_lut])?.remove(0).data;
        Ok(data
            .chunks_exact(4)
            .map(|t| {
                [
                    half::f16::from_le_bytes([t[0], t[1]]).to_f32(),
                    half::f16::from_le_bytes([t[2], t[3]]).to_f32(),
                ]
            })
            .collect())
    }

    /// The parameters the maps were made with.
    pub fn params(&self) -> &EnvironmentParams {
        &self.params
    }

    /// What the load did: cache hit or not, dispatches, time.
    pub fn stats(&self) -> &EnvironmentStats {
        &self.stats
    }
}

/// Reads every level and layer of `images` (in [`TEXTURE_ACCESS`], left so) back, in one
/// submission.
fn read_images(ctx: &Context, images: &[&Image]) -> Result<Vec<CachedImage>, TextureError> {
    let sizes = images
        .iter()
        .map(|i| levels_bytes(i, 0..i.desc().mip_levels))
        .collect::<Result<Vec<_>, _>>()?;
    let (offsets, total) = layout(&sizes);
    let copies = images
        .iter()
        .zip(&offsets)
        .map(|(i, &o)| regions(i, 0..i.desc().mip_levels, o))
        .collect::<Result<Vec<_>, _>>()?;
    let staging = Staging::readback(ctx, total)?;
    ctx.submit_and_wait(|cmd| {
        let to_src: Vec<_> = images
            .iter()
            .filter_map(|i| {
                image_barrier(
                    TEXTURE_ACCESS,
                    Access::TransferRead,
                    i.raw(),
                    i.full_range(),
                )
            })
            .collect();
        ctx.cmd_barriers(cmd, &to_src, &[]);
        for (i, r) in images.iter().zip(&copies) {
            staging.cmd_copy_from(ctx, cmd, i, r);
        }
        let host = buffer_barrier(
            Access::TransferWrite,
            Access::HostRead,
            staging.buffer.raw(),
        );
        let back: Vec<_> = images
            .iter()
            .filter_map(|i| {
                image_barrier(
                    Access::TransferRead,
                    TEXTURE_ACCESS,
                    i.raw(),
                    i.full_range(),
                )
            })
            .collect();
        ctx.cmd_barriers(cmd, &back, host.as_slice());
        Ok(())
    })?;
    images
        .iter()
        .zip(offsets.iter().zip(&sizes))
        .map(|(i, (&o, &s))| {
            let d = i.desc();
            Ok(CachedImage {
                format: d.format.as_raw(),
                width: d.width,
                height: d.height,
                levels: d.mip_levels,
                layers: d.array_layers,
                data: staging.bytes(o..o + s)?.to_vec(),
            })
        })
        .collect()
}

/// Why a cache file was not used.
enum CachedError {
    /// The file is unusable: recompute.
    Unusable(String),
    /// The GPU failed: give up.
    Gpu(TextureError),
}
