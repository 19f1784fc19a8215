//! The lighting passes against the f64 CPU reference (`ashlight-reference`), pixel by pixel,
//! on analytic scenes: a finely tessellated unit sphere over a plane, orthographic camera,
//! lavapipe with validation on. Silhouette, shadow-edge, cut-off and terminator pixels are
//! excluded (the reference classifies them); every other pixel must be within 2/255 of the
//! reference's sRGB encoding on at least 99.5 % of pixels.

mod common;

use ashlight_device::testing::with_clean_context;
use ashlight_device::Context;
use ashlight_graph::passes::{
    Camera, LightDesc, LightKind, LightingSettings, MsaaShading, PhongMode, ShadingModel,
    ShadowTechniques, SpecularForm, Tonemap,
};
use ashlight_reference::prelude as r;
use ashlight_reference::tonemap::{FinalPass, OutputEncoding, ToneMap};
use ashlight_scene::{
    procedural, CookTorranceParams, FresnelMode, Material, PhongParams, Primitive,
};
use glam::{DVec3, Mat4, Vec3, Vec4};

const SIZE: u32 = 128;

/// A material both sides understand.
#[derive(Clone, Copy)]
enum TestMaterial {
    Phong {
        diffuse: Vec3,
        specular: Vec3,
        shininess: f32,
        fresnel: f32,
    },
    CookTorrance {
        diffuse: Vec3,
        f0: Vec3,
        m: f32,
        schlick: bool,
    },
    Gltf {
        base: Vec3,
        metallic: f32,
        roughness: f32,
    },
}

const AMBIENT: Vec3 = Vec3::new(0.2, 0.2, 0.2);
const EMISSIVE: Vec3 = Vec3::new(0.0, 0.0, 0.02);

