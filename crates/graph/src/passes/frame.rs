//! One lit frame as explicit graph passes: shadow maps (2D layers for directional and spot
//! lights, cube faces for point lights), forward lighting with planar projected shadows and
//! optional MSAA resolve, and the tone-map compute pass.

use super::deferred::{deferred_pipelines, frame_surface_passes};
use super::gpu_types::{GpuFrame, GpuLight, GpuMaterial, MAX_LIGHTS};
use super::lights::{
    directional_shadow, planar_shadow_allowed, planar_shadow_matrix, point_shadow, spot_shadow,
    LightDesc, LightKind,
};
use super::pipelines::{
    LightingPipelines, PipelineKind, AOV_DEPTH_FORMAT, AOV_FORMATS, DEPTH_FORMAT, HDR_FORMAT,
};
use super::scene::{DrawItem, GpuScene, SceneLayout};
use super::screen::{ndc_bounds, NdcBounds};
use super::settings::LightingSettings;
use super::shadow_maps::ShadowCache;
use super::specialization::{ForwardConstants, FrameConstants};
use super::tonemap::{TonemapOutput, TonemapParams};
use crate::error::GraphError;
use crate::graph::{Graph, LoadOp, PassKind};
use crate::handle::{Handle, Image};
use crate::pass_context::PassContext;
use crate::resource::ImageInfo;
use crate::textures::{EnvironmentMaps, TextureBinding};
use ash::vk;
use ashlight_device::{
    Buffer, BufferDesc, Context, ImageKind, MemoryLocation, Sampler, SamplerDesc, ShaderStages,
};
use glam::{Mat4, Vec3, Vec4};
use std::sync::Arc;

/// The camera of a frame, in ashlight's Vulkan convention.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World → view (LookAt).
    pub view_from_world: Mat4,
    /// View → clip (`P_vk`).
    pub clip_from_view: Mat4,
}

impl Camera {
    /// A perspective camera at `eye` looking at `target`.
    pub fn perspective(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y: f32,
        aspect: f32,
        near: f32,
        far: f32,
    ) -> Self {
        Self {
            view_from_world: ashlight_shaders::convention::look_at(eye, target, up),
            clip_from_view: ashlight_shaders::convention::perspective(fov_y, aspect, near, far),
        }
    }

    /// An orthographic camera at `eye` looking at `target`, seeing `[l, r] × [b, t]`.
    #[allow(clippy::too_many_arguments)]
    pub fn orthographic(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        l: f32,
        r: f32,
        b: f32,
        t: f32,
        near: f32,
        far: f32,
    ) -> Self {
        Self {
            view_from_world: ashlight_shaders::convention::look_at(eye, target, up),
            clip_from_view: ashlight_shaders::convention::orthographic(l, r, b, t, near, far),
        }
    }
}

/// What a frame's passes produce.
#[derive(Clone, Copy, Debug)]
pub struct FrameTargets {
    /// Linear HDR radiance (resolved when multisampled): what EXR output reads.
    pub hdr: Handle<Image>,
    /// Tone-mapped, sRGB-encoded 8-bit colour.
    pub ldr: Handle<Image>,
}

/// A shadow map a light renders, prepared on the CPU.
#[derive(Clone, Debug)]
pub(super) struct ShadowJob {
    pub(super) name: String,
    /// Layers of the 2D array, or cube faces (layer = 6·cube + face).
    pub(super) layers: Vec<(u32, Mat4)>,
    pub(super) cube: bool,
}

/// Everything `prepare_frame` worked out for `add_passes`.
pub struct PreparedFrame {
    pub(super) slot: usize,
    pub(super) extent: vk::Extent2D,
    pub(super) settings: LightingSettings,
    pub(super) shadow_jobs: Vec<ShadowJob>,
    pub(super) layers_2d: u32,
    pub(super) cubes: u32,
    /// Homogeneous vectors of the planar-shadow lights.
    planar_lights: Vec<Vec4>,
    /// A sub-rectangle to render into (letterboxing); `None`: the whole target.
    pub(super) viewport: Option<vk::Rect2D>,
    /// The camera's view matrix (blended draws are sorted by view depth).
    pub(super) view_from_world: Mat4,
    /// Where each draw's bounding box projects to under the camera (once per frame; see
    /// `screen.rs`).
    pub(super) draw_bounds: Arc<[NdcBounds]>,
    /// The passes each deferred shading group takes (deferred.rs `surface_passes`; its
    /// pipelines are made for it).
    pub(super) surface_passes: u32,
    /// What the frame fixes in the forward shaders.
    pub(super) forward: FrameConstants,
    /// Shaded deferred from a visibility buffer (deferred.rs) rather than forward.
    pub(super) deferred: bool,
}

impl PreparedFrame {
    /// The frame slot it was prepared for.
    pub fn slot(&self) -> usize {
        self.slot
    }

    /// Renders into `rect` only (the rest keeps the background): a camera whose aspect ratio
    /// differs from the output's is letterboxed, not stretched.
    pub fn set_viewport(&mut self, rect: vk::Rect2D) {
        self.viewport = Some(rect);
    }

    /// The rectangle it renders into: its viewport, or the whole target.
    pub(super) fn viewport_rect(&self) -> vk::Rect2D {
        self.viewport.unwrap_or(vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent: self.extent,
        })
    }

    /// Whether the frame is shaded once per pixel and surface from a visibility buffer
    /// (multisampled frames the deferred path covers; see `LightingSettings::msaa_shading`)
    /// rather than per sample in the forward pass.
    pub fn deferred(&self) -> bool {
        self.deferred
    }
}

