//! What every pass of a lit frame reads and none of them changes: the device, the
//! pipelines, the shadow sampler, one frame-uniform buffer per frame in flight, and the
//! environment maps or the black stand-ins bound in their place. The renderer owns it and
//! changes it between frames (`LightingRenderer::prepare_frame`); a pass borrows it
//! read-only for as long as its graph lives.

use super::formats::HDR_FORMAT;
use super::gpu_types::GpuFrame;
use super::image_pipelines::ImagePipelines;
use super::pipelines::LightingPipelines;
use crate::textures::EnvironmentMaps;
use ash::vk;
use ashlight_device::{
    Buffer, BufferDesc, Context, Image, ImageDesc, ImageKind, MemoryLocation, Sampler, SamplerDesc,
};
use ashlight_graph::GraphError;
use std::sync::Arc;

/// The environment a renderer lights with.
pub(super) struct EnvironmentSetup {
    /// The baked maps (cube, irradiance, prefiltered cube, BRDF table).
    pub(super) maps: Arc<EnvironmentMaps>,
    /// What image-based lighting is scaled by.
    pub(super) intensity: f32,
    /// Drawn as the background behind the scene.
    pub(super) background: bool,
}

/// The read-only context of a lit frame's passes.
pub(super) struct FrameResources {
    pub(super) ctx: Context,
    /// The scene passes' pipelines, made as frames need them (shared with the renderers
    /// made by `LightingRenderer::sharing_pipelines`).
    pub(super) pipelines: Arc<LightingPipelines>,
    /// The image-to-image compute passes' pipelines.
    pub(super) image_pipelines: ImagePipelines,
    /// The depth-comparison sampler of the shadow maps.
    pub(super) shadow_sampler: Sampler,
    /// One `GpuFrame` uniform buffer per frame slot.
    uniforms: Vec<Buffer>,
    pub(super) environment: Option<EnvironmentSetup>,
    /// Bound when there is no environment: black 1×1 cubes and table.
    pub(super) blank_cube: Image,
    pub(super) blank_lut: Image,
    pub(super) blank_sampler: Sampler,
    /// Bound as deferred shading's overlay in frames without blended draws (never read);
    /// made by the first such frame (deferred/overlay.rs).
    pub(super) blank_overlay: Option<Image>,
}

impl FrameResources {
    /// The resources of a ring of `frames_in_flight` frames, with `pipelines` (`None`: a
    /// cache of its own).
    pub(super) fn new(
        ctx: &Context,
        frames_in_flight: usize,
        pipelines: Option<Arc<LightingPipelines>>,
    ) -> Result<Self, GraphError> {
        let pipelines = match pipelines {
            Some(shared) => shared,
            None => Arc::new(LightingPipelines::new(ctx)?),
        };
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
        let blank_sampler = Sampler::new(
            ctx,
            &SamplerDesc {
                address_mode: [vk::SamplerAddressMode::CLAMP_TO_EDGE; 3],
                ..SamplerDesc::default()
            },
        )?;
        Ok(Self {
            ctx: ctx.clone(),
            pipelines,
            image_pipelines: ImagePipelines::new(ctx)?,
            shadow_sampler,
            uniforms,
            environment: None,
            blank_cube: blank_image(ctx, true)?,
            blank_lut: blank_image(ctx, false)?,
            blank_sampler,
            blank_overlay: None,
        })
    }

    /// The frame slot `slot` stands for (slots wrap around the ring).
    pub(super) fn slot(&self, slot: usize) -> usize {
        slot % self.uniforms.len()
    }

    /// Writes frame slot `slot`'s uniforms (its previous frame must have finished).
    pub(super) fn write_frame(&mut self, slot: usize, frame: &GpuFrame) -> Result<(), GraphError> {
        let slot = self.slot(slot);
        Ok(self.uniforms[slot].write(0, bytemuck::bytes_of(frame))?)
    }

    /// Frame slot `slot`'s uniform buffer.
    pub(super) fn frame_uniforms(&self, slot: usize) -> vk::Buffer {
        self.uniforms[self.slot(slot)].raw()
    }

    /// Whether the environment is drawn as the background.
    pub(super) fn background(&self) -> bool {
        self.environment.as_ref().is_some_and(|e| e.background)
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
}

/// A black 1×1 image (a cube when `cube`) in the texture state the passes sample.
fn blank_image(ctx: &Context, cube: bool) -> Result<Image, GraphError> {
    let layers = if cube { 6 } else { 1 };
    let image = Image::new(
        ctx,
        &ImageDesc {
            array_layers: layers,
            kind: if cube { ImageKind::Cube } else { ImageKind::D2 },
            ..ImageDesc::d2(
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
