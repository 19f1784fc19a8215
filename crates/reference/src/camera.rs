//! A camera = view matrix + Vulkan projection (S1.3, S1.6), mapping world points to
//! framebuffer pixels and pixel centres back to world-space rays.

use glam::{DMat4, DVec3, DVec4};

use crate::error::ReferenceError;
use crate::geometry::Ray;
use crate::transform::{
    framebuffer_to_ndc, look_at, ndc_to_framebuffer, ortho_vk, perspective_vk, pixel_centre,
    transform_point,
};

/// Which kind of projection a [`Camera`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProjectionKind {
    /// Perspective (`Perspective_vk` / `Frustum_vk`).
    Perspective,
    /// Orthographic (`Ortho_vk`).
    Orthographic,
}

/// View and Vulkan projection matrices, with the inverse of their product cached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    view: DMat4,
    projection: DMat4,
    inverse_view_projection: DMat4,
    inverse_view: DMat4,
    kind: ProjectionKind,
}

impl Camera {
    /// A camera from explicit matrices (`projection` must already be in Vulkan form, S1.6).
    /// The kind is orthographic when the projection's last row is `(0,0,0,1)`.
    pub fn from_matrices(view: DMat4, projection: DMat4) -> Result<Self, ReferenceError> {
        let vp = projection * view;
        let det = vp.determinant();
        if det == 0.0 || !det.is_finite() {
            return Err(ReferenceError::SingularMatrix("projection * view"));
        }
        let vdet = view.determinant();
        if vdet == 0.0 || !vdet.is_finite() {
            return Err(ReferenceError::SingularMatrix("view matrix"));
        }
        let last_row = projection.row(3);
        let kind = if last_row == DVec4::new(0.0, 0.0, 0.0, 1.0) {
            ProjectionKind::Orthographic
        } else {
            ProjectionKind::Perspective
        };
        Ok(Self {
            view,
            projection,
            inverse_view_projection: vp.inverse(),
            inverse_view: view.inverse(),
            kind,
        })
    }

    /// A camera at `eye` looking at `target` with `up` (`look_at`, S1.3); its projection
    /// comes next ([`LookAt::perspective`], [`LookAt::orthographic`]).
    pub fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> Result<LookAt, ReferenceError> {
        Ok(LookAt {
            view: look_at(eye, target, up)?,
        })
    }

    /// The view matrix.
    pub fn view(&self) -> DMat4 {
        self.view
    }

    /// The (Vulkan) projection matrix.
    pub fn projection(&self) -> DMat4 {
        self.projection
    }

    /// `projection · view`.
    pub fn view_projection(&self) -> DMat4 {
        self.projection * self.view
    }

    /// The projection kind.
    pub fn kind(&self) -> ProjectionKind {
        self.kind
    }

    /// The eye position in world space (the view-space origin).
    pub fn eye(&self) -> DVec3 {
        self.inverse_view.w_axis.truncate()
    }

    /// World-space unit vector of view-space `+z` (toward the viewer): the `v` of a non-local
    /// viewer (S3.1).
    pub fn toward_viewer(&self) -> DVec3 {
        (self.inverse_view * DVec4::Z)
            .truncate()
            .normalize_or_zero()
    }

    /// World point → framebuffer `(x_f, y_f, depth)` for a `width×height` image; `None` when the
    /// point projects to `w = 0`.
    pub fn world_to_framebuffer(&self, p: DVec3, width: u32, height: u32) -> Option<DVec3> {
        let ndc = transform_point(&self.view_projection(), p)?;
        Some(ndc_to_framebuffer(ndc, f64::from(width), f64::from(height)))
    }

    /// World point → eye (view) space.
    pub fn world_to_eye(&self, p: DVec3) -> DVec3 {
        self.view.transform_point3(p)
    }

    /// The world-space ray through framebuffer position `(x_f, y_f)` (continuous coordinates;
    /// pixel centres are at half-integers). It starts on the near plane (`z_ndc = 0`) and
    /// points toward the far plane; for an orthographic camera all rays are parallel.
    pub fn ray_through(
        &self,
        x_f: f64,
        y_f: f64,
        width: u32,
        height: u32,
    ) -> Result<Ray, ReferenceError> {
        if width == 0 || height == 0 {
            return Err(ReferenceError::EmptyImage(width, height));
        }
        let ndc = framebuffer_to_ndc(
            DVec3::new(x_f, y_f, 0.0),
            f64::from(width),
            f64::from(height),
        );
        let near = transform_point(&self.inverse_view_projection, ndc)
            .ok_or(ReferenceError::SingularMatrix("inverse view-projection"))?;
        let far = transform_point(&self.inverse_view_projection, DVec3::new(ndc.x, ndc.y, 1.0))
            .ok_or(ReferenceError::SingularMatrix("inverse view-projection"))?;
        Ray::new(near, far - near)
    }

    /// The world-space ray through the centre of pixel `(px, py)` (row 0 = top).
    pub fn pixel_ray(
        &self,
        px: u32,
        py: u32,
        width: u32,
        height: u32,
    ) -> Result<Ray, ReferenceError> {
        let (x, y) = pixel_centre(px, py);
        self.ray_through(x, y, width, height)
    }
}

/// A camera's view matrix, waiting for its projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LookAt {
    view: DMat4,
}

impl LookAt {
    /// With `Perspective_vk(fovy, aspect, near, far)` (S1.5–S1.6).
    pub fn perspective(
        self,
        fovy: f64,
        aspect: f64,
        near: f64,
        far: f64,
    ) -> Result<Camera, ReferenceError> {
        Camera::from_matrices(self.view, perspective_vk(fovy, aspect, near, far)?)
    }

    /// With `Ortho_vk(left, right, bottom, top, near, far)` (S1.4, S1.6).
    pub fn orthographic(
        self,
        (left, right): (f64, f64),
        (bottom, top): (f64, f64),
        near: f64,
        far: f64,
    ) -> Result<Camera, ReferenceError> {
        Camera::from_matrices(self.view, ortho_vk(left, right, bottom, top, near, far)?)
    }
}
