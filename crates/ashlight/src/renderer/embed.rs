//! Embedding: rendering into an image a host application owns, on the host's own device.
//!
//! A host that already uses Vulkan:
//! 1. creates its instance and device with what [`Context::requirements`] lists (Vulkan 1.3,
//!    `synchronization2`, `dynamicRendering`, `timelineSemaphore`, and `VK_KHR_push_descriptor`
//!    for the renderer; the optional features and extensions it can, such as
//!    `VK_EXT_shader_stencil_export` for deferred MSAA shading);
//! 2. hands them over with [`Renderer::from_external`] (or [`Context::from_external`] and
//!    [`Renderer::with_context`]) — ashlight borrows them and never destroys them;
//! 3. renders a [`RenderScene`] into its image, described by a [`HostTarget`], in one of two
//!    synchronisation modes:
//!    - **(a) record**: [`Renderer::record_into`] records into the host's command buffer; the
//!      host submits it and calls [`Renderer::frame_finished`] once that submission has
//!      finished;
//!    - **(b) submit**: [`Renderer::submit_into`] records and submits on the shared queue,
//!      waiting on and signalling the host's semaphores (binary or timeline);
//! 4. drops the renderer: everything ashlight created (memory, images, buffers, pipelines,
//!    command pools, its timeline semaphore, its debug messenger) is destroyed, and nothing of
//!    the host's. The drop waits for ashlight's own submissions; drop the renderer after
//!    releasing its recorded frame (otherwise the drop falls back to `vkDeviceWaitIdle`,
//!    which needs that no host thread uses any queue of the device meanwhile). When the host
//!    kept clones of the renderer's [`Context`], ashlight's objects are destroyed by the
//!    next garbage collection or when the last clone goes.
//!
//! # Sharing the queue
//! ashlight submits only to the queue given in [`ExternalDevice`], from the calling thread,
//! inside [`Renderer::submit_into`] and the uploads of every rendering call. Vulkan requires
//! submissions and presents on one queue to be externally synchronised: the host must not use
//! that queue concurrently with an ashlight call, e.g. by taking
//! [`Context::lock_queue`] around its own `vkQueueSubmit2`/`vkQueuePresentKHR`. Every
//! ashlight submission signals ashlight's own timeline semaphore, which the host never needs
//! to touch. The renderer keeps one frame in flight: each rendering call first waits (on the
//! CPU) for ashlight's previous submission. Texture uploads are submitted without waiting
//! for them: the frame's commands, recorded into the host's command buffer and submitted to
//! that same queue, come after them in submission order and see the finished textures.
//!
//! # Frame after frame
//! Every rendering call works out its frame from the scene and options it is given, but the
//! renderer keeps the last scene's upload (buffers, textures, mip chains) and uses it again
//! when the next call's scene is the same (equal objects, materials and textures), and keeps
//! its shadow maps while that scene, the lights' shadow cameras and the shadow-map size and
//! bias stay the same (a frame counts once [`Renderer::frame_finished`] released it, or once
//! [`Renderer::submit_into`] submitted it; [`Renderer::frame_abandoned`] releases a frame
//! that never ran). A host that moves only the camera pays for neither again; any change to
//! the scene uploads it anew. [`Renderer::release_scene`] lets go of the kept upload and
//! shadow maps.
//!
//! ashlight never creates a window, surface or swapchain for the host; it binds descriptors
//! with push descriptors (no descriptor pools) and allocates memory with its own internal
//! gpu-allocator instance.
//!
//! # Colour in the host image
//! The tone map writes sRGB-encoded 8-bit values (`R8G8B8A8_UNORM` holding the sRGB encoding,
//! exactly what [`Renderer::render`] returns as PNG pixels). They reach the host image as
//! follows, so that the *displayed* colour is the same for every format:
//! - `R8G8B8A8_UNORM` / `R8G8B8A8_SRGB`: copied bit for bit (`vkCmdCopyImage`). An `_SRGB`
//!   image stores the sRGB encoding, so its bytes are those of the PNG.
//! - other `_SRGB` formats (e.g. the common swapchain format `B8G8R8A8_SRGB`): the bits are
//!   first copied into an `R8G8B8A8_SRGB` image — which reinterprets them as the sRGB encoding
//!   they are — and then blitted (`vkCmdBlitImage`): the blit decodes to linear and the
//!   destination re-encodes, with the channel order converted (exact up to rounding, ±1/255).
//! - any other format (`B8G8R8A8_UNORM`, `A2B10G10R10_UNORM_PACK32`, float formats, ...):
//!   blitted from the sRGB-encoded values, so the image holds **sRGB-encoded (display-ready)
//!   values**, as a `_UNORM` swapchain expects; it is not scene-linear.
//!
//! The host image needs `TRANSFER_DST` usage (and `BLIT_DST` format support when it is
//! blitted), one mip level and one array layer, and `options.width × options.height` is
//! replaced by its extent. Auxiliary outputs (`options.aovs`) are not produced.

