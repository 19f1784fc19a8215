//! The material of an analytic object: selects which lighting model shades it.

use crate::cook_torrance::{shade_cook_torrance, CookTorranceMaterial};
use crate::lights::Light;
use crate::metallic_roughness::{shade_metallic_roughness, MetallicRoughnessMaterial};
use crate::phong::{shade_phong, PhongMaterial};
use crate::surface::{Globals, Shaded, SurfacePoint, Viewer};

/// A material and, through it, a lighting model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Material {
    /// Phong (S3.9).
    Phong(PhongMaterial),
    /// The book's Cook–Torrance (S4.2).
    CookTorrance(CookTorranceMaterial),
    /// glTF 2.0 metallic-roughness (not in docs/equations.md; see crate docs).
    MetallicRoughness(MetallicRoughnessMaterial),
}

impl Material {
    /// Shades `point` with this material's model.
    pub fn shade(
        &self,
        point: &SurfacePoint,
        viewer: &Viewer,
        lights: &[Light],
        globals: &Globals,
        visibility: impl Fn(usize) -> f64,
    ) -> Shaded {
        match self {
            Material::Phong(m) => shade_phong(point, viewer, m, lights, globals, visibility),
            Material::CookTorrance(m) => {
                shade_cook_torrance(point, viewer, m, lights, globals, visibility)
            }
            Material::MetallicRoughness(m) => {
                shade_metallic_roughness(point, viewer, m, lights, globals, visibility)
            }
        }
    }
}
