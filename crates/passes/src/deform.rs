//! The deformation pass (docs/animation.md §6–§7): a compute pass that skins and morphs the
//! vertices of a scene's deformable draws into its vertex buffer, once per frame, before
//! anything draws them (`shaders/deform.wgsl`). The scene's rest vertices, joints, weights and
//! morph displacements are uploaded once with it (scene/deform.rs); a frame writes only its
//! pose — joint matrices and morph weights — into a small buffer of its frame slot.

use crate::scene::{GpuScene, ObjectPose, SceneInput};
use crate::textures::compute::{Descriptor, Kernel};
use ash::vk;
use ashlight_device::{Access, Buffer, BufferDesc, Context, MemoryLocation, ShaderStages};
use ashlight_graph::{Graph, GraphError, ImportedBuffer, PassKind};
use ashlight_shaders::builtin;
use std::hash::{Hash, Hasher};

/// Invocations per row of the dispatch (deform.wgsl `ROW`): 65535 work groups of 64, the
/// most in one dimension every device supports.
const ROW: u32 = 65535 * 64;

/// The deformation pass's pipeline (made when a scene first deforms) and each frame slot's
/// pose buffer.
#[derive(Default)]
pub(crate) struct Deformation {
    kernel: Option<Kernel>,
    poses: Vec<Option<Buffer>>,
}

impl Deformation {
    /// Writes frame slot `slot`'s pose of `scene` (`poses` per draw; `None`: the rest pose)
    /// and makes the pipeline on first use. Returns a hash of the pose (0 when nothing
    /// deforms): what was drawn of a pose stays valid for another frame of the same hash.
    pub(crate) fn prepare(
        &mut self,
        ctx: &Context,
        slot: usize,
        scene: &GpuScene,
        poses: &[Option<&ObjectPose>],
    ) -> Result<u64, GraphError> {
        let Some(deform) = &scene.deform else {
            return Ok(0);
        };
        if self.kernel.is_none() {
            self.kernel = Some(Kernel::new(ctx, &builtin::DEFORM)?);
        }
        let data = deform.pose_data(poses);
        let bytes: &[u8] = bytemuck::cast_slice(&data);
        if self.poses.len() <= slot {
            self.poses.resize_with(slot + 1, || None);
        }
        let fits = self.poses[slot]
            .as_ref()
            .is_some_and(|b| b.size() >= bytes.len() as u64);
        if !fits {
            // The old buffer goes through the context's deferred destruction.
            self.poses[slot] = Some(Buffer::new(
                ctx,
                &BufferDesc {
                    name: &format!("deform pose {slot}"),
                    size: bytes.len() as u64,
                    usage: vk::BufferUsageFlags::STORAGE_BUFFER,
                    location: MemoryLocation::CpuToGpu,
                },
            )?);
        }
        if let Some(buffer) = &mut self.poses[slot] {
            buffer.write(0, bytes)?;
        }
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        bytes.hash(&mut hasher);
        Ok(hasher.finish() | 1)
    }

    /// Adds the deformation pass of `scene` for frame slot `slot` when it has deformable
    /// draws (after [`Deformation::prepare`]); returns the scene as the frame's passes read it.
    pub(crate) fn add<'a>(
        &'a self,
        ctx: &'a Context,
        graph: &mut Graph<'a>,
        slot: usize,
        scene: &'a GpuScene,
    ) -> SceneInput<'a> {
        let (Some(deform), Some(kernel), Some(Some(pose))) =
            (&scene.deform, &self.kernel, self.poses.get(slot))
        else {
            return SceneInput::from(scene);
        };
        let vertices = graph.import_buffer(ImportedBuffer::from_buffer(
            &scene.vertices,
            "scene vertices",
            Access::VertexBufferRead,
            Access::VertexBufferRead,
        ));
        let mut pass = graph.add_pass("deform", PassKind::Compute);
        let written = pass.storage_write(vertices, ShaderStages::COMPUTE);
        let count = deform.vertex_count;
        pass.execute(move |pc| {
            let target = pc.buffer(written)?;
            // In binding order (deform.wgsl): rest, influences, objects, deltas, pose, vertices.
            let descriptors = [
                Descriptor::Buffer(deform.rest.raw()),
                Descriptor::Buffer(deform.influences.raw()),
                Descriptor::Buffer(deform.objects.raw()),
                Descriptor::Buffer(deform.deltas.raw()),
                Descriptor::Buffer(pose.raw()),
                Descriptor::Buffer(target.buffer),
            ];
            // Rows of deform.wgsl's ROW invocations: 65535 work groups of 64 each.
            let rows = count.div_ceil(ROW);
            kernel.dispatch(ctx, pc.cmd, &descriptors, &[], [count.min(ROW), rows, 1]);
            Ok(())
        });
        SceneInput::new(scene, Some(written))
    }
}
