//! Tensor-product NURBS surfaces (docs/curves.md §5, §IX.11): `Σ_i Σ_j N_i(u) N_j(v) P_ij`
//! over homogeneous control points, evaluated by de Boor along `v` in each row of the net
//! and then along `u`, with the partial derivatives from the derivative splines and the
//! quotient rule.

use super::{BSpline, CurveError, KnotVector, SurfacePoint};
use glam::DVec4;

/// A NURBS surface: `rows × columns` control points, `net[i * columns + j]` with `i` along
/// `u` and `j` along `v`.
#[derive(Clone, Debug, PartialEq)]
pub struct NurbsSurface {
    /// Degree along `u`.
    ku: usize,
    /// Degree along `v`.
    kv: usize,
    /// Knots along `u` (`rows + ku + 1`).
    knots_u: Vec<f64>,
    /// Knots along `v` (`columns + kv + 1`).
    knots_v: Vec<f64>,
    /// Control points along `u`.
    rows: usize,
    /// Control points along `v`.
    columns: usize,
    /// The control points `⟨w·p, w⟩`.
    net: Vec<DVec4>,
    /// Each row of the net as a spline along `v`, made once.
    row_splines: Vec<BSpline>,
}

impl NurbsSurface {
    /// A surface of degree `(ku, kv)` over `knots` `(u, v)` and a `rows × columns` net; each
    /// direction is checked as a spline is (counts, degrees, knots, positive weights).
    pub fn new(
        (ku, kv): (usize, usize),
        (knots_u, knots_v): (KnotVector, KnotVector),
        (rows, columns): (usize, usize),
        net: Vec<DVec4>,
    ) -> Result<Self, CurveError> {
        if net.len() != rows * columns {
            return Err(CurveError::TooFewPoints {
                given: net.len(),
                needed: rows * columns,
            });
        }
        // Each direction must make a valid spline: check one row and one column.
        BSpline::new(kv, knots_v.clone(), net[..columns.min(net.len())].to_vec())?;
        let column: Vec<DVec4> = (0..rows).map(|i| net[i * columns]).collect();
        BSpline::new(ku, knots_u.clone(), column)?;
        if let Some(index) = net.iter().position(|p| !p.is_finite() || p.w <= 0.0) {
            return Err(CurveError::Weight {
                index,
                weight: net[index].w,
                rule: "weights must be positive and points finite",
            });
        }
        let row_splines = (0..rows)
            .map(|i| {
                BSpline::from_parts(
                    kv,
                    knots_v.values().to_vec(),
                    net[i * columns..(i + 1) * columns].to_vec(),
                )
            })
            .collect();
        Ok(Self {
            ku,
            kv,
            knots_u: knots_u.values().to_vec(),
            knots_v: knots_v.values().to_vec(),
            rows,
            columns,
            net,
            row_splines,
        })
    }

    /// The control net's points (projected), row by row: `rows × columns`.
    pub fn control_net(&self) -> (usize, usize, Vec<glam::DVec3>) {
        let points = self.net.iter().map(|p| super::project(*p)).collect();
        (self.rows, self.columns, points)
    }

    /// The parameter domains `((u0, u1), (v0, v1))`.
    pub fn domain(&self) -> ((f64, f64), (f64, f64)) {
        let (nu, nv) = (self.rows, self.columns);
        (
            (self.knots_u[self.ku], self.knots_u[nu]),
            (self.knots_v[self.kv], self.knots_v[nv]),
        )
    }

    /// The spline along `u` through `points` (one per row).
    fn along_u(&self, points: Vec<DVec4>) -> BSpline {
        BSpline::from_parts(self.ku, self.knots_u.clone(), points)
    }

    /// `Q(u, v)`, `Q_u`, `Q_v` (homogeneous).
    pub fn homogeneous_at(&self, u: f64, v: f64) -> [DVec4; 3] {
        let rows = &self.row_splines;
        let at_v: Vec<DVec4> = rows.iter().map(|r| r.homogeneous_at(v)).collect();
        let dv_at_v: Vec<DVec4> = rows.iter().map(|r| r.homogeneous_derivative(v)).collect();
        let column = self.along_u(at_v);
        [
            column.homogeneous_at(u),
            column.homogeneous_derivative(u),
            self.along_u(dv_at_v).homogeneous_at(u),
        ]
    }

