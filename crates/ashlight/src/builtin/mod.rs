//! The built-in scenes: the course's figures (docs/scenes.md) — the six teapots (RS-06),
//! the two cubes (RS-07), the Cook-Torrance metallic tori (RS-08), the planar and mapped
//! shadow footprint (RS-S1) and the spotlight on a wall (RS-S3); the textured ones are in
//! `textured.rs`.

mod curved;
mod textured;

use crate::render_scene::{LookAt, Object, Preset, RenderScene};
use crate::{Error, Result};
use ashlight_passes::{
    LightDesc, LightKind, LightingSettings, PhongMode, ShadingModel, ShadowTechniques,
};
use ashlight_scene::{procedural, CookTorranceParams, Material, PhongParams, Primitive};
use glam::{Mat4, Vec3, Vec4};

/// The scene `ashlight render` draws when given no input.
pub const DEFAULT: &str = "teapot-gouraud-specular";

/// A built-in scene's name and what it shows.
pub struct BuiltinInfo {
    /// Its name (`--builtin NAME`).
    pub name: &'static str,
    /// One line about it.
    pub description: &'static str,
}

/// Every built-in scene.
pub const BUILTINS: &[BuiltinInfo] = &[
    BuiltinInfo {
        name: "teapot-wireframe",
        description: "RS-06 (a): the Utah teapot's edges, constant white",
    },
    BuiltinInfo {
        name: "teapot-unlit",
        description: "RS-06 (b): one solid colour, no lighting",
    },
    BuiltinInfo {
        name: "teapot-flat",
        description: "RS-06 (c): flat shading, ambient + diffuse",
    },
    BuiltinInfo {
        name: "teapot-gouraud",
        description: "RS-06 (d): Gouraud shading, ambient + diffuse",
    },
    BuiltinInfo {
        name: "teapot-flat-specular",
        description: "RS-06 (e): flat shading, ambient + diffuse + specular",
    },
    BuiltinInfo {
        name: "teapot-gouraud-specular",
        description: "RS-06 (f): Gouraud shading with a specular highlight (the default)",
    },
    BuiltinInfo {
        name: "cube-face-normals",
        description: "RS-07 (a): a reddish cube whose normals are perpendicular to each face",
    },
    BuiltinInfo {
        name: "cube-centre-normals",
        description: "RS-07 (b): the same cube with normals pointing out from the centre",
    },
    BuiltinInfo {
        name: "tori",
        description:
            "RS-08: Cook-Torrance gold, silver and platinum tori, roughness 0.4, five white lights",
    },
    BuiltinInfo {
        name: "shadows-planar",
        description:
            "RS-S1: a plate's shadow on the ground by planar projection (stencil, polygon offset)",
    },
    BuiltinInfo {
        name: "shadows-map",
        description: "RS-S1: the same footprint by a cube shadow map of the point light",
    },
    BuiltinInfo {
        name: "spotlight-wall",
        description: "RS-S3: a spotlight pool on a two-triangle wall (try --phong-mode gouraud)",
    },
    BuiltinInfo {
        name: "torus-textured",
        description: "RS-10: a torus with a blue-and-white checker texture (mipmapped, sRGB)",
    },
    BuiltinInfo {
        name: "torus-bump",
        description: "RS-11: a white torus bump-mapped by a bumpy height map",
    },
    BuiltinInfo {
        name: "mirror-sphere",
        description: "RS-12: a mirror sphere reflecting a blue room's environment map",
    },
    BuiltinInfo {
        name: "nurbs-sphere",
        description:
            "an exact NURBS sphere (rational quadratic arcs), tessellated with exact normals",
    },
    BuiltinInfo {
        name: "nurbs-torus",
        description: "an exact NURBS torus: a circle revolved by the four-arc NURBS circle",
    },
    BuiltinInfo {
        name: "goblet",
        description:
            "a surface of revolution: a cubic B-spline profile (foot, stem, bowl) revolved",
    },
    BuiltinInfo {
        name: "cube-grid",
        description: "benchmark: 10,000 cubes, one draw each, under one shadow-casting light",
    },
];

