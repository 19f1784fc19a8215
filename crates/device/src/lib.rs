//! `ashlight-device`: the Vulkan layer under ashlight, on raw `ash`.
//!
//! - [`Context`]: instance (with `VK_EXT_debug_utils` and, when asked, the Khronos validation
//!   layer with synchronization validation), physical-device choice, a headless device with a
//!   graphics+compute queue, and gpu-allocator memory — or a host application's instance and
//!   device adopted with [`Context::from_external`], after it enabled what
//!   [`Context::requirements`] lists.
//! - [`Buffer`], [`Image`], [`ImageView`], [`Sampler`], [`PipelineLayout`], [`Pipeline`]:
//!   resources destroyed only once the GPU is done with them (a timeline semaphore).
//! - Submission: [`Context::submit_and_wait`] and a [`FrameRing`] of frames in flight.
//! - One pipeline cache per context ([`pipeline_cache`]), whose data can be saved and given
//!   back to a later context on the same device and driver.
//! - Transfers: staging uploads and readback ([`ReadbackImage`]).
//! - With the `window` feature: a [`Surface`] for a window's raw handles and a [`Swapchain`]
//!   with frames in flight, recreated on resize, out-of-date and suboptimal.
//! - [`Context::live_objects`]: the Vulkan objects and device memory a context holds, counted
//!   where they are created and destroyed, for tests that keep long runs flat.
//! - The synchronisation table [`Access`] → `(stage, access, layout)` that every barrier is
//!   derived from.
//!
//! # Environment
//! - `ASHLIGHT_VALIDATION=0|1` turns validation off or on (default: on in debug builds).
//! - `ASHLIGHT_DEVICE=INDEX|NAME` picks a device by index or name substring.
#![deny(missing_docs)]

mod access;
mod commands;
mod context;
mod debug;
mod deferred;
mod device_setup;
mod error;
mod external;
mod format;
mod instance;
mod live;
mod pipeline;
pub mod pipeline_cache;
mod query;
mod readback;
mod requirements;
mod resources;
mod sampler;
mod selection;
mod submit;
#[cfg(feature = "window")]
mod swapchain;
pub mod testing;
mod transfer;

pub use access::{buffer_barrier, image_barrier, Access, AccessInfo, ShaderStages};
pub use context::{Context, ContextDesc};
pub use debug::{validation_from_env, ValidationCounters};
pub use deferred::GPU_TIMEOUT;
pub use device_setup::{DeviceCapabilities, QueueInfo};
pub use error::{DeviceError, Result};
pub use external::{ExternalDevice, ExternalSubmission};
pub use format::{aspect_of, color_copy_region, has_stencil, is_depth, FormatInfo, COLOR_LAYER_0};
pub use instance::{enumerate_adapters, Ownership};
pub use live::{LiveObjects, ObjectKind};
pub use pipeline::{
    Blend, DepthBias, DepthState, GraphicsPipelineDesc, Pipeline, PipelineLayout, SetLayoutDesc,
    ShaderStage,
};
pub use query::TimestampPool;
pub use readback::ImageReadback;
pub use requirements::{DeviceFeatures, Requirements};
pub use resources::{Buffer, BufferDesc, Image, ImageDesc, ImageKind, ImageView, MemoryLocation};
pub use sampler::{Sampler, SamplerDesc};
pub use selection::{choose, AdapterInfo, DeviceSelector};
pub use submit::FrameRing;
#[cfg(feature = "window")]
pub use swapchain::{
    choose_extent, choose_format, choose_image_count, choose_present_mode, surface_extensions,
    Frame, Surface, Swapchain, SwapchainDesc, FRAMES_IN_FLIGHT,
};
pub use transfer::ReadbackImage;

pub use ash;
pub use ash::vk;
