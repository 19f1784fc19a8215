//! Pipelines for dynamic rendering and compute: [`PipelineLayout`] (descriptor-set layouts
//! and push constants) and [`Pipeline`], built from SPIR-V words.

use crate::context::Context;
use crate::deferred::Garbage;
use crate::error::{DeviceError, Result, VkResultExt};
use crate::format::{has_stencil, is_depth};
use crate::live::ObjectKind;
use ash::vk;
use std::ffi::CString;

/// One shader stage: SPIR-V words and the entry point's name.
#[derive(Clone, Copy, Debug)]
pub struct ShaderStage<'a> {
    /// The SPIR-V module.
    pub spirv: &'a [u32],
    /// The entry point inside it.
    pub entry_point: &'a str,
}

/// A pipeline layout and the descriptor-set layouts it owns.
pub struct PipelineLayout {
    ctx: Context,
    raw: vk::PipelineLayout,
    set_layouts: Vec<vk::DescriptorSetLayout>,
}

/// One descriptor set of a [`PipelineLayout`].
#[derive(Clone, Debug, Default)]
pub struct SetLayoutDesc<'a> {
    /// The set's bindings.
    pub bindings: Vec<vk::DescriptorSetLayoutBinding<'a>>,
    /// Bind it with `vkCmdPushDescriptorSetKHR` (requires `VK_KHR_push_descriptor`).
    pub push_descriptor: bool,
}

impl PipelineLayout {
    /// Creates the set layouts and the pipeline layout.
    pub fn new(
        ctx: &Context,
        sets: &[SetLayoutDesc<'_>],
        push_constants: &[vk::PushConstantRange],
    ) -> Result<Self> {
        let max = ctx.capabilities().max_push_constants_size;
        if let Some(r) = push_constants.iter().find(|r| r.offset + r.size > max) {
            return Err(DeviceError::InvalidArgument(format!(
                "push constants of {} bytes exceed the device limit of {max}",
                r.offset + r.size
            )));
        }
        let mut layout = Self {
            ctx: ctx.clone(),
            raw: vk::PipelineLayout::null(),
            set_layouts: Vec::with_capacity(sets.len()),
        };
        for set in sets {
            if set.push_descriptor && ctx.push_descriptor().is_none() {
                return Err(DeviceError::ExtensionMissing {
                    name: "VK_KHR_push_descriptor".into(),
                });
            }
            let info = vk::DescriptorSetLayoutCreateInfo::default()
                .bindings(&set.bindings)
                .flags(if set.push_descriptor {
                    vk::DescriptorSetLayoutCreateFlags::PUSH_DESCRIPTOR_KHR
                } else {
                    vk::DescriptorSetLayoutCreateFlags::empty()
                });
            // SAFETY: valid create info; destroyed in Drop (partial layouts too).
            let raw = unsafe { ctx.device().create_descriptor_set_layout(&info, None) }
                .vk("vkCreateDescriptorSetLayout")?;
            ctx.created(ObjectKind::DescriptorSetLayout);
            layout.set_layouts.push(raw);
        }
        let info = vk::PipelineLayoutCreateInfo::default()
            .set_layouts(&layout.set_layouts)
            .push_constant_ranges(push_constants);
        layout.raw = unsafe { ctx.device().create_pipeline_layout(&info, None) }
            .vk("vkCreatePipelineLayout")?;
        ctx.created(ObjectKind::PipelineLayout);
        Ok(layout)
    }

    /// The Vulkan handle.
    pub fn raw(&self) -> vk::PipelineLayout {
        self.raw
    }

    /// The descriptor-set layouts, by set index.
    pub fn set_layouts(&self) -> &[vk::DescriptorSetLayout] {
        &self.set_layouts
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        if self.raw != vk::PipelineLayout::null() {
            self.ctx.defer(Garbage::PipelineLayout(self.raw));
        }
        for l in self.set_layouts.drain(..) {
            self.ctx.defer(Garbage::DescriptorSetLayout(l));
        }
    }
}

/// Depth testing and writing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthState {
    /// Compare op (`LESS` for the usual near-is-small depth).
    pub compare: vk::CompareOp,
    /// Write depth.
    pub write: bool,
}

