//! [`Renderer`]: one Vulkan context, the lighting passes, and everything needed to turn a
//! [`RenderScene`] and [`RenderOptions`] into a [`RenderOutput`]. Several renders reuse the
//! same device, pipelines and pooled transients.

use crate::camera::{self, ResolvedCamera};
use crate::embed::RecordedFrame;
use crate::options::{Aov, RenderOptions, ShadowMode};
use crate::output::{AovImage, Readback, RenderOutput, Timings};
use crate::render_scene::{default_light_rig, Object, RenderScene};
use crate::{Error, Result};
use ash::vk;
use ashlight_device::{Access, Context, ContextDesc, FrameRing, ReadbackImage};
use ashlight_graph::passes::{
    Camera, GpuScene, LightDesc, LightingRenderer, LightingSettings, PreparedFrame, SceneObject,
    ShadowTechniques, TonemapOutput, TonemapParams,
};
use ashlight_graph::pipeline_cache::{PipelineCacheFile, PipelineCacheStatus};
use ashlight_graph::textures::{CacheDir, EnvironmentMaps, EnvironmentOptions};
use ashlight_graph::{Executor, Graph, Handle, Image};
use ashlight_scene::{Material, Texture};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

/// Renders scenes: to memory ([`Renderer::render`]), or into an image a host application
/// owns ([`Renderer::record_into`], [`Renderer::submit_into`]).
///
/// Dropping it frees every Vulkan object it created (through the context's deferred
/// destruction) and nothing else.
pub struct Renderer {
    pub(crate) ctx: Context,
    pub(crate) lighting: LightingRenderer,
    pub(crate) executor: Executor,
    pub(crate) ring: FrameRing,
    /// The frame [`Renderer::record_into`] recorded for the host, until
    /// [`Renderer::frame_finished`].
    pub(crate) recorded: Option<RecordedFrame>,
    /// Identifies recorded frames.
    pub(crate) frames_recorded: u64,
    /// Environment maps loaded for `--hdri`, by path (loading one reads the disk cache or
    /// runs the precomputation).
    environments: std::collections::HashMap<std::path::PathBuf, std::sync::Arc<EnvironmentMaps>>,
    /// The last scene uploaded, kept for the next render of the same scene (a host or the
    /// viewer renders one scene frame after frame).
    uploaded: Option<UploadedScene>,
    /// The context's pipeline cache on disk: loaded before the first pipeline is made,
    /// saved when the renderer is dropped ([`Renderer::save_pipeline_cache`]).
    pipeline_cache: PipelineCacheFile,
}

impl Drop for Renderer {
    /// Releases a recorded frame the host did not, then saves the pipeline cache (a failure
    /// is logged: the next start compiles again).
    fn drop(&mut self) {
        self.release_unfinished_frame();
        if let Err(e) = self.save_pipeline_cache() {
            tracing::warn!("pipeline cache not saved: {e}");
        }
    }
}

/// A scene on the GPU with what it was made from, to recognise the same scene again.
struct UploadedScene {
    objects: Vec<Object>,
    materials: Vec<Material>,
    textures: Vec<Texture>,
    /// [`GpuScene::may_defer`] of the frame it was made for.
    may_defer: bool,
    scene: Arc<GpuScene>,
}

impl UploadedScene {
    /// Whether this upload serves `scene` in frames that `may_defer`: the same objects,
    /// materials and textures (compared by value, images by pointer first; where each
    /// object is and what it is made of before its vertices), and the geometry textures of
    /// deferred shading when the frames may use them.
    fn made_from(&self, scene: &RenderScene, may_defer: bool) -> bool {
        let placed_alike = |a: &Object, b: &Object| {
            a.world == b.world
                && a.material == b.material
                && a.casts_shadows == b.casts_shadows
                && a.planar_receiver == b.planar_receiver
        };
        (self.may_defer || !may_defer)
            && self.objects.len() == scene.objects.len()
            && self
                .objects
                .iter()
                .zip(&scene.objects)
                .all(|(a, b)| placed_alike(a, b))
            && self.materials == scene.materials
            && self.textures == scene.textures
            && self
                .objects
                .iter()
                .zip(&scene.objects)
                .all(|(a, b)| a.primitive == b.primitive)
    }
}

