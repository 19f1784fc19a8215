//! The GPU-side structs of `shaders/lib/frame.wgsl`, byte for byte (every field a vec4 or a
//! mat4, so WGSL's uniform and storage layouts agree with `#[repr(C)]`).

use bytemuck::{Pod, Zeroable};

/// The most lights one frame evaluates (`MAX_LIGHTS` in the WGSL).
pub const MAX_LIGHTS: usize = 16;

/// The bit of `GpuMaterial::textures[0]` (besides the slots' bits) that says the occlusion
/// texture is the metallic-roughness texture (`TEX_OCCLUSION_IN_METALLIC_ROUGHNESS` in
/// frame.wgsl).
pub const OCCLUSION_IN_METALLIC_ROUGHNESS_BIT: u32 = 8;

/// `Light` in frame.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct GpuLight {
    /// xyz view-space position, w kind.
    pub position: [f32; 4],
    /// xyz view-space direction or spot axis, w cos cut-off.
    pub direction: [f32; 4],
    /// rgb ambient, w spot exponent.
    pub ambient: [f32; 4],
    /// rgb diffuse, w attenuated.
    pub diffuse: [f32; 4],
    /// rgb specular, w spotlight.
    pub specular: [f32; 4],
    /// k_c, k_l, k_q, w shadow kind.
    pub attenuation: [f32; 4],
    /// layer, near, far, texel size.
    pub shadow: [f32; 4],
    /// View space → light clip space.
    pub shadow_from_view: [[f32; 4]; 4],
}

/// `Frame` in frame.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuFrame {
    /// World → view.
    pub view_from_world: [[f32; 4]; 4],
    /// View → clip (Vulkan convention).
    pub clip_from_view: [[f32; 4]; 4],
    /// View → world.
    pub world_from_view: [[f32; 4]; 4],
    /// rgb global ambient.
    pub global_ambient: [f32; 4],
    /// model, flags, light count, PCF radius.
    pub settings: [u32; 4],
    /// 2D map size, cube size, receiver bias, normal offset factor.
    pub shadow_params: [f32; 4],
    /// Environment present, intensity, largest prefiltered LOD, drawn as background.
    pub environment: [f32; 4],
    /// Clip → view.
    pub view_from_clip: [[f32; 4]; 4],
    /// The lights.
    pub lights: [GpuLight; MAX_LIGHTS],
}

/// `Material` in frame.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct GpuMaterial {
    /// rgb I_e, w f.
    pub emissive: [f32; 4],
    /// rgb ρ_a, w u_F.
    pub ambient: [f32; 4],
    /// rgb ρ_d, w m.
    pub diffuse: [f32; 4],
    /// rgb ρ_s, w Schlick (Cook-Torrance).
    pub specular: [f32; 4],
    /// rgb η, w metallic.
    pub ior: [f32; 4],
    /// rgb s, w perceptual roughness.
    pub specular_scale: [f32; 4],
    /// glTF base colour.
    pub base_color: [f32; 4],
    /// rgb F0, w double-sided.
    pub f0: [f32; 4],
    /// rgb Cook-Torrance I_e.
    pub ct_emissive: [f32; 4],
    /// rgb Cook-Torrance ρ_a.
    pub ct_ambient: [f32; 4],
    /// rgb Cook-Torrance ρ_d.
    pub ct_diffuse: [f32; 4],
    /// Present textures, texture-coordinate-set bits, alpha mode, vertex colours on.
    pub textures: [u32; 4],
    /// Alpha cut-off, normal scale, occlusion strength, height scale.
    pub texture_params: [f32; 4],
    /// Per texture slot, two rows of its 2×3 UV transform.
    pub uv_transform: [[f32; 4]; 12],
    /// rgb mirror reflectivity (Phong environment term).
    pub mirror: [f32; 4],
}

/// `Draw` in frame.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct GpuDraw {
    /// Local → world.
    pub world_from_local: [[f32; 4]; 4],
    /// Inverse transpose of the upper 3×3.
    pub normal_from_local: [[f32; 4]; 4],
    /// x: material index, y: shading group, z: first index, w: vertex offset (an i32).
    pub material: [u32; 4],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_match_the_wgsl_layout() {
        assert_eq!(std::mem::size_of::<GpuLight>(), 7 * 16 + 64);
        assert_eq!(
            std::mem::size_of::<GpuFrame>(),
            4 * 64 + 4 * 16 + MAX_LIGHTS * 176
        );
        assert_eq!(std::mem::size_of::<GpuMaterial>(), 26 * 16);
        assert_eq!(std::mem::size_of::<GpuDraw>(), 2 * 64 + 16);
    }
}
