//! One compute shader of the environment passes: its pipeline and layout (from reflection,
//! set 0 as push descriptors) and a dispatch that pushes descriptors and constants.

use super::error::TextureError;
use ash::vk;
use ashlight_device::{Context, Pipeline, PipelineLayout, ShaderStage};
use ashlight_shaders::{ShaderModule, Specializable, Stage};

/// A descriptor of set 0.
#[derive(Clone, Copy)]
pub(crate) enum Descriptor {
    /// A sampled image in `SHADER_READ_ONLY_OPTIMAL`.
    Sampled(vk::ImageView),
    /// A sampler.
    Sampler(vk::Sampler),
    /// A storage image in `GENERAL`.
    Storage(vk::ImageView),
    /// A whole storage buffer.
    Buffer(vk::Buffer),
}

/// A compute pipeline built from an entry point of a built-in shader.
pub(crate) struct Kernel {
    layout: PipelineLayout,
    pipeline: Pipeline,
    workgroup: [u32; 3],
    push_fns: ash::khr::push_descriptor::Device,
}

impl Kernel {
    /// Builds the pipeline of `module`'s `main` entry point.
    pub(crate) fn new(ctx: &Context, module: &ShaderModule) -> Result<Self, TextureError> {
        Self::specialized(ctx, module, "main", &[])
    }

    /// Builds the pipeline of `module`'s entry point `entry_name` with `constants` for its
    /// `override`s (none: the module's own SPIR-V, compiled at build time).
    pub(crate) fn specialized(
        ctx: &Context,
        module: &ShaderModule,
        entry_name: &'static str,
        constants: &[(&str, f64)],
    ) -> Result<Self, TextureError> {
        let push_fns = ctx
            .push_descriptor()
            .cloned()
            .ok_or(TextureError::MissingExtension {
                what: "the environment compute passes",
                extension: "VK_KHR_push_descriptor",
            })?;
        let entry =
            module
                .entry_point(entry_name)
                .ok_or_else(|| TextureError::MissingEntryPoint {
                    shader: module.name.to_string(),
                    entry: entry_name,
                })?;
        let layout = module.pipeline_layout(ctx, true)?;
        let pipeline = if constants.is_empty() {
            Pipeline::compute(ctx, &layout, &module.name, entry.stage())?
        } else {
            let spirv = Specializable::builtin(&module.name)
                .and_then(|s| s.spirv(Stage::Compute, entry_name, constants))
                .map_err(|e| TextureError::Shader(Box::new(e)))?;
            let stage = ShaderStage {
                spirv: &spirv,
                entry_point: entry_name,
            };
            Pipeline::compute(ctx, &layout, &module.name, stage)?
        };
        Ok(Self {
            layout,
            pipeline,
            workgroup: entry.workgroup_size,
            push_fns,
        })
    }

    /// Records a dispatch covering `extent` invocations with `descriptors` at bindings
    /// 0, 1, … of set 0 and `push` as push constants. The caller's barriers must have put
    /// every resource in the layout and access its descriptor implies.
    pub(crate) fn dispatch(
        &self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        descriptors: &[Descriptor],
        push: &[u8],
        extent: [u32; 3],
    ) {
        let images: Vec<[vk::DescriptorImageInfo; 1]> = descriptors
            .iter()
            .map(|d| {
                let (view, sampler, layout) = match *d {
                    Descriptor::Sampled(v) => (
                        v,
                        vk::Sampler::null(),
                        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                    ),
                    Descriptor::Storage(v) => (v, vk::Sampler::null(), vk::ImageLayout::GENERAL),
                    Descriptor::Sampler(s) => {
                        (vk::ImageView::null(), s, vk::ImageLayout::UNDEFINED)
                    }
                    Descriptor::Buffer(_) => (
                        vk::ImageView::null(),
                        vk::Sampler::null(),
                        vk::ImageLayout::UNDEFINED,
                    ),
                };
                [vk::DescriptorImageInfo {
                    sampler,
                    image_view: view,
                    image_layout: layout,
                }]
            })
            .collect();
        let buffers: Vec<[vk::DescriptorBufferInfo; 1]> = descriptors
            .iter()
            .map(|d| {
                [vk::DescriptorBufferInfo {
                    buffer: match *d {
                        Descriptor::Buffer(b) => b,
                        _ => vk::Buffer::null(),
                    },
                    offset: 0,
                    range: vk::WHOLE_SIZE,
                }]
            })
            .collect();
        let writes: Vec<vk::WriteDescriptorSet<'_>> = descriptors
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let w = vk::WriteDescriptorSet::default().dst_binding(i as u32);
                match d {
                    Descriptor::Sampled(_) => w
                        .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
                        .image_info(&images[i]),
                    Descriptor::Sampler(_) => w
                        .descriptor_type(vk::DescriptorType::SAMPLER)
                        .image_info(&images[i]),
                    Descriptor::Storage(_) => w
                        .descriptor_type(vk::DescriptorType::STORAGE_IMAGE)
                        .image_info(&images[i]),
                    Descriptor::Buffer(_) => w
                        .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                        .buffer_info(&buffers[i]),
                }
            })
            .collect();
        let groups = |n: u32, g: u32| n.div_ceil(g.max(1));
        // SAFETY: `cmd` is recording; the pipeline and layout are alive (owned by `self`,
        // which outlives the submission); the writes match the layout's bindings (built from
        // the same shader's reflection) and name live views, samplers and buffers; `push`
        // fits the layout's push-constant range (the shaders' structs are what the callers
        // pack, and the validation layer checks it in tests).
        unsafe {
            let d = ctx.device();
            d.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, self.pipeline.raw());
            self.push_fns.cmd_push_descriptor_set(
                cmd,
                vk::PipelineBindPoint::COMPUTE,
                self.layout.raw(),
                0,
                &writes,
            );
            if !push.is_empty() {
                d.cmd_push_constants(
                    cmd,
                    self.layout.raw(),
                    vk::ShaderStageFlags::COMPUTE,
                    0,
                    push,
                );
            }
            d.cmd_dispatch(
                cmd,
                groups(extent[0], self.workgroup[0]),
                groups(extent[1], self.workgroup[1]),
                groups(extent[2], self.workgroup[2]),
            );
        }
    }
}