/// A frame worked out on the CPU and uploaded ([`Renderer::setup_frame`]).
pub(crate) struct FrameSetup {
    pub(crate) camera: ResolvedCamera,
    pub(crate) settings: LightingSettings,
    pub(crate) lights: Vec<LightDesc>,
    pub(crate) scene: Arc<GpuScene>,
    pub(crate) prepared: PreparedFrame,
    pub(crate) upload_ms: f64,
    /// The previous render's upload was used again (`upload_ms` is then 0).
    pub(crate) scene_reused: bool,
    /// The output size (before supersampling).
    pub(crate) size: vk::Extent2D,
    /// The supersampling factor.
    pub(crate) factor: u32,
    /// Unpremultiply in the tone map (transparent background).
    pub(crate) transparent: bool,
}

/// Adds the lighting, the supersampling downsample and the tone map of `setup` to `graph`;
/// returns the linear HDR image and the tone-mapped, sRGB-encoded one, both of the output
/// size.
pub(crate) fn add_colour<'a>(
    lighting: &'a LightingRenderer,
    graph: &mut Graph<'a>,
    setup: &'a FrameSetup,
    output: TonemapOutput,
) -> Result<(Handle<Image>, Handle<Image>)> {
    let mut hdr = lighting.add_lighting(graph, &setup.prepared, &setup.scene)?;
    // Supersampled frames are averaged down first: their drawn region is left unknown.
    let mut drawn = lighting.drawn_region(&setup.prepared, &setup.scene);
    if setup.factor > 1 {
        hdr = lighting.add_downsample(graph, hdr, setup.size);
        drawn = None;
    }
    let ldr = lighting.add_tonemap(
        graph,
        hdr,
        setup.size,
        TonemapParams {
            operator: setup.settings.tonemap,
            exposure_ev: setup.settings.exposure_ev,
            output,
            unpremultiply: setup.transparent,
            drawn,
        },
    );
    Ok((hdr, ldr))
}

/// The settings a render uses: the scene's preset with the options applied.
pub fn effective_settings(scene: &RenderScene, options: &RenderOptions) -> LightingSettings {
    let mut s = scene.preset.settings;
    if let Some(m) = options.shading {
        s.model = m;
    }
    if let Some(m) = options.phong_mode {
        s.mode = m;
    }
    if let Some(w) = options.wireframe {
        s.wireframe = w;
    }
    if let Some(shadows) = options.shadows {
        s.shadows.techniques = match shadows {
            ShadowMode::Off => ShadowTechniques {
                maps: false,
                planar: false,
            },
            ShadowMode::Map => ShadowTechniques {
                maps: true,
                planar: false,
            },
            ShadowMode::Planar => ShadowTechniques {
                maps: false,
                planar: true,
            },
            ShadowMode::Both => ShadowTechniques {
                maps: true,
                planar: true,
            },
        };
    }
    s.shadows.map_size = options.shadow_map_size;
    s.shadows.pcf_radius = options.pcf;
    if let Some(a) = options.ambient {
        s.global_ambient = a;
    }
    s.msaa = options.msaa;
    s.msaa_shading = options.msaa_shading;
    s.tonemap = options.tonemap;
    s.exposure_ev = options.exposure;
    s.background = if options.transparent {
        [0.0; 4]
    } else {
        options.background
    };
    s
}

fn texels(image: &ReadbackImage, channels: usize) -> Vec<f32> {
    let bytes = image.tight();
    match image.format {
        vk::Format::R32_UINT => bytes
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f32)
            .collect(),
        vk::Format::R32_SFLOAT => bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
        _ => (0..image.height)
            .flat_map(|y| (0..image.width).map(move |x| (x, y)))
            .flat_map(|(x, y)| image.rgba_f32(x, y).into_iter().take(channels))
            .collect(),
    }
}

impl Renderer {
    /// A renderer on the device `ASHLIGHT_DEVICE` names (or the best one), validation as
    /// `ASHLIGHT_VALIDATION` says.
    pub fn new() -> Result<Self> {
        Self::with_context(Context::new(ContextDesc::default())?)
    }

    /// A renderer on an existing context. Pipelines come from, and go to, the pipeline
    /// cache file of the context's device in the default cache folder (see
    /// [`CacheDir::Default`]; [`Renderer::with_context_and_cache`] names another).
    pub fn with_context(ctx: Context) -> Result<Self> {
        Self::with_context_and_cache(ctx, &CacheDir::Default)
    }

    /// A renderer on an existing context whose pipeline cache file is in `cache`
    /// ([`CacheDir::Disabled`]: none).
    pub fn with_context_and_cache(ctx: Context, cache: &CacheDir) -> Result<Self> {
        crate::embed::check_renderer_requirements(&ctx)?;
        let pipeline_cache = PipelineCacheFile::load(&ctx, cache);
        Ok(Self {
            pipeline_cache,
            lighting: LightingRenderer::new(&ctx, 1)?,
            executor: Executor::new(&ctx, 1),
            ring: FrameRing::new(&ctx, 1)?,
            recorded: None,
            frames_recorded: 0,
            environments: std::collections::HashMap::new(),
            uploaded: None,
            ctx,
        })
    }

