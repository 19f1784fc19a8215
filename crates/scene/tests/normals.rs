//! Averaged vertex normals against the worked examples of docs/equations.md §S3.12.

// The expected values are the worked figures of docs/equations.md S3.12, kept verbatim.
#![allow(clippy::approx_constant)]

use ashlight_scene::normals::{
    average_normals, compute_flat_normals, compute_smooth_normals, face_cross,
};
use ashlight_scene::{IndexType, Indices, NormalWeighting, Primitive, Topology};
use glam::Vec3;

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-6
}

#[test]
fn cube_corner() {
    let n = average_normals(
        &[Vec3::X, Vec3::Y, Vec3::Z],
        &[1.0; 3],
        NormalWeighting::Equal,
    );
    assert!(close(n, Vec3::splat(0.577350)), "{n}");
}

#[test]
fn two_faces_three_weightings() {
    let normals = [Vec3::Z, Vec3::new(1.0, 0.0, 1.0).normalize()];
    let areas = [1.0, 2.0];
    let cases = [
        (NormalWeighting::Equal, Vec3::new(0.382683, 0.0, 0.923880)),
        (
            NormalWeighting::InverseArea,
            Vec3::new(0.252725, 0.0, 0.967538),
        ),
        (NormalWeighting::Area, Vec3::new(0.505449, 0.0, 0.862856)),
    ];
    for (w, expected) in cases {
        let n = average_normals(&normals, &areas, w);
        assert!(close(n, expected), "{w:?}: {n}");
    }
}

#[test]
fn triangle_cross_and_area() {
    let c = face_cross(
        Vec3::ZERO,
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 1.0),
    );
    assert_eq!(c, glam::DVec3::new(0.0, -2.0, 2.0));
    assert!((0.5 * c.length() - 1.414214).abs() < 1e-6);
    assert!(close(
        c.normalize().as_vec3(),
        Vec3::new(0.0, -0.707107, 0.707107)
    ));
}

/// The two-face example as a mesh: face A (normal +z, area 1) and face B (normal
/// normalize(1,0,1), area 2) share vertex 0; the mesh-level computation must agree with the
/// vertex formula for each weighting.
#[test]
fn mesh_level_matches_worked_example() {
    // Face A in z = 0: (0,0,0), (1,0,0)... built so its area is 1 and normal +z.
    let a = [
        Vec3::ZERO,
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];
    // Face B: plane x = z through the origin, normal normalize(1,0,1)... area 2.
    let s = 2f32.sqrt();
    let b = [Vec3::ZERO, Vec3::new(-s, 0.0, s), Vec3::new(0.0, -2.0, 0.0)];
    let mut p = Primitive {
        positions: vec![a[0], a[1], a[2], b[1], b[2]],
        indices: Some(Indices {
            values: vec![0, 1, 2, 0, 3, 4],
            source_type: IndexType::U16,
        }),
        topology: Topology::Triangles,
        ..Primitive::default()
    };
    let nb = face_cross(b[0], b[1], b[2]);
    assert!(
        close(
            nb.normalize().as_vec3(),
            Vec3::new(1.0, 0.0, 1.0).normalize()
        ),
        "{nb}"
    );
    assert!((0.5 * nb.length() - 2.0).abs() < 1e-6);
    for (w, expected) in [
        (NormalWeighting::Equal, Vec3::new(0.382683, 0.0, 0.923880)),
        (
            NormalWeighting::InverseArea,
            Vec3::new(0.252725, 0.0, 0.967538),
        ),
        (NormalWeighting::Area, Vec3::new(0.505449, 0.0, 0.862856)),
    ] {
        compute_smooth_normals(&mut p, w);
        assert!(close(p.normals[0], expected), "{w:?}: {}", p.normals[0]);
        assert!(close(p.normals[1], Vec3::Z));
    }
    let mut flat = p.clone();
    compute_flat_normals(&mut flat);
    assert_eq!(flat.vertex_count(), 6);
    assert!(flat.indices.is_none());
    assert!(close(flat.normals[0], Vec3::Z));
    assert!(close(flat.normals[3], Vec3::new(1.0, 0.0, 1.0).normalize()));
}

#[test]
fn strips_and_fans_triangulate_ccw() {
    let p = Primitive {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)],
        topology: Topology::TriangleStrip,
        ..Primitive::default()
    };
    assert_eq!(p.triangles(), vec![[0, 1, 2], [1, 3, 2]]);
    let mut q = p.clone();
    compute_smooth_normals(&mut q, NormalWeighting::Equal);
    assert!(q.normals.iter().all(|n| close(*n, Vec3::Z)));
    let fan = Primitive {
        topology: Topology::TriangleFan,
        ..p
    };
    assert_eq!(fan.triangles(), vec![[0, 1, 2], [0, 2, 3]]);
}

#[test]
fn lines_strips_loops_and_points_expand_to_their_elements() {
    let p = Primitive {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)],
        topology: Topology::Lines,
        ..Primitive::default()
    };
    assert_eq!(p.line_segments(), vec![[0, 1], [2, 3]]);
    assert!(p.points().is_empty() && p.triangles().is_empty());
    let strip = Primitive {
        topology: Topology::LineStrip,
        ..p.clone()
    };
    assert_eq!(strip.line_segments(), vec![[0, 1], [1, 2], [2, 3]]);
    let lp = Primitive {
        topology: Topology::LineLoop,
        ..p.clone()
    };
    assert_eq!(lp.line_segments(), vec![[0, 1], [1, 2], [2, 3], [3, 0]]);
    let points = Primitive {
        topology: Topology::Points,
        ..p
    };
    assert_eq!(points.points(), vec![0, 1, 2, 3]);
    assert!(points.line_segments().is_empty());
}
