use glam::DVec3;

use super::{close, close3, deg, SPEC_TOL};
use crate::cook_torrance::*;
use crate::fresnel::*;
use crate::lights::Light;
use crate::microfacet::*;
use crate::surface::{fully_lit, Globals, SurfacePoint, Viewer};

fn dir(a: f64) -> DVec3 {
    DVec3::new(deg(a).sin(), 0.0, deg(a).cos())
}

fn gold(m: f64) -> CookTorranceMaterial {
    CookTorranceMaterial::from_f0(Metal::Gold.f0(), m).unwrap()
}

#[test]
fn s4_3_beckmann_worked_examples_x_d() {
    close(beckmann_d(1.0, 0.4), 1.989437, SPEC_TOL);
    close(beckmann_d(deg(10.0).cos(), 0.4), 1.741535, SPEC_TOL);
    close(beckmann_d(deg(20.0).cos(), 0.4), 1.114824, SPEC_TOL);
    close(beckmann_d(deg(45.0).cos(), 0.4), 0.015362, SPEC_TOL);
    close(beckmann_d(deg(20.0).cos(), 0.2), 0.371985, SPEC_TOL);
    close(beckmann_d(5e-5, 0.4), 0.0, 0.0);
}

#[test]
fn s4_4_g_coplanar_table_x_g1() {
    let n = DVec3::Z;
    // (ℓ, v, G(book), n·h, h·v)
    let rows = [
        (30.0, -30.0, 1.0, 1.0, 0.866025),
        (60.0, -70.0, 1.0, 0.996195, 0.422618),
        (85.0, -60.0, 1.0, 0.976296, 0.300706),
        (20.0, 75.0, 0.394258, 0.675590, 0.887011),
        (40.0, -75.0, 0.918817, 0.953717, 0.537300),
        (10.0, -85.0, 0.204696, 0.793353, 0.675590),
        (70.0, -85.0, 0.798469, 0.991445, 0.216440),
        (80.0, 85.0, 0.501910, 0.130526, 0.999048),
    ];
    for (l, v, g, nh, hv) in rows {
        let (l, v) = (dir(l), dir(v));
        let h = (l + v).normalize();
        close(n.dot(h), nh, SPEC_TOL);
        close(h.dot(v), hv, SPEC_TOL);
        close(compute_g(n, l, v), g, SPEC_TOL);
        // Closed form of G/(n·v) agrees.
        close(g_over_n_dot_v(n, l, v), compute_g(n, l, v) / n.dot(v), 1e-9);
    }
}

#[test]
fn s4_4_g_non_coplanar_x_g2() {
    let n = DVec3::Z;
    let l = DVec3::new(0.3, 0.2, 1.0).normalize();
    let v = DVec3::new(-0.9, 0.3, 0.15).normalize();
    close(n.dot(l), 0.940721, SPEC_TOL);
    close(n.dot(v), 0.156174, SPEC_TOL);
    close(v.dot(l), -0.058766, SPEC_TOL);
    close(n.dot(l.cross(v)), 0.264449, SPEC_TOL);
    let h = (l + v).normalize();
    close3(h, [-0.477268, 0.364782, 0.799468], SPEC_TOL);
    let m = projected_normal(n, l, v).unwrap();
    close3(m, [0.072775, 0.254714, 0.964274], SPEC_TOL);
    let hp = 2.0 * m.dot(h) * m - h;
    close3(hp, [0.597943, 0.057579, 0.799468], SPEC_TOL);
    close(v.dot(hp), -0.417457, SPEC_TOL);
    close(l.dot(hp), 0.931659, SPEC_TOL);
    close(compute_g(n, l, v), 0.391475, SPEC_TOL);
    close(g_over_n_dot_v(n, l, v), 2.506666, 1e-5);
    close(compute_g(n, l, v) / n.dot(v), 2.506666, 1e-5);
    close(m.dot(h), 0.829088, SPEC_TOL);
}

#[test]
fn s4_4_g_degenerate_v_equals_l() {
    let l = DVec3::new(0.3, 0.1, 1.0).normalize();
    assert!(projected_normal(DVec3::Z, l, l).is_none());
    close(compute_g(DVec3::Z, l, l), 1.0, 0.0);
    close(compute_g(DVec3::Z, l, -l), 1.0, 0.0);
}

#[test]
fn s4_5_fresnel_worked_examples_x_f1_x_f2() {
    close(fresnel_full(1.0, 1.5), 0.04, 1e-12);
    close(fresnel_full(0.5, 1.5), 0.089187, SPEC_TOL);
    close(fresnel_schlick(0.5, 0.04), 0.07, 1e-12);
    close(fresnel_full(0.0, 1.5), 1.0, 1e-12);
    close(fresnel_full(0.5, 1.0 / 1.5), 1.0, 0.0);
    close(1.0 / 2.25 + 0.25 - 1.0, -0.305556, SPEC_TOL);
    close(fresnel_full(0.9, 1.0 / 1.5), 0.046333, SPEC_TOL);
    close(fresnel_full(1.0, 1.0 / 1.5), 0.04, 1e-12);
    let e = |m: Metal| eta_from_f0_rgb(m.f0());
    close3(
        fresnel_full_rgb(0.5, e(Metal::Gold)),
        [0.914619, 0.856174, 0.374007],
        SPEC_TOL,
    );
    close3(
        fresnel_schlick_rgb(0.5, Metal::Gold.f0()),
        [0.932188, 0.883750, 0.399375],
        SPEC_TOL,
    );
    close3(
        fresnel_full_rgb(0.5, e(Metal::Silver)),
        [0.962892, 0.962892, 0.950695],
        SPEC_TOL,
    );
    close3(
        fresnel_full_rgb(0.5, e(Metal::Copper)),
        [0.914619, 0.766915, 0.440305],
        SPEC_TOL,
    );
    close3(
        fresnel_full_rgb(0.5, e(Metal::Platinum)),
        [0.593610, 0.584069, 0.537383],
        SPEC_TOL,
    );
    // Gold dips below F0 at mid angles (expected behaviour of the book's model).
    assert!(fresnel_full(0.5, e(Metal::Gold).x) < Metal::Gold.f0().x);
    close(fresnel_full(0.3, 1.0), 0.0, 0.0);
}

