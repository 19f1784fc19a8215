//! Choosing the camera of a render: the scene's, the preset's, the options' overrides, or
//! automatic framing of the scene's bounds; and letterboxing a camera whose aspect ratio
//! differs from the output's.

use crate::options::CameraOptions;
use crate::render_scene::{RenderScene, SceneCamera};
use crate::{Error, Result};
use ash::vk;
use ashlight_passes::Camera;
use ashlight_scene::Projection;
use glam::{Mat4, Vec3};

/// The camera a render used, with what `--meta` reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolvedCamera {
    /// The matrices (ashlight's Vulkan convention).
    pub camera: Camera,
    /// Eye position (world).
    pub eye: Vec3,
    /// Vertical field of view in radians (perspective), or `None` (orthographic).
    pub fov_y: Option<f32>,
    /// Half height of the view volume (orthographic).
    pub half_height: Option<f32>,
    /// Near plane.
    pub near: f32,
    /// Far plane.
    pub far: f32,
    /// The part of the output the camera fills (letterboxing), in output pixels.
    pub viewport: vk::Rect2D,
}

impl ResolvedCamera {
    /// Pinhole intrinsics in pixels of the output: `(fx, fy, cx, cy)` (perspective only).
    pub fn intrinsics(&self) -> Option<[f32; 4]> {
        let fov = self.fov_y?;
        let v = &self.viewport;
        let f = v.extent.height as f32 * 0.5 / (fov * 0.5).tan();
        Some([
            f,
            f,
            v.offset.x as f32 + v.extent.width as f32 * 0.5,
            v.offset.y as f32 + v.extent.height as f32 * 0.5,
        ])
    }
}

/// The sub-rectangle of a `width`×`height` output with aspect ratio `aspect`, centred.
pub fn letterbox(width: u32, height: u32, aspect: f32) -> vk::Rect2D {
    let out_aspect = width as f32 / height as f32;
    let (w, h) = if aspect > out_aspect {
        (
            width,
            ((width as f32 / aspect).round() as u32).clamp(1, height),
        )
    } else {
        (
            ((height as f32 * aspect).round() as u32).clamp(1, width),
            height,
        )
    };
    vk::Rect2D {
        offset: vk::Offset2D {
            x: ((width - w) / 2) as i32,
            y: ((height - h) / 2) as i32,
        },
        extent: vk::Extent2D {
            width: w,
            height: h,
        },
    }
}

fn orbit(target: Vec3, up: Vec3, distance: f32, azimuth_deg: f32, elevation_deg: f32) -> Vec3 {
    // A frame with `up` as its vertical axis; azimuth 0 looks from +Z (for +Y up).
    let up = up.normalize();
    let reference = if up.dot(Vec3::Z).abs() > 0.9 {
        Vec3::NEG_Y
    } else {
        Vec3::Z
    };
    let forward = (reference - up * reference.dot(up)).normalize();
    let right = up.cross(forward);
    let (az, el) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
    let dir = (forward * az.cos() + right * az.sin()) * el.cos() + up * el.sin();
    target + dir * distance
}

/// Resolves the camera for a `width`×`height` output.
pub fn resolve(
    scene: &RenderScene,
    options: &CameraOptions,
    width: u32,
    height: u32,
) -> Result<ResolvedCamera> {
    let bounds = scene.bounds();
    let (centre, radius) = if bounds.is_empty() {
        (Vec3::ZERO, 1.0)
    } else {
        (bounds.center(), (bounds.size().length() * 0.5).max(1e-3))
    };
    if let Some(cam) = chosen_scene_camera(scene, options)? {
        if !options.orthographic && options.fov_deg.is_none() {
            return Ok(from_scene_camera(cam, width, height));
        }
    }
    let view = framed_view(scene, options, centre, radius)?;
    Ok(framed_camera(
        &view,
        (centre, radius),
        options.orthographic,
        width,
        height,
    ))
}

