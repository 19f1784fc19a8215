use glam::DVec3;

use super::{close, close3, deg, SPEC_TOL};
use crate::gouraud::{GouraudTriangle, GouraudVertex};
use crate::lights::{Attenuation, Light, Spotlight};
use crate::material::Material;
use crate::phong::*;
use crate::surface::*;

/// S3.10 common material.
fn material(use_fresnel: f64) -> PhongMaterial {
    PhongMaterial {
        emissive: DVec3::new(0.0, 0.0, 0.05),
        ambient: DVec3::splat(0.2),
        diffuse: DVec3::new(0.8, 0.4, 0.2),
        specular: DVec3::splat(0.5),
        shininess: 10.0,
        use_fresnel,
    }
}

fn globals(form: SpecularForm) -> Globals {
    Globals {
        global_ambient: DVec3::splat(0.1),
        specular_form: form,
        ..Globals::default()
    }
}

fn eye() -> Viewer {
    Viewer::Local {
        eye: DVec3::new(0.0, 0.0, 5.0),
    }
}

/// A front-facing point at `position` with `normal`.
fn front(position: DVec3, normal: DVec3) -> SurfacePoint {
    SurfacePoint {
        position,
        normal,
        front_facing: true,
    }
}

fn origin_up(front_facing: bool, normal: DVec3) -> SurfacePoint {
    SurfacePoint {
        position: DVec3::ZERO,
        normal,
        front_facing,
    }
}

fn l0() -> Light {
    Light::point(DVec3::new(0.0, 3.0, 4.0), DVec3::ONE)
}

fn shade(p: &SurfacePoint, v: &Viewer, m: &PhongMaterial, lights: &[Light], g: &Globals) -> DVec3 {
    shade_phong(p, v, m, lights, g, fully_lit).total()
}

#[test]
fn s3_10_t1_reflection_form_x_ph1() {
    let p = origin_up(true, DVec3::Z);
    let sample = l0().sample(p.position).unwrap();
    close3(sample.l, [0.0, 0.6, 0.8], 1e-12);
    close3(reflect_light(sample.l, DVec3::Z), [0.0, -0.6, 0.8], 1e-12);
    let i = shade(
        &p,
        &eye(),
        &material(0.0),
        &[l0()],
        &globals(SpecularForm::Reflection),
    );
    close3(i, [0.713687, 0.393687, 0.283687], SPEC_TOL);
}

#[test]
fn s3_10_t1b_t1c_halfway_form_x_ph2() {
    let p = origin_up(true, DVec3::Z);
    let g = globals(SpecularForm::Halfway);
    close3(
        shade(&p, &eye(), &material(0.0), &[l0()], &g),
        [0.955245, 0.635245, 0.525245],
        SPEC_TOL,
    );
    let m = PhongMaterial {
        shininess: 40.0,
        ..material(0.0)
    };
    close3(
        shade(&p, &eye(), &m, &[l0()], &g),
        [0.720788, 0.400788, 0.290788],
        SPEC_TOL,
    );
}

#[test]
fn s3_10_t1d_non_local_viewer_and_t1e_fresnel() {
    let p = origin_up(true, DVec3::Z);
    let g = globals(SpecularForm::Reflection);
    let t1 = [0.713687, 0.393687, 0.283687];
    close3(
        shade(
            &p,
            &Viewer::view_space_infinite(),
            &material(0.0),
            &[l0()],
            &g,
        ),
        t1,
        SPEC_TOL,
    );
    close3(
        shade(&p, &eye(), &material(1.0), &[l0()], &g),
        [0.713704, 0.393704, 0.283704],
        SPEC_TOL,
    );
}