    /// The Vulkan context.
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// Writes the context's pipeline cache to its file now (dropping the renderer does it
    /// too), when it holds something new. Returns whether it wrote.
    pub fn save_pipeline_cache(&mut self) -> Result<bool> {
        Ok(self.pipeline_cache.save(&self.ctx)?)
    }

    /// What loading the pipeline cache file found.
    pub fn pipeline_cache_status(&self) -> &PipelineCacheStatus {
        self.pipeline_cache.status()
    }

    /// Lets go of the last scene's upload, which the renderer keeps so that the next render
    /// of the same scene (compared by value) skips uploading it: its buffers, textures
    /// and mip chains, the renderer's references to the scene's images, and the kept shadow
    /// maps. The next render uploads its scene anew. (GPU memory a recorded frame still uses
    /// goes once the frame is released.)
    pub fn release_scene(&mut self) {
        self.uploaded = None;
        self.lighting.release_shadow_maps();
    }

    /// Works out a frame of `scene` with `options` on the CPU, uploads its geometry and
    /// writes frame slot 0's uniforms: the part of a render that [`Renderer::render`] and the
    /// embedding API ([`Renderer::record_into`], [`Renderer::submit_into`]) share. The
    /// previous frame must have finished (see [`Renderer::begin_frame`]).
    pub(crate) fn setup_frame(
        &mut self,
        scene: &RenderScene,
        options: &RenderOptions,
    ) -> Result<FrameSetup> {
        options.validate()?;
        if scene.objects.is_empty() {
            return Err(Error::InvalidOption(format!(
                "scene {:?} has no triangles to draw",
                scene.name
            )));
        }
        let (w, h) = (options.width, options.height);
        let factor = options.ssaa.max(1);
        let camera = camera::resolve(scene, &options.camera, w, h)?;
        let settings = effective_settings(scene, options);
        let bounds = scene.bounds();
        let mut lights: Vec<LightDesc> = if scene.lights.is_empty() {
            default_light_rig(&bounds)
        } else {
            scene.lights.clone()
        };
        for l in &mut lights {
            l.ambient *= options.light_scale;
            l.diffuse *= options.light_scale;
            l.specular *= options.light_scale;
        }
        if lights.len() > ashlight_graph::passes::MAX_LIGHTS {
            tracing::warn!(
                "the scene has {} lights; the first {} are used",
                lights.len(),
                ashlight_graph::passes::MAX_LIGHTS
            );
            lights.truncate(ashlight_graph::passes::MAX_LIGHTS);
        }

        self.configure_environment(scene, options)?;
        let big = vk::Extent2D {
            width: w * factor,
            height: h * factor,
        };
        let may_defer = GpuScene::may_defer(Some(&settings));
        let reusable = self
            .uploaded
            .as_ref()
            .filter(|u| u.made_from(scene, may_defer))
            .map(|u| u.scene.clone());
        let (gpu_scene, mut prepared, upload_ms, scene_reused) = if let Some(gpu_scene) = reusable {
            tracing::debug!("the scene is unchanged: its upload is used again");
            let prepared = self.lighting.prepare_frame(
                0,
                big,
                &gpu_scene,
                &camera.camera,
                &lights,
                &settings,
            )?;
            (gpu_scene, prepared, 0.0, true)
        } else {
            // The previous frame has finished (see above): its scene can go before this one
            // is uploaded, so that two are never held at once.
            self.uploaded = None;
            let (gpu_scene, prepared, upload_ms) =
                self.upload_and_prepare(scene, &settings, big, &camera.camera, &lights)?;
            let gpu_scene = Arc::new(gpu_scene);
            self.uploaded = Some(UploadedScene {
                objects: scene.objects.clone(),
                materials: scene.materials.clone(),
                textures: scene.textures.clone(),
                may_defer,
                scene: gpu_scene.clone(),
            });
            (gpu_scene, prepared, upload_ms, false)
        };
        let v = camera.viewport;
        if v.extent.width != w || v.extent.height != h {
            prepared.set_viewport(vk::Rect2D {
                offset: vk::Offset2D {
                    x: v.offset.x * factor as i32,
                    y: v.offset.y * factor as i32,
                },
                extent: vk::Extent2D {
                    width: v.extent.width * factor,
                    height: v.extent.height * factor,
                },
            });
        }
        Ok(FrameSetup {
            camera,
            settings,
            lights,
            scene: gpu_scene,
            prepared,
            upload_ms,
            scene_reused,
            size: vk::Extent2D {
                width: w,
                height: h,
            },
            factor,
            transparent: options.transparent,
        })
    }

