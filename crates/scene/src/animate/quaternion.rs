//! Quaternions in the course's notation (chapter XIII §3.3–§3.7, §V.6): `q = ⟨d; a, b, c⟩ =
//! d + ai + bj + ck`, scalar first, in f64. glTF and glam store `(x, y, z, w)` with `w` the
//! scalar: [`Quaternion::from_glam`] and [`Quaternion::to_glam`] convert, and nothing else
//! does (docs/animation.md §1).

use glam::{DMat3, DQuat, DVec3};

/// A quaternion `d + ai + bj + ck` (not necessarily of unit length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion {
    /// The scalar part.
    pub d: f64,
    /// The `i` component.
    pub a: f64,
    /// The `j` component.
    pub b: f64,
    /// The `k` component.
    pub c: f64,
}

impl Quaternion {
    /// The identity rotation `⟨1; 0, 0, 0⟩`.
    pub const IDENTITY: Quaternion = Quaternion::new(1.0, 0.0, 0.0, 0.0);

    /// `⟨d; a, b, c⟩`.
    pub const fn new(d: f64, a: f64, b: f64, c: f64) -> Self {
        Self { d, a, b, c }
    }

    /// The rotation by `angle` radians about the unit `axis` (right-hand rule):
    /// `⟨cos θ/2; sin θ/2 · u⟩`.
    pub fn from_axis_angle(axis: DVec3, angle: f64) -> Self {
        let (s, c) = (angle / 2.0).sin_cos();
        Self::from_parts(c, axis * s)
    }

    /// `⟨d; u⟩`.
    pub fn from_parts(d: f64, u: DVec3) -> Self {
        Self::new(d, u.x, u.y, u.z)
    }

    /// The vector part `(a, b, c)`.
    pub fn vector(self) -> DVec3 {
        DVec3::new(self.a, self.b, self.c)
    }

    /// The four components in the course's order `(d, a, b, c)`.
    pub fn to_array(self) -> [f64; 4] {
        [self.d, self.a, self.b, self.c]
    }

    /// From glam's `(x, y, z, w)` storage.
    pub fn from_glam(q: DQuat) -> Self {
        Self::new(q.w, q.x, q.y, q.z)
    }

    /// To glam's `(x, y, z, w)` storage.
    pub fn to_glam(self) -> DQuat {
        DQuat::from_xyzw(self.a, self.b, self.c, self.d)
    }

    /// The 4D dot product.
    pub fn dot(self, o: Self) -> f64 {
        self.d * o.d + self.a * o.a + self.b * o.b + self.c * o.c
    }

