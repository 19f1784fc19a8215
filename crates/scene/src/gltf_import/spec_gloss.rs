//! `KHR_materials_pbrSpecularGlossiness` (archived by Khronos; older assets still carry it)
//! converted to metallic-roughness on import, as the Babylon.js and Blender importers do:
//! roughness `1 − glossiness`; metalness solved from the perceived brightness of the
//! diffuse and specular colours with a dielectric `F₀` of 0.04; the base colour blended
//! between the diffuse and the specular colour by metalness².
//!
//! A material with a `specularGlossinessTexture` is converted texel by texel once the images
//! are decoded ([`bake`]): a base-colour and a metallic-roughness texture of the larger of
//! the two textures' sizes replace the diffuse texture and the factors.

use crate::model::{ColorSpace, ImageData, Material, Texture, TextureRef};
use crate::srgb::{linear_to_srgb, srgb_to_linear};
use glam::{Vec3, Vec4};
use std::sync::Arc;

/// The dielectric reflectance the conversion assumes.
const DIELECTRIC_F0: f32 = 0.04;

/// The metallic-roughness factors of a specular-glossiness material:
/// `(base colour with alpha, metallic, roughness)`.
pub(crate) fn to_metallic_roughness(
    diffuse: Vec4,
    specular: Vec3,
    glossiness: f32,
) -> (Vec4, f32, f32) {
    let one_minus_specular_strength = 1.0 - specular.max_element();
    let metallic = solve_metallic(
        perceived_brightness(diffuse.truncate()),
        perceived_brightness(specular),
        one_minus_specular_strength,
    );
    let from_diffuse = diffuse.truncate() * one_minus_specular_strength
        / (1.0 - DIELECTRIC_F0)
        / (1.0 - metallic).max(1e-4);
    let from_specular =
        (specular - Vec3::splat(DIELECTRIC_F0 * (1.0 - metallic))) / metallic.max(1e-4);
    let base = from_diffuse
        .lerp(from_specular, metallic * metallic)
        .clamp(Vec3::ZERO, Vec3::ONE);
    (
        base.extend(diffuse.w),
        metallic,
        (1.0 - glossiness).clamp(0.0, 1.0),
    )
}

/// A material whose specular-glossiness texture waits for its image to be converted texel
/// by texel (materials.rs records it, [`bake`] converts it).
pub(crate) struct PendingBake {
    /// The material's index.
    pub material: usize,
    /// Its diffuse texture, if any (sRGB colour, linear alpha).
    pub diffuse: Option<TextureRef>,
    /// Its specular-glossiness texture (sRGB specular colour, linear glossiness in alpha).
    pub specular_glossiness: TextureRef,
    /// `diffuseFactor`.
    pub diffuse_factor: Vec4,
    /// `specularFactor`.
    pub specular_factor: Vec3,
    /// `glossinessFactor`.
    pub glossiness_factor: f32,
    /// The material's `extras` override its lighting parameters: they are not derived again.
    pub overridden: bool,
}

/// Converts each pending material texel by texel: appends its base-colour (sRGB) and
/// metallic-roughness (linear: roughness in G, metalness in B) textures to `textures` and
/// points the material at them, with factors of one. A diffuse texture read through other
/// coordinates than the specular-glossiness one cannot be combined texel by texel: such a
/// material keeps its converted factors, with a warning.
pub(crate) fn bake(
    pending: &[PendingBake],
    materials: &mut [Material],
    textures: &mut Vec<Texture>,
    warnings: &mut Vec<String>,
) {
    for p in pending {
        let sg = p.specular_glossiness;
        let diffuse = p
            .diffuse
            .filter(|d| (d.tex_coord, d.transform) == (sg.tex_coord, sg.transform));
        if p.diffuse.is_some() && diffuse.is_none() {
            warnings.push(format!(
                "material {}: KHR_materials_pbrSpecularGlossiness's diffuse and \
                 specularGlossiness textures use different texture coordinates; only the \
                 factors are converted",
                p.material
            ));
            continue;
        }
        let source = &textures[sg.texture];
        let (sampler, image_index) = (source.sampler, source.image_index);
        let specular_image = source.image.clone();
        let diffuse_image = diffuse.map(|d| textures[d.texture].image.clone());
        let (base, metal_rough) = convert_texels(p, &specular_image, diffuse_image.as_deref());
        let mut add = |name: &str, image: ImageData, color_space| {
            textures.push(Texture {
                name: Some(format!("material {} {name}", p.material)),
                image_index,
                image: Arc::new(image),
                sampler,
                color_space,
            });
            TextureRef {
                texture: textures.len() - 1,
                ..sg
            }
        };
        let base_ref = add(
            "base colour (from specular-glossiness)",
            base,
            ColorSpace::Srgb,
        );
        let mr_ref = add(
            "metallic-roughness (from specular-glossiness)",
            metal_rough,
            ColorSpace::Linear,
        );
        let m = &mut materials[p.material];
        m.base_color_texture = Some(base_ref);
        m.base_color_factor = Vec4::ONE;
        m.metallic_roughness_texture = Some(mr_ref);
        m.metallic_factor = 1.0;
        m.roughness_factor = 1.0;
        if !p.overridden {
            m.derive_lighting_params();
        }
    }
}

