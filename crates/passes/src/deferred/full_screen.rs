//! What deferred shading's full-screen passes share: the frame as they see it, the views
//! they read, their push constants (`DeferredPush` in deferred.wgsl), binding their inputs
//! into set 0 by name, and recording one full-screen triangle (`vs_fullscreen`).

use super::groups::GroupStencil;
use crate::draw::set_viewport;
use crate::pipeline_recipe::{PipelineKey, PipelineRecipe};
use crate::scene_set::{image_info, SceneSet};
use crate::screen::NdcBounds;
use crate::settings::LightingSettings;
use crate::specialization::FrameConstants;
use ash::vk;
use ashlight_device::GraphicsPipelineDesc;
use ashlight_graph::GraphError;
use ashlight_graph::PassContext;
use ashlight_shaders::builtin;
use bytemuck::{Pod, Zeroable};
use std::sync::Arc;

/// `DeferredPush` in deferred.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct DeferredPush {
    pub(super) group: u32,
    pub(super) depth: f32,
    /// Where the overlay's region starts in the framebuffer.
    overlay_origin: [i32; 2],
    background: [f32; 4],
    /// x, y, width, height of the viewport in framebuffer pixels.
    viewport: [f32; 4],
    /// Which surface of the group's, from 0 (groups.rs `surface_tests`).
    pub(super) surface: u32,
    /// WGSL rounds the struct up to 16 bytes.
    _pad: [u32; 3],
}

/// A one-sample pipeline of deferred.wgsl: `vs_fullscreen` (no vertex buffer) and
/// `fragment`, specialized for `constants`, with `state`.
pub(super) fn full_screen_recipe(
    fragment: &'static str,
    constants: Vec<(&'static str, f64)>,
    state: GraphicsPipelineDesc<'static>,
) -> PipelineRecipe {
    PipelineRecipe {
        vertex: "vs_fullscreen",
        fragment: Some(fragment),
        constants: Some(constants),
        scene_vertices: false,
        multisampled: false,
        ..PipelineRecipe::scene(&builtin::DEFERRED, state)
    }
}

/// What recording the deferred shading passes needs of the frame.
#[derive(Clone)]
pub(super) struct DeferredFrame {
    /// The size of the frame's images.
    pub(super) extent: vk::Extent2D,
    pub(super) samples: u32,
    pub(super) settings: LightingSettings,
    pub(super) forward: FrameConstants,
    /// The viewport (the whole target unless letterboxed).
    pub(super) viewport: vk::Rect2D,
    /// The pixels any draw can reach (`screen_rect` of them all).
    pub(super) drawn: vk::Rect2D,
    /// Where each draw's bounding box projects to.
    pub(super) draw_bounds: Arc<[NdcBounds]>,
    /// Where the overlay's region starts.
    pub(super) overlay_origin: vk::Offset2D,
    /// The overlay's region, when the frame has blended draws.
    pub(super) overlay_region: Option<vk::Rect2D>,
    /// The passes each shading group takes (groups.rs `surface_passes`).
    pub(super) surface_passes: u32,
    /// What the stencil says of a pixel's groups.
    pub(super) group_stencil: GroupStencil,
}

/// The views the deferred shading passes read (`None`: not in this pass).
pub(super) struct DeferredInputs {
    pub(super) shadow_views: Option<(vk::ImageView, vk::ImageView)>,
    pub(super) visibility: vk::ImageView,
    pub(super) overlay: vk::ImageView,
    pub(super) transmittance: Option<vk::ImageView>,
}

/// Recording full-screen triangles in a deferred pass of a scene set.
pub(super) struct FullScreen<'s, 'p, 'c> {
    pub(super) set: SceneSet<'s>,
    pc: &'p PassContext<'c>,
    samples: u32,
    viewport: vk::Rect2D,
    /// The frame's push constants (group and depth 0).
    pub(super) push: DeferredPush,
}

impl<'s, 'p, 'c> FullScreen<'s, 'p, 'c> {
    /// Recording into `pc` for `frame`.
    pub(super) fn new(set: SceneSet<'s>, pc: &'p PassContext<'c>, frame: &DeferredFrame) -> Self {
        let rect = frame.viewport;
        Self {
            set,
            pc,
            samples: frame.samples,
            viewport: rect,
            push: DeferredPush {
                group: 0,
                depth: 0.0,
                overlay_origin: [frame.overlay_origin.x, frame.overlay_origin.y],
                background: frame.settings.background,
                viewport: [
                    rect.offset.x as f32,
                    rect.offset.y as f32,
                    rect.extent.width as f32,
                    rect.extent.height as f32,
                ],
                surface: 0,
                _pad: [0; 3],
            },
        }
    }

    /// Binds `kind` and sets the viewport.
    pub(super) fn bind(&self, kind: impl PipelineKey) -> Result<(), GraphError> {
        let pipeline = self.set.resources.pipelines.get(kind, self.samples)?;
        // SAFETY: recording inside a deferred graphics pass.
        unsafe {
            self.pc.device().cmd_bind_pipeline(
                self.pc.cmd,
                vk::PipelineBindPoint::GRAPHICS,
                pipeline.raw(),
            )
        };
        set_viewport(self.pc, self.viewport);
        Ok(())
    }

    /// Pushes `push` and draws the triangle.
    pub(super) fn draw(&self, push: &DeferredPush) {
        self.set.push_constants(self.pc, bytemuck::bytes_of(push));
        // SAFETY: recording inside a deferred pass with a full-screen pipeline bound (three
        // vertices from the vertex index, no vertex buffers).
        unsafe { self.pc.device().cmd_draw(self.pc.cmd, 3, 1, 0, 0) };
    }

    /// Pushes deferred shading's own bindings (the visibility buffer, the overlay, the
    /// scene's geometry textures and, when given, the samples' transmittance); the rest of
    /// the set keeps what was pushed before.
    pub(super) fn push_inputs(&self, inputs: &DeferredInputs) -> Result<(), GraphError> {
        let b = &self.set.resources.pipelines.bindings;
        let read_only = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        let image = |view: vk::ImageView| image_info(view, read_only);
        let (visibility, overlay) = (image(inputs.visibility), image(inputs.overlay));
        let transmittance = inputs.transmittance.map(image);
        let geometry = self
            .set
            .scene
            .deferred
            .as_ref()
            .ok_or_else(|| GraphError::OutOfOrder {
                what: "deferred shading".into(),
                detail: "the scene was uploaded without its geometry textures".into(),
            })?;
        let [vertices, triangles] =
            [&geometry.vertices, &geometry.triangles].map(|i| image(i.view()));
        let mut writes = vec![
            b.visibility.write().image_info(&visibility),
            b.overlay.write().image_info(&overlay),
            b.vertex_texels.write().image_info(&vertices),
            b.triangle_texels.write().image_info(&triangles),
        ];
        if let Some(t) = &transmittance {
            writes.push(b.sample_transmittance.write().image_info(t));
        }
        self.set.push_writes(self.pc, &writes)
    }
}
