//! The scene on the GPU: one vertex and one index buffer for every primitive, a storage
//! buffer of per-draw transforms and one of materials.

mod deferred_geometry;
mod deform;
mod input;
mod materials;

pub(crate) use deferred_geometry::DeferredGeometry;
pub(crate) use deform::DeformBuffers;
use deform::DeformGather;
pub use deform::{Deformable, ObjectPose};
pub use input::SceneInput;
use materials::SLOT_DEFAULTS;
pub use materials::{gpu_material, texture_slots};

use super::gpu_types::{GpuDraw, GpuMaterial};
use super::settings::{LightingSettings, MsaaShading};
use super::specialization::MaterialConstants;
use crate::textures::{TextureBinding, TextureSet};
use ash::vk;
use ashlight_device::{Buffer, Context};
use ashlight_graph::GraphError;
use ashlight_scene::{Aabb, AlphaMode, Material, Primitive, Scene, Texture, TextureRef, Topology};
use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec4};
use std::collections::HashMap;
use std::sync::Arc;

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
    /// Vertex `i` of `prim` (defaults where it lacks an attribute: normal +Z, white).
    pub fn of(prim: &Primitive, i: usize) -> Self {
        Self {
            position: prim.positions[i].to_array(),
            normal: prim
                .normals
                .get(i)
                .map_or([0.0, 0.0, 1.0], |n| n.to_array()),
            uv0: prim.uv0.get(i).map_or([0.0; 2], |t| t.to_array()),
            uv1: prim.uv1.get(i).map_or([0.0; 2], |t| t.to_array()),
            tangent: prim.tangents.get(i).map_or([0.0; 4], |t| t.to_array()),
            color: prim.colors.get(i).map_or([1.0; 4], |c| c.to_array()),
        }
    }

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
    /// Its shading group (index into the scene's (material, textures) pairs).
    pub group: u32,
    /// What its indices form: triangles, which every pass draws, or the lines or points
    /// only the forward pass draws (glTF modes 0–3).
    pub topology: DrawTopology,
}

/// What a draw's indices form (glTF strips, fans and loops are expanded on upload).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DrawTopology {
    /// A triangle list: lit surfaces, shadows, every pass.
    #[default]
    Triangles,
    /// A line list, one pixel wide, drawn by the forward pass only.
    Lines,
    /// A point list, one pixel each, drawn by the forward pass only.
    Points,
}

impl DrawTopology {
    /// The topology a primitive of `topology` is uploaded as.
    pub fn of(topology: Topology) -> Self {
        match topology {
            Topology::Points => Self::Points,
            Topology::Lines | Topology::LineStrip | Topology::LineLoop => Self::Lines,
            Topology::Triangles | Topology::TriangleStrip | Topology::TriangleFan => {
                Self::Triangles
            }
        }
    }

    /// `primitive`'s vertex indices as a list of this topology.
    fn elements(self, primitive: &Primitive) -> Vec<u32> {
        match self {
            Self::Triangles => primitive.triangles().into_iter().flatten().collect(),
            Self::Lines => primitive.line_segments().into_iter().flatten().collect(),
            Self::Points => primitive.points(),
        }
    }

    /// Whether `primitive` drawn this way shows its base colour unlit: lines and points
    /// without normals have nothing to light (they look as an unlit material does).
    fn unlit(self, primitive: &Primitive) -> bool {
        self != Self::Triangles && primitive.normals.is_empty()
    }

    /// The Vulkan topology of its pipelines.
    pub(crate) fn vk(self) -> vk::PrimitiveTopology {
        match self {
            Self::Triangles => vk::PrimitiveTopology::TRIANGLE_LIST,
            Self::Lines => vk::PrimitiveTopology::LINE_LIST,
            Self::Points => vk::PrimitiveTopology::POINT_LIST,
        }
    }
}

