//! The scene passes' pipelines: each pass describes its own (a [`PipelineKey`] of its own
//! type whose [`PipelineKey::recipe`] names the shader entry points and the fixed-function
//! state); this module builds them on demand, several at a time, and caches them by key.
//! Every scene pipeline shares one layout: set 0 (push descriptors, the union of the scene
//! shaders' bindings) and one push-constant range.

use super::formats::{AOV_DEPTH_FORMAT, DEPTH_FORMAT, HDR_FORMAT};
use super::scene::MeshVertex;
use super::scene_bindings::SceneBindings;
use ash::vk;
use ashlight_device::{
    Blend, Context, DepthState, GraphicsPipelineDesc, Pipeline, PipelineLayout, SetLayoutDesc,
};
use ashlight_graph::GraphError;
use ashlight_shaders::{builtin, EntryPoint, ShaderModule, Specializable, Stage};
use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::OnceLock;

/// The dynamic state of the pipelines drawn inside the forward pass (forward draws, planar
/// shadows, the skybox), which set it draw by draw.
pub(super) const FORWARD_DYNAMIC: [vk::DynamicState; 9] = [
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

/// A scene pipeline as its pass describes it.
pub(super) struct PipelineRecipe {
    /// The built-in shader (one of the scene shaders).
    pub(super) shader: &'static ShaderModule,
    /// Its vertex entry point.
    pub(super) vertex: &'static str,
    /// Its fragment entry point (none for depth-only passes).
    pub(super) fragment: Option<&'static str>,
    /// Values of the shader's `override` constants, for which its SPIR-V is specialized
    /// (`None`: the built-in SPIR-V with the defaults).
    pub(super) constants: Option<Vec<(&'static str, f64)>>,
    /// Reads the scene's vertex buffer (else it makes its vertices, e.g. a full-screen
    /// triangle).
    pub(super) scene_vertices: bool,
    /// Has the frame's sample count (else one sample).
    pub(super) multisampled: bool,
    /// The fixed-function state; its name, shader stages, vertex input and samples are
    /// filled in from the fields above.
    pub(super) state: GraphicsPipelineDesc<'static>,
}

/// The dynamic state of pipelines that set each draw's facing (cull mode, front face).
pub(super) const FACING_DYNAMIC: [vk::DynamicState; 2] =
    [vk::DynamicState::CULL_MODE, vk::DynamicState::FRONT_FACE];

impl PipelineRecipe {
    /// `shader`'s `vs_main` and `fs_main` over the scene's vertices, with the frame's
    /// samples, the built-in SPIR-V and `state`.
    pub(super) fn scene(
        shader: &'static ShaderModule,
        state: GraphicsPipelineDesc<'static>,
    ) -> Self {
        Self {
            shader,
            vertex: "vs_main",
            fragment: Some("fs_main"),
            constants: None,
            scene_vertices: true,
            multisampled: true,
            state,
        }
    }

    /// `shader`'s `vs_main` and `fs_main` over the scene's vertices, one sample per pixel,
    /// into `targets` with a depth test (`AOV_DEPTH_FORMAT`) and per-draw facing: the
    /// pipeline of a pass that looks at the scene's surfaces rather than lights them.
    pub(super) fn single_sample_scene(
        shader: &'static ShaderModule,
        targets: &'static [(vk::Format, Blend)],
    ) -> Self {
        Self {
            multisampled: false,
            ..Self::scene(
                shader,
                GraphicsPipelineDesc {
                    depth: depth_test(vk::CompareOp::LESS, true),
                    color_attachments: targets,
                    depth_format: Some(AOV_DEPTH_FORMAT),
                    extra_dynamic_states: &FACING_DYNAMIC,
                    ..Default::default()
                },
            )
        }
    }
}

/// A depth test with `compare`, writing the depth when `write`.
pub(super) fn depth_test(compare: vk::CompareOp, write: bool) -> Option<DepthState> {
    Some(DepthState { compare, write })
}

/// The frame's HDR colour as a pipeline's one target, blended `blend`.
pub(super) fn hdr_target(blend: Blend) -> &'static [(vk::Format, Blend)] {
    match blend {
        Blend::Replace => &[(HDR_FORMAT, Blend::Replace)],
        Blend::Alpha => &[(HDR_FORMAT, Blend::Alpha)],
        Blend::AlphaTransmittance => &[(HDR_FORMAT, Blend::AlphaTransmittance)],
        Blend::Add => &[(HDR_FORMAT, Blend::Add)],
        Blend::Premultiplied => &[(HDR_FORMAT, Blend::Premultiplied)],
        Blend::Multiply => &[(HDR_FORMAT, Blend::Multiply)],
    }
}

/// The state of a pipeline drawn inside the forward pass: `depth` against its depth and
/// stencil attachment, its HDR colour blended `blend`, the forward pass's dynamic state.
pub(super) fn forward_pass_state(
    depth: Option<DepthState>,
    blend: Blend,
) -> GraphicsPipelineDesc<'static> {
    GraphicsPipelineDesc {
        depth,
        stencil: Some(vk::StencilOpState::default()),
        color_attachments: hdr_target(blend),
        depth_format: Some(DEPTH_FORMAT),
        extra_dynamic_states: &FORWARD_DYNAMIC,
        ..Default::default()
    }
}

