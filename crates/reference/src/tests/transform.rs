use glam::{DMat3, DMat4, DVec3};

use super::{close, close3, deg, SPEC_TOL};
use crate::camera::Camera;
use crate::transform::*;

#[track_caller]
fn close_rows(m: &DMat4, rows: [[f64; 4]; 4], tol: f64) {
    for (r, row) in rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            close(element(m, r, c), *v, tol);
        }
    }
}

#[test]
fn s1_2_rotation_worked_example() {
    let r = rotation(DVec3::Z, deg(90.0)).unwrap();
    close3(r * DVec3::X, [0.0, 1.0, 0.0], 1e-12);
    let r = rotation(DVec3::ONE, deg(120.0)).unwrap();
    close3(r * DVec3::X, [0.0, 1.0, 0.0], 1e-12);
    assert!(rotation(DVec3::ZERO, 1.0).is_err());
}

/// S1.3's third example: the view from (0, 10, 0) looking down at the origin.
const LOOKING_DOWN_FROM_10: [[f64; 4]; 4] = [
    [1., 0., 0., 0.],
    [0., 0., -1., 0.],
    [0., 1., 0., -10.],
    [0., 0., 0., 1.],
];

#[test]
fn s1_3_look_at_worked_examples() {
    let v = look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y).unwrap();
    close_rows(
        &v,
        [
            [1., 0., 0., 0.],
            [0., 1., 0., 0.],
            [0., 0., 1., -5.],
            [0., 0., 0., 1.],
        ],
        1e-12,
    );
    let eye = DVec3::new(3.0, 4.0, 5.0);
    let v = look_at(eye, DVec3::ZERO, DVec3::Y).unwrap();
    close_rows(
        &v,
        [
            [0.857493, 0.0, -0.514496, 0.0],
            [-0.291043, 0.824621, -0.485071, 0.0],
            [0.424264, 0.565685, 0.707107, -7.071068],
            [0.0, 0.0, 0.0, 1.0],
        ],
        SPEC_TOL,
    );
    close3(v.transform_point3(eye), [0.0, 0.0, 0.0], 1e-12);
    close3(
        v.transform_point3(DVec3::ZERO),
        [0.0, 0.0, -7.071068],
        SPEC_TOL,
    );
    // Matches glam's look_at_rh (S1.3 says they are the same construction).
    let g = glam::dcamera::rh::view::look_at_mat4(eye, DVec3::ZERO, DVec3::Y);
    assert!(g.abs_diff_eq(v, 1e-12));
    let v = look_at(
        DVec3::new(0.0, 10.0, 0.0),
        DVec3::ZERO,
        DVec3::new(0.0, 0.0, -1.0),
    )
    .unwrap();
    close_rows(&v, LOOKING_DOWN_FROM_10, 1e-12);
}

#[test]
fn s1_3_look_at_parallel_up_edge_case() {
    // Looking straight down with up = y: replaced by (0,0,-1), giving the third example.
    let v = look_at(DVec3::new(0.0, 10.0, 0.0), DVec3::ZERO, DVec3::Y).unwrap();
    close_rows(&v, LOOKING_DOWN_FROM_10, 1e-12);
    assert!(look_at(DVec3::ONE, DVec3::ONE, DVec3::Y).is_err());
}

#[test]
fn s1_4_ortho_gl_worked_example_x_or1() {
    let o = ortho_gl(-2.0, 2.0, -1.0, 1.0, 1.0, 11.0).unwrap();
    close_rows(
        &o,
        [
            [0.5, 0., 0., 0.],
            [0., 1., 0., 0.],
            [0., 0., -0.2, -1.2],
            [0., 0., 0., 1.],
        ],
        1e-12,
    );
    close3(
        transform_point(&o, DVec3::new(-2.0, -1.0, -1.0)).unwrap(),
        [-1.0, -1.0, -1.0],
        1e-12,
    );
    close3(
        transform_point(&o, DVec3::new(2.0, 1.0, -11.0)).unwrap(),
        [1.0, 1.0, 1.0],
        1e-12,
    );
    close3(
        transform_point(&o, DVec3::new(1.0, 0.5, -6.0)).unwrap(),
        [0.5, 0.5, 0.0],
        1e-12,
    );
}

