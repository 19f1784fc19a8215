//! Planar projected shadows (docs/equations.md S2.1, planar_shadow.wgsl), drawn inside the
//! forward pass after the opaque draws: each shadow-casting light's casters are flattened
//! through the projection matrix S onto each receiver plane and darken the receiver there.
//! Light k owns stencil bit 1<<k, so a pixel is darkened at most once per light, and only
//! on receiver pixels (bit 0x80, set by the forward draws of receivers).

use super::draw::{draw_indexed, set_bias_and_stencil};
use super::lights::{planar_shadow_allowed, planar_shadow_matrix, LightDesc};
use super::pipeline_recipe::{depth_test, forward_pass_state, PipelineKey, PipelineRecipe};
use super::scene_set::SceneSet;
use super::settings::LightingSettings;
use ash::vk;
use ashlight_device::Blend;
use ashlight_graph::GraphError;
use ashlight_graph::PassContext;
use ashlight_shaders::builtin;
use glam::Vec4;

/// The most lights with planar shadows: one stencil bit each below the receivers' 0x80.
const MAX_PLANAR_LIGHTS: usize = 7;

/// The projected shadows' pipeline (planar_shadow.wgsl): blended over the receivers,
/// tested against their depth, never written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct PlanarPipeline;

impl PipelineKey for PlanarPipeline {
    fn recipe(&self) -> PipelineRecipe {
        PipelineRecipe::scene(
            &builtin::PLANAR_SHADOW,
            forward_pass_state(
                depth_test(vk::CompareOp::LESS_OR_EQUAL, false),
                Blend::Alpha,
            ),
        )
    }
}

/// The homogeneous vectors of the lights whose shadows are projected (none unless the
/// settings ask for planar shadows).
pub(super) fn planar_lights(lights: &[LightDesc], settings: &LightingSettings) -> Vec<Vec4> {
    if !settings.shadows.techniques.planar {
        return Vec::new();
    }
    lights
        .iter()
        .filter(|l| l.casts_shadows)
        .take(MAX_PLANAR_LIGHTS)
        .map(LightDesc::homogeneous)
        .collect()
}

/// Records the projected shadows of `planar` lights (S2.1 step 2) with `samples` samples.
pub(super) fn record(
    pc: &PassContext<'_>,
    set: SceneSet<'_>,
    settings: &LightingSettings,
    planar: &[Vec4],
    samples: u32,
) -> Result<(), GraphError> {
    let pipeline = set.resources.pipelines.get(PlanarPipeline, samples)?;
    let d = pc.device();
    let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
    // SAFETY: recording inside the forward pass; the planar pipeline declares these dynamic.
    unsafe {
        d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw());
        d.cmd_set_cull_mode(pc.cmd, vk::CullModeFlags::NONE);
        d.cmd_set_front_face(pc.cmd, vk::FrontFace::COUNTER_CLOCKWISE);
        d.cmd_set_stencil_reference(pc.cmd, faces, 0x80);
    }
    set_bias_and_stencil(
        pc,
        false,
        true,
        (vk::StencilOp::INVERT, vk::CompareOp::EQUAL),
    );
    let opacity = settings.shadows.planar_opacity.clamp(0.0, 1.0);
    let scene = set.scene;
    let mut planes: Vec<Vec4> = scene
        .draws
        .iter()
        .filter_map(|d| d.planar_receiver)
        .collect();
    planes.dedup();
    for (k, light) in planar.iter().enumerate() {
        let bit = 1u32 << k;
        // SAFETY: as above; the stencil masks are dynamic.
        unsafe {
            d.cmd_set_stencil_compare_mask(pc.cmd, faces, 0x80 | bit);
            d.cmd_set_stencil_write_mask(pc.cmd, faces, bit);
        }
        for plane in &planes {
            let Some(s) = planar_shadow_matrix(*plane, *light) else {
                continue;
            };
            // `PlanarPush` in planar_shadow.wgsl: S, the shadow colour and opacity, the draw.
            let mut push = [0u8; 84];
            push[..64].copy_from_slice(bytemuck::cast_slice(&s.to_cols_array()));
            push[64..80].copy_from_slice(bytemuck::cast_slice(&[0.0f32, 0.0, 0.0, opacity]));
            for (i, draw) in scene.draws.iter().enumerate() {
                if !draw.casts_shadows
                    || !draw.triangles()
                    || draw.planar_receiver == Some(*plane)
                    || !planar_shadow_allowed(*plane, *light, &draw.bounds)
                {
                    continue;
                }
                push[80..84].copy_from_slice(&(i as u32).to_le_bytes());
                set.push_constants(pc, &push);
                draw_indexed(pc, draw);
            }
        }
    }
    Ok(())
}
