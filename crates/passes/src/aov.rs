//! The auxiliary-output pass (aov.wgsl), one sample per pixel: linear view-space depth (0
//! for background), world normal, diffuse albedo and draw index + 1 (0 for background).

use super::draw::{bind_graphics, draw_indexed, set_facing};
use super::formats::{AOV_DEPTH_FORMAT, AOV_FORMATS};
use super::frame_plan::PreparedFrame;
use super::frame_resources::FrameResources;
use super::pipeline_recipe::{PipelineKey, PipelineRecipe};
use super::scene::SceneInput;
use super::scene_set::SceneSet;
use ash::vk;
use ashlight_device::Blend;
use ashlight_graph::GraphError;
use ashlight_graph::ImageInfo;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};
use ashlight_shaders::builtin;

/// The auxiliary outputs of `LightingRenderer::add_aovs`.
#[derive(Clone, Copy, Debug)]
pub struct AovTargets {
    /// `R32_SFLOAT` linear view-space depth.
    pub depth: Handle<Image>,
    /// `R16G16B16A16_SFLOAT` world normal.
    pub normal: Handle<Image>,
    /// `R16G16B16A16_SFLOAT` diffuse albedo.
    pub albedo: Handle<Image>,
    /// `R32_UINT` draw index + 1.
    pub instance: Handle<Image>,
}

/// The pass's one pipeline (aov.wgsl), one sample per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct AovPipeline;

/// The four outputs, written as they are.
const TARGETS: [(vk::Format, Blend); 4] = [
    (AOV_FORMATS[0], Blend::Replace),
    (AOV_FORMATS[1], Blend::Replace),
    (AOV_FORMATS[2], Blend::Replace),
    (AOV_FORMATS[3], Blend::Replace),
];

impl PipelineKey for AovPipeline {
    fn recipe(&self) -> PipelineRecipe {
        PipelineRecipe::single_sample_scene(&builtin::AOV, &TARGETS)
    }
}

/// Adds the pass; returns its four images.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    resources: &'a FrameResources,
    frame: &PreparedFrame,
    input: SceneInput<'a>,
) -> AovTargets {
    let scene = input.scene();
    let (w, h) = (frame.extent.width, frame.extent.height);
    let names = ["aov depth", "aov normal", "aov albedo", "aov instance"];
    let images: Vec<Handle<Image>> = names
        .iter()
        .zip(AOV_FORMATS)
        .map(|(n, f)| graph.create_image(ImageInfo::d2(n, f, w, h)))
        .collect();
    let depth = graph.create_image(ImageInfo::d2("aov depth buffer", AOV_DEPTH_FORMAT, w, h));
    let mut pass = graph.add_pass("aovs", PassKind::Graphics);
    input.declare_reads(&mut pass);
    let written: Vec<Handle<Image>> = images
        .iter()
        .map(|i| pass.color_attachment(*i, LoadOp::Clear([0.0; 4])))
        .collect();
    pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
    let set = SceneSet::graphics(resources, scene, frame.slot);
    let viewport = frame.viewport;
    pass.execute(move |pc| -> Result<(), GraphError> {
        bind_graphics(pc, &*resources.pipelines.get(AovPipeline, 1)?, viewport);
        set.bind(pc, None)?;
        let mut material = None;
        // AOVs describe surfaces: lines and points have none.
        for (i, draw) in scene.triangle_draws() {
            if material != Some(draw.material) {
                set.push_material(pc, draw.material)?;
                material = Some(draw.material);
            }
            set_facing(pc, draw);
            set.push_constants(pc, &(i as u32).to_le_bytes());
            draw_indexed(pc, draw);
        }
        Ok(())
    });
    AovTargets {
        depth: written[0],
        normal: written[1],
        albedo: written[2],
        instance: written[3],
    }
}