#[test]
fn s4_5_eta_from_f0_table_x_eta() {
    let table = [
        (Metal::Gold, [55.1247, 31.3014, 4.2143]),
        (Metal::Iridium, [3.0808, 3.2476, 3.0808]),
        (Metal::Iron, [4.9404, 4.8745, 4.8096]),
        (Metal::Nickel, [5.8284, 5.3606, 4.0000]),
        (Metal::Copper, [55.1247, 17.9443, 5.2157]),
        (Metal::Platinum, [8.6958, 8.4074, 7.1627]),
        (Metal::Silver, [131.3257, 131.3257, 97.9898]),
    ];
    for (metal, eta) in table {
        // Table quoted to 4 decimals.
        close3(eta_from_f0_rgb(metal.f0()), eta, 6e-5);
    }
    close(f0_from_eta(1.3), 0.017013, SPEC_TOL);
    assert!(eta_from_f0(1.0).is_finite());
}

#[test]
fn s4_7_ct1_coplanar_worked_example_x_ct1() {
    let n = DVec3::Z;
    let l = dir(45.0);
    let v = n;
    let h = (l + v).normalize();
    close3(h, [0.382683, 0.0, 0.923880], SPEC_TOL);
    close(compute_g(n, l, v), 1.0, 0.0);
    close(beckmann_d(n.dot(h), 0.4), 0.934462, SPEC_TOL);
    let m = gold(0.4);
    close3(
        m.fresnel_at(l.dot(h)),
        [0.929804, 0.879692, 0.379878],
        SPEC_TOL,
    );
    let i = specular(n, l, v, &m, DVec3::ONE);
    close3(i, [0.614381, 0.581269, 0.251010], SPEC_TOL);
    let schlick = CookTorranceMaterial {
        fresnel: FresnelMode::Schlick,
        ..m
    };
    close3(
        specular(n, l, v, &schlick, DVec3::ONE),
        [0.614511, 0.581473, 0.251091],
        SPEC_TOL,
    );
    // Modern microfacet BRDF × (n·ℓ) and the ratio 4(n·ℓ).
    let d = beckmann_d(n.dot(h), 0.4);
    let modern = m.fresnel_at(l.dot(h)) * d / (4.0 * n.dot(l) * n.dot(v)) * n.dot(l);
    close3(modern, [0.217217, 0.205510, 0.088745], SPEC_TOL);
    close(i.x / modern.x, 2.828427, SPEC_TOL);
}

#[test]
fn s4_7_ct2_non_coplanar_worked_example_x_ct2() {
    let n = DVec3::Z;
    let l = DVec3::new(0.3, 0.2, 1.0).normalize();
    let v = DVec3::new(-0.9, 0.3, 0.15).normalize();
    let h = (l + v).normalize();
    close(beckmann_d(n.dot(h), 0.4), 0.142911, SPEC_TOL);
    close(l.dot(h), 0.686015, SPEC_TOL);
    let m = gold(0.4);
    close3(
        m.fresnel_at(l.dot(h)),
        [0.925523, 0.873002, 0.377494],
        SPEC_TOL,
    );
    close3(
        specular(n, l, v, &m, DVec3::ONE),
        [0.311896, 0.294196, 0.127213],
        SPEC_TOL,
    );
}

#[test]
fn s4_2_multi_light_combination() {
    // One directional light from CT-1: ambient + diffuse (Phong) + the book's specular.
    let mut m = gold(0.4);
    m.ambient = DVec3::splat(0.1);
    m.diffuse = DVec3::splat(0.2);
    let light = Light::directional(-dir(45.0), DVec3::ONE).unwrap();
    let g = Globals {
        global_ambient: DVec3::splat(0.5),
        ..Globals::default()
    };
    let p = SurfacePoint {
        position: DVec3::ZERO,
        normal: DVec3::Z,
        front_facing: true,
    };
    let viewer = Viewer::Infinite {
        toward_viewer: DVec3::Z,
    };
    let s = shade_cook_torrance(&p, &viewer, &m, &[light], &g, fully_lit);
    let nl = deg(45.0).cos();
    close3(s.nonspec, [0.05 + 0.2 * nl; 3], 1e-12);
    close3(s.spec, [0.614381, 0.581269, 0.251010], SPEC_TOL);
    // Viewer below the surface: no specular (light and viewer on different sides).
    let below = Viewer::Infinite {
        toward_viewer: DVec3::new(0.0, 0.6, -0.8),
    };
    let s = shade_cook_torrance(&p, &below, &m, &[light], &g, fully_lit);
    close3(s.spec, [0.0; 3], 0.0);
    // RS-08 metal preset.
    let gm = CookTorranceMaterial::metal(Metal::Gold, 0.4).unwrap();
    close3(gm.diffuse, [0.093, 0.088, 0.038], 1e-12);
    assert!(CookTorranceMaterial::from_f0(DVec3::ONE, 0.0).is_err());
}
