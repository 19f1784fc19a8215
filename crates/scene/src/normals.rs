//! Vertex normals from faces (docs/equations.md §S3.12).
//!
//! * [`NormalWeighting::Equal`] — `n = normalize(Σ nᵢ)` of the unit face normals (book IV.16).
//! * [`NormalWeighting::InverseArea`] — `n = normalize(Σ nᵢ / Aᵢ)`, the book's optional
//!   weighting (small faces count more).
//! * [`NormalWeighting::Area`] — `n = normalize(Σ Aᵢ nᵢ)`, the common "area-weighted" average
//!   (the sum of the unnormalised cross products).
//!
//! Averaging only merges faces that share a vertex *index*, never across a seam the asset
//! author split. Flat shading instead gives every triangle its own vertices.

use glam::{DVec3, Vec3};

use crate::model::Primitive;

/// How face normals are weighted when averaged at a vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NormalWeighting {
    /// Every incident face counts the same (docs/equations.md default).
    #[default]
    Equal,
    /// Each face's unit normal is divided by its area (the book's weighting).
    InverseArea,
    /// Each face's unit normal is multiplied by its area (common practice).
    Area,
}

/// The unnormalised face normal `(b − a) × (c − a)` (its length is twice the area).
pub fn face_cross(a: Vec3, b: Vec3, c: Vec3) -> DVec3 {
    (b - a).as_dvec3().cross((c - a).as_dvec3())
}

/// Normalises `v`, returning `fallback` when its length is below `1e-12` or not finite.
pub fn normalize_or(v: DVec3, fallback: Vec3) -> Vec3 {
    let len = v.length();
    if len.is_finite() && len > 1e-12 {
        (v / len).as_vec3()
    } else {
        fallback
    }
}

/// Averages unit face normals `normals[i]` with areas `areas[i]` by `weighting`
/// (the vertex-level formula, exposed for tests against the worked example of docs/equations.md S3.12).
pub fn average_normals(normals: &[Vec3], areas: &[f32], weighting: NormalWeighting) -> Vec3 {
    let mut sum = DVec3::ZERO;
    for (n, a) in normals.iter().zip(areas) {
        let w = match weighting {
            NormalWeighting::Equal => 1.0,
            NormalWeighting::InverseArea => {
                if *a > 0.0 {
                    1.0 / f64::from(*a)
                } else {
                    0.0
                }
            }
            NormalWeighting::Area => f64::from(*a),
        };
        sum += n.as_dvec3() * w;
    }
    normalize_or(sum, Vec3::Z)
}

/// Computes smooth vertex normals for a triangle primitive by averaging the normals of the
/// faces sharing each vertex index. Vertices on no (non-degenerate) face get `+Z`.
pub fn compute_smooth_normals(prim: &mut Primitive, weighting: NormalWeighting) {
    let n = prim.vertex_count();
    let mut acc = vec![DVec3::ZERO; n];
    for [a, b, c] in prim.triangles() {
        let (Some(pa), Some(pb), Some(pc)) = (
            prim.positions.get(a as usize),
            prim.positions.get(b as usize),
            prim.positions.get(c as usize),
        ) else {
            continue;
        };
        let cross = face_cross(*pa, *pb, *pc);
        let len = cross.length();
        if len.is_nan() || len <= 1e-20 {
            continue;
        }
        let unit = cross / len;
        let area = 0.5 * len;
        let w = match weighting {
            NormalWeighting::Equal => unit,
            NormalWeighting::InverseArea => unit / area,
            NormalWeighting::Area => unit * area,
        };
        for i in [a, b, c] {
            if let Some(s) = acc.get_mut(i as usize) {
                *s += w;
            }
        }
    }
    prim.normals = acc.into_iter().map(|v| normalize_or(v, Vec3::Z)).collect();
}

/// Gives every triangle its own three vertices with the face normal (flat shading).
/// Degenerate triangles get `+Z`.
pub fn compute_flat_normals(prim: &mut Primitive) {
    prim.unindex_triangles();
    let mut normals = Vec::with_capacity(prim.positions.len());
    for t in prim.positions.chunks_exact(3) {
        let nrm = normalize_or(face_cross(t[0], t[1], t[2]), Vec3::Z);
        normals.extend([nrm; 3]);
    }
    prim.normals = normals;
}

/// Renormalises existing normals in place (zero-length ones become `+Z`).
pub fn renormalize(normals: &mut [Vec3]) {
    for n in normals {
        *n = normalize_or(n.as_dvec3(), Vec3::Z);
    }
}
