//! Curves and surfaces of the course's chapters VIII and IX (docs/curves.md), on the CPU in
//! f64: Bézier curves by de Casteljau (evaluation, tangent, subdivision, flatness, degree
//! elevation, the Hermite form), rational Bézier curves and exact conics, B-splines and
//! NURBS by de Boor with Böhm's knot insertion and conversion to Bézier pieces, the
//! interpolating splines (Catmull–Rom, Overhauser/Bessel tangents, TCB), and tensor-product
//! rational Bézier patches with their partial derivatives and normals, surfaces of
//! revolution included. Points are homogeneous `DVec4`s `⟨w·p, w⟩` where a curve can be
//! rational, so one algorithm serves both.

mod bezier;
mod bspline;
mod error;
mod interpolate;
mod nurbs_surface;
mod scene_file;
mod shapes;
mod surface;
mod tessellate;

pub use bezier::{elevate_degree, hermite_to_bezier, is_flat, BezierCurve};
pub use bspline::{BSpline, KnotVector, MAX_DEGREE};
pub use error::CurveError;
pub use interpolate::{catmull_rom, overhauser, tcb, Overhauser, Tcb};
pub use nurbs_surface::NurbsSurface;
pub use scene_file::{CurveMaterial, CurveScene, FileCurve, FileSurface};
pub use shapes::{goblet, nurbs_sphere, nurbs_torus, revolve, unit_circle};
pub use surface::{revolution_half, RationalPatch, SurfacePoint};
pub use tessellate::{tessellate, Outward, Surface};

use glam::{DVec3, DVec4};

/// The homogeneous point of `p` with weight `w`: `⟨w·p, w⟩`.
pub fn weighted(p: DVec3, w: f64) -> DVec4 {
    (p * w).extend(w)
}

/// The point a homogeneous `⟨x, y, z, w⟩` stands for (`w ≠ 0`).
pub fn project(h: DVec4) -> DVec3 {
    h.truncate() / h.w
}
