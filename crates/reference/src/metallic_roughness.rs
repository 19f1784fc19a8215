//! The glTF 2.0 metallic-roughness BRDF (glTF 2.0 specification, Appendix B). **Not defined
//! by docs/equations.md**; see the crate docs for the provenance and the choices made here.
//!
//! `α = roughness²`, GGX/Trowbridge–Reitz `D = α²/(π((n·h)²(α²−1)+1)²)`, height-correlated
//! Smith visibility `V = 0.5/((n·ℓ)√((n·v)²(1−α²)+α²) + (n·v)√((n·ℓ)²(1−α²)+α²))`,
//! `F = F₀ + (1−F₀)(1−v·h)^5` with `F₀ = lerp(0.04, baseColor, metallic)`,
//! `f = (1−F)·c_diff/π + F·D·V`, `c_diff = lerp(baseColor, 0, metallic)`;
//! radiance `= f·E·(n·ℓ)` per light.

use glam::DVec3;

use crate::error::ReferenceError;
use crate::fresnel::fresnel_schlick_rgb;
use crate::light_sum::{sum_lights, Reflectivity};
use crate::lights::Light;
use crate::surface::{Globals, Shaded, SurfacePoint, Viewer};

/// Smallest `α = roughness²` used (avoids the delta-function limit).
pub const MIN_ALPHA: f64 = 1e-3;

/// glTF metallic-roughness material (factors only, linear).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetallicRoughnessMaterial {
    /// `baseColorFactor.rgb` (linear).
    pub base_color: DVec3,
    /// `metallicFactor ∈ [0,1]`.
    pub metallic: f64,
    /// `roughnessFactor ∈ [0,1]` (perceptual; `α = roughness²`).
    pub roughness: f64,
    /// `emissiveFactor` (× `emissive_strength`), linear.
    pub emissive: DVec3,
    /// The dielectric part's `F₀`, `((ior − 1)/(ior + 1))²` (`KHR_materials_ior`; 0.04 for
    /// the default 1.5).
    pub dielectric_f0: f64,
}

impl MetallicRoughnessMaterial {
    /// A validated material (`metallic`, `roughness` in `[0,1]`, base colour finite).
    pub fn new(
        base_color: DVec3,
        metallic: f64,
        roughness: f64,
        emissive: DVec3,
    ) -> Result<Self, ReferenceError> {
        if !(0.0..=1.0).contains(&metallic) || !(0.0..=1.0).contains(&roughness) {
            return Err(ReferenceError::InvalidMaterial(
                "metallic and roughness must be in [0, 1]",
            ));
        }
        if !base_color.is_finite() || !emissive.is_finite() {
            return Err(ReferenceError::InvalidMaterial("colours must be finite"));
        }
        Ok(Self {
            base_color,
            metallic,
            roughness,
            emissive,
            dielectric_f0: 0.04,
        })
    }

    /// The material with `KHR_materials_ior`'s index of refraction (`ior ≥ 1`, or 0 for
    /// infinity).
    pub fn with_ior(mut self, ior: f64) -> Result<Self, ReferenceError> {
        if !(ior == 0.0 || ior >= 1.0) || !ior.is_finite() {
            return Err(ReferenceError::InvalidMaterial(
                "ior must be 0 or at least 1",
            ));
        }
        self.dielectric_f0 = ((ior - 1.0) / (ior + 1.0)).powi(2);
        Ok(self)
    }

    /// `α = max(roughness², 1e-3)`.
    pub fn alpha(&self) -> f64 {
        (self.roughness * self.roughness).max(MIN_ALPHA)
    }

    /// `F₀ = lerp(dielectric F₀ (0.04 by default), baseColor, metallic)`.
    pub fn f0(&self) -> DVec3 {
        DVec3::splat(self.dielectric_f0).lerp(self.base_color, self.metallic)
    }

    /// `c_diff = lerp(baseColor, 0, metallic)`; also used as `ρ_a` (S3.8 mapping).
    pub fn diffuse_colour(&self) -> DVec3 {
        self.base_color * (1.0 - self.metallic)
    }
}

/// GGX / Trowbridge–Reitz `D(n·h)` with `α` (not roughness); 0 for `n·h ≤ 0`.
pub fn ggx_d(n_dot_h: f64, alpha: f64) -> f64 {
    if n_dot_h <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let t = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    a2 / (std::f64::consts::PI * t * t)
}

/// Height-correlated Smith visibility `V = G/(4(n·ℓ)(n·v))`; 0 unless both cosines > 0.
pub fn smith_ggx_correlated_v(n_dot_l: f64, n_dot_v: f64, alpha: f64) -> f64 {
    if n_dot_l <= 0.0 || n_dot_v <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let gv = n_dot_l * (n_dot_v * n_dot_v * (1.0 - a2) + a2).sqrt();
    let gl = n_dot_v * (n_dot_l * n_dot_l * (1.0 - a2) + a2).sqrt();
    0.5 / (gv + gl)
}

/// `(diffuse BRDF, specular BRDF)` for unit `n, ℓ, v` (without the `n·ℓ` cosine). Both are
/// zero unless `n·ℓ > 0`; the specular lobe is also zero unless `n·v > 0` (the same
/// light-and-viewer-on-one-side rule as S4.2). `v·h` is clamped to `[0,1]` inside `F`.
pub fn brdf(n: DVec3, l: DVec3, v: DVec3, material: &MetallicRoughnessMaterial) -> (DVec3, DVec3) {
    let nl = n.dot(l);
    let nv = n.dot(v);
    if nl <= 0.0 {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    let h = (l + v).normalize_or_zero();
    let alpha = material.alpha();
    let f = fresnel_schlick_rgb(v.dot(h), material.f0());
    let diffuse = (DVec3::ONE - f) * material.diffuse_colour() / std::f64::consts::PI;
    let specular = if nv > 0.0 {
        f * ggx_d(n.dot(h), alpha) * smith_ggx_correlated_v(nl, nv, alpha)
    } else {
        DVec3::ZERO
    };
    (diffuse, specular)
}

/// Sums `f·E·(n·ℓ)` over lights (E = the light's diffuse colour × δ·δ' for the diffuse lobe and
/// specular colour × δ·δ' for the specular lobe, equal for glTF lights), plus emissive and
/// `c_diff ∗ (global ambient + Σ light ambient·δ·δ')`. Same enable, visibility and two-sided
/// rules as the other models.
pub fn shade_metallic_roughness(
    point: &SurfacePoint,
    viewer: &Viewer,
    material: &MetallicRoughnessMaterial,
    lights: &[Light],
    globals: &Globals,
    visibility: impl Fn(usize) -> f64,
) -> Shaded {
    let reflectivity = Reflectivity {
        emissive: material.emissive,
        ambient: material.diffuse_colour(),
    };
    sum_lights(
        (point, viewer),
        reflectivity,
        lights,
        globals,
        visibility,
        |n, l, v, nl| {
            let (fd, fs) = brdf(n, l, v, material);
            (fd * nl, fs * nl)
        },
    )
}