    /// Gathers `scene` for frames with `settings` and uploads it on a second thread while
    /// this one prepares the frame and creates its pipelines: both take tens of
    /// milliseconds, and pipeline creation leaves cores idle once only the longest compile is
    /// left. Returns the scene, the frame and the upload's milliseconds.
    fn upload_and_prepare(
        &mut self,
        scene: &RenderScene,
        settings: &LightingSettings,
        size: vk::Extent2D,
        camera: &Camera,
        lights: &[LightDesc],
    ) -> Result<(GpuScene, PreparedFrame, f64)> {
        let objects: Vec<SceneObject<'_>> = scene
            .objects
            .iter()
            .map(|o| SceneObject {
                primitive: &o.primitive,
                world: o.world,
                material: &scene.materials[o.material.min(scene.materials.len().saturating_sub(1))],
                casts_shadows: o.casts_shadows,
                planar_receiver: o.planar_receiver,
            })
            .collect();
        let pending = GpuScene::prepare(&self.ctx, &objects, Some(settings))?;
        let (ctx, lighting, pending) = (&self.ctx, &mut self.lighting, &pending);
        let (prepared, uploaded) = std::thread::scope(|threads| {
            let upload = threads.spawn(|| {
                let start = Instant::now();
                let gpu_scene = pending.upload(ctx, &scene.textures);
                (gpu_scene, start.elapsed().as_secs_f64() * 1e3)
            });
            let prepared =
                lighting.prepare_frame(0, size, pending.layout(), camera, lights, settings);
            // A panic there is a bug: it goes on here as it would have on this thread.
            let uploaded = upload
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (prepared, uploaded)
        });
        let (gpu_scene, upload_ms) = uploaded;
        Ok((gpu_scene?, prepared?, upload_ms))
    }

    /// Selects the environment of `options.hdri`, else the scene's own, else none. Maps are
    /// loaded once per file (or per scene environment) and then kept.
    fn configure_environment(
        &mut self,
        scene: &RenderScene,
        options: &RenderOptions,
    ) -> Result<()> {
        let (key, source) = match (&options.hdri, &scene.environment) {
            (Some(path), _) => (path.clone(), None),
            (None, Some(image)) => (
                std::path::PathBuf::from(format!("builtin:{}", scene.name)),
                Some(image.clone()),
            ),
            (None, None) => {
                self.lighting.set_environment(None, 0.0, false);
                return Ok(());
            }
        };
        let maps = match self.environments.get(&key) {
            Some(m) => m.clone(),
            None => {
                let loaded = match &source {
                    Some(image) => EnvironmentMaps::from_equirect(
                        &self.ctx,
                        image,
                        &EnvironmentOptions::default(),
                    ),
                    None => EnvironmentMaps::load(&self.ctx, &key, &EnvironmentOptions::default()),
                };
                let maps = std::sync::Arc::new(loaded.map_err(|e| Error::Image {
                    path: key.clone(),
                    detail: e.to_string(),
                })?);
                self.environments.insert(key, maps.clone());
                maps
            }
        };
        self.lighting
            .set_environment(Some(maps), options.hdri_intensity, !options.transparent);
        Ok(())
    }