/// What a pass keys its pipelines by: every value that changes the pipeline.
pub(super) trait PipelineKey:
    Copy + Eq + Hash + std::fmt::Debug + Send + Sync + 'static
{
    /// The pipeline this key stands for.
    fn recipe(&self) -> PipelineRecipe;

    /// A rough rank of how long lavapipe takes to create it (for scheduling
    /// `prepare_all`'s threads: the lighting fragment shaders dominate).
    fn creation_cost(&self) -> u32 {
        1
    }
}

/// A [`PipelineKey`] of any pass, for lists of the pipelines a frame needs.
pub(super) struct AnyKey(Box<dyn ErasedKey>);

impl AnyKey {
    /// `key`, erased.
    pub(super) fn new(key: impl PipelineKey) -> Self {
        Self(Box::new(key))
    }
}

/// A [`PipelineKey`] behind a pointer: what the cache stores and compares.
trait ErasedKey: Send + Sync {
    fn as_any(&self) -> &dyn Any;
    fn hash_code(&self) -> u64;
    fn recipe(&self) -> PipelineRecipe;
    fn creation_cost(&self) -> u32;
    fn name(&self) -> String;
    fn eq_dyn(&self, other: &dyn Any) -> bool;
}

impl<K: PipelineKey> ErasedKey for K {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn hash_code(&self) -> u64 {
        hash_code(self)
    }
    fn recipe(&self) -> PipelineRecipe {
        PipelineKey::recipe(self)
    }
    fn creation_cost(&self) -> u32 {
        PipelineKey::creation_cost(self)
    }
    fn name(&self) -> String {
        format!("{self:?}")
    }
    fn eq_dyn(&self, other: &dyn Any) -> bool {
        other.downcast_ref::<K>() == Some(self)
    }
}

fn hash_code<K: Hash>(key: &K) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    key.hash(&mut h);
    h.finish()
}

/// Where a key's pipelines are: its type, its hash and the sample count (keys of equal hash
/// share the bucket and are told apart by comparing them).
type Bucket = (TypeId, u64, u32);

/// The pipelines of one bucket, each with its key.
type Keyed = Vec<(Box<dyn ErasedKey>, Pipeline)>;