#[test]
fn s1_5_frustum_and_perspective_worked_examples_x_fr1() {
    let f = frustum_gl(-1.0, 1.0, -1.0, 1.0, 1.0, 10.0).unwrap();
    let p = perspective_gl(deg(90.0), 1.0, 1.0, 10.0).unwrap();
    assert!(f.abs_diff_eq(p, 1e-12));
    close_rows(
        &f,
        [
            [1., 0., 0., 0.],
            [0., 1., 0., 0.],
            [0., 0., -1.222222, -2.222222],
            [0., 0., -1., 0.],
        ],
        SPEC_TOL,
    );
    close3(
        transform_point(&f, DVec3::splat(-1.0)).unwrap(),
        [-1.0, -1.0, -1.0],
        1e-12,
    );
    let c = to_clip(&f, DVec3::new(0.0, 0.0, -10.0));
    close(c.z, 10.0, 1e-12);
    close(c.w, 10.0, 1e-12);
    let c = to_clip(&f, DVec3::new(1.0, 1.0, -2.0));
    close(c.z, 0.222222, SPEC_TOL);
    close3(
        transform_point(&f, DVec3::new(1.0, 1.0, -2.0)).unwrap(),
        [0.5, 0.5, 0.111111],
        SPEC_TOL,
    );
    // Off-centre frustum (Exercise II.33).
    let (l, r, b, t, n, fa) = (-1.0, 3.0, -2.0, 2.0, 2.0, 8.0);
    let m = frustum_gl(l, r, b, t, n, fa).unwrap();
    close3(
        transform_point(&m, DVec3::new(l, b, -n)).unwrap(),
        [-1.0, -1.0, -1.0],
        1e-12,
    );
    close3(
        transform_point(&m, DVec3::new(r, t, -n)).unwrap(),
        [1.0, 1.0, -1.0],
        1e-12,
    );
    close3(
        transform_point(&m, DVec3::new(4.0, 0.0, -8.0)).unwrap(),
        [0.0, 0.0, 1.0],
        1e-12,
    );
    let p = perspective_gl(deg(60.0), 16.0 / 9.0, 0.1, 100.0).unwrap();
    close(element(&p, 0, 0), 0.974279, SPEC_TOL);
    close(element(&p, 1, 1), 1.732051, SPEC_TOL);
    close(element(&p, 2, 2), -1.002002, SPEC_TOL);
    close(element(&p, 2, 3), -0.200200, SPEC_TOL);
    // Pseudo-distance A + B/z, n = 1, f = 10.
    let (a, bb) = (11.0 / 9.0, 20.0 / 9.0);
    close(a, 1.222222, SPEC_TOL);
    close(bb, 2.222222, SPEC_TOL);
    close(a + bb / -5.5, 0.818182, SPEC_TOL);
    assert!(frustum_gl(-1.0, 1.0, -1.0, 1.0, 0.0, 10.0).is_err());
    assert!(ortho_gl(-1.0, -1.0, -1.0, 1.0, 1.0, 10.0).is_err());
}

#[test]
fn s1_6_vulkan_projection_worked_examples_x_vk1() {
    let p = perspective_vk(deg(90.0), 1.0, 1.0, 10.0).unwrap();
    close_rows(
        &p,
        [
            [1., 0., 0., 0.],
            [0., -1., 0., 0.],
            [0., 0., -1.111111, -1.111111],
            [0., 0., -1., 0.],
        ],
        SPEC_TOL,
    );
    close(
        transform_point(&p, DVec3::new(0.0, 0.0, -1.0)).unwrap().z,
        0.0,
        1e-12,
    );
    close(
        transform_point(&p, DVec3::new(0.0, 0.0, -10.0)).unwrap().z,
        1.0,
        1e-12,
    );
    close(
        transform_point(&p, DVec3::new(0.0, 0.0, -5.5)).unwrap().z,
        0.909091,
        SPEC_TOL,
    );
    close(perspective_depth(5.5, 1.0, 10.0), 0.909091, SPEC_TOL);
    let c = to_clip(&p, DVec3::new(1.0, 1.0, -2.0));
    close3(c.truncate(), [1.0, -1.0, 1.111111], SPEC_TOL);
    close(c.w, 2.0, 1e-12);
    let ndc = transform_point(&p, DVec3::new(1.0, 1.0, -2.0)).unwrap();
    close3(ndc, [0.5, -0.5, 0.555556], SPEC_TOL);
    assert!(
        ndc_to_framebuffer(ndc, 100.0, 100.0).y < 50.0,
        "upper half of the image"
    );
    // Dz·P_gl equals glam's depth-0..1, y-up perspective (f64 `dcamera::rh` in glam 0.34.3,
    // where DMat4 has no `perspective_rh`); P_vk equals glam's Vulkan constructor.
    let dz = depth_remap() * perspective_gl(deg(60.0), 16.0 / 9.0, 0.1, 100.0).unwrap();
    let g = glam::dcamera::rh::proj::directx::perspective(deg(60.0), 16.0 / 9.0, 0.1, 100.0);
    assert!(dz.abs_diff_eq(g, 1e-12));
    let vk = glam::dcamera::rh::proj::vulkan::perspective(deg(60.0), 16.0 / 9.0, 0.1, 100.0);
    assert!(perspective_vk(deg(60.0), 16.0 / 9.0, 0.1, 100.0)
        .unwrap()
        .abs_diff_eq(vk, 1e-12));
    close(element(&dz, 2, 2), -1.001001, SPEC_TOL);
    close(element(&dz, 2, 3), -0.100100, SPEC_TOL);
}

