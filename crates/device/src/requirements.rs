//! What ashlight needs of a Vulkan device: [`Requirements`], and the feature set
//! ([`DeviceFeatures`]) used both to create ashlight's own device and to describe what a host
//! application enabled on its device ([`crate::ExternalDevice`]).

use ash::vk;
use std::ffi::CStr;

/// The device features ashlight knows about, as plain flags.
///
/// The same type says what ashlight requires ([`Requirements::required_features`]), what it
/// can use ([`Requirements::optional_features`]) and what a host enabled on its device
/// ([`crate::ExternalDevice::enabled_features`]). [`DeviceFeatures::core`],
/// [`DeviceFeatures::vulkan12`] and [`DeviceFeatures::vulkan13`] turn it into the structures
/// `vkCreateDevice` takes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DeviceFeatures {
    /// `VkPhysicalDeviceVulkan13Features::synchronization2` (every barrier and submission).
    pub synchronization2: bool,
    /// `VkPhysicalDeviceVulkan13Features::dynamicRendering` (every graphics pass).
    pub dynamic_rendering: bool,
    /// `VkPhysicalDeviceVulkan12Features::timelineSemaphore` (frames in flight, deferred
    /// destruction).
    pub timeline_semaphore: bool,
    /// `samplerAnisotropy`: anisotropic texture filtering.
    pub sampler_anisotropy: bool,
    /// `fillModeNonSolid`: wireframe rendering.
    pub fill_mode_non_solid: bool,
    /// `imageCubeArray`: point-light shadow maps in one cube-map array.
    pub image_cube_array: bool,
    /// `depthClamp`: shadow casters beyond the light's far plane.
    pub depth_clamp: bool,
    /// `depthBiasClamp`: clamped slope-scaled shadow bias.
    pub depth_bias_clamp: bool,
    /// `shaderStorageImageWriteWithoutFormat`: compute passes writing storage images.
    pub shader_storage_image_write_without_format: bool,
    /// `geometryShader`: fragment shaders may read the primitive index (the visibility pass
    /// of deferred multisampled shading).
    pub geometry_shader: bool,
}

impl DeviceFeatures {
    /// Every feature, with its Vulkan name, in a fixed order.
    fn named(&self) -> [(&'static str, bool); 10] {
        [
            ("synchronization2", self.synchronization2),
            ("dynamicRendering", self.dynamic_rendering),
            ("timelineSemaphore", self.timeline_semaphore),
            ("samplerAnisotropy", self.sampler_anisotropy),
            ("fillModeNonSolid", self.fill_mode_non_solid),
            ("imageCubeArray", self.image_cube_array),
            ("depthClamp", self.depth_clamp),
            ("depthBiasClamp", self.depth_bias_clamp),
            (
                "shaderStorageImageWriteWithoutFormat",
                self.shader_storage_image_write_without_format,
            ),
            ("geometryShader", self.geometry_shader),
        ]
    }

    /// The features set in both.
    pub fn intersection(&self, other: &Self) -> Self {
        Self::from_flags(|i| self.named()[i].1 && other.named()[i].1)
    }

    /// The features set in either.
    pub fn union(&self, other: &Self) -> Self {
        Self::from_flags(|i| self.named()[i].1 || other.named()[i].1)
    }

    fn from_flags(flag: impl Fn(usize) -> bool) -> Self {
        Self {
            synchronization2: flag(0),
            dynamic_rendering: flag(1),
            timeline_semaphore: flag(2),
            sampler_anisotropy: flag(3),
            fill_mode_non_solid: flag(4),
            image_cube_array: flag(5),
            depth_clamp: flag(6),
            depth_bias_clamp: flag(7),
            shader_storage_image_write_without_format: flag(8),
            geometry_shader: flag(9),
        }
    }

    /// The Vulkan names of the features set in `self` but not in `available`.
    pub fn missing_from(&self, available: &Self) -> Vec<&'static str> {
        self.named()
            .into_iter()
            .zip(available.named())
            .filter(|((_, wanted), (_, have))| *wanted && !*have)
            .map(|((name, _), _)| name)
            .collect()
    }

    /// The Vulkan 1.0 features, for `VkDeviceCreateInfo::pEnabledFeatures` (or
    /// `VkPhysicalDeviceFeatures2::features`).
    pub fn core(&self) -> vk::PhysicalDeviceFeatures {
        vk::PhysicalDeviceFeatures::default()
            .sampler_anisotropy(self.sampler_anisotropy)
            .fill_mode_non_solid(self.fill_mode_non_solid)
            .image_cube_array(self.image_cube_array)
            .depth_clamp(self.depth_clamp)
            .depth_bias_clamp(self.depth_bias_clamp)
            .shader_storage_image_write_without_format(
                self.shader_storage_image_write_without_format,
            )
            .geometry_shader(self.geometry_shader)
    }

