//! One forward-lit draw (forward.wgsl): its pipeline — the frame's shading mode and
//! constants with its material's — its pushed textures and material, and its dynamic state.
//! The forward pass draws every draw this way; deferred shading's overlay its blended ones.

use super::draw::{bind_graphics, draw_indexed, sample_count, set_bias_and_stencil, set_facing};
use super::formats::{DEFERRED_DEPTH_FORMAT, DEPTH_FORMAT};
use super::pipeline_recipe::{depth_test, forward_pass_state, PipelineKey, PipelineRecipe};
use super::scene::{DrawTopology, SceneLayout};
use super::scene_set::{DrawSet, SceneSet};
use super::settings::LightingSettings;
use super::settings::PhongMode;
use super::specialization::{ForwardConstants, FrameConstants};
use crate::textures::TextureBinding;
use ash::vk;
use ashlight_device::{Blend, GraphicsPipelineDesc};
use ashlight_graph::GraphError;
use ashlight_graph::PassContext;
use ashlight_graph::{Handle, Image};
use ashlight_shaders::builtin;

/// What every forward draw of one pass shares.
pub(super) struct ForwardDraw<'a> {
    /// The scene, bound with the shadow maps.
    set: SceneSet<'a>,
    /// The shadow maps' and cubes' views.
    views: (vk::ImageView, vk::ImageView),
    settings: LightingSettings,
    forward: FrameConstants,
    viewport: Option<vk::Rect2D>,
    /// Blended into deferred shading's overlay.
    overlay: bool,
    /// Planar-shadow receivers get their depth bias and stencil mark.
    receivers: bool,
}

/// Who a pass's forward draws are for: the frame's settings, pipeline constants and
/// viewport, into deferred shading's overlay (`overlay`) or marking planar-shadow
/// receivers (`receivers`).
#[derive(Clone, Copy)]
pub(super) struct ForwardTarget {
    pub(super) settings: LightingSettings,
    pub(super) forward: FrameConstants,
    pub(super) viewport: Option<vk::Rect2D>,
    pub(super) overlay: bool,
    pub(super) receivers: bool,
}

impl<'a> ForwardDraw<'a> {
    /// Binds `set` for forward draws of `target` sampling the shadow maps `shadow`.
    pub(super) fn bind(
        pc: &PassContext<'_>,
        set: SceneSet<'a>,
        (maps, cubes): (Handle<Image>, Handle<Image>),
        target: ForwardTarget,
    ) -> Result<Self, GraphError> {
        let views = (pc.image(maps)?.view, pc.image(cubes)?.view);
        set.bind(pc, Some(views))?;
        Ok(Self {
            set,
            views,
            settings: target.settings,
            forward: target.forward,
            viewport: target.viewport,
            overlay: target.overlay,
            receivers: target.receivers,
        })
    }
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
    /// Triangles, lines or points (glTF modes 0–3 draw the last two one pixel wide).
    topology: DrawTopology,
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
        let blend = match (self.blend, self.overlay) {
            (false, _) => Blend::Replace,
            (true, false) => Blend::Alpha,
            (true, true) => Blend::AlphaTransmittance,
        };
        let state = forward_pass_state(depth_test(vk::CompareOp::LESS, !self.blend), blend);
        PipelineRecipe {
            vertex,
            fragment: Some(fragment),
            constants: Some(self.constants.values().to_vec()),
            ..PipelineRecipe::scene(
                &builtin::FORWARD,
                GraphicsPipelineDesc {
                    topology: self.topology.vk(),
                    polygon_mode: if self.wireframe {
                        vk::PolygonMode::LINE
                    } else {
                        vk::PolygonMode::FILL
                    },
                    // The overlay draws over deferred shading's visibility depth.
                    depth_format: Some(if self.overlay {
                        DEFERRED_DEPTH_FORMAT
                    } else {
                        DEPTH_FORMAT
                    }),
                    ..state
                },
            )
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
        topology: draw.topology,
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
        let kind = forward_kind(&self.settings, self.forward, scene, i, self.overlay);
        if state.bound != Some(kind) {
            let pipelines = &self.set.resources.pipelines;
            bind_graphics(
                pc,
                &*pipelines.get(kind, sample_count(&self.settings))?,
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
    set_bias_and_stencil(
        pc,
        receiver,
        receiver,
        (vk::StencilOp::REPLACE, vk::CompareOp::ALWAYS),
    );
    unsafe {
        d.cmd_set_depth_bias(pc.cmd, 1.0, 0.0, 1.0);
        d.cmd_set_stencil_compare_mask(pc.cmd, faces, 0xff);
        d.cmd_set_stencil_write_mask(pc.cmd, faces, 0xff);
        d.cmd_set_stencil_reference(pc.cmd, faces, 0x80);
    }
}
