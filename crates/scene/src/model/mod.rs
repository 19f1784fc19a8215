//! The scene model: plain CPU data, no Vulkan types.

mod animation;
mod camera_light;
mod material;
mod mesh;
mod morph;
mod texture;

pub use animation::{
    AnimatedProperty, Animation, AnimationSampler, CameraProperty, Channel, Interpolation,
    LightProperty, MaterialProperty, PointerChannel, PointerTarget, Skin, Trs,
};
pub use camera_light::{Camera, Light, LightKind, Projection};
pub use material::{
    f0_from_ior, ior_from_f0, AlphaMode, CookTorranceParams, FresnelMode, Material, PhongParams,
    TextureRef, TextureTransform,
};
pub use mesh::{Aabb, IndexType, Indices, Mesh, Primitive, Topology};
pub use morph::{MorphTarget, MorphTargets, NormalSource};
pub use texture::{ColorSpace, Filter, ImageData, MipmapFilter, Sampler, Texture, Wrap};

use glam::Mat4;

/// A node of the scene hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// The name in the file, if any.
    pub name: Option<String>,
    /// The parent node, `None` for roots.
    pub parent: Option<usize>,
    /// Child node indices.
    pub children: Vec<usize>,
    /// Transform relative to the parent (from TRS or `matrix`).
    pub local: Mat4,
    /// The translation, rotation and scale `local` was made from; `None` for a node given
    /// by `matrix` (which animations cannot target).
    pub trs: Option<Trs>,
    /// Transform to world space: the product of the local transforms from the root down.
    pub world: Mat4,
    /// The mesh drawn at this node.
    pub mesh: Option<usize>,
    /// The camera at this node.
    pub camera: Option<usize>,
    /// The `KHR_lights_punctual` light at this node.
    pub light: Option<usize>,
    /// The skin deforming this node's mesh.
    pub skin: Option<usize>,
}

/// One mesh primitive to draw, with its placement.
#[derive(Clone, Copy, Debug)]
pub struct Draw<'a> {
    /// The node that instances the mesh.
    pub node: usize,
    /// The node's world transform.
    pub world: Mat4,
    /// Index into [`Scene::meshes`].
    pub mesh: usize,
    /// The primitive's index within the mesh.
    pub primitive_index: usize,
    /// The primitive.
    pub primitive: &'a Primitive,
    /// The material (the default material when the primitive names none).
    pub material: &'a Material,
    /// The primitive's bounds transformed to world space.
    pub world_bounds: Aabb,
}

/// A whole imported (or procedural) scene.
///
/// Indices between the collections (node → mesh, primitive → material, material → texture,
/// skin → node, ...) are the glTF indices and are always in range.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// Every node of the file (also those not in the chosen scene).
    pub nodes: Vec<Node>,
    /// The root nodes of the chosen scene (all parentless nodes when the file has no scene).
    pub roots: Vec<usize>,
    /// Meshes.
    pub meshes: Vec<Mesh>,
    /// Materials.
    pub materials: Vec<Material>,
    /// The material used by primitives that name none (the glTF default material).
    pub default_material: Material,
    /// Textures.
    pub textures: Vec<Texture>,
    /// Cameras.
    pub cameras: Vec<Camera>,
    /// Punctual lights.
    pub lights: Vec<Light>,
    /// Skins.
    pub skins: Vec<Skin>,
    /// Animations.
    pub animations: Vec<Animation>,
    /// World-space bounds of everything drawn in the chosen scene.
    pub bounds: Aabb,
    /// The names of the file's material variants (`KHR_materials_variants`), in order;
    /// `LoadOptions::variant` picks one.
    pub variants: Vec<String>,
    /// The file's `extensionsUsed`.
    pub extensions_used: Vec<String>,
    /// The file's `extensionsRequired`.
    pub extensions_required: Vec<String>,
    /// Non-fatal problems met during import (also logged with `tracing::warn!`).
    pub warnings: Vec<String>,
}