    /// The Vulkan 1.2 features, to chain into `VkDeviceCreateInfo`.
    pub fn vulkan12(&self) -> vk::PhysicalDeviceVulkan12Features<'static> {
        vk::PhysicalDeviceVulkan12Features::default().timeline_semaphore(self.timeline_semaphore)
    }

    /// The Vulkan 1.3 features, to chain into `VkDeviceCreateInfo`.
    pub fn vulkan13(&self) -> vk::PhysicalDeviceVulkan13Features<'static> {
        vk::PhysicalDeviceVulkan13Features::default()
            .synchronization2(self.synchronization2)
            .dynamic_rendering(self.dynamic_rendering)
    }

    /// Reads the flags back from the structures a device was created with.
    pub fn from_vk(
        core: &vk::PhysicalDeviceFeatures,
        v12: &vk::PhysicalDeviceVulkan12Features<'_>,
        v13: &vk::PhysicalDeviceVulkan13Features<'_>,
    ) -> Self {
        let on = |b: vk::Bool32| b == vk::TRUE;
        Self {
            synchronization2: on(v13.synchronization2),
            dynamic_rendering: on(v13.dynamic_rendering),
            timeline_semaphore: on(v12.timeline_semaphore),
            sampler_anisotropy: on(core.sampler_anisotropy),
            fill_mode_non_solid: on(core.fill_mode_non_solid),
            image_cube_array: on(core.image_cube_array),
            depth_clamp: on(core.depth_clamp),
            depth_bias_clamp: on(core.depth_bias_clamp),
            shader_storage_image_write_without_format: on(
                core.shader_storage_image_write_without_format
            ),
            geometry_shader: on(core.geometry_shader),
        }
    }

    /// What `physical_device` supports.
    ///
    /// # Safety
    /// `physical_device` belongs to `instance`, a live instance of Vulkan 1.1 or newer.
    pub unsafe fn supported(instance: &ash::Instance, physical_device: vk::PhysicalDevice) -> Self {
        let mut v12 = vk::PhysicalDeviceVulkan12Features::default();
        let mut v13 = vk::PhysicalDeviceVulkan13Features::default();
        let mut features = vk::PhysicalDeviceFeatures2::default()
            .push_next(&mut v12)
            .push_next(&mut v13);
        // SAFETY: the caller guarantees the handles; the chain points at locals.
        unsafe { instance.get_physical_device_features2(physical_device, &mut features) };
        let core = features.features;
        Self::from_vk(&core, &v12, &v13)
    }
}

/// What ashlight needs of a Vulkan device, for a host application that creates the device
/// itself and hands it over with [`crate::Context::from_external`].
///
/// A host enables, when it creates its `VkDevice`:
/// - API version [`Requirements::api_version`] (Vulkan 1.3) on the instance and device;
/// - a queue family with `GRAPHICS | COMPUTE` ([`Requirements::queue_flags`]); ashlight
///   records and submits only on the one queue it is given;
/// - every feature of [`Requirements::required_features`] (chain
///   `required_features.vulkan12()` and `.vulkan13()` into `VkDeviceCreateInfo`);
/// - the extensions of [`Requirements::renderer_extensions`] to render with the `ashlight`
///   `Renderer` (see there), and those of [`Requirements::optional_extensions`] the device
///   has;
/// - as many of [`Requirements::optional_features`] as the device supports
///   ([`DeviceFeatures::intersection`] with [`DeviceFeatures::supported`]); without them the
///   matching capability in [`crate::DeviceCapabilities`] is off (no wireframe, no anisotropy).
///
/// On the instance, `VK_EXT_debug_utils` ([`Requirements::optional_instance_extensions`]) lets
/// ashlight name its objects and count validation messages with its own messenger.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Requirements {
    /// The Vulkan API version ashlight is written against (`VK_API_VERSION_1_3`).
    pub api_version: u32,
    /// The queue capabilities of the one queue ashlight uses.
    pub queue_flags: vk::QueueFlags,
    /// Device extensions without which no [`crate::Context`] can be made: none beyond core
    /// Vulkan 1.3.
    pub required_extensions: Vec<&'static CStr>,
    /// Device extensions ashlight's render passes need: `VK_KHR_push_descriptor` (every
    /// lighting, tone-map and texture pass binds its descriptors with
    /// `vkCmdPushDescriptorSetKHR`; ashlight allocates no descriptor pools). A context
    /// without it works for memory, transfers and submissions, with
    /// [`crate::DeviceCapabilities::push_descriptor`] off, but the `ashlight` `Renderer`
    /// refuses it with [`crate::DeviceError::HostRequirementNotEnabled`].
    pub renderer_extensions: Vec<&'static CStr>,
    /// Device extensions ashlight uses when they are enabled: `VK_EXT_shader_stencil_export`
    /// (deferred multisampled shading; without it such frames take the forward path).
    pub optional_extensions: Vec<&'static CStr>,
    /// Instance extensions ashlight uses when they are enabled: `VK_EXT_debug_utils`.
    pub optional_instance_extensions: Vec<&'static CStr>,
    /// Features without which no [`crate::Context`] can be made.
    pub required_features: DeviceFeatures,
    /// Features ashlight uses when they are enabled.
    pub optional_features: DeviceFeatures,
}