impl DrawItem {
    /// Whether it draws triangles (the only draws of every pass but the forward one).
    pub fn triangles(&self) -> bool {
        self.topology == DrawTopology::Triangles
    }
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
    /// Its vertices move every frame (skinned, morphed), posed by the deformation pass.
    pub deformable: Option<Deformable>,
}

/// What the lighting passes choose their pipelines by, known before anything is uploaded:
/// the draws, their materials' constants, the shading groups' materials, the bounds, and
/// whether the geometry textures of deferred shading are made. A [`GpuScene`] dereferences to
/// its layout.
#[derive(Debug)]
pub struct SceneLayout {
    /// The draws.
    pub draws: Vec<DrawItem>,
    /// World bounds of everything.
    pub bounds: Aabb,
    /// Per material (as `DrawItem::material` indexes them), the forward shaders' constants.
    pub(crate) material_constants: Vec<MaterialConstants>,
    /// Per shading group (`DrawItem::group`), its material.
    pub(crate) group_materials: Vec<u32>,
    /// Whether the upload makes the geometry textures deferred shading reads.
    pub(crate) deferred_geometry: bool,
}

impl SceneLayout {
    /// The draws of triangles with their indices: all that the passes drawing surfaces
    /// (shadow maps, AOVs, debug normals, the bench floor) draw; lines and points are the
    /// forward pass's alone.
    pub fn triangle_draws(&self) -> impl Iterator<Item = (usize, &DrawItem)> {
        self.draws.iter().enumerate().filter(|(_, d)| d.triangles())
    }
}

/// The scene's geometry, draws and materials on the GPU.
pub struct GpuScene {
    pub(crate) layout: Arc<SceneLayout>,
    pub(crate) textures: TextureSet,
    /// Per draw, the (view, sampler) of each texture slot.
    pub(crate) draw_textures: Vec<[TextureBinding; 6]>,
    pub(crate) vertices: Buffer,
    pub(crate) indices: Buffer,
    pub(crate) draw_buffer: Buffer,
    /// The materials as a uniform buffer, one every `material_stride` bytes: each draw binds
    /// its own as `draw_material` (frame.wgsl), which the shaders read at constant offsets —
    /// on lavapipe far cheaper than indexing a storage buffer per fragment.
    pub(crate) material_uniforms: Buffer,
    /// Bytes from one material to the next in `material_uniforms` (the size of a material
    /// rounded up to the device's uniform-buffer offset alignment).
    pub(crate) material_stride: u64,
    /// The geometry as deferred shading reads it; `None` where that path is unavailable.
    pub(crate) deferred: Option<DeferredGeometry>,
    /// The distinct (material, textures) pairs of the draws, in order of first use; each
    /// draw's is `GpuDraw::material[1]`. Deferred shading lights one group per pass.
    pub(crate) shading_groups: Vec<ShadingGroup>,
    /// What the deformation pass reads; `None` when no draw deforms.
    pub(crate) deform: Option<DeformBuffers>,
    /// Distinguishes this upload from every other of the process ([`GpuScene::id`]).
    id: u64,
}

impl GpuScene {
    /// The vertex buffer as the last finished frame left it — the posed vertices of
    /// deformable draws (the deformation pass's output, for checking it against the CPU).
    /// Only scenes with deformable draws can be read; others are an error.
    pub fn read_vertices(&self, ctx: &Context) -> Result<Vec<MeshVertex>, GraphError> {
        if self.deform.is_none() {
            return Err(GraphError::Scene {
                detail: "only the vertices of a scene with deformable draws can be read back"
                    .into(),
            });
        }
        let bytes = ctx.read_buffer(&self.vertices, ashlight_device::Access::VertexBufferRead)?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// A number no other upload of this process has: what a frame drew from this scene
    /// (a shadow map) stays valid for another frame of the same id.
    pub fn id(&self) -> u64 {
        self.id
    }
}

impl std::ops::Deref for GpuScene {
    type Target = SceneLayout;

