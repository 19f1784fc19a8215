use glam::{DMat4, DVec3, DVec4};

use super::{close3, SPEC_TOL};
use crate::geometry::{Plane, Sphere};
use crate::lights::Light;
use crate::shadow::*;
use crate::transform::from_rows;

#[test]
fn s2_1_book_special_case() {
    let s = shadow_matrix(
        DVec4::new(0.0, 1.0, 0.0, 0.0),
        DVec4::new(0.0, 4.0, 0.0, 1.0),
    )
    .unwrap();
    let expect = from_rows([
        [1., 0., 0., 0.],
        [0., 0., 0., 0.],
        [0., 0., 1., 0.],
        [0., -0.25, 0., 1.],
    ]);
    assert!((s * 0.25).abs_diff_eq(expect, 1e-12));
    let h = project_homogeneous(&s, DVec3::new(1.0, 2.0, 3.0));
    assert!(h.abs_diff_eq(DVec4::new(4.0, 0.0, 12.0, 2.0), 1e-12));
    close3(
        project_point(&s, DVec3::new(1.0, 2.0, 3.0)).unwrap(),
        [2.0, 0.0, 6.0],
        1e-12,
    );
}

#[test]
fn s2_1_exercise_ii_32_x_sh1() {
    let plane = Plane::new(DVec3::Y, DVec3::Y).unwrap();
    let s = point_light_shadow_matrix(&plane, DVec3::new(0.0, 10.0, 0.0)).unwrap();
    let expect = from_rows([
        [9., 0., 0., 0.],
        [0., -1., 0., 10.],
        [0., 0., 9., 0.],
        [0., -1., 0., 10.],
    ]);
    assert!(s.abs_diff_eq(expect, 1e-12));
    close3(
        project_point(&s, DVec3::new(1.0, 7.0, 2.0)).unwrap(),
        [3.0, 1.0, 6.0],
        1e-12,
    );
    close3(
        project_point(&s, DVec3::new(-2.0, 4.0, -4.0)).unwrap(),
        [-3.0, 1.0, -6.0],
        1e-12,
    );
}

#[test]
fn s2_1_general_point_light_x_sh2() {
    let pi = DVec4::new(1.0, 1.0, 1.0, -1.0);
    let s = shadow_matrix(pi, DVec4::new(2.0, 6.0, 1.0, 1.0)).unwrap();
    let expect = from_rows([
        [6., -2., -2., 2.],
        [-6., 2., -6., 6.],
        [-1., -1., 7., 1.],
        [-1., -1., -1., 9.],
    ]);
    assert!(s.abs_diff_eq(expect, 1e-12));
    let h = project_homogeneous(&s, DVec3::new(1.0, 2.0, 0.5));
    assert!(h.abs_diff_eq(DVec4::new(3.0, 1.0, 1.5, 5.5), 1e-12));
    close3(
        project_point(&s, DVec3::new(1.0, 2.0, 0.5)).unwrap(),
        [0.545455, 0.181818, 0.272727],
        SPEC_TOL,
    );
    // Above the light: w' = -2, rejected (rule 2).
    assert_eq!(project_homogeneous(&s, DVec3::new(2.0, 8.0, 1.0)).w, -2.0);
    assert!(project_point(&s, DVec3::new(2.0, 8.0, 1.0)).is_none());
    // The opposite plane orientation gives the same (sign-normalised) matrix.
    let s2 = shadow_matrix(-pi, DVec4::new(2.0, 6.0, 1.0, 1.0)).unwrap();
    assert!(s2.abs_diff_eq(s, 1e-12));
}

#[test]
fn s2_1_directional_x_sh3() {
    let plane = Plane::new(DVec3::Y, DVec3::ZERO).unwrap();
    let s = directional_shadow_matrix(&plane, DVec3::new(0.6, 0.8, 0.0)).unwrap();
    let expect = from_rows([
        [0.8, -0.6, 0., 0.],
        [0., 0., 0., 0.],
        [0., 0., 0.8, 0.],
        [0., 0., 0., 0.8],
    ]);
    assert!(s.abs_diff_eq(expect, 1e-12));
    close3(
        project_point(&s, DVec3::new(1.0, 2.0, 3.0)).unwrap(),
        [-0.5, 0.0, 3.0],
        1e-12,
    );
    let tilted = Plane::from_coefficients(DVec4::new(1.0, 1.0, 1.0, -1.0)).unwrap();
    let light = Light::directional(-DVec3::new(1.0, 2.0, 2.0), DVec3::ONE).unwrap();
    let s = light_shadow_matrix(&tilted, &light).unwrap();
    close3(
        project_point(&s, DVec3::new(1.0, 2.0, 0.5)).unwrap(),
        [0.5, 1.0, -0.5],
        1e-12,
    );
}

#[test]
fn s2_1_degenerate_and_occlusion() {
    // Directional light parallel to the plane: degenerate (edge case 1).
    let plane = Plane::new(DVec3::Y, DVec3::ZERO).unwrap();
    assert!(directional_shadow_matrix(&plane, DVec3::X).is_err());
    assert!(point_light_shadow_matrix(&plane, DVec3::new(3.0, 0.0, 1.0)).is_err());
    let _ = DMat4::IDENTITY;
    let sphere = Sphere::new(DVec3::new(0.0, 1.0, 0.0), 0.5).unwrap();
    let above = Light::point(DVec3::new(0.0, 5.0, 0.0), DVec3::ONE);
    assert!(light_blocked_by_sphere(DVec3::ZERO, &above, &sphere, 1e-9));
    assert!(!light_blocked_by_sphere(
        DVec3::new(3.0, 0.0, 0.0),
        &above,
        &sphere,
        1e-9
    ));
    let sun = Light::directional(-DVec3::Y, DVec3::ONE).unwrap();
    assert!(light_blocked_by_sphere(
        DVec3::new(0.2, 0.0, 0.1),
        &sun,
        &sphere,
        1e-9
    ));
    // Light between the point and the sphere: not blocked.
    let low = Light::point(DVec3::new(0.0, 0.2, 0.0), DVec3::ONE);
    assert!(!light_blocked_by_sphere(DVec3::ZERO, &low, &sphere, 1e-9));
}
