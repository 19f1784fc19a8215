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
    /// Whether the projection is parallel (orthographic): its last row is `(0, 0, 0, 1)`.
    pub fn is_orthographic(&self) -> bool {
        self.clip_from_view.row(3) == glam::Vec4::W
    }

    /// A camera at `eye` looking at `target` with `up` (LookAt, docs/equations.md S1.3);
    /// its projection comes next ([`LookAt::perspective`], [`LookAt::orthographic`]).
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> LookAt {
        LookAt {
            view_from_world: ashlight_shaders::convention::look_at(eye, target, up),
        }
    }
}

/// A camera's placement, waiting for its projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookAt {
    view_from_world: Mat4,
}

impl LookAt {
    /// With a perspective projection (S1.5–S1.6): vertical field of view `fov_y` (radians),
    /// `aspect` = width / height.
    pub fn perspective(self, fov_y: f32, aspect: f32, near: f32, far: f32) -> Camera {
        Camera {
            view_from_world: self.view_from_world,
            clip_from_view: ashlight_shaders::convention::perspective(fov_y, aspect, near, far),
        }
    }

    /// With an orthographic projection of `[left, right] × [bottom, top]` in view space
    /// (S1.4, S1.6).
    pub fn orthographic(
        self,
        (left, right): (f32, f32),
        (bottom, top): (f32, f32),
        near: f32,
        far: f32,
    ) -> Camera {
        Camera {
            view_from_world: self.view_from_world,
            clip_from_view: ashlight_shaders::convention::orthographic(
                left, right, bottom, top, near, far,
            ),
        }
    }
}