    fn deref(&self) -> &SceneLayout {
        &self.layout
    }
}

/// The id of the next [`GpuScene`] uploaded.
static NEXT_SCENE_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// A scene gathered on the CPU and not uploaded yet ([`GpuScene::prepare`]): its
/// [`SceneLayout`] is final, so pipelines can be made from it while [`PendingScene::upload`]
/// runs on another thread.
pub struct PendingScene {
    layout: Arc<SceneLayout>,
    vertices: Vec<MeshVertex>,
    indices: Vec<u32>,
    gpu_draws: Vec<GpuDraw>,
    materials: Vec<GpuMaterial>,
    /// Per draw, the texture index of each slot (a binding once the textures are up).
    draw_slots: Vec<[Option<usize>; 6]>,
    /// Per shading group, its material and the texture index of each slot.
    groups: Vec<(u32, [Option<usize>; 6])>,
    /// The deformable objects.
    deform: DeformGather,
}

/// What one deferred shading pass binds: a material and the textures of its slots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ShadingGroup {
    /// Index into the scene's materials.
    pub material: u32,
    /// The (view, sampler) of each texture slot.
    pub textures: [TextureBinding; 6],
}

impl GpuScene {
    /// The uploaded textures (kept alive for the draws' bindings).
    pub fn textures(&self) -> &TextureSet {
        &self.textures
    }

    /// Uploads every draw of an imported or procedural scene. Every triangle draw casts
    /// shadows.
    pub fn from_scene(ctx: &Context, scene: &Scene) -> Result<Self, GraphError> {
        let textures = &scene.textures;
        let objects: Vec<SceneObject<'_>> = scene
            .draws()
            .map(|d| SceneObject {
                primitive: d.primitive,
                world: d.world,
                material: d.material,
                casts_shadows: d.primitive.topology.is_triangles(),
                planar_receiver: None,
                deformable: None,
            })
            .collect();
        Self::upload(ctx, &objects, textures)
    }

