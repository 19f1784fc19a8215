//! [`CurveError`]: curve and surface data that breaks a rule, named.

/// A curve or surface that cannot be built as given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// The knots decrease somewhere.
    #[error("knot {index} ({value}) is smaller than the knot before it ({previous}): knots must not decrease")]
    DecreasingKnots {
        /// Where.
        index: usize,
        /// Its value.
        value: f64,
        /// The knot before it.
        previous: f64,
    },
    /// The knot count is not control points + degree + 1.
    #[error("{knots} knots for {points} control points of degree {degree}: needs {expected}")]
    KnotCount {
        /// Knots given.
        knots: usize,
        /// Control points given.
        points: usize,
        /// The degree.
        degree: usize,
        /// Knots needed.
        expected: usize,
    },
    /// Degree 0 or above [`super::MAX_DEGREE`].
    #[error("degree {degree} is outside 1..={max}")]
    Degree {
        /// The degree given.
        degree: usize,
        /// The largest supported.
        max: usize,
    },
    /// A weight the curve cannot take (negative or not finite; zero for a NURBS curve).
    #[error("control point {index} has weight {weight}: {rule}")]
    Weight {
        /// Which point.
        index: usize,
        /// Its weight.
        weight: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// A control point or knot that is not finite.
    #[error("{what} {index} is not finite")]
    NotFinite {
        /// "control point" or "knot".
        what: &'static str,
        /// Which.
        index: usize,
    },
    /// Too few points (an interpolating spline needs at least two, a curve one).
    #[error("{given} points given; at least {needed} are needed")]
    TooFewPoints {
        /// Points given.
        given: usize,
        /// The least allowed.
        needed: usize,
    },
}
