//! [`RenderScene`]: what one render draws — objects with materials, the course's lights,
//! cameras, and a preset of lighting settings — made from a glTF scene or a built-in one.

use ashlight_passes::{
    Deformable, LightDesc, LightKind, LightingSettings, ObjectPose, ShadingModel,
};
use ashlight_scene::{
    Aabb, LightKind as GltfLightKind, Material, Primitive, Projection, Scene, Texture,
};
use glam::{Mat4, Vec3, Vec4};

/// One drawable object.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Its triangles (local space).
    pub primitive: Primitive,
    /// Local → world.
    pub world: Mat4,
    /// Index into [`RenderScene::materials`].
    pub material: usize,
    /// Casts shadows.
    pub casts_shadows: bool,
    /// Receives planar projected shadows on this world plane `(a, b, c, d)`.
    pub planar_receiver: Option<Vec4>,
    /// Its vertices move (skinned, morphed) on the GPU: `primitive` is then its rest pose.
    pub deforming: Option<Deforming>,
}

/// How an object's vertices move, and where they are in this scene
/// (docs/animation.md §6–§7).
#[derive(Clone, Debug, PartialEq)]
pub struct Deforming {
    /// What stays from frame to frame: its joint count and the bounds of all its poses
    /// (scenes that differ only in their poses share one upload).
    pub deformable: Deformable,
    /// This scene's pose: joint matrices and morph weights.
    pub pose: ObjectPose,
}

/// Where a glTF scene's nodes are and what its materials, lights and cameras are at one
/// moment (one of each per the scene's own, in the same order).
#[derive(Clone, Copy, Debug)]
pub struct Placement<'a> {
    /// Every node's world transform.
    pub worlds: &'a [Mat4],
    /// The materials.
    pub materials: &'a [Material],
    /// The `KHR_lights_punctual` lights.
    pub lights: &'a [ashlight_scene::Light],
    /// The cameras.
    pub cameras: &'a [ashlight_scene::Camera],
}

/// A camera placed in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneCamera {
    /// Camera → world (the camera looks down its −Z, +Y up).
    pub world: Mat4,
    /// Its projection.
    pub projection: Projection,
}

/// A preset camera by eye and target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookAt {
    /// Eye.
    pub eye: Vec3,
    /// Target.
    pub target: Vec3,
    /// Up.
    pub up: Vec3,
    /// Vertical field of view (degrees).
    pub fov_deg: f32,
}

/// How a scene renders when options do not say otherwise.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    /// Lighting settings.
    pub settings: LightingSettings,
    /// A camera, when the scene defines one outside its own cameras.
    pub camera: Option<LookAt>,
    /// The output size the scene was designed for.
    pub size: Option<(u32, u32)>,
}

/// A scene ready to render.
#[derive(Clone, Debug)]
pub struct RenderScene {
    /// A name for messages and `{model}` templates.
    pub name: String,
    /// The objects.
    pub objects: Vec<Object>,
    /// The materials.
    pub materials: Vec<Material>,
    /// The textures the materials refer to (by index).
    pub textures: Vec<Texture>,
    /// Lights (empty: the default light rig is used).
    pub lights: Vec<LightDesc>,
    /// Cameras defined by the scene file.
    pub cameras: Vec<SceneCamera>,
    /// Defaults.
    pub preset: Preset,
    /// An environment the scene brings itself (used when no `--hdri` is given).
    pub environment: Option<std::sync::Arc<ashlight_passes::textures::EquirectImage>>,
    /// The animation that poses this scene at [`crate::RenderOptions::time`]
    /// ([`crate::AnimatedScene::playing`]); `None`: it stays as it is.
    pub animation: Option<SceneAnimation>,
}

/// An animation of the glTF scene a [`RenderScene`] was made from: a render with
/// [`crate::RenderOptions::time`] set draws the scene at that moment of it.
#[derive(Clone, Debug)]
pub struct SceneAnimation {
    /// The scene with its animations.
    pub source: std::sync::Arc<crate::AnimatedScene>,
    /// Which animation plays (`None`: none; times pose the skins' rest).
    pub animation: Option<usize>,
}

