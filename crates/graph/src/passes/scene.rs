//! The scene on the GPU: one vertex and one index buffer for every primitive, a storage
//! buffer of per-draw transforms and one of materials.

use super::gpu_types::{GpuDraw, GpuMaterial};
use super::specialization::MaterialConstants;
use crate::error::GraphError;
use crate::textures::{DefaultTexture, TextureBinding, TextureSet};
use ash::vk;
use ashlight_device::{Buffer, Context};
use ashlight_scene::{Aabb, AlphaMode, Material, Primitive, Scene, Texture, TextureRef};
use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec4};

/// The interleaved vertex every lighting shader reads (locations 0 to 5).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct MeshVertex {
    /// Position.
    pub position: [f32; 3],
    /// Normal.
    pub normal: [f32; 3],
    /// Texture coordinate set 0.
    pub uv0: [f32; 2],
    /// Texture coordinate set 1.
    pub uv1: [f32; 2],
    /// Tangent (xyz) and bitangent sign (w); zero when the primitive has none.
    pub tangent: [f32; 4],
    /// Vertex colour (white when the primitive has none).
    pub color: [f32; 4],
}

impl MeshVertex {
    /// Bytes per vertex.
    pub const STRIDE: u32 = std::mem::size_of::<MeshVertex>() as u32;

    /// The attribute of `location` (0 position, 1 normal, 2 uv0, 3 uv1, 4 tangent, 5 colour).
    pub fn attribute(location: u32) -> Option<vk::VertexInputAttributeDescription> {
        let (format, offset) = match location {
            0 => (vk::Format::R32G32B32_SFLOAT, 0),
            1 => (vk::Format::R32G32B32_SFLOAT, 12),
            2 => (vk::Format::R32G32_SFLOAT, 24),
            3 => (vk::Format::R32G32_SFLOAT, 32),
            4 => (vk::Format::R32G32B32A32_SFLOAT, 40),
            5 => (vk::Format::R32G32B32A32_SFLOAT, 56),
            _ => return None,
        };
        Some(vk::VertexInputAttributeDescription {
            location,
            binding: 0,
            format,
            offset,
        })
    }
}

/// One draw of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawItem {
    /// First index in the shared index buffer.
    pub first_index: u32,
    /// Number of indices.
    pub index_count: u32,
    /// Added to each index.
    pub vertex_offset: i32,
    /// Local → world.
    pub world: Mat4,
    /// Index into the material buffer.
    pub material: u32,
    /// Double-sided (not culled).
    pub double_sided: bool,
    /// The world matrix mirrors (negative determinant): front faces are clockwise.
    pub mirrored: bool,
    /// Casts shadows.
    pub casts_shadows: bool,
    /// Receives planar projected shadows on this world-space plane `(a, b, c, d)`.
    pub planar_receiver: Option<Vec4>,
    /// World-space bounds.
    pub bounds: Aabb,
    /// Blended (alpha mode BLEND): drawn after opaque geometry, back to front.
    pub blended: bool,
}

/// One object to upload: a primitive, where it is, how it looks.
#[derive(Clone, Copy, Debug)]
pub struct SceneObject<'a> {
    /// The triangles.
    pub primitive: &'a Primitive,
    /// Local → world.
    pub world: Mat4,
    /// Its material.
    pub material: &'a Material,
    /// Casts shadows.
    pub casts_shadows: bool,
    /// Receives planar shadows on this plane.
    pub planar_receiver: Option<Vec4>,
}

/// The scene's geometry, draws and materials on the GPU.
pub struct GpuScene {
    pub(crate) textures: TextureSet,
    /// Per draw, the (view, sampler) of each texture slot.
    pub(crate) draw_textures: Vec<[TextureBinding; 6]>,
    pub(crate) vertices: Buffer,
    pub(crate) indices: Buffer,
    pub(crate) draw_buffer: Buffer,
    /// Per material (as `DrawItem::material` indexes them), the forward shaders' constants.
    pub(crate) material_constants: Vec<MaterialConstants>,
    /// The materials as a uniform buffer, one every `material_stride` bytes: each draw binds
    /// its own as `draw_material` (frame.wgsl), which the shaders read at constant offsets —
    /// on lavapipe far cheaper than indexing a storage buffer per fragment.
    pub(crate) material_uniforms: Buffer,
    /// Bytes from one material to the next in `material_uniforms` (the size of a material
    /// rounded up to the device's uniform-buffer offset alignment).
    pub(crate) material_stride: u64,
    /// The draws.
    pub draws: Vec<DrawItem>,
    /// World bounds of everything.
    pub bounds: Aabb,
}

