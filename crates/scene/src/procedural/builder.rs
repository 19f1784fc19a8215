//! A small mesh builder shared by the procedural generators: vertices, and triangles whose
//! winding is made counter-clockwise about the vertex normals (degenerate ones dropped).

use glam::{Vec2, Vec3};

use crate::model::{Aabb, IndexType, Indices, Primitive, Topology};
use crate::tangents;

#[derive(Default)]
pub(crate) struct Builder {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub indices: Vec<u32>,
}

impl Builder {
    /// Adds a vertex and returns its index.
    pub fn vertex(&mut self, p: Vec3, n: Vec3, uv: Vec2) -> u32 {
        self.positions.push(p);
        self.normals.push(n.normalize_or(Vec3::Y));
        self.uvs.push(uv);
        (self.positions.len() - 1) as u32
    }

    /// Adds triangle `a b c`, swapping `b` and `c` if needed so that
    /// `((b − a) × (c − a)) · (nₐ + n_b + n_c) > 0`; skips triangles of (near) zero area.
    pub fn triangle(&mut self, a: u32, b: u32, c: u32) {
        let p = |i: u32| self.positions[i as usize];
        let n = |i: u32| self.normals[i as usize];
        let cross = (p(b) - p(a)).cross(p(c) - p(a));
        let scale = (p(b) - p(a))
            .length_squared()
            .max((p(c) - p(a)).length_squared());
        if cross.length() <= 1e-10 * scale.max(1e-30) {
            return;
        }
        if cross.dot(n(a) + n(b) + n(c)) >= 0.0 {
            self.indices.extend([a, b, c]);
        } else {
            self.indices.extend([a, c, b]);
        }
    }

    /// Adds an `(nu+1)×(nv+1)` vertex grid from `f(u, v) -> (position, normal)` with
    /// `u, v ∈ [0, 1]` and two triangles per cell. UVs are `(u, v)`.
    pub fn grid(&mut self, nu: u32, nv: u32, f: impl Fn(f32, f32) -> (Vec3, Vec3)) {
        let base = self.positions.len() as u32;
        for i in 0..=nu {
            for j in 0..=nv {
                let (u, v) = (i as f32 / nu as f32, j as f32 / nv as f32);
                let (p, n) = f(u, v);
                self.vertex(p, n, Vec2::new(u, v));
            }
        }
        let at = |i: u32, j: u32| base + i * (nv + 1) + j;
        for i in 0..nu {
            for j in 0..nv {
                self.triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
                self.triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
            }
        }
    }

    /// The finished primitive, with bounds and MikkTSpace tangents.
    pub fn finish(self, with_uvs: bool) -> Primitive {
        let mut p = Primitive {
            bounds: Aabb::from_points(&self.positions),
            positions: self.positions,
            normals: self.normals,
            uv0: if with_uvs { self.uvs } else { Vec::new() },
            indices: Some(Indices {
                values: self.indices,
                source_type: IndexType::U32,
            }),
            topology: Topology::Triangles,
            ..Primitive::default()
        };
        if with_uvs {
            tangents::generate_tangents(&mut p, 0);
        }
        p
    }
}
