//! A tiny analytic test scene (camera, spheres, planes, materials, lights, ambient) and its
//! exact per-pixel evaluation, including analytic shadows.

use glam::DVec3;

use crate::camera::{Camera, ProjectionKind};
use crate::error::ReferenceError;
use crate::geometry::{Hit, Plane, Ray, Sphere};
use crate::lights::{Light, LightKind};
use crate::material::Material;
use crate::surface::{Globals, Shaded, SurfacePoint, Viewer};

/// Self-intersection offset for shadow rays (world units).
pub const SHADOW_EPS: f64 = 1e-9;

/// An analytic primitive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere(Sphere),
    /// An infinite plane.
    Plane(Plane),
}

impl Shape {
    /// Nearest ray intersection beyond `t_min`.
    pub fn intersect(&self, ray: &Ray, t_min: f64) -> Option<Hit> {
        match self {
            Shape::Sphere(s) => s.intersect(ray, t_min),
            Shape::Plane(p) => p.intersect(ray, t_min),
        }
    }
}

/// A primitive with its material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Object {
    /// Geometry.
    pub shape: Shape,
    /// Material (selects the lighting model).
    pub material: Material,
    /// Back-face culling (`VK_CULL_MODE_BACK_BIT`): back-facing hits are skipped, as the
    /// rasteriser would skip them.
    pub cull_back_faces: bool,
}

impl Object {
    /// A sphere object (no culling).
    pub fn sphere(centre: DVec3, radius: f64, material: Material) -> Result<Self, ReferenceError> {
        Ok(Self {
            shape: Shape::Sphere(Sphere::new(centre, radius)?),
            material,
            cull_back_faces: false,
        })
    }

    /// A plane object through `point` with front normal `normal` (no culling).
    pub fn plane(normal: DVec3, point: DVec3, material: Material) -> Result<Self, ReferenceError> {
        Ok(Self {
            shape: Shape::Plane(Plane::new(normal, point)?),
            material,
            cull_back_faces: false,
        })
    }
}

/// What the ray through a pixel sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelSample {
    /// Index into [`AnalyticScene::objects`].
    pub object: usize,
    /// The intersection.
    pub hit: Hit,
    /// Framebuffer depth of the hit (`z_ndc` of `P_vk`, 0 near … 1 far).
    pub depth: f64,
}

/// Classification of a pixel for test masks (see [`AnalyticScene::silhouette`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Silhouette {
    /// Every sample within the neighbourhood sees the same object with the same facing and the
    /// same per-light lit/shadowed/in-cone state: safe to compare.
    Interior,
    /// An object boundary, a facing change, a shadow edge, a spot cut-off edge or a terminator
    /// (`ℓ·n = 0`) lies within the neighbourhood: exclude.
    Edge,
    /// Nothing but background in the neighbourhood.
    Background,
}

/// An analytic scene. Lighting is evaluated in world space (equivalent to view space under the
/// rigid view matrix, S0).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticScene {
    /// Camera (view + Vulkan projection).
    pub camera: Camera,
    /// Objects.
    pub objects: Vec<Object>,
    /// Lights (positions/directions in world space).
    pub lights: Vec<Light>,
    /// Global switches and `I_a^{in,global}`.
    pub globals: Globals,
    /// Where the viewer is: by default as the projection has it (see [`ViewerChoice`]).
    pub viewer: ViewerChoice,
}

/// Where lighting puts the viewer (docs/equations.md S3.1, S3.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ViewerChoice {
    /// At the eye under a perspective projection, at infinity along the camera's `+z` axis
    /// under an orthographic one (parallel rays: the same `v` at every point).
    #[default]
    Projection,
    /// Always at the eye (the course's local viewer).
    Local,
    /// Always at infinity along the camera's `+z` axis (the course's non-local viewer).
    Infinite,
}

impl AnalyticScene {
    /// A scene with default globals (S3.8) and the viewer the projection implies.
    pub fn new(camera: Camera, objects: Vec<Object>, lights: Vec<Light>, ambient: DVec3) -> Self {
        Self {
            camera,
            objects,
            lights,
            globals: Globals {
                global_ambient: ambient,
                ..Globals::default()
            },
            viewer: ViewerChoice::Projection,
        }
    }

    /// The viewer for lighting.
    pub fn viewer(&self) -> Viewer {
        let local = match self.viewer {
            ViewerChoice::Projection => !self.is_orthographic(),
            ViewerChoice::Local => true,
            ViewerChoice::Infinite => false,
        };
        if local {
            Viewer::Local {
                eye: self.camera.eye(),
            }
        } else {
            Viewer::Infinite {
                toward_viewer: self.camera.toward_viewer(),
            }
        }
    }

    /// Nearest visible (non-culled) hit along `ray`.
    pub fn trace(&self, ray: &Ray) -> Option<(usize, Hit)> {
        let mut best: Option<(usize, Hit)> = None;
        for (i, obj) in self.objects.iter().enumerate() {
            let mut t_min = 0.0;
            // A culled back face is transparent: look for a later front-facing hit.
            let hit = loop {
                match obj.shape.intersect(ray, t_min) {
                    Some(h) if obj.cull_back_faces && !h.front_facing => t_min = h.distance,
                    other => break other,
                }
            };
            if let Some(h) = hit {
                if best.is_none_or(|(_, b)| h.distance < b.distance) {
                    best = Some((i, h));
                }
            }
        }
        best
    }

