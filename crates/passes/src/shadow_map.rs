//! The frame's shadow maps (docs/equations.md S2.2): one depth pass per 2D layer (directional and
//! spot lights) or cube face (point lights), into two images the renderer keeps from frame
//! to frame. A frame whose shadow maps would come out as the last finished frame's — the
//! same uploaded scene, the same light cameras, map size and depth bias — samples those
//! and draws none: a static scene under static lights draws its shadow maps once, as a
//! viewer orbiting the camera or a host rendering frame after frame does. Each frame slot
//! has images of its own.

use super::draw::{draw_indexed, first_level};
use super::formats::SHADOW_FORMAT;
use super::frame_resources::FrameResources;
use super::gpu_types::GpuLight;
use super::lights::{directional_shadow, point_shadow, spot_shadow, LightDesc, LightKind};
use super::pipeline_recipe::{depth_test, PipelineKey, PipelineRecipe};
use super::scene::{GpuScene, SceneInput, SceneLayout};
use super::scene_set::SceneSet;
use super::settings::ShadowSettings;
use ash::vk;
use ashlight_device::{
    Access, Context, DepthBias, GraphicsPipelineDesc, ImageDesc, ImageKind, ShaderStages,
};
use ashlight_graph::GraphError;
use ashlight_graph::PassContext;
use ashlight_graph::{Graph, LoadOp, PassKind};
use ashlight_graph::{Handle, Image};
use ashlight_graph::{PersistentImages, PersistentRequest};
use ashlight_shaders::builtin;
use glam::Mat4;

/// A shadow map a light renders, planned on the CPU.
#[derive(Clone, Debug)]
pub(super) struct ShadowJob {
    pub(super) name: String,
    /// Layers of the 2D array, or cube faces (layer = 6·cube + face).
    pub(super) layers: Vec<(u32, Mat4)>,
    pub(super) cube: bool,
}

/// A frame's shadow maps: what each light draws, and how many layers and cubes they take.
#[derive(Clone, Debug, Default)]
pub(super) struct ShadowPlan {
    pub(super) jobs: Vec<ShadowJob>,
    pub(super) layers_2d: u32,
    pub(super) cubes: u32,
    /// The map size and depth bias (constant, slope) they are drawn with.
    pub(super) map_size: u32,
    pub(super) bias: (f32, f32),
    /// A hash of the pose of the scene's deformable draws (0: none deform): maps drawn of
    /// one pose are kept only for frames of the same pose.
    pub(super) pose: u64,
}

impl ShadowPlan {
    /// An empty plan for maps of `shadows`' size and bias.
    pub(super) fn new(shadows: &ShadowSettings) -> Self {
        Self {
            map_size: shadows.map_size,
            bias: (shadows.bias_constant, shadows.bias_slope),
            ..Self::default()
        }
    }

    /// Plans light `i`'s shadow map (a 2D layer for directional and spot lights, a cube for
    /// point lights) fitted to the scene's bounds, and writes where it samples it into `gpu`:
    /// the layer or cube index, the depth range, the texel size and `shadow_from_view`.
    pub(super) fn add_light(
        &mut self,
        i: usize,
        light: &LightDesc,
        scene: &SceneLayout,
        world_from_view: Mat4,
        gpu: &mut GpuLight,
    ) {
        let size = self.map_size;
        let (camera, layers, cube) = match light.kind {
            LightKind::Directional { direction } => {
                let c = directional_shadow(direction, &scene.bounds, size);
                (c, vec![(self.layers_2d, c.clip_from_world)], false)
            }
            LightKind::Spot {
                position,
                axis,
                cutoff,
                ..
            } => {
                let c = spot_shadow(position, axis, cutoff, &scene.bounds, size);
                (c, vec![(self.layers_2d, c.clip_from_world)], false)
            }
            LightKind::Point { position } => {
                let (faces, c) = point_shadow(position, &scene.bounds, size);
                let layers = faces
                    .iter()
                    .enumerate()
                    .map(|(f, m)| (6 * self.cubes + f as u32, *m))
                    .collect();
                (c, layers, true)
            }
        };
        let counter = if cube {
            &mut self.cubes
        } else {
            &mut self.layers_2d
        };
        gpu.shadow_kind = if cube { 2.0 } else { 1.0 };
        gpu.shadow_layer = *counter as f32;
        gpu.shadow_near = camera.near;
        gpu.shadow_far = camera.far;
        gpu.shadow_texel = camera.texel;
        gpu.shadow_from_view = (camera.clip_from_world * world_from_view).to_cols_array_2d();
        *counter += 1;
        self.jobs.push(ShadowJob {
            name: format!("shadow map {i}"),
            layers,
            cube,
        });
    }
}