use super::{add_colour, FrameSetup};
use crate::{Error, RenderOptions, RenderScene, Renderer, Result};
use ash::vk;
use ashlight_device::{Access, Context, DeviceError, ExternalDevice, ExternalSubmission};
use ashlight_graph::{
    FrameOutputs, Graph, GraphError, Handle, Image, ImageInfo, ImportedImage, PassKind,
    ResolvedImage,
};
use ashlight_passes::TonemapOutput;

/// The format the tone map writes (sRGB-encoded values in a UNORM image).
const LDR: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// The same bits, read as the sRGB encoding they hold.
const LDR_AS_SRGB: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// An image the host owns, for ashlight to render into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HostTarget {
    /// The image: 2D, one mip level, one array layer, `TRANSFER_DST` usage.
    pub image: vk::Image,
    /// A view of it (recorded for the graph; ashlight writes with transfer commands and does
    /// not need it — `vk::ImageView::null()` is accepted).
    pub view: vk::ImageView,
    /// Its format (see the module documentation for how colour is written to it).
    pub format: vk::Format,
    /// Its extent: the size ashlight renders at.
    pub extent: vk::Extent2D,
    /// How the host last used it: its layout and the accesses ashlight's first barrier must
    /// wait for (e.g. [`Access::Nothing`] for a freshly acquired swapchain image whose contents
    /// may be discarded, [`Access::ColorAttachmentWrite`] after the host drew into it).
    pub before: Access,
    /// How ashlight must leave it: its layout and the accesses the host will make next (e.g.
    /// [`Access::Present`], [`Access::SampledRead`], [`Access::TransferRead`]).
    pub after: Access,
    /// The queue family that owns it: the context's queue family, or
    /// `vk::QUEUE_FAMILY_IGNORED` for an image created with `VK_SHARING_MODE_CONCURRENT`.
    /// ashlight makes no queue-family ownership transfers; the host transfers ownership to
    /// the context's family first.
    pub queue_family: u32,
}

/// A frame recorded into a host command buffer by [`Renderer::record_into`]. Give it back
/// with [`Renderer::frame_finished`] once the host's submission has finished.
#[must_use = "give the token back with Renderer::frame_finished once the submission finished"]
#[derive(Debug, PartialEq, Eq, Hash)]
pub struct FrameToken {
    id: u64,
}

impl FrameToken {
    /// The frame's number (1 for the first frame recorded by this renderer).
    pub fn id(&self) -> u64 {
        self.id
    }
}

/// What a frame recorded for the host keeps alive until [`Renderer::frame_finished`].
pub(crate) struct RecordedFrame {
    id: u64,
    /// The uploaded geometry and the frame's CPU-side state the commands refer to.
    setup: FrameSetup,
    /// The frame's outputs (references to pooled images).
    _outputs: FrameOutputs,
    /// Pauses deferred destruction: objects dropped while the host's submission may still
    /// run (e.g. per-frame views) are destroyed only after it finished.
    _external: ExternalSubmission,
}

/// Refuses a context the render passes cannot use: they bind with push descriptors.
pub(crate) fn check_renderer_requirements(ctx: &Context) -> Result<()> {
    if ctx.push_descriptor().is_some() {
        return Ok(());
    }
    let name = ash::khr::push_descriptor::NAME
        .to_string_lossy()
        .into_owned();
    Err(if ctx.ownership().device {
        DeviceError::ExtensionMissing { name }
    } else {
        DeviceError::HostRequirementNotEnabled {
            device: ctx.adapter().name.clone(),
            missing: format!("{name} (required by ashlight's render passes)"),
        }
    }
    .into())
}

fn is_srgb(format: vk::Format) -> bool {
    format!("{format:?}").contains("SRGB")
}