    /// The point, partial derivatives and normal `normalize(r_u × r_v)` at `(u, v)`; where a
    /// row of the net collapses to a point (a pole), the normal just inside the domain.
    pub fn at(&self, u: f64, v: f64) -> SurfacePoint {
        let (point, du, dv) = self.partials(u, v);
        let n = du.cross(dv);
        let scale = (du.length() + dv.length()).max(1e-300);
        let normal = if n.length() > 1e-12 * scale * scale {
            Some(n.normalize())
        } else {
            let ((u0, u1), (v0, v1)) = self.domain();
            let inward = |t: f64, lo: f64, hi: f64| {
                let step = 1e-6 * (hi - lo);
                if t < (lo + hi) / 2.0 {
                    t + step
                } else {
                    t - step
                }
            };
            let (_, du, dv) = self.partials(inward(u, u0, u1), inward(v, v0, v1));
            let n = du.cross(dv);
            (n.length() > 0.0).then(|| n.normalize())
        };
        SurfacePoint {
            point,
            du,
            dv,
            normal,
        }
    }

    fn partials(&self, u: f64, v: f64) -> (glam::DVec3, glam::DVec3, glam::DVec3) {
        let [q, qu, qv] = self.homogeneous_at(u, v);
        let w = q.w;
        let d = |dq: DVec4| (dq.truncate() * w - q.truncate() * dq.w) / (w * w);
        (q.truncate() / w, d(qu), d(qv))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curves::{weighted, RationalPatch};
    use glam::DVec3;

    /// The unit sphere: a semicircle profile (two quadratic arcs) swept by a full circle
    /// (four arcs), corners weighted √2/2.
    fn sphere() -> NurbsSurface {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let profile = [
            (0., -1., 1.),
            (1., -1., h),
            (1., 0., 1.),
            (1., 1., h),
            (0., 1., 1.),
        ];
        let around: Vec<(f64, f64, f64)> = crate::curves::unit_circle()
            .points()
            .iter()
            .map(|p| (p.x / p.w, p.y / p.w, p.w))
            .collect();
        let net = profile
            .iter()
            .flat_map(|&(r, y, wp)| {
                around
                    .iter()
                    .map(move |&(x, z, wc)| weighted(DVec3::new(r * x, y, r * z), wp * wc))
            })
            .collect();
        let ku = KnotVector::new(vec![0., 0., 0., 1., 1., 2., 2., 2.]).unwrap();
        let kv = KnotVector::new(vec![0., 0., 0., 1., 1., 2., 2., 3., 3., 4., 4., 4.]).unwrap();
        NurbsSurface::new((2, 2), (ku, kv), (5, 9), net).unwrap()
    }

    #[test]
    fn a_nurbs_sphere_lies_on_the_unit_sphere_with_radial_normals() {
        let s = sphere();
        for i in 1..40 {
            for j in 0..=80 {
                let (u, v) = (i as f64 / 20.0, j as f64 / 20.0);
                let p = s.at(u, v);
                assert!(
                    (p.point.length() - 1.0).abs() < 1e-9,
                    "radius {} at ({u}, {v})",
                    p.point.length()
                );
                let n = p.normal.unwrap();
                assert!(
                    n.dot(p.point).abs() > 1.0 - 1e-9,
                    "normal {n} at {}",
                    p.point
                );
            }
        }
    }

    #[test]
    fn a_single_span_clamped_surface_is_the_bezier_patch() {
        let net: Vec<DVec4> = (0..16)
            .map(|k| {
                let (i, j) = ((k / 4) as f64, (k % 4) as f64);
                weighted(DVec3::new(i, j, (i * j).sin()), 1.0 + 0.1 * (i + j))
            })
            .collect();
        let clamped = KnotVector::new(vec![0., 0., 0., 0., 1., 1., 1., 1.]).unwrap();
        let nurbs =
            NurbsSurface::new((3, 3), (clamped.clone(), clamped), (4, 4), net.clone()).unwrap();
        let bezier = RationalPatch::new(3, 3, net).unwrap();
        for (u, v) in [(0.0, 0.0), (0.3, 0.7), (0.9, 0.1), (1.0, 1.0), (0.5, 0.25)] {
            let (a, b) = (nurbs.at(u, v), bezier.at(u, v));
            assert!((a.point - b.point).length() < 1e-12);
            assert!(
                (a.du - b.du).length() < 1e-10 && (a.dv - b.dv).length() < 1e-10,
                "at ({u}, {v})"
            );
        }
    }

    #[test]
    fn a_net_that_does_not_fit_its_knots_is_refused() {
        let ku = KnotVector::new(vec![0., 0., 1., 1.]).unwrap();
        let net = vec![DVec4::new(0., 0., 0., 1.); 6];
        let e = NurbsSurface::new((1, 1), (ku.clone(), ku), (3, 2), net).unwrap_err();
        assert!(
            e.to_string()
                .contains("knots for 3 control points of degree 1"),
            "{e}"
        );
    }
}