/// The lighting renderer: pipelines, the shadow sampler, and one frame-uniform buffer per
/// frame in flight.
pub struct LightingRenderer {
    pub(super) ctx: Context,
    pub(super) pipelines: LightingPipelines,
    shadow_sampler: Sampler,
    uniforms: Vec<Buffer>,
    pub(super) environment: Option<EnvironmentSetup>,
    /// Bound when there is no environment: black 1×1 cubes and table.
    blank_cube: ashlight_device::Image,
    blank_lut: ashlight_device::Image,
    /// Bound as deferred shading's overlay in frames without blended draws (never read);
    /// made by the first such frame.
    pub(super) blank_overlay: Option<ashlight_device::Image>,
    blank_sampler: Sampler,
    /// The shadow maps, kept for frames that would draw them the same (shadow_maps.rs).
    pub(super) shadow_cache: ShadowCache,
}

/// The environment a renderer lights with.
pub(super) struct EnvironmentSetup {
    maps: std::sync::Arc<EnvironmentMaps>,
    intensity: f32,
    pub(super) background: bool,
}

/// A black 1×1 image (a cube when `cube`) in the texture state the passes sample.
fn blank_image(ctx: &Context, cube: bool) -> Result<ashlight_device::Image, GraphError> {
    let layers = if cube { 6 } else { 1 };
    let image = ashlight_device::Image::new(
        ctx,
        &ashlight_device::ImageDesc {
            array_layers: layers,
            kind: if cube { ImageKind::Cube } else { ImageKind::D2 },
            ..ashlight_device::ImageDesc::d2(
                if cube { "blank cube" } else { "blank table" },
                HDR_FORMAT,
                1,
                1,
                vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
            )
        },
    )?;
    ctx.upload_image(
        &image,
        &vec![0u8; 8 * layers as usize],
        crate::textures::TEXTURE_ACCESS,
    )?;
    Ok(image)
}

/// Sets the dynamic cull mode and front face of `draw`: double-sided materials are not
/// culled; mirroring world matrices make front faces clockwise. The bound pipeline must
/// declare both states dynamic (the forward and AOV pipelines do).
pub(super) fn set_facing(pc: &PassContext<'_>, draw: &DrawItem) {
    let d = pc.device();
    // SAFETY: recording inside a pass whose bound pipeline has these dynamic states.
    unsafe {
        d.cmd_set_cull_mode(
            pc.cmd,
            if draw.double_sided {
                vk::CullModeFlags::NONE
            } else {
                vk::CullModeFlags::BACK
            },
        );
        d.cmd_set_front_face(
            pc.cmd,
            if draw.mirrored {
                vk::FrontFace::CLOCKWISE
            } else {
                vk::FrontFace::COUNTER_CLOCKWISE
            },
        );
    }
}

/// Records `draw`'s indexed triangles (one instance) with whatever is bound.
pub(super) fn draw_indexed(pc: &PassContext<'_>, draw: &DrawItem) {
    // SAFETY: recording inside a graphics pass with a pipeline, the scene's vertex and index
    // buffers and its set bound; the draw's range lies within those buffers (GpuScene::upload
    // made both).
    unsafe {
        pc.device().cmd_draw_indexed(
            pc.cmd,
            draw.index_count,
            1,
            draw.first_index,
            draw.vertex_offset,
            0,
        )
    };
}

/// Picks an image-to-image compute pipeline and its layout (see `add_image_pass`).
pub(super) type ImagePipeline = for<'p> fn(
    &'p LightingPipelines,
) -> (
    &'p ashlight_device::Pipeline,
    &'p ashlight_device::PipelineLayout,
);

/// Material `m`'s range of the scene's material uniform buffer (`draw_material`).
fn material_descriptor(scene: &GpuScene, m: u32) -> [vk::DescriptorBufferInfo; 1] {
    [vk::DescriptorBufferInfo {
        buffer: scene.material_uniforms.raw(),
        offset: u64::from(m) * scene.material_stride,
        range: std::mem::size_of::<GpuMaterial>() as u64,
    }]
}

/// What one forward draw binds in set 0 besides the frame's resources.
#[derive(Clone, Copy)]
pub(super) struct DrawSet<'a> {
    /// Its material's textures, in slot order.
    pub(super) textures: &'a [TextureBinding; 6],
    /// Its material's index (`draw_material` is bound at its offset).
    pub(super) material: u32,
}

/// The blended draws, farthest first (by the view depth of their bounds' centres).
pub(super) fn blended_back_to_front(scene: &GpuScene, view_from_world: Mat4) -> Vec<usize> {
    let view = |i: usize| -> f32 {
        let c = scene.draws[i].bounds.center();
        (view_from_world * c.extend(1.0)).z
    };
    let mut blended: Vec<usize> = (0..scene.draws.len())
        .filter(|&i| scene.draws[i].blended)
        .collect();
    blended.sort_by(|&a, &b| view(a).total_cmp(&view(b)));
    blended
}

/// What every forward draw of one pass shares (see `LightingRenderer::draw_forward`).
pub(super) struct ForwardDraw<'a> {
    pub(super) scene: &'a GpuScene,
    pub(super) slot: usize,
    /// The shadow maps' and cubes' views.
    pub(super) views: (vk::ImageView, vk::ImageView),
    pub(super) settings: &'a LightingSettings,
    pub(super) forward: FrameConstants,
    pub(super) viewport: Option<vk::Rect2D>,
    /// Blended into deferred shading's overlay.
    pub(super) overlay: bool,
    /// Planar-shadow receivers get their depth bias and stencil mark.
    pub(super) receivers: bool,
}

/// What the last forward draw left bound: its pipeline, and the textures and material of
/// the pushed set.
#[derive(Default)]
pub(super) struct ForwardState {
    bound: Option<PipelineKind>,
    pushed: Option<([TextureBinding; 6], u32)>,
}

/// The forward pipeline of draw `i`: the frame's shading mode and constants, the draw's
/// material constants, blended or not (into deferred shading's overlay when `overlay`).
pub(super) fn forward_kind(
    settings: &LightingSettings,
    frame: FrameConstants,
    scene: &SceneLayout,
    i: usize,
    overlay: bool,
) -> PipelineKind {
    let draw = &scene.draws[i];
    PipelineKind::Forward {
        mode: settings.mode,
        wireframe: settings.wireframe,
        blend: draw.blended,
        overlay: overlay && draw.blended,
        constants: ForwardConstants::new(
            frame,
            scene
                .material_constants
                .get(draw.material as usize)
                .copied()
                .unwrap_or_default(),
        ),
    }
}

