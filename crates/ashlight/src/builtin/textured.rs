//! The built-in scenes with textures: the checker-textured and the bump-mapped tori
//! (docs/scenes.md RS-10, RS-11) and the mirror sphere in a blue room (RS-12).

use super::{object, phong_material, phong_settings};
use crate::render_scene::{LookAt, Preset, RenderScene};
use ashlight_passes::textures::EquirectImage;
use ashlight_passes::{LightDesc, LightKind, PhongMode};
use ashlight_scene::{procedural, ColorSpace, Texture, TextureRef};
use glam::{Mat4, Vec3};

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
    Texture::from_rgba8("checker", (w, h), pixels, ColorSpace::Srgb)
}

pub(super) fn torus_textured() -> RenderScene {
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
        animation: None,
    }
}

pub(super) fn torus_bump() -> RenderScene {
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
    let height = Texture::from_rgba8("bumps", (w, h), pixels, ColorSpace::Linear);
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
        animation: None,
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

pub(super) fn mirror_sphere() -> RenderScene {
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
        animation: None,
    }
}