#[test]
fn s3_10_t4_two_sided_back_face_and_t5_shadowed() {
    let back = origin_up(false, -DVec3::Z);
    let g = globals(SpecularForm::Reflection);
    let t1 = [0.713687, 0.393687, 0.283687];
    close3(
        shade(&back, &eye(), &material(0.0), &[l0()], &g),
        t1,
        SPEC_TOL,
    );
    let one_sided = Globals {
        two_sided: false,
        ..g
    };
    close3(
        shade(&back, &eye(), &material(0.0), &[l0()], &one_sided),
        [0.02, 0.02, 0.07],
        1e-12,
    );
    let front = origin_up(true, DVec3::Z);
    let shadowed = shade_phong(&front, &eye(), &material(0.0), &[l0()], &g, |_| 0.0).total();
    close3(shadowed, [0.02, 0.02, 0.07], 1e-12);
}

fn l0_prime() -> Light {
    Light::point(DVec3::new(0.0, 3.0, 4.0), DVec3::ONE)
        .with_ambient(DVec3::splat(0.1))
        .with_attenuation(Attenuation::new(1.0, 0.1, 0.01).unwrap())
        .with_spot(Spotlight::new(DVec3::new(0.0, -3.0, -4.0), deg(20.0), 4.0).unwrap())
}

fn l1() -> Light {
    Light::directional(DVec3::new(-1.0, 0.0, -1.0), DVec3::new(0.0, 0.5, 0.0)).unwrap()
}

#[test]
fn s3_10_t2_two_lights_all_features_x_ph3() {
    let p = front(DVec3::new(0.5, 0.0, 0.0), DVec3::Z);
    let s = l0_prime().sample(p.position).unwrap();
    close3(s.l, [-0.099504, 0.597022, 0.796030], SPEC_TOL);
    close(s.distance.unwrap(), 5.024938, SPEC_TOL);
    close(s.attenuation, 0.569803, SPEC_TOL);
    close(s.spot, 0.980296, SPEC_TOL);
    close(schlick_beta(s.l.z), 0.000353, SPEC_TOL);
    let v = eye().v(p.position);
    close3(v, [-0.099504, 0.0, 0.995037], SPEC_TOL);
    close(
        specular_base(DVec3::Z, s.l, v, SpecularForm::Reflection),
        0.782178,
        SPEC_TOL,
    );
    let s1 = l1().sample(p.position).unwrap();
    close(
        specular_base(DVec3::Z, s1.l, v, SpecularForm::Reflection),
        0.773957,
        SPEC_TOL,
    );
    close(
        specular_base(DVec3::Z, s1.l, v, SpecularForm::Halfway),
        0.941795,
        SPEC_TOL,
    );
    let lights = [l0_prime(), l1()];
    let m = material(1.0);
    let i = shade(&p, &eye(), &m, &lights, &globals(SpecularForm::Reflection));
    close3(i, [0.410833, 0.393719, 0.194048], SPEC_TOL);
    let i = shade(&p, &eye(), &m, &lights, &globals(SpecularForm::Halfway));
    close3(i, [0.542993, 0.644101, 0.326207], SPEC_TOL);
}

#[test]
fn s3_10_t3_spot_cut_off_applies_to_light_ambient_x_ph4() {
    let p = front(DVec3::new(3.0, 0.0, 0.0), DVec3::Z);
    let s = l0_prime().sample(p.position).unwrap();
    close(-s.l.dot(l0_prime().spot.unwrap().axis), 0.857493, SPEC_TOL);
    close(s.spot, 0.0, 0.0);
    let i = shade(
        &p,
        &eye(),
        &material(1.0),
        &[l0_prime()],
        &globals(SpecularForm::Reflection),
    );
    close3(i, [0.02, 0.02, 0.07], 1e-12);
}

