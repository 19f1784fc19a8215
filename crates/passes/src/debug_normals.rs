//! The debug-normals pass (debug_normals.wgsl): the scene from the frame's camera, one
//! sample per pixel, each pixel the view-space shading normal of the nearest surface as
//! colour `0.5 · n + 0.5` in an `R8G8B8A8_UNORM` image — the usual way to look at a
//! model's normals (facing the viewer: blue; right: red; up: green). Background texels
//! are (0, 0, 0, 0).

use super::draw::{bind_graphics, draw_indexed, set_facing};
use super::formats::{AOV_DEPTH_FORMAT, LDR_FORMAT};
use super::frame_plan::PreparedFrame;
use super::frame_resources::FrameResources;
use super::pipeline_recipe::{PipelineKey, PipelineRecipe};
use super::scene::SceneInput;
use super::scene_set::SceneSet;
use ashlight_device::Blend;
use ashlight_graph::GraphError;
use ashlight_graph::ImageInfo;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};
use ashlight_shaders::builtin;

/// The pass's one pipeline, one sample per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct DebugNormalsPipeline;

impl PipelineKey for DebugNormalsPipeline {
    fn recipe(&self) -> PipelineRecipe {
        PipelineRecipe::single_sample_scene(
            &builtin::DEBUG_NORMALS,
            &[(LDR_FORMAT, Blend::Replace)],
        )
    }
}

/// Adds the pass; returns its colour image.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    frame: &PreparedFrame,
    input: SceneInput<'a>,
) -> Handle<Image> {
    let scene = input.scene();
    let (w, h) = (frame.extent.width, frame.extent.height);
    let colour = graph.create_image(ImageInfo::d2("debug normals", LDR_FORMAT, w, h));
    let depth = graph.create_image(ImageInfo::d2("debug normals depth", AOV_DEPTH_FORMAT, w, h));
    let mut pass = graph.add_pass("debug normals", PassKind::Graphics);
    input.declare_reads(&mut pass);
    let colour = pass.color_attachment(colour, LoadOp::Clear([0.0; 4]));
    pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
    let set = SceneSet::graphics(resources, scene, frame.slot);
    let viewport = frame.viewport;
    pass.execute(move |pc| -> Result<(), GraphError> {
        bind_graphics(
            pc,
            &*resources.pipelines.get(DebugNormalsPipeline, 1)?,
            viewport,
        );
        set.bind(pc, None)?;
        for (i, draw) in scene.triangle_draws() {
            set_facing(pc, draw);
            set.push_constants(pc, &(i as u32).to_le_bytes());
            draw_indexed(pc, draw);
        }
        Ok(())
    });
    colour
}
