//! Colour transfer functions of S5.1: sRGB encode/decode (VII.3), the pure gamma curve
//! (VII.2) and 8-bit UNORM quantisation `floor(255·x + 0.5)`.

use glam::DVec3;

/// `linear_to_srgb` (VII.3) for `x ∈ [0,1]` (input clamped to `[0,1]` first, S5.1).
pub fn linear_to_srgb(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    if x < 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// `srgb_to_linear` (inverse of VII.3), input clamped to `[0,1]`.
pub fn srgb_to_linear(y: f64) -> f64 {
    let y = y.clamp(0.0, 1.0);
    if y < 0.04045 {
        y / 12.92
    } else {
        ((y + 0.055) / 1.055).powf(2.4)
    }
}

/// `gamma(x) = x^(1/2.2)` (VII.2), for comparison only; ashlight encodes with sRGB.
pub fn gamma(x: f64) -> f64 {
    x.max(0.0).powf(1.0 / 2.2)
}

/// UNORM8 quantisation of an already-encoded value: `floor(255·clamp01(x) + 0.5)`
/// (round half up). NaN maps to 0.
pub fn to_unorm8(x: f64) -> u8 {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    // In [0, 255.5]: the cast truncates, which is the floor here.
    (255.0 * x + 0.5).floor() as u8
}

/// `u8 / 255`.
pub fn from_unorm8(u: u8) -> f64 {
    f64::from(u) / 255.0
}

/// A linear value clamped, sRGB-encoded and quantised: what an `_SRGB` attachment stores.
pub fn encode_srgb8(linear: f64) -> u8 {
    to_unorm8(linear_to_srgb(linear))
}

/// The linear value an `_SRGB` texel `u` decodes to.
pub fn decode_srgb8(u: u8) -> f64 {
    srgb_to_linear(from_unorm8(u))
}

/// Per-channel [`linear_to_srgb`].
pub fn linear_to_srgb_rgb(c: DVec3) -> DVec3 {
    DVec3::new(
        linear_to_srgb(c.x),
        linear_to_srgb(c.y),
        linear_to_srgb(c.z),
    )
}

/// Per-channel [`srgb_to_linear`].
pub fn srgb_to_linear_rgb(c: DVec3) -> DVec3 {
    DVec3::new(
        srgb_to_linear(c.x),
        srgb_to_linear(c.y),
        srgb_to_linear(c.z),
    )
}

/// Per-channel [`to_unorm8`].
pub fn to_unorm8_rgb(c: DVec3) -> [u8; 3] {
    [to_unorm8(c.x), to_unorm8(c.y), to_unorm8(c.z)]
}