/// How the lighting passes leave and find the shadow maps.
const SAMPLED: Access = Access::DepthSampledRead(ShaderStages::GRAPHICS);

/// What a frame's shadow maps depend on besides the images' shape (compared apart): equal
/// keys draw identical maps into images of one shape.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct ShadowKey {
    /// [`GpuScene::id`]: the casters, where they are, which cast.
    scene: u64,
    map_size: u32,
    /// [`ShadowPlan::pose`].
    pose: u64,
    /// The depth bias (constant, slope), as bits.
    bias: [u32; 2],
    /// Per job: cube or not, and its layers.
    jobs: Vec<(bool, Vec<LayerKey>)>,
}

/// A layer (or cube face) with its clip-from-world matrix, as bits.
type LayerKey = (u32, [u32; 16]);

impl ShadowKey {
    fn of(plan: &ShadowPlan, scene: &GpuScene) -> Self {
        let layer_bits =
            |(layer, m): &(u32, glam::Mat4)| (*layer, m.to_cols_array().map(f32::to_bits));
        Self {
            scene: scene.id(),
            map_size: plan.map_size,
            pose: plan.pose,
            bias: [plan.bias.0.to_bits(), plan.bias.1.to_bits()],
            jobs: plan
                .jobs
                .iter()
                .map(|j| (j.cube, j.layers.iter().map(layer_bits).collect()))
                .collect(),
        }
    }
}

/// The kept shadow maps (docs/architecture.md: the graph's persistent images): per frame
/// slot, the 2D map array and the cube array, and what they hold.
pub(super) type ShadowCache = PersistentImages<ShadowKey, (u32, u32, u32)>;

/// The 2D map array and the cube array for `(map size, 2D layers, cubes)` (edge 1 and one
/// layer or cube where no light uses them).
fn shadow_images(
    ctx: &Context,
    (size, layers_2d, cubes): (u32, u32, u32),
) -> Result<Vec<ashlight_device::Image>, GraphError> {
    let edge = |used: u32| if used > 0 { size } else { 1 };
    let image = |name: &str, used: u32, layers: u32, kind| {
        ashlight_device::Image::new(
            ctx,
            &ImageDesc {
                array_layers: layers,
                kind,
                ..ImageDesc::d2(
                    name,
                    SHADOW_FORMAT,
                    edge(used),
                    edge(used),
                    vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
                        | vk::ImageUsageFlags::SAMPLED
                        | vk::ImageUsageFlags::TRANSFER_DST,
                )
            },
        )
    };
    Ok(vec![
        image(
            "shadow maps",
            layers_2d,
            layers_2d.max(1),
            ImageKind::D2Array,
        )?,
        image(
            "shadow cubes",
            cubes,
            6 * cubes.max(1),
            ImageKind::CubeArray,
        )?,
    ])
}

/// Adds the frame's shadow passes (none when the last finished frame of its slot drew the
/// same maps); returns the 2D map array and the cube array, ready to be sampled. Errors
/// when `graph` already has this slot's shadow maps (one lit frame per graph and slot).
pub(super) fn add<'a>(
    resources: &'a FrameResources,
    cache: &ShadowCache,
    graph: &mut Graph<'a>,
    (plan, slot): (&ShadowPlan, usize),
    input: SceneInput<'a>,
) -> Result<(Handle<Image>, Handle<Image>), GraphError> {
    let scene = input.scene();
    let key = ShadowKey::of(plan, scene);
    // The images' shape is not part of the key: new images hold nothing to reuse.
    let shape = (key.map_size, plan.layers_2d, plan.cubes);
    let request = PersistentRequest {
        slot,
        key,
        shape,
        access: SAMPLED,
    };
    let kept = graph.import_persistent(cache, request, || shadow_images(&resources.ctx, shape))?;
    let (mut maps, mut cubes) = (kept.images[0], kept.images[1]);
    if kept.kept {
        tracing::trace!("shadow maps unchanged: the last frame's are sampled");
        return Ok((maps, cubes));
    }
    let set = SceneSet::graphics(resources, scene, 0);
    for job in &plan.jobs {
        add_job(graph, job, (set, input), plan.bias, (&mut maps, &mut cubes));
    }
    // Images no light renders into still get defined contents (depth 1: lit).
    for (used, target, name) in [
        (plan.layers_2d, &mut maps, "clear shadow maps"),
        (plan.cubes, &mut cubes, "clear shadow cubes"),
    ] {
        if used == 0 {
            *target = add_clear(graph, name, *target);
        }
    }
    Ok((maps, cubes))
}

