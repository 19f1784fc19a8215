//! A curves-and-surfaces scene file (`.toml`, docs/curves.md §6) as a [`RenderScene`]: its
//! surfaces tessellated with exact normals (double-sided: a file's surface has no known
//! outside), its curves drawn as one-pixel line strips in their material's colour, under the
//! default light rig — with the control nets overlaid when asked (the course's figures): the
//! control polygons as grey lines, the control points as points.

use crate::render_scene::{Object, Preset, RenderScene};
use ashlight_passes::{LightingSettings, ShadingModel};
use ashlight_scene::curves::{tessellate, CurveScene, Outward};
use ashlight_scene::{Aabb, Material, PhongParams, Primitive, Topology};
use glam::{Mat4, Vec3, Vec4};

/// The scene of `file` named `name`, with its control nets when `show_control_net`.
pub fn from_curves(file: &CurveScene, name: &str, show_control_net: bool) -> RenderScene {
    let mut materials: Vec<Material> = file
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
    if show_control_net {
        materials.push(Material {
            name: Some("control net".into()),
            base_color_factor: Vec4::new(0.55, 0.55, 0.55, 1.0),
            ..Material::default()
        });
        let net = materials.len() - 1;
        for polyline in control_polylines(file) {
            let [line, points] =
                [Topology::LineStrip, Topology::Points].map(|topology| Primitive {
                    positions: polyline.clone(),
                    topology,
                    bounds: Aabb::from_points(&polyline),
                    ..Primitive::default()
                });
            objects.push(object(line, net, false));
            objects.push(object(points, net, false));
        }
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

/// The control polygons of `file`: each curve's, and each surface net's rows and columns.
fn control_polylines(file: &CurveScene) -> Vec<Vec<Vec3>> {
    let mut out: Vec<Vec<Vec3>> = file
        .curves
        .iter()
        .map(|c| {
            c.curve
                .points()
                .iter()
                .map(|p| (p.truncate() / p.w).as_vec3())
                .collect()
        })
        .collect();
    for s in &file.surfaces {
        let (rows, columns, net) = s.surface.control_net();
        let at = |i: usize, j: usize| net[i * columns + j].as_vec3();
        out.extend((0..rows).map(|i| (0..columns).map(|j| at(i, j)).collect()));
        out.extend((0..columns).map(|j| (0..rows).map(|i| at(i, j)).collect()));
    }
    out
}