#[test]
fn s1_6_closed_forms_match_f_dz_p_gl() {
    let (th, a, n, f) = (deg(50.0), 1.3, 0.5, 40.0);
    let cot = 1.0 / (th / 2.0).tan();
    let closed = from_rows([
        [cot / a, 0., 0., 0.],
        [0., -cot, 0., 0.],
        [0., 0., -f / (f - n), -f * n / (f - n)],
        [0., 0., -1., 0.],
    ]);
    assert!(perspective_vk(th, a, n, f)
        .unwrap()
        .abs_diff_eq(closed, 1e-12));
    let (l, r, b, t) = (-1.0, 3.0, -2.0, 1.5);
    let closed = from_rows([
        [2. * n / (r - l), 0., (r + l) / (r - l), 0.],
        [0., -2. * n / (t - b), -(t + b) / (t - b), 0.],
        [0., 0., -f / (f - n), -f * n / (f - n)],
        [0., 0., -1., 0.],
    ]);
    assert!(frustum_vk(l, r, b, t, n, f)
        .unwrap()
        .abs_diff_eq(closed, 1e-12));
    let closed = from_rows([
        [2. / (r - l), 0., 0., -(r + l) / (r - l)],
        [0., -2. / (t - b), 0., (t + b) / (t - b)],
        [0., 0., -1. / (f - n), -n / (f - n)],
        [0., 0., 0., 1.],
    ]);
    let o = ortho_vk(l, r, b, t, n, f).unwrap();
    assert!(o.abs_diff_eq(closed, 1e-12));
    close(
        transform_point(&o, DVec3::new(0.0, 0.0, -7.0)).unwrap().z,
        ortho_depth(7.0, n, f),
        1e-12,
    );
}

#[test]
fn s1_6_off_centre_ortho_x_vk2() {
    let o = ortho_vk(0.0, 4.0, 0.0, 2.0, 1.0, 11.0).unwrap();
    close3(
        transform_point(&o, DVec3::new(0.0, 0.0, -1.0)).unwrap(),
        [-1.0, 1.0, 0.0],
        1e-12,
    );
    close3(
        transform_point(&o, DVec3::new(4.0, 2.0, -11.0)).unwrap(),
        [1.0, -1.0, 1.0],
        1e-12,
    );
    let g = glam::dcamera::rh::proj::vulkan::orthographic(0.0, 4.0, 0.0, 2.0, 1.0, 11.0);
    assert!(o.abs_diff_eq(g, 1e-12));
    let g =
        y_flip() * glam::dcamera::rh::proj::directx::orthographic(0.0, 4.0, 0.0, 2.0, 1.0, 11.0);
    assert!(o.abs_diff_eq(g, 1e-12));
    let o = ortho_vk(-2.0, 2.0, -1.0, 1.0, 1.0, 11.0).unwrap();
    close3(
        transform_point(&o, DVec3::new(-2.0, -1.0, -1.0)).unwrap(),
        [-1.0, 1.0, 0.0],
        1e-12,
    );
    close3(
        transform_point(&o, DVec3::new(2.0, 1.0, -11.0)).unwrap(),
        [1.0, -1.0, 1.0],
        1e-12,
    );
}

#[test]
fn s1_6_winding_x_wnd() {
    let p = perspective_vk(deg(90.0), 1.0, 1.0, 10.0).unwrap();
    let tri = [
        DVec3::new(0.0, 0.0, -5.0),
        DVec3::new(1.0, 0.0, -5.0),
        DVec3::new(0.0, 1.0, -5.0),
    ];
    let fb: Vec<DVec3> = tri
        .iter()
        .map(|q| ndc_to_framebuffer(transform_point(&p, *q).unwrap(), 100.0, 100.0))
        .collect();
    close3(fb[0], [50.0, 50.0, fb[0].z], 1e-9);
    close3(fb[1], [60.0, 50.0, fb[1].z], 1e-9);
    close3(fb[2], [50.0, 40.0, fb[2].z], 1e-9);
    let area = -0.5
        * (0..3)
            .map(|i| {
                let (a, b) = (fb[i], fb[(i + 1) % 3]);
                a.x * b.y - b.x * a.y
            })
            .sum::<f64>();
    close(area, 50.0, 1e-9);
}

