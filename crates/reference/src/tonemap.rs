//! The final pass: exposure, tone-map operator, optional sRGB encode and 8-bit quantisation.
//! **The operators are not defined by docs/equations.md** (which only says tone mapping happens at
//! encode time, S3.9/S5); they follow their published reference definitions, see crate docs.

use glam::DVec3;

use crate::colour::{linear_to_srgb_rgb, to_unorm8_rgb};

/// Tone-map operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ToneMap {
    /// Identity (values above 1 are clamped only by the 8-bit encode).
    #[default]
    None,
    /// `clamp01` per channel.
    Clamp,
    /// Reinhard `x/(1+x)` per channel.
    Reinhard,
    /// Narkowicz's ACES fit `x(2.51x+0.03)/(x(2.43x+0.59)+0.14)`, clamped to `[0,1]`; no
    /// pre-scale (apply any 0.6 factor through the exposure).
    AcesFitted,
    /// Khronos PBR Neutral (reference constants `K_s = 0.76`, `K_d = 0.15`).
    KhronosPbrNeutral,
}

/// Multiplies by the linear exposure scale.
pub fn apply_exposure(c: DVec3, exposure: f64) -> DVec3 {
    c * exposure
}

/// Exposure scale for a stop value: `2^ev`.
pub fn exposure_from_ev(ev: f64) -> f64 {
    ev.exp2()
}

/// Reinhard `x/(1+x)` per channel (negative inputs clamped to 0).
pub fn reinhard(c: DVec3) -> DVec3 {
    let c = c.max(DVec3::ZERO);
    c / (DVec3::ONE + c)
}

/// The ACES filmic fit (Narkowicz 2015), per channel, clamped to `[0,1]`.
pub fn aces_fitted(c: DVec3) -> DVec3 {
    let f = |x: f64| {
        let x = x.max(0.0);
        (x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
    };
    DVec3::new(f(c.x), f(c.y), f(c.z))
}

/// Khronos PBR Neutral tone mapper (reference GLSL of KhronosGroup/ToneMapping), for
/// non-negative linear input (negatives clamped to 0).
pub fn pbr_neutral(c: DVec3) -> DVec3 {
    const START_COMPRESSION: f64 = 0.8 - 0.04;
    const DESATURATION: f64 = 0.15;
    let mut c = c.max(DVec3::ZERO);
    let x = c.min_element();
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    c -= DVec3::splat(offset);
    let peak = c.max_element();
    if peak < START_COMPRESSION {
        return c;
    }
    let d = 1.0 - START_COMPRESSION;
    let new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION);
    c *= new_peak / peak;
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    c.lerp(DVec3::splat(new_peak), g)
}

/// Applies an operator.
pub fn tone_map(c: DVec3, op: ToneMap) -> DVec3 {
    match op {
        ToneMap::None => c,
        ToneMap::Clamp => c.clamp(DVec3::ZERO, DVec3::ONE),
        ToneMap::Reinhard => reinhard(c),
        ToneMap::AcesFitted => aces_fitted(c),
        ToneMap::KhronosPbrNeutral => pbr_neutral(c),
    }
}

/// How the final 8-bit target stores colour (S5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutputEncoding {
    /// sRGB-encoded 8-bit (an `_SRGB` attachment, or `_UNORM` with `linear_to_srgb` in the
    /// shader — exactly one encode either way).
    #[default]
    Srgb,
    /// Linear 8-bit `_UNORM` without encoding.
    Linear,
}

/// The GPU final pass: `exposure → tone map → clamp → (sRGB encode) → UNORM8`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinalPass {
    /// Linear exposure scale (1 = none).
    pub exposure: f64,
    /// Operator.
    pub tone_map: ToneMap,
    /// Target encoding.
    pub encoding: OutputEncoding,
}

impl Default for FinalPass {
    /// Exposure 1, no tone mapping, sRGB output.
    fn default() -> Self {
        Self {
            exposure: 1.0,
            tone_map: ToneMap::None,
            encoding: OutputEncoding::Srgb,
        }
    }
}

impl FinalPass {
    /// The display-referred value in `[0,1]` before quantisation (after the encode).
    pub fn encoded(&self, hdr: DVec3) -> DVec3 {
        let mapped = tone_map(apply_exposure(hdr, self.exposure), self.tone_map)
            .clamp(DVec3::ZERO, DVec3::ONE);
        match self.encoding {
            OutputEncoding::Srgb => linear_to_srgb_rgb(mapped),
            OutputEncoding::Linear => mapped,
        }
    }

    /// The stored 8-bit RGB.
    pub fn apply(&self, hdr: DVec3) -> [u8; 3] {
        to_unorm8_rgb(self.encoded(hdr))
    }
}