/// Pipelines of the scene passes, and the layout they share.
pub struct LightingPipelines {
    ctx: Context,
    /// The layout every scene shader shares: set 0 (push descriptors) and push constants.
    pub(crate) scene_layout: PipelineLayout,
    /// Where in set 0 each binding the scene passes push is.
    pub(super) bindings: SceneBindings,
    cache: HashMap<Bucket, Keyed>,
    /// The scene shaders as naga IR (in `SCENE_SHADERS` order), parsed on first use, for
    /// specialized pipelines.
    specializable: [OnceLock<Specializable>; SCENE_SHADERS.len()],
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
    /// The scene layout; the scene pipelines are made as frames need them.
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
            specializable: Default::default(),
        })
    }

    fn find(&self, key: &dyn ErasedKey, samples: u32) -> Option<&Pipeline> {
        let bucket = (key.as_any().type_id(), key.hash_code(), samples);
        self.cache
            .get(&bucket)?
            .iter()
            .find(|(k, _)| same_key(k.as_ref(), key))
            .map(|(_, p)| p)
    }

    /// A prepared pipeline.
    pub(super) fn get<K: PipelineKey>(
        &self,
        key: K,
        samples: u32,
    ) -> Result<&Pipeline, GraphError> {
        self.find(&key, samples)
            .ok_or_else(|| GraphError::OutOfOrder {
                what: format!("pipeline {key:?}"),
                detail: "it is made by preparing the frame".into(),
            })
    }

    /// Creates `key`'s pipeline for `samples` if it is not cached yet.
    pub(super) fn prepare(
        &mut self,
        key: impl PipelineKey,
        samples: u32,
    ) -> Result<(), GraphError> {
        self.prepare_all(vec![AnyKey::new(key)], samples)
    }

    /// Creates every pipeline of `keys` for `samples` that is not cached yet, several at a
    /// time: creating a pipeline is mostly the driver compiling its shaders (about 45 ms for a
    /// forward pipeline on lavapipe), and Vulkan lets threads do that concurrently.
    pub(super) fn prepare_all(
        &mut self,
        keys: Vec<AnyKey>,
        samples: u32,
    ) -> Result<(), GraphError> {
        let mut missing: Vec<(Box<dyn ErasedKey>, PipelineRecipe)> = Vec::new();
        for AnyKey(key) in keys {
            let new = self.find(key.as_ref(), samples).is_none()
                && !missing
                    .iter()
                    .any(|(m, _)| same_key(m.as_ref(), key.as_ref()));
            if new {
                let recipe = key.recipe();
                missing.push((key, recipe));
            }
        }
        if missing.is_empty() {
            return Ok(());
        }
        // Parse the specialized shaders once, before the threads need them.
        for (_, recipe) in missing.iter().filter(|(_, r)| r.constants.is_some()) {
            self.specializable(recipe.shader)?;
        }
        let start = std::time::Instant::now();
        let threads = std::thread::available_parallelism()
            .map_or(2, |n| n.get())
            .min(missing.len());
        // The costliest first (the big fragment shaders take lavapipe tens of milliseconds,
        // the small ones one or two), each thread taking the next one left: the longest
        // creations then run side by side.
        missing.sort_by_key(|(k, _)| std::cmp::Reverse(k.creation_cost()));
        let created = self.create_on_threads(&missing, samples, threads)?;
        let count = missing.len();
        for ((key, _), pipeline) in missing.into_iter().zip(created) {
            let bucket = (key.as_any().type_id(), key.hash_code(), samples);
            self.cache.entry(bucket).or_default().push((key, pipeline?));
        }
        tracing::debug!(
            "created {count} pipelines on {threads} threads in {:.1} ms",
            start.elapsed().as_secs_f64() * 1e3
        );
        Ok(())
    }

    /// Creates `jobs`' pipelines on `threads` threads; returns them in `jobs`' order.
    fn create_on_threads(
        &self,
        jobs: &[(Box<dyn ErasedKey>, PipelineRecipe)],
        samples: u32,
        threads: usize,
    ) -> Result<Vec<Result<Pipeline, GraphError>>, GraphError> {
        let next = std::sync::atomic::AtomicUsize::new(0);
        let next = &next;
        std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|_| {
                    scope.spawn(move || {
                        let mut made = Vec::new();
                        loop {
                            let n = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            let Some((key, recipe)) = jobs.get(n) else {
                                return made;
                            };
                            let start = std::time::Instant::now();
                            let name = format!("{} x{samples}", key.name());
                            made.push((n, self.create(&name, recipe, samples)));
                            tracing::trace!(
                                "pipeline {name} in {:.1} ms",
                                start.elapsed().as_secs_f64() * 1e3
                            );
                        }
                    })
                })
                .collect();
            let mut created: Vec<(usize, Result<Pipeline, GraphError>)> = Vec::new();
            for worker in workers {
                created.extend(worker.join().map_err(|_| GraphError::OutOfOrder {
                    what: "pipeline creation".into(),
                    detail: "a pipeline-creation thread panicked".into(),
                })?);
            }
            created.sort_by_key(|(n, _)| *n);
            Ok(created.into_iter().map(|(_, p)| p).collect())
        })
    }

    /// `shader` as naga IR, ready to specialize.
    fn specializable(&self, shader: &ShaderModule) -> Result<&Specializable, GraphError> {
        let index = SCENE_SHADERS
            .iter()
            .position(|s| s.name == shader.name)
            .ok_or_else(|| GraphError::BuiltinShader {
                shader: shader.name.to_string(),
                detail: "not a scene shader (pipelines.rs SCENE_SHADERS)".into(),
            })?;
        let cell = &self.specializable[index];
        if let Some(m) = cell.get() {
            return Ok(m);
        }
        let module = Specializable::builtin(&shader.name).map_err(shader_failed(shader))?;
        Ok(cell.get_or_init(|| module))
    }

    /// Builds `recipe` for `samples` samples.
    fn create(
        &self,
        name: &str,
        recipe: &PipelineRecipe,
        samples: u32,
    ) -> Result<Pipeline, GraphError> {
        let vs = entry(recipe.shader, recipe.vertex)?;
        let fs = recipe
            .fragment
            .map(|f| entry(recipe.shader, f))
            .transpose()?;
        // Specialized SPIR-V for the recipe's constants (the built-in module's reflection
        // still describes the inputs and bindings).
        let specialized = match &recipe.constants {
            Some(values) => {
                let module = self.specializable(recipe.shader)?;
                let failed = || shader_failed(recipe.shader);
                let vs_spirv = module
                    .spirv(Stage::Vertex, &vs.name, values)
                    .map_err(failed())?;
                let fs_spirv = fs
                    .map(|f| module.spirv(Stage::Fragment, &f.name, values))
                    .transpose()
                    .map_err(failed())?;
                Some((vs_spirv, fs_spirv))
            }
            None => None,
        };
        let (vertex, fragment) = match &specialized {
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
        let bindings = [vk::VertexInputBindingDescription {
            binding: 0,
            stride: MeshVertex::STRIDE,
            input_rate: vk::VertexInputRate::VERTEX,
        }];
        let attributes: Vec<_> = vs
            .vertex_inputs
            .iter()
            .filter_map(|v| MeshVertex::attribute(v.location))
            .collect();
        let (vertex_bindings, vertex_attributes): (&[_], &[_]) = if recipe.scene_vertices {
            (&bindings, &attributes)
        } else {
            (&[], &[])
        };
        let desc = GraphicsPipelineDesc {
            name,
            vertex,
            fragment,
            vertex_bindings,
            vertex_attributes,
            samples: sample_flags(if recipe.multisampled { samples } else { 1 }),
            ..recipe.state
        };
        Ok(Pipeline::graphics(&self.ctx, &self.scene_layout, &desc)?)
    }
}

