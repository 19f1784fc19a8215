//! `KHR_materials_pbrSpecularGlossiness` (archived by Khronos; older assets still carry it)
//! converted to metallic-roughness on import, as the Babylon.js and Blender importers do:
//! roughness `1 − glossiness`; metalness solved from the perceived brightness of the
//! diffuse and specular colours with a dielectric `F₀` of 0.04; the base colour blended
//! between the diffuse and the specular colour by metalness².

use glam::{Vec3, Vec4};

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
