//! The GPU-side structs of `shaders/lib/frame.wgsl`, field for field: the same names in the
//! same order, laid out alike (a vec3 followed by a scalar shares its 16 bytes in WGSL's
//! uniform layout as `[f32; 3]` and a scalar do under `#[repr(C)]`). A test compares each
//! struct with naga's layout of the WGSL, by name and offset.

use bytemuck::{Pod, Zeroable};

/// The most lights one frame evaluates (`MAX_LIGHTS` in the WGSL).
pub const MAX_LIGHTS: usize = 16;

/// The bit of `GpuMaterial::texture_bits` (besides the slots' bits) that says the occlusion
/// texture is the metallic-roughness texture (`TEX_OCCLUSION_IN_METALLIC_ROUGHNESS` in
/// frame.wgsl).
pub const OCCLUSION_IN_METALLIC_ROUGHNESS_BIT: u32 = 8;

/// `Light` in frame.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct GpuLight {
    /// View-space position (point and spot lights).
    pub position: [f32; 3],
    /// `LIGHT_*` of frame.wgsl, as a float.
    pub kind: f32,
    /// View-space travel direction (directional) or spot axis.
    pub direction: [f32; 3],
    /// Cosine of the spot cut-off angle.
    pub cos_cutoff: f32,
    /// Ambient intensity.
    pub ambient: [f32; 3],
    /// Spot exponent c (eq. IV.14).
    pub spot_exponent: f32,
    /// Diffuse intensity.
    pub diffuse: [f32; 3],
    /// 1 if distance attenuation applies.
    pub attenuated: f32,
    /// Specular intensity.
    pub specular: [f32; 3],
    /// 1 if the light is a spotlight.
    pub spotlight: f32,
    /// k_c, k_l, k_q (eq. IV.13).
    pub attenuation: [f32; 3],
    /// `SHADOW_*` of frame.wgsl, as a float.
    pub shadow_kind: f32,
    /// The shadow map's 2D array layer or cube index.
    pub shadow_layer: f32,
    /// The shadow camera's near plane.
    pub shadow_near: f32,
    /// The shadow camera's far plane.
    pub shadow_far: f32,
    /// World size of one shadow texel (per unit distance for perspective shadow cameras).
    pub shadow_texel: f32,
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
    /// Global ambient intensity.
    pub global_ambient: [f32; 3],
    /// The lighting model (`MODEL_*`).
    pub model: u32,
    /// `FLAG_*` bits.
    pub flags: u32,
    /// How many of `lights` are used.
    pub light_count: u32,
    /// PCF kernel radius in texels.
    pub pcf_radius: u32,
    /// 2D shadow map size in texels.
    pub shadow_map_size: f32,
    /// Cube shadow map size in texels.
    pub shadow_cube_size: f32,
    /// Receiver bias.
    pub receiver_bias: f32,
    /// Normal offset factor k_n.
    pub normal_offset: f32,
    /// 1 with an environment map.
    pub environment_present: f32,
    /// What the environment's radiance is scaled by.
    pub environment_intensity: f32,
    /// The prefiltered map's largest LOD.
    pub prefiltered_max_lod: f32,
    /// 1 to draw the environment as the background.
    pub environment_background: f32,
    /// Rounds the scalars up to 16 bytes (the next member is a matrix); 0.
    pub padding: u32,
    /// Clip → view.
    pub view_from_clip: [[f32; 4]; 4],
    /// The lights.
    pub lights: [GpuLight; MAX_LIGHTS],
}

/// `Material` in frame.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct GpuMaterial {
    /// Emissive I_e (Phong and the glTF BRDF).
    pub emissive: [f32; 3],
    /// Phong specular exponent f.
    pub shininess: f32,
    /// Ambient reflectivity ρ_a.
    pub ambient: [f32; 3],
    /// 1 to use Schlick's Fresnel in Phong's specular term.
    pub phong_fresnel: f32,
    /// Diffuse reflectivity ρ_d.
    pub diffuse: [f32; 3],
    /// Cook-Torrance's Beckmann roughness m.
    pub beckmann_m: f32,
    /// Specular reflectivity ρ_s (Phong).
    pub specular: [f32; 3],
    /// 1 for Schlick's Fresnel in Cook-Torrance, 0 for the full equation.
    pub schlick_fresnel: f32,
    /// Index of refraction η per channel (Cook-Torrance).
    pub ior: [f32; 3],
    /// glTF metallic.
    pub metallic: f32,
    /// Cook-Torrance specular scale s.
    pub specular_scale: [f32; 3],
    /// glTF perceptual roughness.
    pub roughness: f32,
    /// glTF base colour (linear), with alpha.
    pub base_color: [f32; 4],
    /// F0 (Cook-Torrance with Schlick's Fresnel).
    pub f0: [f32; 3],
    /// 1 if double-sided.
    pub double_sided: f32,
    /// Cook-Torrance's own emissive.
    pub ct_emissive: [f32; 3],
    /// 1 to multiply the base colour by the vertex colours.
    pub vertex_colors: u32,
    /// Cook-Torrance's own ambient reflectivity.
    pub ct_ambient: [f32; 3],
    /// `ALPHA_*` of frame.wgsl.
    pub alpha_mode: u32,
    /// Cook-Torrance's own diffuse reflectivity.
    pub ct_diffuse: [f32; 3],
    /// Alpha cut-off (alpha-masked materials).
    pub alpha_cutoff: f32,
    /// Present textures (a bit per slot) and [`OCCLUSION_IN_METALLIC_ROUGHNESS_BIT`].
    pub texture_bits: u32,
    /// A bit per slot that reads texture coordinate set 1.
    pub uv1_bits: u32,
    /// Normal-map scale.
    pub normal_scale: f32,
    /// Occlusion strength.
    pub occlusion_strength: f32,
    /// Per texture slot, two rows of its 2×3 UV transform (xyz; w unused).
    pub uv_transform: [[f32; 4]; 12],
    /// Mirror reflectivity (Phong environment term).
    pub mirror: [f32; 3],
    /// Bump-map height scale.
    pub height_scale: f32,
    /// 1 for `KHR_materials_unlit`: the base colour as it is, no lighting.
    pub unlit: u32,
    /// The glTF BRDF's dielectric F0, `((ior − 1)/(ior + 1))²` (`KHR_materials_ior`).
    pub dielectric_f0: f32,
    /// Unused, to the struct's 16-byte alignment.
    pub padding_1: u32,
    /// Unused.
    pub padding_2: u32,
}