/// The base-colour and metallic-roughness images of `p`: each texel of the larger of the
/// two images converted by [`to_metallic_roughness`] (the smaller sampled at the nearest
/// texel).
fn convert_texels(
    p: &PendingBake,
    specular: &ImageData,
    diffuse: Option<&ImageData>,
) -> (ImageData, ImageData) {
    let (w, h) = diffuse.map_or((specular.width, specular.height), |d| {
        (d.width.max(specular.width), d.height.max(specular.height))
    });
    let mut base = Vec::with_capacity((w * h * 4) as usize);
    let mut metal_rough = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let uv = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            let s = nearest(specular, uv);
            let d = diffuse.map_or(Vec4::ONE, |d| decode_colour(nearest(d, uv)));
            let (colour, metallic, roughness) = to_metallic_roughness(
                p.diffuse_factor * d,
                p.specular_factor * decode_colour(s).truncate(),
                p.glossiness_factor * f32::from(s[3]) / 255.0,
            );
            let c = colour
                .truncate()
                .to_array()
                .map(|c| unorm8(linear_to_srgb(c)));
            base.extend_from_slice(&[c[0], c[1], c[2], unorm8(colour.w)]);
            metal_rough.extend_from_slice(&[255, unorm8(roughness), unorm8(metallic), 255]);
        }
    }
    let image = |pixels| ImageData {
        name: None,
        width: w,
        height: h,
        pixels,
    };
    (image(base), image(metal_rough))
}

/// The texel of `image` nearest `uv` (in 0..1).
fn nearest(image: &ImageData, (u, v): (f32, f32)) -> [u8; 4] {
    let x = ((u * image.width as f32) as u32).min(image.width.saturating_sub(1));
    let y = ((v * image.height as f32) as u32).min(image.height.saturating_sub(1));
    let i = ((y * image.width + x) * 4) as usize;
    match image.pixels.get(i..i + 4) {
        Some(p) => [p[0], p[1], p[2], p[3]],
        None => [255; 4],
    }
}

/// An RGBA8 texel with sRGB colour and linear alpha, as linear RGBA.
fn decode_colour(t: [u8; 4]) -> Vec4 {
    let c = |v: u8| srgb_to_linear(f32::from(v) / 255.0);
    Vec4::new(c(t[0]), c(t[1]), c(t[2]), f32::from(t[3]) / 255.0)
}

/// `x` in 0..1 as an 8-bit value.
fn unorm8(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// `sqrt(0.299 r² + 0.587 g² + 0.114 b²)`.
fn perceived_brightness(c: Vec3) -> f32 {
    (0.299 * c.x * c.x + 0.587 * c.y * c.y + 0.114 * c.z * c.z).sqrt()
}

/// The metalness whose blend of a dielectric and a metal gives `specular`'s brightness
/// beside `diffuse`'s: the root of `a m² + b m + c = 0`.
fn solve_metallic(diffuse: f32, specular: f32, one_minus_specular_strength: f32) -> f32 {
    if specular < DIELECTRIC_F0 {
        return 0.0;
    }
    let a = DIELECTRIC_F0;
    let b = diffuse * one_minus_specular_strength / (1.0 - DIELECTRIC_F0) + specular
        - 2.0 * DIELECTRIC_F0;
    let c = DIELECTRIC_F0 - specular;
    let d = (b * b - 4.0 * a * c).max(0.0);
    ((-b + d.sqrt()) / (2.0 * a)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dielectric_keeps_its_diffuse_colour_and_a_metal_takes_its_specular_colour() {
        let (base, metallic, roughness) =
            to_metallic_roughness(Vec4::new(0.8, 0.2, 0.2, 1.0), Vec3::splat(0.04), 0.6);
        assert!(metallic < 1e-3, "{metallic}");
        assert!((roughness - 0.4).abs() < 1e-6);
        let want = Vec3::new(0.8, 0.2, 0.2) * 0.96 / 0.96;
        assert!(
            (base.truncate() - want).abs().max_element() < 1e-3,
            "{base}"
        );
        let gold = Vec3::new(1.0, 0.766, 0.336);
        let (base, metallic, roughness) =
            to_metallic_roughness(Vec4::new(0.0, 0.0, 0.0, 0.5), gold, 0.8);
        assert!(metallic > 0.99, "{metallic}");
        assert!((roughness - 0.2).abs() < 1e-6);
        assert!(
            (base.truncate() - gold).abs().max_element() < 2e-2,
            "{base}"
        );
        assert_eq!(base.w, 0.5);
    }
}
