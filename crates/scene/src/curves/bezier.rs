//! Bézier curves (docs/curves.md §1–§2): de Casteljau's algorithm for the point, the
//! tangent and the subdivision; the flatness test; degree elevation; the Hermite form; and
//! rational curves (homogeneous de Casteljau, then the quotient rule), which draw conics
//! exactly.

use super::CurveError;
use glam::{DVec3, DVec4};

/// A Bézier curve of degree `points.len() − 1` over homogeneous control points (`w = 1`
/// for a polynomial curve).
#[derive(Clone, Debug, PartialEq)]
pub struct BezierCurve {
    /// The control points `⟨w·p, w⟩`.
    pub points: Vec<DVec4>,
}

/// The de Casteljau triangle at `u`: level `r` holds `k + 1 − r` points.
fn de_casteljau(points: &[DVec4], u: f64) -> Vec<Vec<DVec4>> {
    let mut levels = vec![points.to_vec()];
    while levels.last().is_some_and(|l| l.len() > 1) {
        let prev = levels.last().map(Vec::as_slice).unwrap_or_default();
        let next = prev.windows(2).map(|w| w[0].lerp(w[1], u)).collect();
        levels.push(next);
    }
    levels
}

impl BezierCurve {
    /// A polynomial curve through control points `points` (`w = 1`); at least one.
    pub fn new(points: &[DVec3]) -> Result<Self, CurveError> {
        Self::homogeneous(points.iter().map(|p| p.extend(1.0)).collect())
    }

    /// A curve over homogeneous control points (rational where the weights differ); at
    /// least one, all finite.
    pub fn homogeneous(points: Vec<DVec4>) -> Result<Self, CurveError> {
        if points.is_empty() {
            return Err(CurveError::TooFewPoints {
                given: 0,
                needed: 1,
            });
        }
        if let Some(index) = points.iter().position(|p| !p.is_finite()) {
            return Err(CurveError::NotFinite {
                what: "control point",
                index,
            });
        }
        Ok(Self { points })
    }

    /// The degree `k`.
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// The homogeneous point `Q(u)` and derivative `Q'(u)` by de Casteljau:
    /// `Q' = k (p_1^(k−1) − p_0^(k−1))`.
    pub fn homogeneous_at(&self, u: f64) -> (DVec4, DVec4) {
        let levels = de_casteljau(&self.points, u);
        let point = levels[self.degree()][0];
        let tangent = match self.degree() {
            0 => DVec4::ZERO,
            k => (levels[k - 1][1] - levels[k - 1][0]) * k as f64,
        };
        (point, tangent)
    }

    /// The point `r(u)` (divided by its weight).
    pub fn point(&self, u: f64) -> DVec3 {
        let (q, _) = self.homogeneous_at(u);
        q.truncate() / q.w
    }

    /// The derivative `r'(u)`, by the quotient rule (VIII.22):
    /// `(Q'_xyz Q_w − Q_xyz Q'_w) / Q_w²`.
    pub fn derivative(&self, u: f64) -> DVec3 {
        let (q, d) = self.homogeneous_at(u);
        (d.truncate() * q.w - q.truncate() * d.w) / (q.w * q.w)
    }

    /// The two halves at `u0` (Theorem VIII.12): the left `q(u0·u)`, the right
    /// `q(u0 + (1 − u0) u)`.
    pub fn subdivide(&self, u0: f64) -> (BezierCurve, BezierCurve) {
        let levels = de_casteljau(&self.points, u0);
        let k = self.degree();
        let left = (0..=k).map(|r| levels[r][0]).collect();
        let right = (0..=k).map(|r| levels[k - r][r]).collect();
        (Self { points: left }, Self { points: right })
    }

    /// The blossom (polar form) `f(u_1, …, u_k)`: de Casteljau with parameter `u_r` at level
    /// `r` (§VIII.7). Symmetric, affine in each argument, `f(u, …, u) = Q(u)`, and
    /// `f(0, …, 0, 1, …, 1)` with `i` ones is control point `i`. `args` holds `k` values.
    pub fn blossom(&self, args: &[f64]) -> DVec4 {
        let mut level = self.points.clone();
        for &u in args.iter().take(self.degree()) {
            level = level.windows(2).map(|w| w[0].lerp(w[1], u)).collect();
        }
        level[0]
    }

