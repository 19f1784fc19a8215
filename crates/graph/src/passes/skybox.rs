//! The environment as the background (skybox.wgsl): one full-screen triangle at the far
//! plane, drawn inside the forward pass after the opaque draws so that the depth test keeps
//! it behind them.

use super::draw::bind_graphics;
use super::formats::{DEPTH_FORMAT, HDR_FORMAT};
use super::pipelines::{PipelineKey, PipelineRecipe, FORWARD_DYNAMIC};
use super::scene_set::SceneSet;
use crate::error::GraphError;
use crate::pass_context::PassContext;
use ash::vk;
use ashlight_device::{Blend, DepthState, GraphicsPipelineDesc};
use ashlight_shaders::builtin;

/// The skybox's pipeline (skybox.wgsl): at the far plane, behind what the depth holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct SkyboxPipeline;

impl PipelineKey for SkyboxPipeline {
    fn recipe(&self) -> PipelineRecipe {
        PipelineRecipe {
            shader: &builtin::SKYBOX,
            vertex: "vs_main",
            fragment: Some("fs_main"),
            constants: None,
            scene_vertices: false,
            multisampled: true,
            state: GraphicsPipelineDesc {
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS_OR_EQUAL,
                    write: false,
                }),
                stencil: Some(vk::StencilOpState::default()),
                color_attachments: &[(HDR_FORMAT, Blend::Replace)],
                depth_format: Some(DEPTH_FORMAT),
                extra_dynamic_states: &FORWARD_DYNAMIC,
                ..Default::default()
            },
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
        set.resources.pipelines.get(SkyboxPipeline, samples)?,
        viewport,
    );
    let d = pc.device();
    let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
    // SAFETY: recording inside the forward pass; these states are dynamic in the skybox
    // pipeline, which draws three vertices from the vertex index.
    unsafe {
        d.cmd_set_cull_mode(pc.cmd, vk::CullModeFlags::NONE);
        d.cmd_set_depth_bias_enable(pc.cmd, false);
        d.cmd_set_stencil_test_enable(pc.cmd, false);
        d.cmd_set_stencil_op(
            pc.cmd,
            faces,
            vk::StencilOp::KEEP,
            vk::StencilOp::KEEP,
            vk::StencilOp::KEEP,
            vk::CompareOp::ALWAYS,
        );
        d.cmd_draw(pc.cmd, 3, 1, 0, 0);
    }
    Ok(())
}