    /// What the continuous framebuffer position `(x_f, y_f)` sees, clipped to the depth range.
    pub fn sample_at(&self, x_f: f64, y_f: f64, width: u32, height: u32) -> Option<PixelSample> {
        let ray = self.camera.ray_through(x_f, y_f, width, height).ok()?;
        let (object, hit) = self.trace(&ray)?;
        let fb = self.camera.world_to_framebuffer(hit.point, width, height)?;
        (0.0..=1.0).contains(&fb.z).then_some(PixelSample {
            object,
            hit,
            depth: fb.z,
        })
    }

    /// What the centre of pixel `(x, y)` (row 0 = top) sees.
    pub fn trace_pixel(&self, x: u32, y: u32, width: u32, height: u32) -> Option<PixelSample> {
        self.sample_at(f64::from(x) + 0.5, f64::from(y) + 0.5, width, height)
    }

    /// Analytic visibility `V_i ∈ {0,1}` of light `light` at `p` (1 for lights that do not cast
    /// shadows); every object is an occluder.
    pub fn visibility(&self, light: usize, p: DVec3) -> f64 {
        let Some(l) = self.lights.get(light) else {
            return 1.0;
        };
        if !l.casts_shadows {
            return 1.0;
        }
        let (ray, max_t) = match l.kind {
            LightKind::Positional { position } => match Ray::new(p, position - p) {
                Ok(r) => (r, (position - p).length()),
                Err(_) => return 1.0,
            },
            LightKind::Directional { direction } => match Ray::new(p, -direction) {
                Ok(r) => (r, f64::INFINITY),
                Err(_) => return 1.0,
            },
        };
        let blocked = self.objects.iter().any(|o| {
            o.shape
                .intersect(&ray, SHADOW_EPS)
                .is_some_and(|h| h.distance < max_t - SHADOW_EPS)
        });
        if blocked {
            0.0
        } else {
            1.0
        }
    }

    /// Shades a known surface point of object `object` (e.g. the position/normal a GPU test
    /// reconstructed from its attachments). `None` for an unknown object index.
    pub fn shade_point(&self, object: usize, point: &SurfacePoint) -> Option<Shaded> {
        let obj = self.objects.get(object)?;
        let viewer = self.viewer();
        Some(
            obj.material
                .shade(point, &viewer, &self.lights, &self.globals, |i| {
                    self.visibility(i, point.position)
                }),
        )
    }

    /// Full shading result for pixel `(x, y)`; `None` for background.
    pub fn shade_pixel_split(&self, x: u32, y: u32, width: u32, height: u32) -> Option<Shaded> {
        let s = self.trace_pixel(x, y, width, height)?;
        let point = SurfacePoint {
            position: s.hit.point,
            normal: s.hit.normal,
            front_facing: s.hit.front_facing,
        };
        self.shade_point(s.object, &point)
    }

    /// Linear HDR radiance of pixel `(x, y)` (row 0 = top, sampled at the pixel centre);
    /// `None` for background.
    pub fn shade_pixel(&self, x: u32, y: u32, width: u32, height: u32) -> Option<DVec3> {
        self.shade_pixel_split(x, y, width, height)
            .map(|s| s.total())
    }

    /// [`AnalyticScene::shade_pixel`] as an array.
    pub fn shade_pixel_rgb(&self, x: u32, y: u32, width: u32, height: u32) -> Option<[f64; 3]> {
        self.shade_pixel(x, y, width, height).map(|c| c.to_array())
    }

    /// Discontinuity key of one sample: object, facing and per-light state.
    fn key_at(
        &self,
        x_f: f64,
        y_f: f64,
        width: u32,
        height: u32,
    ) -> Option<(usize, bool, Vec<u8>)> {
        let s = self.sample_at(x_f, y_f, width, height)?;
        let n = if s.hit.front_facing || !self.globals.two_sided {
            s.hit.normal
        } else {
            -s.hit.normal
        };
        let p = s.hit.point;
        let states = self
            .lights
            .iter()
            .enumerate()
            .map(|(i, l)| match l.sample(p) {
                None => 0,
                Some(ls) => {
                    let facing = u8::from(ls.l.dot(n) > 0.0);
                    let lit = u8::from(self.visibility(i, p) > 0.0);
                    let cone = u8::from(ls.spot > 0.0);
                    1 | facing << 1 | lit << 2 | cone << 3
                }
            })
            .collect();
        Some((s.object, s.hit.front_facing, states))
    }

    /// Classifies pixel `(x, y)` by sampling a grid of step ½ pixel over the square of
    /// half-width `k + ½` pixels around its centre (`k = 0`: the pixel's own area). Any
    /// difference in object, facing, or per-light terminator/shadow/spot-cone state makes it
    /// an [`Silhouette::Edge`]. Discontinuities thinner than ½ pixel can be missed.
    pub fn silhouette(&self, x: u32, y: u32, width: u32, height: u32, k: u32) -> Silhouette {
        let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
        let steps = 2 * i64::from(k) + 1;
        let mut first: Option<Option<(usize, bool, Vec<u8>)>> = None;
        for j in -steps..=steps {
            for i in -steps..=steps {
                let key = self.key_at(cx + 0.5 * i as f64, cy + 0.5 * j as f64, width, height);
                match &first {
                    None => first = Some(key),
                    Some(f) if *f != key => return Silhouette::Edge,
                    Some(_) => {}
                }
            }
        }
        match first {
            Some(Some(_)) => Silhouette::Interior,
            _ => Silhouette::Background,
        }
    }

    /// Whether the scene's camera is orthographic.
    pub fn is_orthographic(&self) -> bool {
        self.camera.kind() == ProjectionKind::Orthographic
    }
}
