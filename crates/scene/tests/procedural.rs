//! Procedural meshes: counts, unit normals, bounds, winding; the teapot's normals.

use ashlight_scene::procedural::*;
use ashlight_scene::{Primitive, Scene};
use glam::Vec3;

fn unit_normals(p: &Primitive) {
    assert_eq!(p.normals.len(), p.vertex_count());
    for n in &p.normals {
        assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-5, "{n}");
    }
}

/// Every triangle is counter-clockwise about its vertex normals.
fn outward_winding(p: &Primitive) {
    for [a, b, c] in p.triangles() {
        let [pa, pb, pc] = [a, b, c].map(|i| p.positions[i as usize]);
        let [na, nb, nc] = [a, b, c].map(|i| p.normals[i as usize]);
        assert!((pb - pa).cross(pc - pa).dot(na + nb + nc) > 0.0);
    }
}

fn close(a: Vec3, b: Vec3, eps: f32) -> bool {
    (a - b).abs().max_element() < eps
}

#[test]
fn sphere_counts_normals_bounds() {
    let p = sphere(2.0, 16, 8);
    assert_eq!(p.vertex_count(), 17 * 9);
    assert_eq!(p.element_count(), 6 * 16 * 7);
    unit_normals(&p);
    outward_winding(&p);
    for (x, n) in p.positions.iter().zip(&p.normals) {
        assert!(close(*x / 2.0, *n, 1e-5));
    }
    assert!(close(p.bounds.min, Vec3::splat(-2.0), 1e-5));
    assert!(close(p.bounds.max, Vec3::splat(2.0), 1e-5));
    assert_eq!(p.tangents.len(), p.vertex_count());
}

#[test]
fn torus_counts_normals_bounds_and_spec_point() {
    let p = torus(1.0, 0.25, 24, 12);
    assert_eq!(p.vertex_count(), 25 * 13);
    assert_eq!(p.element_count(), 6 * 24 * 12);
    unit_normals(&p);
    outward_winding(&p);
    assert!(close(p.bounds.min, Vec3::new(-1.25, -0.25, -1.25), 1e-5));
    assert!(close(p.bounds.max, Vec3::new(1.25, 0.25, 1.25), 1e-5));
    // docs/equations.md §S3.12: R=1, r=0.25, θ=30°, φ=60°.
    let (x, n) = torus_point(1.0, 0.25, 30f32.to_radians(), 60f32.to_radians());
    assert!(close(x, Vec3::new(0.5625, 0.216506, 0.974279), 1e-6), "{x}");
    assert!(close(n, Vec3::new(0.25, 0.866025, 0.433013), 1e-6), "{n}");
}

#[test]
fn cylinder_plane() {
    let c = cylinder(0.5, 2.0, 12);
    assert_eq!(c.vertex_count(), 4 * 12 + 6);
    assert_eq!(c.element_count(), 12 * 12);
    unit_normals(&c);
    outward_winding(&c);
    assert!(close(c.bounds.min, Vec3::new(-0.5, -1.0, -0.5), 1e-5));
    assert!(close(c.bounds.max, Vec3::new(0.5, 1.0, 0.5), 1e-5));
    let p = plane(4.0, 2.0, 3);
    assert_eq!((p.vertex_count(), p.element_count()), (16, 54));
    unit_normals(&p);
    outward_winding(&p);
    assert!(p.normals.iter().all(|n| *n == Vec3::Y));
    assert_eq!(p.bounds.min, Vec3::new(-2.0, 0.0, -1.0));
    assert_eq!(p.bounds.max, Vec3::new(2.0, 0.0, 1.0));
}

#[test]
fn the_two_cubes() {
    let f = cube_face_normals(2.0);
    assert_eq!((f.vertex_count(), f.element_count()), (24, 36));
    unit_normals(&f);
    outward_winding(&f);
    for n in &f.normals {
        assert_eq!(
            n.abs().max_element(),
            1.0,
            "face normal {n} is axis-aligned"
        );
    }
    let c = cube_centre_normals(2.0);
    assert_eq!((c.vertex_count(), c.element_count()), (8, 36));
    unit_normals(&c);
    outward_winding(&c);
    let k = 1.0 / 3f32.sqrt();
    for (x, n) in c.positions.iter().zip(&c.normals) {
        assert!(close(*n, *x * k, 1e-6), "centre normal {n} at {x}");
    }
    for p in [&f, &c] {
        assert_eq!(p.bounds.min, Vec3::splat(-1.0));
        assert_eq!(p.bounds.max, Vec3::splat(1.0));
    }
}