pub(super) fn sample_count(settings: &LightingSettings) -> u32 {
    if settings.msaa >= 4 {
        4
    } else {
        1
    }
}

impl LightingRenderer {
    /// A renderer for a ring of `frames_in_flight` frames.
    pub fn new(ctx: &Context, frames_in_flight: usize) -> Result<Self, GraphError> {
        let pipelines = LightingPipelines::new(ctx)?;
        let shadow_sampler = Sampler::new(
            ctx,
            &SamplerDesc {
                mag_filter: vk::Filter::NEAREST,
                min_filter: vk::Filter::NEAREST,
                mipmap_mode: vk::SamplerMipmapMode::NEAREST,
                address_mode: [vk::SamplerAddressMode::CLAMP_TO_BORDER; 3],
                max_anisotropy: None,
                compare: Some(vk::CompareOp::LESS_OR_EQUAL),
                border_color: vk::BorderColor::FLOAT_OPAQUE_WHITE,
            },
        )?;
        let uniforms = (0..frames_in_flight.max(1))
            .map(|i| {
                Buffer::new(
                    ctx,
                    &BufferDesc {
                        name: &format!("frame uniforms {i}"),
                        size: std::mem::size_of::<GpuFrame>() as u64,
                        usage: vk::BufferUsageFlags::UNIFORM_BUFFER,
                        location: MemoryLocation::CpuToGpu,
                    },
                )
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            ctx: ctx.clone(),
            pipelines,
            shadow_sampler,
            uniforms,
            environment: None,
            blank_cube: blank_image(ctx, true)?,
            blank_lut: blank_image(ctx, false)?,
            blank_overlay: None,
            blank_sampler: Sampler::new(
                ctx,
                &SamplerDesc {
                    address_mode: [vk::SamplerAddressMode::CLAMP_TO_EDGE; 3],
                    ..SamplerDesc::default()
                },
            )?,
            shadow_cache: ShadowCache::new(frames_in_flight),
        })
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
        maps: Option<std::sync::Arc<EnvironmentMaps>>,
        intensity: f32,
        background: bool,
    ) {
        self.environment = maps.map(|maps| EnvironmentSetup {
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
        let samples = sample_count(settings);
        let view = camera.view_from_world;
        let world_from_view = view.inverse();
        let shadows = &settings.shadows;
        let mut gpu_lights = [GpuLight::zeroed_light(); MAX_LIGHTS];
        let mut jobs = Vec::new();
        let (mut layers_2d, mut cubes) = (0u32, 0u32);
        let mut planar_lights = Vec::new();
        for (i, light) in lights.iter().enumerate() {
            let mut g = light.to_gpu(&view);
            if light.casts_shadows && shadows.techniques.maps {
                let size = shadows.map_size;
                let (camera, layers, cube) = match light.kind {
                    LightKind::Directional { direction } => {
                        let c = directional_shadow(direction, &scene.bounds, size);
                        (c, vec![(layers_2d, c.clip_from_world)], false)
                    }
                    LightKind::Spot {
                        position,
                        axis,
                        cutoff,
                        ..
                    } => {
                        let c = spot_shadow(position, axis, cutoff, &scene.bounds, size);
                        (c, vec![(layers_2d, c.clip_from_world)], false)
                    }
                    LightKind::Point { position } => {
                        let (faces, c) = point_shadow(position, &scene.bounds, size);
                        let layers = faces
                            .iter()
                            .enumerate()
                            .map(|(f, m)| (6 * cubes + f as u32, *m))
                            .collect();
                        (c, layers, true)
                    }
                };
                let index = if cube { cubes } else { layers_2d };
                g.attenuation[3] = if cube { 2.0 } else { 1.0 };
                g.shadow = [index as f32, camera.near, camera.far, camera.texel];
                g.shadow_from_view = (camera.clip_from_world * world_from_view).to_cols_array_2d();
                if cube {
                    cubes += 1;
                } else {
                    layers_2d += 1;
                }
                jobs.push(ShadowJob {
                    name: format!("shadow map {i}"),
                    layers,
                    cube,
                });
            }
            if light.casts_shadows && shadows.techniques.planar && planar_lights.len() < 7 {
                planar_lights.push(light.homogeneous());
            }
            gpu_lights[i] = g;
        }
        if !jobs.is_empty() {
            self.pipelines.prepare(PipelineKind::ShadowDepth, 1)?;
        }
        if !planar_lights.is_empty() {
            self.pipelines.prepare(PipelineKind::Planar, samples)?;
        }
        let frame = GpuFrame {
            view_from_world: view.to_cols_array_2d(),
            clip_from_view: camera.clip_from_view.to_cols_array_2d(),
            world_from_view: world_from_view.to_cols_array_2d(),
            global_ambient: settings.global_ambient.extend(0.0).to_array(),
            settings: [
                settings.model_id(),
                settings.flags(),
                lights.len() as u32,
                shadows.pcf_radius,
            ],
            shadow_params: [
                shadows.map_size as f32,
                shadows.map_size as f32,
                shadows.receiver_bias,
                shadows.normal_offset,
            ],
            environment: match &self.environment {
                Some(e) => [
                    1.0,
                    e.intensity,
                    e.maps.max_reflection_lod(),
                    if e.background { 1.0 } else { 0.0 },
                ],
                None => [0.0; 4],
            },
            view_from_clip: camera.clip_from_view.inverse().to_cols_array_2d(),
            lights: gpu_lights,
        };
        if self.environment.as_ref().is_some_and(|e| e.background) {
            self.pipelines.prepare(PipelineKind::Skybox, samples)?;
        }
        let forward = FrameConstants::of(&frame);
        let deferred = self.deferred_possible(settings, scene, &planar_lights);
        let draw_bounds: Arc<[NdcBounds]> = ndc_bounds(&scene.draws, camera.clip_from_view * view);
        // Estimated over the whole target (a viewport set later keeps the frame's pipelines).
        let whole = vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent,
        };
        let surface_passes = frame_surface_passes(scene, &draw_bounds, whole);
        if deferred {
            self.prepare_blank_overlay(scene, samples)?;
            self.pipelines.prepare_all(
                deferred_pipelines(settings, forward, scene, surface_passes),
                samples,
            )?;
        } else {
            self.pipelines.prepare_all(
                (0..scene.draws.len()).map(|i| forward_kind(settings, forward, scene, i, false)),
                samples,
            )?;
        }
        let slot = slot % self.uniforms.len();
        self.uniforms[slot].write(0, bytemuck::bytes_of(&frame))?;
        Ok(PreparedFrame {
            slot,
            extent,
            settings: *settings,
            shadow_jobs: jobs,
            layers_2d,
            cubes,
            planar_lights,
            viewport: None,
            view_from_world: view,
            draw_bounds,
            surface_passes,
            forward,
            deferred,
        })
    }

    /// Adds the frame's passes to `graph`, tone map included; returns the HDR and
    /// tone-mapped images.
    pub fn add_passes<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: &'a GpuScene,
    ) -> Result<FrameTargets, GraphError> {
        let hdr = self.add_lighting(graph, frame, scene)?;
        let s = &frame.settings;
        let ldr = self.add_tonemap(
            graph,
            hdr,
            frame.extent,
            TonemapParams {
                operator: s.tonemap,
                exposure_ev: s.exposure_ev,
                output: TonemapOutput::Unorm8,
                unpremultiply: false,
                drawn: self.drawn_region(frame, scene),
            },
        );
        Ok(FrameTargets { hdr, ldr })
    }