/// The plane `(a, b, c, d)` a primitive lies in after `world`, if it is flat.
fn plane_of(primitive: &Primitive, world: &Mat4) -> Option<Vec4> {
    let points: Vec<Vec3> = primitive
        .positions
        .iter()
        .map(|p| world.transform_point3(*p))
        .collect();
    let tri = primitive.triangles().into_iter().find_map(|[a, b, c]| {
        let (a, b, c) = (
            points.get(a as usize)?,
            points.get(b as usize)?,
            points.get(c as usize)?,
        );
        let n = (*b - *a).cross(*c - *a);
        (n.length() > 1e-8).then(|| (n.normalize(), *a))
    })?;
    let (n, p0) = tri;
    let size = Aabb::from_points(points.iter()).size().length().max(1e-6);
    points
        .iter()
        .all(|p| (p - p0).dot(n).abs() <= 1e-4 * size)
        .then(|| n.extend(-n.dot(p0)))
}

impl RenderScene {
    /// World bounds of all objects (of every pose, for deforming ones).
    pub fn bounds(&self) -> Aabb {
        self.objects.iter().fold(Aabb::EMPTY, |b, o| {
            let local = o
                .deforming
                .as_ref()
                .map_or(o.primitive.bounds, |d| d.deformable.extent);
            b.union(local.transformed(&o.world))
        })
    }

    /// Converts an imported glTF scene: every primitive becomes an object (flat triangle
    /// ones also receive planar shadows; lines and points, drawn one pixel wide, cast no
    /// shadows), `KHR_lights_punctual` lights are mapped to the
    /// course's light model (docs/equations.md S3.8: colour × intensity as diffuse and specular,
    /// inverse-square attenuation, the spot cone's outer angle as the cut-off), and the
    /// preset is the glTF BRDF with shadow maps.
    pub fn from_gltf(scene: &Scene, name: &str) -> Self {
        let worlds: Vec<Mat4> = scene.nodes.iter().map(|n| n.world).collect();
        let placement = Placement {
            worlds: &worlds,
            materials: &scene.materials,
            lights: &scene.lights,
            cameras: &scene.cameras,
        };
        Self::from_gltf_placed(scene, name, &placement)
    }

    /// [`RenderScene::from_gltf`] with the nodes, materials, lights and cameras where and as
    /// `placement` has them (a moment of an animation) instead of the file's own.
    pub fn from_gltf_placed(scene: &Scene, name: &str, placement: &Placement<'_>) -> Self {
        let worlds = placement.worlds;
        let world_of = |node: usize, own: Mat4| worlds.get(node).copied().unwrap_or(own);
        let light_of = |node: usize, own| {
            scene.nodes[node]
                .light
                .and_then(|l| placement.lights.get(l))
                .unwrap_or(own)
        };
        let camera_of = |node: usize, own| {
            scene.nodes[node]
                .camera
                .and_then(|c| placement.cameras.get(c))
                .unwrap_or(own)
        };
        let mut materials = placement.materials.to_vec();
        let default_material = materials.len();
        materials.push(scene.default_material.clone());
        let objects = scene
            .draws()
            .map(|d| (d, world_of(d.node, d.world)))
            .map(|(d, world)| Object {
                planar_receiver: plane_of(d.primitive, &world),
                primitive: d.primitive.clone(),
                world,
                material: d.primitive.material.unwrap_or(default_material),
                casts_shadows: d.primitive.topology.is_triangles(),
                deforming: None,
            })
            .collect();
        let lights: Vec<LightDesc> = scene
            .light_instances()
            .map(|(node, world, light)| (world_of(node, world), light_of(node, light)))
            .map(|(world, light)| {
                let colour = light.color * light.intensity;
                let position = world.transform_point3(Vec3::ZERO);
                let axis = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
                let kind = match light.kind {
                    GltfLightKind::Directional => LightKind::Directional { direction: axis },
                    GltfLightKind::Point => LightKind::Point { position },
                    GltfLightKind::Spot {
                        outer_cone_angle, ..
                    } => LightKind::Spot {
                        position,
                        axis,
                        cutoff: outer_cone_angle,
                        exponent: 0.0,
                    },
                };
                LightDesc {
                    attenuation: (!matches!(kind, LightKind::Directional { .. }))
                        .then_some(Vec3::new(0.0, 0.0, 1.0)),
                    casts_shadows: true,
                    ..LightDesc::new(kind, colour)
                }
            })
            .collect();
        let cameras = scene
            .camera_instances()
            .map(|(node, world, c)| (node, world, camera_of(node, c)))
            .map(|(node, world, c)| SceneCamera {
                world: world_of(node, world),
                projection: c.projection,
            })
            .collect();
        let global_ambient = gltf_ambient(&lights);
        Self {
            name: name.to_owned(),
            objects,
            materials,
            textures: scene.textures.clone(),
            lights,
            cameras,
            preset: Preset {
                settings: LightingSettings {
                    model: ShadingModel::Gltf,
                    global_ambient,
                    ..LightingSettings::default()
                },
                camera: None,
                size: None,
            },
            environment: None,
            animation: None,
        }
    }
}

