//! Exact ray intersection with the analytic primitives of the test scenes: a sphere and an
//! infinite plane.

use glam::{DVec3, DVec4};

use crate::error::ReferenceError;
use crate::transform::unit;

/// A ray `origin + t·direction`, `t ≥ 0`, with a unit `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Start point.
    pub origin: DVec3,
    /// Unit direction.
    pub direction: DVec3,
}

impl Ray {
    /// A ray from `origin` along `direction` (normalised here; zero is an error).
    pub fn new(origin: DVec3, direction: DVec3) -> Result<Self, ReferenceError> {
        Ok(Self {
            origin,
            direction: unit(direction, "ray direction")?,
        })
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.direction * t
    }
}

/// A ray–surface intersection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// The hit point.
    pub point: DVec3,
    /// Ray parameter of the hit (distance from the ray origin, the direction being unit).
    pub distance: f64,
    /// Unit geometric normal on the primitive's *front* side (outward for a sphere, the
    /// plane's own normal for a plane), regardless of which side the ray came from.
    pub normal: DVec3,
    /// `true` when the ray arrives from the front side (`normal · direction < 0`): the
    /// analogue of WGSL `@builtin(front_facing)`.
    pub front_facing: bool,
}

/// A sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub centre: DVec3,
    /// Radius (> 0).
    pub radius: f64,
}

impl Sphere {
    /// A sphere; the radius must be finite and > 0.
    pub fn new(centre: DVec3, radius: f64) -> Result<Self, ReferenceError> {
        if radius <= 0.0 || !radius.is_finite() || !centre.is_finite() {
            return Err(ReferenceError::InvalidGeometry(
                "sphere radius must be finite and > 0",
            ));
        }
        Ok(Self { centre, radius })
    }

    /// The unit sphere at the origin.
    pub fn unit() -> Self {
        Self {
            centre: DVec3::ZERO,
            radius: 1.0,
        }
    }

    /// The nearest intersection with parameter `t > t_min`, if any.
    pub fn intersect(&self, ray: &Ray, t_min: f64) -> Option<Hit> {
        let oc = ray.origin - self.centre;
        let b = oc.dot(ray.direction);
        let c = oc.length_squared() - self.radius * self.radius;
        let disc = b * b - c;
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        // Numerically stable pair of roots of t² + 2bt + c = 0.
        let q = if b > 0.0 { -b - sq } else { -b + sq };
        let (mut t0, mut t1) = if q == 0.0 { (-b, -b) } else { (q, c / q) };
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        let t = if t0 > t_min {
            t0
        } else if t1 > t_min {
            t1
        } else {
            return None;
        };
        let point = ray.at(t);
        let normal = (point - self.centre) / self.radius;
        Some(Hit {
            point,
            distance: t,
            normal,
            front_facing: normal.dot(ray.direction) < 0.0,
        })
    }
}

/// An infinite plane `n·x + d = 0` with unit normal `n` (its front side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit normal (front side).
    pub normal: DVec3,
    /// `d` in `n·x + d = 0`.
    pub offset: f64,
}

impl Plane {
    /// The plane through `point` with front-side normal `normal` (normalised here).
    pub fn new(normal: DVec3, point: DVec3) -> Result<Self, ReferenceError> {
        let n = unit(normal, "plane normal")?;
        Ok(Self {
            normal: n,
            offset: -n.dot(point),
        })
    }

    /// The plane `a·x + b·y + c·z + d = 0` from the row vector `(a, b, c, d)` (scaled so the
    /// normal is unit).
    pub fn from_coefficients(pi: DVec4) -> Result<Self, ReferenceError> {
        let len = pi.truncate().length();
        if len <= 1e-300 || !len.is_finite() || !pi.w.is_finite() {
            return Err(ReferenceError::ZeroVector("plane normal"));
        }
        Ok(Self {
            normal: pi.truncate() / len,
            offset: pi.w / len,
        })
    }

    /// The plane as the row 4-vector `π = (n, d)` used by the shadow matrix (S2.1).
    pub fn coefficients(&self) -> DVec4 {
        self.normal.extend(self.offset)
    }

    /// Signed distance of `p` from the plane (positive on the front side).
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p) + self.offset
    }

    /// The intersection with parameter `t > t_min`, if any (rays parallel to the plane miss).
    pub fn intersect(&self, ray: &Ray, t_min: f64) -> Option<Hit> {
        let denom = self.normal.dot(ray.direction);
        if denom.abs() < 1e-15 {
            return None;
        }
        let t = -self.signed_distance(ray.origin) / denom;
        if t <= t_min || !t.is_finite() {
            return None;
        }
        Some(Hit {
            point: ray.at(t),
            distance: t,
            normal: self.normal,
            front_facing: denom < 0.0,
        })
    }
}
