//! The lighting passes' pipelines, built on demand from the built-in shaders and cached.

use super::formats::{
    AOV_DEPTH_FORMAT, AOV_FORMATS, DEFERRED_DEPTH_FORMAT, DEPTH_FORMAT, GROUP_RANGE_FORMAT,
    HDR_FORMAT, SHADOW_FORMAT, VISIBILITY_FORMAT,
};
use super::scene::MeshVertex;
use super::scene_bindings::SceneBindings;
use super::settings::PhongMode;
use super::specialization::ForwardConstants;
use crate::error::GraphError;
use ash::vk;
use ashlight_device::{
    Blend, Context, DepthState, GraphicsPipelineDesc, Pipeline, PipelineLayout, SetLayoutDesc,
};
use ashlight_shaders::{builtin, EntryPoint, ShaderModule, Specializable, Stage};
use std::collections::HashMap;

/// Which pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum PipelineKind {
    /// Forward lighting in a shading mode, filled or as lines, opaque or alpha-blended
    /// (blended: no depth writes), compiled for one frame's and material's constants.
    Forward {
        mode: PhongMode,
        wireframe: bool,
        blend: bool,
        /// Blended into deferred shading's overlay (`Blend::AlphaTransmittance`) instead of
        /// over the opaque colour.
        overlay: bool,
        constants: ForwardConstants,
    },
    /// Deferred shading's visibility pass (visibility.wgsl).
    Visibility,
    /// Deferred shading's per-pixel classification (deferred.wgsl `fs_classify`), for a
    /// visibility buffer of the cached sample count; `overlay`: it reads the blended draws'
    /// overlay (drawn over the overlay's region only; the rest of a frame's pixels take the
    /// variant without).
    /// `surface_passes`: the passes each shading group takes (deferred/groups.rs `surface_passes`);
    /// `group_bits`: the stencil names the groups a pixel shows a bit each, not by the
    /// highest (deferred/groups.rs `GroupStencil`).
    DeferredClassify {
        overlay: bool,
        surface_passes: u32,
        group_bits: bool,
    },
    /// Deferred shading of one shading group (deferred.wgsl `fs_shade`), compiled for the
    /// frame's and the group material's constants.
    DeferredShade {
        constants: ForwardConstants,
        /// The passes each shading group takes (deferred/groups.rs `surface_passes`).
        surface_passes: u32,
    },
    /// Planar projected shadows.
    Planar,
    /// Shadow-map depth.
    ShadowDepth,
    /// Auxiliary outputs.
    Aov,
    /// The environment as the background.
    Skybox,
    /// The benchmarks' floor: depth test and a constant colour.
    Floor,
}

const FORWARD_DYNAMIC: [vk::DynamicState; 9] = [
    vk::DynamicState::CULL_MODE,
    vk::DynamicState::FRONT_FACE,
    vk::DynamicState::DEPTH_BIAS,
    vk::DynamicState::DEPTH_BIAS_ENABLE,
    vk::DynamicState::STENCIL_TEST_ENABLE,
    vk::DynamicState::STENCIL_OP,
    vk::DynamicState::STENCIL_COMPARE_MASK,
    vk::DynamicState::STENCIL_WRITE_MASK,
    vk::DynamicState::STENCIL_REFERENCE,
];

/// The shaders whose pipelines share `LightingPipelines::scene_layout`.
const SCENE_SHADERS: [&ShaderModule; 8] = [
    &builtin::FORWARD,
    &builtin::VISIBILITY,
    &builtin::DEFERRED,
    &builtin::SHADOW_DEPTH,
    &builtin::PLANAR_SHADOW,
    &builtin::AOV,
    &builtin::SKYBOX,
    &builtin::FLOOR,
];

/// Pipelines and layouts of the lighting passes.
pub struct LightingPipelines {
    ctx: Context,
    /// The layout every scene shader shares: set 0 (push descriptors) and push constants.
    pub(crate) scene_layout: PipelineLayout,
    /// Where in set 0 each binding the scene passes push is.
    pub(super) bindings: SceneBindings,
    cache: HashMap<(PipelineKind, u32), Pipeline>,
    /// forward.wgsl as naga IR, parsed on first use, for specialized forward pipelines.
    forward: std::sync::OnceLock<Specializable>,
    /// deferred.wgsl as naga IR, parsed on first use.
    deferred: std::sync::OnceLock<Specializable>,
}

