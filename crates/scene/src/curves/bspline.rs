//! B-splines and NURBS (docs/curves.md §8, chapter IX): validated knot vectors, the
//! Cox–de Boor basis, de Boor's evaluation with the span chosen as the course's corrected
//! pseudo-code says, the derivative spline (IX.24), Böhm's knot insertion, and conversion to
//! Bézier pieces. Control points are homogeneous: a NURBS curve is evaluated in 4-D and
//! divided.

use super::{BezierCurve, CurveError};
use glam::{DVec3, DVec4};

/// The highest degree ashlight evaluates (a documented limit: the tessellator's patches
/// are at most bicubic after elevation; curves may go higher).
pub const MAX_DEGREE: usize = 10;

/// A non-decreasing knot vector.
#[derive(Clone, Debug, PartialEq)]
pub struct KnotVector(Vec<f64>);

impl KnotVector {
    /// Checks that every knot is finite and none is smaller than the one before.
    pub fn new(knots: Vec<f64>) -> Result<Self, CurveError> {
        if let Some(index) = knots.iter().position(|k| !k.is_finite()) {
            return Err(CurveError::NotFinite {
                what: "knot",
                index,
            });
        }
        if let Some(i) = knots.windows(2).position(|w| w[1] < w[0]) {
            return Err(CurveError::DecreasingKnots {
                index: i + 1,
                value: knots[i + 1],
                previous: knots[i],
            });
        }
        Ok(Self(knots))
    }

    /// The knots.
    pub fn values(&self) -> &[f64] {
        &self.0
    }
}

/// A B-spline (rational where the weights differ) of degree `k`.
#[derive(Clone, Debug, PartialEq)]
pub struct BSpline {
    degree: usize,
    knots: Vec<f64>,
    points: Vec<DVec4>,
}

impl BSpline {
    /// A spline of `degree` over `knots` with homogeneous control points `⟨w·p, w⟩`:
    /// needs `knots = points + degree + 1`, a degree in `1..=MAX_DEGREE`, finite points and
    /// positive weights.
    pub fn new(degree: usize, knots: KnotVector, points: Vec<DVec4>) -> Result<Self, CurveError> {
        if degree == 0 || degree > MAX_DEGREE {
            return Err(CurveError::Degree {
                degree,
                max: MAX_DEGREE,
            });
        }
        let expected = points.len() + degree + 1;
        if knots.0.len() != expected || points.len() <= degree {
            return Err(CurveError::KnotCount {
                knots: knots.0.len(),
                points: points.len(),
                degree,
                expected: expected.max(2 * degree + 2),
            });
        }
        if let Some(index) = points.iter().position(|p| !p.is_finite()) {
            return Err(CurveError::NotFinite {
                what: "control point",
                index,
            });
        }
        if let Some(index) = points.iter().position(|p| p.w <= 0.0) {
            return Err(CurveError::Weight {
                index,
                weight: points[index].w,
                rule: "weights must be positive",
            });
        }
        Ok(Self {
            degree,
            knots: knots.0,
            points,
        })
    }

    /// A spline from parts already known to be valid (a surface's row or column).
    pub(crate) fn from_parts(degree: usize, knots: Vec<f64>, points: Vec<DVec4>) -> Self {
        Self {
            degree,
            knots,
            points,
        }
    }

    /// The derivative `Q'(u)` of the homogeneous curve.
    pub fn homogeneous_derivative(&self, u: f64) -> DVec4 {
        match self.derivative_spline() {
            Some(d) => d.homogeneous_at(u),
            None => {
                let s = self.span(u);
                let den = self.knots[s + 1] - self.knots[s];
                (self.points[s] - self.points[s - 1]) / den.max(f64::MIN_POSITIVE)
            }
        }
    }

    /// A polynomial spline (all weights 1).
    pub fn polynomial(
        degree: usize,
        knots: KnotVector,
        points: &[DVec3],
    ) -> Result<Self, CurveError> {
        Self::new(
            degree,
            knots,
            points.iter().map(|p| p.extend(1.0)).collect(),
        )
    }

    /// The degree.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The homogeneous control points.
    pub fn points(&self) -> &[DVec4] {
        &self.points
    }

