//! The part of a scene whose vertices move every frame (docs/animation.md §6–§7): what its
//! builder says of each deformable object ([`Deformable`]) and of its pose each frame
//! ([`ObjectPose`]), and what the upload gathers for the deformation pass (deform.rs,
//! `shaders/deform.wgsl`): the vertices at rest, their joints and weights, the morph targets'
//! displacements and where each object's vertices lie in the scene's vertex buffer.

use super::MeshVertex;
use ashlight_device::{Buffer, Context};
use ashlight_graph::GraphError;
use ashlight_scene::{Aabb, Primitive};
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};

/// How an object deforms: skinned by `joint_count` joint matrices (0: not skinned) and
/// morphed by its primitive's morph targets (`Primitive::morph`, whose normals must come from
/// the file: generated normals are regenerated on the CPU instead). The object's primitive
/// holds its rest pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deformable {
    /// Joint matrices per pose (the largest `JOINTS_0`/`JOINTS_1` index is below it).
    pub joint_count: u32,
    /// Object-space bounds holding every pose the object takes: its draw's bounds, for
    /// culling and for fitting shadow maps (poses outside it may be clipped).
    pub extent: Aabb,
}

/// One frame's pose of a deformable object.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjectPose {
    /// The joint matrices, object space (`G(node)⁻¹ · G(joint) · IBM`); as many as its
    /// [`Deformable::joint_count`].
    pub joints: Vec<Mat4>,
    /// The morph weights, one per morph target (missing ones are 0).
    pub morph_weights: Vec<f32>,
}

/// One vertex's joints and weights, and its object (deform.wgsl `Influence`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct GpuInfluence {
    joints: [[u32; 4]; 2],
    weights: [[f32; 4]; 2],
    /// The object, the vertex within it, padding.
    object: [u32; 4],
}

/// Where one object's vertices and pose lie (deform.wgsl `DeformObject`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub(crate) struct GpuDeformObject {
    out_base: u32,
    count: u32,
    joint_base: u32,
    joint_count: u32,
    target_base: u32,
    target_count: u32,
    weight_base: u32,
    pad: u32,
}

/// One morph target's displacement of one vertex (deform.wgsl `Delta`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct GpuDelta {
    position: [f32; 4],
    normal: [f32; 4],
    tangent: [f32; 4],
}

/// The deformable objects of a scene, gathered on the CPU.
#[derive(Default)]
pub(crate) struct DeformGather {
    rest: Vec<MeshVertex>,
    influences: Vec<GpuInfluence>,
    deltas: Vec<GpuDelta>,
    objects: Vec<GpuDeformObject>,
    /// Per object, its draw.
    draws: Vec<usize>,
    joints: u32,
    weights: u32,
}

impl DeformGather {
    /// Adds draw `draw`'s object: `prim` deformed as `d` says, its vertices at `out_base` of
    /// the scene's vertex buffer (`rest` are its vertices as uploaded).
    pub(crate) fn add(
        &mut self,
        draw: usize,
        prim: &Primitive,
        d: &Deformable,
        (rest, out_base): (&[MeshVertex], u32),
    ) {
        let object = self.objects.len() as u32;
        let count = rest.len() as u32;
        let morph = prim.morph.as_deref();
        let targets = morph.map_or(0, |m| m.targets.len()) as u32;
        self.objects.push(GpuDeformObject {
            out_base,
            count,
            joint_base: self.joints,
            joint_count: d.joint_count,
            target_base: self.deltas.len() as u32,
            target_count: targets,
            weight_base: self.weights,
            pad: 0,
        });
        self.draws.push(draw);
        self.joints += d.joint_count;
        self.weights += targets;
        for (i, v) in rest.iter().enumerate() {
            let mut v = *v;
            if let Some(m) = morph {
                // The GPU morphs from the unmorphed attributes.
                v.position = m.base_positions.get(i).map_or(v.position, |p| p.to_array());
                if let Some(n) = m.base_normals.get(i) {
                    v.normal = n.to_array();
                }
                if let Some(t) = m.base_tangents.get(i) {
                    v.tangent = t.to_array();
                }
            }
            self.rest.push(v);
            let joints = |set: &[[u16; 4]]| set.get(i).map_or([0; 4], |j| j.map(u32::from));
            let weights = |set: &[Vec4]| set.get(i).map_or([0.0; 4], |w| w.to_array());
            let skinned = d.joint_count > 0;
            self.influences.push(GpuInfluence {
                joints: [joints(&prim.joints), joints(&prim.joints_1)],
                weights: if skinned {
                    [weights(&prim.weights), weights(&prim.weights_1)]
                } else {
                    [[0.0; 4]; 2]
                },
                object: [object, i as u32, 0, 0],
            });
        }
        for target in morph.map(|m| m.targets.as_slice()).unwrap_or_default() {
            let at = |v: &[Vec3], i: usize| v.get(i).map_or([0.0; 4], |d| d.extend(0.0).to_array());
            self.deltas.extend((0..rest.len()).map(|i| GpuDelta {
                position: at(&target.positions, i),
                normal: at(&target.normals, i),
                tangent: at(&target.tangents, i),
            }));
        }
    }