/// The global ambient of a glTF scene: glTF defines no ambient light, so a file that
/// brings its own lights gets none (`RenderOptions::ambient` adds one); a file without
/// lights is lit by [`default_light_rig`], whose fill includes a faint ambient of 0.03.
fn gltf_ambient(lights: &[LightDesc]) -> Vec3 {
    if lights.is_empty() {
        Vec3::splat(0.03)
    } else {
        Vec3::ZERO
    }
}

/// The default light rig for scenes without lights (documented in `--help`): a white key
/// light from the upper left front that casts shadows, a dimmer fill light from the right,
/// and the preset's global ambient.
pub fn default_light_rig(bounds: &Aabb) -> Vec<LightDesc> {
    let _ = bounds;
    let key = LightDesc {
        casts_shadows: true,
        ..LightDesc::new(
            LightKind::Directional {
                direction: Vec3::new(0.4, -1.0, -0.6).normalize(),
            },
            Vec3::splat(2.5),
        )
    };
    let fill = LightDesc::new(
        LightKind::Directional {
            direction: Vec3::new(-0.6, -0.3, -0.5).normalize(),
        },
        Vec3::splat(0.6),
    );
    vec![key, fill]
}

#[cfg(test)]
mod tests {
    use super::*;
    use ashlight_scene::procedural;

    #[test]
    fn flat_primitives_are_planar_receivers_and_curved_ones_are_not() {
        let plane = procedural::plane(4.0, 4.0, 2);
        let p = plane_of(&plane, &Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0))).unwrap();
        assert!(
            (p - Vec4::new(0.0, 1.0, 0.0, 1.0)).abs().max_element() < 1e-5,
            "{p}"
        );
        assert!(plane_of(&procedural::sphere(1.0, 8, 4), &Mat4::IDENTITY).is_none());
    }

    #[test]
    fn a_gltf_file_with_lights_gets_no_ambient_and_one_without_gets_the_rigs() {
        let corpus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/corpus");
        let lit = Scene::load(corpus.join("valid_features.gltf"), &Default::default()).unwrap();
        assert!(!lit.lights.is_empty());
        let scene = RenderScene::from_gltf(&lit, "lit");
        assert_eq!(scene.preset.settings.global_ambient, Vec3::ZERO);
        let mut unlit = lit.clone();
        unlit.lights.clear();
        let scene = RenderScene::from_gltf(&unlit, "unlit");
        assert!(scene.lights.is_empty());
        assert_eq!(scene.preset.settings.global_ambient, Vec3::splat(0.03));
    }
}
