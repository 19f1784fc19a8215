//! Lights as the course defines them (S3.5, S3.8), in world space, their conversion to the
//! view-space GPU form, and the light matrices of shadow maps (S2.2) and planar shadows
//! (S2.1).

use super::gpu_types::GpuLight;
use ashlight_scene::Aabb;
use ashlight_shaders::convention;
use glam::{Mat4, Vec3, Vec4};

/// The kind of a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// At infinity, shining along `direction` (the travel direction).
    Directional {
        /// Travel direction (world space).
        direction: Vec3,
    },
    /// Positional, in all directions.
    Point {
        /// World position.
        position: Vec3,
    },
    /// Positional, in a cone.
    Spot {
        /// World position.
        position: Vec3,
        /// Unit axis (the direction the cone points).
        axis: Vec3,
        /// Cut-off angle θ_c in radians.
        cutoff: f32,
        /// Spot exponent c.
        exponent: f32,
    },
}

/// A light with the course's parameters (S3.8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightDesc {
    /// Kind and geometry.
    pub kind: LightKind,
    /// Ambient intensity `I_a^{in,i}`.
    pub ambient: Vec3,
    /// Diffuse intensity `I_d^{in,i}`.
    pub diffuse: Vec3,
    /// Specular intensity `I_s^{in,i}`.
    pub specular: Vec3,
    /// Distance attenuation `(k_c, k_l, k_q)`; `None` for no attenuation.
    pub attenuation: Option<Vec3>,
    /// Casts shadows (shadow maps and planar shadows).
    pub casts_shadows: bool,
}

impl LightDesc {
    /// A white light of the given kind: diffuse = specular = `color`, no ambient, no
    /// attenuation, no shadows.
    pub fn new(kind: LightKind, color: Vec3) -> Self {
        Self {
            kind,
            ambient: Vec3::ZERO,
            diffuse: color,
            specular: color,
            attenuation: None,
            casts_shadows: false,
        }
    }

    /// The world position of a positional light.
    pub fn position(&self) -> Option<Vec3> {
        match self.kind {
            LightKind::Directional { .. } => None,
            LightKind::Point { position } | LightKind::Spot { position, .. } => Some(position),
        }
    }

    /// The homogeneous light vector of S2.1: `⟨L_pos, 1⟩`, or `⟨ℓ, 0⟩` toward the light.
    pub fn homogeneous(&self) -> Vec4 {
        match self.kind {
            LightKind::Directional { direction } => (-direction.normalize()).extend(0.0),
            LightKind::Point { position } | LightKind::Spot { position, .. } => {
                position.extend(1.0)
            }
        }
    }

    /// The GPU form in view space (shadow fields filled in by the shadow setup).
    pub(crate) fn to_gpu(self, view_from_world: &Mat4) -> GpuLight {
        let mut g = GpuLight {
            position: [0.0; 3],
            kind: 0.0,
            direction: [0.0, 0.0, -1.0],
            cos_cutoff: -1.0,
            ambient: self.ambient.to_array(),
            spot_exponent: 0.0,
            diffuse: self.diffuse.to_array(),
            attenuated: 0.0,
            specular: self.specular.to_array(),
            spotlight: 0.0,
            attenuation: [1.0, 0.0, 0.0],
            shadow_kind: 0.0,
            shadow_layer: 0.0,
            shadow_near: 0.0,
            shadow_far: 0.0,
            shadow_texel: 0.0,
            shadow_from_view: Mat4::IDENTITY.to_cols_array_2d(),
        };
        if let Some(k) = self.attenuation {
            g.attenuation = k.to_array();
            g.attenuated = 1.0;
        }
        match self.kind {
            LightKind::Directional { direction } => {
                g.direction = view_from_world
                    .transform_vector3(direction)
                    .normalize_or_zero()
                    .to_array();
            }
            LightKind::Point { position } => {
                g.position = view_from_world.transform_point3(position).to_array();
                g.kind = 1.0;
            }
            LightKind::Spot {
                position,
                axis,
                cutoff,
                exponent,
            } => {
                g.position = view_from_world.transform_point3(position).to_array();
                g.kind = 2.0;
                g.direction = view_from_world
                    .transform_vector3(axis)
                    .normalize_or_zero()
                    .to_array();
                g.cos_cutoff = cutoff.cos();
                g.spot_exponent = exponent;
                g.spotlight = 1.0;
            }
        }
        g
    }
}

