//! The pipelines of the image-to-image compute passes (image_pass.rs): the MSAA resolve,
//! supersampling's downsample and the two tone maps, made once with the renderer as compute
//! kernels. Each shader's set 0 must be what image_pass.rs binds — checked here, from its
//! reflection.

use crate::textures::compute::Kernel;
use ash::vk;
use ashlight_device::Context;
use ashlight_graph::GraphError;
use ashlight_shaders::{builtin, EntryPoint, ShaderModule};

/// Where an image pass's shader reads its source (sampled) in set 0.
pub(super) const IMAGE_PASS_SOURCE: u32 = 0;
/// Where an image pass's shader writes its target (storage image) in set 0.
pub(super) const IMAGE_PASS_TARGET: u32 = 1;

/// Every image pass's pipeline: a compute kernel (textures/compute.rs, which the texture
/// bakers use too) of a built-in entry point.
pub(super) struct ImagePipelines {
    /// tonemap.wgsl `main`: 8-bit output.
    pub(super) tonemap: Kernel,
    /// tonemap.wgsl `main_float`: float output.
    pub(super) tonemap_float: Kernel,
    /// downsample.wgsl.
    pub(super) downsample: Kernel,
    /// resolve.wgsl.
    pub(super) resolve: Kernel,
}

impl ImagePipelines {
    /// Makes the four pipelines.
    pub(super) fn new(ctx: &Context) -> Result<Self, GraphError> {
        Ok(Self {
            tonemap: image_kernel(ctx, &builtin::TONEMAP, "main")?,
            tonemap_float: image_kernel(ctx, &builtin::TONEMAP, "main_float")?,
            downsample: image_kernel(ctx, &builtin::DOWNSAMPLE, "main")?,
            resolve: image_kernel(ctx, &builtin::RESOLVE, "main")?,
        })
    }
}

/// The kernel of `module`'s entry point `name`, once its bindings are checked.
fn image_kernel(
    ctx: &Context,
    module: &ShaderModule,
    name: &'static str,
) -> Result<Kernel, GraphError> {
    let e = module
        .entry_point(name)
        .ok_or_else(|| GraphError::BuiltinShader {
            shader: module.name.to_string(),
            detail: format!("no entry point {name:?}"),
        })?;
    check_bindings(module, e)?;
    Ok(Kernel::specialized(ctx, module, name, &[])?)
}

/// Checks that entry point `e` binds what image_pass.rs pushes: a sampled image at
/// `IMAGE_PASS_SOURCE` and a storage image at `IMAGE_PASS_TARGET`, nothing else.
fn check_bindings(module: &ShaderModule, e: &EntryPoint) -> Result<(), GraphError> {
    let shape: Vec<(u32, u32, vk::DescriptorType)> = e
        .bindings
        .iter()
        .map(|b| (b.group, b.binding, b.kind.descriptor_type()))
        .collect();
    let expected = [
        (0, IMAGE_PASS_SOURCE, vk::DescriptorType::SAMPLED_IMAGE),
        (0, IMAGE_PASS_TARGET, vk::DescriptorType::STORAGE_IMAGE),
    ];
    if shape == expected {
        return Ok(());
    }
    Err(GraphError::BuiltinShader {
        shader: module.name.to_string(),
        detail: format!(
            "{} binds {shape:?}; an image pass binds a sampled source at {IMAGE_PASS_SOURCE} \
             and a storage target at {IMAGE_PASS_TARGET}",
            e.name
        ),
    })
}
