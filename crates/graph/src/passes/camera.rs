//! The camera of a frame (docs/equations.md S1.3–S1.6): LookAt and the Vulkan-convention
//! projection matrices of `ashlight_shaders::convention`.

use glam::{Mat4, Vec3};

/// The camera of a frame, in ashlight's Vulkan convention.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World → view (LookAt).
    pub view_from_world: Mat4,
    /// View → clip (`P_vk`).
    pub clip_from_view: Mat4,
}

impl Camera {
    /// A perspective camera at `eye` looking at `target`.
    pub fn perspective(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y: f32,
        aspect: f32,
        near: f32,
        far: f32,
    ) -> Self {
        Self {
            view_from_world: ashlight_shaders::convention::look_at(eye, target, up),
            clip_from_view: ashlight_shaders::convention::perspective(fov_y, aspect, near, far),
        }
    }

    /// An orthographic camera at `eye` looking at `target`, seeing `[l, r] × [b, t]`.
    #[allow(clippy::too_many_arguments)]
    pub fn orthographic(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        l: f32,
        r: f32,
        b: f32,
        t: f32,
        near: f32,
        far: f32,
    ) -> Self {
        Self {
            view_from_world: ashlight_shaders::convention::look_at(eye, target, up),
            clip_from_view: ashlight_shaders::convention::orthographic(l, r, b, t, near, far),
        }
    }
}