    /// `|q|`.
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }

    /// `q / |q|` (the identity for the zero quaternion).
    pub fn normalized(self) -> Self {
        let n = self.norm();
        if n > 0.0 && n.is_finite() {
            self.scale(1.0 / n)
        } else {
            Self::IDENTITY
        }
    }

    /// Every component times `s`.
    pub fn scale(self, s: f64) -> Self {
        Self::new(self.d * s, self.a * s, self.b * s, self.c * s)
    }

    /// The conjugate `q* = ⟨d; −u⟩`.
    pub fn conjugate(self) -> Self {
        Self::new(self.d, -self.a, -self.b, -self.c)
    }

    /// `q⁻¹ = q* / |q|²` (`None` for the zero quaternion).
    pub fn inverse(self) -> Option<Self> {
        let n2 = self.dot(self);
        (n2 > 0.0).then(|| self.conjugate().scale(1.0 / n2))
    }

    /// `v` rotated by this (nonzero) quaternion: `q ⟨0; v⟩ q⁻¹` (Theorem XIII.3).
    pub fn rotate(self, v: DVec3) -> DVec3 {
        match self.inverse() {
            Some(inv) => (self * Self::from_parts(0.0, v) * inv).vector(),
            None => v,
        }
    }

    /// `v` rotated by this unit quaternion, the cheaper form: `t = 2 (u × v)`,
    /// `v' = v + d t + u × t`.
    pub fn rotate_unit(self, v: DVec3) -> DVec3 {
        let u = self.vector();
        let t = 2.0 * u.cross(v);
        v + self.d * t + u.cross(t)
    }

    /// The rotation matrix of this unit quaternion (XIII.9).
    pub fn to_matrix(self) -> DMat3 {
        let Self { d, a, b, c } = self;
        // Rows of (XIII.9), written as glam's columns.
        DMat3::from_cols(
            DVec3::new(
                d * d + a * a - b * b - c * c,
                2.0 * (a * b + c * d),
                2.0 * (a * c - b * d),
            ),
            DVec3::new(
                2.0 * (a * b - c * d),
                d * d - a * a + b * b - c * c,
                2.0 * (b * c + a * d),
            ),
            DVec3::new(
                2.0 * (a * c + b * d),
                2.0 * (b * c - a * d),
                d * d - a * a - b * b + c * c,
            ),
        )
    }

    /// The unit quaternion of a rotation matrix, by Shepperd's choice of branch: of
    /// `T = m11 + m22 + m33` and the diagonal, the largest decides which component is found
    /// from a square root and divides the other three — never the trace-only formula, which
    /// divides by `d ≈ 0` near 180° (docs/animation.md §2). Of `q` and `−q` either may come
    /// back.
    pub fn from_matrix(m: DMat3) -> Self {
        // m(i, j): row i, column j, 1-based as in the course.
        let e = |i: usize, j: usize| m.col(j - 1)[i - 1];
        let t = e(1, 1) + e(2, 2) + e(3, 3);
        let candidates = [t, e(1, 1), e(2, 2), e(3, 3)];
        let largest = (0..4)
            .max_by(|&x, &y| candidates[x].total_cmp(&candidates[y]))
            .unwrap_or(0);
        let q = match largest {
            0 => {
                let d = 0.5 * (t + 1.0).max(0.0).sqrt();
                let k = 0.25 / d;
                Self::new(
                    d,
                    (e(3, 2) - e(2, 3)) * k,
                    (e(1, 3) - e(3, 1)) * k,
                    (e(2, 1) - e(1, 2)) * k,
                )
            }
            1 => {
                let a = 0.5 * (2.0 * e(1, 1) - t + 1.0).max(0.0).sqrt();
                let k = 0.25 / a;
                Self::new(
                    (e(3, 2) - e(2, 3)) * k,
                    a,
                    (e(2, 1) + e(1, 2)) * k,
                    (e(1, 3) + e(3, 1)) * k,
                )
            }
            2 => {
                let b = 0.5 * (2.0 * e(2, 2) - t + 1.0).max(0.0).sqrt();
                let k = 0.25 / b;
                Self::new(
                    (e(1, 3) - e(3, 1)) * k,
                    (e(2, 1) + e(1, 2)) * k,
                    b,
                    (e(3, 2) + e(2, 3)) * k,
                )
            }
            _ => {
                let c = 0.5 * (2.0 * e(3, 3) - t + 1.0).max(0.0).sqrt();
                let k = 0.25 / c;
                Self::new(
                    (e(2, 1) - e(1, 2)) * k,
                    (e(1, 3) + e(3, 1)) * k,
                    (e(3, 2) + e(2, 3)) * k,
                    c,
                )
            }
        };
        q.normalized()
    }

    /// Spherical linear interpolation of unit quaternions as rotations (V.32 with the short
    /// path): `y` is negated when `x·y < 0`, so the result turns the short way round.
    pub fn slerp(self, y: Self, alpha: f64) -> Self {
        let y = if self.dot(y) < 0.0 { y.scale(-1.0) } else { y };
        let [d, a, b, c] = slerp_weights(self.to_array(), y.to_array(), alpha, NEAR_PARALLEL_F64);
        Self::new(d, a, b, c)
    }
}

impl std::ops::Add for Quaternion {
    type Output = Self;

    /// Component-wise sum.
    fn add(self, o: Self) -> Self {
        Self::new(self.d + o.d, self.a + o.a, self.b + o.b, self.c + o.c)
    }
}

impl std::ops::Mul for Quaternion {
    type Output = Self;

    /// The product (XIII.6) `⟨d; u⟩⟨e; w⟩ = ⟨de − u·w; d w + e u + u × w⟩`: "apply `o`,
    /// then `self`".
    fn mul(self, o: Self) -> Self {
        let (u, w) = (self.vector(), o.vector());
        Self::from_parts(self.d * o.d - u.dot(w), w * self.d + u * o.d + u.cross(w))
    }
}

/// Below this angle (radians) slerp in f64 falls back to normalised lerp (docs/animation.md §3).
pub const NEAR_PARALLEL_F64: f64 = 1e-9;

/// Below this angle (radians) slerp in f32 falls back to normalised lerp: where
/// `1 − φ²/6` rounds to 1 (§V.6).
pub const NEAR_PARALLEL_F32: f64 = 1e-4;