    /// The same curve one degree higher (§VIII.9).
    pub fn elevated(&self) -> BezierCurve {
        Self {
            points: elevate_degree(&self.points),
        }
    }
}

/// Degree elevation (§VIII.9): `p̂_0 = p_0`, `p̂_{k+1} = p_k`,
/// `p̂_i = (i/(k+1)) p_{i−1} + ((k−i+1)/(k+1)) p_i`.
pub fn elevate_degree(points: &[DVec4]) -> Vec<DVec4> {
    let k = points.len().saturating_sub(1);
    let n = (k + 1) as f64;
    (0..=k + 1)
        .map(|i| match i {
            0 => points[0],
            _ if i == k + 1 => points[k],
            _ => points[i - 1] * (i as f64 / n) + points[i] * ((k + 1 - i) as f64 / n),
        })
        .collect()
}

/// Whether the control polygon is within a factor `1 + delta` of its chord (§VIII.3):
/// `Σ|p_{i+1} − p_i| ≤ (1 + δ)|p_k − p_0|`, on the projected points.
pub fn is_flat(points: &[DVec3], delta: f64) -> bool {
    let length: f64 = points.windows(2).map(|w| w[0].distance(w[1])).sum();
    let chord = match (points.first(), points.last()) {
        (Some(a), Some(b)) => a.distance(*b),
        _ => 0.0,
    };
    length <= (1.0 + delta) * chord
}

