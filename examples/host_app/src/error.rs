//! The host's errors.

use ash::vk;

/// What can stop the host application.
#[derive(Debug, thiserror::Error)]
pub enum HostError {
    /// Setting up the window or Vulkan failed.
    #[error("{0}")]
    Setup(String),
    /// A Vulkan call of the host failed.
    #[error("{call} failed: {result}")]
    Vulkan {
        /// The call.
        call: &'static str,
        /// Its result.
        result: vk::Result,
    },
    /// ashlight failed.
    #[error("ashlight: {0}")]
    Ashlight(#[from] ashlight::Error),
}

/// The host's results.
pub type Result<T, E = HostError> = std::result::Result<T, E>;

/// Names the Vulkan call of a failed `VkResult`.
pub trait VkExt<T> {
    /// Attaches the call's name.
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkExt<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| HostError::Vulkan { call, result })
    }
}
