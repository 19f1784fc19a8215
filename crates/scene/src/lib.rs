//! # ashlight-scene
//!
//! The CPU-side scene model of ashlight: nodes with world transforms, meshes of
//! [`Primitive`]s, materials carrying both of the course's lighting models, textures with
//! decoded pixels, sampler state and colour space, cameras, punctual lights, bounding boxes,
//! skins and animations. No Vulkan types live here.
//!
//! Scenes come from glTF 2.0 ([`Scene::load`], [`Scene::from_slice`]) or from the
//! [`procedural`] generators (sphere, torus, cylinder, plane, the two cubes, the Utah teapot),
//! which return the same [`Primitive`] type ([`Scene::from_primitive`] wraps one).
//!
//! ```no_run
//! use ashlight_scene::{LoadOptions, Scene};
//! let scene = Scene::load("model.gltf", &LoadOptions::default())?;
//! for draw in scene.draws() {
//!     println!("mesh {} primitive {} at {:?}", draw.mesh, draw.primitive_index, draw.world);
//! }
//! # Ok::<(), ashlight_scene::SceneError>(())
//! ```
//!
//! ## glTF support
//!
//! `.gltf` (external files relative to the file, or base64 data URIs) and `.glb`; every
//! accessor component type, normalised integers, byte strides, sparse accessors; node
//! hierarchies with TRS or matrices; the default or a chosen scene
//! ([`LoadOptions::scene`]); skins, morph targets and keyframe animations, played by
//! [`animate`] ([`Scene::posed`]). Extensions: those of [`SUPPORTED_EXTENSIONS`] — punctual
//! lights, the material extensions, texture transforms and WebP, mesh quantization and
//! meshopt compression, animation pointers. A *required* extension outside that list
//! is a [`SceneError::UnsupportedExtension`]; an unsupported *optional* one is recorded in
//! [`Scene::warnings`] and logged with `tracing::warn!`. PNG and JPEG images are decoded in
//! parallel, with size limits ([`LoadOptions::max_image_dimension`]).
//!
//! Missing normals: flat per-face normals by default (glTF 2.0 requires them), or averaged
//! around shared vertices with [`LoadOptions::flat_normals`] `= false` (weighting per
//! [`NormalWeighting`], docs/equations.md §S3.12). Missing tangents of normal-mapped primitives come
//! from MikkTSpace.
//!
//! Bad input never panics: every problem is a [`SceneError`] naming the file and the glTF
//! index involved, and every accessor's `count × stride` is checked against the real buffer
//! length before anything is allocated.
//!
//! ## Material mapping
//!
//! Each [`Material`] keeps the glTF metallic-roughness factors and textures and derives, by
//! [`Material::derive_lighting_params`] (docs/equations.md §S3.8 "ASHLIGHT" note and §S4.6), with
//! `base` = base colour factor (RGB), `metallic`, `roughness` clamped to `[0, 1]` and
//! `α = roughness²`:
//!
//! | parameter | value |
//! |---|---|
//! | Phong `ambient` = `diffuse` (`ρ_a`, `ρ_d`) | `base · (1 − metallic)` |
//! | Phong `specular` (`ρ_s`) | `mix(0.04, base, metallic)` |
//! | Phong `shininess` (`f`) | `2 / max(α², 1e-4) − 2` |
//! | Phong `emissive` (`I_e`) | `emissiveFactor · emissiveStrength` |
//! | Phong `schlick` | `true` (glTF materials always have Fresnel) |
//! | Cook-Torrance `m` | `max(α, 0.001)` |
//! | Cook-Torrance `f0` | `mix(0.04, base, metallic)`, clamped to `[0, 0.99999]` |
//! | Cook-Torrance `ior` (`η`) | `(1 + √F0) / (1 − √F0)` per channel (IV.32) |
//! | Cook-Torrance `ambient` = `diffuse` | `base · (1 − metallic)` |
//! | Cook-Torrance `emissive` | as Phong; `specular_scale` 1; Fresnel mode `Full` |
//!
//! Textures modulate these per texel in the shaders; the mapping uses the factors only.
//!
//! ### Per-material override in `extras`
//!
//! Any of the derived values can be replaced per material through glTF `extras`:
//!
//! ```json
//! "extras": {
//!   "ashlight": {
//!     "phong": {
//!       "ambient": [0.1, 0.1, 0.1], "diffuse": [0.8, 0.2, 0.2], "specular": [0.5, 0.5, 0.5],
//!       "emissive": [0, 0, 0], "shininess": 32, "schlick": true
//!     },
//!     "cook_torrance": {
//!       "m": 0.3, "ior": 1.5, "diffuse": [0.1, 0.1, 0.1], "ambient": [0, 0, 0],
//!       "emissive": [0, 0, 0], "specular_scale": 1.0, "fresnel": "schlick"
//!     }
//!   }
//! }
//! ```
//!
//! Every key is optional. Colours are `[r, g, b]` (finite, ≥ 0); `ior`, `f0` and
//! `specular_scale` take a number or `[r, g, b]`; give `ior` (> 0) *or* `f0` (in `[0, 1)`), not
//! both — the other is derived by (IV.32); `m` ≥ 0.001; `shininess` ≥ 0; `fresnel` is `"full"`
//! or `"schlick"`. Unknown keys, wrong types and out-of-range values are a
//! [`SceneError::BadMaterialOverride`] naming the material. Other keys of `extras` are ignored.
//!
//! ## Coordinate conventions
//!
//! glTF's: right-handed, y up, counter-clockwise front faces, metres. Cameras look down local
//! −Z; directional and spot lights shine along local −Z.

#![deny(missing_docs)]

pub mod animate;
pub mod curves;
mod error;
mod gltf_import;
pub mod image_decode;
mod import_guard;
mod model;
pub mod normals;
mod options;
pub mod procedural;
pub mod srgb;
mod tangents;

pub use error::SceneError;
pub use gltf_import::extensions::{is_supported as is_extension_supported, SUPPORTED_EXTENSIONS};
pub use import_guard::importing;
pub use model::*;
pub use normals::NormalWeighting;
pub use options::LoadOptions;
pub use tangents::generate_tangents;

use std::path::Path;

impl Scene {
    /// Imports a `.gltf` or `.glb` file; external buffers and images are resolved relative to
    /// its directory.
    pub fn load(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        import_guard::guarded(path, || gltf_import::load_path(path, options))
    }

    /// Imports glTF (JSON or binary, told apart by the `glTF` magic) from memory. External
    /// URIs are resolved relative to `base_dir`; with `None` they are an error (data URIs and
    /// the GLB `BIN` chunk always work). This is the entry point the fuzzer drives.
    pub fn from_slice(
        bytes: &[u8],
        base_dir: Option<&Path>,
        options: &LoadOptions,
    ) -> Result<Scene, SceneError> {
        import_guard::guarded(Path::new("<memory>"), || {
            gltf_import::load_slice(bytes, base_dir, options)
        })
    }
}