#[test]
fn s3_5_attenuation_and_spot_worked_example_x_att() {
    let light = Light::spot(
        DVec3::new(0.0, 0.0, 5.0),
        -DVec3::Z,
        deg(30.0),
        2.0,
        DVec3::ONE,
    )
    .unwrap()
    .with_attenuation(Attenuation::new(1.0, 0.1, 0.01).unwrap());
    let s = light.sample(DVec3::X).unwrap();
    close3(s.l, [-0.196116, 0.0, 0.980581], SPEC_TOL);
    close(s.distance.unwrap(), 5.099020, SPEC_TOL);
    close(s.spot, 0.961538, SPEC_TOL);
    close(s.attenuation, 0.565003, SPEC_TOL);
    close(0.8 * s.l.z, 0.784465, SPEC_TOL);
    close(0.8 * s.l.z * s.factor(), 0.426178, SPEC_TOL);
    let s = light.sample(DVec3::new(4.0, 0.0, 0.0)).unwrap();
    close(s.spot, 0.0, 0.0);
    close(s.attenuation, 0.487731, SPEC_TOL);
    // Boundary uses >= (S7 #5): exactly on the cone edge is inside.
    let edge = Spotlight::from_cos_cutoff(-DVec3::Z, 1.0, 0.0).unwrap();
    close(edge.factor(DVec3::Z), 1.0, 0.0);
    // Directional lights are never attenuated (S7 #7).
    let d = Light::directional(-DVec3::Z, DVec3::ONE)
        .unwrap()
        .with_attenuation(Attenuation::new(0.0, 0.0, 1.0).unwrap());
    close(d.sample(DVec3::splat(100.0)).unwrap().attenuation, 1.0, 0.0);
    assert!(Attenuation::new(0.0, 0.0, 0.0).is_err());
    assert!(Attenuation::new(-1.0, 0.0, 1.0).is_err());
    assert!(Spotlight::new(DVec3::Z, deg(30.0), -1.0).is_err());
}

#[test]
fn s3_3_two_coloured_lights_diffuse_only() {
    let m = PhongMaterial {
        emissive: DVec3::ZERO,
        ambient: DVec3::ZERO,
        diffuse: DVec3::splat(0.5),
        specular: DVec3::ZERO,
        shininess: 1.0,
        use_fresnel: 0.0,
    };
    let lights = [
        Light::directional(-DVec3::new(1.0, 1.0, 0.0), DVec3::X).unwrap(),
        Light::directional(-DVec3::new(-1.0, 2.0, 0.0), DVec3::Z).unwrap(),
    ];
    let p = front(DVec3::ZERO, DVec3::Y);
    let i = shade(
        &p,
        &Viewer::view_space_infinite(),
        &m,
        &lights,
        &Globals::default(),
    );
    close3(i, [0.353553, 0.0, 0.447214], SPEC_TOL);
}

#[test]
fn s3_4_schlick_phong_x_sch() {
    close(schlick_beta(deg(60.0).cos()), 0.03125, 1e-12);
    close(schlick_beta(1.440983_f64.cos()), 0.5, SPEC_TOL);
    close(
        fresnel_specular_colour(DVec3::splat(0.5), 0.2, 1.0).x,
        0.66384,
        1e-12,
    );
    close(schlick_beta(0.2), 0.32768, 1e-12);
    close(
        fresnel_specular_colour(DVec3::splat(0.5), 0.8, 1.0).x,
        0.50016,
        1e-12,
    );
    close(
        fresnel_specular_colour(DVec3::splat(0.5), 0.2, 0.0).x,
        0.5,
        0.0,
    );
}

#[test]
fn s3_2_exponent_relation_and_non_coplanar_vectors() {
    for (phi, a, b) in [
        (5.0, 0.962592, 0.962627),
        (10.0, 0.858054, 0.858557),
        (20.0, 0.536856, 0.542074),
        (36.8699, 0.107374, 0.121577),
    ] {
        let phi: f64 = deg(phi);
        close(guarded_pow(phi.cos(), 10.0), a, SPEC_TOL);
        close(guarded_pow((phi / 2.0).cos(), 40.0), b, SPEC_TOL);
    }
    let n = DVec3::Z;
    let l = DVec3::new(1.0, 0.0, 1.0).normalize();
    let v = DVec3::new(0.0, 1.0, 1.0).normalize();
    close(specular_base(n, l, v, SpecularForm::Reflection), 0.5, 1e-12);
    close(
        specular_base(n, l, v, SpecularForm::Halfway),
        0.816497,
        SPEC_TOL,
    );
    // Robust pow rules (S3.9).
    close(guarded_pow(0.0, 0.0), 1.0, 0.0);
    close(guarded_pow(-0.5, 3.0), 0.0, 0.0);
}

