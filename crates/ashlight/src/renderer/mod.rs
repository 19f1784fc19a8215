//! [`Renderer`]: one Vulkan context, the lighting passes, and everything needed to turn a
//! [`crate::RenderScene`] and [`crate::RenderOptions`] into a [`crate::RenderOutput`]
//! (`render.rs`) or into a host application's image (`embed.rs`). Several renders reuse the
//! same device, pipelines and pooled transients; `setup.rs` works out and uploads a frame.

pub mod embed;
mod render;
mod setup;

use crate::Result;
use ashlight_device::{Context, ContextDesc, FrameRing, ImageReadback};
use ashlight_graph::Executor;
use ashlight_passes::pipeline_cache::{PipelineCacheFile, PipelineCacheStatus};
use ashlight_passes::textures::{CacheDir, EnvironmentMaps};
use ashlight_passes::LightingRenderer;
use embed::RecordedFrame;
pub use render::camera_meta;
pub use setup::effective_settings;
use setup::UploadedScene;
pub(crate) use setup::{add_colour, FrameSetup};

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
    /// Where [`Renderer::render`] copies its images for the host, kept between renders.
    readbacks: Readbacks,
}

/// The host buffers a render's tone-mapped and HDR images are copied into.
#[derive(Default)]
struct Readbacks {
    ldr: ImageReadback,
    hdr: ImageReadback,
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
        embed::check_renderer_requirements(&ctx)?;
        let lighting = LightingRenderer::new(&ctx, 1)?;
        Self::assemble(ctx, cache, lighting)
    }

    /// Another renderer on this one's context that shares its pipelines (and no pipeline
    /// cache file): renderers drawing on several threads at once compile each pipeline
    /// once between them, and one that needs a pipeline the other is compiling waits for
    /// it. Scenes, frames and everything else are each renderer's own.
    pub fn sharing_pipelines(&self) -> Result<Self> {
        let lighting = self.lighting.sharing_pipelines(1)?;
        Self::assemble(self.ctx.clone(), &CacheDir::Disabled, lighting)
    }

    /// How many scene pipelines (forward, shadow, deferred, …) it has made so far, with the
    /// renderers it shares them with: each is made once, when a frame first needs it.
    pub fn pipelines_made(&self) -> usize {
        self.lighting.pipelines_made()
    }

    /// A renderer of `lighting` on `ctx` with the pipeline cache file in `cache`.
    fn assemble(ctx: Context, cache: &CacheDir, lighting: LightingRenderer) -> Result<Self> {
        let pipeline_cache = PipelineCacheFile::load(&ctx, cache);
        Ok(Self {
            pipeline_cache,
            lighting,
            executor: Executor::new(&ctx, 1),
            ring: FrameRing::new(&ctx, 1)?,
            recorded: None,
            frames_recorded: 0,
            environments: std::collections::HashMap::new(),
            uploaded: None,
            readbacks: Readbacks::default(),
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
}