/// A camera of the scene file, chosen by index (or the first one when nothing else is
/// asked for); an error for an index the scene does not have.
fn chosen_scene_camera<'s>(
    scene: &'s RenderScene,
    options: &CameraOptions,
) -> Result<Option<&'s SceneCamera>> {
    let explicit_view = options.position.is_some()
        || options.target.is_some()
        || options.azimuth_deg.is_some()
        || options.elevation_deg.is_some();
    Ok(match options.index {
        Some(i) => Some(scene.cameras.get(i).ok_or_else(|| {
            Error::InvalidOption(format!(
                "--camera-index {i}: the scene has {} camera(s)",
                scene.cameras.len()
            ))
        })?),
        None if !explicit_view && scene.preset.camera.is_none() => scene.cameras.first(),
        None => None,
    })
}

/// The whole `width`×`height` output, or the centred part of it with aspect ratio `aspect`
/// where that differs from the output's (letterboxing).
fn viewport_for_aspect(aspect: f32, width: u32, height: u32) -> vk::Rect2D {
    let aspect_out = width as f32 / height as f32;
    if (aspect - aspect_out).abs() > 1e-3 {
        letterbox(width, height, aspect)
    } else {
        vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent: vk::Extent2D { width, height },
        }
    }
}

/// The scene file's camera `cam` as it is (its own projection, letterboxed to its aspect
/// ratio) for a `width`×`height` output.
fn from_scene_camera(cam: &SceneCamera, width: u32, height: u32) -> ResolvedCamera {
    let aspect_out = width as f32 / height as f32;
    let view = cam.world.inverse();
    let eye = cam.world.transform_point3(Vec3::ZERO);
    match cam.projection {
        Projection::Perspective {
            yfov,
            znear,
            zfar,
            aspect_ratio,
        } => {
            let aspect = aspect_ratio.unwrap_or(aspect_out);
            let far = zfar.unwrap_or(znear * 1e6).max(znear * 1.001);
            ResolvedCamera {
                camera: Camera {
                    view_from_world: view,
                    clip_from_view: ashlight_shaders::convention::perspective(
                        yfov, aspect, znear, far,
                    ),
                },
                eye,
                fov_y: Some(yfov),
                half_height: None,
                near: znear,
                far,
                viewport: viewport_for_aspect(aspect, width, height),
            }
        }
        Projection::Orthographic {
            xmag,
            ymag,
            znear,
            zfar,
        } => ResolvedCamera {
            camera: Camera {
                view_from_world: view,
                clip_from_view: ashlight_shaders::convention::orthographic(
                    -xmag, xmag, -ymag, ymag, znear, zfar,
                ),
            },
            eye,
            fov_y: None,
            half_height: Some(ymag),
            near: znear,
            far: zfar,
            viewport: viewport_for_aspect(xmag / ymag, width, height),
        },
    }
}

/// Where a camera not taken from the scene file looks from and at.
struct FramedView {
    eye: Vec3,
    target: Vec3,
    /// Not parallel to the view direction.
    up: Vec3,
    /// Vertical field of view in radians (for a perspective camera).
    fov: f32,
}

