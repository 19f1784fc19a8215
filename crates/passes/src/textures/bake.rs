//! The environment compute passes, recorded into one submission:
//!
//! 1. upload the equirectangular image (RGBA16F, one level);
//! 2. `equirect_to_cube`: every cube texel looks up its direction's equirect texel;
//! 3. the cube's mip chain by blits (the other passes sample it with a solid-angle LOD);
//! 4. `ibl_irradiance` (one dispatch), `ibl_prefilter` (one dispatch per level: `copy` for
//!    level 0, `main` for the others) and `ibl_brdf_lut` (into a buffer of packed halves,
//!    then copied into the RG16F table).
//!
//! Bindings (set 0, push descriptors; push constants in brackets). The sample counts are
//! pipeline constants (`SAMPLE_COUNT`), not push constants: a loop bounded by a push
//! constant makes lavapipe 22.3 recompile the shader at every dispatch (docs/lavapipe.md).
//!
//! | shader | 0 | 1 | 2 | push |
//! |---|---|---|---|---|
//! | `equirect_to_cube` | equirect `texture_2d<f32>` | sampler (repeat u, clamp v) | cube level 0 `texture_storage_2d_array<rgba16float, write>` | — |
//! | `ibl_irradiance` | environment `texture_cube<f32>` | sampler | irradiance (2D array view) | — |
//! | `ibl_prefilter` | environment `texture_cube<f32>` | sampler | prefiltered level k (2D array view) | `roughness: f32` |
//! | `ibl_brdf_lut` | `array<u32>` storage buffer (`pack2x16float(A, B)`, row-major) | | | `width, height: u32` |

use super::compute::{Descriptor, Kernel};
use super::equirect::EquirectImage;
use super::error::TextureError;
use super::hash::Fnv128;
use super::mipmaps::{cmd_generate_mips, MipChain};
use super::params::EnvironmentParams;
use super::staging::{layout, regions, Staging};
use super::upload::TEXTURE_ACCESS;
use ash::vk;
use ashlight_device::{
    buffer_barrier, color_copy_region, image_barrier, Access, Buffer, BufferDesc, Context, Image,
    ImageDesc, ImageView, MemoryLocation, Sampler, SamplerDesc, ShaderStages,
};
use ashlight_shaders::{builtin, ShaderModule};

/// The format of the environment, irradiance and prefiltered cubes.
pub const ENVIRONMENT_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// The format of the BRDF lookup table (R = scale A, G = bias B).
pub const BRDF_LUT_FORMAT: vk::Format = vk::Format::R16G16_SFLOAT;

/// The largest finite half float: brighter texels are clamped to it.
const HALF_MAX: f32 = 65504.0;

/// The images the passes fill.
pub(crate) struct Targets<'a> {
    pub(crate) cube: &'a Image,
    pub(crate) irradiance: &'a Image,
    pub(crate) prefiltered: &'a Image,
    pub(crate) brdf_lut: &'a Image,
    pub(crate) cube_sampler: &'a Sampler,
}

fn modules() -> [&'static ShaderModule; 4] {
    [
        &builtin::EQUIRECT_TO_CUBE,
        &builtin::IBL_IRRADIANCE,
        &builtin::IBL_PREFILTER,
        &builtin::IBL_BRDF_LUT,
    ]
}

/// A hash of the passes' SPIR-V: a changed shader invalidates cached maps.
pub(crate) fn shader_hash() -> u128 {
    let mut h = Fnv128::default();
    for m in modules() {
        for e in m.entry_points.iter() {
            h.write(bytemuck::cast_slice(&e.spirv));
        }
    }
    h.finish()
}

/// The equirect texels as RGBA16F bytes.
fn half_texels(source: &EquirectImage) -> Vec<u8> {
    source
        .rgba()
        .iter()
        .flat_map(|&v| half::f16::from_f32(v.min(HALF_MAX)).to_le_bytes())
        .collect()
}

/// A 2D-array view of one level of a cube, for storage writes.
fn level_view(image: &Image, level: u32) -> Result<ImageView, TextureError> {
    Ok(image.create_view(
        vk::ImageViewType::TYPE_2D_ARRAY,
        vk::ImageSubresourceRange {
            base_mip_level: level,
            level_count: 1,
            ..image.full_range()
        },
    )?)
}

fn whole(image: &Image) -> vk::ImageSubresourceRange {
    image.full_range()
}

fn push_bytes(words: &[u32]) -> Vec<u8> {
    bytemuck::cast_slice(words).to_vec()
}

/// The passes' compute kernels, the sample counts specialised in.
struct BakeKernels {
    to_cube: Kernel,
    irradiance: Kernel,
    prefilter: Kernel,
    /// Level 0 of the prefiltered cube (roughness 0) is a copy of the environment.
    prefilter_copy: Kernel,
    lut: Kernel,
}

