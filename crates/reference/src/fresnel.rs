//! Fresnel reflectance of S4.5: the full unpolarised equation (IV.29) with a real index of
//! refraction `η`, `η` from normal-incidence reflectance `𝓕₀` (IV.32), and Schlick's
//! approximation. All per channel.

use glam::DVec3;

/// Largest `𝓕₀` accepted before (IV.32) (S4.5 robustness; `𝓕₀ → 1` gives `η → ∞`).
pub const MAX_F0: f64 = 0.99999;

/// `η = (1 + √𝓕₀)/(1 − √𝓕₀)` (IV.32), `𝓕₀` clamped to `[0, 0.99999]`.
pub fn eta_from_f0(f0: f64) -> f64 {
    let s = f0.clamp(0.0, MAX_F0).sqrt();
    (1.0 + s) / (1.0 - s)
}

/// Per-channel [`eta_from_f0`].
pub fn eta_from_f0_rgb(f0: DVec3) -> DVec3 {
    DVec3::new(eta_from_f0(f0.x), eta_from_f0(f0.y), eta_from_f0(f0.z))
}

/// `𝓕₀ = ((η − 1)/(η + 1))²` (IV.32).
pub fn f0_from_eta(eta: f64) -> f64 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

/// Per-channel [`f0_from_eta`].
pub fn f0_from_eta_rgb(eta: DVec3) -> DVec3 {
    DVec3::new(f0_from_eta(eta.x), f0_from_eta(eta.y), f0_from_eta(eta.z))
}

/// The full Fresnel equation (IV.29) with the S4.5 robustness rules: `c = ℓ·h` clamped to
/// `[0,1]`; `g² = η² + c² − 1 ≤ 0` → 1 (total internal reflection); `|η − 1| < 1e-6` → 0;
/// result clamped to `[0,1]`.
pub fn fresnel_full(c: f64, eta: f64) -> f64 {
    if (eta - 1.0).abs() < 1e-6 {
        return 0.0;
    }
    let c = c.clamp(0.0, 1.0);
    let g2 = eta * eta + c * c - 1.0;
    if g2 <= 0.0 {
        return 1.0;
    }
    let g = g2.sqrt();
    let a = (g - c) / (g + c);
    let b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    (0.5 * a * a * (1.0 + b * b)).clamp(0.0, 1.0)
}

/// Per-channel [`fresnel_full`].
pub fn fresnel_full_rgb(c: f64, eta: DVec3) -> DVec3 {
    DVec3::new(
        fresnel_full(c, eta.x),
        fresnel_full(c, eta.y),
        fresnel_full(c, eta.z),
    )
}

/// Schlick: `𝓕₀ + (1 − 𝓕₀)(1 − c)^5`, `c` clamped to `[0,1]`.
pub fn fresnel_schlick(c: f64, f0: f64) -> f64 {
    f0 + (1.0 - f0) * (1.0 - c.clamp(0.0, 1.0)).powi(5)
}

/// Per-channel [`fresnel_schlick`].
pub fn fresnel_schlick_rgb(c: f64, f0: DVec3) -> DVec3 {
    f0 + (DVec3::ONE - f0) * (1.0 - c.clamp(0.0, 1.0)).powi(5)
}
