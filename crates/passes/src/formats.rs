//! The image formats of a lit frame's passes.

use ash::vk;

/// The HDR colour format of the lighting pass.
pub const HDR_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// The depth/stencil format of the lighting pass (stencil for planar shadows).
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT_S8_UINT;
/// The shadow-map format.
pub const SHADOW_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// The visibility buffer of deferred shading: draw (+ facing) and triangle per sample.
pub const VISIBILITY_FORMAT: vk::Format = vk::Format::R32_UINT;
/// The depth format of deferred shading's visibility pass (no stencil: the deferred path
/// draws no planar shadows) and of its overlay.
pub const DEFERRED_DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// The depth/stencil format of deferred shading's group ranges: each pixel's lowest shading
/// group as a depth code, its highest and its count of surfaces in the stencil value
/// (deferred/groups.rs `surface_tests`).
pub const GROUP_RANGE_FORMAT: vk::Format = vk::Format::D32_SFLOAT_S8_UINT;
/// The 8-bit output of the tone-map pass.
pub const LDR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The formats of the auxiliary outputs: depth, normal, albedo, instance.
pub const AOV_FORMATS: [vk::Format; 4] = [
    vk::Format::R32_SFLOAT,
    vk::Format::R16G16B16A16_SFLOAT,
    vk::Format::R16G16B16A16_SFLOAT,
    vk::Format::R32_UINT,
];
/// The depth format of the AOV pass.
pub const AOV_DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