/// Checks `target` against the context before anything is recorded.
fn validate_target(ctx: &Context, target: &HostTarget) -> Result<()> {
    let bad = |m: String| Err(Error::InvalidTarget(m));
    let vk::Extent2D { width, height } = target.extent;
    if target.image == vk::Image::null() {
        return bad("the image is null".into());
    }
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return bad(format!(
            "extent {width}x{height} must be between 1x1 and 16384x16384"
        ));
    }
    let family = ctx.graphics_queue().family;
    if target.queue_family != family && target.queue_family != vk::QUEUE_FAMILY_IGNORED {
        return bad(format!(
            "the image belongs to queue family {}, ashlight's queue is in family {family}; \
             transfer ownership first",
            target.queue_family
        ));
    }
    if matches!(target.after, Access::Nothing) {
        return bad("`after` must be a real access (its layout is what the host gets)".into());
    }
    // SAFETY: the physical device belongs to the context's instance.
    let features = unsafe {
        ctx.instance()
            .get_physical_device_format_properties(ctx.physical_device(), target.format)
    }
    .optimal_tiling_features;
    let needed = match copy_plan(target.format) {
        CopyPlan::Copy => vk::FormatFeatureFlags::TRANSFER_DST,
        _ => vk::FormatFeatureFlags::TRANSFER_DST | vk::FormatFeatureFlags::BLIT_DST,
    };
    if !features.contains(needed) {
        return bad(format!(
            "format {:?} does not support {needed:?} with optimal tiling",
            target.format
        ));
    }
    Ok(())
}

/// How the tone-mapped image reaches a host image of a given format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum CopyPlan {
    /// Same bits: one `vkCmdCopyImage`.
    Copy,
    /// Copy into an `R8G8B8A8_SRGB` image, then blit (sRGB formats of another layout).
    CopyThenBlit,
    /// Blit the sRGB-encoded values (non-sRGB formats).
    Blit,
}

fn copy_plan(format: vk::Format) -> CopyPlan {
    match format {
        LDR | LDR_AS_SRGB => CopyPlan::Copy,
        f if is_srgb(f) => CopyPlan::CopyThenBlit,
        _ => CopyPlan::Blit,
    }
}

fn whole(image: &ResolvedImage) -> [vk::Offset3D; 2] {
    [
        vk::Offset3D::default(),
        vk::Offset3D {
            x: image.extent.width as i32,
            y: image.extent.height as i32,
            z: 1,
        },
    ]
}

/// Adds a transfer pass from `src` into `dst` (same extent): a copy when `blit` is false
/// (the formats are size-compatible), a nearest-filtered blit otherwise.
fn add_transfer<'a>(
    graph: &mut Graph<'a>,
    name: &str,
    src: Handle<Image>,
    dst: Handle<Image>,
    blit: bool,
) -> Handle<Image> {
    let mut pass = graph.add_pass(name, PassKind::Compute);
    pass.transfer_src(src);
    let written = pass.transfer_dst(dst);
    pass.execute(move |pc| {
        let (s, d) = (pc.image(src)?, pc.image(dst)?);
        let (src_layout, dst_layout) = (
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        );
        let device = pc.device();
        // SAFETY: the graph's barriers put `s` in TRANSFER_SRC_OPTIMAL and `d` in
        // TRANSFER_DST_OPTIMAL before this pass; both are single-level, single-layer colour
        // images of the same extent (checked in `validate_target`), and the formats are
        // size-compatible for the copy or support BLIT_SRC/BLIT_DST for the blit.
        unsafe {
            if blit {
                let region = vk::ImageBlit::default()
                    .src_subresource(ashlight_device::COLOR_LAYER_0)
                    .src_offsets(whole(&s))
                    .dst_subresource(ashlight_device::COLOR_LAYER_0)
                    .dst_offsets(whole(&d));
                device.cmd_blit_image(
                    pc.cmd,
                    s.image,
                    src_layout,
                    d.image,
                    dst_layout,
                    &[region],
                    vk::Filter::NEAREST,
                );
            } else {
                let region = vk::ImageCopy::default()
                    .src_subresource(ashlight_device::COLOR_LAYER_0)
                    .dst_subresource(ashlight_device::COLOR_LAYER_0)
                    .extent(vk::Extent3D {
                        width: s.extent.width,
                        height: s.extent.height,
                        depth: 1,
                    });
                device.cmd_copy_image(pc.cmd, s.image, src_layout, d.image, dst_layout, &[region]);
            }
        }
        Ok::<(), GraphError>(())
    });
    written
}

/// Imports the host image and adds the passes that write the tone-mapped `ldr` into it,
/// leaving it in `target.after`.
fn add_host_output(graph: &mut Graph<'_>, ldr: Handle<Image>, target: &HostTarget) {
    let host = graph.import_image(ImportedImage {
        name: "host target".into(),
        image: target.image,
        view: target.view,
        format: target.format,
        extent: target.extent,
        mip_levels: 1,
        array_layers: 1,
        samples: 1,
        before: target.before,
        after: target.after,
    });
    let (w, h) = (target.extent.width, target.extent.height);
    match copy_plan(target.format) {
        CopyPlan::Copy => {
            add_transfer(graph, "copy to host image", ldr, host, false);
        }
        CopyPlan::CopyThenBlit => {
            let srgb = graph.create_image(ImageInfo::d2("ldr as sRGB", LDR_AS_SRGB, w, h));
            let srgb = add_transfer(graph, "ldr bits as sRGB", ldr, srgb, false);
            add_transfer(graph, "blit to host image", srgb, host, true);
        }
        CopyPlan::Blit => {
            add_transfer(graph, "blit to host image", ldr, host, true);
        }
    }
}