    /// The parameter domain `[u_k, u_{n+1}]`.
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[self.degree], self.knots[self.points.len()])
    }

    /// The span `s` of `u` (clamped into the domain): the largest `k ≤ s ≤ n` with
    /// `u_s ≤ u < u_{s+1}`; at the domain's end, the last non-empty span.
    fn span(&self, u: f64) -> usize {
        let (k, n) = (self.degree, self.points.len() - 1);
        let (lo, hi) = self.domain();
        let u = u.clamp(lo, hi);
        if u >= hi {
            return (k..=n)
                .rev()
                .find(|&s| self.knots[s] < self.knots[s + 1])
                .unwrap_or(n);
        }
        (k..=n).rev().find(|&s| self.knots[s] <= u).unwrap_or(k)
    }

    /// The homogeneous point at `u` by de Boor's algorithm (§IX.5).
    pub fn homogeneous_at(&self, u: f64) -> DVec4 {
        let k = self.degree;
        let s = self.span(u);
        let (lo, hi) = self.domain();
        let u = u.clamp(lo, hi);
        let mut r: Vec<DVec4> = (0..=k).map(|l| self.points[s - k + l]).collect();
        for j in 1..=k {
            for l in 0..=k - j {
                let i = s - k + j + l;
                let den = self.knots[s + l + 1] - self.knots[i];
                let alpha = if den > 0.0 {
                    (u - self.knots[i]) / den
                } else {
                    0.0
                };
                r[l] = r[l].lerp(r[l + 1], alpha);
            }
        }
        r[0]
    }

    /// The point at `u`.
    pub fn point(&self, u: f64) -> DVec3 {
        super::project(self.homogeneous_at(u))
    }

    /// The derivative spline of the homogeneous curve (IX.24): degree `k − 1`, control points
    /// `k (p_i − p_{i−1}) / (u_{i+k} − u_i)` on knots `u_1 … u_{ℓ−1}`; `None` for degree 1,
    /// whose derivative is constant on each span.
    pub fn derivative_spline(&self) -> Option<BSpline> {
        let k = self.degree;
        if k < 2 {
            return None;
        }
        let points = (1..self.points.len())
            .map(|i| {
                let den = self.knots[i + k] - self.knots[i];
                if den > 0.0 {
                    (self.points[i] - self.points[i - 1]) * (k as f64 / den)
                } else {
                    DVec4::ZERO
                }
            })
            .collect();
        Some(BSpline {
            degree: k - 1,
            knots: self.knots[1..self.knots.len() - 1].to_vec(),
            points,
        })
    }

    /// The derivative `r'(u)` (quotient rule for a rational spline; degree-1 splines by
    /// their constant piece).
    pub fn derivative(&self, u: f64) -> DVec3 {
        let q = self.homogeneous_at(u);
        let d = self.homogeneous_derivative(u);
        (d.truncate() * q.w - q.truncate() * d.w) / (q.w * q.w)
    }

    /// The same curve with knot `u` inserted once (Böhm, §IX.8); `u` inside the domain.
    pub fn insert_knot(&self, u: f64) -> BSpline {
        let k = self.degree;
        let s = self.span(u);
        let mut points = Vec::with_capacity(self.points.len() + 1);
        for i in 0..=self.points.len() {
            let p = if i + k <= s {
                self.points[i]
            } else if i > s {
                self.points[i - 1]
            } else {
                let den = self.knots[i + k] - self.knots[i];
                let a = if den > 0.0 {
                    (u - self.knots[i]) / den
                } else {
                    0.0
                };
                self.points[i - 1] * (1.0 - a) + self.points[i] * a
            };
            points.push(p);
        }
        let mut knots = self.knots.clone();
        knots.insert(s + 1, u);
        BSpline {
            degree: k,
            knots,
            points,
        }
    }

    /// The Bézier pieces of the curve over its domain: every interior knot inserted up to
    /// multiplicity `k`, the end knots clamped first.
    pub fn to_bezier(&self) -> Vec<BezierCurve> {
        let k = self.degree;
        let (lo, hi) = self.domain();
        let mut curve = self.clone();
        let multiplicity = |c: &BSpline, u: f64| c.knots.iter().filter(|&&x| x == u).count();
        let mut interior: Vec<f64> = self
            .knots
            .iter()
            .copied()
            .filter(|&u| u > lo && u < hi)
            .collect();
        interior.dedup();
        for &u in std::iter::once(&lo)
            .chain(&interior)
            .chain(std::iter::once(&hi))
        {
            let target = if u == lo || u == hi { k + 1 } else { k };
            while multiplicity(&curve, u) < target {
                curve = curve.insert_knot(u);
            }
        }
        // A knot of multiplicity k + 1 at indices a..=a+k puts the curve at p_a there; each
        // piece is then k + 1 points, sharing its end points with the next.
        let start = curve.knots.iter().position(|&u| u == lo).unwrap_or(0);
        (0..=interior.len())
            .map(|p| BezierCurve {
                points: curve.points[start + p * k..=start + p * k + k].to_vec(),
            })
            .collect()
    }

    /// The Cox–de Boor basis `N_{i,k+1}(u)` of every control point (§IX), for checks.
    pub fn basis(&self, u: f64) -> Vec<f64> {
        let n = self.points.len();
        let s = self.span(u);
        let mut out = vec![0.0; n];
        for (i, o) in out.iter_mut().enumerate() {
            *o = cox_de_boor(&self.knots, i, self.degree, u, s);
        }
        out
    }
}

