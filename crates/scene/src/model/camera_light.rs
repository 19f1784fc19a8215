//! Cameras and punctual lights (placed in the world by the nodes that reference them).

use glam::{Mat4, Vec3, Vec4};

/// A camera's projection (glTF `camera`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Perspective projection.
    Perspective {
        /// Vertical field of view in radians.
        yfov: f32,
        /// Near plane distance.
        znear: f32,
        /// Far plane distance; `None` for an infinite far plane.
        zfar: Option<f32>,
        /// Width / height; `None` means "use the viewport's".
        aspect_ratio: Option<f32>,
    },
    /// Orthographic projection.
    Orthographic {
        /// Half width of the view volume.
        xmag: f32,
        /// Half height of the view volume.
        ymag: f32,
        /// Near plane distance.
        znear: f32,
        /// Far plane distance.
        zfar: f32,
    },
}

/// A camera. It looks down its node's local −Z with +Y up.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// The name in the file, if any.
    pub name: Option<String>,
    /// The projection parameters.
    pub projection: Projection,
}

impl Camera {
    /// The glTF projection matrix (OpenGL conventions: depth −1..1, no Y flip) for the given
    /// viewport aspect ratio (used when the camera does not fix one). The renderer applies
    /// ashlight's clip-space convention on top.
    pub fn gl_projection(&self, viewport_aspect: f32) -> Mat4 {
        match self.projection {
            Projection::Perspective {
                yfov,
                znear,
                zfar,
                aspect_ratio,
            } => {
                let a = aspect_ratio.unwrap_or(viewport_aspect);
                let t = 1.0 / (0.5 * yfov).tan();
                let (z2, w2) = match zfar {
                    Some(f) => ((f + znear) / (znear - f), 2.0 * f * znear / (znear - f)),
                    None => (-1.0, -2.0 * znear),
                };
                Mat4::from_cols(
                    Vec4::new(t / a, 0.0, 0.0, 0.0),
                    Vec4::new(0.0, t, 0.0, 0.0),
                    Vec4::new(0.0, 0.0, z2, -1.0),
                    Vec4::new(0.0, 0.0, w2, 0.0),
                )
            }
            Projection::Orthographic {
                xmag,
                ymag,
                znear,
                zfar,
            } => Mat4::from_cols(
                Vec4::new(1.0 / xmag, 0.0, 0.0, 0.0),
                Vec4::new(0.0, 1.0 / ymag, 0.0, 0.0),
                Vec4::new(0.0, 0.0, 2.0 / (znear - zfar), 0.0),
                Vec4::new(0.0, 0.0, (zfar + znear) / (znear - zfar), 1.0),
            ),
        }
    }
}

/// The kind of a `KHR_lights_punctual` light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Shines along its node's local −Z; intensity in lux.
    Directional,
    /// Shines in all directions from its node's position; intensity in candela.
    Point,
    /// A cone along the node's local −Z; intensity in candela.
    Spot {
        /// Angle from the axis where falloff begins (radians, default 0).
        inner_cone_angle: f32,
        /// Angle from the axis where light ends (radians, default π/4).
        outer_cone_angle: f32,
    },
}

/// A punctual light.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// The name in the file, if any.
    pub name: Option<String>,
    /// What kind of light.
    pub kind: LightKind,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Intensity in glTF units (lux for directional, candela otherwise).
    pub intensity: f32,
    /// Distance cut-off; `None` for infinite.
    pub range: Option<f32>,
}
