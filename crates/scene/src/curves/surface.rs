//! Tensor-product rational Bézier patches (docs/curves.md §3, §6): the point and the partial
//! derivatives from the Bernstein basis and its derivative, the quotient rule for rational
//! patches, the unit normal `r_u × r_v` with the course's fallback where a boundary collapses
//! to a point (a pole), and the half surface of revolution of §VIII.14 as one patch.

use super::CurveError;
use glam::{DVec2, DVec3, DVec4};

/// A patch of degree `(ku, kv)` over homogeneous control points, `net[i * (kv + 1) + j]`
/// with `i` along `u` and `j` along `v`.
#[derive(Clone, Debug, PartialEq)]
pub struct RationalPatch {
    /// Degree along `u`.
    pub ku: usize,
    /// Degree along `v`.
    pub kv: usize,
    /// The `(ku + 1)(kv + 1)` control points `⟨w·p, w⟩`.
    pub net: Vec<DVec4>,
}

/// A point of a surface with its partial derivatives and unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point.
    pub point: DVec3,
    /// `∂r/∂u`.
    pub du: DVec3,
    /// `∂r/∂v`.
    pub dv: DVec3,
    /// `normalize(r_u × r_v)`; at a pole, the limit from inside the patch. `None` where the
    /// patch has no tangent plane even there.
    pub normal: Option<DVec3>,
}

/// The Bernstein basis of degree `k` at `t` and its derivative,
/// `B'_i^k = k (B_{i−1}^{k−1} − B_i^{k−1})`.
fn bernstein(k: usize, t: f64) -> (Vec<f64>, Vec<f64>) {
    let lower = bernstein_values(k.saturating_sub(1), t);
    let d = (0..=k)
        .map(|i| {
            if k == 0 {
                return 0.0;
            }
            let left = if i > 0 { lower[i - 1] } else { 0.0 };
            let right = lower.get(i).copied().unwrap_or(0.0);
            k as f64 * (left - right)
        })
        .collect();
    (bernstein_values(k, t), d)
}

/// `B_0^k(t) … B_k^k(t)`, built up by de Casteljau's recurrence.
fn bernstein_values(k: usize, t: f64) -> Vec<f64> {
    let mut b = vec![1.0];
    for _ in 0..k {
        let mut next = vec![0.0; b.len() + 1];
        for (i, v) in b.iter().enumerate() {
            next[i] += v * (1.0 - t);
            next[i + 1] += v * t;
        }
        b = next;
    }
    b
}

/// How far inside the patch the pole fallback looks (§3: the normal at `u = 1e-4` is the
/// limit's to many digits).
const POLE_STEP: f64 = 1e-6;

impl RationalPatch {
    /// A patch of degree `(ku, kv)` over `net`; its size must be `(ku + 1)(kv + 1)` and its
    /// points finite.
    pub fn new(ku: usize, kv: usize, net: Vec<DVec4>) -> Result<Self, CurveError> {
        let needed = (ku + 1) * (kv + 1);
        if net.len() != needed {
            return Err(CurveError::TooFewPoints {
                given: net.len(),
                needed,
            });
        }
        if let Some(index) = net.iter().position(|p| !p.is_finite()) {
            return Err(CurveError::NotFinite {
                what: "control point",
                index,
            });
        }
        Ok(Self { ku, kv, net })
    }

    /// `Q(u, v)`, `Q_u`, `Q_v` (homogeneous).
    pub fn homogeneous_at(&self, u: f64, v: f64) -> [DVec4; 3] {
        let ((bu, du), (bv, dv)) = (bernstein(self.ku, u), bernstein(self.kv, v));
        let mut out = [DVec4::ZERO; 3];
        for i in 0..=self.ku {
            for j in 0..=self.kv {
                let p = self.net[i * (self.kv + 1) + j];
                out[0] += p * (bu[i] * bv[j]);
                out[1] += p * (du[i] * bv[j]);
                out[2] += p * (bu[i] * dv[j]);
            }
        }
        out
    }

    /// The point, partial derivatives (quotient rule) and normal at `(u, v)`.
    pub fn at(&self, u: f64, v: f64) -> SurfacePoint {
        let (point, du, dv) = self.partials(u, v);
        let normal = (du.cross(dv).length() > 1e-12 * (du.length() + dv.length()).max(1e-300))
            .then(|| du.cross(dv).normalize())
            .or_else(|| self.pole_normal(u, v));
        SurfacePoint {
            point,
            du,
            dv,
            normal,
        }
    }

    fn partials(&self, u: f64, v: f64) -> (DVec3, DVec3, DVec3) {
        let [q, qu, qv] = self.homogeneous_at(u, v);
        let w = q.w;
        let point = q.truncate() / w;
        let d = |dq: DVec4| (dq.truncate() * w - q.truncate() * dq.w) / (w * w);
        (point, d(qu), d(qv))
    }