/// `N_{i,k+1}(u)`, with `s` the span of `u` (the interval basis is 1 on span `s` only).
fn cox_de_boor(knots: &[f64], i: usize, k: usize, u: f64, s: usize) -> f64 {
    if k == 0 {
        return f64::from(i == s);
    }
    let term = |a: usize, b: usize, num: f64| -> f64 {
        let den = knots[b] - knots[a];
        if den > 0.0 {
            num / den
        } else {
            0.0
        }
    };
    term(i, i + k, u - knots[i]) * cox_de_boor(knots, i, k - 1, u, s)
        + term(i + 1, i + k + 1, knots[i + k + 1] - u) * cox_de_boor(knots, i + 1, k - 1, u, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clamped_cubic() -> BSpline {
        let p = [
            (0.0, 0.0),
            (1.0, 2.0),
            (3.0, 3.0),
            (5.0, 1.0),
            (6.0, -1.0),
            (8.0, 0.0),
        ];
        let knots = KnotVector::new(vec![0., 0., 0., 0., 1., 2., 3., 3., 3., 3.]).unwrap();
        BSpline::polynomial(3, knots, &p.map(|(x, y)| DVec3::new(x, y, 0.0))).unwrap()
    }

    fn close(a: DVec3, b: [f64; 2]) -> bool {
        (a.x - b[0]).abs() < 1e-6 && (a.y - b[1]).abs() < 1e-6
    }

    #[test]
    fn de_boor_evaluates_the_clamped_cubic_of_the_course() {
        let c = clamped_cubic();
        assert!(close(c.point(0.5), [1.479167, 1.989583]));
        assert!(close(c.point(1.5), [3.96875, 1.90625]));
        assert!(close(c.point(2.0), [4.916667, 0.833333]));
        assert!(close(c.point(3.0), [8.0, 0.0]));
        assert!(close(c.point(0.0), [0.0, 0.0]));
        let b = c.basis(1.5);
        let want = [0.0, 1.0 / 32.0, 15.0 / 32.0, 15.0 / 32.0, 1.0 / 32.0, 0.0];
        assert!(
            b.iter().zip(want).all(|(x, y)| (x - y).abs() < 1e-12),
            "{b:?}"
        );
        assert!(close(c.derivative(1.5), [2.0625, -1.6875]));
    }

    #[test]
    fn uniform_quadratics_follow_example_ix_9() {
        let p: Vec<DVec3> = (0..5)
            .map(|i| DVec3::new(i as f64, (i * i) as f64, 0.0))
            .collect();
        let knots = KnotVector::new((0..8).map(f64::from).collect()).unwrap();
        let c = BSpline::polynomial(2, knots, &p).unwrap();
        let want = p[0] / 8.0 + p[1] * 0.75 + p[2] / 8.0;
        assert!((c.point(2.5) - want).length() < 1e-12);
        assert!((c.point(2.0) - (p[0] + p[1]) / 2.0).length() < 1e-12);
    }

    #[test]
    fn knot_insertion_leaves_the_curve_unchanged_and_makes_bezier_pieces() {
        let c = clamped_cubic();
        let d = c.insert_knot(1.5);
        assert_eq!(d.knots(), &[0., 0., 0., 0., 1., 1.5, 2., 3., 3., 3., 3.]);
        let want = [
            [0., 0.],
            [1., 2.],
            [2.5, 2.75],
            [4., 2.],
            [5.25, 0.5],
            [6., -1.],
            [8., 0.],
        ];
        assert!(d
            .points()
            .iter()
            .zip(want)
            .all(|(p, w)| close(p.truncate(), w)));
        for i in 0..=30 {
            let u = i as f64 / 10.0;
            assert!((c.point(u) - d.point(u)).length() < 1e-12, "at {u}");
        }
        let pieces = c.to_bezier();
        assert_eq!(pieces.len(), 3);
        let all: Vec<DVec3> = std::iter::once(pieces[0].points[0].truncate())
            .chain(
                pieces
                    .iter()
                    .flat_map(|b| b.points[1..].iter().map(|p| p.truncate())),
            )
            .collect();
        let want = [
            [0., 0.],
            [1., 2.],
            [2., 2.5],
            [2.833333, 2.416667],
            [3.666667, 2.333333],
            [4.333333, 1.666667],
            [4.916667, 0.833333],
            [5.5, 0.],
            [6., -1.],
            [8., 0.],
        ];
        assert_eq!(all.len(), want.len());
        assert!(all.iter().zip(want).all(|(p, w)| close(*p, w)), "{all:?}");
        // Each piece is the curve over its knot interval.
        assert!((pieces[1].point(0.5) - c.point(1.5)).length() < 1e-12);
        // An unclamped uniform quadratic too: its domain [2, 5] in three pieces.
        let p: Vec<DVec3> = (0..5)
            .map(|i| DVec3::new(i as f64, (i % 2) as f64, 0.0))
            .collect();
        let uniform = BSpline::polynomial(
            2,
            KnotVector::new((0..8).map(f64::from).collect()).unwrap(),
            &p,
        )
        .unwrap();
        let pieces = uniform.to_bezier();
        assert_eq!(pieces.len(), 3);
        for (i, piece) in pieces.iter().enumerate() {
            for t in [0.0, 0.3, 1.0] {
                let u = 2.0 + i as f64 + t;
                assert!(
                    (piece.point(t) - uniform.point(u)).length() < 1e-12,
                    "piece {i} at {t}"
                );
            }
        }
    }

    #[test]
    fn a_nurbs_circle_lies_on_the_unit_circle() {
        let knots = KnotVector::new(vec![0., 0., 0., 1., 1., 2., 2., 2.]).unwrap();
        let points = vec![
            DVec4::new(0., 1., 0., 1.),
            DVec4::new(1., 0., 0., 0.),
            DVec4::new(0., -1., 0., 1.),
            DVec4::new(-1., 0., 0., 0.),
            DVec4::new(0., 1., 0., 1.),
        ];
        // Zero weights are points at infinity: allowed in a homogeneous net only where the
        // neighbours carry the curve; ashlight's validation asks for positive ones, so the
        // course's circle is written with the middle points as weight-√2/2 corners.
        assert!(BSpline::new(2, knots.clone(), points).is_err());
        let circle = super::super::unit_circle();
        for i in 0..=400 {
            let r = circle.point(i as f64 / 100.0).length();
            assert!((r - 1.0).abs() < 1e-9, "radius {r}");
        }
    }

    #[test]
    fn broken_splines_are_refused_with_the_rule_they_break() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::ONE];
        let e = KnotVector::new(vec![0., 1., 0.5]).unwrap_err();
        assert!(e.to_string().contains("must not decrease"), "{e}");
        let knots = KnotVector::new(vec![0., 0., 0., 1., 1., 1.]).unwrap();
        let e = BSpline::polynomial(2, knots.clone(), &p).unwrap_err();
        assert!(
            e.to_string()
                .contains("6 knots for 4 control points of degree 2: needs 7"),
            "{e}"
        );
        let e = BSpline::polynomial(0, knots.clone(), &p).unwrap_err();
        assert!(e.to_string().contains("degree 0 is outside"), "{e}");
        let e = BSpline::new(
            2,
            KnotVector::new(vec![0., 0., 0., 0.5, 1., 1., 1.]).unwrap(),
            vec![DVec4::new(0., 0., 0., -1.); 4],
        )
        .unwrap_err();
        assert!(e.to_string().contains("weights must be positive"), "{e}");
    }
}
