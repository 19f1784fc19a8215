//! [`Error`]: everything a render can fail with, by kind, with context.

use std::path::PathBuf;

/// A failed render, inspection or comparison.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input scene could not be loaded.
    #[error(transparent)]
    Scene(#[from] ashlight_scene::SceneError),
    /// No usable Vulkan device, or a Vulkan failure.
    #[error(transparent)]
    Device(#[from] ashlight_device::DeviceError),
    /// The frame could not be built or recorded.
    #[error(transparent)]
    Graph(#[from] ashlight_graph::GraphError),
    /// An option is out of range or contradicts another.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The host image given to [`crate::Renderer::record_into`] or
    /// [`crate::Renderer::submit_into`] cannot be rendered into.
    #[error("invalid host target: {0}")]
    InvalidTarget(String),
    /// A frame recorded into a host command buffer ([`crate::Renderer::record_into`]) has not
    /// been released with [`crate::Renderer::frame_finished`]; ashlight cannot reuse its
    /// resources yet.
    #[error(
        "the frame recorded by record_into has not been released: call frame_finished(token) \
         once the host's submission has finished"
    )]
    FrameInFlight,
    /// A [`crate::FrameToken`] that does not belong to the frame in flight.
    #[error("this frame token does not belong to the frame in flight")]
    WrongFrameToken,
    /// No built-in scene has this name.
    #[error("no built-in scene {name:?}; available: {available}")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The names there are.
        available: String,
    },
    /// The scene has no animation of this name or index.
    #[error("{scene}: no animation {asked:?}; available: {available}")]
    UnknownAnimation {
        /// The scene's name.
        scene: String,
        /// The name or index asked for.
        asked: String,
        /// The scene's animations, by index and name (or "none").
        available: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// An image file could not be encoded or decoded.
    #[error("{path}: {detail}")]
    Image {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        detail: String,
    },
}

impl Error {
    /// Whether the error is about the input (a bad file or an unsupported required
    /// extension) rather than the machine.
    pub fn is_bad_input(&self) -> bool {
        matches!(self, Error::Scene(_) | Error::Image { .. })
    }

    /// Whether the error means there is no suitable Vulkan device.
    pub fn is_no_device(&self) -> bool {
        use ashlight_device::DeviceError as D;
        matches!(
            self,
            Error::Device(
                D::NoVulkanDriver { .. }
                    | D::NoMatchingDevice { .. }
                    | D::UnsuitableDevice { .. }
                    | D::NoGraphicsComputeQueue { .. }
                    | D::ValidationLayerMissing
            )
        )
    }
}

/// Shorthand.
pub type Result<T, E = Error> = std::result::Result<T, E>;
