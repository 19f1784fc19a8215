//! From reflection to Vulkan: descriptor-set layouts, push-constant ranges, vertex formats
//! and pipeline stages, so pipelines are built from what the WGSL declares rather than from
//! hand-copied tables.

use crate::reflection::{BindingKind, EntryPoint, ScalarType, ShaderModule, Stage, VertexInput};
use ashlight_device::{vk, Context, PipelineLayout, Result, SetLayoutDesc, ShaderStage};

impl Stage {
    /// The Vulkan shader stage flag.
    pub fn vk(self) -> vk::ShaderStageFlags {
        match self {
            Stage::Vertex => vk::ShaderStageFlags::VERTEX,
            Stage::Fragment => vk::ShaderStageFlags::FRAGMENT,
            Stage::Compute => vk::ShaderStageFlags::COMPUTE,
        }
    }
}

impl BindingKind {
    /// The Vulkan descriptor type.
    pub fn descriptor_type(self) -> vk::DescriptorType {
        match self {
            BindingKind::UniformBuffer => vk::DescriptorType::UNIFORM_BUFFER,
            BindingKind::StorageBuffer { .. } => vk::DescriptorType::STORAGE_BUFFER,
            BindingKind::SampledImage { .. } => vk::DescriptorType::SAMPLED_IMAGE,
            BindingKind::StorageImage { .. } => vk::DescriptorType::STORAGE_IMAGE,
            BindingKind::Sampler { .. } => vk::DescriptorType::SAMPLER,
        }
    }
}

impl VertexInput {
    /// The Vulkan vertex attribute format (32-bit components).
    pub fn format(&self) -> vk::Format {
        use vk::Format as F;
        match (self.scalar, self.components) {
            (ScalarType::Float, 1) => F::R32_SFLOAT,
            (ScalarType::Float, 2) => F::R32G32_SFLOAT,
            (ScalarType::Float, 3) => F::R32G32B32_SFLOAT,
            (ScalarType::Float, _) => F::R32G32B32A32_SFLOAT,
            (ScalarType::Sint, 1) => F::R32_SINT,
            (ScalarType::Sint, 2) => F::R32G32_SINT,
            (ScalarType::Sint, 3) => F::R32G32B32_SINT,
            (ScalarType::Sint, _) => F::R32G32B32A32_SINT,
            (ScalarType::Uint, 1) => F::R32_UINT,
            (ScalarType::Uint, 2) => F::R32G32_UINT,
            (ScalarType::Uint, 3) => F::R32G32B32_UINT,
            (ScalarType::Uint, _) => F::R32G32B32A32_UINT,
        }
    }

    /// Bytes one attribute takes.
    pub fn size(&self) -> u32 {
        4 * self.components
    }
}

impl EntryPoint {
    /// The stage description for `ashlight_device::Pipeline`.
    pub fn stage(&self) -> ShaderStage<'_> {
        ShaderStage {
            spirv: &self.spirv,
            entry_point: &self.name,
        }
    }

    /// Vertex attributes for one interleaved vertex buffer (binding 0) in location order,
    /// and its stride.
    pub fn interleaved_vertex_layout(&self) -> (Vec<vk::VertexInputAttributeDescription>, u32) {
        let mut offset = 0;
        let attributes = self
            .vertex_inputs
            .iter()
            .map(|v| {
                let a = vk::VertexInputAttributeDescription {
                    location: v.location,
                    binding: 0,
                    format: v.format(),
                    offset,
                };
                offset += v.size();
                a
            })
            .collect();
        (attributes, offset)
    }
}

impl ShaderModule {
    /// Descriptor-set layout bindings of `group`, from the module's merged bindings.
    pub fn set_layout_bindings(&self, group: u32) -> Vec<vk::DescriptorSetLayoutBinding<'static>> {
        self.bindings()
            .iter()
            .filter(|b| b.group == group)
            .map(|b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b.binding)
                    .descriptor_type(b.kind.descriptor_type())
                    .descriptor_count(b.count.max(1))
                    .stage_flags(
                        b.stages
                            .iter()
                            .fold(vk::ShaderStageFlags::empty(), |f, s| f | s.vk()),
                    )
            })
            .collect()
    }

    /// One push-constant range covering every entry point that uses push constants.
    pub fn push_constant_ranges(&self) -> Vec<vk::PushConstantRange> {
        let size = self.push_constant_size();
        if size == 0 {
            return Vec::new();
        }
        let stages = self
            .entry_points
            .iter()
            .filter(|e| e.push_constant_size > 0)
            .fold(vk::ShaderStageFlags::empty(), |f, e| f | e.stage.vk());
        vec![vk::PushConstantRange {
            stage_flags: stages,
            offset: 0,
            size,
        }]
    }

    /// A pipeline layout with one set layout per group the module uses (groups it skips get
    /// empty layouts) and its push constants. With `push_descriptors`, every set is a push
    /// descriptor set.
    pub fn pipeline_layout(&self, ctx: &Context, push_descriptors: bool) -> Result<PipelineLayout> {
        let groups = self
            .bindings()
            .iter()
            .map(|b| b.group + 1)
            .max()
            .unwrap_or(0);
        let sets: Vec<SetLayoutDesc<'static>> = (0..groups)
            .map(|g| SetLayoutDesc {
                bindings: self.set_layout_bindings(g),
                push_descriptor: push_descriptors,
            })
            .collect();
        PipelineLayout::new(ctx, &sets, &self.push_constant_ranges())
    }
}