    /// Whether no object deforms.
    pub(crate) fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// Uploads what was gathered (`None` when nothing deforms).
    pub(crate) fn upload(&self, ctx: &Context) -> Result<Option<DeformBuffers>, GraphError> {
        if self.is_empty() {
            return Ok(None);
        }
        let storage = ash::vk::BufferUsageFlags::STORAGE_BUFFER;
        let upload = |name: &str, bytes: &[u8]| ctx.create_buffer_with_data(name, bytes, storage);
        // The weights follow every joint matrix in the pose buffer (in floats: 16 a matrix).
        let layout: Vec<GpuDeformObject> = self
            .objects
            .iter()
            .map(|o| GpuDeformObject {
                weight_base: o.weight_base + 16 * self.joints,
                ..*o
            })
            .collect();
        let mut objects = bytemuck::bytes_of(&[self.rest.len() as u32, 0, 0, 0]).to_vec();
        objects.extend_from_slice(bytemuck::cast_slice(&layout));
        // Vulkan buffers are never empty: an object without targets still binds one delta.
        let no_delta = [GpuDelta::zeroed()];
        let deltas = if self.deltas.is_empty() {
            &no_delta[..]
        } else {
            &self.deltas
        };
        Ok(Some(DeformBuffers {
            rest: upload("deform rest vertices", bytemuck::cast_slice(&self.rest))?,
            influences: upload("deform influences", bytemuck::cast_slice(&self.influences))?,
            objects: upload("deform objects", &objects)?,
            deltas: upload("deform deltas", bytemuck::cast_slice(deltas))?,
            draws: self.draws.clone(),
            layout,
            vertex_count: self.rest.len() as u32,
            // Whole matrices: the joints', then the weights' 16 a matrix.
            pose_vec4s: 4 * (self.joints + self.weights.div_ceil(16)).max(1),
        }))
    }
}

/// What the deformation pass reads of a scene.
pub(crate) struct DeformBuffers {
    pub(crate) rest: Buffer,
    pub(crate) influences: Buffer,
    pub(crate) objects: Buffer,
    pub(crate) deltas: Buffer,
    /// Per deformable object, its draw.
    pub(crate) draws: Vec<usize>,
    /// Per deformable object, where its vertices and pose lie.
    pub(crate) layout: Vec<GpuDeformObject>,
    /// Deformable vertices in all.
    pub(crate) vertex_count: u32,
    /// The size of a frame's pose in vec4s (whole matrices).
    pub(crate) pose_vec4s: u32,
}

impl DeformBuffers {
    /// A frame's pose buffer contents: every object's joint matrices, then every object's
    /// morph weights packed four a vec4; `poses` per draw of the scene (`None` or short:
    /// identity joints and zero weights).
    pub(crate) fn pose_data(&self, poses: &[Option<&ObjectPose>]) -> Vec<[f32; 4]> {
        let mut out = vec![[0.0; 4]; self.pose_vec4s as usize];
        for (object, &draw) in self.layout.iter().zip(&self.draws) {
            let pose = poses.get(draw).copied().flatten();
            for j in 0..object.joint_count as usize {
                let m = pose
                    .and_then(|p| p.joints.get(j))
                    .copied()
                    .unwrap_or(Mat4::IDENTITY);
                let at = 4 * (object.joint_base as usize + j);
                out[at..at + 4].copy_from_slice(&m.to_cols_array_2d());
            }
            for t in 0..object.target_count as usize {
                let w = pose
                    .and_then(|p| p.morph_weights.get(t))
                    .copied()
                    .unwrap_or(0.0);
                let at = object.weight_base as usize + t;
                out[at / 4][at % 4] = w;
            }
        }
        out
    }
}