/// One light's shadow passes, one per layer or face.
fn add_job<'a>(
    graph: &mut Graph<'a>,
    job: &ShadowJob,
    (set, input): (SceneSet<'a>, SceneInput<'a>),
    bias: (f32, f32),
    (maps, cubes): (&mut Handle<Image>, &mut Handle<Image>),
) {
    for (layer, clip_from_world) in &job.layers {
        let target = if job.cube { &mut *cubes } else { &mut *maps };
        let mut pass = graph.add_pass(&format!("{} layer {layer}", job.name), PassKind::Graphics);
        input.declare_reads(&mut pass);
        *target = pass.depth_attachment_layer(*target, *layer, LoadOp::Clear((1.0, 0)));
        let clip_from_world = *clip_from_world;
        pass.execute(move |pc| record(pc, set, clip_from_world, bias));
    }
}

/// The shadow passes' pipeline (shadow_depth.wgsl): depth only, with a dynamic bias.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct ShadowDepthPipeline;

impl PipelineKey for ShadowDepthPipeline {
    fn recipe(&self) -> PipelineRecipe {
        PipelineRecipe {
            fragment: None,
            multisampled: false,
            ..PipelineRecipe::scene(
                &builtin::SHADOW_DEPTH,
                GraphicsPipelineDesc {
                    depth: depth_test(vk::CompareOp::LESS_OR_EQUAL, true),
                    depth_bias: Some(DepthBias {
                        constant: 0.0,
                        slope: 0.0,
                    }),
                    depth_format: Some(SHADOW_FORMAT),
                    extra_dynamic_states: &[vk::DynamicState::DEPTH_BIAS],
                    ..Default::default()
                },
            )
        }
    }
}

/// Draws the shadow casters' depth from a light camera (shadow_depth.wgsl), with the depth
/// bias (constant, slope).
fn record(
    pc: &mut PassContext<'_>,
    set: SceneSet<'_>,
    clip_from_world: Mat4,
    bias: (f32, f32),
) -> Result<(), GraphError> {
    let pipeline = set.resources.pipelines.get(ShadowDepthPipeline, 1)?;
    let d = pc.device();
    // SAFETY: recording inside a shadow pass; the depth-bias values are dynamic.
    unsafe {
        d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw());
        d.cmd_set_depth_bias(pc.cmd, bias.0, 0.0, bias.1);
    }
    set.bind(pc, None)?;
    for (_, draw) in set.scene.triangle_draws().filter(|(_, d)| d.casts_shadows) {
        let clip_from_local = clip_from_world * draw.world;
        set.push_constants(pc, bytemuck::cast_slice(&clip_from_local.to_cols_array()));
        draw_indexed(pc, draw);
    }
    Ok(())
}

/// Clears every layer of `target` to depth 1.
fn add_clear(graph: &mut Graph<'_>, name: &str, target: Handle<Image>) -> Handle<Image> {
    let mut pass = graph.add_pass(name, PassKind::Compute);
    let h = pass.transfer_dst(target);
    pass.execute(move |pc| {
        let image = pc.image(h)?;
        let range = first_level(vk::ImageAspectFlags::DEPTH, vk::REMAINING_ARRAY_LAYERS);
        // SAFETY: the image is in TRANSFER_DST_OPTIMAL (the pass declared it).
        unsafe {
            pc.device().cmd_clear_depth_stencil_image(
                pc.cmd,
                image.image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
                &[range],
            )
        };
        Ok(())
    });
    h
}
