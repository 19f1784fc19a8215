//! The built-in scenes: the course's figures (docs/scenes.md) with the set-ups
//! proposed there — the six teapots (RS-06), the two cubes (RS-07), the Cook-Torrance
//! metallic tori (RS-08), the planar and mapped shadow footprint (RS-S1) and the spotlight on
//! a wall (RS-S3).

use crate::render_scene::{LookAt, Object, Preset, RenderScene};
use crate::{Error, Result};
use ashlight_graph::passes::{
    LightDesc, LightKind, LightingSettings, PhongMode, ShadingModel, ShadowTechniques,
};
use ashlight_graph::textures::EquirectImage;
use ashlight_scene::{
    procedural, ColorSpace, CookTorranceParams, ImageData, Material, PhongParams, Primitive,
    Sampler, Texture, TextureRef,
};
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
    }
}

/// An sRGB checkerboard texture of `cols`×`rows` squares, `texels` per square.
fn checker(cols: u32, rows: u32, texels: u32) -> Texture {
    let (w, h) = (cols * texels, rows * texels);
    let pixels = (0..w * h)
        .flat_map(|i| {
            let (x, y) = (i % w / texels, i / w / texels);
            if (x + y) % 2 == 0 {
                [230u8, 230, 230, 255]
            } else {
                [40, 60, 150, 255]
            }
        })
        .collect();
    Texture {
        name: Some("checker".into()),
        image_index: 0,
        image: std::sync::Arc::new(ImageData {
            name: None,
            width: w,
            height: h,
            pixels,
        }),
        sampler: Sampler::default(),
        color_space: ColorSpace::Srgb,
    }
}

fn torus_textured() -> RenderScene {
    let mut material = phong_material(Vec3::ONE, Vec3::ONE, Vec3::splat(0.3), 30.0);
    material.base_color_texture = Some(TextureRef {
        texture: 0,
        tex_coord: 0,
        transform: None,
    });
    let world =
        Mat4::from_rotation_y(30f32.to_radians()) * Mat4::from_rotation_x(20f32.to_radians());
    let mut settings = phong_settings(PhongMode::Phong);
    settings.global_ambient = Vec3::splat(0.2);
    RenderScene {
        name: "torus-textured".into(),
        objects: vec![object(procedural::torus(1.0, 0.35, 96, 48), world, 0)],
        materials: vec![material],
        textures: vec![checker(24, 8, 16)],
        lights: vec![LightDesc::new(
            LightKind::Directional {
                direction: Vec3::new(-0.5, -1.0, -0.8).normalize(),
            },
            Vec3::splat(0.8),
        )],
        cameras: vec![],
        preset: Preset {
            settings,
            camera: Some(LookAt {
                eye: Vec3::new(0.0, 0.8, 3.5),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_deg: 40.0,
            }),
            size: Some((512, 512)),
        },
        environment: None,
    }
}

fn torus_bump() -> RenderScene {
    // d(s, t) = A·sin(2π·16 s)·sin(2π·8 t) (RS-11), stored as a linear height texture.
    let (w, h) = (512u32, 128u32);
    let amplitude = 0.01f32;
    let pixels = (0..w * h)
        .flat_map(|i| {
            let (s, t) = ((i % w) as f32 / w as f32, (i / w) as f32 / h as f32);
            let d =
                (std::f32::consts::TAU * 16.0 * s).sin() * (std::f32::consts::TAU * 8.0 * t).sin();
            let v = ((d * 0.5 + 0.5) * 255.0).round() as u8;
            [v, v, v, 255]
        })
        .collect();
    let height = Texture {
        name: Some("bumps".into()),
        image_index: 0,
        image: std::sync::Arc::new(ImageData {
            name: None,
            width: w,
            height: h,
            pixels,
        }),
        sampler: Sampler::default(),
        color_space: ColorSpace::Linear,
    };
    let mut material = phong_material(
        Vec3::new(0.75, 0.75, 0.8),
        Vec3::new(0.75, 0.75, 0.8),
        Vec3::splat(0.6),
        40.0,
    );
    material.height_texture = Some(TextureRef {
        texture: 0,
        tex_coord: 0,
        transform: None,
    });
    // Texel values 0..1 span −A..A.
    material.height_scale = 2.0 * amplitude;
    let light = |x: f32, y: f32| {
        LightDesc::new(
            LightKind::Point {
                position: Vec3::new(x, y, 3.0),
            },
            Vec3::splat(0.45),
        )
    };
    let mut settings = phong_settings(PhongMode::Phong);
    settings.global_ambient = Vec3::splat(0.08);
    RenderScene {
        name: "torus-bump".into(),
        objects: vec![object(
            procedural::torus(1.0, 0.25, 128, 64),
            Mat4::from_rotation_x(50f32.to_radians()),
            0,
        )],
        materials: vec![material],
        textures: vec![height],
        lights: vec![
            light(-3.0, 3.0),
            light(3.0, 3.0),
            light(-3.0, -1.0),
            light(3.0, -1.0),
        ],
        cameras: vec![],
        preset: Preset {
            settings,
            camera: Some(LookAt {
                eye: Vec3::new(0.0, 0.0, 3.2),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_deg: 45.0,
            }),
            size: Some((512, 512)),
        },
        environment: None,
    }
}

