//! The pipelines of the image-to-image compute passes (image_pass.rs): the MSAA resolve,
//! supersampling's downsample and the two tone maps, made once with the renderer. Each
//! shader's set 0 must be what image_pass.rs pushes — checked here, from its reflection.

use crate::error::GraphError;
use ash::vk;
use ashlight_device::{Context, Pipeline, PipelineLayout};
use ashlight_shaders::{builtin, EntryPoint, ShaderModule};

/// Where an image pass's shader reads its source (sampled) in set 0.
pub(super) const IMAGE_PASS_SOURCE: u32 = 0;
/// Where an image pass's shader writes its target (storage image) in set 0.
pub(super) const IMAGE_PASS_TARGET: u32 = 1;

/// One image pass's compute pipeline and its layout (push descriptors).
pub(super) struct ImagePassPipeline {
    pub(super) layout: PipelineLayout,
    pub(super) pipeline: Pipeline,
}

/// Every image pass's pipeline.
pub(super) struct ImagePipelines {
    /// tonemap.wgsl `main`: 8-bit output.
    pub(super) tonemap: ImagePassPipeline,
    /// tonemap.wgsl `main_float`: float output.
    pub(super) tonemap_float: ImagePassPipeline,
    /// downsample.wgsl.
    pub(super) downsample: ImagePassPipeline,
    /// resolve.wgsl.
    pub(super) resolve: ImagePassPipeline,
}

impl ImagePipelines {
    /// Makes the four pipelines.
    pub(super) fn new(ctx: &Context) -> Result<Self, GraphError> {
        Ok(Self {
            tonemap: ImagePassPipeline::new(ctx, &builtin::TONEMAP, "main")?,
            tonemap_float: ImagePassPipeline::new(ctx, &builtin::TONEMAP, "main_float")?,
            downsample: ImagePassPipeline::new(ctx, &builtin::DOWNSAMPLE, "main")?,
            resolve: ImagePassPipeline::new(ctx, &builtin::RESOLVE, "main")?,
        })
    }
}

impl ImagePassPipeline {
    /// The pipeline of `module`'s entry point `name`, with a layout of its own (the two
    /// tone-map entries bind different formats).
    fn new(ctx: &Context, module: &ShaderModule, name: &str) -> Result<Self, GraphError> {
        let e = module
            .entry_point(name)
            .ok_or_else(|| GraphError::BuiltinShader {
                shader: module.name.to_string(),
                detail: format!("no entry point {name:?}"),
            })?;
        check_bindings(module, e)?;
        let single = ShaderModule {
            name: module.name.clone(),
            entry_points: std::borrow::Cow::Owned(vec![e.clone()]),
        };
        let layout = single.pipeline_layout(ctx, true)?;
        let pipeline = Pipeline::compute(ctx, &layout, name, e.stage())?;
        Ok(Self { layout, pipeline })
    }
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