/// Slerp (V.32) of two unit vectors of any dimension, without the short-path flip:
/// `sin((1−α)φ)/sin φ · x + sin(αφ)/sin φ · y`, the angle found robustly as
/// `φ = atan2(|y − c x|, c)` with `c = x·y`; below `near_parallel` radians the weights are
/// `(1−α, α)` and the result is renormalised.
pub fn slerp_weights<const N: usize>(
    x: [f64; N],
    y: [f64; N],
    alpha: f64,
    near_parallel: f64,
) -> [f64; N] {
    let c: f64 = x.iter().zip(&y).map(|(p, q)| p * q).sum();
    let s = x
        .iter()
        .zip(&y)
        .map(|(p, q)| (q - c * p).powi(2))
        .sum::<f64>()
        .sqrt();
    let phi = s.atan2(c);
    let mut out = [0.0; N];
    if phi < near_parallel {
        for (o, (p, q)) in out.iter_mut().zip(x.iter().zip(&y)) {
            *o = (1.0 - alpha) * p + alpha * q;
        }
        let n = out.iter().map(|v| v * v).sum::<f64>().sqrt();
        if n > 0.0 {
            out.iter_mut().for_each(|v| *v /= n);
        }
        return out;
    }
    let (w0, w1) = (
        ((1.0 - alpha) * phi).sin() / phi.sin(),
        (alpha * phi).sin() / phi.sin(),
    );
    for (o, (p, q)) in out.iter_mut().zip(x.iter().zip(&y)) {
        *o = w0 * p + w1 * q;
    }
    out
}