fn phong_material(ambient: Vec3, diffuse: Vec3, specular: Vec3, shininess: f32) -> Material {
    Material {
        phong: PhongParams {
            ambient,
            diffuse,
            specular,
            emissive: Vec3::ZERO,
            shininess,
            schlick: false,
        },
        double_sided: true,
        ..Material::default()
    }
}

fn object(primitive: Primitive, world: Mat4, material: usize) -> Object {
    Object {
        primitive,
        world,
        material,
        casts_shadows: true,
        planar_receiver: None,
        deforming: None,
    }
}

fn white(kind: LightKind) -> LightDesc {
    LightDesc::new(kind, Vec3::ONE)
}

fn phong_settings(mode: PhongMode) -> LightingSettings {
    LightingSettings {
        model: ShadingModel::Phong,
        mode,
        global_ambient: Vec3::splat(0.2),
        ..LightingSettings::default()
    }
}

fn teapot(
    name: &str,
    mode: PhongMode,
    specular: bool,
    unlit: bool,
    wireframe: bool,
) -> RenderScene {
    let prim = procedural::teapot(8);
    // Centre the teapot on the origin.
    let centre = prim.bounds.center();
    let rho = Vec3::new(0.8, 0.35, 0.15);
    let mut material = phong_material(rho, rho, Vec3::splat(0.7), 30.0);
    let mut settings = phong_settings(mode);
    if unlit || wireframe {
        // (a) and (b): no lighting at all — the colour is emitted.
        material.phong.emissive = if wireframe { Vec3::ONE } else { rho };
        settings.enable = [true, false, false, false];
    } else if !specular {
        settings.enable = [true, true, true, false];
    }
    settings.wireframe = wireframe;
    settings.two_sided = true;
    RenderScene {
        name: name.into(),
        objects: vec![object(prim, Mat4::from_translation(-centre), 0)],
        materials: vec![material],
        textures: vec![],
        lights: vec![white(LightKind::Point {
            position: Vec3::new(-5.0, 6.0, 6.0),
        })],
        cameras: vec![],
        preset: Preset {
            settings,
            camera: Some(LookAt {
                eye: Vec3::new(0.0, 2.5, 9.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_deg: 40.0,
            }),
            size: Some((512, 512)),
        },
        environment: None,
        animation: None,
    }
}

fn cube(name: &str, centre_normals: bool) -> RenderScene {
    let prim = if centre_normals {
        procedural::cube_centre_normals(2.0)
    } else {
        procedural::cube_face_normals(2.0)
    };
    let rho = Vec3::new(0.8, 0.1, 0.1);
    let material = phong_material(rho, rho, Vec3::ZERO, 1.0);
    let l = Vec3::new(1.0, 2.0, 3.0).normalize();
    RenderScene {
        name: name.into(),
        objects: vec![object(prim, Mat4::IDENTITY, 0)],
        materials: vec![material],
        textures: vec![],
        lights: vec![white(LightKind::Directional { direction: -l })],
        cameras: vec![],
        preset: Preset {
            settings: phong_settings(PhongMode::Gouraud),
            camera: Some(LookAt {
                eye: Vec3::new(3.0, 2.5, 4.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_deg: 40.0,
            }),
            size: Some((512, 512)),
        },
        environment: None,
        animation: None,
    }
}

fn tori() -> RenderScene {
    let metals = [
        ("gold", Vec3::new(0.93, 0.88, 0.38), 2.6),
        ("silver", Vec3::new(0.97, 0.97, 0.96), 0.0),
        ("platinum", Vec3::new(0.63, 0.62, 0.57), -2.6),
    ];
    let mut objects = Vec::new();
    let mut materials = Vec::new();
    for (i, (_, f0, y)) in metals.iter().enumerate() {
        let mut m = Material::default();
        m.cook_torrance = CookTorranceParams {
            ambient: *f0 * 0.1,
            diffuse: *f0 * 0.1,
            emissive: Vec3::ZERO,
            m: 0.4,
            f0: *f0,
            ior: ashlight_scene::ior_from_f0(*f0),
            specular_scale: Vec3::ONE,
            fresnel: ashlight_scene::FresnelMode::Full,
        };
        materials.push(m);
        let world = Mat4::from_translation(Vec3::new(0.0, *y, 0.0))
            * Mat4::from_rotation_x(60f32.to_radians());
        objects.push(object(procedural::torus(1.0, 0.35, 96, 48), world, i));
    }
    let light = |x: f32, y: f32, z: f32| {
        LightDesc::new(
            LightKind::Point {
                position: Vec3::new(x, y, z),
            },
            Vec3::splat(0.35),
        )
    };
    RenderScene {
        name: "tori".into(),
        objects,
        materials,
        textures: vec![],
        lights: vec![
            light(-6.0, 6.0, 6.0),
            light(6.0, 6.0, 6.0),
            light(-6.0, -6.0, 6.0),
            light(6.0, -6.0, 6.0),
            light(0.0, 0.0, 10.0),
        ],
        cameras: vec![],
        preset: Preset {
            settings: LightingSettings {
                model: ShadingModel::CookTorrance,
                global_ambient: Vec3::splat(0.2),
                ..LightingSettings::default()
            },
            camera: Some(LookAt {
                eye: Vec3::new(0.0, 0.0, 10.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_deg: 55.0,
            }),
            size: Some((384, 512)),
        },
        environment: None,
        animation: None,
    }
}

fn shadows(name: &str, techniques: ShadowTechniques) -> RenderScene {
    let ground = phong_material(Vec3::splat(0.7), Vec3::splat(0.7), Vec3::ZERO, 1.0);
    let red = phong_material(
        Vec3::new(0.7, 0.1, 0.1),
        Vec3::new(0.7, 0.1, 0.1),
        Vec3::ZERO,
        1.0,
    );
    let mut floor = object(procedural::plane(20.0, 20.0, 1), Mat4::IDENTITY, 0);
    floor.casts_shadows = false;
    floor.planar_receiver = Some(Vec4::new(0.0, 1.0, 0.0, 0.0));
    let plate = object(
        procedural::plane(1.0, 1.0, 1),
        Mat4::from_translation(Vec3::new(1.0, 2.0, 0.0)),
        1,
    );
    let light = LightDesc {
        casts_shadows: true,
        ..white(LightKind::Point {
            position: Vec3::new(0.0, 4.0, 0.0),
        })
    };
    let mut settings = phong_settings(PhongMode::Phong);
    settings.shadows.techniques = techniques;
    // The footprint is drawn in the ground's ambient-only colour: fully opaque shadow over
    // what the light adds.
    settings.shadows.planar_opacity = 0.8;
    RenderScene {
        name: name.into(),
        objects: vec![floor, plate],
        materials: vec![ground, red],
        textures: vec![],
        lights: vec![light],
        cameras: vec![],
        preset: Preset {
            settings,
            camera: Some(LookAt {
                eye: Vec3::new(2.0, 6.0, 8.0),
                target: Vec3::new(2.0, 0.0, 0.0),
                up: Vec3::Y,
                fov_deg: 45.0,
            }),
            size: Some((512, 512)),
        },
        environment: None,
        animation: None,
    }
}

fn spotlight_wall() -> RenderScene {
    let wall = phong_material(Vec3::splat(0.8), Vec3::splat(0.8), Vec3::ZERO, 1.0);
    let quad = procedural::plane(10.0, 10.0, 1);
    // The plane lies in y = 0 facing +y: stand it up facing +z at z = −5.
    let world = Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0))
        * Mat4::from_rotation_x(90f32.to_radians());
    let spot = white(LightKind::Spot {
        position: Vec3::ZERO,
        axis: Vec3::NEG_Z,
        cutoff: 15f32.to_radians(),
        exponent: 10.0,
    });
    let mut settings = phong_settings(PhongMode::Phong);
    settings.global_ambient = Vec3::splat(0.1);
    RenderScene {
        name: "spotlight-wall".into(),
        objects: vec![object(quad, world, 0)],
        materials: vec![wall],
        textures: vec![],
        lights: vec![spot],
        cameras: vec![],
        preset: Preset {
            settings,
            camera: Some(LookAt {
                eye: Vec3::ZERO,
                target: Vec3::NEG_Z,
                up: Vec3::Y,
                fov_deg: 90.0,
            }),
            size: Some((512, 512)),
        },
        environment: None,
        animation: None,
    }
}

/// A 100 × 100 grid of small cubes, each its own object (one draw per pass), for measuring
/// the CPU cost of recording many draws (`ashlight bench --builtin cube-grid`).
fn cube_grid() -> RenderScene {
    const SIDE: usize = 100;
    let colours = [
        Vec3::new(0.8, 0.3, 0.2),
        Vec3::new(0.2, 0.5, 0.8),
        Vec3::new(0.3, 0.7, 0.3),
    ];
    let materials = colours
        .iter()
        .map(|c| phong_material(*c * 0.2, *c, Vec3::splat(0.3), 20.0))
        .collect();
    let cube = procedural::cube_face_normals(0.7);
    let half = (SIDE as f32 - 1.0) / 2.0;
    let objects = (0..SIDE * SIDE)
        .map(|i| {
            let (x, z) = ((i % SIDE) as f32 - half, (i / SIDE) as f32 - half);
            let world = Mat4::from_translation(Vec3::new(x, 0.0, z));
            object(cube.clone(), world, i % colours.len())
        })
        .collect();
    let mut key = white(LightKind::Directional {
        direction: Vec3::new(-0.4, -1.0, -0.3).normalize(),
    });
    key.casts_shadows = true;
    RenderScene {
        name: "cube-grid".into(),
        objects,
        materials,
        textures: vec![],
        lights: vec![key],
        cameras: vec![],
        preset: Preset {
            settings: phong_settings(PhongMode::Phong),
            camera: Some(LookAt {
                eye: Vec3::new(0.0, 90.0, 90.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_deg: 50.0,
            }),
            size: Some((512, 512)),
        },
        environment: None,
        animation: None,
    }
}

/// The built-in scene called `name`.
pub fn load(name: &str) -> Result<RenderScene> {
    let scene = match name {
        "teapot-wireframe" => teapot(name, PhongMode::Phong, false, false, true),
        "teapot-unlit" => teapot(name, PhongMode::Phong, false, true, false),
        "teapot-flat" => teapot(name, PhongMode::Flat, false, false, false),
        "teapot-gouraud" => teapot(name, PhongMode::Gouraud, false, false, false),
        "teapot-flat-specular" => teapot(name, PhongMode::Flat, true, false, false),
        "teapot-gouraud-specular" => teapot(name, PhongMode::Gouraud, true, false, false),
        "cube-face-normals" => cube(name, false),
        "cube-centre-normals" => cube(name, true),
        "tori" => tori(),
        "shadows-planar" => shadows(
            name,
            ShadowTechniques {
                maps: false,
                planar: true,
            },
        ),
        "shadows-map" => shadows(
            name,
            ShadowTechniques {
                maps: true,
                planar: false,
            },
        ),
        "spotlight-wall" => spotlight_wall(),
        "torus-textured" => textured::torus_textured(),
        "torus-bump" => textured::torus_bump(),
        "mirror-sphere" => textured::mirror_sphere(),
        "cube-grid" => cube_grid(),
        "nurbs-sphere" => curved::nurbs_sphere(),
        "nurbs-torus" => curved::nurbs_torus(),
        "goblet" => curved::goblet(),
        _ => {
            return Err(Error::UnknownBuiltin {
                name: name.into(),
                available: BUILTINS
                    .iter()
                    .map(|b| b.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
        }
    };
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_builtin_loads_and_has_geometry_lights_and_a_camera() {
        for b in BUILTINS {
            let s = load(b.name).unwrap();
            assert!(!s.objects.is_empty() && !s.lights.is_empty(), "{}", b.name);
            assert!(s.preset.camera.is_some(), "{}", b.name);
            assert!(s.objects.iter().all(|o| o.material < s.materials.len()));
        }
        assert!(load(DEFAULT).is_ok());
        assert!(matches!(load("nope"), Err(Error::UnknownBuiltin { .. })));
    }
}