/// `Draw` in frame.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct GpuDraw {
    /// Local → world.
    pub world_from_local: [[f32; 4]; 4],
    /// Inverse transpose of the upper 3×3.
    pub normal_from_local: [[f32; 4]; 4],
    /// The material's index.
    pub material: u32,
    /// The shading group.
    pub shading_group: u32,
    /// The first index in the scene's index buffer.
    pub first_index: u32,
    /// The vertex offset (an i32's bits).
    pub vertex_offset: u32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    /// The members of frame.wgsl's struct `name`: (name, byte offset), and its size.
    fn wgsl_layout(name: &str) -> (Vec<(String, u32)>, u32) {
        let source = ashlight_shaders::builtin::library_source("frame.wgsl").unwrap();
        let module = naga::front::wgsl::parse_str(source).unwrap();
        let ty = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("frame.wgsl declares {name}"))
            .1;
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("{name} is a struct");
        };
        let fields = members
            .iter()
            .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
            .collect();
        (fields, *span)
    }

    /// Checks that a Rust struct's fields (name, offset) and size are the WGSL struct's.
    macro_rules! assert_mirrors {
        ($rust:ty, $wgsl:literal, [$($field:ident),* $(,)?]) => {{
            let rust: Vec<(String, u32)> =
                vec![$((stringify!($field).to_owned(), offset_of!($rust, $field) as u32)),*];
            let (wgsl, size) = wgsl_layout($wgsl);
            assert_eq!(rust, wgsl, "{} against frame.wgsl's {}", stringify!($rust), $wgsl);
            assert_eq!(size_of::<$rust>() as u32, size, "size of {}", stringify!($rust));
        }};
    }

    #[test]
    fn every_struct_mirrors_frame_wgsl_field_for_field() {
        assert_mirrors!(
            GpuLight,
            "Light",
            [
                position,
                kind,
                direction,
                cos_cutoff,
                ambient,
                spot_exponent,
                diffuse,
                attenuated,
                specular,
                spotlight,
                attenuation,
                shadow_kind,
                shadow_layer,
                shadow_near,
                shadow_far,
                shadow_texel,
                shadow_from_view,
            ]
        );
        assert_mirrors!(
            GpuFrame,
            "Frame",
            [
                view_from_world,
                clip_from_view,
                world_from_view,
                global_ambient,
                model,
                flags,
                light_count,
                pcf_radius,
                shadow_map_size,
                shadow_cube_size,
                receiver_bias,
                normal_offset,
                environment_present,
                environment_intensity,
                prefiltered_max_lod,
                environment_background,
                padding,
                view_from_clip,
                lights,
            ]
        );
        assert_mirrors!(
            GpuMaterial,
            "Material",
            [
                emissive,
                shininess,
                ambient,
                phong_fresnel,
                diffuse,
                beckmann_m,
                specular,
                schlick_fresnel,
                ior,
                metallic,
                specular_scale,
                roughness,
                base_color,
                f0,
                double_sided,
                ct_emissive,
                vertex_colors,
                ct_ambient,
                alpha_mode,
                ct_diffuse,
                alpha_cutoff,
                texture_bits,
                uv1_bits,
                normal_scale,
                occlusion_strength,
                uv_transform,
                mirror,
                height_scale,
                unlit,
                dielectric_f0,
                padding_1,
                padding_2,
            ]
        );
        assert_mirrors!(
            GpuDraw,
            "Draw",
            [
                world_from_local,
                normal_from_local,
                material,
                shading_group,
                first_index,
                vertex_offset,
            ]
        );
    }

    #[test]
    fn the_light_count_is_the_shaders() {
        let source = ashlight_shaders::builtin::library_source("frame.wgsl").unwrap();
        assert!(source.contains(&format!("const MAX_LIGHTS: u32 = {MAX_LIGHTS}u;")));
        assert!(source.contains(&format!("lights: array<Light, {MAX_LIGHTS}>,")));
        assert!(source.contains(&format!(
            "const TEX_OCCLUSION_IN_METALLIC_ROUGHNESS: u32 = {OCCLUSION_IN_METALLIC_ROUGHNESS_BIT}u;"
        )));
    }
}
