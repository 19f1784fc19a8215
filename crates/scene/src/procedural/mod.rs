//! Procedural meshes from the course: UV sphere, torus, cylinder, plane, the two cubes the
//! course contrasts, and the Utah teapot from its Bézier patches.
//!
//! All are y-up, centred on the origin (the plane lies in `y = 0`, the teapot stands on it),
//! counter-clockwise outward-facing triangles, unit normals, `TEXCOORD_0` and MikkTSpace
//! tangents where they have UVs. They return the same [`Primitive`] as glTF import; wrap one
//! in a scene with [`Scene::from_primitive`](crate::Scene::from_primitive).

mod builder;
pub mod teapot;

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use crate::model::Primitive;
use builder::Builder;

pub use teapot::{teapot, teapot_patches, tessellate_patches, BezierPatch};

/// A UV sphere of `radius` with `sectors` slices around the y axis (≥ 3) and `stacks` bands
/// from pole to pole (≥ 2).
///
/// `(sectors+1)·(stacks+1)` vertices (the seam and the poles are duplicated so UVs are
/// continuous; pole vertices have the exact pole normal) and `6·sectors·(stacks−1)` indices
/// (the zero-area triangles at the poles are dropped).
pub fn sphere(radius: f32, sectors: u32, stacks: u32) -> Primitive {
    let (sectors, stacks) = (sectors.max(3), stacks.max(2));
    let mut b = Builder::default();
    b.grid(sectors, stacks, |u, v| {
        let theta = u * TAU;
        // Exact poles, so the pole triangles are exactly degenerate and dropped.
        let (sp, cp) = match v {
            0.0 => (0.0, 1.0),
            1.0 => (0.0, -1.0),
            _ => (v * PI).sin_cos(),
        };
        let n = Vec3::new(sp * theta.sin(), cp, sp * theta.cos());
        (n * radius, n)
    });
    b.finish(true)
}

/// A point of the torus `f(θ,φ) = ⟨(R + r cos φ) sin θ, r sin φ, (R + r cos φ) cos θ⟩`
/// (docs/equations.md IV.18) and its unit normal `⟨sin θ cos φ, sin φ, cos θ cos φ⟩` (IV.19).
pub fn torus_point(major: f32, minor: f32, theta: f32, phi: f32) -> (Vec3, Vec3) {
    let ring = major + minor * phi.cos();
    let p = Vec3::new(ring * theta.sin(), minor * phi.sin(), ring * theta.cos());
    let n = Vec3::new(theta.sin() * phi.cos(), phi.sin(), theta.cos() * phi.cos());
    (p, n)
}

/// A torus around the y axis with major radius `major`, tube radius `minor`,
/// `major_segments` (≥ 3) around the axis and `minor_segments` (≥ 3) around the tube.
///
/// `(major_segments+1)·(minor_segments+1)` vertices, `6·major_segments·minor_segments`
/// indices.
pub fn torus(major: f32, minor: f32, major_segments: u32, minor_segments: u32) -> Primitive {
    let (nu, nv) = (major_segments.max(3), minor_segments.max(3));
    let mut b = Builder::default();
    b.grid(nu, nv, |u, v| torus_point(major, minor, u * TAU, v * TAU));
    b.finish(true)
}

/// A closed cylinder around the y axis from `y = −height/2` to `height/2` with `segments`
/// (≥ 3) around.
///
/// The side has `2·(segments+1)` vertices with radial normals; each cap has a centre and
/// `segments+1` rim vertices with normal ±y: `4·segments + 6` vertices, `12·segments`
/// indices.
pub fn cylinder(radius: f32, height: f32, segments: u32) -> Primitive {
    let n = segments.max(3);
    let h = height * 0.5;
    let mut b = Builder::default();
    b.grid(n, 1, |u, v| {
        let t = u * TAU;
        let d = Vec3::new(t.sin(), 0.0, t.cos());
        (d * radius + Vec3::Y * (h - v * height), d)
    });
    for (y, normal) in [(h, Vec3::Y), (-h, Vec3::NEG_Y)] {
        let c = b.vertex(Vec3::new(0.0, y, 0.0), normal, Vec2::splat(0.5));
        let first = c + 1;
        for i in 0..=n {
            let t = i as f32 / n as f32 * TAU;
            let (s, co) = t.sin_cos();
            b.vertex(
                Vec3::new(s * radius, y, co * radius),
                normal,
                Vec2::new(0.5 + 0.5 * s, 0.5 + 0.5 * co),
            );
        }
        for i in 0..n {
            b.triangle(c, first + i, first + i + 1);
        }
    }
    b.finish(true)
}

/// A plane in `y = 0`, normal +y, `size_x × size_z`, split into `subdivisions` (≥ 1) cells
/// per side: `(s+1)²` vertices, `6·s²` indices.
pub fn plane(size_x: f32, size_z: f32, subdivisions: u32) -> Primitive {
    let s = subdivisions.max(1);
    let mut b = Builder::default();
    b.grid(s, s, |u, v| {
        (
            Vec3::new((u - 0.5) * size_x, 0.0, (v - 0.5) * size_z),
            Vec3::Y,
        )
    });
    b.finish(true)
}

/// A cube of edge `size` whose normals are perpendicular to each face (book Fig. IV.14(a)):
/// 24 vertices (each corner once per face), 36 indices, UVs per face.
pub fn cube_face_normals(size: f32) -> Primitive {
    let h = size * 0.5;
    let mut b = Builder::default();
    for axis in [
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ] {
        let (t, bt) = axis.any_orthonormal_pair();
        let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let ids: Vec<u32> = corners
            .iter()
            .map(|&(u, v)| {
                let p = (axis + t * (2.0 * u - 1.0) + bt * (2.0 * v - 1.0)) * h;
                b.vertex(p, axis, Vec2::new(u, v))
            })
            .collect();
        b.triangle(ids[0], ids[1], ids[2]);
        b.triangle(ids[0], ids[2], ids[3]);
    }
    b.finish(true)
}

/// A cube of edge `size` whose normals point out from the centre (book Fig. IV.14(b)):
/// 8 vertices with normals `(±1, ±1, ±1)/√3`, 36 indices, no UVs.
pub fn cube_centre_normals(size: f32) -> Primitive {
    let h = size * 0.5;
    let mut b = Builder::default();
    for i in 0..8u32 {
        let c = Vec3::new(
            if i & 1 == 0 { -1.0 } else { 1.0 },
            if i & 2 == 0 { -1.0 } else { 1.0 },
            if i & 4 == 0 { -1.0 } else { 1.0 },
        );
        b.vertex(c * h, c, Vec2::ZERO);
    }
    // Two triangles per face, given as corner bit patterns; the builder orients them.
    let faces = [
        [0, 2, 6, 4],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 1, 3, 2],
        [4, 5, 7, 6],
    ];
    for f in faces {
        b.triangle(f[0], f[1], f[2]);
        b.triangle(f[0], f[2], f[3]);
    }
    b.finish(false)
}
