//! The lighting renderer: the one place a lit frame is composed from its passes. It plans
//! the frame on the CPU (`prepare_frame`), makes the pipelines the frame binds, and adds the
//! passes to a graph in order — shadow maps, then forward lighting (with planar shadows and
//! the skybox inside it) and the MSAA resolve, or deferred shading — and the tone map. Each
//! pass lives in a file of its own and knows nothing of the others.

use super::aov::AovPipeline;
use super::camera::Camera;
use super::debug_normals::DebugNormalsPipeline;
use super::deferred;
use super::deform::Deformation;
use super::draw::sample_count;
use super::floor::FloorPipeline;
use super::forward::{self, ForwardStep};
use super::forward_draw::forward_kind;
use super::frame_plan::{gpu_frame, PreparedFrame};
use super::frame_resources::{EnvironmentSetup, FrameResources};
use super::gpu_types::{GpuLight, MAX_LIGHTS};
use super::image_pass::Average;
use super::lights::LightDesc;
use super::pipeline_recipe::AnyKey;
use super::scene::{GpuScene, ObjectPose, SceneInput, SceneLayout};
use super::scene_set::SceneSet;
use super::screen::{ndc_bounds, NdcBounds};
use super::settings::LightingSettings;
use super::shadow_map::ShadowDepthPipeline;
use super::shadow_map::{self, ShadowCache, ShadowPlan};
use super::shadow_projection::PlanarPipeline;
use super::skybox::SkyboxPipeline;
use super::specialization::FrameConstants;
use super::tonemap::{self, DrawnRegion, TonemapOutput, TonemapParams};
use super::{aov, debug_normals, floor, image_pass, shadow_projection, skybox, AovTargets};
use crate::textures::EnvironmentMaps;
use ash::vk;
use ashlight_device::Context;
use ashlight_graph::Graph;
use ashlight_graph::GraphError;
use ashlight_graph::{Handle, Image};
use std::sync::Arc;

/// What a frame's passes produce.
#[derive(Clone, Copy, Debug)]
pub struct FrameTargets {
    /// Linear HDR radiance (resolved when multisampled): what EXR output reads.
    pub hdr: Handle<Image>,
    /// Tone-mapped, sRGB-encoded 8-bit colour.
    pub ldr: Handle<Image>,
}

/// The lighting renderer: the passes' resources (pipelines, samplers, one frame-uniform
/// buffer per frame in flight) and the shadow maps it keeps between frames.
pub struct LightingRenderer {
    resources: FrameResources,
    /// The shadow maps, kept for frames that would draw them the same (shadow_map.rs).
    shadow_cache: ShadowCache,
    /// The deformation pass's pipeline and pose buffers (deform.rs).
    deformation: Deformation,
}

impl LightingRenderer {
    /// A renderer for a ring of `frames_in_flight` frames.
    pub fn new(ctx: &Context, frames_in_flight: usize) -> Result<Self, GraphError> {
        Ok(Self {
            resources: FrameResources::new(ctx, frames_in_flight, None)?,
            shadow_cache: ShadowCache::new(frames_in_flight),
            deformation: Deformation::default(),
        })
    }

    /// Another renderer on this one's context for a ring of `frames_in_flight` frames that
    /// shares its pipelines: what either makes, both use; neither makes one the other is
    /// making. Renderers that draw on several threads at once (a test suite's jobs) then
    /// compile each pipeline once between them. Everything else is its own.
    pub fn sharing_pipelines(&self, frames_in_flight: usize) -> Result<Self, GraphError> {
        let ctx = &self.resources.ctx;
        let shared = Some(self.resources.pipelines.clone());
        Ok(Self {
            resources: FrameResources::new(ctx, frames_in_flight, shared)?,
            shadow_cache: ShadowCache::new(frames_in_flight),
            deformation: Deformation::default(),
        })
    }

    /// How many scene pipelines it (with the renderers it shares them with) has made.
    pub fn pipelines_made(&self) -> usize {
        self.resources.pipelines.made()
    }