    /// The normal just inside the patch from `(u, v)`, towards its centre.
    fn pole_normal(&self, u: f64, v: f64) -> Option<DVec3> {
        let inward = |t: f64| t + if t < 0.5 { POLE_STEP } else { -POLE_STEP };
        let (_, du, dv) = self.partials(inward(u), inward(v));
        let n = du.cross(dv);
        (n.length() > 0.0).then(|| n.normalize())
    }
}

/// The half surface of revolution about the y axis of the cubic profile `(x, y)` points
/// (§VIII.14): one rational patch, cubic along the profile (`u`) and quadratic around (`v`),
/// the middle column the point at infinity in +z scaled by the radius. The other half is the
/// same with that column's z negated.
pub fn revolution_half(profile: [DVec2; 4]) -> RationalPatch {
    let net = profile
        .iter()
        .flat_map(|p| {
            [
                DVec4::new(-p.x, p.y, 0.0, 1.0),
                DVec4::new(0.0, 0.0, p.x, 0.0),
                DVec4::new(p.x, p.y, 0.0, 1.0),
            ]
        })
        .collect();
    RationalPatch { ku: 3, kv: 2, net }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: [f64; 3]) -> bool {
        (a - DVec3::from(b)).abs().max_element() < 1e-6
    }

    #[test]
    fn the_bicubic_worked_example_gives_point_partials_and_normal() {
        let h = |i: usize, j: usize| match (i, j) {
            (1, 1) => 1.0,
            (1, 2) => 2.0,
            (2, 1) => 1.0,
            (2, 2) => 1.0,
            _ => 0.0,
        };
        let net = (0..16)
            .map(|k| DVec4::new((k / 4) as f64, (k % 4) as f64, h(k / 4, k % 4), 1.0))
            .collect();
        let patch = RationalPatch::new(3, 3, net).unwrap();
        let s = patch.at(0.25, 0.5);
        assert!(close(s.point, [0.75, 1.5, 0.580078]), "{}", s.point);
        assert!(close(s.du, [3.0, 0.0, 1.335938]));
        assert!(close(s.dv, [0.0, 3.0, 0.316406]));
        assert!(close(s.normal.unwrap(), [-0.404925, -0.095903, 0.909306]));
    }

    #[test]
    fn a_cone_apex_gets_the_limit_normal() {
        // Rows at radii 0, 0.5, 1, 1.5, heights 1 − radius/2, angles 0°, 30°, 60°, 90°.
        let net = (0..16)
            .map(|k| {
                let (r, a) = ((k / 4) as f64 * 0.5, ((k % 4) as f64 * 30.0).to_radians());
                DVec4::new(r * a.cos(), r * a.sin(), 1.0 - r / 2.0, 1.0)
            })
            .collect();
        let cone = RationalPatch::new(3, 3, net).unwrap();
        let apex = cone.at(0.0, 0.5);
        assert!(apex.dv.length() < 1e-12);
        let n = apex.normal.unwrap();
        assert!(close(n, [0.343046, 0.343046, 0.874437]), "{n}");
        assert!((n - cone.at(1e-4, 0.5).normal.unwrap()).length() < 1e-3);
    }

    #[test]
    fn the_half_surface_of_revolution_is_exact() {
        let profile = [
            DVec2::new(2., -1.),
            DVec2::new(3., 0.),
            DVec2::new(1.5, 0.5),
            DVec2::new(2., 1.),
        ];
        let patch = revolution_half(profile);
        let [q, _, _] = patch.homogeneous_at(0.5, 0.5);
        assert!(
            (q - DVec4::new(0.0, 0.09375, 1.09375, 0.5))
                .abs()
                .max_element()
                < 1e-12
        );
        assert!(close(patch.at(0.5, 0.5).point, [0.0, 0.1875, 2.1875]));
        let s = patch.at(0.5, 0.25);
        assert!(close(s.point, [-1.75, 0.1875, 1.3125]));
        let outward = s.dv.cross(s.du).normalize();
        assert!(close(outward, [-0.685994, 0.514496, 0.514496]), "{outward}");
        assert!(close(patch.at(0.0, 0.5).point, [0.0, -1.0, 2.0]));
        // Every point lies at the profile's radius from the axis.
        for i in 0..=10 {
            for j in 0..=10 {
                let (u, v) = (i as f64 / 10.0, j as f64 / 10.0);
                let p = patch.at(u, v).point;
                let [q, _, _] = patch.homogeneous_at(u, 0.0);
                let radius = (q.truncate() / q.w).x.abs();
                assert!((DVec2::new(p.x, p.z).length() - radius).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn it_agrees_with_the_teapots_patches() {
        let patches = crate::procedural::teapot_patches();
        let p4 = &patches[4];
        let patch =
            RationalPatch::new(3, 3, p4.control.iter().map(|c| c.extend(1.0)).collect()).unwrap();
        let s = patch.at(0.5, 0.5);
        assert!(close(s.point, [1.3090625, -1.3090625, 1.621875]));
        assert!((s.point - p4.point(0.5, 0.5)).length() < 1e-12);
        // The teapot's outward normal is q_v × q_u.
        assert!(close(-s.normal.unwrap(), [0.662761, -0.662761, 0.348563]));
    }
}
