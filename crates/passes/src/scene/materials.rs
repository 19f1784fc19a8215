//! Materials as the shaders read them: a [`GpuMaterial`] of both lighting models'
//! parameters and the texture slots it samples.

use crate::gpu_types::{GpuMaterial, OCCLUSION_IN_METALLIC_ROUGHNESS_BIT};
use crate::textures::DefaultTexture;
use ashlight_scene::{AlphaMode, Material, TextureRef};
use glam::Mat3;

/// The GPU form of a material (both lighting models' parameters; the frame picks one) for
/// geometry with (`vertex_colours`) or without vertex colours to multiply the base colour by.
pub fn gpu_material(m: &Material, vertex_colours: bool) -> GpuMaterial {
    let slots: [Option<TextureRef>; 6] = texture_slots(m).map(|r| r.copied());
    let p = &m.phong;
    let c = &m.cook_torrance;
    GpuMaterial {
        emissive: p.emissive.to_array(),
        shininess: p.shininess,
        ambient: p.ambient.to_array(),
        phong_fresnel: f32::from(u8::from(p.schlick)),
        diffuse: p.diffuse.to_array(),
        beckmann_m: c.m,
        specular: p.specular.to_array(),
        schlick_fresnel: match c.fresnel {
            ashlight_scene::FresnelMode::Full => 0.0,
            ashlight_scene::FresnelMode::Schlick => 1.0,
        },
        ior: c.ior.to_array(),
        metallic: m.metallic_factor,
        specular_scale: c.specular_scale.to_array(),
        roughness: m.roughness_factor,
        base_color: m.base_color_factor.to_array(),
        f0: c.f0.to_array(),
        double_sided: f32::from(u8::from(m.double_sided)),
        ct_emissive: c.emissive.to_array(),
        vertex_colors: u32::from(vertex_colours),
        ct_ambient: c.ambient.to_array(),
        alpha_mode: match m.alpha_mode {
            AlphaMode::Opaque => 0,
            AlphaMode::Mask { .. } => 1,
            AlphaMode::Blend => 2,
        },
        ct_diffuse: c.diffuse.to_array(),
        alpha_cutoff: match m.alpha_mode {
            AlphaMode::Mask { cutoff } => cutoff,
            _ => 0.5,
        },
        texture_bits: slots
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_some())
            .fold(0, |bits, (i, _)| bits | 1 << i)
            | if occlusion_in_metallic_roughness(m) {
                1 << OCCLUSION_IN_METALLIC_ROUGHNESS_BIT
            } else {
                0
            },
        uv1_bits: slots
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_some_and(|r| r.tex_coord == 1))
            .fold(0, |bits, (i, _)| bits | 1 << i),
        normal_scale: m.normal_scale,
        occlusion_strength: m.occlusion_strength,
        uv_transform: {
            let mut rows = [[0.0; 4]; 12];
            for (i, r) in slots.iter().enumerate() {
                let t = r
                    .and_then(|r| r.transform)
                    .map_or(Mat3::IDENTITY, |t| t.matrix());
                rows[2 * i] = [t.x_axis.x, t.y_axis.x, t.z_axis.x, 0.0];
                rows[2 * i + 1] = [t.x_axis.y, t.y_axis.y, t.z_axis.y, 0.0];
            }
            rows
        },
        mirror: m.mirror.to_array(),
        height_scale: m.height_scale,
        unlit: u32::from(m.unlit),
        dielectric_f0: m.dielectric_f0(),
        padding_1: 0,
        padding_2: 0,
    }
}

/// Whether the occlusion and metallic-roughness textures are one and the same reference
/// (image, sampler, coordinate set and transform): glTF's packed occlusion-roughness-metalness
/// texture, which the shaders then sample once for both.
fn occlusion_in_metallic_roughness(m: &Material) -> bool {
    m.occlusion_texture.is_some() && m.occlusion_texture == m.metallic_roughness_texture
}

/// A material's texture references in slot order (base colour, metallic-roughness, normal,
/// occlusion, emissive, height), as `material_textures.wgsl` binds them.
pub fn texture_slots(m: &Material) -> [Option<&TextureRef>; 6] {
    [
        m.base_color_texture.as_ref(),
        m.metallic_roughness_texture.as_ref(),
        m.normal_texture.as_ref(),
        m.occlusion_texture.as_ref(),
        m.emissive_texture.as_ref(),
        m.height_texture.as_ref(),
    ]
}

/// The default texture of each slot.
pub(super) const SLOT_DEFAULTS: [DefaultTexture; 6] = [
    DefaultTexture::WhiteSrgb,
    DefaultTexture::WhiteLinear,
    DefaultTexture::FlatNormal,
    DefaultTexture::WhiteLinear,
    DefaultTexture::WhiteSrgb,
    DefaultTexture::WhiteLinear,
];

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(texture: usize) -> Option<TextureRef> {
        Some(TextureRef {
            texture,
            tex_coord: 0,
            transform: None,
        })
    }

    #[test]
    fn a_packed_occlusion_roughness_metalness_texture_is_sampled_once() {
        let bit = 1 << OCCLUSION_IN_METALLIC_ROUGHNESS_BIT;
        let mut m = Material {
            metallic_roughness_texture: reference(1),
            occlusion_texture: reference(1),
            ..Material::default()
        };
        assert_eq!(gpu_material(&m, true).texture_bits & bit, bit);
        // Another image, another coordinate set, or no metallic-roughness texture: two samples.
        m.occlusion_texture = reference(2);
        assert_eq!(gpu_material(&m, true).texture_bits & bit, 0);
        m.occlusion_texture = Some(TextureRef {
            tex_coord: 1,
            ..reference(1).unwrap()
        });
        assert_eq!(gpu_material(&m, true).texture_bits & bit, 0);
        m.occlusion_texture = reference(1);
        m.metallic_roughness_texture = None;
        assert_eq!(gpu_material(&m, true).texture_bits & bit, 0);
    }
}