fn d(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

impl TestMaterial {
    fn scene(&self) -> Material {
        let mut m = Material::default();
        match *self {
            TestMaterial::Phong {
                diffuse,
                specular,
                shininess,
                fresnel,
            } => {
                m.phong = PhongParams {
                    ambient: AMBIENT,
                    diffuse,
                    specular,
                    emissive: EMISSIVE,
                    shininess,
                    schlick: fresnel > 0.0,
                };
            }
            TestMaterial::CookTorrance {
                diffuse,
                f0,
                m: rough,
                schlick,
            } => {
                m.cook_torrance = CookTorranceParams {
                    ambient: AMBIENT,
                    diffuse,
                    emissive: EMISSIVE,
                    m: rough,
                    f0,
                    ior: ashlight_scene::ior_from_f0(f0),
                    specular_scale: Vec3::ONE,
                    fresnel: if schlick {
                        FresnelMode::Schlick
                    } else {
                        FresnelMode::Full
                    },
                };
            }
            TestMaterial::Gltf {
                base,
                metallic,
                roughness,
            } => {
                m.base_color_factor = base.extend(1.0);
                m.metallic_factor = metallic;
                m.roughness_factor = roughness;
                m.phong.emissive = EMISSIVE;
            }
        }
        m.double_sided = true;
        m
    }

    fn reference(&self) -> r::Material {
        match *self {
            TestMaterial::Phong {
                diffuse,
                specular,
                shininess,
                fresnel,
            } => r::Material::Phong(r::PhongMaterial {
                emissive: d(EMISSIVE),
                ambient: d(AMBIENT),
                diffuse: d(diffuse),
                specular: d(specular),
                shininess: shininess as f64,
                use_fresnel: fresnel as f64,
            }),
            TestMaterial::CookTorrance {
                diffuse,
                f0,
                m,
                schlick,
            } => r::Material::CookTorrance(r::CookTorranceMaterial {
                emissive: d(EMISSIVE),
                ambient: d(AMBIENT),
                diffuse: d(diffuse),
                eta: ashlight_reference::fresnel::eta_from_f0_rgb(d(f0)),
                roughness: m as f64,
                specular_scale: DVec3::ONE,
                fresnel: if schlick {
                    r::FresnelMode::Schlick
                } else {
                    r::FresnelMode::Full
                },
            }),
            TestMaterial::Gltf {
                base,
                metallic,
                roughness,
            } => r::Material::MetallicRoughness(
                r::MetallicRoughnessMaterial::new(
                    d(base),
                    metallic as f64,
                    roughness as f64,
                    d(EMISSIVE),
                )
                .unwrap(),
            ),
        }
    }

    fn model(&self) -> ShadingModel {
        match self {
            TestMaterial::Phong { .. } => ShadingModel::Phong,
            TestMaterial::CookTorrance { .. } => ShadingModel::CookTorrance,
            TestMaterial::Gltf { .. } => ShadingModel::Gltf,
        }
    }
}

/// A light both sides understand.
#[derive(Clone, Copy)]
struct TestLight {
    kind: LightKind,
    colour: Vec3,
    ambient: Vec3,
    attenuation: Option<Vec3>,
    shadows: bool,
}

impl TestLight {
    fn new(kind: LightKind, colour: Vec3) -> Self {
        Self {
            kind,
            colour,
            ambient: Vec3::ZERO,
            attenuation: None,
            shadows: false,
        }
    }

    fn gpu(&self) -> LightDesc {
        LightDesc {
            ambient: self.ambient,
            attenuation: self.attenuation,
            casts_shadows: self.shadows,
            ..LightDesc::new(self.kind, self.colour)
        }
    }

    fn reference(&self) -> r::Light {
        let c = d(self.colour);
        let mut l = match self.kind {
            LightKind::Directional { direction } => r::Light::directional(d(direction), c).unwrap(),
            LightKind::Point { position } => r::Light::point(d(position), c),
            LightKind::Spot {
                position,
                axis,
                cutoff,
                exponent,
            } => r::Light::spot(d(position), d(axis), cutoff as f64, exponent as f64, c).unwrap(),
        };
        l = l.with_ambient(d(self.ambient)).with_shadows(self.shadows);
        if let Some(k) = self.attenuation {
            l = l
                .with_attenuation(r::Attenuation::new(k.x as f64, k.y as f64, k.z as f64).unwrap());
        }
        l
    }
}

struct Setup {
    sphere: TestMaterial,
    plane: TestMaterial,
    lights: Vec<TestLight>,
    settings: LightingSettings,
    /// Extra spheres (centre, radius) with the sphere's material.
    extra_spheres: Vec<(Vec3, f32)>,
}

const EYE: Vec3 = Vec3::new(0.0, 3.0, 6.0);
const TARGET: Vec3 = Vec3::new(0.0, -0.3, 0.0);
const BOX: f32 = 2.4;

fn camera() -> Camera {
    Camera::look_at(EYE, TARGET, Vec3::Y).orthographic((-BOX, BOX), (-BOX, BOX), 0.1, 30.0)
}

fn reference_scene(setup: &Setup, shadows: bool) -> r::AnalyticScene {
    let cam = r::Camera::look_at(d(EYE), d(TARGET), DVec3::Y)
        .unwrap()
        .orthographic(
            (-BOX as f64, BOX as f64),
            (-BOX as f64, BOX as f64),
            0.1,
            30.0,
        )
        .unwrap();
    let mut objects = vec![
        r::Object::sphere(DVec3::ZERO, 1.0, setup.sphere.reference()).unwrap(),
        r::Object::plane(
            DVec3::Y,
            DVec3::new(0.0, -1.0, 0.0),
            setup.plane.reference(),
        )
        .unwrap(),
    ];
    for (c, radius) in &setup.extra_spheres {
        objects.push(r::Object::sphere(d(*c), *radius as f64, setup.sphere.reference()).unwrap());
    }
    let lights = setup
        .lights
        .iter()
        .map(|l| l.reference().with_shadows(shadows && l.shadows))
        .collect();
    let mut scene = r::AnalyticScene::new(cam, objects, lights, d(setup.settings.global_ambient));
    scene.globals.specular_form = match setup.settings.specular {
        SpecularForm::Reflection => r::SpecularForm::Reflection,
        SpecularForm::Halfway => r::SpecularForm::Halfway,
    };
    scene.globals.two_sided = setup.settings.two_sided;
    scene
}

struct Meshes {
    sphere: Primitive,
    plane: Primitive,
}

fn meshes() -> Meshes {
    Meshes {
        sphere: procedural::sphere(1.0, 256, 128),
        plane: procedural::plane(60.0, 60.0, 1),
    }
}

fn gpu_render(ctx: &Context, meshes: &Meshes, setup: &Setup) -> common::Rendered {
    let sphere_mat = setup.sphere.scene();
    let plane_mat = setup.plane.scene();
    let mut objects = vec![
        ashlight_graph::passes::SceneObject {
            primitive: &meshes.sphere,
            world: Mat4::IDENTITY,
            material: &sphere_mat,
            casts_shadows: true,
            planar_receiver: None,
        },
        ashlight_graph::passes::SceneObject {
            primitive: &meshes.plane,
            world: Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)),
            material: &plane_mat,
            casts_shadows: false,
            planar_receiver: Some(Vec4::new(0.0, 1.0, 0.0, 1.0)),
        },
    ];
    let extra: Vec<Mat4> = setup
        .extra_spheres
        .iter()
        .map(|(c, radius)| Mat4::from_translation(*c) * Mat4::from_scale(Vec3::splat(*radius)))
        .collect();
    for world in &extra {
        objects.push(ashlight_graph::passes::SceneObject {
            primitive: &meshes.sphere,
            world: *world,
            material: &sphere_mat,
            casts_shadows: true,
            planar_receiver: None,
        });
    }
    let lights: Vec<LightDesc> = setup.lights.iter().map(|l| l.gpu()).collect();
    let mut settings = setup.settings;
    settings.model = setup.sphere.model();
    settings.tonemap = Tonemap::None;
    common::render(ctx, &objects, &camera(), &lights, &settings, SIZE, SIZE)
}

