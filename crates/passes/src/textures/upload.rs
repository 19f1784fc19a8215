//! Texture upload: scene textures become sampled images in their colour space's format with
//! a mip chain (made on the host for CPU devices, else on the GPU by a compute shader or by
//! blits: see `host_mips.rs` and `mipmaps.rs`) and a sampler from their glTF sampler state —
//! many textures in one submission, images shared between textures that use the same pixels
//! the same way.

use super::compute::Kernel;
use super::error::TextureError;
use super::host_mips::mip_chains;
use super::mipmaps::{
    check_blit_support, cmd_generate_mips, cmd_generate_mips_compute, compute_mip_kernel,
    compute_mip_views, MipChain,
};
use super::sampler::{sampler_desc, uses_mipmaps};
use super::staging::{layout, regions, Staging};
use ash::vk;
use ashlight_device::{image_barrier, Access, Context, Image, ImageDesc, Sampler, ShaderStages};
use ashlight_scene::{ColorSpace, ImageData, Texture};
use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How uploaded textures and environment maps are left: sampled by graphics and compute
/// shaders (`SHADER_READ_ONLY_OPTIMAL`). Passes reading them need no barrier.
pub const TEXTURE_ACCESS: Access =
    Access::SampledRead(ShaderStages::GRAPHICS.union(ShaderStages::COMPUTE));

/// The image format of a texture: `R8G8B8A8_SRGB` for sRGB colour (sampling decodes to
/// linear), `R8G8B8A8_UNORM` for linear data.
pub fn texture_format(color_space: ColorSpace) -> vk::Format {
    match color_space {
        ColorSpace::Srgb => vk::Format::R8G8B8A8_SRGB,
        ColorSpace::Linear => vk::Format::R8G8B8A8_UNORM,
    }
}

/// A texture on the GPU: its image (possibly shared with other textures) and its sampler.
pub struct GpuTexture {
    image: Arc<Image>,
    sampler: Sampler,
    color_space: ColorSpace,
}

/// What a shader binds for one texture: a sampled-image view and a sampler, both valid while
/// the owning [`GpuTexture`] (or `TextureSet`) lives; the image is in [`TEXTURE_ACCESS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TextureBinding {
    /// The view of every mip level.
    pub view: vk::ImageView,
    /// The sampler.
    pub sampler: vk::Sampler,
}

impl GpuTexture {
    /// The image (in [`TEXTURE_ACCESS`]).
    pub fn image(&self) -> &Image {
        &self.image
    }

    /// The view of all mip levels.
    pub fn view(&self) -> vk::ImageView {
        self.image.view()
    }

    /// The sampler made from the glTF sampler state.
    pub fn sampler(&self) -> vk::Sampler {
        self.sampler.raw()
    }

    /// View and sampler together.
    pub fn binding(&self) -> TextureBinding {
        TextureBinding {
            view: self.view(),
            sampler: self.sampler(),
        }
    }

    /// The colour space the texels are stored in.
    pub fn color_space(&self) -> ColorSpace {
        self.color_space
    }

    /// Mip levels of the image (1 for textures sampled without mipmapping).
    pub fn mip_levels(&self) -> u32 {
        self.image.desc().mip_levels
    }
}

/// What [`upload_textures`] did.
#[derive(Clone, Copy, Debug, Default)]
pub struct UploadStats {
    /// Textures uploaded.
    pub textures: usize,
    /// Distinct images created (textures sharing pixels, colour space and mip policy share one).
    pub images: usize,
    /// Blits recorded for mip generation (0 when a compute shader generated the mips).
    pub blits: u32,
    /// Compute dispatches recorded for mip generation (0 when blits generated them).
    pub mip_dispatches: u32,
    /// Mip levels made on the host ([`MipGeneration::Host`]).
    pub host_levels: u32,
    /// Wall time of the submission (copies and mip generation), waiting included; zero for
    /// [`upload_textures_submitted`], which does not wait.
    pub gpu_time: Duration,
}

fn texture_name(t: &Texture, index: usize) -> String {
    t.name
        .clone()
        .or_else(|| t.image.name.clone())
        .unwrap_or_else(|| format!("texture {index}"))
}

fn check_pixels(name: &str, data: &ImageData, max_dim: u32) -> Result<(), TextureError> {
    let bad = |detail: String| TextureError::InvalidTexture {
        name: name.to_owned(),
        detail,
    };
    if data.width == 0 || data.height == 0 {
        return Err(bad(format!("size {}x{}", data.width, data.height)));
    }
    if data.width > max_dim || data.height > max_dim {
        return Err(bad(format!(
            "{}x{} exceeds the device's maximum image size {max_dim}",
            data.width, data.height
        )));
    }
    let want = data.width as u64 * data.height as u64 * 4;
    if data.pixels.len() as u64 != want {
        return Err(bad(format!(
            "{}x{} RGBA8 needs {want} bytes, got {}",
            data.width,
            data.height,
            data.pixels.len()
        )));
    }
    Ok(())
}

