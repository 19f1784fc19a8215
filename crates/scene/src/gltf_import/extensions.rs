//! Which glTF extensions ashlight implements, and the required/used checks.

use super::Ctx;
use crate::error::SceneError;

/// The extensions this importer implements.
pub const SUPPORTED_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_texture_transform",
    "KHR_materials_unlit",
    "KHR_materials_variants",
    "KHR_materials_ior",
    "KHR_materials_pbrSpecularGlossiness",
    "EXT_texture_webp",
    "KHR_mesh_quantization",
    "EXT_meshopt_compression",
    "KHR_animation_pointer",
];

/// Whether `name` is in [`SUPPORTED_EXTENSIONS`].
pub fn is_supported(name: &str) -> bool {
    SUPPORTED_EXTENSIONS.contains(&name)
}

/// Fails on the first required extension ashlight does not implement.
pub(crate) fn check_required(required: &[String], ctx: &Ctx) -> Result<(), SceneError> {
    match required.iter().find(|e| !is_supported(e)) {
        Some(e) => Err(SceneError::UnsupportedExtension {
            file: ctx.file.clone(),
            extension: e.clone(),
        }),
        None => Ok(()),
    }
}

/// Warns about each used (optional) extension that is ignored.
pub(crate) fn warn_unsupported_used(used: &[String], ctx: &mut Ctx) {
    for e in used.iter().filter(|e| !is_supported(e)) {
        ctx.warn(format!(
            "optional glTF extension {e} is not supported by ashlight and is ignored"
        ));
    }
}
