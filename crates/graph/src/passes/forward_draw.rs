//! One forward-lit draw (forward.wgsl): its pipeline — the frame's shading mode and
//! constants with its material's — its pushed textures and material, and its dynamic state.
//! The forward pass draws every draw this way; deferred shading's overlay its blended ones.

use super::draw::{bind_graphics, draw_indexed, sample_count, set_facing};
use super::formats::{DEFERRED_DEPTH_FORMAT, DEPTH_FORMAT, HDR_FORMAT};
use super::pipelines::{PipelineKey, PipelineRecipe, FORWARD_DYNAMIC};
use super::scene::SceneLayout;
use super::scene_set::{DrawSet, SceneSet};
use super::settings::LightingSettings;
use super::settings::PhongMode;
use super::specialization::{ForwardConstants, FrameConstants};
use crate::error::GraphError;
use crate::pass_context::PassContext;
use crate::textures::TextureBinding;
use ash::vk;
use ashlight_device::{Blend, DepthState, GraphicsPipelineDesc};
use ashlight_shaders::builtin;

/// What every forward draw of one pass shares.
pub(super) struct ForwardDraw<'a> {
    /// The scene, bound with the shadow maps.
    pub(super) set: SceneSet<'a>,
    /// The shadow maps' and cubes' views.
    pub(super) views: (vk::ImageView, vk::ImageView),
    pub(super) settings: &'a LightingSettings,
    pub(super) forward: FrameConstants,
    pub(super) viewport: Option<vk::Rect2D>,
    /// Blended into deferred shading's overlay.
    pub(super) overlay: bool,
    /// Planar-shadow receivers get their depth bias and stencil mark.
    pub(super) receivers: bool,
}

/// What the last forward draw left bound: its pipeline, and the textures and material of
/// the pushed set.
#[derive(Default)]
pub(super) struct ForwardState {
    bound: Option<ForwardPipeline>,
    pushed: Option<([TextureBinding; 6], u32)>,
}

/// A forward pipeline (forward.wgsl): a shading mode, filled or as lines, opaque or
/// alpha-blended (blended: no depth writes), compiled for one frame's and material's
/// constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct ForwardPipeline {
    mode: PhongMode,
    wireframe: bool,
    blend: bool,
    /// Blended into deferred shading's overlay (`Blend::AlphaTransmittance`) instead of over
    /// the opaque colour.
    overlay: bool,
    constants: ForwardConstants,
}

impl PipelineKey for ForwardPipeline {
    fn recipe(&self) -> PipelineRecipe {
        let (vertex, fragment) = match self.mode {
            PhongMode::Phong => ("vs_main", "fs_phong"),
            PhongMode::Flat => ("vs_main", "fs_flat"),
            PhongMode::Gouraud => ("vs_gouraud", "fs_gouraud"),
        };
        let colour: &'static [(vk::Format, Blend)] = match (self.blend, self.overlay) {
            (false, _) => &[(HDR_FORMAT, Blend::Replace)],
            (true, false) => &[(HDR_FORMAT, Blend::Alpha)],
            (true, true) => &[(HDR_FORMAT, Blend::AlphaTransmittance)],
        };
        PipelineRecipe {
            shader: &builtin::FORWARD,
            vertex,
            fragment: Some(fragment),
            constants: Some(self.constants.values().to_vec()),
            scene_vertices: true,
            multisampled: true,
            state: GraphicsPipelineDesc {
                polygon_mode: if self.wireframe {
                    vk::PolygonMode::LINE
                } else {
                    vk::PolygonMode::FILL
                },
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS,
                    write: !self.blend,
                }),
                stencil: Some(vk::StencilOpState::default()),
                color_attachments: colour,
                depth_format: Some(if self.overlay {
                    DEFERRED_DEPTH_FORMAT
                } else {
                    DEPTH_FORMAT
                }),
                extra_dynamic_states: &FORWARD_DYNAMIC,
                ..Default::default()
            },
        }
    }

    fn creation_cost(&self) -> u32 {
        2
    }
}

/// The forward pipeline of draw `i`: the frame's shading mode and constants, the draw's
/// material constants, blended or not (into deferred shading's overlay when `overlay`).
pub(super) fn forward_kind(
    settings: &LightingSettings,
    frame: FrameConstants,
    scene: &SceneLayout,
    i: usize,
    overlay: bool,
) -> ForwardPipeline {
    let draw = &scene.draws[i];
    ForwardPipeline {
        mode: settings.mode,
        wireframe: settings.wireframe,
        blend: draw.blended,
        overlay: overlay && draw.blended,
        constants: ForwardConstants::new(
            frame,
            scene
                .material_constants
                .get(draw.material as usize)
                .copied()
                .unwrap_or_default(),
        ),
    }
}

impl ForwardDraw<'_> {
    /// Records draw `i`: binds its pipeline and pushes its textures and material when they
    /// differ from what `state` says is bound, then sets its dynamic state.
    pub(super) fn draw(
        &self,
        pc: &PassContext<'_>,
        i: usize,
        state: &mut ForwardState,
    ) -> Result<(), GraphError> {
        let scene = self.set.scene;
        let draw = &scene.draws[i];
        let kind = forward_kind(self.settings, self.forward, scene, i, self.overlay);
        if state.bound != Some(kind) {
            let pipelines = &self.set.resources.pipelines;
            bind_graphics(
                pc,
                pipelines.get(kind, sample_count(self.settings))?,
                self.viewport,
            );
            state.bound = Some(kind);
        }
        let textures = scene.draw_textures[i];
        match state.pushed {
            Some((t, m)) if t == textures => {
                // Push descriptors update incrementally: only the material changed.
                if m != draw.material {
                    self.set.push_material(pc, draw.material)?;
                }
            }
            _ => self.set.push(
                pc,
                Some(self.views),
                Some(DrawSet {
                    textures: &textures,
                    material: draw.material,
                }),
            )?,
        }
        state.pushed = Some((textures, draw.material));
        set_facing(pc, draw);
        set_receiver(pc, self.receivers && draw.planar_receiver.is_some());
        self.set.push_constants(pc, &(i as u32).to_le_bytes());
        draw_indexed(pc, draw);
        Ok(())
    }
}

/// Receivers of planar shadows are pushed back (docs/equations.md S2.1 step 1) and marked
/// with stencil bit 0x80; other draws neither.
fn set_receiver(pc: &PassContext<'_>, receiver: bool) {
    let d = pc.device();
    let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
    // SAFETY: recording inside a graphics pass with a forward pipeline bound; all of these
    // states are declared dynamic in it.
    unsafe {
        d.cmd_set_depth_bias_enable(pc.cmd, receiver);
        d.cmd_set_depth_bias(pc.cmd, 1.0, 0.0, 1.0);
        d.cmd_set_stencil_test_enable(pc.cmd, receiver);
        d.cmd_set_stencil_op(
            pc.cmd,
            faces,
            vk::StencilOp::KEEP,
            vk::StencilOp::REPLACE,
            vk::StencilOp::KEEP,
            vk::CompareOp::ALWAYS,
        );
        d.cmd_set_stencil_compare_mask(pc.cmd, faces, 0xff);
        d.cmd_set_stencil_write_mask(pc.cmd, faces, 0xff);
        d.cmd_set_stencil_reference(pc.cmd, faces, 0x80);
    }
}
