//! What the lighting tests against the CPU reference share: the analytic scene (a finely
//! tessellated unit sphere over a plane under an orthographic camera) as the GPU and the
//! reference both see it, and the per-pixel comparison: silhouette, shadow-edge, cut-off
//! and terminator pixels are excluded (the reference classifies them); every other pixel
//! must be within 2/255 of the reference's sRGB encoding on at least 99.5 % of pixels.

#![allow(dead_code, unused_imports)]

use super::common;
pub use ashlight_device::Context;
pub use ashlight_passes::{
    Camera, LightDesc, LightKind, LightingSettings, MsaaShading, PhongMode, ShadingModel,
    ShadowTechniques, SpecularForm, Tonemap, Viewer,
};
pub use ashlight_reference::prelude as r;
pub use ashlight_reference::tonemap::{FinalPass, OutputEncoding, ToneMap};
pub use ashlight_scene::{
    procedural, CookTorranceParams, FresnelMode, Material, PhongParams, Primitive,
};
pub use glam::{DVec3, Mat4, Vec3, Vec4};

pub const SIZE: u32 = 128;

/// A material both sides understand.
#[derive(Clone, Copy)]
pub enum TestMaterial {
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
        /// KHR_materials_ior (1.5: glTF's default F0 of 0.04).
        ior: f32,
    },
}

pub const AMBIENT: Vec3 = Vec3::new(0.2, 0.2, 0.2);
pub const EMISSIVE: Vec3 = Vec3::new(0.0, 0.0, 0.02);

pub fn d(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

impl TestMaterial {
    pub fn scene(&self) -> Material {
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
                ior,
            } => {
                m.base_color_factor = base.extend(1.0);
                m.metallic_factor = metallic;
                m.roughness_factor = roughness;
                m.ior = ior;
                m.phong.emissive = EMISSIVE;
            }
        }
        m.double_sided = true;
        m
    }

    pub fn reference(&self) -> r::Material {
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
                ior,
            } => r::Material::MetallicRoughness(
                r::MetallicRoughnessMaterial::new(
                    d(base),
                    metallic as f64,
                    roughness as f64,
                    d(EMISSIVE),
                )
                .and_then(|m| m.with_ior(ior as f64))
                .unwrap(),
            ),
        }
    }

    pub fn model(&self) -> ShadingModel {
        match self {
            TestMaterial::Phong { .. } => ShadingModel::Phong,
            TestMaterial::CookTorrance { .. } => ShadingModel::CookTorrance,
            TestMaterial::Gltf { .. } => ShadingModel::Gltf,
        }
    }
}

/// A light both sides understand.
#[derive(Clone, Copy)]
pub struct TestLight {
    pub kind: LightKind,
    pub colour: Vec3,
    pub ambient: Vec3,
    pub attenuation: Option<Vec3>,
    pub shadows: bool,
}

impl TestLight {
    pub fn new(kind: LightKind, colour: Vec3) -> Self {
        Self {
            kind,
            colour,
            ambient: Vec3::ZERO,
            attenuation: None,
            shadows: false,
        }
    }

    pub fn gpu(&self) -> LightDesc {
        LightDesc {
            ambient: self.ambient,
            attenuation: self.attenuation,
            casts_shadows: self.shadows,
            ..LightDesc::new(self.kind, self.colour)
        }
    }