/// A light's shadow-map camera: `clip_from_world` and the world size of one texel (absolute
/// for orthographic maps, per unit distance for perspective ones).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowCamera {
    /// `LVP = P_light · V_light`.
    pub clip_from_world: Mat4,
    /// World size of a texel (directional) or per unit distance (spot, point).
    pub texel: f32,
    /// Near plane (point lights' cube lookups).
    pub near: f32,
    /// Far plane.
    pub far: f32,
}

fn any_up(dir: Vec3) -> Vec3 {
    if dir.normalize().dot(Vec3::Y).abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    }
}

/// The corners of a box.
fn corners(b: &Aabb) -> [Vec3; 8] {
    std::array::from_fn(|i| {
        Vec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        )
    })
}

/// The directional light's orthographic shadow camera fitted to the scene's bounds (S2.2).
pub fn directional_shadow(direction: Vec3, bounds: &Aabb, map_size: u32) -> ShadowCamera {
    let dir = direction.normalize();
    let centre = bounds.center();
    let radius = (bounds.size().length() * 0.5).max(1e-3);
    let view = convention::look_at(centre - dir * (2.0 * radius), centre, any_up(dir));
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for c in corners(bounds) {
        let p = view.transform_point3(c);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    // A small margin keeps receivers on the box's edges inside the map.
    let margin = (hi - lo).max_element() * 0.01 + 1e-3;
    let (x0, x1, y0, y1) = (lo.x - margin, hi.x + margin, lo.y - margin, hi.y + margin);
    let (near, far) = ((-hi.z - margin).max(0.0), -lo.z + margin);
    let projection = convention::orthographic(x0, x1, y0, y1, near, far);
    ShadowCamera {
        clip_from_world: projection * view,
        texel: (x1 - x0).max(y1 - y0) / map_size as f32,
        near,
        far,
    }
}

/// The distance from `p` to the farthest corner of the scene (a light's effective range).
fn reach(p: Vec3, bounds: &Aabb) -> f32 {
    corners(bounds)
        .iter()
        .map(|c| c.distance(p))
        .fold(0.0, f32::max)
        .max(1e-2)
}

/// The spot light's perspective shadow camera (S2.2).
pub fn spot_shadow(
    position: Vec3,
    axis: Vec3,
    cutoff: f32,
    bounds: &Aabb,
    map_size: u32,
) -> ShadowCamera {
    let far = reach(position, bounds) * 1.01;
    let near = (far * 1e-3).max(1e-3);
    // Two texels' angle of margin around the cone.
    let fov = (2.0 * cutoff + 4.0 / map_size as f32).min(179f32.to_radians());
    let view = convention::look_at(position, position + axis, any_up(axis));
    ShadowCamera {
        clip_from_world: convention::perspective(fov, 1.0, near, far) * view,
        texel: 2.0 * (fov * 0.5).tan() / map_size as f32,
        near,
        far,
    }
}

/// The six cube faces' cameras of a point light (S2.2 table: `perspective_rh(90°)` without
/// the y flip), and the cube's near/far.
pub fn point_shadow(position: Vec3, bounds: &Aabb, map_size: u32) -> ([Mat4; 6], ShadowCamera) {
    let far = reach(position, bounds) * 1.01;
    let near = (far * 1e-3).max(1e-3);
    let faces = convention::cube_face_views(position, near, far);
    (
        faces,
        ShadowCamera {
            clip_from_world: faces[0],
            texel: 2.0 / map_size as f32,
            near,
            far,
        },
    )
}

/// The planar shadow matrix `S = (π·L)·I − L·π` (S2.1) for plane `π = (a, b, c, d)` and the
/// light's homogeneous vector; the plane's sign is chosen so the light is on its positive
/// side. `None` when the light is on (or parallel to) the plane.
pub fn planar_shadow_matrix(plane: Vec4, light: Vec4) -> Option<Mat4> {
    let mut pi = plane;
    let mut dot = pi.dot(light);
    if dot.abs() < 1e-6 {
        return None;
    }
    if dot < 0.0 {
        pi = -pi;
        dot = -dot;
    }
    // Column j of L·π is L·π_j.
    let outer = Mat4::from_cols(light * pi.x, light * pi.y, light * pi.z, light * pi.w);
    Some(Mat4::from_diagonal(Vec4::splat(dot)) - outer)
}

/// Whether a caster with world bounds `bounds` may be drawn through the planar shadow matrix
/// of `plane` and `light` (S2.1 rules 2 and 3: entirely between the plane and the light).
pub fn planar_shadow_allowed(plane: Vec4, light: Vec4, bounds: &Aabb) -> bool {
    let mut pi = plane;
    let mut dot = pi.dot(light);
    if dot.abs() < 1e-6 {
        return false;
    }
    if dot < 0.0 {
        pi = -pi;
        dot = -dot;
    }
    corners(bounds).iter().all(|c| {
        let x = pi.dot(c.extend(1.0));
        // Directional lights (w = 0) are "infinitely far": only the receiver side matters.
        x >= -1e-4 && (light.w == 0.0 || x < dot)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project(s: Mat4, p: Vec3) -> Vec3 {
        let h = s * p.extend(1.0);
        h.truncate() / h.w
    }

    #[test]
    fn planar_matrices_match_the_spec_worked_examples() {
        // Book exercise II.32: light (0,10,0), plane y = 1.
        let s = planar_shadow_matrix(
            Vec4::new(0.0, 1.0, 0.0, -1.0),
            Vec4::new(0.0, 10.0, 0.0, 1.0),
        )
        .unwrap();
        let rows = [
            [9.0, 0.0, 0.0, 0.0],
            [0.0, -1.0, 0.0, 10.0],
            [0.0, 0.0, 9.0, 0.0],
            [0.0, -1.0, 0.0, 10.0],
        ];
        for (r, row) in rows.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                assert!((s.row(r)[c] - v).abs() < 1e-5);
            }
        }
        assert!(project(s, Vec3::new(1.0, 7.0, 2.0)).abs_diff_eq(Vec3::new(3.0, 1.0, 6.0), 1e-5));
        assert!(
            project(s, Vec3::new(-2.0, 4.0, -4.0)).abs_diff_eq(Vec3::new(-3.0, 1.0, -6.0), 1e-5)
        );
        // General point light (2,6,1), plane x + y + z − 1 = 0.
        let s = planar_shadow_matrix(
            Vec4::new(1.0, 1.0, 1.0, -1.0),
            Vec4::new(2.0, 6.0, 1.0, 1.0),
        )
        .unwrap();
        let p = project(s, Vec3::new(1.0, 2.0, 0.5));
        assert!(
            p.abs_diff_eq(Vec3::new(0.545455, 0.181818, 0.272727), 1e-5),
            "{p}"
        );
        // Directional ℓ = (0.6, 0.8, 0) onto y = 0 (light travels along −ℓ).
        let light = LightDesc::new(
            LightKind::Directional {
                direction: Vec3::new(-0.6, -0.8, 0.0),
            },
            Vec3::ONE,
        );
        let s = planar_shadow_matrix(Vec4::new(0.0, 1.0, 0.0, 0.0), light.homogeneous()).unwrap();
        assert!(project(s, Vec3::new(1.0, 2.0, 3.0)).abs_diff_eq(Vec3::new(-0.5, 0.0, 3.0), 1e-5));
        // A light on the plane is degenerate.
        assert!(
            planar_shadow_matrix(Vec4::new(0.0, 1.0, 0.0, 0.0), Vec4::new(1.0, 0.0, 0.0, 1.0))
                .is_none()
        );
    }

    #[test]
    fn casters_above_the_light_or_behind_the_plane_are_rejected() {
        let plane = Vec4::new(1.0, 1.0, 1.0, -1.0);
        let light = Vec4::new(2.0, 6.0, 1.0, 1.0);
        let between = Aabb {
            min: Vec3::new(0.9, 1.9, 0.4),
            max: Vec3::new(1.1, 2.1, 0.6),
        };
        assert!(planar_shadow_allowed(plane, light, &between));
        let above = Aabb {
            min: Vec3::new(1.9, 7.9, 0.9),
            max: Vec3::new(2.1, 8.1, 1.1),
        };
        assert!(!planar_shadow_allowed(plane, light, &above));
    }

    #[test]
    fn the_directional_shadow_camera_covers_the_scene() {
        let bounds = Aabb {
            min: Vec3::new(-4.0, 0.0, -4.0),
            max: Vec3::new(4.0, 1.0, 4.0),
        };
        let cam = directional_shadow(Vec3::new(0.0, -1.0, 0.0), &bounds, 1024);
        for c in corners(&bounds) {
            let q = cam.clip_from_world.project_point3(c);
            assert!(
                q.x.abs() <= 1.0 && q.y.abs() <= 1.0 && (0.0..=1.0).contains(&q.z),
                "{c} -> {q}"
            );
        }
        // The floor is farther from the light than the occluder top.
        let floor = cam.clip_from_world.project_point3(Vec3::ZERO).z;
        let top = cam.clip_from_world.project_point3(Vec3::Y).z;
        assert!(floor > top);
    }
}
