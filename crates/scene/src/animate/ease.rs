//! Ease-in and ease-out (chapter XIII §2): a Hermite curve that starts with a velocity and
//! comes to rest on a fixed target, and the step filters that chase a moving one
//! (docs/animation.md §5).

/// The Hermite basis `H0 = 2x³−3x²+1`, `H1 = x³−2x²+x`, `H2 = x³−x²`, `H3 = −2x³+3x²` at `x`.
pub fn hermite_basis(x: f64) -> [f64; 4] {
    let (x2, x3) = (x * x, x * x * x);
    [
        2.0 * x3 - 3.0 * x2 + 1.0,
        x3 - 2.0 * x2 + x,
        x3 - x2,
        -2.0 * x3 + 3.0 * x2,
    ]
}

/// Motion from `p0` with velocity `v0` at `u0` to rest at `p1` at `u1`:
/// `q(u) = p0 J0(u) + (u1 − u0) v0 J1(u) + p1 J3(u)` with `J_i(u) = H_i((u − u0)/(u1 − u0))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EaseToRest {
    /// Start position.
    pub p0: f64,
    /// Start velocity.
    pub v0: f64,
    /// Target.
    pub p1: f64,
    /// Start time.
    pub u0: f64,
    /// Arrival time (after `u0`).
    pub u1: f64,
}

impl EaseToRest {
    /// The position at time `u` (held at the ends outside `[u0, u1]`).
    pub fn position(&self, u: f64) -> f64 {
        let span = self.u1 - self.u0;
        let x = ((u - self.u0) / span).clamp(0.0, 1.0);
        let h = hermite_basis(x);
        self.p0 * h[0] + span * self.v0 * h[1] + self.p1 * h[3]
    }

    /// The velocity `q'(u)` inside `[u0, u1]`.
    pub fn velocity(&self, u: f64) -> f64 {
        let span = self.u1 - self.u0;
        let x = ((u - self.u0) / span).clamp(0.0, 1.0);
        // Derivatives of H0, H1, H3 with respect to x, over du/dx = span.
        let (d0, d1, d3) = (
            6.0 * x * x - 6.0 * x,
            3.0 * x * x - 4.0 * x + 1.0,
            -6.0 * x * x + 6.0 * x,
        );
        (self.p0 * d0 + span * self.v0 * d1 + self.p1 * d3) / span
    }
}

/// Chasing a moving target with a fixed step: `c_{i+1} = (1−α) c_i + α t_{i+1}`.
pub fn chase(c0: f64, alpha: f64, targets: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut c = c0;
    targets
        .into_iter()
        .map(|t| {
            c = (1.0 - alpha) * c + alpha * t;
            c
        })
        .collect()
}

/// Chasing with inertia: `c_{i+1} = (1−α)(2 c_i − c_{i−1}) + α t_{i+1}`, starting from
/// `c_{−1} = c_0 = c0` (it overshoots, then settles).
pub fn chase_with_inertia(c0: f64, alpha: f64, targets: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let (mut prev, mut c) = (c0, c0);
    targets
        .into_iter()
        .map(|t| {
            let next = (1.0 - alpha) * (2.0 * c - prev) + alpha * t;
            (prev, c) = (c, next);
            c
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn easing_to_rest_follows_the_courses_example() {
        let e = EaseToRest {
            p0: 0.0,
            v0: 2.0,
            p1: 1.0,
            u0: 0.0,
            u1: 2.0,
        };
        for (u, want) in [(0.0, 0.0), (1.0, 1.0), (2.0, 1.0)] {
            assert!((e.position(u) - want).abs() < 1e-12, "q({u})");
        }
        assert!((e.velocity(0.0) - 2.0).abs() < 1e-12);
        assert!(e.velocity(2.0).abs() < 1e-12);
    }

    #[test]
    fn chasing_a_fixed_target_halves_the_gap_and_inertia_overshoots() {
        let c = chase(0.0, 0.5, [1.0; 4]);
        assert_eq!(c, vec![0.5, 0.75, 0.875, 0.9375]);
        let c = chase_with_inertia(0.0, 0.5, [1.0; 6]);
        assert_eq!(c, vec![0.5, 1.0, 1.25, 1.25, 1.125, 1.0]);
    }
}
