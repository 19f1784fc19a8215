//! The scene passes' pipelines: each pass describes its own (a [`PipelineKey`] of its own
//! type whose [`PipelineKey::recipe`] names the shader entry points and the fixed-function
//! state: `pipeline_recipe.rs`); this module builds them on demand, several at a time, and
//! caches them by key.
//! Every scene pipeline shares one layout: set 0 (push descriptors, the union of the scene
//! shaders' bindings) and one push-constant range.
//!
//! Renderers on one context can share the cache (`LightingRenderer::sharing_pipelines`):
//! a pipeline one of them makes serves all, and a renderer that needs a pipeline another is
//! making waits for it rather than making it again.

use super::pipeline_recipe::{AnyKey, ErasedKey, PipelineKey, PipelineRecipe};
use super::scene::MeshVertex;
use super::scene_bindings::SceneBindings;
use ash::vk;
use ashlight_device::{Context, GraphicsPipelineDesc, Pipeline, PipelineLayout, SetLayoutDesc};
use ashlight_graph::GraphError;
use ashlight_shaders::{builtin, EntryPoint, ShaderModule, Specializable, Stage};
use std::any::TypeId;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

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

/// Where a key's pipelines are: its type, its hash and the sample count (keys of equal hash
/// share the bucket and are told apart by comparing them).
type Bucket = (TypeId, u64, u32);

/// A pipeline made or being made: set once, by the renderer that makes it (a failure as its
/// message); renderers that need it meanwhile wait for it.
type Slot = Arc<OnceLock<Result<Arc<Pipeline>, String>>>;

/// The pipelines of one bucket, each with its key.
type Keyed = Vec<(Box<dyn ErasedKey>, Slot)>;

/// A pipeline to make: its name, recipe, cost rank and the slot it goes in.
struct Job {
    name: String,
    recipe: PipelineRecipe,
    cost: u32,
    slot: Slot,
}

