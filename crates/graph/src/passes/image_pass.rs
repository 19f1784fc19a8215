//! Image-to-image compute passes (the MSAA resolve, supersampling's downsample, the tone
//! map): a shader that reads one sampled image and writes one storage image in 8×8 groups.
//! Their pipelines are in image_pipelines.rs, which checks that each shader's set 0 is
//! exactly that.

use super::formats::HDR_FORMAT;
use super::frame_resources::FrameResources;
use super::image_pipelines::{
    ImagePassPipeline, ImagePipelines, IMAGE_PASS_SOURCE, IMAGE_PASS_TARGET,
};
use crate::error::GraphError;
use crate::graph::{Graph, PassKind};
use crate::handle::{Handle, Image};
use crate::pass_context::PassContext;
use crate::resource::ImageInfo;
use ash::vk;
use ashlight_device::ShaderStages;

/// Picks an image pass's pipeline.
pub(super) type ImagePipeline = fn(&ImagePipelines) -> &ImagePassPipeline;

/// What one dispatch of an image pass binds and pushes.
pub(super) struct ImageDispatch<'a> {
    pub(super) select: ImagePipeline,
    pub(super) source: vk::ImageView,
    pub(super) target: vk::ImageView,
    /// The texels it covers, from the origin its push constants give (all by default).
    pub(super) extent: vk::Extent2D,
    pub(super) push: &'a [u32],
}

/// What an image pass runs: its pipeline, push constants, and the region of the target it
/// covers from the origin its push constants give (`None`: all of it). With `keep`, the
/// target's other texels keep what they hold (it is read and written).
pub(super) struct ImageJob {
    pub(super) select: ImagePipeline,
    pub(super) push: Vec<u32>,
    pub(super) region: Option<vk::Extent2D>,
    pub(super) keep: bool,
}

/// Adds a compute pass `name` that reads `source` and writes a new image `target` with the
/// pipeline `select` picks and `push` as push constants; returns the written image.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    name: &str,
    (source, target): (Handle<Image>, ImageInfo),
    select: ImagePipeline,
    push: Vec<u32>,
) -> Handle<Image> {
    let target = graph.create_image(target);
    let job = ImageJob {
        select,
        push,
        region: None,
        keep: false,
    };
    add_into(graph, resources, name, (source, target), job)
}

/// Adds a compute pass `name` that runs `job` from `source` into the existing `target`;
/// returns the written image.
pub(super) fn add_into<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    name: &str,
    (source, target): (Handle<Image>, Handle<Image>),
    job: ImageJob,
) -> Handle<Image> {
    let mut pass = graph.add_pass(name, PassKind::Compute);
    pass.sampled(source, ShaderStages::COMPUTE);
    let target = if job.keep {
        pass.storage_read_write(target, ShaderStages::COMPUTE)
    } else {
        pass.storage_write(target, ShaderStages::COMPUTE)
    };
    pass.execute(move |pc| {
        let (src, dst) = (pc.image(source)?, pc.image(target)?);
        dispatch(
            pc,
            resources,
            &ImageDispatch {
                select: job.select,
                source: src.view,
                target: dst.view,
                extent: job.region.unwrap_or(dst.extent),
                push: &job.push,
            },
        )
    });
    target
}

/// The passes that average an HDR image into a smaller one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Average {
    /// The MSAA resolve (resolve.wgsl says why it is a compute pass): a pixel's 4 samples.
    Resolve,
    /// Supersampling's resolve: blocks of the image (a whole multiple of the target).
    Downsample,
}

/// Adds the `average` pass of `hdr` into a new HDR image of `extent`; returns it.
pub(super) fn average<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    hdr: Handle<Image>,
    (average, extent): (Average, vk::Extent2D),
) -> Handle<Image> {
    let (name, target, select): (&str, &str, ImagePipeline) = match average {
        Average::Resolve => ("resolve", "hdr resolved", |p| &p.resolve),
        Average::Downsample => ("downsample", "hdr downsampled", |p| &p.downsample),
    };
    let target = ImageInfo::d2(target, HDR_FORMAT, extent.width, extent.height);
    add(graph, resources, name, (hdr, target), select, Vec::new())
}

/// Binds the pipeline, pushes its two images and constants, and dispatches 8×8 groups over
/// the extent. The pass must have declared the source sampled and the target a storage
/// image.
pub(super) fn dispatch(
    pc: &mut PassContext<'_>,
    resources: &FrameResources,
    job: &ImageDispatch<'_>,
) -> Result<(), GraphError> {
    let push_fns = resources.push_descriptor_fns()?;
    let chosen = (job.select)(&resources.image_pipelines);
    let (pipeline, layout) = (&chosen.pipeline, &chosen.layout);
    let src = [vk::DescriptorImageInfo {
        sampler: vk::Sampler::null(),
        image_view: job.source,
        image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    }];
    let dst = [vk::DescriptorImageInfo {
        sampler: vk::Sampler::null(),
        image_view: job.target,
        image_layout: vk::ImageLayout::GENERAL,
    }];
    let writes = [
        vk::WriteDescriptorSet::default()
            .dst_binding(IMAGE_PASS_SOURCE)
            .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
            .image_info(&src),
        vk::WriteDescriptorSet::default()
            .dst_binding(IMAGE_PASS_TARGET)
            .descriptor_type(vk::DescriptorType::STORAGE_IMAGE)
            .image_info(&dst),
    ];
    let d = pc.device();
    // SAFETY: recording inside a compute pass that declared the source sampled and the
    // target a storage write, so both are in the layouts named above; the layout's set 0
    // has these two bindings (checked when the pipelines were made).
    unsafe {
        d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::COMPUTE, pipeline.raw());
        push_fns.cmd_push_descriptor_set(
            pc.cmd,
            vk::PipelineBindPoint::COMPUTE,
            layout.raw(),
            0,
            &writes,
        );
        if !job.push.is_empty() {
            d.cmd_push_constants(
                pc.cmd,
                layout.raw(),
                vk::ShaderStageFlags::COMPUTE,
                0,
                bytemuck::cast_slice(job.push),
            );
        }
        d.cmd_dispatch(
            pc.cmd,
            job.extent.width.div_ceil(8),
            job.extent.height.div_ceil(8),
            1,
        );
    }
    Ok(())
}