/// Which image a texture's pixels go into: the same decoded pixels, format (colour space)
/// and mip policy share one image.
type ImageKey = (*const ImageData, vk::Format, bool);

/// How mip chains are generated (see `mipmaps.rs` for why compute is preferred on GPUs, and
/// `host_mips.rs` for why the host is on CPU devices).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MipGeneration {
    /// On the host for CPU devices (lavapipe); elsewhere by the compute shader `mipmap.wgsl`
    /// where the device supports it, else by blits.
    #[default]
    Auto,
    /// By the compute shader where the device supports it, else by blits.
    Compute,
    /// On the host, with the compute shader's filter; the copies carry every level.
    Host,
    /// By linear blits only (what `Compute` falls back to).
    Blits,
}

/// Uploads `textures` in one submission and generates their mip chains on the GPU, by the
/// compute shader `mipmap.wgsl` where the device supports it and by linear blits otherwise.
/// Textures whose sampler does not mipmap get one level; when neither way works for a
/// format, its textures fall back to one level (a `tracing` warning says so).
pub fn upload_textures(
    ctx: &Context,
    textures: &[&Texture],
) -> Result<(Vec<GpuTexture>, UploadStats), TextureError> {
    upload_textures_with(ctx, textures, MipGeneration::Auto)
}

/// [`upload_textures`] with the way mips are generated chosen by the caller.
pub fn upload_textures_with(
    ctx: &Context,
    textures: &[&Texture],
    mips: MipGeneration,
) -> Result<(Vec<GpuTexture>, UploadStats), TextureError> {
    upload(ctx, textures, mips, Completion::Wait)
}

/// [`upload_textures`] without waiting for the copies and mip generation: they run on the
/// GPU (on lavapipe, on its own threads) while the caller goes on, and every later
/// submission on the queue sees the finished textures. `UploadStats::gpu_time` is then
/// zero.
pub fn upload_textures_submitted(
    ctx: &Context,
    textures: &[&Texture],
) -> Result<(Vec<GpuTexture>, UploadStats), TextureError> {
    upload(ctx, textures, MipGeneration::Auto, Completion::Submit)
}

/// Whether an upload waits for the GPU.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Completion {
    Wait,
    Submit,
}

/// The upload behind every public entry point: images, staging, one submission, samplers.
fn upload(
    ctx: &Context,
    textures: &[&Texture],
    mips: MipGeneration,
    completion: Completion,
) -> Result<(Vec<GpuTexture>, UploadStats), TextureError> {
    let mips = match mips {
        MipGeneration::Auto if ctx.adapter().device_type == vk::PhysicalDeviceType::CPU => {
            MipGeneration::Host
        }
        MipGeneration::Auto => MipGeneration::Compute,
        other => other,
    };
    let on_host = mips == MipGeneration::Host;
    let mipmapped = textures.iter().any(|t| uses_mipmaps(&t.sampler));
    let kernel = (mips == MipGeneration::Compute && mipmapped)
        .then(|| mip_kernel(ctx))
        .flatten();
    let (images, image_of) = create_images(ctx, textures, on_host, kernel.is_some())?;
    let mut stats = UploadStats {
        textures: textures.len(),
        images: images.len(),
        ..UploadStats::default()
    };
    let host_chains = if on_host {
        host_mip_chains(&images, &mut stats)
    } else {
        Vec::new()
    };
    if !images.is_empty() {
        let work = UploadWork {
            images: &images,
            host_chains: &host_chains,
            kernel: kernel.as_ref(),
            on_host,
        };
        submit_upload(ctx, &work, completion, &mut stats)?;
    }
    let shared: Vec<Arc<Image>> = images.into_iter().map(|(i, _)| Arc::new(i)).collect();
    Ok((gpu_textures(ctx, textures, &shared, &image_of)?, stats))
}

/// The compute mip generator, or `None` (mips by blits) where the device cannot run it.
fn mip_kernel(ctx: &Context) -> Option<Kernel> {
    let kernel_start = Instant::now();
    let kernel = compute_mip_kernel(ctx)
        .map_err(|e| tracing::debug!("{e}: mips are generated by blits"))
        .ok()?;
    tracing::debug!(
        "mip pipeline created in {:.1} ms",
        kernel_start.elapsed().as_secs_f64() * 1e3
    );
    Some(kernel)
}

