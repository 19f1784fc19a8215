//! The benchmarks' floor pass (floor.wgsl): the frame's geometry from its camera with depth
//! testing and a constant colour only — no shadows, lighting or tone map. What a frame
//! costs beyond it is what ashlight's shading costs (docs/performance.md).

use super::draw::{bind_graphics, draw_indexed, sample_count};
use super::formats::{DEPTH_FORMAT, HDR_FORMAT};
use super::frame_plan::PreparedFrame;
use super::frame_resources::FrameResources;
use super::pipeline_recipe::{depth_test, hdr_target, PipelineKey, PipelineRecipe};
use super::scene::SceneInput;
use super::scene_set::SceneSet;
use ash::vk;
use ashlight_device::{Blend, GraphicsPipelineDesc};
use ashlight_graph::GraphError;
use ashlight_graph::ImageInfo;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};
use ashlight_shaders::builtin;

/// The floor's pipeline (floor.wgsl): depth test and write, a constant colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct FloorPipeline;

impl PipelineKey for FloorPipeline {
    fn recipe(&self) -> PipelineRecipe {
        PipelineRecipe::scene(
            &builtin::FLOOR,
            GraphicsPipelineDesc {
                depth: depth_test(vk::CompareOp::LESS, true),
                color_attachments: hdr_target(Blend::Replace),
                depth_format: Some(DEPTH_FORMAT),
                ..Default::default()
            },
        )
    }
}

/// Adds the floor pass (kept even though nothing reads its image); returns its colour.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    frame: &PreparedFrame,
    input: SceneInput<'a>,
) -> Handle<Image> {
    let scene = input.scene();
    let (w, h) = (frame.extent.width, frame.extent.height);
    let samples = sample_count(&frame.settings);
    let colour =
        graph.create_image(ImageInfo::d2("floor colour", HDR_FORMAT, w, h).with_samples(samples));
    let depth =
        graph.create_image(ImageInfo::d2("floor depth", DEPTH_FORMAT, w, h).with_samples(samples));
    let mut pass = graph.add_pass("floor", PassKind::Graphics);
    input.declare_reads(&mut pass);
    let colour = pass.color_attachment(colour, LoadOp::Clear([0.0, 0.0, 0.0, 1.0]));
    pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
    pass.side_effect();
    let set = SceneSet::graphics(resources, scene, frame.slot);
    pass.execute(move |pc| -> Result<(), GraphError> {
        bind_graphics(pc, &*resources.pipelines.get(FloorPipeline, samples)?, None);
        set.bind(pc, None)?;
        for (i, draw) in scene.triangle_draws() {
            set.push_constants(pc, &(i as u32).to_le_bytes());
            draw_indexed(pc, draw);
        }
        Ok(())
    });
    colour
}