/// The GPU form of a material (both lighting models' parameters; the frame picks one).
pub fn gpu_material(m: &Material) -> GpuMaterial {
    let slots: [Option<TextureRef>; 6] = texture_slots(m).map(|r| r.copied());
    let p = &m.phong;
    let c = &m.cook_torrance;
    GpuMaterial {
        emissive: p.emissive.extend(p.shininess).to_array(),
        ambient: p
            .ambient
            .extend(if p.schlick { 1.0 } else { 0.0 })
            .to_array(),
        diffuse: p.diffuse.extend(c.m).to_array(),
        specular: p
            .specular
            .extend(match c.fresnel {
                ashlight_scene::FresnelMode::Full => 0.0,
                ashlight_scene::FresnelMode::Schlick => 1.0,
            })
            .to_array(),
        ior: c.ior.extend(m.metallic_factor).to_array(),
        specular_scale: c.specular_scale.extend(m.roughness_factor).to_array(),
        base_color: m.base_color_factor.to_array(),
        f0: c
            .f0
            .extend(if m.double_sided { 1.0 } else { 0.0 })
            .to_array(),
        ct_emissive: c.emissive.extend(0.0).to_array(),
        ct_ambient: c.ambient.extend(0.0).to_array(),
        ct_diffuse: c.diffuse.extend(0.0).to_array(),
        textures: [
            slots
                .iter()
                .enumerate()
                .filter(|(_, r)| r.is_some())
                .fold(0, |bits, (i, _)| bits | 1 << i),
            slots
                .iter()
                .enumerate()
                .filter(|(_, r)| r.is_some_and(|r| r.tex_coord == 1))
                .fold(0, |bits, (i, _)| bits | 1 << i),
            match m.alpha_mode {
                AlphaMode::Opaque => 0,
                AlphaMode::Mask { .. } => 1,
                AlphaMode::Blend => 2,
            },
            1,
        ],
        texture_params: [
            match m.alpha_mode {
                AlphaMode::Mask { cutoff } => cutoff,
                _ => 0.5,
            },
            m.normal_scale,
            m.occlusion_strength,
            m.height_scale,
        ],
        uv_transform: {
            let mut rows = [[0.0; 4]; 12];
            for (i, r) in slots.iter().enumerate() {
                let t = r
                    .and_then(|r| r.transform)
                    .map_or(Mat3::IDENTITY, |t| t.matrix());
                rows[2 * i] = [t.x_axis.x, t.y_axis.x, t.z_axis.x, 0.0];
                rows[2 * i + 1] = [t.x_axis.y, t.y_axis.y, t.z_axis.y, 0.0];
            }
            rows
        },
        mirror: m.mirror.extend(0.0).to_array(),
    }
}

/// A material's texture references in slot order (base colour, metallic-roughness, normal,
/// occlusion, emissive, height), as `material_textures.wgsl` binds them.
pub fn texture_slots(m: &Material) -> [Option<&TextureRef>; 6] {
    [
        m.base_color_texture.as_ref(),
        m.metallic_roughness_texture.as_ref(),
        m.normal_texture.as_ref(),
        m.occlusion_texture.as_ref(),
        m.emissive_texture.as_ref(),
        m.height_texture.as_ref(),
    ]
}

/// The default texture of each slot.
const SLOT_DEFAULTS: [DefaultTexture; 6] = [
    DefaultTexture::WhiteSrgb,
    DefaultTexture::WhiteLinear,
    DefaultTexture::FlatNormal,
    DefaultTexture::WhiteLinear,
    DefaultTexture::WhiteSrgb,
    DefaultTexture::WhiteLinear,
];

impl GpuScene {
    /// The uploaded textures (kept alive for the draws' bindings).
    pub fn textures(&self) -> &TextureSet {
        &self.textures
    }

    /// Uploads every draw of an imported or procedural scene (triangle primitives only;
    /// others are skipped). Every draw casts shadows.
    pub fn from_scene(ctx: &Context, scene: &Scene) -> Result<Self, GraphError> {
        let textures = &scene.textures;
        let objects: Vec<SceneObject<'_>> = scene
            .draws()
            .filter(|d| d.primitive.topology.is_triangles())
            .map(|d| SceneObject {
                primitive: d.primitive,
                world: d.world,
                material: d.material,
                casts_shadows: true,
                planar_receiver: None,
            })
            .collect();
        Self::upload(ctx, &objects, textures)
    }