    /// Adds the shadow and lighting passes; returns the linear HDR image (resolved when
    /// multisampled).
    pub fn add_lighting<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: &'a GpuScene,
    ) -> Result<Handle<Image>, GraphError> {
        let settings = frame.settings;
        let samples = sample_count(&settings);
        let (maps, cubes) = self.add_shadow_maps(graph, frame, scene)?;
        if frame.deferred {
            return Ok(self.add_deferred_lighting(graph, frame, scene, maps, cubes));
        }
        let (w, h) = (frame.extent.width, frame.extent.height);
        let colour =
            graph.create_image(ImageInfo::d2("hdr", HDR_FORMAT, w, h).with_samples(samples));
        let depth =
            graph.create_image(ImageInfo::d2("depth", DEPTH_FORMAT, w, h).with_samples(samples));
        let mut pass = graph.add_pass("lighting", PassKind::Graphics);
        pass.depth_sampled(maps, ShaderStages::GRAPHICS);
        pass.depth_sampled(cubes, ShaderStages::GRAPHICS);
        let hdr = pass.color_attachment(colour, LoadOp::Clear(settings.background));
        pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
        let prepared = frame.slot;
        let planar = frame.planar_lights.clone();
        let viewport = frame.viewport;
        let view_from_world = frame.view_from_world;
        let forward = frame.forward;
        pass.execute(move |pc| {
            self.record_lighting(
                pc,
                scene,
                prepared,
                maps,
                cubes,
                &settings,
                &planar,
                viewport,
                view_from_world,
                forward,
            )
        });
        if samples == 1 {
            return Ok(hdr);
        }
        // The resolve, as a compute pass (resolve.wgsl says why); it reads 4 samples.
        debug_assert_eq!(samples, 4, "resolve.wgsl averages exactly 4 samples");
        Ok(self.add_image_pass(
            graph,
            "resolve",
            hdr,
            ImageInfo::d2("hdr resolved", HDR_FORMAT, w, h),
            |p| (&p.resolve, &p.resolve_layout),
            Vec::new(),
        ))
    }

    /// Creates the pipeline of [`LightingRenderer::add_floor`] for `samples` samples.
    pub fn prepare_floor(&mut self, samples: u32) -> Result<(), GraphError> {
        self.pipelines.prepare(PipelineKind::Floor, samples)
    }

    /// Adds the benchmarks' floor pass: the frame's geometry from its camera with depth
    /// testing and a constant colour only (no shadows, lighting or tone map). Returns the
    /// colour image. Call [`LightingRenderer::prepare_floor`] first.
    pub fn add_floor<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: &'a GpuScene,
    ) -> Result<Handle<Image>, GraphError> {
        let (w, h) = (frame.extent.width, frame.extent.height);
        let samples = sample_count(&frame.settings);
        let colour = graph
            .create_image(ImageInfo::d2("floor colour", HDR_FORMAT, w, h).with_samples(samples));
        let depth = graph
            .create_image(ImageInfo::d2("floor depth", DEPTH_FORMAT, w, h).with_samples(samples));
        let mut pass = graph.add_pass("floor", PassKind::Graphics);
        let colour = pass.color_attachment(colour, LoadOp::Clear([0.0, 0.0, 0.0, 1.0]));
        pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
        pass.side_effect();
        let slot = frame.slot;
        pass.execute(move |pc| {
            let pipeline = self.pipelines.get(PipelineKind::Floor, samples)?;
            // SAFETY: recording inside the floor pass.
            unsafe {
                pc.device().cmd_bind_pipeline(
                    pc.cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    pipeline.raw(),
                )
            };
            self.bind_scene(pc, scene, vk::PipelineBindPoint::GRAPHICS, slot, None)?;
            for (i, draw) in scene.draws.iter().enumerate() {
                self.push_constants(pc, &(i as u32).to_le_bytes());
                draw_indexed(pc, draw);
            }
            Ok(())
        });
        Ok(colour)
    }

    /// Creates the pipeline of [`LightingRenderer::add_aovs`].
    pub fn prepare_aovs(&mut self) -> Result<(), GraphError> {
        self.pipelines.prepare(PipelineKind::Aov, 1)
    }

    /// Adds the auxiliary-output pass (one sample per pixel): linear view-space depth (0 for
    /// background), world normal, diffuse albedo and draw index + 1 (0 for background).
    /// Call [`LightingRenderer::prepare_aovs`] first.
    pub fn add_aovs<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: &'a GpuScene,
    ) -> Result<AovTargets, GraphError> {
        let (w, h) = (frame.extent.width, frame.extent.height);
        let names = ["aov depth", "aov normal", "aov albedo", "aov instance"];
        let images: Vec<Handle<Image>> = names
            .iter()
            .zip(AOV_FORMATS)
            .map(|(n, f)| graph.create_image(ImageInfo::d2(n, f, w, h)))
            .collect();
        let depth = graph.create_image(ImageInfo::d2("aov depth buffer", AOV_DEPTH_FORMAT, w, h));
        let mut pass = graph.add_pass("aovs", PassKind::Graphics);
        let written: Vec<Handle<Image>> = images
            .iter()
            .map(|i| pass.color_attachment(*i, LoadOp::Clear([0.0; 4])))
            .collect();
        pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
        let (slot, viewport) = (frame.slot, frame.viewport);
        pass.execute(move |pc| {
            let pipeline = self.pipelines.get(PipelineKind::Aov, 1)?;
            let d = pc.device();
            // SAFETY: recording inside the AOV pass with its pipeline's dynamic states.
            unsafe { d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw()) };
            if let Some(rect) = viewport {
                set_viewport(pc, rect);
            }
            self.bind_scene(pc, scene, vk::PipelineBindPoint::GRAPHICS, slot, None)?;
            let mut material = None;
            for (i, draw) in scene.draws.iter().enumerate() {
                if material != Some(draw.material) {
                    self.push_material(pc, scene, draw.material)?;
                    material = Some(draw.material);
                }
                set_facing(pc, draw);
                self.push_constants(pc, &(i as u32).to_le_bytes());
                draw_indexed(pc, draw);
            }
            Ok(())
        });
        Ok(AovTargets {
            depth: written[0],
            normal: written[1],
            albedo: written[2],
            instance: written[3],
        })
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
        self.add_image_pass(
            graph,
            "downsample",
            hdr,
            ImageInfo::d2("hdr downsampled", HDR_FORMAT, small.width, small.height),
            |p| (&p.downsample, &p.downsample_layout),
            Vec::new(),
        )
    }

    /// Adds a compute pass `name` that reads `source` (sampled, binding 0) and writes a new
    /// image `target` (storage, binding 1) with the pipeline `select` picks and `push` as
    /// push constants; returns the written image.
    pub(super) fn add_image_pass<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        name: &str,
        source: Handle<Image>,
        target: ImageInfo,
        select: ImagePipeline,
        push: Vec<u32>,
    ) -> Handle<Image> {
        let target = graph.create_image(target);
        let mut pass = graph.add_pass(name, PassKind::Compute);
        pass.sampled(source, ShaderStages::COMPUTE);
        let target = pass.storage_write(target, ShaderStages::COMPUTE);
        pass.execute(move |pc| {
            let (src, dst) = (pc.image(source)?, pc.image(target)?);
            let (pipeline, layout) = select(&self.pipelines);
            self.dispatch_image_pass(pc, pipeline, layout, src.view, dst.view, dst.extent, &push)
        });
        target
    }

    /// Binds the scene's vertex and index buffers and pushes set 0: frame uniforms,
    /// materials, draws, and (when given) the shadow maps and one draw's textures.
    pub(super) fn bind_scene(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        bind_point: vk::PipelineBindPoint,
        slot: usize,
        shadow_views: Option<(vk::ImageView, vk::ImageView)>,
    ) -> Result<(), GraphError> {
        let d = pc.device();
        // SAFETY: recording inside a pass; the scene's buffers outlive the frame.
        unsafe {
            d.cmd_bind_vertex_buffers(pc.cmd, 0, &[scene.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(pc.cmd, scene.indices.raw(), 0, vk::IndexType::UINT32);
        }
        self.push_set(pc, scene, bind_point, slot, shadow_views, None)
    }

    pub(super) fn push_set(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        bind_point: vk::PipelineBindPoint,
        slot: usize,
        shadow_views: Option<(vk::ImageView, vk::ImageView)>,
        draw: Option<DrawSet<'_>>,
    ) -> Result<(), GraphError> {
        let textures = draw.map(|d| d.textures);
        let material = draw.map(|d| d.material);
        let push = self.push_descriptor_fns()?;
        let buffer = |b: vk::Buffer| {
            [vk::DescriptorBufferInfo {
                buffer: b,
                offset: 0,
                range: vk::WHOLE_SIZE,
            }]
        };
        let (frame, draws) = (
            buffer(self.uniforms[slot].raw()),
            buffer(scene.draw_buffer.raw()),
        );
        let draw_material = material.map(|m| material_descriptor(scene, m));
        let image = |view: vk::ImageView, layout| {
            [vk::DescriptorImageInfo {
                sampler: vk::Sampler::null(),
                image_view: view,
                image_layout: layout,
            }]
        };
        let sampler = |s: vk::Sampler| {
            [vk::DescriptorImageInfo {
                sampler: s,
                image_view: vk::ImageView::null(),
                image_layout: vk::ImageLayout::UNDEFINED,
            }]
        };
        let depth_layout = vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL;
        let shadow = shadow_views.map(|(m, c)| {
            (
                image(m, depth_layout),
                image(c, depth_layout),
                sampler(self.shadow_sampler.raw()),
            )
        });
        let tex = textures.map(|t| {
            t.map(|b| {
                (
                    image(b.view, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL),
                    sampler(b.sampler),
                )
            })
        });
        let write = |binding: u32, kind: vk::DescriptorType| {
            vk::WriteDescriptorSet::default()
                .dst_binding(binding)
                .descriptor_type(kind)
        };
        let mut writes = vec![
            write(0, vk::DescriptorType::UNIFORM_BUFFER).buffer_info(&frame),
            write(2, vk::DescriptorType::STORAGE_BUFFER).buffer_info(&draws),
        ];
        if let Some(m) = &draw_material {
            writes.push(write(24, vk::DescriptorType::UNIFORM_BUFFER).buffer_info(m));
        }
        if let Some((maps, cubes, s)) = &shadow {
            writes.push(write(3, vk::DescriptorType::SAMPLED_IMAGE).image_info(maps));
            writes.push(write(4, vk::DescriptorType::SAMPLED_IMAGE).image_info(cubes));
            writes.push(write(5, vk::DescriptorType::SAMPLER).image_info(s));
        }
        if let Some(tex) = &tex {
            for (i, (view, s)) in tex.iter().enumerate() {
                writes.push(
                    write(6 + 2 * i as u32, vk::DescriptorType::SAMPLED_IMAGE).image_info(view),
                );
                writes.push(write(7 + 2 * i as u32, vk::DescriptorType::SAMPLER).image_info(s));
            }
        }
        let read_only = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        let env = match &self.environment {
            Some(e) => {
                let m = &e.maps;
                [
                    image(m.cube().view(), read_only),
                    sampler(m.cube_sampler()),
                    image(m.irradiance().view(), read_only),
                    image(m.prefiltered().view(), read_only),
                    image(m.brdf_lut().view(), read_only),
                    sampler(m.lut_sampler()),
                ]
            }
            None => {
                let (cube, lut) = (self.blank_cube.view(), self.blank_lut.view());
                let s = self.blank_sampler.raw();
                [
                    image(cube, read_only),
                    sampler(s),
                    image(cube, read_only),
                    image(cube, read_only),
                    image(lut, read_only),
                    sampler(s),
                ]
            }
        };
        if shadow.is_some() {
            let kinds = [
                vk::DescriptorType::SAMPLED_IMAGE,
                vk::DescriptorType::SAMPLER,
                vk::DescriptorType::SAMPLED_IMAGE,
                vk::DescriptorType::SAMPLED_IMAGE,
                vk::DescriptorType::SAMPLED_IMAGE,
                vk::DescriptorType::SAMPLER,
            ];
            for (i, info) in env.iter().enumerate() {
                writes.push(write(18 + i as u32, kinds[i]).image_info(info));
            }
        }
        // SAFETY: recording inside a pass with a pipeline of `scene_layout` bound; every
        // buffer, view and sampler outlives the frame.
        unsafe {
            push.cmd_push_descriptor_set(
                pc.cmd,
                bind_point,
                self.pipelines.scene_layout.raw(),
                0,
                &writes,
            )
        };
        Ok(())
    }

    /// The push-descriptor functions (every lighting pass pushes its set).
    pub(super) fn push_descriptor_fns(
        &self,
    ) -> Result<&ash::khr::push_descriptor::Device, GraphError> {
        self.ctx
            .push_descriptor()
            .ok_or(GraphError::MissingExtension {
                what: "the lighting passes",
                extension: "VK_KHR_push_descriptor",
            })
    }

    /// Replaces only `draw_material` (binding 24) of the pushed set: the other bindings keep
    /// what the last `push_set` gave them.
    fn push_material(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        material: u32,
    ) -> Result<(), GraphError> {
        let push = self.push_descriptor_fns()?;
        let info = material_descriptor(scene, material);
        let write = vk::WriteDescriptorSet::default()
            .dst_binding(24)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
            .buffer_info(&info);
        // SAFETY: recording inside a graphics pass with a pipeline of `scene_layout` bound and
        // the rest of the set pushed; the buffer outlives the frame and the range lies in it
        // (GpuScene::upload made one material every `material_stride` bytes).
        unsafe {
            push.cmd_push_descriptor_set(
                pc.cmd,
                vk::PipelineBindPoint::GRAPHICS,
                self.pipelines.scene_layout.raw(),
                0,
                &[write],
            )
        };
        Ok(())
    }

    pub(super) fn push_constants(&self, pc: &PassContext<'_>, bytes: &[u8]) {
        // SAFETY: the range lies within the layout's push-constant range (checked by the
        // validation layer in tests).
        unsafe {
            pc.device().cmd_push_constants(
                pc.cmd,
                self.pipelines.scene_layout.raw(),
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                0,
                bytes,
            )
        };
    }

    pub(super) fn record_shadow(
        &self,
        pc: &mut PassContext<'_>,
        scene: &GpuScene,
        clip_from_world: Mat4,
        bias: (f32, f32),
    ) -> Result<(), GraphError> {
        let pipeline = self.pipelines.get(PipelineKind::ShadowDepth, 1)?;
        let d = pc.device();
        unsafe {
            d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw());
            d.cmd_set_depth_bias(pc.cmd, bias.0, 0.0, bias.1);
        }
        self.bind_scene(pc, scene, vk::PipelineBindPoint::GRAPHICS, 0, None)?;
        for draw in scene.draws.iter().filter(|d| d.casts_shadows) {
            let clip_from_local = clip_from_world * draw.world;
            self.push_constants(pc, bytemuck::cast_slice(&clip_from_local.to_cols_array()));
            draw_indexed(pc, draw);
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn record_lighting(
        &self,
        pc: &mut PassContext<'_>,
        scene: &GpuScene,
        slot: usize,
        maps: Handle<Image>,
        cubes: Handle<Image>,
        settings: &LightingSettings,
        planar: &[Vec4],
        viewport: Option<vk::Rect2D>,
        view_from_world: Mat4,
        forward: FrameConstants,
    ) -> Result<(), GraphError> {
        let samples = sample_count(settings);
        let views = (pc.image(maps)?.view, pc.image(cubes)?.view);
        let d = pc.device();
        let bind = |pipeline: &ashlight_device::Pipeline| {
            // SAFETY: recording inside the lighting pass.
            unsafe { d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw()) };
            if let Some(rect) = viewport {
                set_viewport(pc, rect);
            }
        };
        self.bind_scene(
            pc,
            scene,
            vk::PipelineBindPoint::GRAPHICS,
            slot,
            Some(views),
        )?;
        // Opaque and masked draws, then planar shadows, then blended draws back to front.
        let blended = blended_back_to_front(scene, view_from_world);
        // Opaque draws grouped by material (stably: equal materials keep the scene's order),
        // so that consecutive draws share their pipeline and pushed descriptors. The depth
        // test makes their order irrelevant except where equal depths tie.
        let mut opaque: Vec<usize> = (0..scene.draws.len())
            .filter(|&i| !scene.draws[i].blended)
            .collect();
        opaque.sort_by_key(|&i| scene.draws[i].material);
        // Each draw binds its material's forward pipeline (when it differs from the last).
        let mut state = ForwardState::default();
        let forward_draw = ForwardDraw {
            scene,
            slot,
            views,
            settings,
            forward,
            viewport,
            overlay: false,
            receivers: !planar.is_empty(),
        };
        for &i in &opaque {
            self.draw_forward(pc, &forward_draw, i, &mut state)?;
        }
        if !planar.is_empty() {
            self.record_planar(pc, scene, settings, planar)?;
        }
        if self.environment.as_ref().is_some_and(|e| e.background) {
            bind(self.pipelines.get(PipelineKind::Skybox, samples)?);
            let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
            // SAFETY: recording inside the lighting pass; these states are dynamic.
            unsafe {
                d.cmd_set_cull_mode(pc.cmd, vk::CullModeFlags::NONE);
                d.cmd_set_depth_bias_enable(pc.cmd, false);
                d.cmd_set_stencil_test_enable(pc.cmd, false);
                d.cmd_set_stencil_op(
                    pc.cmd,
                    faces,
                    vk::StencilOp::KEEP,
                    vk::StencilOp::KEEP,
                    vk::StencilOp::KEEP,
                    vk::CompareOp::ALWAYS,
                );
                d.cmd_draw(pc.cmd, 3, 1, 0, 0);
            }
        }
        // The planar pass bound another pipeline: bind and push the set again.
        let mut state = ForwardState::default();
        for &i in &blended {
            self.draw_forward(pc, &forward_draw, i, &mut state)?;
        }
        Ok(())
    }

    /// Records forward draw `i`: binds its pipeline and pushes its textures and material
    /// when they differ from what `state` says is bound, then sets its dynamic state.
    pub(super) fn draw_forward(
        &self,
        pc: &PassContext<'_>,
        f: &ForwardDraw<'_>,
        i: usize,
        state: &mut ForwardState,
    ) -> Result<(), GraphError> {
        let d = pc.device();
        let scene = f.scene;
        let draw = &scene.draws[i];
        let kind = forward_kind(f.settings, f.forward, scene, i, f.overlay);
        if state.bound != Some(kind) {
            let pipeline = self.pipelines.get(kind, sample_count(f.settings))?;
            // SAFETY: recording inside a graphics pass.
            unsafe { d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw()) };
            if let Some(rect) = f.viewport {
                set_viewport(pc, rect);
            }
            state.bound = Some(kind);
        }
        let textures = scene.draw_textures[i];
        match state.pushed {
            Some((t, m)) if t == textures => {
                // Push descriptors update incrementally: only the material changed.
                if m != draw.material {
                    self.push_material(pc, scene, draw.material)?;
                }
            }
            _ => self.push_set(
                pc,
                scene,
                vk::PipelineBindPoint::GRAPHICS,
                f.slot,
                Some(f.views),
                Some(DrawSet {
                    textures: &textures,
                    material: draw.material,
                }),
            )?,
        }
        state.pushed = Some((textures, draw.material));
        let receiver = f.receivers && draw.planar_receiver.is_some();
        let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
        set_facing(pc, draw);
        // SAFETY: recording inside a graphics pass with a forward pipeline bound; all of
        // these states are declared dynamic in it.
        unsafe {
            // Receivers of planar shadows: pushed back (S2.1 step 1) and marked with
            // stencil bit 0x80.
            d.cmd_set_depth_bias_enable(pc.cmd, receiver);
            d.cmd_set_depth_bias(pc.cmd, 1.0, 0.0, 1.0);
            d.cmd_set_stencil_test_enable(pc.cmd, receiver);
            d.cmd_set_stencil_op(
                pc.cmd,
                faces,
                vk::StencilOp::KEEP,
                vk::StencilOp::REPLACE,
                vk::StencilOp::KEEP,
                vk::CompareOp::ALWAYS,
            );
            d.cmd_set_stencil_compare_mask(pc.cmd, faces, 0xff);
            d.cmd_set_stencil_write_mask(pc.cmd, faces, 0xff);
            d.cmd_set_stencil_reference(pc.cmd, faces, 0x80);
        }
        self.push_constants(pc, &(i as u32).to_le_bytes());
        draw_indexed(pc, draw);
        Ok(())
    }

    /// Planar projected shadows (S2.1 step 2): each light's casters drawn through S onto
    /// each receiver plane. Light k owns stencil bit 1<<k: a pixel is darkened at most once
    /// per light, and only on receiver pixels (bit 0x80).
    fn record_planar(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        settings: &LightingSettings,
        planar: &[Vec4],
    ) -> Result<(), GraphError> {
        let pipeline = self
            .pipelines
            .get(PipelineKind::Planar, sample_count(settings))?;
        let d = pc.device();
        let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
        unsafe {
            d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw());
            d.cmd_set_cull_mode(pc.cmd, vk::CullModeFlags::NONE);
            d.cmd_set_front_face(pc.cmd, vk::FrontFace::COUNTER_CLOCKWISE);
            d.cmd_set_depth_bias_enable(pc.cmd, false);
            d.cmd_set_stencil_test_enable(pc.cmd, true);
            d.cmd_set_stencil_op(
                pc.cmd,
                faces,
                vk::StencilOp::KEEP,
                vk::StencilOp::INVERT,
                vk::StencilOp::KEEP,
                vk::CompareOp::EQUAL,
            );
            d.cmd_set_stencil_reference(pc.cmd, faces, 0x80);
        }
        let opacity = settings.shadows.planar_opacity.clamp(0.0, 1.0);
        let mut planes: Vec<Vec4> = scene
            .draws
            .iter()
            .filter_map(|d| d.planar_receiver)
            .collect();
        planes.dedup();
        for (k, light) in planar.iter().enumerate() {
            let bit = 1u32 << k;
            unsafe {
                d.cmd_set_stencil_compare_mask(pc.cmd, faces, 0x80 | bit);
                d.cmd_set_stencil_write_mask(pc.cmd, faces, bit);
            }
            for plane in &planes {
                let Some(s) = planar_shadow_matrix(*plane, *light) else {
                    continue;
                };
                let mut push = [0u8; 84];
                push[..64].copy_from_slice(bytemuck::cast_slice(&s.to_cols_array()));
                push[64..80].copy_from_slice(bytemuck::cast_slice(&[0.0f32, 0.0, 0.0, opacity]));
                for (i, draw) in scene.draws.iter().enumerate() {
                    if !draw.casts_shadows
                        || draw.planar_receiver == Some(*plane)
                        || !planar_shadow_allowed(*plane, *light, &draw.bounds)
                    {
                        continue;
                    }
                    push[80..84].copy_from_slice(&(i as u32).to_le_bytes());
                    self.push_constants(pc, &push);
                    draw_indexed(pc, draw);
                }
            }
        }
        Ok(())
    }

    /// Binds a compute pipeline whose binding 0 is a sampled image and binding 1 a storage
    /// image, pushes `push`, and dispatches 8×8 groups over `extent`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn dispatch_image_pass(
        &self,
        pc: &mut PassContext<'_>,
        pipeline: &ashlight_device::Pipeline,
        layout: &ashlight_device::PipelineLayout,
        source: vk::ImageView,
        target: vk::ImageView,
        extent: vk::Extent2D,
        push: &[u32],
    ) -> Result<(), GraphError> {
        let push_fns = self
            .ctx
            .push_descriptor()
            .ok_or(GraphError::MissingExtension {
                what: "the compute passes",
                extension: "VK_KHR_push_descriptor",
            })?;
        let src = [vk::DescriptorImageInfo {
            sampler: vk::Sampler::null(),
            image_view: source,
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }];
        let dst = [vk::DescriptorImageInfo {
            sampler: vk::Sampler::null(),
            image_view: target,
            image_layout: vk::ImageLayout::GENERAL,
        }];
        let writes = [
            vk::WriteDescriptorSet::default()
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
                .image_info(&src),
            vk::WriteDescriptorSet::default()
                .dst_binding(1)
                .descriptor_type(vk::DescriptorType::STORAGE_IMAGE)
                .image_info(&dst),
        ];
        let d = pc.device();
        // SAFETY: recording inside a compute pass that declared the source sampled and the
        // target a storage write, so both are in the layouts named above.
        unsafe {
            d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::COMPUTE, pipeline.raw());
            push_fns.cmd_push_descriptor_set(
                pc.cmd,
                vk::PipelineBindPoint::COMPUTE,
                layout.raw(),
                0,
                &writes,
            );
            if !push.is_empty() {
                d.cmd_push_constants(
                    pc.cmd,
                    layout.raw(),
                    vk::ShaderStageFlags::COMPUTE,
                    0,
                    bytemuck::cast_slice(push),
                );
            }
            d.cmd_dispatch(
                pc.cmd,
                extent.width.div_ceil(8),
                extent.height.div_ceil(8),
                1,
            );
        }
        Ok(())
    }
}