    pub fn reference(&self) -> r::Light {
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

pub struct Setup {
    pub sphere: TestMaterial,
    pub plane: TestMaterial,
    pub lights: Vec<TestLight>,
    pub settings: LightingSettings,
    /// Extra spheres (centre, radius) with the sphere's material.
    pub extra_spheres: Vec<(Vec3, f32)>,
    /// Seen through a perspective projection ([`FOV_Y`]) rather than the orthographic one.
    pub perspective: bool,
}

pub const EYE: Vec3 = Vec3::new(0.0, 3.0, 6.0);
pub const TARGET: Vec3 = Vec3::new(0.0, -0.3, 0.0);
pub const BOX: f32 = 2.4;

/// The vertical field of view of the perspective cases: the sphere and the plane's near
/// part fill about the view the orthographic box does.
pub const FOV_Y: f32 = 0.75;

pub fn camera(setup: &Setup) -> Camera {
    let look = Camera::look_at(EYE, TARGET, Vec3::Y);
    if setup.perspective {
        look.perspective(FOV_Y, 1.0, 0.1, 30.0)
    } else {
        look.orthographic((-BOX, BOX), (-BOX, BOX), 0.1, 30.0)
    }
}

pub fn reference_scene(setup: &Setup, shadows: bool) -> r::AnalyticScene {
    let look = r::Camera::look_at(d(EYE), d(TARGET), DVec3::Y).unwrap();
    let cam = if setup.perspective {
        look.perspective(FOV_Y as f64, 1.0, 0.1, 30.0)
    } else {
        let b = BOX as f64;
        look.orthographic((-b, b), (-b, b), 0.1, 30.0)
    }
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
    scene.viewer = match setup.settings.viewer {
        Viewer::Projection => r::ViewerChoice::Projection,
        Viewer::Local => r::ViewerChoice::Local,
        Viewer::Infinite => r::ViewerChoice::Infinite,
    };
    scene
}

pub struct Meshes {
    pub sphere: Primitive,
    pub plane: Primitive,
}

pub fn meshes() -> Meshes {
    Meshes {
        sphere: procedural::sphere(1.0, 256, 128),
        plane: procedural::plane(60.0, 60.0, 1),
    }
}

pub fn gpu_render(ctx: &Context, meshes: &Meshes, setup: &Setup) -> common::Rendered {
    let sphere_mat = setup.sphere.scene();
    let plane_mat = setup.plane.scene();
    let mut objects = vec![
        ashlight_passes::SceneObject {
            primitive: &meshes.sphere,
            world: Mat4::IDENTITY,
            material: &sphere_mat,
            casts_shadows: true,
            planar_receiver: None,
            deformable: None,
        },
        ashlight_passes::SceneObject {
            primitive: &meshes.plane,
            world: Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)),
            material: &plane_mat,
            casts_shadows: false,
            planar_receiver: Some(Vec4::new(0.0, 1.0, 0.0, 1.0)),
            deformable: None,
        },
    ];
    let extra: Vec<Mat4> = setup
        .extra_spheres
        .iter()
        .map(|(c, radius)| Mat4::from_translation(*c) * Mat4::from_scale(Vec3::splat(*radius)))
        .collect();
    for world in &extra {
        objects.push(ashlight_passes::SceneObject {
            primitive: &meshes.sphere,
            world: *world,
            material: &sphere_mat,
            casts_shadows: true,
            planar_receiver: None,
            deformable: None,
        });
    }
    let lights: Vec<LightDesc> = setup.lights.iter().map(|l| l.gpu()).collect();
    let mut settings = setup.settings;
    settings.model = setup.sphere.model();
    settings.tonemap = Tonemap::None;
    common::render(
        ctx,
        &objects,
        &camera(setup),
        &lights,
        &settings,
        SIZE,
        SIZE,
    )
}

pub fn encode(c: DVec3) -> [u8; 3] {
    FinalPass {
        exposure: 1.0,
        tone_map: ToneMap::None,
        encoding: OutputEncoding::Srgb,
    }
    .apply(c)
}

/// Compared pixels, pixels within 2/255, the worst difference.
#[derive(Debug)]
pub struct Comparison {
    pub compared: usize,
    pub within: usize,
    pub worst: u8,
    pub worst_at: (u32, u32),
}

impl Comparison {
    pub fn fraction(&self) -> f64 {
        self.within as f64 / self.compared.max(1) as f64
    }
}

/// Compares every interior pixel; `expected` maps the reference's linear value (and the
/// pixel) to what the GPU should show.
pub fn compare(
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

pub fn check(name: &str, ctx: &Context, meshes: &Meshes, setup: &Setup) -> Comparison {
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

pub fn phong(shininess: f32, fresnel: f32) -> TestMaterial {
    TestMaterial::Phong {
        diffuse: Vec3::new(0.6, 0.35, 0.2),
        specular: Vec3::splat(0.4),
        shininess,
        fresnel,
    }
}

pub fn floor() -> TestMaterial {
    TestMaterial::Phong {
        diffuse: Vec3::new(0.3, 0.5, 0.3),
        specular: Vec3::splat(0.1),
        shininess: 8.0,
        fresnel: 0.0,
    }
}

pub fn sun() -> TestLight {
    TestLight::new(
        LightKind::Directional {
            direction: Vec3::new(-0.4, -1.0, -0.5).normalize(),
        },
        Vec3::splat(0.8),
    )
}

pub fn bulb() -> TestLight {
    TestLight::new(
        LightKind::Point {
            position: Vec3::new(1.5, 2.5, 2.0),
        },
        Vec3::splat(0.9),
    )
}

pub fn spot() -> TestLight {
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

pub fn setup(sphere: TestMaterial, lights: Vec<TestLight>) -> Setup {
    Setup {
        sphere,
        plane: floor(),
        lights,
        settings: LightingSettings::default(),
        extra_spheres: vec![],
        perspective: false,
    }
}

/// The Cook-Torrance tests' ground: green, dielectric, m = 0.4, with Schlick's or the full
/// Fresnel term.
pub fn green_cook_torrance_plane(schlick: bool) -> TestMaterial {
    TestMaterial::CookTorrance {
        diffuse: Vec3::new(0.3, 0.5, 0.3),
        f0: Vec3::splat(0.04),
        m: 0.4,
        schlick,
    }
}