impl BakeKernels {
    fn new(ctx: &Context, params: &EnvironmentParams) -> Result<Self, TextureError> {
        let sampling = |module, samples: u32| {
            Kernel::specialized(ctx, module, "main", &[("SAMPLE_COUNT", samples as f64)])
        };
        Ok(Self {
            to_cube: Kernel::new(ctx, &builtin::EQUIRECT_TO_CUBE)?,
            irradiance: sampling(&builtin::IBL_IRRADIANCE, params.irradiance_samples)?,
            prefilter: sampling(&builtin::IBL_PREFILTER, params.prefilter_samples)?,
            prefilter_copy: Kernel::specialized(ctx, &builtin::IBL_PREFILTER, "copy", &[])?,
            lut: sampling(&builtin::IBL_BRDF_LUT, params.brdf_samples)?,
        })
    }
}

/// The source image on the GPU (uploaded in the bake's submission) and the buffer the BRDF
/// table is computed into.
struct BakeInputs {
    equirect: Image,
    equirect_sampler: Sampler,
    staging: Staging,
    copy: Vec<vk::BufferImageCopy>,
    lut_buffer: Buffer,
}

impl BakeInputs {
    fn new(
        ctx: &Context,
        source: &EquirectImage,
        params: &EnvironmentParams,
    ) -> Result<Self, TextureError> {
        let equirect = Image::new(
            ctx,
            &ImageDesc::d2(
                "equirect",
                ENVIRONMENT_FORMAT,
                source.width(),
                source.height(),
                vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
            ),
        )?;
        let equirect_sampler = Sampler::new(
            ctx,
            &SamplerDesc {
                mipmap_mode: vk::SamplerMipmapMode::NEAREST,
                address_mode: [
                    vk::SamplerAddressMode::REPEAT,
                    vk::SamplerAddressMode::CLAMP_TO_EDGE,
                    vk::SamplerAddressMode::CLAMP_TO_EDGE,
                ],
                ..SamplerDesc::default()
            },
        )?;
        let texels = half_texels(source);
        let (offsets, total) = layout(&[texels.len() as u64]);
        let staging = Staging::upload(ctx, &[&texels], &offsets, total)?;
        let copy = regions(&equirect, 0..1, offsets[0])?;
        let lut_size = params.brdf_lut_size as u64;
        let lut_buffer = Buffer::new(
            ctx,
            &BufferDesc {
                name: "brdf lut texels",
                size: lut_size * lut_size * 4,
                usage: vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_SRC,
                location: MemoryLocation::GpuOnly,
            },
        )?;
        Ok(Self {
            equirect,
            equirect_sampler,
            staging,
            copy,
            lut_buffer,
        })
    }
}

/// The storage views the passes write: the cube's level 0, the irradiance cube and every
/// level of the prefiltered cube.
struct TargetViews {
    cube0: ImageView,
    irradiance: ImageView,
    prefiltered: Vec<ImageView>,
}

impl TargetViews {
    fn new(t: &Targets<'_>, params: &EnvironmentParams) -> Result<Self, TextureError> {
        Ok(Self {
            cube0: level_view(t.cube, 0)?,
            irradiance: level_view(t.irradiance, 0)?,
            prefiltered: (0..params.prefiltered_levels)
                .map(|l| level_view(t.prefiltered, l))
                .collect::<Result<Vec<_>, _>>()?,
        })
    }
}

const COMPUTE_READ: Access = Access::SampledRead(ShaderStages::COMPUTE);
const COMPUTE_WRITE: Access = Access::StorageWrite(ShaderStages::COMPUTE);

/// Runs every pass; returns the number of compute dispatches recorded.
pub(crate) fn bake(
    ctx: &Context,
    t: &Targets<'_>,
    source: &EquirectImage,
    params: &EnvironmentParams,
) -> Result<u32, TextureError> {
    let kernels = BakeKernels::new(ctx, params)?;
    let inputs = BakeInputs::new(ctx, source, params)?;
    let views = TargetViews::new(t, params)?;
    let mut dispatches = 0;
    ctx.submit_and_wait(|cmd| {
        record_upload(ctx, cmd, t, &inputs);
        dispatches += record_cube(ctx, cmd, t, &kernels, &inputs, &views, params);
        dispatches += record_ibl(ctx, cmd, t, &kernels, &views, params);
        kernels.lut.dispatch(
            ctx,
            cmd,
            &[Descriptor::Buffer(inputs.lut_buffer.raw())],
            &push_bytes(&[params.brdf_lut_size, params.brdf_lut_size]),
            [params.brdf_lut_size, params.brdf_lut_size, 1],
        );
        dispatches += 1;
        record_lut_copy(ctx, cmd, t, &inputs.lut_buffer, params.brdf_lut_size);
        record_finish(ctx, cmd, t);
        Ok(())
    })?;
    Ok(dispatches)
}