fn encode(c: DVec3) -> [u8; 3] {
    FinalPass {
        exposure: 1.0,
        tone_map: ToneMap::None,
        encoding: OutputEncoding::Srgb,
    }
    .apply(c)
}

/// Compared pixels, pixels within 2/255, the worst difference.
#[derive(Debug)]
struct Comparison {
    compared: usize,
    within: usize,
    worst: u8,
    worst_at: (u32, u32),
}

impl Comparison {
    fn fraction(&self) -> f64 {
        self.within as f64 / self.compared.max(1) as f64
    }
}

/// Compares every interior pixel; `expected` maps the reference's linear value (and the
/// pixel) to what the GPU should show.
fn compare(
    rendered: &common::Rendered,
    reference: &r::AnalyticScene,
    mut expected: impl FnMut(u32, u32, DVec3) -> DVec3,
) -> Comparison {
    let mut c = Comparison {
        compared: 0,
        within: 0,
        worst: 0,
        worst_at: (0, 0),
    };
    for y in 0..SIZE {
        for x in 0..SIZE {
            if reference.silhouette(x, y, SIZE, SIZE, 2) != r::Silhouette::Interior {
                continue;
            }
            let Some(value) = reference.shade_pixel(x, y, SIZE, SIZE) else {
                continue;
            };
            let want = encode(expected(x, y, value));
            let got = rendered.ldr_at(x, y);
            let diff = (0..3).map(|i| want[i].abs_diff(got[i])).max().unwrap_or(0);
            c.compared += 1;
            if diff <= 2 {
                c.within += 1;
            }
            if diff > c.worst {
                c.worst = diff;
                c.worst_at = (x, y);
            }
        }
    }
    c
}

fn check(name: &str, ctx: &Context, meshes: &Meshes, setup: &Setup) -> Comparison {
    let rendered = gpu_render(ctx, meshes, setup);
    rendered.save(name);
    let reference = reference_scene(setup, setup.settings.shadows.techniques.maps);
    let c = compare(&rendered, &reference, |_, _, v| v);
    println!(
        "{name}: {} of {} interior pixels within 2/255 ({:.3} %), worst {} at {:?}",
        c.within,
        c.compared,
        100.0 * c.fraction(),
        c.worst,
        c.worst_at
    );
    assert!(
        c.compared > SIZE as usize * SIZE as usize / 3,
        "{name}: too few interior pixels ({})",
        c.compared
    );
    assert!(c.fraction() >= 0.995, "{name}: {c:?}");
    c
}

