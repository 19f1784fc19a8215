use glam::DVec3;

use super::{close, close3, SPEC_TOL};
use crate::colour::*;
use crate::tonemap::*;

#[test]
fn s5_1_srgb_table_x_srgb() {
    // (linear, linear_to_srgb, ×255, u8, gamma)
    let rows = [
        (0.001, 0.012920, 3.2946, 3, 0.043288),
        (0.0031308, 0.040450, 10.3147, 10, 0.072721),
        (0.01, 0.099853, 25.4625, 25, 0.123285),
        (0.18, 0.461356, 117.6458, 118, 0.458656),
        (0.25, 0.537099, 136.9602, 137, 0.532521),
        (0.5, 0.735357, 187.5160, 188, 0.729740),
        (0.75, 0.880825, 224.6104, 225, 0.877424),
        (1.0, 1.0, 255.0, 255, 1.0),
    ];
    for (x, s, s255, u, g) in rows {
        close(linear_to_srgb(x), s, SPEC_TOL);
        close(255.0 * linear_to_srgb(x), s255, 1e-4);
        assert_eq!(encode_srgb8(x), u, "linear {x}");
        close(gamma(x), g, SPEC_TOL);
    }
}

#[test]
fn s5_1_decode_and_round_trip_x_srgbd() {
    close(srgb_to_linear(0.5), 0.214041, SPEC_TOL);
    close(decode_srgb8(128), 0.215861, SPEC_TOL);
    close(decode_srgb8(188), 0.502886, SPEC_TOL);
    close(linear_to_srgb(1.0 / 255.0), 0.049840, SPEC_TOL);
    for u in 0..=255u8 {
        assert_eq!(encode_srgb8(decode_srgb8(u)), u);
    }
    // max |linear_to_srgb − gamma| = 0.0335 on [0,1] (S7 #18).
    let max = (0..=100_000)
        .map(|i| {
            let x = f64::from(i) / 100_000.0;
            (linear_to_srgb(x) - gamma(x)).abs()
        })
        .fold(0.0, f64::max);
    close(max, 0.0335, 5e-5);
    // Inputs outside [0,1] are clamped before encoding.
    assert_eq!(encode_srgb8(-1.0), 0);
    assert_eq!(encode_srgb8(7.0), 255);
    assert_eq!(to_unorm8(f64::NAN), 0);
    assert_eq!(to_unorm8(0.5), 128);
}

#[test]
fn tonemap_known_values() {
    close3(reinhard(DVec3::ONE), [0.5; 3], 1e-12);
    close3(aces_fitted(DVec3::ZERO), [0.0; 3], 1e-12);
    close3(aces_fitted(DVec3::ONE), [2.54 / 3.16; 3], 1e-12);
    close3(aces_fitted(DVec3::splat(1e6)), [1.0; 3], 1e-12);
    // PBR Neutral: below the compression start only the toe offset applies.
    close3(pbr_neutral(DVec3::splat(0.5)), [0.46; 3], 1e-12);
    close3(
        pbr_neutral(DVec3::splat(0.05)),
        [0.05 * 0.05 * 6.25; 3],
        1e-12,
    );
    // Grey 1.0: peak 0.96 → newPeak = 1 − 0.24²/0.44, all channels equal.
    close3(pbr_neutral(DVec3::ONE), [1.0 - 0.0576 / 0.44; 3], 1e-12);
    close3(
        tone_map(DVec3::new(-1.0, 0.5, 3.0), ToneMap::Clamp),
        [0.0, 0.5, 1.0],
        0.0,
    );
    close3(tone_map(DVec3::splat(3.0), ToneMap::None), [3.0; 3], 0.0);
    close(exposure_from_ev(-1.0), 0.5, 0.0);
    // Final pass: linear 0.5 → 188 (sRGB) or 128 (linear UNORM), S5.2.
    assert_eq!(FinalPass::default().apply(DVec3::splat(0.5)), [188; 3]);
    let linear = FinalPass {
        encoding: OutputEncoding::Linear,
        ..FinalPass::default()
    };
    assert_eq!(linear.apply(DVec3::splat(0.5)), [128; 3]);
    let exposed = FinalPass {
        exposure: 0.5,
        ..FinalPass::default()
    };
    assert_eq!(exposed.apply(DVec3::ONE), [188; 3]);
}

#[test]
fn tonemap_monotone_and_bounded() {
    for op in [
        ToneMap::Clamp,
        ToneMap::Reinhard,
        ToneMap::AcesFitted,
        ToneMap::KhronosPbrNeutral,
    ] {
        let mut prev = -1.0;
        for i in 0..=4000 {
            let x = f64::from(i) * 0.005;
            let y = tone_map(DVec3::splat(x), op).x;
            assert!(y >= prev - 1e-12, "{op:?} not monotone at {x}");
            assert!(
                (0.0..=1.0 + 1e-12).contains(&y),
                "{op:?} out of range at {x}"
            );
            prev = y;
        }
    }
    // Continuity of PBR Neutral at the compression start and the toe switch.
    let a = pbr_neutral(DVec3::splat(0.8 - 1e-9)).x;
    let b = pbr_neutral(DVec3::splat(0.8 + 1e-9)).x;
    close(a, b, 1e-7);
    close(
        pbr_neutral(DVec3::splat(0.08 - 1e-12)).x,
        pbr_neutral(DVec3::splat(0.08)).x,
        1e-9,
    );
}