/// The view of the options' overrides, else the scene's preset, else automatic framing of
/// the bounds (`centre`, `radius`); an error when the eye ends up at the target.
fn framed_view(
    scene: &RenderScene,
    options: &CameraOptions,
    centre: Vec3,
    radius: f32,
) -> Result<FramedView> {
    let up = options.up.map_or(Vec3::Y, |u| u.0);
    let preset = scene.preset.camera;
    let fov = options
        .fov_deg
        .or(preset.map(|p| p.fov_deg))
        .unwrap_or(40.0)
        .to_radians();
    let target = options
        .target
        .or(preset.map(|p| p.target))
        .unwrap_or(centre);
    let up = if options.up.is_some() {
        up
    } else {
        preset.map_or(up, |p| p.up)
    };
    let framing_distance = radius / (fov * 0.5).sin() * 1.05;
    // An explicit (or preset) eye is used as is, unless an orbit angle is asked for; with
    // neither, the camera orbits the target at the distance that frames the bounds.
    let base_eye = options.position.or(preset.map(|p| p.eye));
    let orbit_requested = options.azimuth_deg.is_some() || options.elevation_deg.is_some();
    let eye = match base_eye {
        Some(e) if !orbit_requested => e,
        _ => orbit(
            target,
            up,
            base_eye.map_or(framing_distance, |b| (b - target).length().max(1e-3)),
            options.azimuth_deg.unwrap_or(30.0),
            options.elevation_deg.unwrap_or(20.0),
        ),
    };
    if (eye - target).length() < 1e-6 {
        return Err(Error::InvalidOption(
            "the camera position equals its target".into(),
        ));
    }
    let forward = (target - eye).normalize();
    let up = if forward.cross(up).length() < 1e-4 {
        if up.dot(Vec3::Z).abs() < 0.9 {
            Vec3::Z
        } else {
            Vec3::X
        }
    } else {
        up
    };
    Ok(FramedView {
        eye,
        target,
        up,
        fov,
    })
}

/// The perspective (or, with `orthographic`, orthographic) camera of `view` for a
/// `width`×`height` output, its near and far planes around the bounds `(centre, radius)`.
fn framed_camera(
    view: &FramedView,
    (centre, radius): (Vec3, f32),
    orthographic: bool,
    width: u32,
    height: u32,
) -> ResolvedCamera {
    let FramedView {
        eye,
        target,
        up,
        fov,
    } = *view;
    let aspect_out = width as f32 / height as f32;
    let full = vk::Rect2D {
        offset: vk::Offset2D::default(),
        extent: vk::Extent2D { width, height },
    };
    let view = ashlight_shaders::convention::look_at(eye, target, up);
    let distance = (eye - centre).length();
    let near = (distance - radius * 1.5).max(distance * 1e-3).max(1e-3);
    let far = (distance + radius * 1.5).max(near * 2.0);
    if orthographic {
        let half = radius * 1.05;
        let (hw, hh) = if aspect_out >= 1.0 {
            (half * aspect_out, half)
        } else {
            (half, half / aspect_out)
        };
        return ResolvedCamera {
            camera: Camera {
                view_from_world: view,
                clip_from_view: ashlight_shaders::convention::orthographic(
                    -hw, hw, -hh, hh, near, far,
                ),
            },
            eye,
            fov_y: None,
            half_height: Some(hh),
            near,
            far,
            viewport: full,
        };
    }
    ResolvedCamera {
        camera: Camera {
            view_from_world: view,
            clip_from_view: ashlight_shaders::convention::perspective(fov, aspect_out, near, far),
        },
        eye,
        fov_y: Some(fov),
        half_height: None,
        near,
        far,
        viewport: full,
    }
}

/// `world_from_camera` of a resolved camera.
pub fn world_from_camera(c: &ResolvedCamera) -> Mat4 {
    c.camera.view_from_world.inverse()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn letterbox_keeps_the_aspect_ratio_centred() {
        let r = letterbox(200, 100, 1.0);
        assert_eq!(
            (r.offset.x, r.offset.y, r.extent.width, r.extent.height),
            (50, 0, 100, 100)
        );
        let r = letterbox(100, 200, 2.0);
        assert_eq!(
            (r.offset.x, r.offset.y, r.extent.width, r.extent.height),
            (0, 75, 100, 50)
        );
    }

    #[test]
    fn orbit_elevation_raises_the_eye_along_up() {
        let e = orbit(Vec3::ZERO, Vec3::Y, 10.0, 0.0, 90.0);
        assert!((e - Vec3::new(0.0, 10.0, 0.0)).length() < 1e-4);
        let e = orbit(Vec3::ZERO, Vec3::Y, 10.0, 0.0, 0.0);
        assert!((e - Vec3::new(0.0, 0.0, 10.0)).length() < 1e-4);
    }
}