/// A rough rank of how long lavapipe takes to create a pipeline of `kind` (for scheduling
/// `prepare_all`'s threads): the lighting fragment shaders dominate.
fn creation_cost(kind: &PipelineKind) -> u32 {
    match kind {
        PipelineKind::DeferredShade { .. } => 3,
        PipelineKind::Forward { .. } => 2,
        _ => 1,
    }
}

fn entry<'m>(module: &'m ShaderModule, name: &str) -> Result<&'m EntryPoint, GraphError> {
    module
        .entry_point(name)
        .ok_or_else(|| GraphError::BuiltinShader {
            shader: module.name.to_string(),
            detail: format!("no entry point {name:?}"),
        })
}

/// The sample count of a pipeline: 4 with MSAA, else 1 (the only counts options allow).
fn sample_flags(samples: u32) -> vk::SampleCountFlags {
    if samples == 4 {
        vk::SampleCountFlags::TYPE_4
    } else {
        vk::SampleCountFlags::TYPE_1
    }
}

impl LightingPipelines {
    /// The scene layout; the scene pipelines are made on first use.
    pub fn new(ctx: &Context) -> Result<Self, GraphError> {
        // One layout serves every scene shader: the union of their set-0 bindings, stages
        // widened to both graphics stages.
        let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        let mut bindings: Vec<vk::DescriptorSetLayoutBinding<'static>> = Vec::new();
        for module in SCENE_SHADERS {
            for b in module.set_layout_bindings(0) {
                match bindings.iter().find(|have| have.binding == b.binding) {
                    Some(have) if have.descriptor_type != b.descriptor_type => {
                        return Err(GraphError::BuiltinShader {
                            shader: module.name.to_string(),
                            detail: format!(
                                "binding {} is a {:?} here but a {:?} in another scene shader",
                                b.binding, b.descriptor_type, have.descriptor_type
                            ),
                        })
                    }
                    Some(_) => {}
                    None => bindings.push(b.stage_flags(stages)),
                }
            }
        }
        bindings.sort_by_key(|b| b.binding);
        let push_size = SCENE_SHADERS
            .iter()
            .map(|m| m.push_constant_size())
            .max()
            .unwrap_or(0);
        let scene_layout = PipelineLayout::new(
            ctx,
            &[SetLayoutDesc {
                bindings,
                push_descriptor: true,
            }],
            &[vk::PushConstantRange {
                stage_flags: stages,
                offset: 0,
                size: push_size,
            }],
        )?;
        Ok(Self {
            ctx: ctx.clone(),
            scene_layout,
            bindings: SceneBindings::resolve(&SCENE_SHADERS)?,
            cache: HashMap::new(),
            forward: std::sync::OnceLock::new(),
            deferred: std::sync::OnceLock::new(),
        })
    }

    /// Creates `kind` for `samples` if it is not cached yet.
    pub(crate) fn prepare(&mut self, kind: PipelineKind, samples: u32) -> Result<(), GraphError> {
        if self.cache.contains_key(&(kind, samples)) {
            return Ok(());
        }
        let pipeline = self.create(kind, samples)?;
        self.cache.insert((kind, samples), pipeline);
        Ok(())
    }

