//! The lighting passes against the f64 CPU reference (`ashlight-reference`), pixel by pixel,
//! on analytic scenes (lighting_harness/ says how): Phong in both specular forms with every
//! kind of light, Cook-Torrance, the glTF BRDF, shadow maps and planar shadows.

mod common;
mod lighting_harness;

use ashlight_device::testing::with_clean_context;
use lighting_harness::*;

#[test]
fn phong_reflection_form_with_each_kind_of_light() {
    with_clean_context(|ctx| {
        let m = meshes();
        for (name, light) in [
            ("phong_directional", sun()),
            ("phong_point", bulb()),
            ("phong_spot", spot()),
        ] {
            check(name, ctx, &m, &setup(phong(20.0, 0.0), vec![light]));
        }
    });
}

#[test]
fn phong_halfway_form_schlick_attenuation_and_ambient_lights() {
    with_clean_context(|ctx| {
        let m = meshes();
        let mut s = setup(phong(40.0, 0.0), vec![bulb()]);
        s.settings.specular = SpecularForm::Halfway;
        check("phong_halfway", ctx, &m, &s);
        check(
            "phong_schlick",
            ctx,
            &m,
            &setup(phong(20.0, 1.0), vec![sun()]),
        );
        let mut attenuated = bulb();
        attenuated.attenuation = Some(Vec3::new(1.0, 0.1, 0.05));
        attenuated.ambient = Vec3::splat(0.1);
        attenuated.colour = Vec3::splat(1.4);
        let mut spot_attenuated = spot();
        spot_attenuated.attenuation = Some(Vec3::new(0.5, 0.05, 0.02));
        spot_attenuated.ambient = Vec3::new(0.05, 0.0, 0.0);
        check(
            "phong_attenuation_spot",
            ctx,
            &m,
            &setup(phong(20.0, 0.0), vec![attenuated, spot_attenuated]),
        );
    });
}

#[test]
fn eight_lights_of_all_kinds_at_once() {
    with_clean_context(|ctx| {
        let m = meshes();
        let mut lights = vec![sun(), bulb(), spot()];
        for i in 0..5 {
            let a = i as f32 * 1.2566;
            let mut l = TestLight::new(
                LightKind::Point {
                    position: Vec3::new(3.0 * a.cos(), 2.0 + 0.3 * i as f32, 3.0 * a.sin()),
                },
                Vec3::splat(0.12),
            );
            l.attenuation = Some(Vec3::new(1.0, 0.05, 0.01));
            lights.push(l);
        }
        assert_eq!(lights.len(), 8);
        for l in &mut lights[..3] {
            l.colour *= 0.4;
        }
        check(
            "phong_eight_lights",
            ctx,
            &m,
            &setup(phong(20.0, 1.0), lights),
        );
    });
}

#[test]
fn cook_torrance_in_both_forms_at_two_roughnesses() {
    with_clean_context(|ctx| {
        let m = meshes();
        let gold = Vec3::new(0.93, 0.88, 0.38);
        for (name, rough) in [("ct_full_m0.2", 0.2), ("ct_full_m0.5", 0.5)] {
            let ct = TestMaterial::CookTorrance {
                diffuse: Vec3::splat(0.1),
                f0: gold,
                m: rough,
                schlick: false,
            };
            let mut s = setup(ct, vec![bulb()]);
            s.plane = green_cook_torrance_plane(false);
            check(name, ctx, &m, &s);
        }
        let ct = TestMaterial::CookTorrance {
            diffuse: Vec3::splat(0.2),
            f0: Vec3::splat(0.6),
            m: 0.3,
            schlick: true,
        };
        let mut s = setup(ct, vec![sun()]);
        s.plane = green_cook_torrance_plane(true);
        check("ct_schlick", ctx, &m, &s);
        for (name, rough, ior) in [
            ("gltf_r0.3", 0.3, 1.5),
            ("gltf_r0.7", 0.7, 1.5),
            // KHR_materials_ior: a denser dielectric (F0 0.111) and an infinite one (F0 1).
            ("gltf_ior2.0", 0.3, 2.0),
            ("gltf_ior0", 0.5, 0.0),
        ] {
            let g = TestMaterial::Gltf {
                base: Vec3::new(0.8, 0.5, 0.3),
                metallic: 0.5,
                roughness: rough,
                ior,
            };
            let mut s = setup(g, vec![bulb()]);
            s.plane = TestMaterial::Gltf {
                base: Vec3::new(0.3, 0.5, 0.3),
                metallic: 0.0,
                roughness: 0.8,
                ior: 1.5,
            };
            check(name, ctx, &m, &s);
        }
    });
}

#[test]
fn shadow_maps_leave_occluded_points_with_ambient_only() {
    with_clean_context(|ctx| {
        let m = meshes();
        for (name, mut light) in [
            ("shadow_directional", sun()),
            ("shadow_spot", spot()),
            ("shadow_point", bulb()),
        ] {
            light.shadows = true;
            let mut s = setup(phong(20.0, 0.0), vec![light]);
            s.settings.shadows.techniques = ShadowTechniques {
                maps: true,
                planar: false,
            };
            s.settings.shadows.receiver_bias = 0.001;
            let c = check(name, ctx, &m, &s);
            // Shadowed interior pixels exist and were compared (they equal the
            // ambient-only colour of the reference).
            let reference = reference_scene(&s, true);
            let shadowed = (0..SIZE)
                .flat_map(|y| (0..SIZE).map(move |x| (x, y)))
                .filter(|&(x, y)| {
                    reference.silhouette(x, y, SIZE, SIZE, 2) == r::Silhouette::Interior
                        && reference.trace_pixel(x, y, SIZE, SIZE).is_some_and(|p| {
                            p.object == 1 && reference.visibility(0, p.hit.point) == 0.0
                        })
                })
                .count();
            assert!(
                shadowed > 100,
                "{name}: only {shadowed} shadowed floor pixels ({c:?})"
            );
        }
    });
}

