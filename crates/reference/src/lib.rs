//! # ashlight-reference — an f64 CPU reference of ashlight's lighting equations
//!
//! Written from `docs/equations.md` (S-numbers below refer to it), independently of any WGSL.
//! GPU tests render analytic scenes and compare each pixel with this crate's evaluation,
//! using the tolerances of docs/equations.md S6 (absolute 1e-5 / relative 1e-4 for geometry and
//! linear lighting, relative 1e-3 where `pow` has exponents above 10, ±1 LSB for 8-bit).
//!
//! ## Modules
//! * [`transform`] — rotation, LookAt, `O_gl`/`Frustum`/`Perspective` and their Vulkan form
//!   `P_vk = F·Dz·P_gl`, NDC ↔ framebuffer, normal matrices, perspective-correct weights.
//! * [`camera`] — view + projection; world → framebuffer pixel and pixel centre → ray.
//! * [`geometry`] — exact ray–sphere / ray–plane intersection.
//! * [`lights`] — directional / point / spot lights, attenuation, spot factor, glTF mapping.
//! * [`surface`] — shared inputs (point, viewer, global switches) and the `(nonspec, spec)`
//!   result.
//! * [`phong`] — the complete Phong equation S3.9; [`gouraud`] — Gouraud helper (S3.11).
//! * [`microfacet`], [`fresnel`], [`cook_torrance`] — the book's Cook–Torrance (S4).
//! * [`metallic_roughness`] — glTF 2.0 metallic-roughness BRDF (not in docs/equations.md).
//! * [`material`] — the per-object model selector.
//! * [`shadow`] — planar projected shadows (S2.1) and analytic occlusion.
//! * [`colour`] — sRGB / gamma / UNORM8 (S5.1); [`tonemap`] — exposure, operators, final pass.
//! * [`scene`] — analytic scenes, `shade_pixel`, `Silhouette` masks.
//!
//! ## How GPU tests use this
//! ```
//! use ashlight_reference::prelude::*;
//! use glam::DVec3;
//!
//! # fn main() -> Result<(), ReferenceError> {
//! let camera = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y)?
//!     .orthographic((-2.0, 2.0), (-2.0, 2.0), 0.1, 20.0)?;
//! let material = Material::Phong(PhongMaterial {
//!     specular: DVec3::splat(0.5), shininess: 20.0, ..PhongMaterial::default()
//! });
//! let scene = AnalyticScene::new(
//!     camera,
//!     vec![Object::sphere(DVec3::ZERO, 1.0, material)?],
//!     vec![Light::point(DVec3::new(2.0, 3.0, 4.0), DVec3::ONE)],
//!     DVec3::splat(0.1),
//! );
//! let (w, h) = (64, 64);
//! // The GPU renders the same scene (a finely tessellated sphere or an analytic ray-marched
//! // one) into an RGBA32F target; for every pixel that is not near an edge:
//! if scene.silhouette(32, 32, w, h, 1) == Silhouette::Interior {
//!     let expected = scene.shade_pixel(32, 32, w, h).expect("sphere covers the centre");
//!     // compare with the GPU value within the tolerances of docs/equations.md S6
//!     assert!(expected.x > 0.0);
//! }
//! // Tessellated meshes: evaluate at the position/normal the GPU wrote to its auxiliary
//! // attachments instead of the analytic hit:
//! let p = SurfacePoint { position: DVec3::new(0.0, 0.0, 1.0), normal: DVec3::Z, front_facing: true };
//! let _shaded = scene.shade_point(0, &p);
//! // 8-bit outputs: FinalPass { exposure, tone_map, encoding }.apply(radiance) -> [u8; 3].
//! # Ok(()) }
//! ```
//! Pixel `(x, y)` is sampled at its centre `(x + ½, y + ½)`, row 0 at the top, exactly like
//! Vulkan's rasteriser with `P_vk` and a positive-height viewport. For view-space checks of
//! single formulas call the model functions directly with [`surface::Viewer::view_space_local`].
//!
//! ## Spec choices made here (the shaders must match these)
//! Where docs/equations.md fixes a rule it is quoted by section; where it is silent the choice is
//! marked **(choice)**.
//! 1. **Two-sided N (S3.7/S3.9):** the shading normal is `normalize(n)` negated when
//!    `two_sided && !front_facing`, where `front_facing` is the *primitive's* facing
//!    (rasteriser `front_facing`; for ray hits `geometric_normal·ray_dir < 0`), not the sign
//!    of `v·n`. No extra clamp on `v·n`. `‖n‖ < 1e-6` → zero normal (only emissive + ambient).
//!    `two_sided` is a global ([`surface::Globals`], default true); single-sided objects set
//!    [`scene::Object::cull_back_faces`]. With culling off and `two_sided = false`, back faces
//!    are lit with the unflipped normal.
//! 2. **Phong specular (S3.9):** *not* multiplied by `ℓ·n`; gated by `χ = [ℓ·n > 0]` only.
//!    `pow(x, f)`: 1 for `f = 0`, 0 for `x ≤ 0`. Reflection form `max(r·v,0)^f`,
//!    `r = 2(ℓ·n)n − ℓ`; halfway form `max(h·n,0)^f`, `S = 0` when `‖ℓ+v‖ < 1e-6`. The exponent
//!    is used as given for both forms: **no** `4·f` conversion (S3.2).
//! 3. **Schlick in Phong (S3.4/S3.9):** `ρ̃_s = lerp(ρ_s, 1, u_F·(1−ℓ·n)^5)` **replaces** `ρ_s`
//!    (it is not multiplied onto it); uses `ℓ·n`, not `ℓ·h`.
//! 4. **Attenuation (S3.5):** `δ = 1/max(k_c + k_l d + k_q d², 1e-8)`, positional lights only,
//!    never directional; coefficients validated `≥ 0`, not all zero. `δ·δ'` multiply *all* of a
//!    light's terms including its ambient (the equation, not the book's shader; S7 #4).
//! 5. **Spot (S3.5):** hard cut-off `−ℓ·s ≥ cos θ_c` (note `≥`), `δ' = pow(max(−ℓ·s,0), c)`
//!    inside — the exponent applies to `cos φ = −ℓ·s` (angle between the axis and the
//!    light→point direction); `c = 0` → exactly 1. No smooth inner/outer falloff.
//! 6. **Directional lights (S3.1):** store the travel direction, `ℓ = −dir`.
//! 7. **Visibility (S2):** `V_i` multiplies diffuse and specular only; emissive, global and
//!    per-light ambient are never shadowed. Analytic `V_i` is 0/1 (segment/half-line to the
//!    light blocked by any object, offset 1e-9); only lights with `casts_shadows`.
//! 8. **Cook–Torrance (S4.2):** the book's form
//!    `I_s = (n·ℓ)/(n·v) · s∗F(ℓ·h)∗G·D(n·h)∗I_s^in` — no `π`, no `4(n·ℓ)(n·v)` denominator;
//!    `D` is Beckmann *with* `1/π` (S4.3): `exp(−tan²ψ/m²)/(π m² cos⁴ψ)`, `m ≥ 1e-3`,
//!    `cos ψ < 1e-4 → 0`. `G` is the book's `ComputeG` (not `min(1,G_m,G_s)`), always with the
//!    non-coplanar projected normal `m`. Specular is 0 unless `n·ℓ > 1e-6` and `n·v > 1e-6`.
//!    Ambient and diffuse are the Phong terms; emissive allowed; enable flags apply **(choice:
//!    the S4.2 equation has no flags; they are applied as in Phong)**.
//! 9. **Fresnel (S4.5):** full equation (IV.29) per RGB channel with `η` from `𝓕₀` by (IV.32)
//!    (`𝓕₀` clamped to `[0, 0.99999]`), `c = ℓ·h` clamped to `[0,1]`, TIR → 1,
//!    `|η−1| < 1e-6` → 0, result clamped to `[0,1]`. Schlick option uses `𝓕₀ = ((η−1)/(η+1))²`
//!    and `c = ℓ·h`; `s` is an RGB `specular_scale`.
//! 10. **glTF metallic-roughness (choice: not in docs/equations.md)**: glTF 2.0 Appendix B with the
//!     height-correlated Smith `V` (as the brief asks; the glTF spec's own text shows the
//!     separable form), `α = max(roughness², 1e-3)`, `F` Schlick at `v·h`,
//!     `f_diffuse = (1−F)·c_diff/π` (Lambert with `1/π`), radiance `(f_d + f_s)·E·(n·ℓ)`,
//!     specular 0 unless `n·v > 0`; ambient `c_diff ∗ I_a` (the S3.8 Phong mapping
//!     `ρ_a = baseColor·(1−metallic)`). Lights use the S3.8 glTF mapping: `colour·intensity`
//!     into diffuse and specular, attenuation `(0,0,1)` with the `1e-8` guard (no `range`
//!     window), spot = hard cut-off at the outer cone angle with exponent 0.
//! 11. **Tone mapping (choice: not in docs/equations.md)**: exposure is a linear multiplier (`2^EV`
//!     helper); operators None (identity), Clamp, Reinhard `x/(1+x)` per channel, ACES
//!     Narkowicz fit `x(2.51x+.03)/(x(2.43x+.59)+.14)` clamped, **no** 0.6 pre-scale, Khronos
//!     PBR Neutral (reference GLSL: `K_s = 0.8−0.04`, `K_d = 0.15`, final mix toward
//!     `newPeak`). Final pass order: exposure → operator → clamp01 → sRGB encode (VII.3) →
//!     `floor(255x + 0.5)`.
//! 12. **sRGB (S5.1):** exact piecewise curves with thresholds 0.0031308 / 0.04045; inputs
//!     clamped to `[0,1]`.
//! 13. **Viewer:** scenes evaluate lighting in world space; by default the viewer follows
//!     the projection — local (`v = normalize(eye − p)`) under a perspective camera,
//!     non-local (`v` = the camera's `+z` axis) under an orthographic one, whose rays are
//!     parallel — and either can be asked for explicitly ([`scene::ViewerChoice`]).
//! 14. **Planar shadows (S2.1):** `π` is negated when `π·L < 0` so valid points get `w' > 0`;
//!     `|π·L| < 1e-12` is an error; points with `w' ≤ 1e-12` are rejected (anti-shadow).
//! 15. **Gouraud (S3.7/S3.11):** each vertex is lit with `n` and (two-sided) `−n`; both sets
//!     are interpolated with the attribute weights and the fragment's `front_facing` picks one.
//! 16. **Rays:** pixel rays start on the near plane; a hit outside depth `[0,1]` is clipped
//!     (background).