    /// Renders `scene` and reads back the images `readback` names.
    pub fn render(
        &mut self,
        scene: &RenderScene,
        options: &RenderOptions,
        readback: Readback,
    ) -> Result<RenderOutput> {
        self.begin_frame()?;
        let setup = self.setup_frame(scene, options)?;
        let (w, h) = (options.width, options.height);
        let FrameSetup {
            ref camera,
            ref settings,
            ref lights,
            scene: ref gpu_scene,
            upload_ms,
            scene_reused,
            ..
        } = setup;
        let v = camera.viewport;
        // AOVs at the output size, never supersampled.
        let aov_frame = if options.aovs.is_empty() {
            None
        } else {
            self.lighting.prepare_aovs()?;
            let small = vk::Extent2D {
                width: w,
                height: h,
            };
            let mut f = self.lighting.prepare_frame(
                0,
                small,
                gpu_scene,
                &camera.camera,
                lights,
                settings,
            )?;
            if v.extent.width != w || v.extent.height != h {
                f.set_viewport(v);
            }
            Some(f)
        };

        let compile_start = Instant::now();
        let cmd = self.ring.begin()?;
        let mut graph = Graph::new();
        let sixteen_bit = readback == Readback::Ldr16;
        let output = if sixteen_bit {
            TonemapOutput::Float32
        } else {
            TonemapOutput::Unorm8
        };
        let (hdr, ldr) = add_colour(&self.lighting, &mut graph, &setup, output)?;
        let read_hdr = readback == Readback::Hdr;
        if read_hdr {
            graph.export(hdr, Access::TransferRead);
        }
        graph.export(ldr, Access::TransferRead);
        let aov_targets = if let Some(aov_frame) = &aov_frame {
            let t = self.lighting.add_aovs(&mut graph, aov_frame, gpu_scene)?;
            for h in [t.depth, t.normal, t.albedo, t.instance] {
                graph.export(h, Access::TransferRead);
            }
            Some(t)
        } else {
            None
        };
        let compiled = graph.compile()?;
        let compile_ms = compile_start.elapsed().as_secs_f64() * 1e3;
        let slot = self.ring.slot();
        let outputs = self.executor.execute(compiled, cmd, slot)?;
        let wait_start = Instant::now();
        self.ring.end(&[], &[])?;
        self.ring.wait_all()?;
        self.lighting.frame_finished(setup.prepared.slot());

        let read = |h| -> Result<ReadbackImage> {
            let image = outputs
                .image(h)
                .ok_or_else(|| Error::InvalidOption("an output image was not exported".into()))?;
            Ok(self.ctx.read_image(&image, Access::TransferRead, 0, 0)?)
        };
        let hdr_image = read_hdr.then(|| read(hdr)).transpose()?;
        let ldr_image = read(ldr)?;
        let mut aovs = BTreeMap::new();
        if let Some(t) = aov_targets {
            for (aov, handle, channels) in [
                (Aov::Depth, t.depth, 1),
                (Aov::Normal, t.normal, 3),
                (Aov::Albedo, t.albedo, 3),
                (Aov::Instance, t.instance, 1),
            ] {
                if options.aovs.contains(&aov) {
                    aovs.insert(
                        aov.name(),
                        AovImage {
                            channels,
                            data: texels(&read(handle)?, channels),
                        },
                    );
                }
            }
        }
        let gpu_wait_ms = wait_start.elapsed().as_secs_f64() * 1e3;
        let passes = self
            .executor
            .timings(slot)?
            .into_iter()
            .map(|t| (t.name, t.gpu_ns.map(|n| n * 1e-6), t.cpu_record_ns * 1e-6))
            .collect();
        let (ldr8, ldr16) = if sixteen_bit {
            let texels = ldr_image.rgba_f32_texels();
            let quantized = texels
                .iter()
                .map(|c| c.map(|v| (v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16));
            (None, Some(quantized.collect()))
        } else {
            (Some(ldr_image.rgba8_texels()), None)
        };
        Ok(RenderOutput {
            width: w,
            height: h,
            hdr: hdr_image.map(|image| image.rgba_f32_texels()),
            ldr8,
            ldr16,
            aovs,
            camera: setup.camera,
            timings: Timings {
                passes,
                upload_ms,
                scene_reused,
                compile_ms,
                gpu_wait_ms,
            },
        })
    }
}

/// What `--meta` writes about a camera: intrinsics and extrinsics with the convention stated.
pub fn camera_meta(c: &ResolvedCamera) -> serde_json::Value {
    let world_from_camera = camera::world_from_camera(c);
    serde_json::json!({
        "convention": "right-handed world; the camera looks down its local -Z with +Y up; image row 0 is the top; matrices are column-major arrays of 16",
        "projection": if c.fov_y.is_some() { "perspective" } else { "orthographic" },
        "position": c.eye.to_array(),
        "fov_y_degrees": c.fov_y.map(|f| f.to_degrees()),
        "ortho_half_height": c.half_height,
        "near": c.near,
        "far": c.far,
        "intrinsics": c.intrinsics().map(|[fx, fy, cx, cy]| serde_json::json!({ "fx": fx, "fy": fy, "cx": cx, "cy": cy })),
        "viewport": [c.viewport.offset.x, c.viewport.offset.y, c.viewport.extent.width, c.viewport.extent.height],
        "world_from_camera": world_from_camera.to_cols_array(),
        "camera_from_world": c.camera.view_from_world.to_cols_array(),
        "clip_from_camera": c.camera.clip_from_view.to_cols_array(),
    })
}
