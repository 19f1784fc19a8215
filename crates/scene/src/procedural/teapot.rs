//! The Utah teapot: 32 bicubic Bézier patches (curves.md §3 and §5) evaluated on a grid, with
//! normals from the exact partial derivatives, the degenerate-corner rule, and welded seams.
//!
//! The data file (`data/teapot.txt`, Newell's public-domain dataset; format in its header) is
//! embedded. It is z-up; the mesh is converted to ashlight's y-up with
//! `(x, y, z) → (x, z, −y)`.

use std::collections::HashMap;

use glam::{DVec3, Vec2, Vec3};

use crate::error::SceneError;
use crate::model::{Aabb, IndexType, Indices, Primitive, Topology};
use crate::tangents;

/// Newell's teapot patches (public-domain dataset, Newell 1975), ashlight's zero-based copy.
pub const TEAPOT_DATA: &str = include_str!("../../data/teapot.txt");

/// A bicubic Bézier patch; control point `(r, c)` is `control[r * 4 + c]`, `r` along `u`,
/// `c` along `v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BezierPatch {
    /// The 16 control points.
    pub control: [DVec3; 16],
}

fn bernstein(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

fn bernstein_derivative(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [
        -3.0 * s * s,
        3.0 * s * s - 6.0 * t * s,
        6.0 * t * s - 3.0 * t * t,
        3.0 * t * t,
    ]
}

impl BezierPatch {
    fn sum(&self, bu: &[f64; 4], bv: &[f64; 4]) -> DVec3 {
        let mut p = DVec3::ZERO;
        for (k, cp) in self.control.iter().enumerate() {
            p += *cp * (bu[k / 4] * bv[k % 4]);
        }
        p
    }

    /// The point `q(u, v)`.
    pub fn point(&self, u: f64, v: f64) -> DVec3 {
        self.sum(&bernstein(u), &bernstein(v))
    }

    /// The partial derivatives `(q_u, q_v, q_uv)` at `(u, v)`.
    pub fn derivatives(&self, u: f64, v: f64) -> (DVec3, DVec3, DVec3) {
        let (bu, bv) = (bernstein(u), bernstein(v));
        let (du, dv) = (bernstein_derivative(u), bernstein_derivative(v));
        (self.sum(&du, &bv), self.sum(&bu, &dv), self.sum(&du, &dv))
    }

    /// The length of the control-point bounding-box diagonal (a size for tolerances).
    fn size(&self) -> f64 {
        let (mut lo, mut hi) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
        for p in &self.control {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        (hi - lo).length().max(1e-12)
    }

    /// The unit normal `normalize(q_v × q_u)` (the teapot data's outward orientation),
    /// or `None` where it is undefined even after the degenerate rules.
    ///
    /// Where a boundary row collapses (`q_v = 0` at `u = 0` or `1`) the limit normal
    /// `±normalize(q_uv × q_u)` is used (curves.md §3); a collapsed column (`q_u = 0`) uses
    /// `±normalize(q_v × q_uv)`. If that also vanishes the normal is taken a small step
    /// inside the patch.
    pub fn normal(&self, u: f64, v: f64) -> Option<DVec3> {
        let size2 = self.size() * self.size();
        let (qu, qv, quv) = self.derivatives(u, v);
        let n = qv.cross(qu);
        if n.length() > 1e-10 * size2 {
            return Some(n.normalize());
        }
        let limit = if qv.length() <= qu.length() {
            // q_v ≈ (u − u₀) q_uv near the collapsed row u₀.
            let sign = if u < 0.5 { 1.0 } else { -1.0 };
            quv.cross(qu) * sign
        } else {
            // q_u ≈ (v − v₀) q_uv near the collapsed column v₀.
            let sign = if v < 0.5 { 1.0 } else { -1.0 };
            qv.cross(quv) * sign
        };
        if limit.length() > 1e-10 * size2 {
            return Some(limit.normalize());
        }
        let step = 1e-4;
        let (u2, v2) = (u + (0.5 - u).signum() * step, v + (0.5 - v).signum() * step);
        let (qu, qv, _) = self.derivatives(u2, v2);
        let n = qv.cross(qu);
        (n.length() > 1e-14 * size2).then(|| n.normalize())
    }
}

/// Parses patch data in the format of `teapot.txt`: `#` comments, `patches N`, N lines of 16
/// control-point indices, `vertices M`, M lines `x y z`. Indices may be zero-based or
/// one-based (Newell's original 306-vertex form); counts come from the header.
pub fn parse_patches(text: &str) -> Result<Vec<BezierPatch>, SceneError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let err = |line: usize, reason: String| SceneError::BadPatchData { line, reason };
    let mut header = |word: &str| -> Result<usize, SceneError> {
        let (line, l) = lines
            .next()
            .ok_or_else(|| err(0, format!("missing '{word} N' line")))?;
        let mut it = l.split_whitespace();
        match (it.next(), it.next().map(str::parse::<usize>), it.next()) {
            (Some(w), Some(Ok(n)), None) if w == word => Ok(n),
            _ => Err(err(line, format!("expected '{word} N', found '{l}'"))),
        }
    };
    let patch_count = header("patches")?;
    let mut index_rows: Vec<(usize, [usize; 16])> = Vec::new();
    for _ in 0..patch_count {
        let (line, l) = lines
            .next()
            .ok_or_else(|| err(0, "fewer patch lines than the header says".into()))?;
        let nums: Result<Vec<usize>, _> = l.split_whitespace().map(str::parse).collect();
        match nums {
            Ok(v) if v.len() == 16 => {
                let mut row = [0usize; 16];
                row.copy_from_slice(&v);
                index_rows.push((line, row));
            }
            _ => return Err(err(line, "expected 16 control-point indices".into())),
        }
    }
    let (vline, vl) = lines
        .next()
        .ok_or_else(|| err(0, "missing 'vertices M' line".into()))?;
    let vertex_count = match vl.split_whitespace().collect::<Vec<_>>().as_slice() {
        ["vertices", n] => n
            .parse::<usize>()
            .map_err(|_| err(vline, format!("bad vertex count '{n}'")))?,
        _ => return Err(err(vline, format!("expected 'vertices M', found '{vl}'"))),
    };
    let mut vertices: Vec<DVec3> = Vec::new();
    for _ in 0..vertex_count {
        let (line, l) = lines
            .next()
            .ok_or_else(|| err(0, "fewer vertex lines than the header says".into()))?;
        let nums: Result<Vec<f64>, _> = l.split_whitespace().map(str::parse).collect();
        match nums {
            Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => {
                vertices.push(DVec3::new(v[0], v[1], v[2]))
            }
            _ => return Err(err(line, "expected three finite coordinates".into())),
        }
    }
    let all = index_rows.iter().flat_map(|(_, r)| r.iter().copied());
    let one_based = all.clone().min() == Some(1) && all.max() == Some(vertex_count);
    let mut patches = Vec::with_capacity(index_rows.len());
    for (line, row) in index_rows {
        let mut control = [DVec3::ZERO; 16];
        for (slot, &i) in control.iter_mut().zip(&row) {
            let i = if one_based { i - 1 } else { i };
            *slot = *vertices.get(i).ok_or_else(|| {
                err(
                    line,
                    format!("index {i} out of range for {vertex_count} vertices"),
                )
            })?;
        }
        patches.push(BezierPatch { control });
    }
    Ok(patches)
}

/// The 32 teapot patches from the embedded data (z-up, as in the file).
pub fn teapot_patches() -> Vec<BezierPatch> {
    // The embedded file is part of the crate, checked by a unit test.
    parse_patches(TEAPOT_DATA).unwrap_or_default()
}

/// The Utah teapot, each patch on a `density × density` grid (density ≥ 1, e.g. 8–16),
/// y-up, standing on `y = 0`. See [`tessellate_patches`].
pub fn teapot(density: u32) -> Primitive {
    tessellate_patches(&teapot_patches(), density)
}

/// Maximum angle between normals that are averaged when seams are welded; sharper seams
/// (the teapot's base rim) keep one vertex per side, at the same position.
pub const WELD_CREASE_DEGREES: f64 = 60.0;

/// Tessellates z-up patches (outward normal `q_v × q_u`, as the teapot data) into one y-up
/// primitive: `(n+1)²` samples per patch, normals from the exact partial derivatives (never
/// NaN: degenerate corners use the limit rule of [`BezierPatch::normal`], then the average
/// of grid neighbours), zero-area triangles dropped, then coincident vertices of all patches
/// welded (within 1e-6) with their normals averaged where they differ by less than
/// [`WELD_CREASE_DEGREES`]. Welded vertices keep the first patch's `(u, v)` as UV.
pub fn tessellate_patches(patches: &[BezierPatch], density: u32) -> Primitive {
    let n = density.clamp(1, 256) as usize;
    let to_y_up = |p: DVec3| DVec3::new(p.x, p.z, -p.y);
    let mut pos: Vec<DVec3> = Vec::new();
    let mut nrm: Vec<DVec3> = Vec::new();
    let mut uvs: Vec<Vec2> = Vec::new();
    let mut tris: Vec<[usize; 3]> = Vec::new();
    for patch in patches {
        let base = pos.len();
        let mut local: Vec<Option<DVec3>> = Vec::with_capacity((n + 1) * (n + 1));
        for i in 0..=n {
            for j in 0..=n {
                let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                pos.push(to_y_up(patch.point(u, v)));
                local.push(patch.normal(u, v));
                uvs.push(Vec2::new(u as f32, v as f32));
            }
        }
        let at = |i: usize, j: usize| i * (n + 1) + j;
        for i in 0..=n {
            for j in 0..=n {
                let nv = local[at(i, j)].unwrap_or_else(|| {
                    let mut s = DVec3::ZERO;
                    for (di, dj) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                        let (a, b) = (i as i64 + di, j as i64 + dj);
                        if (0..=n as i64).contains(&a) && (0..=n as i64).contains(&b) {
                            s += local[at(a as usize, b as usize)].unwrap_or(DVec3::ZERO);
                        }
                    }
                    s.try_normalize().unwrap_or(DVec3::Z)
                });
                nrm.push(to_y_up(nv));
            }
        }
        let size2 = patch.size() * patch.size();
        for i in 0..n {
            for j in 0..n {
                for t in [
                    [at(i, j), at(i + 1, j), at(i + 1, j + 1)],
                    [at(i, j), at(i + 1, j + 1), at(i, j + 1)],
                ] {
                    let [a, b, c] = t.map(|k| base + k);
                    let cross = (pos[b] - pos[a]).cross(pos[c] - pos[a]);
                    if cross.length() * 0.5 < 1e-12 * size2 {
                        continue;
                    }
                    if cross.dot(nrm[a] + nrm[b] + nrm[c]) >= 0.0 {
                        tris.push([a, b, c]);
                    } else {
                        tris.push([a, c, b]);
                    }
                }
            }
        }
    }
    weld(&pos, &nrm, &uvs, &tris)
}

