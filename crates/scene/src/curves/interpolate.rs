//! Interpolating splines (docs/curves.md §7, §VIII.15): cubic Bézier segments through given
//! points — Catmull–Rom (uniform knots), Overhauser with Bessel tangents (any increasing
//! knots, e.g. chord length), and Kochanek–Bartels (tension, continuity, bias).

use super::{BezierCurve, CurveError};
use glam::DVec3;

/// The cubic Bézier segments of the Catmull–Rom spline through `points`: segment
/// `p_i → p_{i+1}` for `i = 1..m−2` has control points `p_i, p_i + l_i/3, p_{i+1} − l_{i+1}/3,
/// p_{i+1}` with `l_i = (p_{i+1} − p_{i−1})/2`. The end points are not interpolated (repeat
/// them for that). At least four points.
pub fn catmull_rom(points: &[DVec3]) -> Result<Vec<BezierCurve>, CurveError> {
    tcb(points, Tcb::default())
}

/// Kochanek–Bartels parameters (§VIII.15.3); all zero is Catmull–Rom.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tcb {
    /// Tension `t`: 1 makes the tangents zero.
    pub tension: f64,
    /// Continuity `c`: non-zero gives corners.
    pub continuity: f64,
    /// Bias `b`: towards the incoming (positive) or outgoing (negative) chord.
    pub bias: f64,
}

/// The cubic segments of the TCB spline through `points` (at least four; the first and last
/// only shape the ends): `Dq_i^∓ = (1−t)[(1∓c)(1+b) v_{i−½} + (1±c)(1−b) v_{i+½}]/2` with
/// `v_{i−½} = p_i − p_{i−1}`, then `p_i^± = p_i ± Dq_i^±/3`.
pub fn tcb(points: &[DVec3], k: Tcb) -> Result<Vec<BezierCurve>, CurveError> {
    if points.len() < 4 {
        return Err(CurveError::TooFewPoints {
            given: points.len(),
            needed: 4,
        });
    }
    let Tcb {
        tension: t,
        continuity: c,
        bias: b,
    } = k;
    let incoming = |i: usize| {
        let (before, after) = (points[i] - points[i - 1], points[i + 1] - points[i]);
        (before * ((1.0 - c) * (1.0 + b)) + after * ((1.0 + c) * (1.0 - b))) * ((1.0 - t) / 2.0)
    };
    let outgoing = |i: usize| {
        let (before, after) = (points[i] - points[i - 1], points[i + 1] - points[i]);
        (before * ((1.0 + c) * (1.0 + b)) + after * ((1.0 - c) * (1.0 - b))) * ((1.0 - t) / 2.0)
    };
    (1..points.len() - 2)
        .map(|i| {
            let (a, d) = (points[i], points[i + 1]);
            BezierCurve::new(&[a, a + outgoing(i) / 3.0, d - incoming(i + 1) / 3.0, d])
        })
        .collect()
}

/// An Overhauser spline: the handles of its inner points and its segments.
#[derive(Clone, Debug, PartialEq)]
pub struct Overhauser {
    /// Per inner point `p_i` (`i = 1..m−1`), its handles `(p_i^−, p_i^+)`.
    pub handles: Vec<(DVec3, DVec3)>,
    /// The cubic segments between consecutive inner points.
    pub segments: Vec<BezierCurve>,
}

