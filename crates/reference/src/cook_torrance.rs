//! The book's Cook–Torrance model exactly as S4.2 states it:
//! `I_s = ((n·ℓ)/(n·v))·s·F·G·D·I_s^in` (no `π` or `4(n·ℓ)(n·v)` denominator; `D` carries the
//! `1/π`), with Phong ambient and diffuse, summed over lights as in S3.9.

use glam::DVec3;

use crate::error::ReferenceError;
use crate::fresnel::{eta_from_f0_rgb, f0_from_eta_rgb, fresnel_full_rgb, fresnel_schlick_rgb};
use crate::light_sum::{sum_lights, Reflectivity};
use crate::lights::Light;
use crate::microfacet::{beckmann_d, compute_g, MIN_ROUGHNESS};
use crate::surface::{Globals, Shaded, SurfacePoint, Viewer};

/// Which Fresnel formula the specular term uses (S4.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FresnelMode {
    /// The full equation (IV.29) with per-channel `η` (default).
    #[default]
    Full,
    /// Schlick with `𝓕₀ = ((η−1)/(η+1))²` per channel, evaluated at `c = ℓ·h`.
    Schlick,
}

/// Normal-incidence reflectances `𝓕₀` of book Fig. IV.24 (S4.5 table).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metal {
    /// Gold (0.93, 0.88, 0.38).
    Gold,
    /// Iridium (0.26, 0.28, 0.26).
    Iridium,
    /// Iron (0.44, 0.435, 0.43).
    Iron,
    /// Nickel (0.50, 0.47, 0.36).
    Nickel,
    /// Copper (0.93, 0.80, 0.46).
    Copper,
    /// Platinum (0.63, 0.62, 0.57).
    Platinum,
    /// Silver (0.97, 0.97, 0.96).
    Silver,
}

impl Metal {
    /// The metal's RGB `𝓕₀`.
    pub fn f0(self) -> DVec3 {
        match self {
            Metal::Gold => DVec3::new(0.93, 0.88, 0.38),
            Metal::Iridium => DVec3::new(0.26, 0.28, 0.26),
            Metal::Iron => DVec3::new(0.44, 0.435, 0.43),
            Metal::Nickel => DVec3::new(0.50, 0.47, 0.36),
            Metal::Copper => DVec3::new(0.93, 0.80, 0.46),
            Metal::Platinum => DVec3::new(0.63, 0.62, 0.57),
            Metal::Silver => DVec3::new(0.97, 0.97, 0.96),
        }
    }
}

/// Cook–Torrance material (S4.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CookTorranceMaterial {
    /// `I_e`.
    pub emissive: DVec3,
    /// `ρ_a`.
    pub ambient: DVec3,
    /// `ρ_d`.
    pub diffuse: DVec3,
    /// Per-channel index of refraction `η` (> 0).
    pub eta: DVec3,
    /// Beckmann roughness `m` (clamped to `≥ 1e-3` on use).
    pub roughness: f64,
    /// RGB `specular_scale` `s`.
    pub specular_scale: DVec3,
    /// Fresnel formula.
    pub fresnel: FresnelMode,
}

impl Default for CookTorranceMaterial {
    /// S4.6 defaults: Phong `ρ_a = 0.2`, `ρ_d = 0.8`, `m = 0.2`, `η = 1.3`, `s = 1`, Full.
    fn default() -> Self {
        Self {
            emissive: DVec3::ZERO,
            ambient: DVec3::splat(0.2),
            diffuse: DVec3::splat(0.8),
            eta: DVec3::splat(1.3),
            roughness: 0.2,
            specular_scale: DVec3::ONE,
            fresnel: FresnelMode::Full,
        }
    }
}

impl CookTorranceMaterial {
    /// A material from `𝓕₀` (converted by IV.32, `𝓕₀` clamped to `[0, 0.99999]`).
    pub fn from_f0(f0: DVec3, roughness: f64) -> Result<Self, ReferenceError> {
        if roughness < MIN_ROUGHNESS || !roughness.is_finite() {
            return Err(ReferenceError::InvalidMaterial("roughness must be >= 1e-3"));
        }
        if !f0.is_finite() || f0.min_element() < 0.0 {
            return Err(ReferenceError::InvalidMaterial(
                "F0 must be finite and >= 0",
            ));
        }
        Ok(Self {
            eta: eta_from_f0_rgb(f0),
            roughness,
            ..Self::default()
        })
    }

    /// The RS-08 metal set-up: `η` from the metal's `𝓕₀`, `ρ_a = ρ_d = 0.1·𝓕₀`, `s = 1`.
    pub fn metal(metal: Metal, roughness: f64) -> Result<Self, ReferenceError> {
        let f0 = metal.f0();
        let mut m = Self::from_f0(f0, roughness)?;
        m.ambient = 0.1 * f0;
        m.diffuse = 0.1 * f0;
        Ok(m)
    }

    /// `𝓕₀` implied by `η`.
    pub fn f0(&self) -> DVec3 {
        f0_from_eta_rgb(self.eta)
    }

    /// `F` at `c = ℓ·h` for this material's mode.
    pub fn fresnel_at(&self, c: f64) -> DVec3 {
        match self.fresnel {
            FresnelMode::Full => fresnel_full_rgb(c, self.eta),
            FresnelMode::Schlick => fresnel_schlick_rgb(c, self.f0()),
        }
    }
}

/// The book's specular intensity for unit `n, ℓ, v` and incoming specular intensity `i_s`:
/// `((n·ℓ)/(n·v))·s∗F(ℓ·h)·G·D(n·h)∗I_s^in`; 0 unless `n·ℓ > 1e-6` and `n·v > 1e-6` (and
/// when `ℓ = −v`).
pub fn specular(
    n: DVec3,
    l: DVec3,
    v: DVec3,
    material: &CookTorranceMaterial,
    i_s: DVec3,
) -> DVec3 {
    let nl = n.dot(l);
    let nv = n.dot(v);
    if nl <= 1e-6 || nv <= 1e-6 {
        return DVec3::ZERO;
    }
    let hh = l + v;
    let len = hh.length();
    if len == 0.0 {
        return DVec3::ZERO;
    }
    let h = hh / len;
    let d = beckmann_d(n.dot(h), material.roughness);
    let g = compute_g(n, l, v);
    let f = material.fresnel_at(l.dot(h));
    (nl / nv) * g * d * material.specular_scale * f * i_s
}

/// The multi-light Cook–Torrance equation of S4.2 (\[ASHLIGHT\] form), with the same
/// emissive/ambient/diffuse, attenuation, spot, visibility, enable and two-sided rules as
/// [`crate::phong::shade_phong`].
pub fn shade_cook_torrance(
    point: &SurfacePoint,
    viewer: &Viewer,
    material: &CookTorranceMaterial,
    lights: &[Light],
    globals: &Globals,
    visibility: impl Fn(usize) -> f64,
) -> Shaded {
    let reflectivity = Reflectivity {
        emissive: material.emissive,
        ambient: material.ambient,
    };
    sum_lights(
        (point, viewer),
        reflectivity,
        lights,
        globals,
        visibility,
        |n, l, v, ln| {
            (
                material.diffuse * ln,
                specular(n, l, v, material, DVec3::ONE),
            )
        },
    )
}
