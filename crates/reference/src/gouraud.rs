//! Gouraud shading (S3.11, S3.7): lighting at the three vertices, interpolated with the
//! rasteriser's attribute weights. With two-sided lighting each vertex gets two colours (with
//! `n` and `−n`) and the fragment picks one by `front_facing`.

use glam::DVec3;

use crate::lights::Light;
use crate::material::Material;
use crate::surface::{Globals, Shaded, SurfacePoint, Viewer};

/// A vertex for Gouraud evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GouraudVertex {
    /// Position (same space as lights and viewer).
    pub position: DVec3,
    /// Vertex normal (need not be unit).
    pub normal: DVec3,
}

/// The per-vertex colours of one triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GouraudTriangle {
    /// Colours lit with `n` (used by front-facing fragments, and by all fragments when
    /// two-sided lighting is off).
    pub front: [Shaded; 3],
    /// Colours lit with `−n` (used by back-facing fragments when two-sided lighting is on).
    pub back: [Shaded; 3],
    two_sided: bool,
}

impl GouraudTriangle {
    /// Evaluates the material at the three vertices. `visibility(vertex, light)` gives `V_i`
    /// at each vertex.
    pub fn evaluate(
        vertices: &[GouraudVertex; 3],
        viewer: &Viewer,
        material: &Material,
        lights: &[Light],
        globals: &Globals,
        visibility: impl Fn(usize, usize) -> f64,
    ) -> Self {
        // Each colour is computed with the given normal as is (front_facing = true), so the
        // model's own two-sided flip never fires here; the flip is the `back` set.
        let eval = |k: usize, sign: f64| {
            let v = &vertices[k];
            let point = SurfacePoint {
                position: v.position,
                normal: v.normal * sign,
                front_facing: true,
            };
            material.shade(&point, viewer, lights, globals, |i| visibility(k, i))
        };
        let front = [eval(0, 1.0), eval(1, 1.0), eval(2, 1.0)];
        let back = if globals.two_sided {
            [eval(0, -1.0), eval(1, -1.0), eval(2, -1.0)]
        } else {
            front
        };
        Self {
            front,
            back,
            two_sided: globals.two_sided,
        }
    }

    /// The interpolated colour for attribute weights `weights` (perspective-correct `β`, see
    /// [`crate::transform::perspective_weights`]; screen barycentrics under orthographic
    /// projection) of a fragment with the given facing.
    pub fn at(&self, weights: [f64; 3], front_facing: bool) -> Shaded {
        if self.two_sided && !front_facing {
            Shaded::blend(&self.back, weights)
        } else {
            Shaded::blend(&self.front, weights)
        }
    }
}

/// Barycentric interpolation of three colours.
pub fn interpolate(values: [DVec3; 3], weights: [f64; 3]) -> DVec3 {
    values[0] * weights[0] + values[1] * weights[1] + values[2] * weights[2]
}