impl Renderer {
    /// A renderer on a host application's device: [`Context::from_external`] then
    /// [`Renderer::with_context`] (so its pipeline cache file is read from and written to the
    /// default cache folder; `Renderer::with_context_and_cache` chooses another or none).
    ///
    /// # Safety
    /// As for [`Context::from_external`].
    pub unsafe fn from_external(device: ExternalDevice) -> Result<Self> {
        // SAFETY: forwarded to the caller.
        Self::with_context(unsafe { Context::from_external(device) }?)
    }

    /// Errors with [`Error::FrameInFlight`] while a frame recorded by
    /// [`Renderer::record_into`] has not been released; otherwise waits for ashlight's own
    /// previous submission (the renderer keeps one frame in flight: frame uniforms and pooled
    /// images are reused by the next frame).
    pub(crate) fn begin_frame(&mut self) -> Result<()> {
        if self.recorded.is_some() {
            return Err(Error::FrameInFlight);
        }
        self.ring.wait_all()?;
        Ok(())
    }

    /// Sets up the frame for `target` and records it, ending with `target` written and left
    /// in `target.after`.
    fn record_for_host(
        &mut self,
        cmd: vk::CommandBuffer,
        scene: &RenderScene,
        options: &RenderOptions,
        target: &HostTarget,
    ) -> Result<(FrameSetup, FrameOutputs)> {
        validate_target(&self.ctx, target)?;
        let options = RenderOptions {
            width: target.extent.width,
            height: target.extent.height,
            aovs: Vec::new(),
            ..options.clone()
        };
        let setup = self.setup_frame(scene, &options)?;
        let outputs = {
            let mut graph = Graph::new();
            let input = self
                .lighting
                .add_deformation(&mut graph, &setup.prepared, &setup.scene);
            let (_hdr, ldr) = add_colour(
                &self.lighting,
                &mut graph,
                (&setup, input),
                TonemapOutput::Unorm8,
            )?;
            add_host_output(&mut graph, ldr, target);
            let compiled = graph.compile()?;
            self.executor.execute(compiled, cmd, self.ring.slot())?
        };
        Ok((setup, outputs))
    }

    /// Mode (a): records the rendering of `scene` into the host's command buffer `cmd`,
    /// writing `target` and leaving it in `target.after`. The host submits `cmd` itself.
    ///
    /// Everything the commands use stays alive — and no object ashlight drops meanwhile is
    /// destroyed — until the host gives the returned token back with
    /// [`Renderer::frame_finished`] (or, if it never submitted `cmd` or the submission
    /// failed, with [`Renderer::frame_abandoned`]). Until then, every other rendering call of
    /// this renderer fails with [`Error::FrameInFlight`].
    ///
    /// Synchronisation: ashlight records the barriers from `target.before` and to
    /// `target.after` inside `cmd`; the host orders its own work before and after `cmd` (e.g.
    /// waits on its acquire semaphore at the submission). Work ashlight submitted earlier (its
    /// uploads) has finished when this returns.
    ///
    /// # Safety
    /// - `cmd` is a primary command buffer of the context's device, in the recording state,
    ///   outside a render pass or dynamic rendering, from a pool of the context's queue family.
    /// - `target` describes a live image of that device, as [`HostTarget`] documents, that
    ///   nothing else accesses while `cmd` executes.
    /// - The host submits `cmd` exactly once, to the context's queue (with
    ///   [`ashlight_device::Context::lock_queue`] or otherwise not concurrently with
    ///   ashlight), and calls [`Renderer::frame_finished`] only once that submission has
    ///   finished executing (a fence, a timeline semaphore or an idle wait told it so).
    pub unsafe fn record_into(
        &mut self,
        cmd: vk::CommandBuffer,
        scene: &RenderScene,
        options: &RenderOptions,
        target: &HostTarget,
    ) -> Result<FrameToken> {
        self.begin_frame()?;
        // Taken before recording: views the executor drops during recording must outlive
        // the host's submission too.
        let external = self.ctx.begin_external_submission();
        let (setup, outputs) = self.record_for_host(cmd, scene, options, target)?;
        self.frames_recorded += 1;
        let id = self.frames_recorded;
        self.recorded = Some(RecordedFrame {
            id,
            setup,
            _outputs: outputs,
            _external: external,
        });
        Ok(FrameToken { id })
    }

