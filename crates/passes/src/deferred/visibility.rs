//! Deferred shading's visibility pass (visibility.wgsl), multisampled: per sample, which
//! draw and triangle is nearest — over the pixels any draw can reach only.

use crate::draw::{bind_graphics, draw_indexed, set_facing};
use crate::formats::{DEFERRED_DEPTH_FORMAT, VISIBILITY_FORMAT};
use crate::pipeline_recipe::{depth_test, PipelineKey, PipelineRecipe, FACING_DYNAMIC};
use crate::scene_set::SceneSet;
use ash::vk;
use ashlight_device::{Blend, GraphicsPipelineDesc};
use ashlight_graph::GraphError;
use ashlight_graph::ImageInfo;
use ashlight_graph::PassContext;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};
use ashlight_shaders::builtin;

/// The visibility pass's pipeline (visibility.wgsl), multisampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct VisibilityPipeline;

impl PipelineKey for VisibilityPipeline {
    fn recipe(&self) -> PipelineRecipe {
        PipelineRecipe::scene(
            &builtin::VISIBILITY,
            GraphicsPipelineDesc {
                depth: depth_test(vk::CompareOp::LESS, true),
                color_attachments: &[(VISIBILITY_FORMAT, Blend::Replace)],
                depth_format: Some(DEFERRED_DEPTH_FORMAT),
                extra_dynamic_states: &FACING_DYNAMIC,
                ..Default::default()
            },
        )
    }
}

/// Adds the pass over `drawn` of an `extent` frame with `samples` samples (the draws go
/// through `viewport` when letterboxed); returns the visibility buffer and its depth.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    set: SceneSet<'a>,
    (extent, samples): (vk::Extent2D, u32),
    drawn: vk::Rect2D,
    viewport: Option<vk::Rect2D>,
) -> (Handle<Image>, Handle<Image>) {
    let (w, h) = (extent.width, extent.height);
    let visibility = graph
        .create_image(ImageInfo::d2("visibility", VISIBILITY_FORMAT, w, h).with_samples(samples));
    let depth = graph.create_image(
        ImageInfo::d2("visibility depth", DEFERRED_DEPTH_FORMAT, w, h).with_samples(samples),
    );
    let mut pass = graph.add_pass("visibility", PassKind::Graphics);
    let visibility = pass.color_attachment(visibility, LoadOp::Clear([0.0; 4]));
    let depth = pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
    pass.render_area(drawn);
    pass.execute(move |pc| record(pc, set, samples, viewport));
    (visibility, depth)
}

/// Draws every opaque draw's triangles with their draw and triangle index.
fn record(
    pc: &PassContext<'_>,
    set: SceneSet<'_>,
    samples: u32,
    viewport: Option<vk::Rect2D>,
) -> Result<(), GraphError> {
    let pipeline = set.resources.pipelines.get(VisibilityPipeline, samples)?;
    bind_graphics(pc, &pipeline, viewport);
    set.bind(pc, None)?;
    for (i, draw) in set
        .scene
        .draws
        .iter()
        .enumerate()
        .filter(|(_, d)| !d.blended)
    {
        set_facing(pc, draw);
        // `DrawPush` in visibility.wgsl: the draw and its first scene-wide triangle.
        let push = [i as u32, draw.first_index / 3];
        set.push_constants(pc, bytemuck::bytes_of(&push));
        draw_indexed(pc, draw);
    }
    Ok(())
}
