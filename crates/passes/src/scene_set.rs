//! Binding a scene for a pass's draws: its vertex and index buffers, and set 0 pushed as
//! push descriptors (bindings by name: scene_bindings.rs) — the frame's uniforms and draws,
//! then what the pass reads besides: the shadow maps and environment, a draw's material and
//! textures. Push descriptors update incrementally, so a draw that changes only its material
//! pushes only that binding.

use super::frame_resources::FrameResources;
use super::gpu_types::GpuMaterial;
use super::scene::GpuScene;
use crate::textures::TextureBinding;
use ash::vk;
use ashlight_graph::GraphError;
use ashlight_graph::PassContext;

/// What one draw binds in set 0 besides the frame's resources.
#[derive(Clone, Copy)]
pub(super) struct DrawSet<'a> {
    /// Its material's textures, in slot order.
    pub(super) textures: &'a [TextureBinding; 6],
    /// Its material's index (`draw_material` is bound at its offset).
    pub(super) material: u32,
}

/// A scene bound for one frame slot's passes.
#[derive(Clone, Copy)]
pub(super) struct SceneSet<'a> {
    pub(super) resources: &'a FrameResources,
    pub(super) scene: &'a GpuScene,
    pub(super) slot: usize,
    pub(super) bind_point: vk::PipelineBindPoint,
}

/// An image descriptor (no sampler) of `view` in `layout`.
pub(super) fn image_info(
    view: vk::ImageView,
    layout: vk::ImageLayout,
) -> [vk::DescriptorImageInfo; 1] {
    [vk::DescriptorImageInfo {
        sampler: vk::Sampler::null(),
        image_view: view,
        image_layout: layout,
    }]
}

/// A sampler descriptor.
fn sampler_info(sampler: vk::Sampler) -> [vk::DescriptorImageInfo; 1] {
    [vk::DescriptorImageInfo {
        sampler,
        image_view: vk::ImageView::null(),
        image_layout: vk::ImageLayout::UNDEFINED,
    }]
}

/// A whole-buffer descriptor.
fn buffer_info(buffer: vk::Buffer) -> [vk::DescriptorBufferInfo; 1] {
    [vk::DescriptorBufferInfo {
        buffer,
        offset: 0,
        range: vk::WHOLE_SIZE,
    }]
}

impl<'a> SceneSet<'a> {
    /// `scene` bound for graphics passes of frame slot `slot`.
    pub(super) fn graphics(
        resources: &'a FrameResources,
        scene: &'a GpuScene,
        slot: usize,
    ) -> Self {
        Self {
            resources,
            scene,
            slot,
            bind_point: vk::PipelineBindPoint::GRAPHICS,
        }
    }