/// An image made for texture pixels, and those pixels.
type ImageOf<'d> = (Image, &'d ImageData);

/// One image per distinct (pixels, format, mipmapped) of `textures`, and each texture's
/// image index. `by_compute`: mips are generated by the compute kernel.
fn create_images<'t>(
    ctx: &Context,
    textures: &[&'t Texture],
    on_host: bool,
    by_compute: bool,
) -> Result<(Vec<ImageOf<'t>>, Vec<usize>), TextureError> {
    // SAFETY: the physical device belongs to the context's live instance.
    let max_dim = unsafe {
        ctx.instance()
            .get_physical_device_properties(ctx.physical_device())
    }
    .limits
    .max_image_dimension2_d;
    let mut blit_ok: HashMap<vk::Format, bool> = HashMap::new();
    let mut keys: HashMap<ImageKey, usize> = HashMap::new();
    let mut images: Vec<ImageOf<'t>> = Vec::new();
    let mut image_of = Vec::with_capacity(textures.len());
    for (i, t) in textures.iter().enumerate() {
        let name = texture_name(t, i);
        check_pixels(&name, &t.image, max_dim)?;
        let format = texture_format(t.color_space);
        let generated = on_host
            || by_compute
            || *blit_ok.entry(format).or_insert_with(|| {
                check_blit_support(ctx, format)
                    .map_err(|e| tracing::warn!("{e}: textures get no mip chain"))
                    .is_ok()
            });
        let mips = uses_mipmaps(&t.sampler) && generated;
        let key = (Arc::as_ptr(&t.image), format, mips);
        let index = match keys.get(&key) {
            Some(&index) => index,
            None => {
                let desc = image_desc(&name, &t.image, format, mips, mips && by_compute);
                images.push((Image::new(ctx, &desc)?, &*t.image));
                keys.insert(key, images.len() - 1);
                images.len() - 1
            }
        };
        image_of.push(index);
    }
    Ok((images, image_of))
}

/// The image of a texture's pixels: a full mip chain when `mips`, storage usage (through
/// UNORM views) when they are generated by compute.
fn image_desc(
    name: &str,
    data: &ImageData,
    format: vk::Format,
    mips: bool,
    by_compute: bool,
) -> ImageDesc {
    let levels = if mips {
        ImageDesc::full_mip_chain(data.width, data.height)
    } else {
        1
    };
    // TRANSFER_SRC: blit source for mips, and readback.
    let mut usage = vk::ImageUsageFlags::SAMPLED
        | vk::ImageUsageFlags::TRANSFER_DST
        | vk::ImageUsageFlags::TRANSFER_SRC;
    if by_compute {
        usage |= vk::ImageUsageFlags::STORAGE;
    }
    ImageDesc {
        mip_levels: levels,
        mutable_format: by_compute && format != vk::Format::R8G8B8A8_UNORM,
        ..ImageDesc::d2(name, format, data.width, data.height, usage)
    }
}

/// Host mips: levels 1.. of each image, to follow the level-0 pixels in the staging buffer.
fn host_mip_chains(images: &[ImageOf<'_>], stats: &mut UploadStats) -> Vec<Vec<u8>> {
    let host_start = Instant::now();
    let jobs: Vec<_> = images
        .iter()
        .map(|(image, data)| {
            let desc = image.desc();
            let srgb = desc.format == vk::Format::R8G8B8A8_SRGB;
            (
                desc.width,
                desc.height,
                desc.mip_levels,
                data.pixels.as_slice(),
                srgb,
            )
        })
        .collect();
    let chains = mip_chains(&jobs);
    stats.host_levels = images.iter().map(|(i, _)| i.desc().mip_levels - 1).sum();
    tracing::debug!(
        "{} mip levels made on the host in {:.1} ms",
        stats.host_levels,
        host_start.elapsed().as_secs_f64() * 1e3
    );
    chains
}

/// What one upload submission copies and generates.
struct UploadWork<'a, 'd> {
    images: &'a [ImageOf<'d>],
    /// Levels 1.. of every image when made on the host, else empty.
    host_chains: &'a [Vec<u8>],
    /// The compute mip generator, when mips are generated by compute.
    kernel: Option<&'a Kernel>,
    on_host: bool,
}