    /// Uploads the given objects and the textures their materials refer to (indices into
    /// `textures`, as in [`Scene::textures`]).
    pub fn upload(
        ctx: &Context,
        objects: &[SceneObject<'_>],
        textures: &[Texture],
    ) -> Result<Self, GraphError> {
        let texture_set =
            TextureSet::from_textures(ctx, textures).map_err(|e| GraphError::InvalidResource {
                resource: "textures".into(),
                detail: e.to_string(),
            })?;
        let mut draw_textures = Vec::with_capacity(objects.len());
        let mut vertices: Vec<MeshVertex> = Vec::new();
        let mut indices: Vec<u32> = Vec::new();
        let mut draws = Vec::new();
        let mut gpu_draws = Vec::new();
        let mut materials: Vec<GpuMaterial> = Vec::new();
        let mut bounds = Aabb::EMPTY;
        for o in objects {
            let prim = o.primitive;
            let vertex_offset = vertices.len() as i32;
            let first_index = indices.len() as u32;
            for (i, p) in prim.positions.iter().enumerate() {
                vertices.push(MeshVertex {
                    position: p.to_array(),
                    normal: prim
                        .normals
                        .get(i)
                        .map_or([0.0, 0.0, 1.0], |n| n.to_array()),
                    uv0: prim.uv0.get(i).map_or([0.0; 2], |t| t.to_array()),
                    uv1: prim.uv1.get(i).map_or([0.0; 2], |t| t.to_array()),
                    tangent: prim.tangents.get(i).map_or([0.0; 4], |t| t.to_array()),
                    color: prim.colors.get(i).map_or([1.0; 4], |c| c.to_array()),
                });
            }
            indices.extend(prim.triangles().iter().flatten());
            let index_count = indices.len() as u32 - first_index;
            let material = gpu_material(o.material);
            let material_index = match materials.iter().position(|m| *m == material) {
                Some(i) => i,
                None => {
                    materials.push(material);
                    materials.len() - 1
                }
            } as u32;
            let normal = Mat3::from_mat4(o.world).inverse().transpose();
            gpu_draws.push(GpuDraw {
                world_from_local: o.world.to_cols_array_2d(),
                normal_from_local: Mat4::from_mat3(normal).to_cols_array_2d(),
                material: [material_index, 0, 0, 0],
            });
            let slots = texture_slots(o.material);
            draw_textures.push(std::array::from_fn(|i| {
                texture_set.binding(slots[i], SLOT_DEFAULTS[i])
            }));
            let world_bounds = prim.bounds.transformed(&o.world);
            bounds = bounds.union(world_bounds);
            draws.push(DrawItem {
                first_index,
                index_count,
                vertex_offset,
                world: o.world,
                material: material_index,
                double_sided: o.material.double_sided,
                mirrored: o.world.determinant() < 0.0,
                casts_shadows: o.casts_shadows,
                planar_receiver: o.planar_receiver,
                bounds: world_bounds,
                blended: o.material.alpha_mode == AlphaMode::Blend,
            });
        }
        if vertices.is_empty() || indices.is_empty() {
            return Err(GraphError::InvalidResource {
                resource: "scene".into(),
                detail: "the scene has no triangles to draw".into(),
            });
        }
        let upload =
            |name: &str, bytes: &[u8], usage| ctx.create_buffer_with_data(name, bytes, usage);
        let size = std::mem::size_of::<GpuMaterial>() as u64;
        let align = ctx
            .capabilities()
            .min_uniform_buffer_offset_alignment
            .max(16);
        let material_stride = size.div_ceil(align) * align;
        let mut uniform_bytes = vec![0u8; material_stride as usize * materials.len()];
        for (i, m) in materials.iter().enumerate() {
            let at = i * material_stride as usize;
            uniform_bytes[at..at + size as usize].copy_from_slice(bytemuck::bytes_of(m));
        }
        Ok(Self {
            textures: texture_set,
            draw_textures,
            vertices: upload(
                "scene vertices",
                bytemuck::cast_slice(&vertices),
                vk::BufferUsageFlags::VERTEX_BUFFER,
            )?,
            indices: upload(
                "scene indices",
                bytemuck::cast_slice(&indices),
                vk::BufferUsageFlags::INDEX_BUFFER,
            )?,
            draw_buffer: upload(
                "scene draws",
                bytemuck::cast_slice(&gpu_draws),
                vk::BufferUsageFlags::STORAGE_BUFFER,
            )?,
            material_constants: materials.iter().map(MaterialConstants::of).collect(),
            material_uniforms: upload(
                "scene material uniforms",
                &uniform_bytes,
                vk::BufferUsageFlags::UNIFORM_BUFFER,
            )?,
            material_stride,
            draws,
            bounds,
        })
    }
}
