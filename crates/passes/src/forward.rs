//! The forward lighting pass (forward.wgsl): every draw lit per fragment (or per sample with
//! MSAA) in one multisampled render pass — opaque and masked draws grouped by material, then
//! the steps the frame adds over them (planar shadows, the skybox), then the blended draws
//! back to front.

use super::draw::{blended_back_to_front, sample_count};
use super::formats::{DEPTH_FORMAT, HDR_FORMAT};
use super::forward_draw::{ForwardDraw, ForwardState, ForwardTarget};
use super::frame_plan::PreparedFrame;
use super::frame_resources::FrameResources;
use super::scene::SceneInput;
use super::scene_set::SceneSet;
use ashlight_device::ShaderStages;
use ashlight_graph::GraphError;
use ashlight_graph::ImageInfo;
use ashlight_graph::PassContext;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};

/// Something the forward pass records between its opaque and its blended draws, with the
/// scene set pushed (shadow maps and environment included).
pub(super) type ForwardStep<'a> = Box<dyn FnOnce(&PassContext<'_>) -> Result<(), GraphError> + 'a>;

/// Adds the forward pass sampling the shadow maps `shadow` (2D array, cubes); returns its
/// HDR colour (multisampled with MSAA: the frame resolves it).
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    frame: &PreparedFrame,
    input: SceneInput<'a>,
    (maps, cubes): (Handle<Image>, Handle<Image>),
    steps: Vec<ForwardStep<'a>>,
) -> Handle<Image> {
    let scene = input.scene();
    let settings = frame.settings;
    let samples = sample_count(&settings);
    let (w, h) = (frame.extent.width, frame.extent.height);
    let colour = graph.create_image(ImageInfo::d2("hdr", HDR_FORMAT, w, h).with_samples(samples));
    let depth =
        graph.create_image(ImageInfo::d2("depth", DEPTH_FORMAT, w, h).with_samples(samples));
    let mut pass = graph.add_pass("lighting", PassKind::Graphics);
    input.declare_reads(&mut pass);
    pass.depth_sampled(maps, ShaderStages::GRAPHICS);
    pass.depth_sampled(cubes, ShaderStages::GRAPHICS);
    let hdr = pass.color_attachment(colour, LoadOp::Clear(settings.background));
    pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
    let set = SceneSet::graphics(resources, scene, frame.slot);
    let (viewport, view_from_world, forward) =
        (frame.viewport, frame.view_from_world, frame.forward);
    let target = ForwardTarget {
        settings,
        forward,
        viewport,
        overlay: false,
        receivers: !frame.planar_lights.is_empty(),
    };
    pass.execute(move |pc| {
        let draws = ForwardDraw::bind(pc, set, (maps, cubes), target)?;
        // Opaque draws grouped by material (stably: equal materials keep the scene's order),
        // so that consecutive draws share their pipeline and pushed descriptors. The depth
        // test makes their order irrelevant except where equal depths tie.
        let mut opaque: Vec<usize> = (0..scene.draws.len())
            .filter(|&i| !scene.draws[i].blended)
            .collect();
        opaque.sort_by_key(|&i| scene.draws[i].material);
        let mut state = ForwardState::default();
        for &i in &opaque {
            draws.draw(pc, i, &mut state)?;
        }
        for step in steps {
            step(pc)?;
        }
        // The steps bound other pipelines: bind and push the set again.
        let mut state = ForwardState::default();
        for i in blended_back_to_front(scene, view_from_world) {
            draws.draw(pc, i, &mut state)?;
        }
        Ok(())
    });
    hdr
}