#[test]
fn planar_shadows_cover_exactly_the_projected_pixels_and_never_darken_twice() {
    with_clean_context(|ctx| {
        let m = meshes();
        let mut light = bulb();
        light.kind = LightKind::Point {
            position: Vec3::new(0.8, 4.0, 1.0),
        };
        light.shadows = true;
        let mut s = setup(phong(20.0, 0.0), vec![light]);
        // A second sphere whose shadow overlaps the first one's.
        s.extra_spheres = vec![(Vec3::new(-0.9, -0.6, -0.6), 0.4)];
        s.settings.shadows.techniques = ShadowTechniques {
            maps: false,
            planar: true,
        };
        s.settings.shadows.planar_opacity = 0.5;
        let rendered = gpu_render(ctx, &m, &s);
        rendered.save("planar_shadow");
        // The reference without shadows gives the lit colour; with shadows, visibility.
        let lit = reference_scene(&s, false);
        let shadowing = reference_scene(&s, true);
        let mut in_shadow = 0;
        let mut overlap = 0;
        let c = compare(&rendered, &lit, |x, y, v| {
            let Some(p) = shadowing.trace_pixel(x, y, SIZE, SIZE) else {
                return v;
            };
            if p.object != 1 || shadowing.visibility(0, p.hit.point) > 0.0 {
                return v;
            }
            in_shadow += 1;
            // The projection ray from the floor point to the light meets both spheres.
            let to_light = (DVec3::new(0.8, 4.0, 1.0) - p.hit.point).normalize();
            let ray = r::Ray::new(p.hit.point, to_light).unwrap();
            let hits = [
                r::Sphere::new(DVec3::ZERO, 1.0).unwrap(),
                r::Sphere::new(DVec3::new(-0.9, -0.6, -0.6), 0.4).unwrap(),
            ]
            .iter()
            .filter(|s| s.intersect(&ray, 1e-9).is_some())
            .count();
            if hits == 2 {
                overlap += 1;
            }
            // Darkened once, by the opacity, whatever the number of casters.
            v * 0.5
        });
        println!(
            "planar: {c:?}, {in_shadow} shadowed pixels, {overlap} where both casters overlap"
        );
        assert!(c.fraction() >= 0.995, "{c:?}");
        assert!(
            in_shadow > 200 && overlap > 10,
            "{in_shadow} shadowed, {overlap} overlapping"
        );
    });
}

#[test]
fn the_viewer_follows_the_projection_and_the_local_viewer_stays_an_option() {
    with_clean_context(|ctx| {
        let m = meshes();
        let gold = TestMaterial::CookTorrance {
            diffuse: Vec3::splat(0.1),
            f0: Vec3::new(0.93, 0.88, 0.38),
            m: 0.3,
            schlick: false,
        };
        let metal = TestMaterial::Gltf {
            base: Vec3::new(0.9, 0.7, 0.4),
            metallic: 1.0,
            roughness: 0.3,
            ior: 1.5,
        };
        let gltf_ground = TestMaterial::Gltf {
            base: Vec3::new(0.3, 0.5, 0.3),
            metallic: 0.0,
            roughness: 0.8,
            ior: 1.5,
        };
        // Perspective: the viewer at the eye, for every model (the ground in the model too).
        for (name, material, ground) in [
            ("perspective_phong", phong(40.0, 0.0), floor()),
            ("perspective_ct", gold, green_cook_torrance_plane(false)),
            ("perspective_gltf", metal, gltf_ground),
        ] {
            let mut s = setup(material, vec![bulb(), sun()]);
            s.plane = ground;
            s.perspective = true;
            check(name, ctx, &m, &s);
        }
        // The course's switches, explicitly: a local viewer under the orthographic camera,
        // a viewer at infinity under the perspective one.
        let mut local = setup(phong(40.0, 0.0), vec![bulb()]);
        local.settings.viewer = Viewer::Local;
        check("orthographic_local_viewer", ctx, &m, &local);
        let mut infinite = setup(gold, vec![bulb()]);
        infinite.plane = green_cook_torrance_plane(false);
        infinite.perspective = true;
        infinite.settings.viewer = Viewer::Infinite;
        check("perspective_infinite_viewer", ctx, &m, &infinite);
        // Where the viewer is matters here: the orthographic default (at infinity) and the
        // local viewer give different highlights, so the checks above can tell them apart.
        let at_infinity = gpu_render(ctx, &m, &setup(phong(40.0, 0.0), vec![bulb()]));
        let at_eye = gpu_render(ctx, &m, &local);
        let moved = (0..SIZE * SIZE)
            .filter(|i| {
                let (a, b) = (at_infinity.ldr[*i as usize], at_eye.ldr[*i as usize]);
                (0..3).any(|c| a[c].abs_diff(b[c]) > 8)
            })
            .count();
        assert!(
            moved > 50,
            "only {moved} pixels differ between the two viewers"
        );
    });
}