#![deny(missing_docs)]

pub mod camera;
pub mod colour;
pub mod cook_torrance;
pub mod error;
pub mod fresnel;
pub mod geometry;
pub mod gouraud;
pub mod light_sum;
pub mod lights;
pub mod material;
pub mod metallic_roughness;
pub mod microfacet;
pub mod phong;
pub mod scene;
pub mod shadow;
pub mod surface;
pub mod tonemap;
pub mod transform;

#[cfg(test)]
mod tests;

pub use error::ReferenceError;

/// The types a GPU test usually needs.
pub mod prelude {
    pub use crate::camera::{Camera, LookAt, ProjectionKind};
    pub use crate::cook_torrance::{CookTorranceMaterial, FresnelMode, Metal};
    pub use crate::error::ReferenceError;
    pub use crate::geometry::{Hit, Plane, Ray, Sphere};
    pub use crate::gouraud::{GouraudTriangle, GouraudVertex};
    pub use crate::lights::{Attenuation, Light, LightKind, LightSample, Spotlight};
    pub use crate::material::Material;
    pub use crate::metallic_roughness::MetallicRoughnessMaterial;
    pub use crate::phong::PhongMaterial;
    pub use crate::scene::{AnalyticScene, Object, PixelSample, Shape, Silhouette, ViewerChoice};
    pub use crate::surface::{fully_lit, Globals, Shaded, SpecularForm, SurfacePoint, Viewer};
    pub use crate::tonemap::{FinalPass, OutputEncoding, ToneMap};
}