/// Constant and slope-scaled depth bias (polygon offset).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthBias {
    /// Constant factor.
    pub constant: f32,
    /// Slope factor.
    pub slope: f32,
}

/// How a colour attachment is blended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Blend {
    /// Overwrite.
    #[default]
    Replace,
    /// Straight alpha: `src·a + dst·(1−a)`.
    Alpha,
    /// Premultiplied alpha: `src + dst·(1−a)`.
    Premultiplied,
    /// Multiply the destination colour by the source (`dst·src`): darkening passes.
    Multiply,
    /// Straight alpha for the colour, and the alpha channel keeps the transmittance:
    /// `src·a + dst·(1−a)`, alpha `dst·(1−a)`. Drawn over (0, 0, 0, 1), layers leave the
    /// colour they add over black and the fraction of what lies below that shows through.
    AlphaTransmittance,
    /// Sum: `src + dst` (accumulating contributions).
    Add,
}

impl Blend {
    fn state(self) -> vk::PipelineColorBlendAttachmentState {
        use vk::BlendFactor as F;
        let s = vk::PipelineColorBlendAttachmentState::default()
            .color_write_mask(vk::ColorComponentFlags::RGBA);
        let (src, dst, src_a, dst_a) = match self {
            Blend::Replace => return s,
            Blend::Alpha => (
                F::SRC_ALPHA,
                F::ONE_MINUS_SRC_ALPHA,
                F::ONE,
                F::ONE_MINUS_SRC_ALPHA,
            ),
            Blend::Premultiplied => (
                F::ONE,
                F::ONE_MINUS_SRC_ALPHA,
                F::ONE,
                F::ONE_MINUS_SRC_ALPHA,
            ),
            Blend::Multiply => (F::DST_COLOR, F::ZERO, F::ZERO, F::ONE),
            Blend::AlphaTransmittance => (
                F::SRC_ALPHA,
                F::ONE_MINUS_SRC_ALPHA,
                F::ZERO,
                F::ONE_MINUS_SRC_ALPHA,
            ),
            Blend::Add => (F::ONE, F::ONE, F::ONE, F::ONE),
        };
        s.blend_enable(true)
            .src_color_blend_factor(src)
            .dst_color_blend_factor(dst)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(src_a)
            .dst_alpha_blend_factor(dst_a)
            .alpha_blend_op(vk::BlendOp::ADD)
    }
}

/// A graphics pipeline for dynamic rendering. Viewport and scissor are dynamic state.
#[derive(Clone, Debug)]
pub struct GraphicsPipelineDesc<'a> {
    /// Debug name.
    pub name: &'a str,
    /// Vertex shader.
    pub vertex: ShaderStage<'a>,
    /// Fragment shader (none for depth-only passes).
    pub fragment: Option<ShaderStage<'a>>,
    /// Vertex buffer bindings.
    pub vertex_bindings: &'a [vk::VertexInputBindingDescription],
    /// Vertex attributes.
    pub vertex_attributes: &'a [vk::VertexInputAttributeDescription],
    /// Primitive topology.
    pub topology: vk::PrimitiveTopology,
    /// Fill or line (wireframe).
    pub polygon_mode: vk::PolygonMode,
    /// Which faces to cull. Front faces are counter-clockwise (ashlight's convention).
    pub cull_mode: vk::CullModeFlags,
    /// Depth test and write; `None` disables the depth test.
    pub depth: Option<DepthState>,
    /// Depth bias.
    pub depth_bias: Option<DepthBias>,
    /// Stencil state for front and back faces; `None` disables the stencil test.
    pub stencil: Option<vk::StencilOpState>,
    /// Colour attachment formats, with a blend mode each.
    pub color_attachments: &'a [(vk::Format, Blend)],
    /// Depth (or depth/stencil) attachment format.
    pub depth_format: Option<vk::Format>,
    /// Samples per pixel.
    pub samples: vk::SampleCountFlags,
    /// Dynamic state beyond viewport and scissor (cull mode, front face, depth bias,
    /// stencil ops and masks — all core in Vulkan 1.3).
    pub extra_dynamic_states: &'a [vk::DynamicState],
}

