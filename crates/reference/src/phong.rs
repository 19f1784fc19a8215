//! The complete Phong equation of S3.9 (book §IV.1): emissive, global and per-light ambient,
//! Lambert diffuse, specular in reflection or halfway form, Schlick's Fresnel on `ρ_s`
//! (IV.12), attenuation, spotlights, per-light visibility and two-sided lighting.

use glam::DVec3;

use crate::light_sum::{sum_lights, Reflectivity};
use crate::lights::Light;
use crate::surface::{guarded_pow, Globals, Shaded, SpecularForm, SurfacePoint, Viewer};

/// Phong material (S3.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhongMaterial {
    /// `I_e`.
    pub emissive: DVec3,
    /// `ρ_a`.
    pub ambient: DVec3,
    /// `ρ_d`.
    pub diffuse: DVec3,
    /// `ρ_s`.
    pub specular: DVec3,
    /// Specular exponent `f ≥ 0` (used as is by both forms).
    pub shininess: f64,
    /// `u_F ∈ [0,1]`: scales Schlick's `β` (0 = no Fresnel).
    pub use_fresnel: f64,
}

impl Default for PhongMaterial {
    /// S3.8 defaults (legacy OpenGL): `I_e = 0`, `ρ_a = 0.2`, `ρ_d = 0.8`, `ρ_s = 0`, `f = 0`,
    /// `u_F = 0`.
    fn default() -> Self {
        Self {
            emissive: DVec3::ZERO,
            ambient: DVec3::splat(0.2),
            diffuse: DVec3::splat(0.8),
            specular: DVec3::ZERO,
            shininess: 0.0,
            use_fresnel: 0.0,
        }
    }
}

/// Schlick's `β = (1 − ℓ·n)^5` of S3.4 (the Phong form uses `ℓ·n`, not `ℓ·h`); `ℓ·n` is
/// clamped to `[0,1]`.
pub fn schlick_beta(l_dot_n: f64) -> f64 {
    (1.0 - l_dot_n.clamp(0.0, 1.0)).powi(5)
}

/// `ρ̃_s = lerp(ρ_s, (1,1,1), u_F·(1 − ℓ·n)^5)` (IV.12 with the reference shader's `u_F`).
/// It **replaces** `ρ_s` in the specular term.
pub fn fresnel_specular_colour(rho_s: DVec3, l_dot_n: f64, use_fresnel: f64) -> DVec3 {
    rho_s.lerp(DVec3::ONE, use_fresnel * schlick_beta(l_dot_n))
}

/// Mirror direction `r = 2(ℓ·n)n − ℓ` (S3.1).
pub fn reflect_light(l: DVec3, n: DVec3) -> DVec3 {
    2.0 * l.dot(n) * n - l
}

/// The specular base before the exponent: `max(r·v, 0)` or `max(h·n, 0)` (0 when
/// `‖ℓ + v‖ < 1e-6`), S3.9.
pub fn specular_base(n: DVec3, l: DVec3, v: DVec3, form: SpecularForm) -> f64 {
    match form {
        SpecularForm::Reflection => reflect_light(l, n).dot(v).max(0.0),
        SpecularForm::Halfway => {
            let hh = l + v;
            let len = hh.length();
            if len < 1e-6 {
                0.0
            } else {
                (hh / len).dot(n).max(0.0)
            }
        }
    }
}

/// Evaluates S3.9 for one point. `visibility(i)` is `V_i ∈ [0,1]` for light `i` (use
/// [`crate::surface::fully_lit`] without shadows); it multiplies diffuse and specular only.
pub fn shade_phong(
    point: &SurfacePoint,
    viewer: &Viewer,
    material: &PhongMaterial,
    lights: &[Light],
    globals: &Globals,
    visibility: impl Fn(usize) -> f64,
) -> Shaded {
    let reflectivity = Reflectivity {
        emissive: material.emissive,
        ambient: material.ambient,
    };
    let form = globals.specular_form;
    sum_lights(
        (point, viewer),
        reflectivity,
        lights,
        globals,
        visibility,
        |n, l, v, ln| {
            let sf = guarded_pow(specular_base(n, l, v, form), material.shininess);
            let rs = fresnel_specular_colour(material.specular, ln, material.use_fresnel);
            (material.diffuse * ln, rs * sf)
        },
    )
}