    /// Uploads the given objects and the textures their materials refer to (indices into
    /// `textures`, as in [`Scene::textures`]), ready for frames of any settings.
    pub fn upload(
        ctx: &Context,
        objects: &[SceneObject<'_>],
        textures: &[Texture],
    ) -> Result<Self, GraphError> {
        Self::upload_for(ctx, objects, textures, None)
    }

    /// [`GpuScene::upload`] for frames with `settings` only (`None`: any): the geometry
    /// textures of deferred MSAA shading (about 10 ms of work for FlightHelmet) are made only
    /// when such frames can take that path.
    pub fn upload_for(
        ctx: &Context,
        objects: &[SceneObject<'_>],
        textures: &[Texture],
        settings: Option<&LightingSettings>,
    ) -> Result<Self, GraphError> {
        Self::prepare(ctx, objects, settings)?.upload(ctx, textures)
    }

    /// Whether an upload for frames with `settings` (`None`: any) makes the geometry
    /// textures of deferred MSAA shading (where the device and the scene's size allow): the
    /// one thing of the settings an upload depends on.
    pub fn may_defer(settings: Option<&LightingSettings>) -> bool {
        settings.is_none_or(|s| s.msaa > 1 && s.msaa_shading != MsaaShading::Forward)
    }

    /// The CPU half of [`GpuScene::upload_for`]: gathers the objects into one vertex and one
    /// index list, the draws, materials and shading groups.
    pub fn prepare(
        ctx: &Context,
        objects: &[SceneObject<'_>],
        settings: Option<&LightingSettings>,
    ) -> Result<PendingScene, GraphError> {
        let may_defer = Self::may_defer(settings);
        let mut draw_slots: Vec<[Option<usize>; 6]> = Vec::with_capacity(objects.len());
        let mut vertices: Vec<MeshVertex> = Vec::new();
        let mut indices: Vec<u32> = Vec::new();
        let mut draws = Vec::new();
        let mut gpu_draws = Vec::new();
        let mut materials: Vec<GpuMaterial> = Vec::new();
        let mut material_of: HashMap<Vec<u8>, u32> = HashMap::new();
        // A group is a material with the textures of its slots (equal materials have equal
        // texture coordinate sets and transforms, so the texture indices settle the rest).
        let mut groups: Vec<(u32, [Option<usize>; 6])> = Vec::new();
        let mut group_of: HashMap<(u32, [Option<usize>; 6]), u32> = HashMap::new();
        let mut bounds = Aabb::EMPTY;
        let mut deform = DeformGather::default();
        for o in objects {
            let prim = o.primitive;
            let vertex_offset = vertices.len() as i32;
            let first_index = indices.len() as u32;
            vertices.extend((0..prim.positions.len()).map(|i| MeshVertex::of(prim, i)));
            let topology = DrawTopology::of(prim.topology);
            indices.extend(topology.elements(prim));
            let index_count = indices.len() as u32 - first_index;
            // Colours that are all white multiply by one: such a draw's shaders need not
            // read them (the deferred shading then loads three texels a vertex, not five).
            let vertex_colours = prim.colors.iter().any(|c| *c != Vec4::ONE);
            let mut material = gpu_material(o.material, vertex_colours);
            material.unlit |= u32::from(topology.unlit(prim));
            let material_index = *material_of
                .entry(bytemuck::bytes_of(&material).to_vec())
                .or_insert_with(|| {
                    materials.push(material);
                    materials.len() as u32 - 1
                });
            let normal = Mat3::from_mat4(o.world).inverse().transpose();
            let slots = texture_slots(o.material).map(|r| r.map(|r| r.texture));
            let group_index = *group_of.entry((material_index, slots)).or_insert_with(|| {
                groups.push((material_index, slots));
                groups.len() as u32 - 1
            });
            gpu_draws.push(GpuDraw {
                world_from_local: o.world.to_cols_array_2d(),
                normal_from_local: Mat4::from_mat3(normal).to_cols_array_2d(),
                material: material_index,
                shading_group: group_index,
                first_index,
                vertex_offset: vertex_offset as u32,
            });
            draw_slots.push(slots);
            let local_bounds = match &o.deformable {
                Some(d) => {
                    let rest = (&vertices[vertex_offset as usize..], vertex_offset as u32);
                    deform.add(draws.len(), prim, d, rest);
                    d.extent
                }
                None => prim.bounds,
            };
            let world_bounds = local_bounds.transformed(&o.world);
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
                group: group_index,
                topology,
            });
        }
        if vertices.is_empty() || indices.is_empty() {
            // Nothing to draw (the frame shows its background): one zero-area triangle that
            // no draw names keeps every buffer non-empty, as Vulkan needs.
            vertices.push(MeshVertex::zeroed());
            indices.extend([0, 0, 0]);
        }
        // Deferred shading reads triangles as uploaded from its geometry textures: a scene
        // with lines or points, or whose vertices move, is shaded forward.
        let deferred_geometry = may_defer
            && deform.is_empty()
            && !draws.is_empty()
            && draws.iter().all(DrawItem::triangles)
            && ctx.capabilities().primitive_id
            && DeferredGeometry::fits(ctx, vertices.len(), indices.len() / 3);
        let layout = SceneLayout {
            draws,
            bounds,
            material_constants: materials.iter().map(MaterialConstants::of).collect(),
            group_materials: groups.iter().map(|(material, _)| *material).collect(),
            deferred_geometry,
        };
        Ok(PendingScene {
            layout: Arc::new(layout),
            vertices,
            indices,
            gpu_draws,
            materials,
            draw_slots,
            groups,
            deform,
        })
    }
}

impl PendingScene {
    /// The draws, materials and groups pipelines are chosen by.
    pub fn layout(&self) -> &SceneLayout {
        &self.layout
    }