/// Merges coincident vertices whose normals agree within the crease angle.
fn weld(pos: &[DVec3], nrm: &[DVec3], uvs: &[Vec2], tris: &[[usize; 3]]) -> Primitive {
    const TOL: f64 = 1e-6;
    let cos_crease = WELD_CREASE_DEGREES.to_radians().cos();
    let cell = |p: DVec3| {
        let q = p / (4.0 * TOL);
        (q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64)
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    let mut out_pos: Vec<DVec3> = Vec::new();
    let mut out_sum: Vec<DVec3> = Vec::new();
    let mut out_uv: Vec<Vec2> = Vec::new();
    let mut remap = vec![0u32; pos.len()];
    for (k, (&p, &nv)) in pos.iter().zip(nrm).enumerate() {
        let (cx, cy, cz) = cell(p);
        let mut same_pos: Option<DVec3> = None;
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(list) = grid.get(&(cx + dx, cy + dy, cz + dz)) else {
                        continue;
                    };
                    for &w in list {
                        if (out_pos[w] - p).length() <= TOL {
                            same_pos.get_or_insert(out_pos[w]);
                            if out_sum[w].normalize_or_zero().dot(nv) >= cos_crease {
                                found = Some(w);
                                break 'search;
                            }
                        }
                    }
                }
            }
        }
        let w = match found {
            Some(w) => {
                out_sum[w] += nv;
                w
            }
            None => {
                let w = out_pos.len();
                let q = same_pos.unwrap_or(p);
                out_pos.push(q);
                out_sum.push(nv);
                out_uv.push(uvs[k]);
                grid.entry(cell(q)).or_default().push(w);
                w
            }
        };
        remap[k] = w as u32;
    }
    let mut indices = Vec::with_capacity(tris.len() * 3);
    for t in tris {
        let [a, b, c] = t.map(|i| remap[i]);
        if a != b && b != c && a != c {
            indices.extend([a, b, c]);
        }
    }
    let positions: Vec<Vec3> = out_pos.iter().map(|p| p.as_vec3()).collect();
    let mut prim = Primitive {
        bounds: Aabb::from_points(&positions),
        positions,
        normals: out_sum
            .iter()
            .map(|s| s.try_normalize().unwrap_or(DVec3::Y).as_vec3())
            .collect(),
        uv0: out_uv,
        indices: Some(Indices {
            values: indices,
            source_type: IndexType::U32,
        }),
        topology: Topology::Triangles,
        ..Primitive::default()
    };
    tangents::generate_tangents(&mut prim, 0);
    prim
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_data_parses() {
        let p = parse_patches(TEAPOT_DATA).expect("embedded teapot parses");
        assert_eq!(p.len(), 32);
        assert_eq!(p[0].control[0], DVec3::new(1.4, 0.0, 2.4));
    }

    #[test]
    fn patch4_matches_spec() {
        let p = teapot_patches();
        let q = p[4].point(0.5, 0.5);
        assert!(
            (q - DVec3::new(1.3090625, -1.3090625, 1.621875)).length() < 1e-6,
            "{q}"
        );
        let n = p[4].normal(0.5, 0.5).unwrap();
        assert!(
            (n - DVec3::new(0.662761, -0.662761, 0.348563)).length() < 1e-5,
            "{n}"
        );
    }

    #[test]
    fn degenerate_lid_and_bottom_normals() {
        let p = teapot_patches();
        for v in [0.0, 0.3, 0.7, 1.0] {
            for (k, patch) in p.iter().enumerate().take(24).skip(20) {
                let n = patch.normal(0.0, v).unwrap();
                assert!((n - DVec3::Z).length() < 1e-6, "lid {k} v={v}: {n}");
            }
            for (k, patch) in p.iter().enumerate().skip(28) {
                let n = patch.normal(0.0, v).unwrap();
                assert!((n + DVec3::Z).length() < 1e-6, "bottom {k} v={v}: {n}");
            }
        }
    }

    #[test]
    fn spec_worked_patch_example() {
        let mut control = [DVec3::ZERO; 16];
        for i in 0..4 {
            for j in 0..4 {
                control[i * 4 + j] = DVec3::new(i as f64, j as f64, 0.0);
            }
        }
        control[5].z = 1.0;
        control[6].z = 2.0;
        control[9].z = 1.0;
        control[10].z = 1.0;
        let p = BezierPatch { control };
        let q = p.point(0.25, 0.5);
        assert!((q - DVec3::new(0.75, 1.5, 0.580078)).length() < 1e-6);
        let (qu, qv, _) = p.derivatives(0.25, 0.5);
        assert!((qu - DVec3::new(3.0, 0.0, 1.335938)).length() < 1e-6);
        assert!((qv - DVec3::new(0.0, 3.0, 0.316406)).length() < 1e-6);
        let n = qu.cross(qv).normalize();
        assert!((n - DVec3::new(-0.404925, -0.095903, 0.909306)).length() < 1e-6);
        assert!((p.derivatives(0.0, 0.0).2 - DVec3::new(0.0, 0.0, 9.0)).length() < 1e-9);
    }

    #[test]
    fn one_based_and_bad_data() {
        let one = "patches 1\n1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16\nvertices 16\n".to_owned()
            + &(0..16).map(|i| format!("{i} 0 0\n")).collect::<String>();
        let p = parse_patches(&one).unwrap();
        assert_eq!(p[0].control[0].x, 0.0);
        assert_eq!(p[0].control[15].x, 15.0);
        assert!(matches!(
            parse_patches("patches 1\n1 2 3\n"),
            Err(SceneError::BadPatchData { line: 2, .. })
        ));
        assert!(parse_patches("").is_err());
    }
}