/// The equirect upload; the cube's level 0 and the IBL cubes become storage targets.
fn record_upload(ctx: &Context, cmd: vk::CommandBuffer, t: &Targets<'_>, inputs: &BakeInputs) {
    let equirect = &inputs.equirect;
    let level0 = vk::ImageSubresourceRange {
        level_count: 1,
        ..whole(t.cube)
    };
    let start: Vec<_> = [
        image_barrier(
            Access::Nothing,
            Access::TransferWrite,
            equirect.raw(),
            whole(equirect),
        ),
        image_barrier(Access::Nothing, COMPUTE_WRITE, t.cube.raw(), level0),
        image_barrier(
            Access::Nothing,
            COMPUTE_WRITE,
            t.irradiance.raw(),
            whole(t.irradiance),
        ),
        image_barrier(
            Access::Nothing,
            COMPUTE_WRITE,
            t.prefiltered.raw(),
            whole(t.prefiltered),
        ),
    ]
    .into_iter()
    .flatten()
    .collect();
    ctx.cmd_barriers(cmd, &start, &[]);
    inputs.staging.cmd_copy_to(ctx, cmd, equirect, &inputs.copy);
    ctx.cmd_image_transition(cmd, equirect, Access::TransferWrite, COMPUTE_READ);
}

/// The cube's level 0 from the equirect image, then its mip chain; returns the dispatches.
fn record_cube(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    t: &Targets<'_>,
    kernels: &BakeKernels,
    inputs: &BakeInputs,
    views: &TargetViews,
    params: &EnvironmentParams,
) -> u32 {
    let size = params.cube_size;
    kernels.to_cube.dispatch(
        ctx,
        cmd,
        &[
            Descriptor::Sampled(inputs.equirect.view()),
            Descriptor::Sampler(inputs.equirect_sampler.raw()),
            Descriptor::Storage(views.cube0.raw()),
        ],
        &[],
        [size, size, 6],
    );
    // TEXTURE_ACCESS includes compute sampling, so the IBL passes can read it next.
    cmd_generate_mips(
        ctx,
        cmd,
        &[MipChain {
            image: t.cube,
            level0: COMPUTE_WRITE,
        }],
        TEXTURE_ACCESS,
    );
    1
}

/// The irradiance cube and every level of the prefiltered cube; returns the dispatches.
fn record_ibl(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    t: &Targets<'_>,
    kernels: &BakeKernels,
    views: &TargetViews,
    params: &EnvironmentParams,
) -> u32 {
    let env = [
        Descriptor::Sampled(t.cube.view()),
        Descriptor::Sampler(t.cube_sampler.raw()),
    ];
    let n = params.irradiance_size;
    kernels.irradiance.dispatch(
        ctx,
        cmd,
        &[env[0], env[1], Descriptor::Storage(views.irradiance.raw())],
        &[],
        [n, n, 6],
    );
    for (level, view) in views.prefiltered.iter().enumerate() {
        let n = (params.prefiltered_size >> level).max(1);
        let roughness = params.roughness_of_level(level as u32);
        // Roughness 0 is the environment itself.
        let kernel = if roughness > 0.0 {
            &kernels.prefilter
        } else {
            &kernels.prefilter_copy
        };
        kernel.dispatch(
            ctx,
            cmd,
            &[env[0], env[1], Descriptor::Storage(view.raw())],
            &push_bytes(&[roughness.to_bits()]),
            [n, n, 6],
        );
    }
    1 + views.prefiltered.len() as u32
}

/// The BRDF table's texels go from the buffer the dispatch wrote into the RG16F image.
fn record_lut_copy(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    t: &Targets<'_>,
    lut_buffer: &Buffer,
    lut_size: u32,
) {
    let to_copy = buffer_barrier(COMPUTE_WRITE, Access::TransferRead, lut_buffer.raw());
    let lut_dst = image_barrier(
        Access::Nothing,
        Access::TransferWrite,
        t.brdf_lut.raw(),
        whole(t.brdf_lut),
    );
    ctx.cmd_barriers(cmd, lut_dst.as_slice(), to_copy.as_slice());
    let region = color_copy_region(lut_size, lut_size);
    // SAFETY: `cmd` is recording; the buffer holds `lut_size²` 4-byte texels, written by
    // the dispatch before and made visible to transfers by the barrier; the table is in
    // TRANSFER_DST_OPTIMAL and has TRANSFER_DST usage.
    unsafe {
        ctx.device().cmd_copy_buffer_to_image(
            cmd,
            lut_buffer.raw(),
            t.brdf_lut.raw(),
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            &[region],
        )
    };
}

/// The BRDF table, irradiance and prefiltered cubes become textures to sample.
fn record_finish(ctx: &Context, cmd: vk::CommandBuffer, t: &Targets<'_>) {
    let done: Vec<_> = [
        image_barrier(
            Access::TransferWrite,
            TEXTURE_ACCESS,
            t.brdf_lut.raw(),
            whole(t.brdf_lut),
        ),
        image_barrier(
            COMPUTE_WRITE,
            TEXTURE_ACCESS,
            t.irradiance.raw(),
            whole(t.irradiance),
        ),
        image_barrier(
            COMPUTE_WRITE,
            TEXTURE_ACCESS,
            t.prefiltered.raw(),
            whole(t.prefiltered),
        ),
    ]
    .into_iter()
    .flatten()
    .collect();
    ctx.cmd_barriers(cmd, &done, &[]);
}