#[test]
fn s3_11_gouraud_vs_phong_x_gph() {
    let lv = DVec3::new(1.0, 0.0, 1.0).normalize();
    let viewer = Viewer::Infinite { toward_viewer: lv };
    let light = [Light::directional(-lv, DVec3::ONE).unwrap()];
    let g = Globals {
        global_ambient: DVec3::ZERO,
        ..Globals::default()
    };
    let diffuse = PhongMaterial {
        ambient: DVec3::ZERO,
        diffuse: DVec3::ONE,
        ..PhongMaterial::default()
    };
    let specular = PhongMaterial {
        ambient: DVec3::ZERO,
        diffuse: DVec3::ZERO,
        specular: DVec3::ONE,
        shininess: 50.0,
        ..PhongMaterial::default()
    };
    let verts = [
        GouraudVertex {
            position: DVec3::ZERO,
            normal: DVec3::Z,
        },
        GouraudVertex {
            position: DVec3::X,
            normal: DVec3::X,
        },
        GouraudVertex {
            position: DVec3::Y,
            normal: DVec3::Z,
        },
    ];
    let mid = [0.5, 0.5, 0.0];
    let mid_point = front(DVec3::new(0.5, 0.0, 0.0), DVec3::new(0.5, 0.0, 0.5));
    let tri = GouraudTriangle::evaluate(
        &verts,
        &viewer,
        &Material::Phong(diffuse),
        &light,
        &g,
        |_, _| 1.0,
    );
    close(tri.front[0].total().x, 0.707107, SPEC_TOL);
    close(tri.at(mid, true).total().x, 0.707107, SPEC_TOL);
    close(
        shade(&mid_point, &viewer, &diffuse, &light, &g).x,
        1.0,
        1e-12,
    );
    let tri = GouraudTriangle::evaluate(
        &verts,
        &viewer,
        &Material::Phong(specular),
        &light,
        &g,
        |_, _| 1.0,
    );
    close(tri.front[0].total().x, 0.0, 1e-12);
    close(tri.at(mid, true).total().x, 0.0, 1e-12);
    close(
        shade(&mid_point, &viewer, &specular, &light, &g).x,
        1.0,
        1e-12,
    );
    // Two-sided: a back-facing fragment uses the colours lit with -n (here: unlit).
    close(tri.at(mid, false).total().x, 0.0, 1e-12);
    let tri = GouraudTriangle::evaluate(
        &verts,
        &viewer,
        &Material::Phong(diffuse),
        &light,
        &g,
        |_, _| 1.0,
    );
    close(tri.at([1.0, 0.0, 0.0], false).total().x, 0.0, 1e-12);
}

#[test]
fn s3_8_gltf_light_mapping() {
    let l = Light::gltf_point(DVec3::new(0.0, 2.0, 0.0), DVec3::new(1.0, 0.5, 0.25), 8.0);
    let s = l.sample(DVec3::ZERO).unwrap();
    close3(s.diffuse, [2.0, 1.0, 0.5], 1e-12);
    close3(s.specular, [2.0, 1.0, 0.5], 1e-12);
    close3(s.ambient, [0.0, 0.0, 0.0], 0.0);
    let spot = Light::gltf_spot(
        DVec3::new(0.0, 2.0, 0.0),
        -DVec3::Y,
        DVec3::ONE,
        4.0,
        deg(30.0),
    )
    .unwrap();
    // Hard cut-off, exponent 0: full intensity just inside, zero just outside.
    let inside = DVec3::new(2.0 * deg(29.9).tan(), 0.0, 0.0);
    let outside = DVec3::new(2.0 * deg(30.1).tan(), 0.0, 0.0);
    close(spot.sample(inside).unwrap().spot, 1.0, 0.0);
    close(spot.sample(outside).unwrap().spot, 0.0, 0.0);
}