/// Whether two erased keys are the same key (same type and equal).
fn same_key(a: &dyn ErasedKey, b: &dyn ErasedKey) -> bool {
    a.eq_dyn(b.as_any())
}

/// Reports a failure to specialize or translate the built-in `shader` again.
fn shader_failed(
    shader: &ShaderModule,
) -> impl FnOnce(ashlight_shaders::ShaderError) -> GraphError {
    let name = shader.name.to_string();
    move |e| GraphError::BuiltinShader {
        shader: name,
        detail: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    struct A(u32);
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    struct B(u32);

    fn recipe() -> PipelineRecipe {
        PipelineRecipe {
            shader: &builtin::FLOOR,
            vertex: "vs_main",
            fragment: None,
            constants: None,
            scene_vertices: true,
            multisampled: false,
            state: GraphicsPipelineDesc::default(),
        }
    }
    impl PipelineKey for A {
        fn recipe(&self) -> PipelineRecipe {
            recipe()
        }
    }
    impl PipelineKey for B {
        fn recipe(&self) -> PipelineRecipe {
            recipe()
        }
    }

    #[test]
    fn keys_are_the_same_only_with_the_same_type_and_value() {
        // Equal values of two pass's key types hash alike but are different pipelines.
        assert_eq!(hash_code(&A(1)), hash_code(&B(1)));
        assert!(!same_key(&A(1), &B(1)));
        assert!(!same_key(&A(1), &A(2)));
        assert!(same_key(&A(7), AnyKey::new(A(7)).0.as_ref()));
    }

    #[test]
    fn every_scene_shader_is_specializable_by_name() {
        for shader in SCENE_SHADERS {
            assert!(
                Specializable::builtin(&shader.name).is_ok(),
                "{}",
                shader.name
            );
        }
    }
}
