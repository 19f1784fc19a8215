//! Deferred shading's group passes (deferred.wgsl `fs_shade`), one sample per pixel: per
//! shading group two full-screen triangles (four in frames of sub-pixel triangles) that the
//! classification's depth and stencil limit to the pixels the group can be in (groups.rs):
//! the first lights each pixel's first surface of the group, the next ones its further
//! surfaces, only where the classification counted more.

use super::classify::Classified;
use super::full_screen::{full_screen_recipe, DeferredFrame, DeferredInputs, FullScreen};
use super::groups::{group_depth, opaque_draws_by_group, surface_tests};
use crate::draw::set_scissor;
use crate::formats::{GROUP_RANGE_FORMAT, HDR_FORMAT};
use crate::pipeline_recipe::{PipelineKey, PipelineRecipe};
use crate::scene::SceneLayout;
use crate::scene_set::{DrawSet, SceneSet};
use crate::screen::screen_rect;
use crate::specialization::{ForwardConstants, FrameConstants};
use ash::vk;
use ashlight_device::{Blend, DepthState, GraphicsPipelineDesc, ShaderStages};
use ashlight_graph::GraphError;
use ashlight_graph::PassContext;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};

/// A shading group's pipeline (deferred.wgsl `fs_shade`), compiled for the frame's and the
/// group material's constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct ShadePipeline {
    constants: ForwardConstants,
    /// The passes each shading group takes (groups.rs `surface_passes`).
    surface_passes: u32,
}

impl PipelineKey for ShadePipeline {
    fn recipe(&self) -> PipelineRecipe {
        // The shading passes do not read the stencil layout: its default.
        full_screen_recipe(
            "fs_shade",
            self.constants
                .deferred_values(false, self.surface_passes, false),
            GraphicsPipelineDesc {
                // A group's pass: its code against the lowest and its stencil reference
                // against the pixel's value on the bits the mask keeps (all three dynamic:
                // groups.rs `surface_tests`).
                depth: Some(DepthState {
                    compare: vk::CompareOp::GREATER_OR_EQUAL,
                    write: false,
                }),
                stencil: Some(vk::StencilOpState {
                    fail_op: vk::StencilOp::KEEP,
                    pass_op: vk::StencilOp::KEEP,
                    depth_fail_op: vk::StencilOp::KEEP,
                    compare_op: vk::CompareOp::LESS_OR_EQUAL,
                    compare_mask: 0xff,
                    write_mask: 0,
                    reference: 0,
                }),
                color_attachments: &[(HDR_FORMAT, Blend::Add)],
                depth_format: Some(GROUP_RANGE_FORMAT),
                extra_dynamic_states: &[
                    vk::DynamicState::DEPTH_COMPARE_OP,
                    vk::DynamicState::STENCIL_COMPARE_MASK,
                    vk::DynamicState::STENCIL_REFERENCE,
                ],
                ..Default::default()
            },
        )
    }

    fn creation_cost(&self) -> u32 {
        3
    }
}

/// The pipeline of shading group `g`'s passes.
pub(super) fn shade_kind(
    scene: &SceneLayout,
    frame: FrameConstants,
    g: u32,
    surface_passes: u32,
) -> ShadePipeline {
    let material = scene.group_materials[g as usize];
    ShadePipeline {
        surface_passes,
        constants: ForwardConstants::new(
            frame,
            scene
                .material_constants
                .get(material as usize)
                .copied()
                .unwrap_or_default(),
        ),
    }
}

/// The images the group passes read besides the classification's.
pub(super) struct ShadeInputs {
    pub(super) visibility: Handle<Image>,
    pub(super) overlay: Option<Handle<Image>>,
    /// The shadow maps (2D array, cubes).
    pub(super) shadow: (Handle<Image>, Handle<Image>),
}

/// Adds the group passes, testing the classification's codes (read-only) and adding to
/// its colour; returns the lit, resolved HDR image.
pub(super) fn add<'a>(
    graph: &mut Graph<'a>,
    set: SceneSet<'a>,
    frame: DeferredFrame,
    classified: Classified,
    inputs: ShadeInputs,
) -> Handle<Image> {
    let ShadeInputs {
        visibility,
        overlay,
        shadow: (maps, cubes),
    } = inputs;
    let mut pass = graph.add_pass("deferred shading", PassKind::Graphics);
    pass.sampled(visibility, ShaderStages::GRAPHICS);
    // Bound as the classification had it (the group shaders do not read it).
    if let Some(overlay) = overlay {
        pass.sampled(overlay, ShaderStages::GRAPHICS);
    }
    pass.sampled(classified.transmittance, ShaderStages::GRAPHICS);
    pass.depth_sampled(maps, ShaderStages::GRAPHICS);
    pass.depth_sampled(cubes, ShaderStages::GRAPHICS);
    let hdr = pass.color_attachment(classified.hdr, LoadOp::Load);
    pass.depth_read_only(classified.codes);
    let transmittance = classified.transmittance;
    pass.execute(move |pc| {
        let inputs = DeferredInputs {
            shadow_views: Some((pc.image(maps)?.view, pc.image(cubes)?.view)),
            visibility: pc.image(visibility)?.view,
            overlay: super::overlay::view_or_blank(pc, set.resources, overlay)?,
            transmittance: Some(pc.image(transmittance)?.view),
        };
        record(pc, set, &frame, &inputs)
    });
    hdr
}

/// Per shading group, a full-screen triangle per surface a pixel shows (`surface_tests`)
/// over its draws' pixels, at its depth code.
fn record(
    pc: &PassContext<'_>,
    set: SceneSet<'_>,
    frame: &DeferredFrame,
    inputs: &DeferredInputs,
) -> Result<(), GraphError> {
    let scene = set.scene;
    let full_screen = FullScreen::new(set, pc, frame);
    let mut push = full_screen.push;
    let mut bound = None;
    for (g, draws) in opaque_draws_by_group(scene) {
        let kind = shade_kind(scene, frame.forward, g, frame.surface_passes);
        if bound != Some(kind) {
            full_screen.bind(kind)?;
            if bound.is_none() {
                set.bind(pc, inputs.shadow_views)?;
                full_screen.push_inputs(inputs)?;
            }
            bound = Some(kind);
        }
        let area = screen_rect(&frame.draw_bounds, draws.into_iter(), frame.viewport);
        set_scissor(pc, area);
        let group = &scene.shading_groups[g as usize];
        set.push(
            pc,
            inputs.shadow_views,
            Some(DrawSet {
                textures: &group.textures,
                material: group.material,
            }),
        )?;
        push.group = g;
        push.depth = group_depth(g);
        for k in 0..frame.surface_passes {
            let (depth_compare, compare_mask, reference) = surface_tests(k, g, frame.group_stencil);
            let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
            // SAFETY: recording inside the deferred shading pass; the group pipelines' depth
            // compare op, stencil compare mask and reference are dynamic.
            unsafe {
                pc.device().cmd_set_depth_compare_op(pc.cmd, depth_compare);
                pc.device()
                    .cmd_set_stencil_compare_mask(pc.cmd, faces, compare_mask);
                pc.device()
                    .cmd_set_stencil_reference(pc.cmd, faces, reference);
            }
            push.surface = k;
            full_screen.draw(&push);
        }
    }
    Ok(())
}
