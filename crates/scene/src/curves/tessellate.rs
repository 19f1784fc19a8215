//! Surfaces to triangles on the CPU (docs/curves.md §6): a grid of `(n_u + 1)(n_v + 1)`
//! vertices at evenly spaced parameters with the exact normals of the surface, two
//! triangles a cell wound counter-clockwise about the outward normal, degenerate ones (at a
//! pole) dropped. The reference the GPU tessellation is checked against.

use super::{NurbsSurface, RationalPatch, SurfacePoint};
use crate::model::{Aabb, IndexType, Indices, Primitive, Topology};
use glam::{DVec3, Vec2, Vec3};

/// A parametric surface.
pub trait Surface {
    /// The point, partials and normal at `(u, v)`.
    fn at(&self, u: f64, v: f64) -> SurfacePoint;
    /// The parameter rectangle `(u0, u1, v0, v1)`.
    fn domain(&self) -> (f64, f64, f64, f64);
}

impl Surface for RationalPatch {
    fn at(&self, u: f64, v: f64) -> SurfacePoint {
        RationalPatch::at(self, u, v)
    }

    fn domain(&self) -> (f64, f64, f64, f64) {
        (0.0, 1.0, 0.0, 1.0)
    }
}

impl Surface for NurbsSurface {
    fn at(&self, u: f64, v: f64) -> SurfacePoint {
        NurbsSurface::at(self, u, v)
    }

    fn domain(&self) -> (f64, f64, f64, f64) {
        let ((u0, u1), (v0, v1)) = self.domain();
        (u0, u1, v0, v1)
    }
}

/// Which side of a surface is its outside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outward {
    /// `r_u × r_v` points out.
    UCrossV,
    /// `r_v × r_u` points out (the teapot's patches, surfaces of revolution).
    VCrossU,
}

/// `surface` as an indexed triangle list of `n_u × n_v` cells (each at least 1), with
/// outward unit normals and texture coordinates `(u, v)` over the domain scaled to `[0, 1]`.
pub fn tessellate(surface: &impl Surface, (n_u, n_v): (u32, u32), outward: Outward) -> Primitive {
    let (n_u, n_v) = (n_u.max(1), n_v.max(1));
    let (u0, u1, v0, v1) = surface.domain();
    let sign = if outward == Outward::UCrossV {
        1.0
    } else {
        -1.0
    };
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uv0 = Vec::new();
    for i in 0..=n_u {
        for j in 0..=n_v {
            let (s, t) = (f64::from(i) / f64::from(n_u), f64::from(j) / f64::from(n_v));
            let p = surface.at(u0 + (u1 - u0) * s, v0 + (v1 - v0) * t);
            positions.push(p.point.as_vec3());
            normals.push((p.normal.unwrap_or(DVec3::ZERO) * sign).as_vec3());
            uv0.push(Vec2::new(s as f32, t as f32));
        }
    }
    let index = |i: u32, j: u32| i * (n_v + 1) + j;
    let bounds = Aabb::from_points(&positions);
    let tiny = 1e-12 * f64::from(bounds.size().length_squared());
    let mut values = Vec::new();
    for i in 0..n_u {
        for j in 0..n_v {
            let (a, b, c, d) = (
                index(i, j),
                index(i, j + 1),
                index(i + 1, j),
                index(i + 1, j + 1),
            );
            // Counter-clockwise about r_v × r_u: (a, b, c) and (c, b, d); swapped for r_u × r_v.
            let cells = if outward == Outward::VCrossU {
                [[a, b, c], [c, b, d]]
            } else {
                [[a, c, b], [c, d, b]]
            };
            for tri in cells {
                let [p, q, r] = tri.map(|k| positions[k as usize].as_dvec3());
                if (q - p).cross(r - p).length_squared() > tiny * tiny {
                    values.extend(tri);
                }
            }
        }
    }
    for n in &mut normals {
        if *n == Vec3::ZERO {
            *n = Vec3::Y;
        }
    }
    Primitive {
        positions,
        normals,
        uv0,
        indices: Some(Indices {
            values,
            source_type: IndexType::U32,
        }),
        topology: Topology::Triangles,
        bounds,
        ..Primitive::default()
    }
}