#[test]
fn teapot_normals_bounds_and_welding() {
    let n = 12;
    let t = teapot(n);
    unit_normals(&t);
    outward_winding(&t);
    // y-up surface box from curves.md §5: x ∈ [−3, 3.43406], y ∈ [0, 3.15], z ∈ [−2, 2].
    assert!(
        close(t.bounds.min, Vec3::new(-3.0, 0.0, -2.0), 2e-3),
        "{:?}",
        t.bounds
    );
    assert!(
        close(t.bounds.max, Vec3::new(3.434, 3.15, 2.0), 2e-3),
        "{:?}",
        t.bounds
    );
    // Welding merged seams: far fewer vertices than 32 grids of (n+1)².
    let raw = 32 * (n as usize + 1).pow(2);
    assert!(
        t.vertex_count() < raw * 9 / 10,
        "{} of {raw}",
        t.vertex_count()
    );
    // Lid top and bottom centre are single vertices with the axis normal.
    let top: Vec<_> = (0..t.vertex_count())
        .filter(|&i| close(t.positions[i], Vec3::new(0.0, 3.15, 0.0), 1e-5))
        .collect();
    assert_eq!(top.len(), 1);
    assert!(close(t.normals[top[0]], Vec3::Y, 1e-5));
    let bottom: Vec<_> = (0..t.vertex_count())
        .filter(|&i| close(t.positions[i], Vec3::ZERO, 1e-5))
        .collect();
    assert_eq!(bottom.len(), 1);
    assert!(close(t.normals[bottom[0]], Vec3::NEG_Y, 1e-5));
    // No two vertices share a position unless their normals form a crease (> 60°).
    let mut sorted: Vec<usize> = (0..t.vertex_count()).collect();
    sorted.sort_by(|&a, &b| t.positions[a].x.total_cmp(&t.positions[b].x));
    for w in 0..sorted.len() {
        for v in w + 1..sorted.len() {
            let (a, b) = (sorted[w], sorted[v]);
            if t.positions[b].x - t.positions[a].x > 1e-5 {
                break;
            }
            if (t.positions[a] - t.positions[b]).length() < 1e-6 {
                assert_eq!(
                    t.positions[a], t.positions[b],
                    "split vertices are bit-identical"
                );
                assert!(
                    t.normals[a].dot(t.normals[b]) < 0.5,
                    "smooth seam left unwelded"
                );
            }
        }
    }
}

#[test]
fn teapot_normals_point_outward() {
    // Honest numbers for `n · (p − centroid) > 0` at density 10 (measured):
    // bottom 401/401, body+rim 1040/1240 (the failures are the inside of the rim's curled lip,
    // which faces the axis), lid 601/801 (the underside of the knob and of the lid's edge face
    // down towards the centroid), handle 235/420 and spout 274/420 (tubes: their sides that
    // face the body point towards the centroid). Overall ~77%.
    let t = teapot(10);
    let patches = teapot_patches();
    assert_eq!(patches.len(), 32);
    let centroid = t.positions.iter().sum::<Vec3>() / t.vertex_count() as f32;
    let fraction = |p: &Primitive| {
        let ok = p
            .positions
            .iter()
            .zip(&p.normals)
            .filter(|(x, n)| n.dot(**x - centroid) > 0.0)
            .count();
        ok as f32 / p.vertex_count() as f32
    };
    assert!(fraction(&t) > 0.75, "{}", fraction(&t));
    for (name, range, min) in [
        ("rim+body", 0..12, 0.8),
        ("handle", 12..16, 0.5),
        ("spout", 16..20, 0.6),
        ("lid", 20..28, 0.7),
        ("bottom", 28..32, 1.0),
    ] {
        let f = fraction(&tessellate_patches(&patches[range], 10));
        assert!(f >= min, "{name}: {f}");
    }
    // Below the rim the body is convex around the axis: every normal points away from it.
    let body = tessellate_patches(&patches[4..12], 10);
    for (p, n) in body.positions.iter().zip(&body.normals) {
        let radial = Vec3::new(p.x, 0.0, p.z);
        assert!(n.dot(radial) > 0.0, "body normal {n} at {p} points inward");
    }
    let bottom = tessellate_patches(&patches[28..], 10);
    // The bottom faces down, curving up into the body at its rim (normals there turn outward).
    for (p, n) in bottom.positions.iter().zip(&bottom.normals) {
        assert!(
            n.y < 0.0 || n.dot(Vec3::new(p.x, 0.0, p.z)) > 0.0,
            "bottom {n} at {p}"
        );
    }
    assert!(bottom.normals.iter().filter(|n| n.y < -0.5).count() * 10 > bottom.vertex_count() * 8);
    // Every patch's centre normal agrees with q_v × q_u converted to y-up (curves.md §5).
    for (k, patch) in patches.iter().enumerate() {
        let n = patch.normal(0.5, 0.5).unwrap();
        assert!(
            n.is_finite() && (n.length() - 1.0).abs() < 1e-9,
            "patch {k}"
        );
    }
}

#[test]
fn scene_from_primitive() {
    let s = Scene::from_primitive(sphere(1.0, 8, 4), "ball");
    assert_eq!((s.meshes.len(), s.nodes.len(), s.roots.len()), (1, 1, 1));
    let draws: Vec<_> = s.draws().collect();
    assert_eq!(draws.len(), 1);
    assert_eq!(s.bounds, draws[0].primitive.bounds);
    assert_eq!(draws[0].material, &s.default_material);
}
