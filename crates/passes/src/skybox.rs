//! The environment as the background (skybox.wgsl): one full-screen triangle at the far
//! plane, drawn inside the forward pass after the opaque draws so that the depth test keeps
//! it behind them.

use super::draw::{bind_graphics, set_bias_and_stencil};
use super::pipeline_recipe::{depth_test, forward_pass_state, PipelineKey, PipelineRecipe};
use super::scene_set::SceneSet;
use ash::vk;
use ashlight_device::Blend;
use ashlight_graph::GraphError;
use ashlight_graph::PassContext;
use ashlight_shaders::builtin;

/// The skybox's pipeline (skybox.wgsl): at the far plane, behind what the depth holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct SkyboxPipeline;

impl PipelineKey for SkyboxPipeline {
    fn recipe(&self) -> PipelineRecipe {
        PipelineRecipe {
            scene_vertices: false,
            ..PipelineRecipe::scene(
                &builtin::SKYBOX,
                forward_pass_state(
                    depth_test(vk::CompareOp::LESS_OR_EQUAL, false),
                    Blend::Replace,
                ),
            )
        }
    }
}

/// Records the background with `samples` samples, into `viewport` when letterboxed. The
/// scene set must be pushed with the environment (the forward pass pushes it).
pub(super) fn record(
    pc: &PassContext<'_>,
    set: SceneSet<'_>,
    samples: u32,
    viewport: Option<vk::Rect2D>,
) -> Result<(), GraphError> {
    bind_graphics(
        pc,
        &*set.resources.pipelines.get(SkyboxPipeline, samples)?,
        viewport,
    );
    set_bias_and_stencil(
        pc,
        false,
        false,
        (vk::StencilOp::KEEP, vk::CompareOp::ALWAYS),
    );
    let d = pc.device();
    // SAFETY: recording inside the forward pass; the cull mode is dynamic in the skybox
    // pipeline, which draws three vertices from the vertex index.
    unsafe {
        d.cmd_set_cull_mode(pc.cmd, vk::CullModeFlags::NONE);
        d.cmd_draw(pc.cmd, 3, 1, 0, 0);
    }
    Ok(())
}