/// RS-12's blue room as an equirectangular environment: blue walls, and yellow bands
/// around the six face centres (a wide one on the front wall, −z) so reflections can be
/// told apart.
/// Whether direction `d` hits a yellow marker of the blue room: a square at the centre of every
/// wall, except the front wall (−Z), which carries a ring so the orientation is unmistakable.
fn room_marker(d: Vec3) -> bool {
    let a = d.abs();
    let m = a.max_element();
    // Project onto the wall the direction hits: `(s, t)` in [−1, 1]² on that face.
    let (s, t) = if m == a.x {
        (d.z / m, d.y / m)
    } else if m == a.y {
        (d.x / m, d.z / m)
    } else {
        (d.x / m, d.y / m)
    };
    if m == a.z && d.z < 0.0 {
        let r = (s * s + t * t).sqrt();
        (0.28..0.33).contains(&r)
    } else {
        s.abs() < 0.25 && t.abs() < 0.25
    }
}

/// A procedural stand-in for RS-12's blue room as a 1024×512 equirectangular image: blue walls
/// `(0, 0, 0.8)` with yellow markers (see [`room_marker`]).
fn blue_room() -> EquirectImage {
    let (w, h) = (1024u32, 512u32);
    let mut rgba = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let u = (x as f32 + 0.5) / w as f32;
            let v = (y as f32 + 0.5) / h as f32;
            // Inverse of docs/textures.md's u = atan2(x, −z)/2π + ½, v = acos(y)/π.
            let (phi, theta) = ((u - 0.5) * std::f32::consts::TAU, v * std::f32::consts::PI);
            let d = Vec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                -theta.sin() * phi.cos(),
            );
            let c = if room_marker(d) {
                [1.0, 1.0, 0.0]
            } else {
                [0.0, 0.0, 0.8]
            };
            rgba.extend_from_slice(&[c[0], c[1], c[2], 1.0]);
        }
    }
    EquirectImage::from_rgba_f32(w, h, rgba, "blue room")
        .expect("the generated room is well formed")
}

fn mirror_sphere() -> RenderScene {
    let mut material = phong_material(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0);
    material.mirror = Vec3::ONE;
    RenderScene {
        name: "mirror-sphere".into(),
        objects: vec![object(procedural::sphere(1.0, 128, 64), Mat4::IDENTITY, 0)],
        materials: vec![material],
        textures: vec![],
        lights: vec![LightDesc::new(
            LightKind::Directional {
                direction: Vec3::NEG_Z,
            },
            Vec3::ZERO,
        )],
        cameras: vec![],
        preset: Preset {
            settings: phong_settings(PhongMode::Phong),
            camera: Some(LookAt {
                eye: Vec3::new(0.0, 0.0, 4.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_deg: 40.0,
            }),
            size: Some((512, 512)),
        },
        environment: Some(std::sync::Arc::new(blue_room())),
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
        "torus-textured" => torus_textured(),
        "torus-bump" => torus_bump(),
        "mirror-sphere" => mirror_sphere(),
        "cube-grid" => cube_grid(),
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
