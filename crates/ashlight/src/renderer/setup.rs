//! A frame worked out on the CPU and uploaded: the settings a render uses, the scene's
//! upload (kept for the next frame of the same scene), the environment, and the colour passes
//! every way of rendering adds.

use super::Renderer;
use crate::camera::{self, ResolvedCamera};
use crate::options::{RenderOptions, ShadowMode};
use crate::render_scene::{default_light_rig, Object, RenderScene};
use crate::{Error, Result};
use ash::vk;
use ashlight_graph::{Graph, Handle, Image};
use ashlight_passes::textures::{EnvironmentMaps, EnvironmentOptions};
use ashlight_passes::{
    Camera, GpuScene, LightDesc, LightingRenderer, LightingSettings, PreparedFrame, SceneInput,
    SceneObject, ShadowTechniques, TonemapOutput, TonemapParams,
};
use ashlight_scene::{Material, Texture};
use std::sync::Arc;
use std::time::Instant;

/// A scene on the GPU with what it was made from, to recognise the same scene again.
pub(super) struct UploadedScene {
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
        // Poses are the frame's: objects that differ only in them share the upload.
        let placed_alike = |a: &Object, b: &Object| {
            a.world == b.world
                && a.material == b.material
                && a.casts_shadows == b.casts_shadows
                && a.planar_receiver == b.planar_receiver
                && a.deforming.as_ref().map(|d| d.deformable)
                    == b.deforming.as_ref().map(|d| d.deformable)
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

/// Adds the lighting, the supersampling downsample and the tone map of `setup` to `graph`,
/// drawing the scene as `input` (from `LightingRenderer::add_deformation`) has it; returns the
/// linear HDR image and the tone-mapped, sRGB-encoded one, both of the output size.
pub(crate) fn add_colour<'a>(
    lighting: &'a LightingRenderer,
    graph: &mut Graph<'a>,
    (setup, input): (&'a FrameSetup, SceneInput<'a>),
    output: TonemapOutput,
) -> Result<(Handle<Image>, Handle<Image>)> {
    let mut hdr = lighting.add_lighting(graph, &setup.prepared, input)?;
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

/// The lights a render uses: the scene's (the default rig when it has none), scaled by
/// `options.light_scale`, at most `MAX_LIGHTS`.
fn frame_lights(scene: &RenderScene, options: &RenderOptions) -> Vec<LightDesc> {
    let mut lights: Vec<LightDesc> = if scene.lights.is_empty() {
        default_light_rig(&scene.bounds())
    } else {
        scene.lights.clone()
    };
    for l in &mut lights {
        l.ambient *= options.light_scale;
        l.diffuse *= options.light_scale;
        l.specular *= options.light_scale;
    }
    if lights.len() > ashlight_passes::MAX_LIGHTS {
        tracing::warn!(
            "the scene has {} lights; the first {} are used",
            lights.len(),
            ashlight_passes::MAX_LIGHTS
        );
        lights.truncate(ashlight_passes::MAX_LIGHTS);
    }
    lights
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
    if let Some(v) = options.viewer {
        s.viewer = v;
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

impl Renderer {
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
        // A scene that carries its animation is drawn at the moment `options.time` names.
        let posed;
        let scene = match (options.time, &scene.animation) {
            (Some(time), Some(a)) => {
                posed = a.source.at(a.animation, time);
                &posed
            }
            _ => scene,
        };
        if scene.objects.is_empty() {
            tracing::warn!(
                "scene {:?} has nothing to draw: the image shows only its background",
                scene.name
            );
        }
        let (w, h) = (options.width, options.height);
        let factor = options.ssaa.max(1);
        let camera = camera::resolve(scene, &options.camera, w, h)?;
        let settings = effective_settings(scene, options);
        let lights = frame_lights(scene, options);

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
        let poses: Vec<Option<&ashlight_passes::ObjectPose>> = scene
            .objects
            .iter()
            .map(|o| o.deforming.as_ref().map(|d| &d.pose))
            .collect();
        self.lighting
            .prepare_deformation(&mut prepared, &gpu_scene, &poses)?;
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
                deformable: o.deforming.as_ref().map(|d| d.deformable),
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
}