    /// Binds the scene's vertex and index buffers and pushes set 0: frame uniforms and
    /// draws, and (when given) the shadow maps and environment.
    pub(super) fn bind(
        &self,
        pc: &PassContext<'_>,
        shadow_views: Option<(vk::ImageView, vk::ImageView)>,
    ) -> Result<(), GraphError> {
        let d = pc.device();
        // SAFETY: recording inside a pass; the scene's buffers outlive the frame.
        unsafe {
            d.cmd_bind_vertex_buffers(pc.cmd, 0, &[self.scene.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(pc.cmd, self.scene.indices.raw(), 0, vk::IndexType::UINT32);
        }
        self.push(pc, shadow_views, None)
    }

    /// Pushes set 0: frame uniforms and draws; with `shadow_views`, the shadow maps and the
    /// environment; with `draw`, its material and textures.
    pub(super) fn push(
        &self,
        pc: &PassContext<'_>,
        shadow_views: Option<(vk::ImageView, vk::ImageView)>,
        draw: Option<DrawSet<'_>>,
    ) -> Result<(), GraphError> {
        let b = &self.resources.pipelines.bindings;
        let (frame, draws) = (
            buffer_info(self.resources.frame_uniforms(self.slot)),
            buffer_info(self.scene.draw_buffer.raw()),
        );
        let material = draw.map(|d| self.material_info(d.material));
        let depth = vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL;
        let shadow = shadow_views.map(|(maps, cubes)| {
            (
                image_info(maps, depth),
                image_info(cubes, depth),
                sampler_info(self.resources.shadow_sampler.raw()),
            )
        });
        let read_only = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        let textures = draw.map(|d| {
            d.textures
                .map(|t| (image_info(t.view, read_only), sampler_info(t.sampler)))
        });
        let environment = self.environment_infos();
        let mut writes = vec![
            b.frame.write().buffer_info(&frame),
            b.draws.write().buffer_info(&draws),
        ];
        if let Some(m) = &material {
            writes.push(b.draw_material.write().buffer_info(m));
        }
        if let Some((maps, cubes, sampler)) = &shadow {
            writes.push(b.shadow_maps.write().image_info(maps));
            writes.push(b.shadow_cubes.write().image_info(cubes));
            writes.push(b.shadow_sampler.write().image_info(sampler));
            for (slot, info) in b.environment.iter().zip(&environment) {
                writes.push(slot.write().image_info(info));
            }
        }
        if let Some(textures) = &textures {
            for (slot, (view, sampler)) in b.textures.iter().zip(textures) {
                writes.push(slot.texture.write().image_info(view));
                writes.push(slot.sampler.write().image_info(sampler));
            }
        }
        self.push_writes(pc, &writes)
    }

    /// Replaces only `draw_material` of the pushed set: the other bindings keep what the
    /// last `push` gave them.
    pub(super) fn push_material(
        &self,
        pc: &PassContext<'_>,
        material: u32,
    ) -> Result<(), GraphError> {
        let info = self.material_info(material);
        let write = self
            .resources
            .pipelines
            .bindings
            .draw_material
            .write()
            .buffer_info(&info);
        self.push_writes(pc, &[write])
    }

    /// Pushes `writes` into set 0 of the scene layout (the rest of the set keeps what was
    /// pushed before).
    pub(super) fn push_writes(
        &self,
        pc: &PassContext<'_>,
        writes: &[vk::WriteDescriptorSet<'_>],
    ) -> Result<(), GraphError> {
        let push = self.resources.push_descriptor_fns()?;
        // SAFETY: recording inside a pass with a pipeline of `scene_layout` bound; every
        // buffer, view and sampler written outlives the frame, and material ranges lie in
        // their buffer (GpuScene::upload made one material every `material_stride` bytes).
        unsafe {
            push.cmd_push_descriptor_set(
                pc.cmd,
                self.bind_point,
                self.resources.pipelines.scene_layout.raw(),
                0,
                writes,
            )
        };
        Ok(())
    }

    /// Pushes `bytes` as the scene layout's push constants.
    pub(super) fn push_constants(&self, pc: &PassContext<'_>, bytes: &[u8]) {
        // SAFETY: the range lies within the layout's push-constant range (checked by the
        // validation layer in tests).
        unsafe {
            pc.device().cmd_push_constants(
                pc.cmd,
                self.resources.pipelines.scene_layout.raw(),
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                0,
                bytes,
            )
        };
    }

    /// Material `m`'s range of the scene's material uniform buffer.
    fn material_info(&self, m: u32) -> [vk::DescriptorBufferInfo; 1] {
        [vk::DescriptorBufferInfo {
            buffer: self.scene.material_uniforms.raw(),
            offset: u64::from(m) * self.scene.material_stride,
            range: std::mem::size_of::<GpuMaterial>() as u64,
        }]
    }

    /// The environment's six descriptors (`SceneBindings::environment` order), black
    /// stand-ins without one.
    fn environment_infos(&self) -> [[vk::DescriptorImageInfo; 1]; 6] {
        let r = self.resources;
        let read_only = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        match &r.environment {
            Some(e) => {
                let m = &e.maps;
                [
                    image_info(m.cube().view(), read_only),
                    sampler_info(m.cube_sampler()),
                    image_info(m.irradiance().view(), read_only),
                    image_info(m.prefiltered().view(), read_only),
                    image_info(m.brdf_lut().view(), read_only),
                    sampler_info(m.lut_sampler()),
                ]
            }
            None => {
                let (cube, lut) = (r.blank_cube.view(), r.blank_lut.view());
                let s = r.blank_sampler.raw();
                [
                    image_info(cube, read_only),
                    sampler_info(s),
                    image_info(cube, read_only),
                    image_info(cube, read_only),
                    image_info(lut, read_only),
                    sampler_info(s),
                ]
            }
        }
    }
}