/// The Bézier control points of the Hermite segment with `q(0) = a`, `q'(0) = b`,
/// `q'(1) = c`, `q(1) = d` (§VIII.5): `a, a + b/3, d − c/3, d`.
pub fn hermite_to_bezier(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> [DVec3; 4] {
    [a, a + b / 3.0, d - c / 3.0, d]
}

impl BezierCurve {
    /// The rational curve with control points `points` weighted by `weights` (one each,
    /// `⟨w_i p_i, w_i⟩`, §VIII.12); weights must be finite and not negative (zero is a point
    /// at infinity).
    pub fn rational(points: &[DVec3], weights: &[f64]) -> Result<BezierCurve, CurveError> {
        if let Some(index) = weights.iter().position(|w| !w.is_finite() || *w < 0.0) {
            return Err(CurveError::Weight {
                index,
                weight: weights[index],
                rule: "weights must not be negative",
            });
        }
        BezierCurve::homogeneous(
            points
                .iter()
                .zip(weights)
                .map(|(p, w)| super::weighted(*p, *w))
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn close(a: DVec3, b: [f64; 2]) -> bool {
        (a.truncate() - DVec2::from(b)).abs().max_element() < 1e-6 && a.z.abs() < 1e-12
    }

    fn example() -> BezierCurve {
        let p = [(0.0, 1.0), (1.0, 2.0), (4.0, 0.0), (3.0, 0.0)];
        BezierCurve::new(&p.map(|(x, y)| DVec3::new(x, y, 0.0))).unwrap()
    }

    #[test]
    fn de_casteljau_gives_the_point_and_tangent_of_exercise_viii_1() {
        let c = example();
        assert!(close(c.point(0.5), [2.25, 0.875]));
        assert!(close(c.derivative(0.5), [4.5, -2.25]));
        assert!(close(c.point(0.75), [3.09375, 0.296875]));
        assert!(close(c.derivative(0.75), [1.875, -2.0625]));
        assert!(close(c.derivative(0.0), [3.0, 3.0]));
        assert!(close(c.derivative(1.0), [-3.0, 0.0]));
    }

    #[test]
    fn subdivision_halves_the_curve_and_flatness_says_it_is_not_flat() {
        let (left, right) = example().subdivide(0.5);
        let l: Vec<DVec3> = left.points.iter().map(|p| p.truncate()).collect();
        let want = [[0.0, 1.0], [0.5, 1.5], [1.5, 1.25], [2.25, 0.875]];
        assert!(l.iter().zip(want).all(|(p, w)| close(*p, w)));
        assert!(close(right.points[1].truncate(), [3.0, 0.5]));
        assert!(close(left.point(0.5), [1.03125, 1.265625]));
        let polygon: Vec<DVec3> = example().points.iter().map(|p| p.truncate()).collect();
        let length: f64 = polygon.windows(2).map(|w| w[0].distance(w[1])).sum();
        assert!((length - 6.019765).abs() < 1e-6);
        assert!(!is_flat(&polygon, 1e-4));
        let line = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
        assert!(is_flat(&line, 1e-4));
    }

    #[test]
    fn the_blossom_is_symmetric_and_gives_points_and_control_points() {
        let c = example();
        for (i, p) in c.points.iter().enumerate() {
            let args: Vec<f64> = (0..3).map(|j| if j < i { 1.0 } else { 0.0 }).collect();
            assert!((c.blossom(&args) - *p).length() < 1e-12);
        }
        let f = |a: f64, b: f64, d: f64| c.blossom(&[a, b, d]);
        assert!((f(0.2, 0.5, 0.9) - f(0.9, 0.2, 0.5)).length() < 1e-12);
        assert!((f(0.3, 0.3, 0.3).truncate() - c.point(0.3)).length() < 1e-12);
        // Affine in each argument.
        let mid = (f(0.1, 0.5, 0.7) + f(0.9, 0.5, 0.7)) * 0.5;
        assert!((f(0.5, 0.5, 0.7) - mid).length() < 1e-12);
    }

    #[test]
    fn degree_elevation_keeps_the_curve() {
        let q = BezierCurve::new(&[
            DVec3::ZERO,
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
        ])
        .unwrap();
        let e = q.elevated();
        let want = [
            [0.0, 0.0],
            [2.0 / 3.0, 4.0 / 3.0],
            [4.0 / 3.0, 4.0 / 3.0],
            [2.0, 0.0],
        ];
        assert!(e
            .points
            .iter()
            .zip(want)
            .all(|(p, w)| close(p.truncate(), w)));
        assert!(close(q.point(0.3), [0.6, 0.84]) && close(e.point(0.3), [0.6, 0.84]));
    }

    #[test]
    fn rational_quadratics_draw_exact_circles() {
        // The semicircle of Theorem VIII.14.
        let half = BezierCurve::homogeneous(vec![
            DVec4::new(0.0, 1.0, 0.0, 1.0),
            DVec4::new(1.0, 0.0, 0.0, 0.0),
            DVec4::new(0.0, -1.0, 0.0, 1.0),
        ])
        .unwrap();
        let (q, _) = half.homogeneous_at(0.25);
        assert!((q - DVec4::new(0.375, 0.5, 0.0, 0.625)).abs().max_element() < 1e-12);
        assert!(close(half.point(0.25), [0.6, 0.8]));
        assert!(close(half.point(0.5), [1.0, 0.0]));
        assert!(close(half.derivative(0.0), [2.0, 0.0]));
        assert!(close(half.derivative(0.5), [0.0, -4.0]));
        // The quarter circle of Exercise VIII.13.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let pts = [DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        let quarter = BezierCurve::rational(&pts, &[1.0, h, 1.0]).unwrap();
        assert!(close(quarter.point(0.5), [h, h]));
        assert!(close(quarter.point(0.25), [0.929788, 0.368095]));
        for i in 0..=100 {
            assert!((quarter.point(i as f64 / 100.0).length() - 1.0).abs() < 1e-12);
        }
        // A 120° arc (Exercise VIII.14): middle point (0, 2) weight 1/2.
        let s = 3f64.sqrt() / 2.0;
        let arc = BezierCurve::rational(
            &[
                DVec3::new(s, 0.5, 0.0),
                DVec3::new(0.0, 2.0, 0.0),
                DVec3::new(-s, 0.5, 0.0),
            ],
            &[1.0, 0.5, 1.0],
        )
        .unwrap();
        assert!(close(arc.point(0.5), [0.0, 1.0]));
        assert!(BezierCurve::rational(&pts, &[1.0, -1.0, 1.0]).is_err());
    }

    #[test]
    fn the_hermite_form_is_a_cubic_bezier() {
        let [a, b, c, d] = hermite_to_bezier(
            DVec3::ZERO,
            DVec3::new(3.0, 0.0, 0.0),
            DVec3::new(0.0, 3.0, 0.0),
            DVec3::ONE,
        );
        let curve = BezierCurve::new(&[a, b, c, d]).unwrap();
        assert!((curve.derivative(0.0) - DVec3::new(3.0, 0.0, 0.0)).length() < 1e-12);
        assert!((curve.derivative(1.0) - DVec3::new(0.0, 3.0, 0.0)).length() < 1e-12);
    }
}