/// Linear interpolation of two vectors without renormalising (for the comparison of
/// Figure XIII.2).
pub fn lerp<const N: usize>(x: [f64; N], y: [f64; N], alpha: f64) -> [f64; N] {
    let mut out = [0.0; N];
    for (o, (p, q)) in out.iter_mut().zip(x.iter().zip(&y)) {
        *o = (1.0 - alpha) * p + alpha * q;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI, SQRT_2};

    const EPS: f64 = 1e-6;

    fn close(a: [f64; 4], b: [f64; 4], eps: f64) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < eps)
    }

    fn close3(a: DVec3, b: DVec3) -> bool {
        (a - b).abs().max_element() < 1e-12
    }

    fn q1() -> Quaternion {
        Quaternion::new(FRAC_1_SQRT_2, 0.0, FRAC_1_SQRT_2, 0.0)
    }

    fn q2() -> Quaternion {
        Quaternion::new(FRAC_1_SQRT_2, 0.0, 0.0, FRAC_1_SQRT_2)
    }

    #[test]
    fn products_follow_exercise_xiii_4() {
        assert!(close((q1() * q2()).to_array(), [0.5, 0.5, 0.5, 0.5], 1e-12));
        assert!(close(
            (q2() * q1()).to_array(),
            [0.5, -0.5, 0.5, 0.5],
            1e-12
        ));
        let q3 = Quaternion::new(2.0, 0.0, 0.0, 0.0);
        assert!(close(
            (q1() * q3).to_array(),
            [SQRT_2, 0.0, SQRT_2, 0.0],
            1e-12
        ));
        let inv = Quaternion::new(1.0, 0.0, 1.0, 0.0).inverse().unwrap();
        assert!(close(inv.to_array(), [0.5, 0.0, -0.5, 0.0], 1e-12));
        assert!(Quaternion::new(0.0, 0.0, 0.0, 0.0).inverse().is_none());
    }

    #[test]
    fn rotations_of_a_vector_follow_exercise_xiii_9() {
        let v = DVec3::new(1.0, 3.0, 2.0);
        assert!(close3(q1().rotate(v), DVec3::new(2.0, 3.0, -1.0)));
        assert!(close3(q2().rotate(v), DVec3::new(-3.0, 1.0, 2.0)));
        assert!(close3(
            q1().rotate(q2().rotate(v)),
            DVec3::new(2.0, 1.0, 3.0)
        ));
        assert!(close3((q1() * q2()).rotate(v), DVec3::new(2.0, 1.0, 3.0)));
        assert!(close3(q1().rotate_unit(v), q1().rotate(v)));
        // Any nonzero multiple is the same rotation.
        assert!(close3(q1().scale(3.0).rotate(v), q1().rotate(v)));
        let axis = DVec3::new(1.0, 1.0, 1.0).normalize();
        let q = Quaternion::from_axis_angle(axis, 2.0 * PI / 3.0);
        assert!(close(q.to_array(), [0.5, 0.5, 0.5, 0.5], 1e-12));
    }

    #[test]
    fn matrices_follow_xiii_9() {
        let m1 = q1().to_matrix();
        let rows1 = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]];
        let m2 = q2().to_matrix();
        let rows2 = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
        for r in 0..3 {
            assert!(close3(m1.row(r), DVec3::from(rows1[r])));
            assert!(close3(m2.row(r), DVec3::from(rows2[r])));
        }
    }

    #[test]
    fn matrix_to_quaternion_takes_the_robust_branch_near_180_degrees() {
        let x180 = DMat3::from_diagonal(DVec3::new(1.0, -1.0, -1.0));
        assert!(close(
            Quaternion::from_matrix(x180).to_array(),
            [0.0, 1.0, 0.0, 0.0],
            1e-12
        ));
        let z180 = DMat3::from_diagonal(DVec3::new(-1.0, -1.0, 1.0));
        assert!(close(
            Quaternion::from_matrix(z180).to_array(),
            [0.0, 0.0, 0.0, 1.0],
            1e-12
        ));
        let axis = DVec3::new(1.0, 2.0, 3.0).normalize();
        let m = Quaternion::from_axis_angle(axis, 170f64.to_radians()).to_matrix();
        let trace = m.x_axis.x + m.y_axis.y + m.z_axis.z;
        assert!((trace + 0.969616).abs() < EPS, "{trace}");
        let q = Quaternion::from_matrix(m);
        let q = if q.d < 0.0 { q.scale(-1.0) } else { q };
        assert!(close(
            q.to_array(),
            [0.087156, 0.266244, 0.532488, 0.798733],
            EPS
        ));
    }

    /// A small deterministic generator of unit quaternions (xorshift), spread over S³.
    fn random_unit_quaternions(n: usize) -> Vec<Quaternion> {
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..n)
            .map(|_| loop {
                let q = Quaternion::new(next(), next(), next(), next());
                let len = q.norm();
                if len > 0.1 && len <= 1.0 {
                    break q.scale(1.0 / len);
                }
            })
            .collect()
    }

    #[test]
    fn twenty_thousand_random_rotations_round_trip_through_their_matrices() {
        let (mut worst64, mut worst32) = (0.0f64, 0.0f64);
        for q in random_unit_quaternions(20_000) {
            let back = Quaternion::from_matrix(q.to_matrix());
            let err = (back + q.scale(-1.0)).norm().min((back + q).norm());
            worst64 = worst64.max(err);
            // The f32 path: glam's Quat::from_mat3 on the f32 matrix.
            let m32 = q.to_matrix().as_mat3();
            let g = glam::Quat::from_mat3(&m32).as_dquat();
            let g = Quaternion::from_glam(g);
            worst32 = worst32.max((g + q.scale(-1.0)).norm().min((g + q).norm()));
        }
        assert!(worst64 < 1e-14, "f64 round trip error {worst64}");
        assert!(worst32 < 1e-6, "f32 (glam) round trip error {worst32}");
    }

    #[test]
    fn slerp_keeps_constant_speed_where_lerp_does_not() {
        let x = [FRAC_1_SQRT_2, 0.0, FRAC_1_SQRT_2];
        let y = [0.0, 1.0, 0.0];
        let l = lerp(x, y, 1.0 / 3.0);
        assert!(close(
            [l[0], l[1], l[2], 0.0],
            [0.471405, 0.333333, 0.471405, 0.0],
            EPS
        ));
        let norm = l.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((norm - 0.745356).abs() < EPS);
        let s = slerp_weights(x, y, 1.0 / 3.0, NEAR_PARALLEL_F64);
        assert!(close(
            [s[0], s[1], s[2], 0.0],
            [0.612372, 0.5, 0.612372, 0.0],
            EPS
        ));
    }

    #[test]
    fn slerp_takes_the_short_path_and_survives_near_parallel_inputs() {
        let one = Quaternion::IDENTITY;
        let q = Quaternion::from_axis_angle(DVec3::X, FRAC_PI_2);
        let half = [0.923880, 0.382683, 0.0, 0.0];
        assert!(close(one.slerp(q, 0.5).to_array(), half, EPS));
        assert!(close(one.slerp(q.scale(-1.0), 0.5).to_array(), half, EPS));
        // Without the flip: the 270° way round.
        let long = slerp_weights(
            one.to_array(),
            q.scale(-1.0).to_array(),
            0.5,
            NEAR_PARALLEL_F64,
        );
        assert!(close(long, [0.382683, -0.923880, 0.0, 0.0], EPS));
        // Near-parallel: finite, unit, between the two.
        let tiny = Quaternion::from_axis_angle(DVec3::Z, 1e-12);
        let mid = one.slerp(tiny, 0.5);
        assert!(mid.to_array().iter().all(|v| v.is_finite()));
        assert!((mid.norm() - 1.0).abs() < 1e-15);
        assert!(mid.c > 0.0 && mid.c < tiny.c);
    }

    #[test]
    fn glam_slerp_passes_the_same_cases() {
        let one = glam::Quat::IDENTITY;
        let q = glam::Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        for y in [q, -q] {
            let s = one.slerp(y, 0.5);
            let s = [s.w, s.x, s.y, s.z].map(f64::from);
            assert!(close(s, [0.923880, 0.382683, 0.0, 0.0], 1e-6), "{s:?}");
        }
        let tiny = glam::Quat::from_rotation_z(1e-7);
        let s = one.slerp(tiny, 0.5);
        assert!(s.is_finite() && (s.length() - 1.0).abs() < 1e-6);
    }
}
