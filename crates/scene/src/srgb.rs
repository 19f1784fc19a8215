//! The sRGB transfer function (IEC 61966-2-1; docs/equations.md, sRGB section) in `f32`, computed
//! as the shaders compute it (`shaders/lib/color.wgsl`): for host work that must agree with
//! them, such as mip chains made on the host and 8-bit auxiliary images.

/// The linear value of the sRGB-encoded value `c` in [0, 1].
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB encoding of the linear value `x`, clamped to [0, 1] first.
pub fn linear_to_srgb(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        x * 12.92
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_worked_values_and_a_round_trip() {
        // docs/equations.md: sRGB 128/255 is linear 0.2159; the two pieces meet at the threshold.
        assert!((srgb_to_linear(128.0 / 255.0) - 0.2159).abs() < 5e-5);
        assert!((linear_to_srgb(0.003_130_8) - 0.040_45).abs() < 1e-5);
        for i in 0..=100 {
            let x = i as f32 / 100.0;
            assert!((srgb_to_linear(linear_to_srgb(x)) - x).abs() < 1e-5, "{x}");
        }
        assert_eq!(linear_to_srgb(2.0), linear_to_srgb(1.0));
    }
}
