//! A frame worked out on the CPU before any pass is added: the shadow maps to draw, the
//! planar-shadow lights, where the draws project to, forward or deferred shading, and the
//! `GpuFrame` uniforms (docs/equations.md S1: the camera's matrices; S3: the lights in view
//! space).

use super::camera::Camera;
use super::frame_resources::EnvironmentSetup;
use super::gpu_types::{GpuFrame, GpuLight, MAX_LIGHTS};
use super::screen::NdcBounds;
use super::settings::LightingSettings;
use super::shadow_map::ShadowPlan;
use super::specialization::FrameConstants;
use ash::vk;
use glam::{Mat4, Vec4};
use std::sync::Arc;

/// Everything `LightingRenderer::prepare_frame` worked out for the frame's passes.
pub struct PreparedFrame {
    pub(super) slot: usize,
    pub(super) extent: vk::Extent2D,
    pub(super) settings: LightingSettings,
    /// The shadow maps the lights draw.
    pub(super) shadow: ShadowPlan,
    /// Homogeneous vectors of the planar-shadow lights.
    pub(super) planar_lights: Vec<Vec4>,
    /// A sub-rectangle to render into (letterboxing); `None`: the whole target.
    pub(super) viewport: Option<vk::Rect2D>,
    /// The camera's view matrix (blended draws are sorted by view depth).
    pub(super) view_from_world: Mat4,
    /// Where each draw's bounding box projects to under the camera (once per frame; see
    /// `screen.rs`).
    pub(super) draw_bounds: Arc<[NdcBounds]>,
    /// The passes each deferred shading group takes (deferred/groups.rs `surface_passes`;
    /// its pipelines are made for it).
    pub(super) surface_passes: u32,
    /// What the frame fixes in the forward shaders.
    pub(super) forward: FrameConstants,
    /// Shaded deferred from a visibility buffer (deferred/) rather than forward.
    pub(super) deferred: bool,
}

impl PreparedFrame {
    /// The frame slot it was prepared for.
    pub fn slot(&self) -> usize {
        self.slot
    }

    /// Renders into `rect` only (the rest keeps the background): a camera whose aspect ratio
    /// differs from the output's is letterboxed, not stretched.
    pub fn set_viewport(&mut self, rect: vk::Rect2D) {
        self.viewport = Some(rect);
    }

    /// The rectangle it renders into: its viewport, or the whole target.
    pub(super) fn viewport_rect(&self) -> vk::Rect2D {
        self.viewport.unwrap_or(vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent: self.extent,
        })
    }

    /// Whether the frame is shaded once per pixel and surface from a visibility buffer
    /// (multisampled frames the deferred path covers; see `LightingSettings::msaa_shading`)
    /// rather than per sample in the forward pass.
    pub fn deferred(&self) -> bool {
        self.deferred
    }
}

/// The frame's uniforms (`Frame` in frame.wgsl) for `camera`, `settings`, the `light_count`
/// lights already in view space in `lights`, and the environment.
pub(super) fn gpu_frame(
    camera: &Camera,
    settings: &LightingSettings,
    (lights, light_count): ([GpuLight; MAX_LIGHTS], usize),
    environment: Option<&EnvironmentSetup>,
) -> GpuFrame {
    let view = camera.view_from_world;
    let shadows = &settings.shadows;
    GpuFrame {
        view_from_world: view.to_cols_array_2d(),
        clip_from_view: camera.clip_from_view.to_cols_array_2d(),
        world_from_view: view.inverse().to_cols_array_2d(),
        global_ambient: settings.global_ambient.to_array(),
        model: settings.model_id(),
        flags: settings.flags(camera.is_orthographic()),
        light_count: light_count as u32,
        pcf_radius: shadows.pcf_radius,
        shadow_map_size: shadows.map_size as f32,
        shadow_cube_size: shadows.map_size as f32,
        receiver_bias: shadows.receiver_bias,
        normal_offset: shadows.normal_offset,
        environment_present: f32::from(u8::from(environment.is_some())),
        environment_intensity: environment.map_or(0.0, |e| e.intensity),
        prefiltered_max_lod: environment.map_or(0.0, |e| e.maps.max_reflection_lod()),
        environment_background: f32::from(u8::from(environment.is_some_and(|e| e.background))),
        padding: 0,
        view_from_clip: camera.clip_from_view.inverse().to_cols_array_2d(),
        lights,
    }
}