fn phong(shininess: f32, fresnel: f32) -> TestMaterial {
    TestMaterial::Phong {
        diffuse: Vec3::new(0.6, 0.35, 0.2),
        specular: Vec3::splat(0.4),
        shininess,
        fresnel,
    }
}

fn floor() -> TestMaterial {
    TestMaterial::Phong {
        diffuse: Vec3::new(0.3, 0.5, 0.3),
        specular: Vec3::splat(0.1),
        shininess: 8.0,
        fresnel: 0.0,
    }
}

fn sun() -> TestLight {
    TestLight::new(
        LightKind::Directional {
            direction: Vec3::new(-0.4, -1.0, -0.5).normalize(),
        },
        Vec3::splat(0.8),
    )
}

fn bulb() -> TestLight {
    TestLight::new(
        LightKind::Point {
            position: Vec3::new(1.5, 2.5, 2.0),
        },
        Vec3::splat(0.9),
    )
}

fn spot() -> TestLight {
    TestLight::new(
        LightKind::Spot {
            position: Vec3::new(-1.0, 3.0, 1.5),
            axis: Vec3::new(0.3, -1.0, -0.45).normalize(),
            cutoff: 0.55,
            exponent: 3.0,
        },
        Vec3::splat(1.0),
    )
}

fn setup(sphere: TestMaterial, lights: Vec<TestLight>) -> Setup {
    Setup {
        sphere,
        plane: floor(),
        lights,
        settings: LightingSettings::default(),
        extra_spheres: vec![],
    }
}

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
            s.plane = TestMaterial::CookTorrance {
                diffuse: Vec3::new(0.3, 0.5, 0.3),
                f0: Vec3::splat(0.04),
                m: 0.4,
                schlick: false,
            };
            check(name, ctx, &m, &s);
        }
        let ct = TestMaterial::CookTorrance {
            diffuse: Vec3::splat(0.2),
            f0: Vec3::splat(0.6),
            m: 0.3,
            schlick: true,
        };
        let mut s = setup(ct, vec![sun()]);
        s.plane = TestMaterial::CookTorrance {
            diffuse: Vec3::new(0.3, 0.5, 0.3),
            f0: Vec3::splat(0.04),
            m: 0.4,
            schlick: true,
        };
        check("ct_schlick", ctx, &m, &s);
        for (name, rough) in [("gltf_r0.3", 0.3), ("gltf_r0.7", 0.7)] {
            let g = TestMaterial::Gltf {
                base: Vec3::new(0.8, 0.5, 0.3),
                metallic: 0.5,
                roughness: rough,
            };
            let mut s = setup(g, vec![bulb()]);
            s.plane = TestMaterial::Gltf {
                base: Vec3::new(0.3, 0.5, 0.3),
                metallic: 0.0,
                roughness: 0.8,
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
fn gouraud_misses_the_highlight_that_phong_shading_puts_where_the_reference_does() {
    with_clean_context(|ctx| {
        // A coarse sphere: 12 × 6 facets.
        let coarse = Meshes {
            sphere: procedural::sphere(1.0, 12, 6),
            plane: procedural::plane(60.0, 60.0, 1),
        };
        let shiny = TestMaterial::Phong {
            diffuse: Vec3::splat(0.2),
            specular: Vec3::splat(0.8),
            shininess: 60.0,
            fresnel: 0.0,
        };
        let mut s = setup(
            shiny,
            vec![TestLight::new(
                LightKind::Point {
                    position: Vec3::new(0.7, 2.2, 4.0),
                },
                Vec3::ONE,
            )],
        );
        s.settings.mode = PhongMode::Phong;
        let phong_image = gpu_render(ctx, &coarse, &s);
        s.settings.mode = PhongMode::Gouraud;
        let gouraud_image = gpu_render(ctx, &coarse, &s);
        phong_image.save("coarse_phong");
        gouraud_image.save("coarse_gouraud");
        let reference = reference_scene(&s, false);
        let brightest = |f: &dyn Fn(u32, u32) -> f64| {
            let mut best = (0, 0, f64::MIN);
            for y in 0..SIZE {
                for x in 0..SIZE {
                    let v = f(x, y);
                    if v > best.2 {
                        best = (x, y, v);
                    }
                }
            }
            best
        };
        let on_sphere = |x, y| {
            reference
                .trace_pixel(x, y, SIZE, SIZE)
                .is_some_and(|p| p.object == 0)
        };
        let luminance = |img: &common::Rendered, x, y| {
            if on_sphere(x, y) {
                img.hdr_at(x, y)[..3].iter().map(|c| *c as f64).sum()
            } else {
                f64::MIN
            }
        };
        let r_peak = brightest(&|x, y| {
            if on_sphere(x, y) {
                reference
                    .shade_pixel(x, y, SIZE, SIZE)
                    .map_or(f64::MIN, |v| v.element_sum())
            } else {
                f64::MIN
            }
        });
        let p_peak = brightest(&|x, y| luminance(&phong_image, x, y));
        let g_peak = brightest(&|x, y| luminance(&gouraud_image, x, y));
        println!("peaks: reference {r_peak:?}, Phong shading {p_peak:?}, Gouraud {g_peak:?}");
        let distance = |a: (u32, u32, f64), b: (u32, u32, f64)| {
            ((a.0 as f64 - b.0 as f64).powi(2) + (a.1 as f64 - b.1 as f64).powi(2)).sqrt()
        };
        assert!(
            distance(p_peak, r_peak) <= 3.0,
            "Phong-shaded highlight at {p_peak:?}, reference {r_peak:?}"
        );
        // Gouraud interpolates vertex colours: the highlight between vertices is missed
        // (dimmer peak) and lands on a vertex instead.
        assert!(
            g_peak.2 < 0.8 * p_peak.2,
            "Gouraud peak {g_peak:?} vs Phong {p_peak:?}"
        );
    });
}

#[test]
fn flat_shading_uses_the_true_face_normal_facing_the_viewer() {
    with_clean_context(|ctx| {
        let m = meshes();
        let mut s = setup(phong(20.0, 0.0), vec![sun(), bulb()]);
        s.settings.mode = PhongMode::Flat;
        let rendered = gpu_render(ctx, &m, &s);
        rendered.save("flat");
        let reference = reference_scene(&s, false);
        // The floor is flat: face normals are its exact normal, so it matches the reference;
        // a wrong derivative order would light it from behind (ambient only).
        let mut compared = 0;
        for y in 0..SIZE {
            for x in 0..SIZE {
                if reference.silhouette(x, y, SIZE, SIZE, 2) != r::Silhouette::Interior
                    || reference
                        .trace_pixel(x, y, SIZE, SIZE)
                        .is_none_or(|p| p.object != 1)
                {
                    continue;
                }
                let want = encode(reference.shade_pixel(x, y, SIZE, SIZE).unwrap());
                let got = rendered.ldr_at(x, y);
                assert!(
                    (0..3).all(|i| want[i].abs_diff(got[i]) <= 2),
                    "({x}, {y}): {got:?} vs {want:?}"
                );
                compared += 1;
            }
        }
        assert!(compared > 3000, "{compared}");
        // A coarse sphere is visibly faceted: along a row, the colour changes only where a
        // facet ends, unlike Phong shading's smooth gradient.
        // With a directional light and no specular, flat lighting is constant per facet.
        let coarse = Meshes {
            sphere: procedural::sphere(1.0, 12, 6),
            plane: procedural::plane(60.0, 60.0, 1),
        };
        s.lights = vec![sun()];
        s.sphere = TestMaterial::Phong {
            diffuse: Vec3::new(0.6, 0.35, 0.2),
            specular: Vec3::ZERO,
            shininess: 1.0,
            fresnel: 0.0,
        };
        let flat = gpu_render(ctx, &coarse, &s);
        s.settings.mode = PhongMode::Phong;
        let smooth = gpu_render(ctx, &coarse, &s);
        let changes = |img: &common::Rendered| {
            (45..85)
                .filter(|&x| img.ldr_at(x, 45) != img.ldr_at(x + 1, 45))
                .count()
        };
        assert!(
            changes(&flat) < 12 && changes(&smooth) > 30,
            "flat {} vs smooth {}",
            changes(&flat),
            changes(&smooth)
        );
    });
}

#[test]
fn msaa_resolves_edges_and_keeps_interiors() {
    with_clean_context(|ctx| {
        let m = meshes();
        let mut s = setup(phong(20.0, 0.0), vec![bulb()]);
        s.settings.msaa = 4;
        // Both ways of shading a multisampled frame match the reference inside surfaces.
        s.settings.msaa_shading = MsaaShading::Deferred;
        check("msaa4_deferred", ctx, &m, &s);
        s.settings.msaa_shading = MsaaShading::Forward;
        let c = check("msaa4", ctx, &m, &s);
        s.settings.msaa = 1;
        let single = gpu_render(ctx, &m, &s);
        s.settings.msaa = 4;
        let multi = gpu_render(ctx, &m, &s);
        let reference = reference_scene(&s, false);
        let mut edges = 0;
        let mut softened = 0;
        for y in 0..SIZE {
            for x in 0..SIZE {
                if reference.silhouette(x, y, SIZE, SIZE, 0) == r::Silhouette::Edge {
                    edges += 1;
                    if single.ldr_at(x, y) != multi.ldr_at(x, y) {
                        softened += 1;
                    }
                }
            }
        }
        println!("msaa: {c:?}; {softened} of {edges} edge pixels differ from the 1-sample image");
        // Silhouettes are anti-aliased (shadow and terminator "edges" need not change).
        assert!(softened >= 100, "{softened} of {edges}");
    });
}

#[test]
fn back_faces_of_single_sided_materials_are_culled_and_wireframe_draws_edges_only() {
    with_clean_context(|ctx| {
        let quad = procedural::plane(2.0, 2.0, 1);
        let mut one_sided = phong(20.0, 0.0).scene();
        one_sided.double_sided = false;
        let two_sided = phong(20.0, 0.0).scene();
        // The plane faces +y; the camera looks up at it from below: its back.
        let below = Camera::look_at(Vec3::new(0.0, -5.0, 0.01), Vec3::ZERO, Vec3::Z).orthographic(
            (-2.0, 2.0),
            (-2.0, 2.0),
            0.1,
            20.0,
        );
        let light = [LightDesc::new(
            LightKind::Directional { direction: Vec3::Y },
            Vec3::ONE,
        )];
        let mut settings = LightingSettings {
            tonemap: Tonemap::None,
            ..Default::default()
        };
        let draw = |material: &Material, settings: &LightingSettings| {
            let objects = [ashlight_graph::passes::SceneObject {
                primitive: &quad,
                world: Mat4::IDENTITY,
                material,
                casts_shadows: false,
                planar_receiver: None,
            }];
            common::render(ctx, &objects, &below, &light, settings, 64, 64)
        };
        let culled = draw(&one_sided, &settings);
        assert_eq!(
            culled.ldr_at(32, 32),
            [0, 0, 0, 255],
            "back face of a single-sided material is culled"
        );
        let drawn = draw(&two_sided, &settings);
        assert!(
            drawn.ldr_at(32, 32)[0] > 100,
            "two-sided: the back is lit with the flipped normal"
        );
        settings.wireframe = true;
        let wire = draw(&two_sided, &settings);
        // The quad's border and diagonal are drawn, its interior is background.
        assert_eq!(wire.ldr_at(20, 44), [0, 0, 0, 255]);
        // Border and diagonal only: a few hundred pixels, not the filled 64².
        let lit = wire.ldr.iter().filter(|p| p[0] > 0).count();
        assert!((100..800).contains(&lit), "{lit} wireframe pixels");
    });
}

#[test]
fn pcf_kernels_soften_only_shadow_edges_and_keep_lit_and_shadowed_areas_exact() {
    // Visibility is the mean of (2r + 1)^2 depth comparisons: where every texel of the
    // kernel agrees (fully lit or fully shadowed) it is exactly 1 or 0 for every radius, so
    // a kernel that took a wrong texel count or a wrong normalisation would change pixels far
    // from any shadow edge too. Larger kernels widen the penumbra.
    with_clean_context(|ctx| {
        let m = meshes();
        // Straight down: shadow-map texels are squares on the floor, about 3 pixels wide.
        let mut light = sun();
        light.kind = LightKind::Directional {
            direction: Vec3::NEG_Y,
        };
        light.shadows = true;
        let mut s = setup(phong(20.0, 0.0), vec![light]);
        s.settings.shadows.techniques = ShadowTechniques {
            maps: false,
            planar: false,
        };
        let unshadowed = gpu_render(ctx, &m, &s);
        s.settings.shadows.techniques.maps = true;
        s.settings.shadows.receiver_bias = 0.001;
        // A 1024² map: a texel spans about 1.5 pixels of the floor here (measured from the
        // hard shadow's steps, about 6 pixels with a 256² map).
        s.settings.shadows.map_size = 1024;
        let mut renders = Vec::new();
        for radius in 0..=3 {
            s.settings.shadows.pcf_radius = radius;
            renders.push(gpu_render(ctx, &m, &s));
        }
        let hard = &renders[0];
        renders[3].save("pcf_radius_3");
        // Pixels the hard shadow darkens.
        let shadowed = |x: u32, y: u32| hard.ldr_at(x, y) != unshadowed.ldr_at(x, y);
        let near_edge = |x: u32, y: u32, reach: u32| {
            let (mut inside, mut outside) = (false, false);
            for yy in y.saturating_sub(reach)..=(y + reach).min(SIZE - 1) {
                for xx in x.saturating_sub(reach)..=(x + reach).min(SIZE - 1) {
                    if shadowed(xx, yy) {
                        inside = true;
                    } else {
                        outside = true;
                    }
                }
            }
            inside && outside
        };
        let reference = reference_scene(&s, true);
        let on_floor = |x: u32, y: u32| {
            reference
                .trace_pixel(x, y, SIZE, SIZE)
                .is_some_and(|p| p.object == 1)
        };
        let in_shadow = (0..SIZE)
            .flat_map(|y| (0..SIZE).map(move |x| (x, y)))
            .filter(|&(x, y)| shadowed(x, y))
            .count();
        assert!(in_shadow > 300, "only {in_shadow} shadowed pixels");
        let mut previous = 0;
        for (radius, soft) in renders.iter().enumerate().skip(1) {
            let differing: Vec<(u32, u32)> = (0..SIZE)
                .flat_map(|y| (0..SIZE).map(move |x| (x, y)))
                .filter(|&(x, y)| hard.ldr_at(x, y) != soft.ldr_at(x, y))
                .collect();
            // A kernel reaches r texels, under 2r pixels; two more for the edge's own texel.
            let reach = 2 * radius as u32 + 2;
            // On the floor (object 1): the sphere's own terminator is a shadow edge too, one
            // the hard-shadow mask does not show.
            let far: Vec<_> = differing
                .iter()
                .filter(|&&(x, y)| on_floor(x, y) && !near_edge(x, y, reach))
                .collect();
            println!(
                "PCF radius {radius}: {} pixels differ from radius 0, {} of them more than {reach} px from a shadow edge",
                differing.len(),
                far.len()
            );
            assert!(
                differing.len() > previous,
                "radius {radius}: the penumbra must widen"
            );
            assert!(
                far.is_empty(),
                "radius {radius}: pixels away from edges changed: {far:?}"
            );
            previous = differing.len();
        }
    });
}