    /// Releases the frame [`Renderer::record_into`] recorded: the host's submission of its
    /// command buffer has finished, so ashlight may reuse and destroy what it used (and keep
    /// the shadow maps it drew for the next frames).
    ///
    /// Errors with [`Error::WrongFrameToken`] (and releases nothing) for a token of another
    /// renderer or frame.
    pub fn frame_finished(&mut self, token: FrameToken) -> Result<()> {
        self.release_recorded(token, true)
    }

    /// Releases the frame [`Renderer::record_into`] recorded whose command buffer the host
    /// never submitted, or whose submission failed: as [`Renderer::frame_finished`], but
    /// nothing the frame would have drawn is taken as drawn.
    pub fn frame_abandoned(&mut self, token: FrameToken) -> Result<()> {
        self.release_recorded(token, false)
    }

    fn release_recorded(&mut self, token: FrameToken, ran: bool) -> Result<()> {
        match self.recorded.take() {
            Some(frame) if frame.id == token.id => {
                if ran {
                    self.lighting.frame_finished(frame.setup.prepared.slot());
                } else {
                    self.lighting.redraw_shadow_maps();
                }
                drop(frame);
                self.ctx.collect_garbage()?;
                Ok(())
            }
            other => {
                self.recorded = other;
                Err(Error::WrongFrameToken)
            }
        }
    }

    /// Mode (b): renders `scene` into `target` and submits the work on the context's queue,
    /// waiting on `waits` and signalling `signals` (binary or timeline semaphores of the
    /// host, each with its stage mask and, for timelines, its value) as well as ashlight's own
    /// timeline semaphore. Returns the value of ashlight's timeline that marks completion
    /// ([`Renderer::wait`] waits for it); does not wait for the GPU.
    ///
    /// `target` is left in `target.after` once the signal operations have happened.
    ///
    /// # Safety
    /// - `target` describes a live image of the context's device, as [`HostTarget`]
    ///   documents, that nothing else accesses until the submission's signals.
    /// - The semaphores are live semaphores of the device, valid to wait on and signal as
    ///   `vkQueueSubmit2` requires (a binary semaphore waited on has a pending signal, a
    ///   timeline value signalled is larger than the semaphore's current and pending ones).
    /// - The host does not use the queue concurrently (see
    ///   [`ashlight_device::Context::lock_queue`]).
    pub unsafe fn submit_into(
        &mut self,
        scene: &RenderScene,
        options: &RenderOptions,
        target: &HostTarget,
        waits: &[vk::SemaphoreSubmitInfo<'_>],
        signals: &[vk::SemaphoreSubmitInfo<'_>],
    ) -> Result<u64> {
        self.begin_frame()?;
        validate_target(&self.ctx, target)?;
        let cmd = self.ring.begin()?;
        // The frame's buffers are dropped after the submission: deferred destruction keeps
        // them until ashlight's timeline passes the returned value.
        let (setup, _outputs) = self.record_for_host(cmd, scene, options, target)?;
        let value = self.ring.end(waits, signals)?;
        // The next frame (of this slot) starts only once this one has finished: it waits for
        // ashlight's timeline first (`begin_frame`).
        self.lighting.frame_finished(setup.prepared.slot());
        Ok(value)
    }

    /// Blocks until ashlight's submission that returned `value` ([`Renderer::submit_into`])
    /// has finished.
    pub fn wait(&self, value: u64) -> Result<()> {
        Ok(self.ctx.wait_for(value)?)
    }
}

impl Renderer {
    /// On drop: a frame from [`Renderer::record_into`] whose release the host never
    /// signalled is freed only once the device is idle.
    pub(crate) fn release_unfinished_frame(&mut self) {
        if let Some(frame) = self.recorded.take() {
            // The host never said whether its submission finished: wait for the whole device
            // rather than destroy what it may still use.
            tracing::error!(
                "ashlight Renderer dropped with a frame from record_into not released by \
                 frame_finished; waiting for the device to be idle"
            );
            let _queue = self.ctx.lock_queue();
            // SAFETY: vkDeviceWaitIdle needs every queue of the device externally
            // synchronised: the shared queue is locked, and the documented embedding rules
            // forbid the host to use the device's queues while it drops the renderer.
            let _ = unsafe { self.ctx.device().device_wait_idle() };
            drop(frame);
        }
    }
}