    /// Creates every pipeline of `kinds` for `samples` that is not cached yet, several at a
    /// time: creating a pipeline is mostly the driver compiling its shaders (about 45 ms for a
    /// forward pipeline on lavapipe), and Vulkan lets threads do that concurrently.
    pub(crate) fn prepare_all(
        &mut self,
        kinds: impl IntoIterator<Item = PipelineKind>,
        samples: u32,
    ) -> Result<(), GraphError> {
        let mut missing: Vec<PipelineKind> = Vec::new();
        for kind in kinds {
            if !self.cache.contains_key(&(kind, samples)) && !missing.contains(&kind) {
                missing.push(kind);
            }
        }
        if missing.len() < 2 {
            return missing
                .into_iter()
                .try_for_each(|kind| self.prepare(kind, samples));
        }
        // Parse the specialized modules once, before the threads need them.
        if missing
            .iter()
            .any(|k| matches!(k, PipelineKind::Forward { .. }))
        {
            self.forward_module()?;
        }
        if missing.iter().any(|k| {
            matches!(
                k,
                PipelineKind::DeferredClassify { .. } | PipelineKind::DeferredShade { .. }
            )
        }) {
            self.deferred_module()?;
        }
        let start = std::time::Instant::now();
        let threads = std::thread::available_parallelism()
            .map_or(2, |n| n.get())
            .min(missing.len());
        // The costliest first (the big fragment shaders take lavapipe tens of milliseconds,
        // the small ones one or two), each thread taking the next one left: the longest
        // creations then run side by side.
        missing.sort_by_key(|k| std::cmp::Reverse(creation_cost(k)));
        let next = std::sync::atomic::AtomicUsize::new(0);
        let (this, missing_ref, next) = (&*self, &missing, &next);
        let created = std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|_| {
                    scope.spawn(move || {
                        let mut made = Vec::new();
                        loop {
                            let n = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            let Some(&kind) = missing_ref.get(n) else {
                                return made;
                            };
                            let start = std::time::Instant::now();
                            made.push((kind, this.create(kind, samples)));
                            tracing::trace!(
                                "pipeline {kind:?} x{samples} in {:.1} ms",
                                start.elapsed().as_secs_f64() * 1e3
                            );
                        }
                    })
                })
                .collect();
            let mut created = Vec::with_capacity(missing_ref.len());
            for worker in workers {
                created.extend(worker.join().map_err(|_| GraphError::OutOfOrder {
                    what: "pipeline creation".into(),
                    detail: "a pipeline-creation thread panicked".into(),
                })?);
            }
            Ok::<_, GraphError>(created)
        })?;
        let count = missing.len();
        for (kind, pipeline) in created {
            self.cache.insert((kind, samples), pipeline?);
        }
        tracing::debug!(
            "created {count} pipelines on {threads} threads in {:.1} ms",
            start.elapsed().as_secs_f64() * 1e3
        );
        Ok(())
    }

    /// A prepared pipeline.
    pub(crate) fn get(&self, kind: PipelineKind, samples: u32) -> Result<&Pipeline, GraphError> {
        self.cache
            .get(&(kind, samples))
            .ok_or_else(|| GraphError::OutOfOrder {
                what: format!("pipeline {kind:?}"),
                detail: "it is made by preparing the frame".into(),
            })
    }

    /// forward.wgsl ready to specialize.
    fn forward_module(&self) -> Result<&Specializable, GraphError> {
        if let Some(m) = self.forward.get() {
            return Ok(m);
        }
        let module = Specializable::builtin("forward.wgsl")?;
        Ok(self.forward.get_or_init(|| module))
    }

    /// deferred.wgsl ready to specialize.
    fn deferred_module(&self) -> Result<&Specializable, GraphError> {
        if let Some(m) = self.deferred.get() {
            return Ok(m);
        }
        let module = Specializable::builtin("deferred.wgsl")?;
        Ok(self.deferred.get_or_init(|| module))
    }

    fn create(&self, kind: PipelineKind, samples: u32) -> Result<Pipeline, GraphError> {
        let bindings = [vk::VertexInputBindingDescription {
            binding: 0,
            stride: MeshVertex::STRIDE,
            input_rate: vk::VertexInputRate::VERTEX,
        }];
        let (module, vs, fs) = match kind {
            PipelineKind::Forward { mode, .. } => (
                &builtin::FORWARD,
                if mode == PhongMode::Gouraud {
                    "vs_gouraud"
                } else {
                    "vs_main"
                },
                Some(match mode {
                    PhongMode::Phong => "fs_phong",
                    PhongMode::Flat => "fs_flat",
                    PhongMode::Gouraud => "fs_gouraud",
                }),
            ),
            PipelineKind::Planar => (&builtin::PLANAR_SHADOW, "vs_main", Some("fs_main")),
            PipelineKind::ShadowDepth => (&builtin::SHADOW_DEPTH, "vs_main", None),
            PipelineKind::Aov => (&builtin::AOV, "vs_main", Some("fs_main")),
            PipelineKind::Skybox => (&builtin::SKYBOX, "vs_main", Some("fs_main")),
            PipelineKind::Floor => (&builtin::FLOOR, "vs_main", Some("fs_main")),
            PipelineKind::Visibility => (&builtin::VISIBILITY, "vs_main", Some("fs_main")),
            PipelineKind::DeferredClassify { .. } => {
                (&builtin::DEFERRED, "vs_fullscreen", Some("fs_classify"))
            }
            PipelineKind::DeferredShade { .. } => {
                (&builtin::DEFERRED, "vs_fullscreen", Some("fs_shade"))
            }
        };
        let vs = entry(module, vs)?;
        let fs = fs.map(|f| entry(module, f)).transpose()?;
        // Forward shaders: SPIR-V specialized for the pipeline's constants (the built-in
        // module's reflection still describes their inputs and bindings).
        let specialization = match kind {
            PipelineKind::Forward { constants, .. } => {
                Some((self.forward_module()?, constants.values().to_vec()))
            }
            PipelineKind::DeferredShade {
                constants,
                surface_passes,
            } => Some((
                self.deferred_module()?,
                // The shading passes do not read the stencil layout: its default.
                constants.deferred_values(false, surface_passes, false),
            )),
            PipelineKind::DeferredClassify {
                overlay,
                surface_passes,
                group_bits,
            } => Some((
                self.deferred_module()?,
                ForwardConstants::default().deferred_values(overlay, surface_passes, group_bits),
            )),
            _ => None,
        };
        let specialized = match specialization {
            Some((module, values)) => {
                let vs_spirv = module.spirv(Stage::Vertex, &vs.name, &values)?;
                let fs_spirv = fs
                    .map(|f| module.spirv(Stage::Fragment, &f.name, &values))
                    .transpose()?;
                Some((vs_spirv, fs_spirv))
            }
            None => None,
        };
        let (vs_stage, fs_stage) = match &specialized {
            Some((v, f)) => (
                ashlight_device::ShaderStage {
                    spirv: v,
                    entry_point: &vs.name,
                },
                fs.zip(f.as_ref())
                    .map(|(e, spirv)| ashlight_device::ShaderStage {
                        spirv,
                        entry_point: &e.name,
                    }),
            ),
            None => (vs.stage(), fs.map(|f| f.stage())),
        };
        let attributes: Vec<_> = vs
            .vertex_inputs
            .iter()
            .filter_map(|v| MeshVertex::attribute(v.location))
            .collect();
        let name = format!("{kind:?} x{samples}");
        let hdr = [(HDR_FORMAT, Blend::Replace)];
        let blended = [(HDR_FORMAT, Blend::Alpha)];
        let overlaid = [(HDR_FORMAT, Blend::AlphaTransmittance)];
        let added = [(HDR_FORMAT, Blend::Add)];
        // The classification's outputs: the colour needing no lighting, and each sample's
        // transmittance (one channel a sample).
        let classified = [(HDR_FORMAT, Blend::Replace), (HDR_FORMAT, Blend::Replace)];
        let visibility = [(VISIBILITY_FORMAT, Blend::Replace)];
        let aov_targets = AOV_FORMATS.map(|f| (f, Blend::Replace));
        let desc = match kind {
            PipelineKind::Forward {
                wireframe,
                blend,
                overlay,
                ..
            } => GraphicsPipelineDesc {
                name: &name,
                vertex: vs_stage,
                fragment: fs_stage,
                vertex_bindings: &bindings,
                vertex_attributes: &attributes,
                polygon_mode: if wireframe {
                    vk::PolygonMode::LINE
                } else {
                    vk::PolygonMode::FILL
                },
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS,
                    write: !blend,
                }),
                stencil: Some(vk::StencilOpState::default()),
                color_attachments: match (blend, overlay) {
                    (false, _) => &hdr,
                    (true, false) => &blended,
                    (true, true) => &overlaid,
                },
                depth_format: Some(if overlay {
                    DEFERRED_DEPTH_FORMAT
                } else {
                    DEPTH_FORMAT
                }),
                samples: sample_flags(samples),
                extra_dynamic_states: &FORWARD_DYNAMIC,
                ..Default::default()
            },
            PipelineKind::Planar => GraphicsPipelineDesc {
                name: &name,
                vertex: vs.stage(),
                fragment: fs.map(|f| f.stage()),
                vertex_bindings: &bindings,
                vertex_attributes: &attributes,
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS_OR_EQUAL,
                    write: false,
                }),
                stencil: Some(vk::StencilOpState::default()),
                color_attachments: &blended,
                depth_format: Some(DEPTH_FORMAT),
                samples: sample_flags(samples),
                extra_dynamic_states: &FORWARD_DYNAMIC,
                ..Default::default()
            },
            PipelineKind::Floor => GraphicsPipelineDesc {
                name: &name,
                vertex: vs.stage(),
                fragment: fs.map(|f| f.stage()),
                vertex_bindings: &bindings,
                vertex_attributes: &attributes,
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS,
                    write: true,
                }),
                color_attachments: &hdr,
                depth_format: Some(DEPTH_FORMAT),
                samples: sample_flags(samples),
                ..Default::default()
            },
            PipelineKind::Visibility => GraphicsPipelineDesc {
                name: &name,
                vertex: vs.stage(),
                fragment: fs.map(|f| f.stage()),
                vertex_bindings: &bindings,
                vertex_attributes: &attributes,
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS,
                    write: true,
                }),
                color_attachments: &visibility,
                depth_format: Some(DEFERRED_DEPTH_FORMAT),
                samples: sample_flags(samples),
                extra_dynamic_states: &[vk::DynamicState::CULL_MODE, vk::DynamicState::FRONT_FACE],
                ..Default::default()
            },
            // The per-pixel passes of deferred shading: one sample, each pixel's range of
            // shading groups as depth (the lowest's code) and stencil (the highest, and the
            // count of surfaces).
            PipelineKind::DeferredClassify { .. } => GraphicsPipelineDesc {
                name: &name,
                vertex: vs_stage,
                fragment: fs_stage,
                depth: Some(DepthState {
                    compare: vk::CompareOp::ALWAYS,
                    write: true,
                }),
                // The shader's stencil reference (its highest group and surface count)
                // replaces the value.
                stencil: Some(vk::StencilOpState {
                    fail_op: vk::StencilOp::REPLACE,
                    pass_op: vk::StencilOp::REPLACE,
                    depth_fail_op: vk::StencilOp::REPLACE,
                    compare_op: vk::CompareOp::ALWAYS,
                    compare_mask: 0xff,
                    write_mask: 0xff,
                    reference: 0,
                }),
                color_attachments: &classified,
                depth_format: Some(GROUP_RANGE_FORMAT),
                ..Default::default()
            },
            // A group's pass: its code against the lowest and its stencil reference against
            // the pixel's value on the bits the mask keeps (all three dynamic:
            // deferred/groups.rs `surface_tests`).
            PipelineKind::DeferredShade { .. } => GraphicsPipelineDesc {
                name: &name,
                vertex: vs_stage,
                fragment: fs_stage,
                depth: Some(DepthState {
                    compare: vk::CompareOp::GREATER_OR_EQUAL,
                    write: false,
                }),
                stencil: Some(vk::StencilOpState {
                    fail_op: vk::StencilOp::KEEP,
                    pass_op: vk::StencilOp::KEEP,
                    depth_fail_op: vk::StencilOp::KEEP,
                    compare_op: vk::CompareOp::LESS_OR_EQUAL,
                    compare_mask: 0xff,
                    write_mask: 0,
                    reference: 0,
                }),
                color_attachments: &added,
                depth_format: Some(GROUP_RANGE_FORMAT),
                extra_dynamic_states: &[
                    vk::DynamicState::DEPTH_COMPARE_OP,
                    vk::DynamicState::STENCIL_COMPARE_MASK,
                    vk::DynamicState::STENCIL_REFERENCE,
                ],
                ..Default::default()
            },
            PipelineKind::Skybox => GraphicsPipelineDesc {
                name: &name,
                vertex: vs.stage(),
                fragment: fs.map(|f| f.stage()),
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS_OR_EQUAL,
                    write: false,
                }),
                stencil: Some(vk::StencilOpState::default()),
                color_attachments: &hdr,
                depth_format: Some(DEPTH_FORMAT),
                samples: sample_flags(samples),
                extra_dynamic_states: &FORWARD_DYNAMIC,
                ..Default::default()
            },
            PipelineKind::Aov => GraphicsPipelineDesc {
                name: &name,
                vertex: vs.stage(),
                fragment: fs.map(|f| f.stage()),
                vertex_bindings: &bindings,
                vertex_attributes: &attributes,
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS,
                    write: true,
                }),
                color_attachments: &aov_targets,
                depth_format: Some(AOV_DEPTH_FORMAT),
                extra_dynamic_states: &[vk::DynamicState::CULL_MODE, vk::DynamicState::FRONT_FACE],
                ..Default::default()
            },
            PipelineKind::ShadowDepth => GraphicsPipelineDesc {
                name: &name,
                vertex: vs.stage(),
                fragment: None,
                vertex_bindings: &bindings,
                vertex_attributes: &attributes,
                depth: Some(DepthState {
                    compare: vk::CompareOp::LESS_OR_EQUAL,
                    write: true,
                }),
                depth_bias: Some(ashlight_device::DepthBias {
                    constant: 0.0,
                    slope: 0.0,
                }),
                depth_format: Some(SHADOW_FORMAT),
                extra_dynamic_states: &[vk::DynamicState::DEPTH_BIAS],
                ..Default::default()
            },
        };
        Ok(Pipeline::graphics(&self.ctx, &self.scene_layout, &desc)?)
    }
}