/// Pipelines of the scene passes, and the layout they share.
pub struct LightingPipelines {
    ctx: Context,
    /// The layout every scene shader shares: set 0 (push descriptors) and push constants.
    pub(crate) scene_layout: PipelineLayout,
    /// Where in set 0 each binding the scene passes push is.
    pub(super) bindings: SceneBindings,
    cache: Mutex<HashMap<Bucket, Keyed>>,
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
            cache: Mutex::new(HashMap::new()),
            specializable: Default::default(),
        })
    }

    /// The cache, locked (a renderer that panicked holding it left nothing half-written:
    /// every change is one insertion or removal).
    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<Bucket, Keyed>> {
        self.cache
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn find(&self, key: &dyn ErasedKey, samples: u32) -> Option<Slot> {
        let bucket = (key.as_any().type_id(), key.hash_code(), samples);
        self.lock()
            .get(&bucket)?
            .iter()
            .find(|(k, _)| same_key(k.as_ref(), key))
            .map(|(_, slot)| slot.clone())
    }

    /// A prepared pipeline.
    pub(super) fn get<K: PipelineKey>(
        &self,
        key: K,
        samples: u32,
    ) -> Result<Arc<Pipeline>, GraphError> {
        match self.find(&key, samples).as_deref().and_then(OnceLock::get) {
            Some(Ok(pipeline)) => Ok(pipeline.clone()),
            _ => Err(GraphError::OutOfOrder {
                what: format!("pipeline {key:?}"),
                detail: "it is made by preparing the frame".into(),
            }),
        }
    }

    /// Creates `key`'s pipeline for `samples` if it is not cached yet.
    pub(super) fn prepare(&self, key: impl PipelineKey, samples: u32) -> Result<(), GraphError> {
        self.prepare_all(vec![AnyKey::new(key)], samples)
    }

    /// Creates every pipeline of `keys` for `samples` that is not cached yet, several at a
    /// time: creating a pipeline is mostly the driver compiling its shaders (about 30 ms for a
    /// forward pipeline on lavapipe), and Vulkan lets threads do that concurrently. Waits for
    /// those another renderer sharing the cache is making.
    pub(super) fn prepare_all(&self, keys: Vec<AnyKey>, samples: u32) -> Result<(), GraphError> {
        let (mut jobs, others) = self.claim(keys, samples);
        if !jobs.is_empty() {
            let start = std::time::Instant::now();
            let threads = std::thread::available_parallelism()
                .map_or(2, |n| n.get())
                .min(jobs.len());
            // The costliest first (the big fragment shaders take lavapipe tens of
            // milliseconds, the small ones one or two), each thread taking the next one left:
            // the longest creations then run side by side.
            jobs.sort_by_key(|j| std::cmp::Reverse(j.cost));
            let created = self.create_on_threads(&jobs, samples, threads);
            let count = jobs.len();
            let mut first_error = None;
            for (job, pipeline) in jobs.iter().zip(created) {
                let filled = match pipeline {
                    Ok(p) => Ok(Arc::new(p)),
                    Err(e) => {
                        let message = e.to_string();
                        first_error.get_or_insert(e);
                        // A later frame tries again.
                        self.forget(&job.slot);
                        Err(message)
                    }
                };
                // Only this renderer fills the slots it claimed.
                let _ = job.slot.set(filled);
            }
            if let Some(e) = first_error {
                return Err(e);
            }
            tracing::debug!(
                "created {count} pipelines on {threads} threads in {:.1} ms",
                start.elapsed().as_secs_f64() * 1e3
            );
        }
        for (name, slot) in others {
            if let Err(detail) = slot.wait() {
                return Err(GraphError::OutOfOrder {
                    what: format!("pipeline {name}"),
                    detail: format!("the renderer that made it failed: {detail}"),
                });
            }
        }
        Ok(())
    }

    /// Claims the slots of the pipelines of `keys` nobody has made or is making (the jobs
    /// this renderer does), and names those another renderer is making (to wait for).
    fn claim(&self, keys: Vec<AnyKey>, samples: u32) -> (Vec<Job>, Vec<(String, Slot)>) {
        let mut jobs = Vec::new();
        let mut others = Vec::new();
        let mut cache = self.lock();
        for AnyKey(key) in keys {
            let bucket = (key.as_any().type_id(), key.hash_code(), samples);
            let keyed = cache.entry(bucket).or_default();
            match keyed
                .iter()
                .find(|(k, _)| same_key(k.as_ref(), key.as_ref()))
            {
                Some((_, slot)) => {
                    let mine = jobs.iter().any(|j: &Job| Arc::ptr_eq(&j.slot, slot));
                    if slot.get().is_none() && !mine {
                        others.push((key.name(), slot.clone()));
                    }
                }
                None => {
                    let slot = Slot::default();
                    jobs.push(Job {
                        name: format!("{} x{samples}", key.name()),
                        recipe: key.recipe(),
                        cost: key.creation_cost(),
                        slot: slot.clone(),
                    });
                    keyed.push((key, slot));
                }
            }
        }
        (jobs, others)
    }

    /// How many pipelines have been made (all the renderers sharing the cache together).
    pub(super) fn made(&self) -> usize {
        self.lock()
            .values()
            .flatten()
            .filter(|(_, slot)| matches!(slot.get(), Some(Ok(_))))
            .count()
    }

    /// Removes the cache entry of `slot` (its pipeline failed to be made).
    fn forget(&self, slot: &Slot) {
        for keyed in self.lock().values_mut() {
            keyed.retain(|(_, s)| !Arc::ptr_eq(s, slot));
        }
    }

    /// Creates `jobs`' pipelines on `threads` threads; returns them in `jobs`' order.
    fn create_on_threads(
        &self,
        jobs: &[Job],
        samples: u32,
        threads: usize,
    ) -> Vec<Result<Pipeline, GraphError>> {
        // Parse the specialized shaders once, before the threads need them (a failure is
        // then each such job's).
        for job in jobs.iter().filter(|j| j.recipe.constants.is_some()) {
            if let Err(e) = self.specializable(job.recipe.shader) {
                return jobs.iter().map(|_| Err(shader_error_again(&e))).collect();
            }
        }
        let next = std::sync::atomic::AtomicUsize::new(0);
        let next = &next;
        let mut created: Vec<Option<Result<Pipeline, GraphError>>> =
            jobs.iter().map(|_| None).collect();
        std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|_| {
                    scope.spawn(move || {
                        let mut made = Vec::new();
                        loop {
                            let n = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            let Some(job) = jobs.get(n) else {
                                return made;
                            };
                            let start = std::time::Instant::now();
                            made.push((n, self.create(&job.name, &job.recipe, samples)));
                            tracing::trace!(
                                "pipeline {} in {:.1} ms",
                                job.name,
                                start.elapsed().as_secs_f64() * 1e3
                            );
                        }
                    })
                })
                .collect();
            for made in workers.into_iter().filter_map(|w| w.join().ok()) {
                for (n, pipeline) in made {
                    created[n] = Some(pipeline);
                }
            }
        });
        // A thread that panicked made none of its jobs.
        created
            .into_iter()
            .map(|p| {
                p.unwrap_or_else(|| {
                    Err(GraphError::OutOfOrder {
                        what: "pipeline creation".into(),
                        detail: "a pipeline-creation thread panicked".into(),
                    })
                })
            })
            .collect()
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

/// A built-in shader's failure, for each job that needed the shader.
fn shader_error_again(e: &GraphError) -> GraphError {
    match e {
        GraphError::BuiltinShader { shader, detail } => GraphError::BuiltinShader {
            shader: shader.clone(),
            detail: detail.clone(),
        },
        other => GraphError::OutOfOrder {
            what: "a built-in shader".into(),
            detail: other.to_string(),
        },
    }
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
    use crate::pipeline_recipe::hash_code;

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
