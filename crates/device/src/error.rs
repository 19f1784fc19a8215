//! The typed errors of `ashlight-device`.

use ash::vk;

/// Everything that can go wrong while creating or using a [`crate::Context`].
#[derive(Debug, thiserror::Error)]
pub enum DeviceError {
    /// The Vulkan loader (`libvulkan.so.1`) could not be loaded, or it knows no driver.
    #[error(
        "no Vulkan driver found — install mesa-vulkan-drivers (lavapipe) or a GPU driver ({detail})"
    )]
    NoVulkanDriver {
        /// What the loader said.
        detail: String,
    },
    /// Validation was requested but `VK_LAYER_KHRONOS_validation` is not installed.
    #[error(
        "validation requested but VK_LAYER_KHRONOS_validation is not installed — install \
         vulkan-validationlayers, or set ASHLIGHT_VALIDATION=0"
    )]
    ValidationLayerMissing,
    /// A required instance or device extension is not available.
    #[error("required Vulkan extension {name} is not available")]
    ExtensionMissing {
        /// The extension's name.
        name: String,
    },
    /// No physical device matched the selector given in `ASHLIGHT_DEVICE` or the options.
    #[error("no Vulkan device matches {selector:?}; available: {available}")]
    NoMatchingDevice {
        /// The selector as given.
        selector: String,
        /// The devices that exist, `index: name` separated by commas.
        available: String,
    },
    /// The chosen device lacks something ashlight requires.
    #[error("Vulkan device {device:?} is unsuitable: missing {missing}")]
    UnsuitableDevice {
        /// The device's name.
        device: String,
        /// What is missing, comma separated (e.g. `Vulkan 1.3, synchronization2`).
        missing: String,
    },
    /// A host application's device ([`crate::Context::from_external`]) lacks something
    /// ashlight requires: the host did not enable it (see [`crate::Context::requirements`]).
    #[error(
        "the host's Vulkan device {device:?} cannot be used: it was not created with {missing} \
         (see Context::requirements)"
    )]
    HostRequirementNotEnabled {
        /// The device's name.
        device: String,
        /// What is missing, comma separated (e.g. `synchronization2, VK_KHR_push_descriptor`).
        missing: String,
    },
    /// The device has no queue family that supports both graphics and compute.
    #[error("Vulkan device {device:?} has no queue family with graphics and compute")]
    NoGraphicsComputeQueue {
        /// The device's name.
        device: String,
    },
    /// A Vulkan call failed.
    #[error("{call} failed: {result}")]
    Vulkan {
        /// The Vulkan function that failed.
        call: &'static str,
        /// The result it returned.
        result: vk::Result,
    },
    /// The device was lost; the context can no longer be used.
    #[error("the Vulkan device was lost during {during}")]
    DeviceLost {
        /// What was happening.
        during: &'static str,
    },
    /// Memory allocation through gpu-allocator failed.
    #[error("GPU memory allocation for {what:?} failed: {source}")]
    Allocation {
        /// The name of the resource.
        what: String,
        /// The allocator's error.
        #[source]
        source: gpu_allocator::AllocationError,
    },
    /// The GPU did not finish in time; the device may be hung.
    #[error("timed out {what}")]
    Timeout {
        /// What was being waited for.
        what: &'static str,
    },
    /// An argument was invalid (a size of zero, data that does not fit, an unsupported format).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
}

/// Shorthand for results of this crate.
pub type Result<T, E = DeviceError> = std::result::Result<T, E>;

/// Extension trait turning a `VkResult` into a [`DeviceError`] naming the call.
pub(crate) trait VkResultExt<T> {
    /// Attach the name of the Vulkan call that produced this result.
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkResultExt<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| match result {
            vk::Result::ERROR_DEVICE_LOST => DeviceError::DeviceLost { during: call },
            result => DeviceError::Vulkan { call, result },
        })
    }
}
