//! The sum over lights every lighting model shares (docs/equations.md S3.3, S3.9): emission
//! and global ambient, then per light its ambient term and — where the light is in front,
//! scaled by its visibility V_i — the model's diffuse and specular terms, with the
//! enable flags and the two-sided rule of [`Globals`].

use glam::DVec3;

use crate::lights::Light;
use crate::surface::{shading_normal, Globals, Shaded, SurfacePoint, Viewer};

/// A material's part of the sum besides its BRDF: emission I_e and ambient reflectivity ρ_a.
#[derive(Clone, Copy, Debug)]
pub struct Reflectivity {
    /// Emitted radiance I_e.
    pub emissive: DVec3,
    /// Ambient reflectivity ρ_a.
    pub ambient: DVec3,
}

/// One light's diffuse and specular factors from a model's BRDF, per unit diffuse and
/// specular light intensity (n·ℓ included).
pub type LightTerms = (DVec3, DVec3);

/// Sums the lights at `point` seen by `viewer`: `brdf(n, l, v, n·l)` gives each light's
/// [`LightTerms`] where n·l > 0; `visibility(i)` is V_i for light `i`.
pub fn sum_lights(
    (point, viewer): (&SurfacePoint, &Viewer),
    reflectivity: Reflectivity,
    lights: &[Light],
    globals: &Globals,
    visibility: impl Fn(usize) -> f64,
    brdf: impl Fn(DVec3, DVec3, DVec3, f64) -> LightTerms,
) -> Shaded {
    let n = shading_normal(point.normal, point.front_facing, globals.two_sided);
    let p = point.position;
    let v = viewer.v(p);
    let e_a = Globals::flag(globals.enable_ambient);
    let e_d = Globals::flag(globals.enable_diffuse);
    let e_s = Globals::flag(globals.enable_specular);
    let mut nonspec = Globals::flag(globals.enable_emissive) * reflectivity.emissive
        + e_a * reflectivity.ambient * globals.global_ambient;
    let mut spec = DVec3::ZERO;
    for (i, light) in lights.iter().enumerate() {
        let Some(sample) = light.sample(p) else {
            continue;
        };
        // sample.{ambient,diffuse,specular} already carry δ·δ'.
        nonspec += e_a * reflectivity.ambient * sample.ambient;
        let ln = sample.l.dot(n);
        if ln > 0.0 {
            let vis = visibility(i);
            let (diffuse, specular) = brdf(n, sample.l, v, ln);
            nonspec += vis * e_d * diffuse * sample.diffuse;
            spec += vis * e_s * specular * sample.specular;
        }
    }
    Shaded { nonspec, spec }
}