/// The auxiliary outputs of [`LightingRenderer::add_aovs`].
#[derive(Clone, Copy, Debug)]
pub struct AovTargets {
    /// `R32_SFLOAT` linear view-space depth.
    pub depth: Handle<Image>,
    /// `R16G16B16A16_SFLOAT` world normal.
    pub normal: Handle<Image>,
    /// `R16G16B16A16_SFLOAT` diffuse albedo.
    pub albedo: Handle<Image>,
    /// `R32_UINT` draw index + 1.
    pub instance: Handle<Image>,
}

/// Restricts rendering to `rect` (letterboxing).
pub(super) fn set_viewport(pc: &PassContext<'_>, rect: vk::Rect2D) {
    let viewport = vk::Viewport {
        x: rect.offset.x as f32,
        y: rect.offset.y as f32,
        width: rect.extent.width as f32,
        height: rect.extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    // The scissor is the viewport's part of the attachments: a viewport may reach past them
    // (deferred shading's overlay shifts the frame's viewport to its region).
    let extent = pc.extent().unwrap_or(rect.extent);
    let (x0, y0) = (rect.offset.x.max(0), rect.offset.y.max(0));
    let x1 = (rect.offset.x + rect.extent.width as i32).min(extent.width as i32);
    let y1 = (rect.offset.y + rect.extent.height as i32).min(extent.height as i32);
    let scissor = vk::Rect2D {
        offset: vk::Offset2D { x: x0, y: y0 },
        extent: vk::Extent2D {
            width: (x1 - x0).max(0) as u32,
            height: (y1 - y0).max(0) as u32,
        },
    };
    // SAFETY: called inside graphics passes whose pipelines have dynamic viewport/scissor.
    unsafe {
        pc.device().cmd_set_viewport(pc.cmd, 0, &[viewport]);
        pc.device().cmd_set_scissor(pc.cmd, 0, &[scissor]);
    }
}

impl GpuLight {
    fn zeroed_light() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}