    /// Uploads the geometry, draws and materials, and the textures the materials refer to
    /// (indices into `textures`, as in [`Scene::textures`]). Texture copies are submitted
    /// last and not waited for (later submissions on the queue see them done).
    pub fn upload(&self, ctx: &Context, textures: &[Texture]) -> Result<GpuScene, GraphError> {
        let upload =
            |name: &str, bytes: &[u8], usage| ctx.create_buffer_with_data(name, bytes, usage);
        let size = std::mem::size_of::<GpuMaterial>() as u64;
        let align = ctx
            .capabilities()
            .min_uniform_buffer_offset_alignment
            .max(16);
        let material_stride = size.div_ceil(align) * align;
        // At least one material and one draw record, as Vulkan buffers are never empty (a
        // scene with nothing to draw shows only its background).
        let mut uniform_bytes = vec![0u8; material_stride as usize * self.materials.len().max(1)];
        for (i, m) in self.materials.iter().enumerate() {
            let at = i * material_stride as usize;
            uniform_bytes[at..at + size as usize].copy_from_slice(bytemuck::bytes_of(m));
        }
        // The deformation pass writes the vertices of deformable draws (which
        // `GpuScene::read_vertices` can then read back).
        let vertex_usage = if self.deform.is_empty() {
            vk::BufferUsageFlags::VERTEX_BUFFER
        } else {
            vk::BufferUsageFlags::VERTEX_BUFFER
                | vk::BufferUsageFlags::STORAGE_BUFFER
                | vk::BufferUsageFlags::TRANSFER_SRC
        };
        let vertex_buffer = upload(
            "scene vertices",
            bytemuck::cast_slice(&self.vertices),
            vertex_usage,
        )?;
        let index_buffer = upload(
            "scene indices",
            bytemuck::cast_slice(&self.indices),
            vk::BufferUsageFlags::INDEX_BUFFER,
        )?;
        let no_draw = [GpuDraw::zeroed()];
        let gpu_draws = if self.gpu_draws.is_empty() {
            &no_draw[..]
        } else {
            &self.gpu_draws
        };
        let draw_buffer = upload(
            "scene draws",
            bytemuck::cast_slice(gpu_draws),
            vk::BufferUsageFlags::STORAGE_BUFFER,
        )?;
        let material_uniforms = upload(
            "scene material uniforms",
            &uniform_bytes,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
        )?;
        let deferred = if self.layout.deferred_geometry {
            let start = std::time::Instant::now();
            let geometry = DeferredGeometry::upload(
                ctx,
                &self.vertices,
                &self.indices,
                &self.layout.draws,
                &self.gpu_draws,
            )?;
            tracing::debug!(
                "geometry textures for deferred shading made and submitted in {:.1} ms",
                start.elapsed().as_secs_f64() * 1e3
            );
            Some(geometry)
        } else {
            None
        };
        // Textures last: their copies are submitted without waiting, so they run while the
        // caller goes on (no later upload here waits for them).
        let texture_set =
            TextureSet::from_textures(ctx, textures).map_err(|e| GraphError::Scene {
                detail: format!("its textures: {e}"),
            })?;
        let bindings = |slots: &[Option<usize>; 6]| -> [TextureBinding; 6] {
            std::array::from_fn(|i| {
                let reference = slots[i].map(|texture| TextureRef {
                    texture,
                    tex_coord: 0,
                    transform: None,
                });
                texture_set.binding(reference.as_ref(), SLOT_DEFAULTS[i])
            })
        };
        let draw_textures = self.draw_slots.iter().map(bindings).collect();
        let shading_groups = self
            .groups
            .iter()
            .map(|(material, slots)| ShadingGroup {
                material: *material,
                textures: bindings(slots),
            })
            .collect();
        Ok(GpuScene {
            layout: self.layout.clone(),
            deferred,
            textures: texture_set,
            draw_textures,
            vertices: vertex_buffer,
            indices: index_buffer,
            draw_buffer,
            material_uniforms,
            material_stride,
            shading_groups,
            deform: self.deform.upload(ctx)?,
            id: NEXT_SCENE_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        })
    }
}