/// Stages the pixels, submits the copies and the mip generation, and waits for them when
/// `completion` says so.
fn submit_upload(
    ctx: &Context,
    work: &UploadWork<'_, '_>,
    completion: Completion,
    stats: &mut UploadStats,
) -> Result<(), TextureError> {
    let images = work.images;
    let mut chunks: Vec<&[u8]> = images.iter().map(|(_, d)| d.pixels.as_slice()).collect();
    chunks.extend(work.host_chains.iter().map(Vec::as_slice));
    let sizes: Vec<u64> = chunks.iter().map(|c| c.len() as u64).collect();
    let (offsets, total) = layout(&sizes);
    let staging = Staging::upload(ctx, &chunks, &offsets, total)?;
    let copies = images
        .iter()
        .enumerate()
        .map(|(i, (image, _))| {
            let mut r = regions(image, 0..1, offsets[i])?;
            if let Some(&chain_offset) = offsets.get(images.len() + i) {
                r.extend(regions(image, 1..image.desc().mip_levels, chain_offset)?);
            }
            Ok(r)
        })
        .collect::<Result<Vec<_>, TextureError>>()?;
    let chains: Vec<_> = images
        .iter()
        .map(|(image, _)| MipChain {
            image,
            level0: Access::TransferWrite,
        })
        .collect();
    // Per-level views of the compute path, alive until the submission has completed.
    let mip_views = match work.kernel {
        Some(_) => compute_mip_views(ctx, &chains)?,
        None => Vec::new(),
    };
    let start = Instant::now();
    let value = ctx.submit_recorded(|cmd| {
        record_copies(ctx, cmd, work, &staging, &copies);
        match work.kernel {
            _ if work.on_host => {
                let done = level_barriers(work, Access::TransferWrite, TEXTURE_ACCESS);
                ctx.cmd_barriers(cmd, &done, &[]);
            }
            Some(kernel) => {
                stats.mip_dispatches = cmd_generate_mips_compute(
                    ctx,
                    cmd,
                    kernel,
                    &chains,
                    &mip_views,
                    TEXTURE_ACCESS,
                );
            }
            None => stats.blits = cmd_generate_mips(ctx, cmd, &chains, TEXTURE_ACCESS),
        }
        Ok(())
    })?;
    // The views (and the staging buffer) are destroyed once the GPU is done with them.
    drop(mip_views);
    let waited = if completion == Completion::Wait {
        ctx.wait_for(value)?;
        stats.gpu_time = start.elapsed();
        "in"
    } else {
        "submitted, not waited for, after"
    };
    tracing::debug!(
        "uploaded {} textures as {} images ({} mip levels from the host, {} mip dispatches, \
         {} blits) {waited} {:.1} ms",
        stats.textures,
        stats.images,
        stats.host_levels,
        stats.mip_dispatches,
        stats.blits,
        start.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}

/// Barriers from `before` to `after` on the levels the copies fill: all of them with host
/// mips, else level 0.
fn level_barriers(
    work: &UploadWork<'_, '_>,
    before: Access,
    after: Access,
) -> Vec<vk::ImageMemoryBarrier2<'static>> {
    let copied = |image: &Image| vk::ImageSubresourceRange {
        level_count: if work.on_host {
            image.desc().mip_levels
        } else {
            1
        },
        ..image.full_range()
    };
    work.images
        .iter()
        .filter_map(|(image, _)| image_barrier(before, after, image.raw(), copied(image)))
        .collect()
}

/// The copies from the staging buffer into every image.
fn record_copies(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    work: &UploadWork<'_, '_>,
    staging: &Staging,
    copies: &[Vec<vk::BufferImageCopy>],
) {
    let start = level_barriers(work, Access::Nothing, Access::TransferWrite);
    ctx.cmd_barriers(cmd, &start, &[]);
    for ((image, _), r) in work.images.iter().zip(copies) {
        staging.cmd_copy_to(ctx, cmd, image, r);
    }
}

/// Each texture's image and its own sampler.
fn gpu_textures(
    ctx: &Context,
    textures: &[&Texture],
    shared: &[Arc<Image>],
    image_of: &[usize],
) -> Result<Vec<GpuTexture>, TextureError> {
    // llvmpipe (lavapipe) offers anisotropic filtering, but its implementation blurs even
    // magnified textures (measured: a 4× magnified one-texel checker spans only 0.33–0.67
    // with 16× anisotropy, 0–1 without): CPU devices get isotropic trilinear filtering.
    let anisotropy = ctx
        .capabilities()
        .max_anisotropy
        .filter(|_| ctx.adapter().device_type != ash::vk::PhysicalDeviceType::CPU);
    textures
        .iter()
        .zip(image_of)
        .map(|(t, &index)| {
            Ok(GpuTexture {
                image: shared[index].clone(),
                sampler: Sampler::new(ctx, &sampler_desc(&t.sampler, anisotropy))?,
                color_space: t.color_space,
            })
        })
        .collect()
}