/// The Overhauser spline through `points` at non-decreasing `knots` (one each): Bessel
/// tangents `v_i = ((u_{i+1} − u_i) v_{i−½} + (u_i − u_{i−1}) v_{i+½}) / (u_{i+1} − u_{i−1})`
/// with `v_{i+½} = (p_{i+1} − p_i)/(u_{i+1} − u_i)`, handles `p_i^− = p_i − (u_i − u_{i−1})
/// v_i/3` and `p_i^+ = p_i + (u_{i+1} − u_i) v_i/3`; segment `i` runs `p_i, p_i^+, p_{i+1}^−,
/// p_{i+1}`. At least three points.
pub fn overhauser(points: &[DVec3], knots: &[f64]) -> Result<Overhauser, CurveError> {
    if points.len() < 3 || knots.len() != points.len() {
        return Err(CurveError::TooFewPoints {
            given: points.len().min(knots.len()),
            needed: 3,
        });
    }
    super::KnotVector::new(knots.to_vec())?;
    let chord = |i: usize| {
        let du = knots[i + 1] - knots[i];
        if du > 0.0 {
            (points[i + 1] - points[i]) / du
        } else {
            DVec3::ZERO
        }
    };
    let handles: Vec<(DVec3, DVec3)> = (1..points.len() - 1)
        .map(|i| {
            let (before, after) = (knots[i] - knots[i - 1], knots[i + 1] - knots[i]);
            let span = knots[i + 1] - knots[i - 1];
            let v = if span > 0.0 {
                (chord(i - 1) * after + chord(i) * before) / span
            } else {
                DVec3::ZERO
            };
            (
                points[i] - v * (before / 3.0),
                points[i] + v * (after / 3.0),
            )
        })
        .collect();
    let segments = handles
        .windows(2)
        .enumerate()
        .map(|(j, h)| {
            let i = j + 1;
            BezierCurve::new(&[points[i], h[0].1, h[1].0, points[i + 1]])
        })
        .collect::<Result<_, _>>()?;
    Ok(Overhauser { handles, segments })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> DVec3 {
        DVec3::new(x, y, 0.0)
    }

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).abs().max_element() < 1e-6
    }

    #[test]
    fn catmull_rom_follows_the_courses_example() {
        let segments = catmull_rom(&[p(0., 0.), p(1., 0.), p(3., 2.), p(4., 2.)]).unwrap();
        assert_eq!(segments.len(), 1);
        let c: Vec<DVec3> = segments[0].points.iter().map(|q| q.truncate()).collect();
        let want = [p(1., 0.), p(1.5, 1. / 3.), p(2.5, 5. / 3.), p(3., 2.)];
        assert!(c.iter().zip(want).all(|(a, b)| close(*a, b)));
        assert!(close(segments[0].point(0.5), p(2., 1.)));
        assert!(close(segments[0].point(0.3), p(1.558, 0.516)));
        assert!(catmull_rom(&[p(0., 0.), p(1., 0.), p(2., 0.)]).is_err());
    }

    #[test]
    fn overhauser_tangents_follow_exercise_viii_23() {
        let pts = [p(0., 0.), p(0., 0.), p(10., 0.), p(10., 1.), p(10., 1.)];
        let Overhauser { handles, segments } = overhauser(&pts, &[0., 1., 2., 2.1, 3.1]).unwrap();
        let want = [
            (p(-5. / 3., 0.), p(5. / 3., 0.)),
            (p(9.696970, -3.030303), p(10.030303, 0.303030)),
            (p(10., 0.696970), p(10., 4.030303)),
        ];
        for (h, w) in handles.iter().zip(want) {
            assert!(close(h.0, w.0) && close(h.1, w.1), "{h:?}");
        }
        assert_eq!(segments.len(), 2);
        assert!(close(segments[0].point(1.0), p(10., 0.)));
        assert!(
            overhauser(&pts, &[0., 2., 1., 3., 4.]).is_err(),
            "decreasing knots"
        );
    }

    #[test]
    fn full_tension_flattens_the_tangents() {
        let pts = [p(0., 0.), p(1., 0.), p(3., 2.), p(4., 2.)];
        let taut = tcb(
            &pts,
            Tcb {
                tension: 1.0,
                ..Tcb::default()
            },
        )
        .unwrap();
        assert!(close(taut[0].points[1].truncate(), p(1., 0.)));
        assert!(close(taut[0].points[2].truncate(), p(3., 2.)));
    }
}
