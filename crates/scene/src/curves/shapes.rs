//! Exact curved shapes as NURBS surfaces (docs/curves.md §5): any profile revolved about the
//! y axis by the four-arc NURBS circle, and from it the sphere, the torus and a goblet.

use super::{weighted, BSpline, CurveError, KnotVector, NurbsSurface};
use glam::{DVec3, DVec4};

/// The unit circle in the `(x, z)` plane as nine homogeneous points of four quadratic arcs
/// (corners weighted `√2/2`), from +x towards +z.
fn circle_points() -> [(f64, f64, f64); 9] {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    [
        (1.0, 0.0, 1.0),
        (1.0, 1.0, h),
        (0.0, 1.0, 1.0),
        (-1.0, 1.0, h),
        (-1.0, 0.0, 1.0),
        (-1.0, -1.0, h),
        (0.0, -1.0, 1.0),
        (1.0, -1.0, h),
        (1.0, 0.0, 1.0),
    ]
}

/// The unit circle in the xy plane as a NURBS curve of four quadratic arcs, from `(1, 0)`
/// counter-clockwise.
pub fn unit_circle() -> BSpline {
    let points = circle_points()
        .iter()
        .map(|&(x, y, w)| weighted(DVec3::new(x, y, 0.0), w))
        .collect();
    BSpline::new(
        2,
        KnotVector::new(circle_knots()).expect("increasing"),
        points,
    )
    .expect("the circle's points fit its knots")
}

/// The knots of [`circle_points`].
fn circle_knots() -> Vec<f64> {
    vec![0., 0., 0., 1., 1., 2., 2., 3., 3., 4., 4., 4.]
}

/// The surface swept by `profile` (a curve in the xy plane: x the radius, y the height)
/// about the y axis, once round. `u` runs along the profile, `v` around; where the profile
/// runs up with a positive radius, `r_u × r_v` points out.
pub fn revolve(profile: &BSpline) -> Result<NurbsSurface, CurveError> {
    let circle = circle_points();
    let net: Vec<DVec4> = profile
        .points()
        .iter()
        .flat_map(|p| {
            let (x, y, w) = (p.x / p.w, p.y / p.w, p.w);
            circle
                .iter()
                .map(move |&(cx, cz, wc)| weighted(DVec3::new(x * cx, y, x * cz), w * wc))
        })
        .collect();
    NurbsSurface::new(
        (profile.degree(), 2),
        (
            KnotVector::new(profile.knots().to_vec())?,
            KnotVector::new(circle_knots())?,
        ),
        (profile.points().len(), circle.len()),
        net,
    )
}

/// The circle of `radius` about `(cx, cy)` in the xy plane from its lowest point up the
/// right-hand side (`half`: only to its highest point, for a sphere's profile).
fn profile_circle(radius: f64, (cx, cy): (f64, f64), half: bool) -> Result<BSpline, CurveError> {
    // The unit circle turned a quarter back: from the bottom, counter-clockwise in (x, y).
    let round = circle_points().map(|(x, y, w)| (y, -x, w));
    let count = if half { 5 } else { 9 };
    let points = round[..count]
        .iter()
        .map(|&(x, y, w)| weighted(DVec3::new(cx + radius * x, cy + radius * y, 0.0), w))
        .collect();
    let knots = if half {
        vec![0., 0., 0., 1., 1., 2., 2., 2.]
    } else {
        circle_knots()
    };
    BSpline::new(2, KnotVector::new(knots)?, points)
}

/// The sphere of `radius` about the origin, exact (poles at ±y).
pub fn nurbs_sphere(radius: f64) -> NurbsSurface {
    profile_circle(radius, (0.0, 0.0), true)
        .and_then(|p| revolve(&p))
        .expect("the sphere's net is valid")
}

/// The torus about the y axis with tube radius `minor` at distance `major`, exact.
pub fn nurbs_torus(major: f64, minor: f64) -> NurbsSurface {
    profile_circle(minor, (major, 0.0), false)
        .and_then(|p| revolve(&p))
        .expect("the torus's net is valid")
}

/// A goblet: a clamped cubic B-spline profile (foot, stem, bowl) revolved, about 2 high.
pub fn goblet() -> NurbsSurface {
    let profile = [
        (0.0, 0.0),
        (0.9, 0.0),
        (0.9, 0.08),
        (0.12, 0.15),
        (0.1, 0.6),
        (0.12, 1.05),
        (0.85, 1.2),
        (0.95, 1.9),
        (0.88, 2.0),
    ];
    let points: Vec<DVec3> = profile
        .iter()
        .map(|&(x, y)| DVec3::new(x, y, 0.0))
        .collect();
    let inner = points.len() - 4;
    let knots = [0.0; 4]
        .into_iter()
        .chain((1..=inner).map(|i| i as f64))
        .chain([(inner + 1) as f64; 4])
        .collect();
    BSpline::polynomial(3, KnotVector::new(knots).expect("increasing"), &points)
        .and_then(|p| revolve(&p))
        .expect("the goblet's net is valid")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curves::{tessellate, Outward};

    #[test]
    fn the_sphere_and_torus_are_exact_and_tessellate_outward() {
        let sphere = nurbs_sphere(2.0);
        let torus = nurbs_torus(1.0, 0.35);
        for i in 0..=20 {
            for j in 0..=40 {
                let (u, v) = (i as f64 / 10.0, j as f64 / 10.0);
                assert!((sphere.at(u, v).point.length() - 2.0).abs() < 1e-9);
                let p = torus.at(u * 2.0, v).point;
                let tube = (DVec3::new(p.x, 0.0, p.z).length() - 1.0).hypot(p.y);
                assert!((tube - 0.35).abs() < 1e-9, "tube radius {tube}");
            }
        }
        for (surface, what) in [(&sphere, "sphere"), (&torus, "torus")] {
            let mesh = tessellate(surface, (16, 32), Outward::UCrossV);
            let tris = mesh.triangles();
            assert!(!tris.is_empty());
            for [a, b, c] in tris {
                let p = |k: u32| mesh.positions[k as usize];
                let face = (p(b) - p(a)).cross(p(c) - p(a));
                let n =
                    mesh.normals[a as usize] + mesh.normals[b as usize] + mesh.normals[c as usize];
                assert!(face.dot(n) > 0.0, "{what}: a triangle faces in");
            }
            assert!(mesh.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
        }
        // The sphere's outward normal is its point's direction.
        let mesh = tessellate(&sphere, (8, 16), Outward::UCrossV);
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            assert!((p.normalize() - *n).length() < 1e-5, "{p} {n}");
        }
    }

    #[test]
    fn the_goblet_stands_on_its_foot() {
        let g = goblet();
        let mesh = tessellate(&g, (48, 32), Outward::UCrossV);
        assert!((mesh.bounds.min.y - 0.0).abs() < 1e-6 && (mesh.bounds.max.y - 2.0).abs() < 1e-6);
        assert!(mesh.bounds.max.x <= 0.95 && mesh.bounds.max.x > 0.8);
    }
}
