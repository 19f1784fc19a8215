//! `KHR_animation_pointer` values written into the materials, lights and cameras they drive
//! (docs/animation.md §6). A material whose factors move has its lighting parameters derived
//! again from them (docs/equations.md §S3.8), as on import.

use crate::model::{
    AlphaMode, Camera, CameraProperty, Light, LightKind, LightProperty, Material, MaterialProperty,
    PointerTarget, Projection,
};
use glam::{Vec3, Vec4};

/// The things `KHR_animation_pointer` channels drive.
pub struct Animated<'a> {
    /// The scene's materials.
    pub materials: &'a mut [Material],
    /// Its lights.
    pub lights: &'a mut [Light],
    /// Its cameras.
    pub cameras: &'a mut [Camera],
}

/// Writes each `(target, value)` into `into` (targets out of range, and values of the wrong
/// length, are skipped: import refuses them).
pub fn apply_properties(values: &[(PointerTarget, Vec<f32>)], into: &mut Animated<'_>) {
    let mut derive = Vec::new();
    for (target, v) in values {
        if v.len() != target.components() {
            continue;
        }
        match *target {
            PointerTarget::Material(m, property) => {
                if let Some(material) = into.materials.get_mut(m) {
                    set_material(material, property, v);
                    derive.push(m);
                }
            }
            PointerTarget::Light(l, property) => {
                if let Some(light) = into.lights.get_mut(l) {
                    set_light(light, property, v);
                }
            }
            PointerTarget::Camera(c, property) => {
                if let Some(camera) = into.cameras.get_mut(c) {
                    set_camera(camera, property, v[0]);
                }
            }
        }
    }
    derive.sort_unstable();
    derive.dedup();
    for m in derive {
        into.materials[m].derive_lighting_params();
    }
}

fn set_material(m: &mut Material, property: MaterialProperty, v: &[f32]) {
    use MaterialProperty as P;
    match property {
        P::BaseColorFactor => m.base_color_factor = Vec4::from_slice(v),
        P::EmissiveFactor => m.emissive_factor = Vec3::from_slice(v),
        P::MetallicFactor => m.metallic_factor = v[0],
        P::RoughnessFactor => m.roughness_factor = v[0],
        P::EmissiveStrength => m.emissive_strength = v[0],
        P::NormalScale => m.normal_scale = v[0],
        P::OcclusionStrength => m.occlusion_strength = v[0],
        P::Ior => m.ior = v[0],
        P::AlphaCutoff => {
            if let AlphaMode::Mask { cutoff } = &mut m.alpha_mode {
                *cutoff = v[0];
            }
        }
    }
}

fn set_light(light: &mut Light, property: LightProperty, v: &[f32]) {
    match property {
        LightProperty::Color => light.color = Vec3::from_slice(v),
        LightProperty::Intensity => light.intensity = v[0],
        LightProperty::Range => light.range = Some(v[0]),
        LightProperty::InnerConeAngle | LightProperty::OuterConeAngle => {
            if let LightKind::Spot {
                inner_cone_angle,
                outer_cone_angle,
            } = &mut light.kind
            {
                if property == LightProperty::InnerConeAngle {
                    *inner_cone_angle = v[0];
                } else {
                    *outer_cone_angle = v[0];
                }
            }
        }
    }
}

fn set_camera(camera: &mut Camera, property: CameraProperty, v: f32) {
    use CameraProperty as P;
    match (&mut camera.projection, property) {
        (Projection::Perspective { yfov, .. }, P::Yfov) => *yfov = v,
        (Projection::Perspective { aspect_ratio, .. }, P::AspectRatio) => *aspect_ratio = Some(v),
        (
            Projection::Perspective { znear, .. } | Projection::Orthographic { znear, .. },
            P::Znear,
        ) => {
            *znear = v;
        }
        (Projection::Perspective { zfar, .. }, P::Zfar) => *zfar = Some(v),
        (Projection::Orthographic { zfar, .. }, P::Zfar) => *zfar = v,
        (Projection::Orthographic { xmag, .. }, P::Xmag) => *xmag = v,
        (Projection::Orthographic { ymag, .. }, P::Ymag) => *ymag = v,
        _ => {}
    }
}
