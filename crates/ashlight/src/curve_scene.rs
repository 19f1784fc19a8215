//! A curves-and-surfaces scene file (`.toml`, docs/curves.md §6) as a [`RenderScene`]: its
//! surfaces tessellated with exact normals (double-sided: a file's surface has no known
//! outside), its curves drawn as one-pixel line strips in their material's colour, under the
//! default light rig.

use crate::render_scene::{Object, Preset, RenderScene};
use ashlight_passes::{LightingSettings, ShadingModel};
use ashlight_scene::curves::{tessellate, CurveScene, Outward};
use ashlight_scene::{Aabb, Material, PhongParams, Primitive, Topology};
use glam::{Mat4, Vec3};

/// The scene of `file` named `name`.
pub fn from_curves(file: &CurveScene, name: &str) -> RenderScene {
    let materials = file
        .materials
        .iter()
        .map(|m| Material {
            name: Some(m.name.clone()),
            base_color_factor: m.color.extend(1.0),
            metallic_factor: 0.0,
            phong: PhongParams {
                ambient: m.color * 0.2,
                diffuse: m.color,
                specular: Vec3::splat(0.4),
                emissive: Vec3::ZERO,
                shininess: m.shininess,
                schlick: false,
            },
            double_sided: true,
            ..Material::default()
        })
        .collect();
    let object = |primitive: Primitive, material: usize, casts_shadows: bool| Object {
        primitive,
        world: Mat4::IDENTITY,
        material,
        casts_shadows,
        planar_receiver: None,
        deforming: None,
    };
    let mut objects: Vec<Object> = file
        .surfaces
        .iter()
        .map(|s| {
            object(
                tessellate(&s.surface, s.cells, Outward::UCrossV),
                s.material,
                true,
            )
        })
        .collect();
    for c in &file.curves {
        let (u0, u1) = c.curve.domain();
        let positions: Vec<Vec3> = (0..=c.segments)
            .map(|i| {
                c.curve
                    .point(u0 + (u1 - u0) * f64::from(i) / f64::from(c.segments))
                    .as_vec3()
            })
            .collect();
        let line = Primitive {
            bounds: Aabb::from_points(&positions),
            positions,
            topology: Topology::LineStrip,
            ..Primitive::default()
        };
        objects.push(object(line, c.material, false));
    }
    RenderScene {
        name: name.to_owned(),
        objects,
        materials,
        textures: Vec::new(),
        lights: Vec::new(),
        cameras: Vec::new(),
        preset: Preset {
            settings: LightingSettings {
                model: ShadingModel::Phong,
                global_ambient: Vec3::splat(0.1),
                ..LightingSettings::default()
            },
            camera: None,
            size: None,
        },
        environment: None,
        animation: None,
    }
}