impl Requirements {
    /// ashlight's requirements.
    pub fn get() -> Self {
        Self {
            api_version: vk::API_VERSION_1_3,
            queue_flags: vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE,
            required_extensions: Vec::new(),
            renderer_extensions: vec![ash::khr::push_descriptor::NAME],
            optional_extensions: vec![ash::ext::shader_stencil_export::NAME],
            optional_instance_extensions: vec![ash::ext::debug_utils::NAME],
            required_features: DeviceFeatures {
                synchronization2: true,
                dynamic_rendering: true,
                timeline_semaphore: true,
                ..DeviceFeatures::default()
            },
            optional_features: DeviceFeatures {
                sampler_anisotropy: true,
                fill_mode_non_solid: true,
                image_cube_array: true,
                depth_clamp: true,
                depth_bias_clamp: true,
                shader_storage_image_write_without_format: true,
                geometry_shader: true,
                ..DeviceFeatures::default()
            },
        }
    }

    /// The features to enable on a device that supports `supported`: every required one and
    /// the optional ones it has. (Whether the required ones are supported is for the caller
    /// to check, e.g. with [`DeviceFeatures::missing_from`].)
    pub fn features_to_enable(&self, supported: &DeviceFeatures) -> DeviceFeatures {
        self.required_features
            .union(&self.optional_features.intersection(supported))
    }

    /// Everything of these requirements that a device with API version `api_version`,
    /// `features` and `extensions` lacks, by name (empty: suitable for a [`crate::Context`]).
    /// [`Requirements::renderer_extensions`] are not counted here.
    pub fn missing(
        &self,
        api_version: u32,
        features: &DeviceFeatures,
        extensions: &[&CStr],
    ) -> Vec<String> {
        if api_version < self.api_version {
            return vec![format!(
                "Vulkan {}.{}",
                vk::api_version_major(self.api_version),
                vk::api_version_minor(self.api_version)
            )];
        }
        let mut missing: Vec<String> = self
            .required_features
            .missing_from(features)
            .into_iter()
            .map(str::to_owned)
            .collect();
        for ext in &self.required_extensions {
            if !extensions.contains(ext) {
                missing.push(ext.to_string_lossy().into_owned());
            }
        }
        missing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn required_features_are_the_core_1_3_ones() {
        let r = Requirements::get();
        assert_eq!(
            r.required_features.missing_from(&DeviceFeatures::default()),
            ["synchronization2", "dynamicRendering", "timelineSemaphore"]
        );
        assert!(r.required_extensions.is_empty());
        assert_eq!(r.renderer_extensions, [ash::khr::push_descriptor::NAME]);
        assert_eq!(
            r.optional_extensions,
            [ash::ext::shader_stencil_export::NAME]
        );
    }

    #[test]
    fn features_round_trip_through_the_vulkan_structures() {
        let r = Requirements::get();
        let all = r.required_features.union(&r.optional_features);
        let back = DeviceFeatures::from_vk(&all.core(), &all.vulkan12(), &all.vulkan13());
        assert_eq!(back, all);
        let enable = r.features_to_enable(&DeviceFeatures {
            fill_mode_non_solid: true,
            ..DeviceFeatures::default()
        });
        assert!(enable.fill_mode_non_solid && enable.synchronization2);
        assert!(!enable.sampler_anisotropy);
    }

    #[test]
    fn missing_names_the_version_features_and_extensions() {
        let r = Requirements::get();
        assert_eq!(
            r.missing(vk::API_VERSION_1_2, &DeviceFeatures::default(), &[]),
            ["Vulkan 1.3"]
        );
        let mut features = r.required_features;
        assert!(r.missing(vk::API_VERSION_1_3, &features, &[]).is_empty());
        features.dynamic_rendering = false;
        assert_eq!(
            r.missing(vk::make_api_version(0, 1, 4, 0), &features, &[]),
            ["dynamicRendering"]
        );
    }
}