impl Default for GraphicsPipelineDesc<'_> {
    fn default() -> Self {
        Self {
            name: "pipeline",
            vertex: ShaderStage {
                spirv: &[],
                entry_point: "main",
            },
            fragment: None,
            vertex_bindings: &[],
            vertex_attributes: &[],
            topology: vk::PrimitiveTopology::TRIANGLE_LIST,
            polygon_mode: vk::PolygonMode::FILL,
            cull_mode: vk::CullModeFlags::NONE,
            depth: None,
            depth_bias: None,
            stencil: None,
            color_attachments: &[],
            depth_format: None,
            samples: vk::SampleCountFlags::TYPE_1,
            extra_dynamic_states: &[],
        }
    }
}

/// A graphics or compute pipeline.
pub struct Pipeline {
    ctx: Context,
    raw: vk::Pipeline,
    bind_point: vk::PipelineBindPoint,
}

/// A shader module that lives only while a pipeline is created.
struct TempModule<'c> {
    ctx: &'c Context,
    raw: vk::ShaderModule,
}

impl<'c> TempModule<'c> {
    fn new(ctx: &'c Context, spirv: &[u32]) -> Result<Self> {
        if spirv.first() != Some(&0x0723_0203) {
            return Err(DeviceError::InvalidArgument(
                "shader code is not SPIR-V (bad magic number)".into(),
            ));
        }
        let info = vk::ShaderModuleCreateInfo::default().code(spirv);
        // SAFETY: `spirv` is a SPIR-V module (magic checked; naga validated it).
        let raw =
            unsafe { ctx.device().create_shader_module(&info, None) }.vk("vkCreateShaderModule")?;
        ctx.created(ObjectKind::ShaderModule);
        Ok(Self { ctx, raw })
    }
}

impl Drop for TempModule<'_> {
    fn drop(&mut self) {
        // SAFETY: modules may be destroyed once the pipelines using them are created.
        unsafe { self.ctx.device().destroy_shader_module(self.raw, None) };
        self.ctx.destroyed(ObjectKind::ShaderModule);
    }
}

fn entry_name(name: &str) -> Result<CString> {
    CString::new(name)
        .map_err(|_| DeviceError::InvalidArgument(format!("bad entry point {name:?}")))
}

