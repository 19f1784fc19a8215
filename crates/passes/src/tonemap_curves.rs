//! tonemap.wgsl's `final_colour` on the CPU, in f64: exposure, the operator, the clamp and
//! the sRGB encoding of one linear colour. The tone-map pass clears the part of its output
//! that nothing was drawn in to this value instead of mapping those texels one by one
//! (tonemap.rs). The tests check it against `ashlight-reference`, which implements the same
//! curves independently (the renderer does not depend on its own test oracle).

use super::settings::Tonemap;
use glam::DVec3;

/// The encoded (display-referred, `[0, 1]`) value of linear `rgb` under `op` and a linear
/// exposure scale, as tonemap.wgsl computes it.
pub(super) fn encoded(op: Tonemap, exposure: f64, rgb: DVec3) -> DVec3 {
    let x = rgb.max(DVec3::ZERO) * exposure;
    let mapped = match op {
        Tonemap::None => x,
        Tonemap::Reinhard => x / (DVec3::ONE + x),
        Tonemap::Aces => x.map(aces_fitted),
        Tonemap::PbrNeutral => pbr_neutral(x),
    };
    mapped.clamp(DVec3::ZERO, DVec3::ONE).map(srgb_encoded)
}

/// Narkowicz's fit of the ACES filmic curve, clamped to `[0, 1]`.
fn aces_fitted(x: f64) -> f64 {
    let (a, b, c, d, e) = (2.51, 0.03, 2.43, 0.59, 0.14);
    ((x * (a * x + b)) / (x * (c * x + d) + e)).clamp(0.0, 1.0)
}

/// Khronos PBR Neutral for non-negative input.
fn pbr_neutral(input: DVec3) -> DVec3 {
    let start_compression = 0.8 - 0.04;
    let desaturation = 0.15;
    let x = input.min_element();
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let color = input - DVec3::splat(offset);
    let peak = color.max_element();
    if peak < start_compression {
        return color;
    }
    let d = 1.0 - start_compression;
    let new_peak = 1.0 - d * d / (peak + d - start_compression);
    let g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    (color * (new_peak / peak)).lerp(DVec3::splat(new_peak), g)
}

/// The sRGB transfer function of a value in `[0, 1]` (IEC 61966-2-1).
fn srgb_encoded(x: f64) -> f64 {
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ashlight_reference::tonemap::{FinalPass, OutputEncoding, ToneMap};

    /// The reference's form of an operator (tonemap.wgsl's "none" clamps).
    fn reference_operator(op: Tonemap) -> ToneMap {
        match op {
            Tonemap::None => ToneMap::Clamp,
            Tonemap::Reinhard => ToneMap::Reinhard,
            Tonemap::Aces => ToneMap::AcesFitted,
            Tonemap::PbrNeutral => ToneMap::KhronosPbrNeutral,
        }
    }

    #[test]
    fn every_operator_matches_the_reference() {
        let colours = [
            DVec3::ZERO,
            DVec3::splat(0.002),
            DVec3::new(0.05, 0.5, 0.9),
            DVec3::new(0.2, 0.01, 3.0),
            DVec3::splat(0.5),
            DVec3::new(4.0, 12.0, 0.3),
            DVec3::new(-0.5, 0.25, 1.0),
        ];
        for op in [
            Tonemap::None,
            Tonemap::Reinhard,
            Tonemap::Aces,
            Tonemap::PbrNeutral,
        ] {
            for exposure in [0.25, 1.0, 2.0] {
                let reference = FinalPass {
                    exposure,
                    tone_map: reference_operator(op),
                    encoding: OutputEncoding::Srgb,
                };
                for c in colours {
                    let ours = encoded(op, exposure, c);
                    let theirs = reference.encoded(c.max(DVec3::ZERO));
                    assert!(
                        (ours - theirs).abs().max_element() < 1e-12,
                        "{op:?} at exposure {exposure} of {c}: {ours} vs the reference's {theirs}"
                    );
                }
            }
        }
    }
}