impl Scene {
    /// A scene holding one mesh of one primitive at the origin (for procedural meshes).
    /// The primitive's material, if any, is cleared: it uses the default material.
    pub fn from_primitive(mut primitive: Primitive, name: &str) -> Scene {
        primitive.material = None;
        let bounds = primitive.bounds;
        Scene {
            nodes: vec![Node {
                name: Some(name.to_owned()),
                parent: None,
                children: Vec::new(),
                local: Mat4::IDENTITY,
                trs: Some(Trs::IDENTITY),
                world: Mat4::IDENTITY,
                mesh: Some(0),
                camera: None,
                light: None,
                skin: None,
            }],
            roots: vec![0],
            meshes: vec![Mesh {
                name: Some(name.to_owned()),
                primitives: vec![primitive],
                morph_weights: Vec::new(),
            }],
            bounds,
            ..Scene::default()
        }
    }

    /// The material for a primitive's `material` field.
    pub fn material(&self, index: Option<usize>) -> &Material {
        index
            .and_then(|i| self.materials.get(i))
            .unwrap_or(&self.default_material)
    }

    /// The nodes of the chosen scene, parents before children (depth first).
    pub fn scene_nodes(&self) -> Vec<usize> {
        let mut out = Vec::new();
        let mut stack: Vec<usize> = self.roots.iter().rev().copied().collect();
        let mut seen = vec![false; self.nodes.len()];
        while let Some(n) = stack.pop() {
            match seen.get_mut(n) {
                Some(s) if !*s => *s = true,
                _ => continue,
            }
            out.push(n);
            stack.extend(self.nodes[n].children.iter().rev().copied());
        }
        out
    }

    /// Every primitive instance of the chosen scene with its world transform.
    pub fn draws(&self) -> impl Iterator<Item = Draw<'_>> + '_ {
        self.scene_nodes().into_iter().flat_map(move |n| {
            let node = &self.nodes[n];
            let mesh = node.mesh.and_then(|m| self.meshes.get(m).map(|x| (m, x)));
            mesh.into_iter().flat_map(move |(mi, mesh)| {
                mesh.primitives
                    .iter()
                    .enumerate()
                    .map(move |(pi, prim)| Draw {
                        node: n,
                        world: node.world,
                        mesh: mi,
                        primitive_index: pi,
                        primitive: prim,
                        material: self.material(prim.material),
                        world_bounds: prim.bounds.transformed(&node.world),
                    })
            })
        })
    }

    /// Every light of the chosen scene with its node and the node's world transform.
    pub fn light_instances(&self) -> impl Iterator<Item = (usize, Mat4, &Light)> + '_ {
        self.scene_nodes().into_iter().filter_map(move |n| {
            let node = &self.nodes[n];
            node.light
                .and_then(|l| self.lights.get(l))
                .map(|l| (n, node.world, l))
        })
    }

    /// Every camera of the chosen scene with its node and the node's world transform.
    pub fn camera_instances(&self) -> impl Iterator<Item = (usize, Mat4, &Camera)> + '_ {
        self.scene_nodes().into_iter().filter_map(move |n| {
            let node = &self.nodes[n];
            node.camera
                .and_then(|c| self.cameras.get(c))
                .map(|c| (n, node.world, c))
        })
    }

    /// Recomputes [`Scene::bounds`] from [`Scene::draws`].
    pub fn update_bounds(&mut self) {
        self.bounds = self
            .draws()
            .fold(Aabb::EMPTY, |b, d| b.union(d.world_bounds));
    }

    /// Total vertex count over all meshes (each mesh counted once).
    pub fn vertex_count(&self) -> usize {
        self.meshes
            .iter()
            .flat_map(|m| &m.primitives)
            .map(Primitive::vertex_count)
            .sum()
    }

    /// Total primitive count over all meshes.
    pub fn primitive_count(&self) -> usize {
        self.meshes.iter().map(|m| m.primitives.len()).sum()
    }
}