impl Pipeline {
    /// Creates a graphics pipeline for dynamic rendering.
    pub fn graphics(
        ctx: &Context,
        layout: &PipelineLayout,
        desc: &GraphicsPipelineDesc<'_>,
    ) -> Result<Self> {
        if desc.polygon_mode != vk::PolygonMode::FILL && !ctx.capabilities().wireframe {
            return Err(DeviceError::InvalidArgument(
                "the device does not support wireframe (fillModeNonSolid)".into(),
            ));
        }
        let vs = TempModule::new(ctx, desc.vertex.spirv)?;
        let vs_name = entry_name(desc.vertex.entry_point)?;
        let fs = desc
            .fragment
            .map(|f| TempModule::new(ctx, f.spirv))
            .transpose()?;
        let fs_name = entry_name(desc.fragment.map_or("main", |f| f.entry_point))?;
        let mut stages = vec![vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::VERTEX)
            .module(vs.raw)
            .name(&vs_name)];
        if let Some(fs) = &fs {
            stages.push(
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(vk::ShaderStageFlags::FRAGMENT)
                    .module(fs.raw)
                    .name(&fs_name),
            );
        }
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(desc.vertex_bindings)
            .vertex_attribute_descriptions(desc.vertex_attributes);
        let input_assembly =
            vk::PipelineInputAssemblyStateCreateInfo::default().topology(desc.topology);
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let bias = desc.depth_bias;
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(desc.polygon_mode)
            .cull_mode(desc.cull_mode)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0)
            .depth_bias_enable(bias.is_some())
            .depth_bias_constant_factor(bias.map_or(0.0, |b| b.constant))
            .depth_bias_slope_factor(bias.map_or(0.0, |b| b.slope));
        let multisample =
            vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(desc.samples);
        let stencil = desc.stencil.unwrap_or_default();
        let depth_stencil = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(desc.depth.is_some())
            .depth_write_enable(desc.depth.is_some_and(|d| d.write))
            .depth_compare_op(desc.depth.map_or(vk::CompareOp::ALWAYS, |d| d.compare))
            .stencil_test_enable(desc.stencil.is_some())
            .front(stencil)
            .back(stencil);
        let blends: Vec<_> = desc
            .color_attachments
            .iter()
            .map(|(_, b)| b.state())
            .collect();
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blends);
        let mut dynamic_states = vec![vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        dynamic_states.extend_from_slice(desc.extra_dynamic_states);
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let color_formats: Vec<vk::Format> =
            desc.color_attachments.iter().map(|(f, _)| *f).collect();
        let depth_format = desc.depth_format.unwrap_or(vk::Format::UNDEFINED);
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(&color_formats)
            .depth_attachment_format(if is_depth(depth_format) {
                depth_format
            } else {
                vk::Format::UNDEFINED
            })
            .stencil_attachment_format(if has_stencil(depth_format) {
                depth_format
            } else {
                vk::Format::UNDEFINED
            });
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth_stencil)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout.raw())
            .push_next(&mut rendering);
        let (cache, _hold) = ctx.pipeline_cache();
        // SAFETY: every pointer in `info` refers to locals that outlive the call; the layout
        // is live; the cache is held shared. Pipelines are destroyed through the deferred
        // queue.
        let raw = unsafe { ctx.device().create_graphics_pipelines(cache, &[info], None) }
            .map_err(|(_, e)| e)
            .vk("vkCreateGraphicsPipelines")?[0];
        ctx.created(ObjectKind::Pipeline);
        ctx.set_name(raw, desc.name);
        Ok(Self {
            ctx: ctx.clone(),
            raw,
            bind_point: vk::PipelineBindPoint::GRAPHICS,
        })
    }

    /// Creates a compute pipeline.
    pub fn compute(
        ctx: &Context,
        layout: &PipelineLayout,
        name: &str,
        shader: ShaderStage<'_>,
    ) -> Result<Self> {
        let module = TempModule::new(ctx, shader.spirv)?;
        let entry = entry_name(shader.entry_point)?;
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module.raw)
            .name(&entry);
        let info = vk::ComputePipelineCreateInfo::default()
            .stage(stage)
            .layout(layout.raw());
        let (cache, _hold) = ctx.pipeline_cache();
        // SAFETY: as for graphics pipelines.
        let raw = unsafe { ctx.device().create_compute_pipelines(cache, &[info], None) }
            .map_err(|(_, e)| e)
            .vk("vkCreateComputePipelines")?[0];
        ctx.created(ObjectKind::Pipeline);
        ctx.set_name(raw, name);
        Ok(Self {
            ctx: ctx.clone(),
            raw,
            bind_point: vk::PipelineBindPoint::COMPUTE,
        })
    }

    /// The Vulkan handle.
    pub fn raw(&self) -> vk::Pipeline {
        self.raw
    }

    /// Graphics or compute.
    pub fn bind_point(&self) -> vk::PipelineBindPoint {
        self.bind_point
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        self.ctx.defer(Garbage::Pipeline(self.raw));
    }
}
