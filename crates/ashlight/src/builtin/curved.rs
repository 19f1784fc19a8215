//! The built-in scenes of exact curved surfaces (docs/curves.md): a NURBS sphere, a NURBS
//! torus and a goblet revolved from a B-spline profile, tessellated from their rational
//! surfaces with exact normals and drawn with Phong shading on a floor.

use super::{object, phong_material, phong_settings, white};
use crate::render_scene::{LookAt, Preset, RenderScene};
use ashlight_passes::{LightDesc, LightKind, PhongMode};
use ashlight_scene::curves::{self, tessellate, NurbsSurface, Outward};
use ashlight_scene::procedural;
use glam::{Mat4, Vec3};

/// `surface` (resting on y = 0 once lifted by `lift`) in `colour` on a grey floor under a
/// key light, seen from `eye`.
fn on_a_floor(
    name: &str,
    surface: &NurbsSurface,
    (cells, lift): ((u32, u32), f32),
    (colour, eye): (Vec3, Vec3),
) -> RenderScene {
    let mesh = tessellate(surface, cells, Outward::UCrossV);
    let shiny = phong_material(colour * 0.2, colour, Vec3::splat(0.5), 40.0);
    let floor = phong_material(Vec3::splat(0.15), Vec3::splat(0.6), Vec3::ZERO, 1.0);
    let key = LightDesc {
        casts_shadows: true,
        ..white(LightKind::Point {
            position: Vec3::new(3.0, 5.0, 4.0),
        })
    };
    let fill = LightDesc::new(
        LightKind::Directional {
            direction: Vec3::new(-0.5, -0.4, -0.8).normalize(),
        },
        Vec3::splat(0.3),
    );
    RenderScene {
        name: name.into(),
        objects: vec![
            object(mesh, Mat4::from_translation(Vec3::new(0.0, lift, 0.0)), 0),
            object(procedural::plane(8.0, 8.0, 1), Mat4::IDENTITY, 1),
        ],
        materials: vec![shiny, floor],
        textures: vec![],
        lights: vec![key, fill],
        cameras: vec![],
        preset: Preset {
            settings: phong_settings(PhongMode::Phong),
            camera: Some(LookAt {
                eye,
                target: Vec3::new(0.0, 0.9, 0.0),
                up: Vec3::Y,
                fov_deg: 40.0,
            }),
            size: Some((512, 512)),
        },
        environment: None,
        animation: None,
    }
}

/// An exact NURBS sphere of radius 1.
pub(super) fn nurbs_sphere() -> RenderScene {
    let colour = Vec3::new(0.2, 0.45, 0.85);
    on_a_floor(
        "nurbs-sphere",
        &curves::nurbs_sphere(1.0),
        ((32, 64), 1.0),
        (colour, Vec3::new(2.5, 2.5, 4.0)),
    )
}

/// An exact NURBS torus (tube 0.35 at 1 from its axis), standing on its side.
pub(super) fn nurbs_torus() -> RenderScene {
    let colour = Vec3::new(0.85, 0.55, 0.2);
    let mut scene = on_a_floor(
        "nurbs-torus",
        &curves::nurbs_torus(1.0, 0.35),
        ((48, 96), 1.35),
        (colour, Vec3::new(2.5, 2.5, 4.0)),
    );
    scene.objects[0].world = Mat4::from_translation(Vec3::new(0.0, 1.35, 0.0))
        * Mat4::from_rotation_x(70f32.to_radians());
    scene
}

/// A goblet revolved from a cubic B-spline profile (foot, stem, bowl).
pub(super) fn goblet() -> RenderScene {
    let colour = Vec3::new(0.75, 0.2, 0.3);
    let mut scene = on_a_floor(
        "goblet",
        &curves::goblet(),
        ((96, 64), 0.0),
        (colour, Vec3::new(2.2, 2.8, 3.5)),
    );
    // Its inside shows over the rim.
    scene.materials[0].double_sided = true;
    scene
}