    /// Tells the renderer that the last frame it added passes for in frame slot `slot` has
    /// finished on the GPU. Until then that frame's shadow maps are not reused; a caller
    /// that never says so gets every frame's shadow maps drawn.
    pub fn frame_finished(&self, slot: usize) {
        self.shadow_cache.frame_finished(slot);
    }

    /// Makes the next frames draw their shadow maps even if the last finished frame drew the
    /// same (benchmarks measure both kinds of frame; a frame recorded but never run must
    /// not count).
    pub fn redraw_shadow_maps(&self) {
        self.shadow_cache.forget(false);
    }

    /// Frees the kept shadow-map images (the next frames make and draw them anew).
    pub fn release_shadow_maps(&self) {
        self.shadow_cache.forget(true);
    }

    /// Lights later frames with an environment map (image-based lighting for Cook-Torrance
    /// and the glTF BRDF, a mirror term for Phong materials), scaled by `intensity`, and
    /// draws it as the background when `background` is set. `None` removes it.
    pub fn set_environment(
        &mut self,
        maps: Option<Arc<EnvironmentMaps>>,
        intensity: f32,
        background: bool,
    ) {
        self.resources.environment = maps.map(|maps| EnvironmentSetup {
            maps,
            intensity,
            background,
        });
    }

    /// Works out the frame on the CPU (lights in view space, shadow cameras), writes frame
    /// slot `slot`'s uniforms (its previous frame must have finished) and creates the
    /// pipelines the settings need. It needs only the scene's layout (a [`GpuScene`]
    /// dereferences to one), so it can run while [`super::PendingScene::upload`] does.
    pub fn prepare_frame(
        &mut self,
        slot: usize,
        extent: vk::Extent2D,
        scene: &SceneLayout,
        camera: &Camera,
        lights: &[LightDesc],
        settings: &LightingSettings,
    ) -> Result<PreparedFrame, GraphError> {
        if lights.len() > MAX_LIGHTS {
            return Err(GraphError::Scene {
                detail: format!(
                    "{} lights; at most {MAX_LIGHTS} are supported",
                    lights.len()
                ),
            });
        }
        let view = camera.view_from_world;
        let world_from_view = view.inverse();
        let mut gpu_lights = [bytemuck::Zeroable::zeroed(); MAX_LIGHTS];
        let mut shadow = ShadowPlan::new(&settings.shadows);
        for (i, light) in lights.iter().enumerate() {
            let gpu: &mut GpuLight = &mut gpu_lights[i];
            *gpu = light.to_gpu(&view);
            if light.casts_shadows && settings.shadows.techniques.maps {
                shadow.add_light(i, light, scene, world_from_view, gpu);
            }
        }
        let planar_lights = shadow_projection::planar_lights(lights, settings);
        let environment = self.resources.environment.as_ref();
        let frame = gpu_frame(camera, settings, (gpu_lights, lights.len()), environment);
        let forward = FrameConstants::of(&frame);
        let deferred =
            deferred::possible(&self.resources, settings, scene, !planar_lights.is_empty());
        let draw_bounds: Arc<[NdcBounds]> = ndc_bounds(&scene.draws, camera.clip_from_view * view);
        // Estimated over the whole target (a viewport set later keeps the frame's pipelines).
        let whole = vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent,
        };
        let surface_passes = deferred::frame_surface_passes(scene, &draw_bounds, whole);
        let prepared = PreparedFrame {
            slot: self.resources.slot(slot),
            extent,
            settings: *settings,
            shadow,
            planar_lights,
            viewport: None,
            view_from_world: view,
            draw_bounds,
            surface_passes,
            forward,
            deferred,
        };
        self.prepare_pipelines(&prepared, scene)?;
        self.resources.write_frame(slot, &frame)?;
        Ok(prepared)
    }

    /// Creates every pipeline `frame` binds (and deferred shading's blank overlay).
    fn prepare_pipelines(
        &mut self,
        frame: &PreparedFrame,
        scene: &SceneLayout,
    ) -> Result<(), GraphError> {
        let settings = &frame.settings;
        let samples = sample_count(settings);
        let mut kinds = Vec::new();
        if !frame.shadow.jobs.is_empty() {
            self.resources.pipelines.prepare(ShadowDepthPipeline, 1)?;
        }
        if !frame.planar_lights.is_empty() {
            kinds.push(AnyKey::new(PlanarPipeline));
        }
        if self.resources.background() {
            kinds.push(AnyKey::new(SkyboxPipeline));
        }
        if frame.deferred {
            deferred::prepare(&mut self.resources, scene, samples)?;
            kinds.extend(deferred::pipelines(
                settings,
                frame.forward,
                scene,
                frame.surface_passes,
            ));
        } else {
            kinds.extend(
                (0..scene.draws.len())
                    .map(|i| AnyKey::new(forward_kind(settings, frame.forward, scene, i, false))),
            );
        }
        self.resources.pipelines.prepare_all(kinds, samples)
    }

    /// Writes `frame`'s pose of `scene`'s deformable draws (`poses` per draw; `None` or
    /// missing: the rest pose) for [`LightingRenderer::add_deformation`], and makes its
    /// pipeline on first use. The frame's shadow maps are then kept only for frames of the
    /// same pose. Does nothing for a scene without deformable draws.
    pub fn prepare_deformation(
        &mut self,
        frame: &mut PreparedFrame,
        scene: &GpuScene,
        poses: &[Option<&ObjectPose>],
    ) -> Result<(), GraphError> {
        let ctx = &self.resources.ctx;
        frame.shadow.pose = self.deformation.prepare(ctx, frame.slot, scene, poses)?;
        Ok(())
    }

    /// Adds the deformation pass (deform.rs) when `scene` has deformable draws: their
    /// vertices skinned and morphed into the scene's vertex buffer, as
    /// [`LightingRenderer::prepare_deformation`] posed them. Returns the scene as this frame's
    /// passes read it — what [`LightingRenderer::add_lighting`], `add_aovs` and the others
    /// take to draw the posed vertices.
    pub fn add_deformation<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: &'a GpuScene,
    ) -> SceneInput<'a> {
        let ctx = &self.resources.ctx;
        self.deformation.add(ctx, graph, frame.slot, scene)
    }

    /// Adds the frame's passes to `graph`, tone map included; returns the HDR and
    /// tone-mapped images.
    pub fn add_passes<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: impl Into<SceneInput<'a>>,
    ) -> Result<FrameTargets, GraphError> {
        let scene = scene.into();
        let hdr = self.add_lighting(graph, frame, scene)?;
        let s = &frame.settings;
        let params = TonemapParams {
            operator: s.tonemap,
            exposure_ev: s.exposure_ev,
            output: TonemapOutput::Unorm8,
            unpremultiply: false,
            drawn: self.drawn_region(frame, &scene),
        };
        let ldr = self.add_tonemap(graph, hdr, frame.extent, params);
        Ok(FrameTargets { hdr, ldr })
    }

    /// Adds the shadow and lighting passes; returns the linear HDR image (resolved when
    /// multisampled).
    pub fn add_lighting<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: impl Into<SceneInput<'a>>,
    ) -> Result<Handle<Image>, GraphError> {
        let scene = scene.into();
        let r = &self.resources;
        let shadow = shadow_map::add(
            r,
            &self.shadow_cache,
            graph,
            (&frame.shadow, frame.slot),
            scene,
        )?;
        if frame.deferred {
            return Ok(deferred::add(graph, r, frame, scene, shadow));
        }
        let samples = sample_count(&frame.settings);
        let set = SceneSet::graphics(r, scene.scene(), frame.slot);
        let mut steps: Vec<ForwardStep<'a>> = Vec::new();
        if !frame.planar_lights.is_empty() {
            let (settings, planar) = (frame.settings, frame.planar_lights.clone());
            steps.push(Box::new(move |pc| {
                shadow_projection::record(pc, set, &settings, &planar, samples)
            }));
        }
        if r.background() {
            let viewport = frame.viewport;
            steps.push(Box::new(move |pc| {
                skybox::record(pc, set, samples, viewport)
            }));
        }
        let hdr = forward::add(graph, r, frame, scene, shadow, steps);
        if samples == 1 {
            return Ok(hdr);
        }
        debug_assert_eq!(samples, 4, "resolve.wgsl averages exactly 4 samples");
        Ok(image_pass::average(
            graph,
            r,
            hdr,
            (Average::Resolve, frame.extent),
        ))
    }

    /// Creates the pipeline of [`LightingRenderer::add_floor`] for `samples` samples.
    pub fn prepare_floor(&mut self, samples: u32) -> Result<(), GraphError> {
        self.resources.pipelines.prepare(FloorPipeline, samples)
    }

    /// Adds the benchmarks' floor pass (floor.rs): the frame's geometry from its camera with
    /// depth testing and a constant colour only. Returns the colour image. Call
    /// [`LightingRenderer::prepare_floor`] first.
    pub fn add_floor<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: impl Into<SceneInput<'a>>,
    ) -> Result<Handle<Image>, GraphError> {
        Ok(floor::add(graph, &self.resources, frame, scene.into()))
    }

    /// Creates the pipeline of [`LightingRenderer::add_aovs`].
    pub fn prepare_aovs(&mut self) -> Result<(), GraphError> {
        self.resources.pipelines.prepare(AovPipeline, 1)
    }

    /// Adds the auxiliary-output pass (aov.rs, one sample per pixel): linear view-space
    /// depth (0 for background), world normal, diffuse albedo and draw index + 1 (0 for
    /// background). Call [`LightingRenderer::prepare_aovs`] first.
    pub fn add_aovs<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: impl Into<SceneInput<'a>>,
    ) -> Result<AovTargets, GraphError> {
        Ok(aov::add(graph, &self.resources, frame, scene.into()))
    }

    /// Creates the pipeline of [`LightingRenderer::add_debug_normals`].
    pub fn prepare_debug_normals(&mut self) -> Result<(), GraphError> {
        self.resources.pipelines.prepare(DebugNormalsPipeline, 1)
    }

    /// Adds the debug-normals pass (debug_normals.rs): view-space normals as colour,
    /// `R8G8B8A8_UNORM`, one sample per pixel. Call
    /// [`LightingRenderer::prepare_debug_normals`] first.
    pub fn add_debug_normals<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: impl Into<SceneInput<'a>>,
    ) -> Handle<Image> {
        debug_normals::add(graph, &self.resources, frame, scene.into())
    }

    /// Adds a compute pass averaging blocks of `hdr` into an image of size `small`
    /// (supersampling's resolve: `hdr` is a whole multiple of it, the factor); returns the
    /// smaller image.
    pub fn add_downsample<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        hdr: Handle<Image>,
        small: vk::Extent2D,
    ) -> Handle<Image> {
        image_pass::average(graph, &self.resources, hdr, (Average::Downsample, small))
    }

    /// The region of `frame`'s HDR image its draws can cover (their projected bounds, one
    /// pixel wider, within the viewport); every other texel holds the clear colour. `None`
    /// when the background is drawn too (an environment map shown behind the scene).
    pub fn drawn_region(&self, frame: &PreparedFrame, scene: &GpuScene) -> Option<DrawnRegion> {
        tonemap::drawn_region(&self.resources, frame, scene)
    }

    /// Adds the tone-map compute pass (tonemap.rs): `hdr` (linear) scaled by 2^EV, mapped,
    /// clamped and sRGB-encoded into a new image of `extent` — with a
    /// [`TonemapParams::drawn`] region, a clear to the mapped background and the shader over
    /// the region only.
    pub fn add_tonemap<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        hdr: Handle<Image>,
        extent: vk::Extent2D,
        params: TonemapParams,
    ) -> Handle<Image> {
        tonemap::add(graph, &self.resources, (hdr, extent), params)
    }
}
