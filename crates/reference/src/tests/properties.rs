//! Hand-written property tests (deterministic sweeps).

use glam::DVec3;

use super::{close, deg};
use crate::cook_torrance::Metal;
use crate::fresnel::*;
use crate::metallic_roughness::*;
use crate::microfacet::*;

/// A small deterministic generator (xorshift64*), so sweeps are reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform direction on the upper hemisphere around +z.
    fn hemisphere(&mut self) -> DVec3 {
        let z = self.next().max(1e-6);
        let phi = std::f64::consts::TAU * self.next();
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

/// `2π ∫₀^{π/2} f(θ) cos θ sin θ dθ` by composite Simpson.
fn hemisphere_integral(f: impl Fn(f64) -> f64) -> f64 {
    let n = 4000;
    let h = std::f64::consts::FRAC_PI_2 / f64::from(n);
    let g = |t: f64| f(t) * t.cos() * t.sin();
    let mut s = g(0.0) + g(std::f64::consts::FRAC_PI_2);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * g(f64::from(i) * h);
    }
    std::f64::consts::TAU * s * h / 3.0
}

#[test]
fn beckmann_normalisation_integral_is_one() {
    for m in [0.1, 0.2, 0.4, 0.7] {
        // Tolerance 1e-6: Simpson error plus the cos ψ < 1e-4 cut.
        close(hemisphere_integral(|t| beckmann_d(t.cos(), m)), 1.0, 1e-6);
    }
}

#[test]
fn ggx_normalisation_integral_is_one() {
    for alpha in [0.05, 0.2, 0.5, 1.0] {
        close(hemisphere_integral(|t| ggx_d(t.cos(), alpha)), 1.0, 1e-6);
    }
}

#[test]
fn fresnel_bounded_and_f0_at_normal_incidence() {
    for metal in [
        Metal::Gold,
        Metal::Iridium,
        Metal::Iron,
        Metal::Nickel,
        Metal::Copper,
        Metal::Platinum,
        Metal::Silver,
    ] {
        let f0 = metal.f0();
        let eta = eta_from_f0_rgb(f0);
        for k in 0..3 {
            // Full equation with η from F0 returns F0 at c = 1 within 1e-9; Schlick agrees.
            close(fresnel_full(1.0, eta[k]), f0[k], 1e-9);
            close(fresnel_schlick(1.0, f0[k]), fresnel_full(1.0, eta[k]), 1e-9);
        }
    }
    for eta in [0.5, 1.0 / 1.5, 0.999, 1.0, 1.001, 1.3, 1.5, 4.0, 55.0, 1e4] {
        for i in 0..=200 {
            let c = f64::from(i) / 200.0;
            let f = fresnel_full(c, eta);
            assert!((0.0..=1.0).contains(&f), "F({c}, {eta}) = {f}");
            let s = fresnel_schlick(c, f0_from_eta(eta));
            assert!((0.0..=1.0).contains(&s));
        }
    }
    // Schlick's worst-case error for η = 1.5 is ≈ 0.0357 (S4.5 NOTE), not 1 %.
    let worst = (0..=10_000)
        .map(|i| {
            let c = f64::from(i) / 10_000.0;
            (fresnel_full(c, 1.5) - fresnel_schlick(c, 0.04)).abs()
        })
        .fold(0.0, f64::max);
    close(worst, 0.0357, 5e-4);
}

#[test]
fn g_in_unit_interval_for_random_vectors() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..20_000 {
        let l = rng.hemisphere();
        let v = rng.hemisphere();
        let g = compute_g(DVec3::Z, l, v);
        assert!((0.0..=1.0 + 1e-12).contains(&g), "G = {g} for l={l}, v={v}");
        let expect = g / v.z;
        let closed = g_over_n_dot_v(DVec3::Z, l, v);
        if v.z > 1e-6 && l.z > 1e-6 {
            assert!(
                (closed - expect).abs() <= 1e-9 * expect.max(1.0),
                "{closed} vs {expect}"
            );
        }
    }
}

#[test]
fn gltf_brdf_known_values_and_energy() {
    let m =
        MetallicRoughnessMaterial::new(DVec3::new(0.9, 0.6, 0.3), 1.0, 0.5, DVec3::ZERO).unwrap();
    let alpha = m.alpha();
    close(alpha, 0.25, 0.0);
    // n = ℓ = v: D = 1/(πα²), V = 1/4, F = F0 = baseColor (metal), no diffuse.
    let (fd, fs) = brdf(DVec3::Z, DVec3::Z, DVec3::Z, &m);
    close(fd.length(), 0.0, 0.0);
    close(
        fs.x,
        0.9 / (4.0 * std::f64::consts::PI * alpha * alpha),
        1e-12,
    );
    // Dielectric at normal incidence: diffuse (1 − 0.04)·c/π.
    let d = MetallicRoughnessMaterial::new(DVec3::ONE, 0.0, 1.0, DVec3::ZERO).unwrap();
    let (fd, _) = brdf(DVec3::Z, DVec3::Z, DVec3::Z, &d);
    close(fd.x, 0.96 / std::f64::consts::PI, 1e-12);
    // White-furnace bound: directional albedo of the specular lobe with F = 1 is ≤ 1.
    let white = MetallicRoughnessMaterial::new(DVec3::ONE, 1.0, 0.6, DVec3::ZERO).unwrap();
    let v = DVec3::new(deg(30.0).sin(), 0.0, deg(30.0).cos());
    let mut rng = Rng(12345);
    let n_samples = 20_000;
    let mut sum = 0.0;
    for _ in 0..n_samples {
        let l = rng.hemisphere();
        let (_, fs) = brdf(DVec3::Z, l, v, &white);
        // Uniform hemisphere pdf 1/(2π).
        sum += fs.x * l.z * std::f64::consts::TAU;
    }
    let albedo = sum / f64::from(n_samples);
    assert!(albedo > 0.6 && albedo <= 1.02, "albedo {albedo}");
    assert!(MetallicRoughnessMaterial::new(DVec3::ONE, 1.5, 0.5, DVec3::ZERO).is_err());
}