#[test]
fn s1_7_normal_transform_x_nrm() {
    let a = DMat3::from_diagonal(DVec3::new(0.5, 1.0, 1.0));
    let n = DVec3::new(1.0, 1.0, 0.0).normalize();
    close3(
        transform_normal(a, n).unwrap(),
        [0.894427, 0.447214, 0.0],
        SPEC_TOL,
    );
    let shear = DMat3::from_cols(DVec3::X, DVec3::Y, DVec3::new(-2.0, 0.0, 1.0));
    let expect = DMat3::from_cols(DVec3::new(1.0, 0.0, 2.0), DVec3::Y, DVec3::Z);
    assert!(normal_matrix(shear).abs_diff_eq(expect, 1e-12));
    let a =
        rotation(DVec3::Z, deg(30.0)).unwrap() * DMat3::from_diagonal(DVec3::new(2.0, 1.0, 1.0));
    close3(
        transform_normal(a, DVec3::ONE.normalize()).unwrap(),
        [-0.044658, 0.744017, 0.666667],
        SPEC_TOL,
    );
    let mirror = DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0));
    close3(normal_matrix(mirror) * DVec3::X, [-1.0, 0.0, 0.0], 1e-12);
}

#[test]
fn s1_8_hyperbolic_interpolation_x_hyp() {
    close(hyperbolic_fraction(0.5, 1.0, 3.0), 0.25, 1e-12);
    close(hyperbolic_fraction(0.25, 2.0, 6.0), 0.1, 1e-12);
    close(hyperbolic_fraction(0.5, 2.0, 2.0), 0.5, 1e-12);
    let w = perspective_weights([1.0 / 3.0; 3], [1.0, 2.0, 4.0]);
    close3(DVec3::from(w), [0.571429, 0.285714, 0.142857], SPEC_TOL);
    // End-to-end: A=(0,-1,-1), C=(0,-1,-3); the screen midpoint is eye-space z = -1.5.
    let p = perspective_vk(deg(90.0), 1.0, 1.0, 10.0).unwrap();
    let ya = transform_point(&p, DVec3::new(0.0, -1.0, -1.0)).unwrap().y;
    let yc = transform_point(&p, DVec3::new(0.0, -1.0, -3.0)).unwrap().y;
    close(ya, 1.0, 1e-12);
    close(yc, 0.333333, SPEC_TOL);
    let beta = hyperbolic_fraction(0.5, 1.0, 3.0);
    close(-1.0 + beta * (-3.0 + 1.0), -1.5, 1e-12);
}

#[test]
fn camera_pixel_ray_round_trips_to_pixel_centre() {
    let cams = [
        Camera::look_at(DVec3::new(3.0, 4.0, 5.0), DVec3::ZERO, DVec3::Y)
            .unwrap()
            .perspective(deg(40.0), 1.5, 0.5, 50.0)
            .unwrap(),
        Camera::look_at(DVec3::new(0.0, 2.0, 6.0), DVec3::ZERO, DVec3::Y)
            .unwrap()
            .orthographic((-3.0, 1.0), (-2.0, 2.5), 0.1, 20.0)
            .unwrap(),
    ];
    for cam in cams {
        for (px, py) in [(0, 0), (17, 5), (63, 41)] {
            let ray = cam.pixel_ray(px, py, 64, 42).unwrap();
            let p = ray.at(3.7);
            let fb = cam.world_to_framebuffer(p, 64, 42).unwrap();
            close(fb.x, f64::from(px) + 0.5, 1e-9);
            close(fb.y, f64::from(py) + 0.5, 1e-9);
        }
    }
    let cam = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y)
        .unwrap()
        .orthographic((-1.0, 1.0), (-1.0, 1.0), 1.0, 10.0)
        .unwrap();
    // Row 0 is the top of the image: +y in the world.
    assert!(cam.pixel_ray(5, 0, 10, 10).unwrap().origin.y > 0.0);
    close3(cam.eye(), [0.0, 0.0, 5.0], 1e-12);
    close3(cam.toward_viewer(), [0.0, 0.0, 1.0], 1e-12);
    assert!(cam.pixel_ray(0, 0, 0, 10).is_err());
}
