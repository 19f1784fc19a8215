//! Image-to-image compute passes (the MSAA resolve, supersampling's downsample, the tone
//! map): a shader that reads one sampled image and writes one storage image in 8×8 groups.
//! Their pipelines are in image_pipelines.rs, which checks that each shader's set 0 is
//! exactly that.

use super::formats::HDR_FORMAT;
use super::frame_resources::FrameResources;
use super::image_pipelines::ImagePipelines;
use crate::textures::compute::{Descriptor, Kernel};
use ash::vk;
use ashlight_device::ShaderStages;
use ashlight_graph::GraphError;
use ashlight_graph::ImageInfo;
use ashlight_graph::PassContext;
use ashlight_graph::{Graph, PassKind};
use ashlight_graph::{Handle, Image};

/// Picks an image pass's pipeline.
pub(super) type ImagePipeline = fn(&ImagePipelines) -> &Kernel;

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

/// Binds the kernel with its two images and constants and dispatches it over the extent.
/// The pass must have declared the source sampled and the target a storage image.
pub(super) fn dispatch(
    pc: &mut PassContext<'_>,
    resources: &FrameResources,
    job: &ImageDispatch<'_>,
) -> Result<(), GraphError> {
    let kernel = (job.select)(&resources.image_pipelines);
    // In binding order: IMAGE_PASS_SOURCE, IMAGE_PASS_TARGET (image_pipelines.rs checks).
    let descriptors = [
        Descriptor::Sampled(job.source),
        Descriptor::Storage(job.target),
    ];
    let extent = [job.extent.width, job.extent.height, 1];
    kernel.dispatch(
        &resources.ctx,
        pc.cmd,
        &descriptors,
        bytemuck::cast_slice(job.push),
        extent,
    );
    Ok(())
}
