//! `KHR_animation_pointer`: animation channels that name the property they drive by a JSON
//! pointer (`"/materials/0/pbrMetallicRoughness/baseColorFactor"`) rather than by node and
//! path. The `gltf` crate refuses such channels (they have no `node`), so they are taken out
//! of the JSON before it parses the file and resolved here: pointers to node properties
//! become ordinary channels; material, light and camera properties become
//! [`PointerChannel`]s; pointers to anything else are ignored with a warning.

use super::Ctx;
use crate::error::SceneError;
use crate::model::{
    AnimatedProperty, Animation, CameraProperty, Channel, LightProperty, MaterialProperty,
    PointerChannel, PointerTarget,
};
use serde_json::Value;

/// A pointer channel as the file has it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct RawPointer {
    animation: usize,
    sampler: usize,
    /// The channel's index in the file (for messages).
    channel: usize,
    /// The JSON pointer, or `None` when the channel lacks one.
    pointer: Option<String>,
}

/// Takes every channel whose target path is `"pointer"` out of `root`'s animations.
pub(crate) fn take_pointer_channels(root: &mut Value) -> Vec<RawPointer> {
    let mut out = Vec::new();
    let Some(animations) = root.get_mut("animations").and_then(Value::as_array_mut) else {
        return out;
    };
    for (a, anim) in animations.iter_mut().enumerate() {
        let Some(channels) = anim.get_mut("channels").and_then(Value::as_array_mut) else {
            continue;
        };
        let mut index = 0;
        channels.retain(|c| {
            let channel = index;
            index += 1;
            let target = c.get("target");
            if target.and_then(|t| t.get("path")).and_then(Value::as_str) != Some("pointer") {
                return true;
            }
            let pointer = target
                .and_then(|t| t.pointer("/extensions/KHR_animation_pointer/pointer"))
                .and_then(Value::as_str)
                .map(str::to_owned);
            let sampler = c.get("sampler").and_then(Value::as_u64).unwrap_or(u64::MAX);
            out.push(RawPointer {
                animation: a,
                sampler: usize::try_from(sampler).unwrap_or(usize::MAX),
                channel,
                pointer,
            });
            false
        });
    }
    out
}

/// What a pointer resolves to.
enum Resolved {
    Node(usize, AnimatedProperty),
    Property(PointerTarget),
}

/// How many of each thing a pointer may index.
pub(crate) struct Counts {
    pub nodes: usize,
    pub materials: usize,
    pub lights: usize,
    pub cameras: usize,
}

/// The property `pointer` names, `Ok(None)` for one ashlight does not animate, `Err` for an
/// index out of range.
fn resolve(pointer: &str, counts: &Counts) -> Result<Option<Resolved>, String> {
    let parts: Vec<&str> = pointer.trim_start_matches('/').split('/').collect();
    let index = |i: &str, of: usize, what: &str| -> Result<usize, String> {
        match i.parse::<usize>() {
            Ok(n) if n < of => Ok(n),
            _ => Err(format!(
                "{pointer:?} names {what} {i}, but the file has {of}"
            )),
        }
    };
    use CameraProperty as C;
    use LightProperty as L;
    use MaterialProperty as M;
    Ok(match parts.as_slice() {
        ["nodes", n, path] => {
            let node = index(n, counts.nodes, "node")?;
            let property = match *path {
                "translation" => AnimatedProperty::Translation,
                "rotation" => AnimatedProperty::Rotation,
                "scale" => AnimatedProperty::Scale,
                "weights" => AnimatedProperty::MorphWeights,
                _ => return Ok(None),
            };
            Some(Resolved::Node(node, property))
        }
        ["materials", m, rest @ ..] => {
            let material = index(m, counts.materials, "material")?;
            let property = match rest {
                ["pbrMetallicRoughness", "baseColorFactor"] => M::BaseColorFactor,
                ["pbrMetallicRoughness", "metallicFactor"] => M::MetallicFactor,
                ["pbrMetallicRoughness", "roughnessFactor"] => M::RoughnessFactor,
                ["emissiveFactor"] => M::EmissiveFactor,
                ["alphaCutoff"] => M::AlphaCutoff,
                ["normalTexture", "scale"] => M::NormalScale,
                ["occlusionTexture", "strength"] => M::OcclusionStrength,
                ["extensions", "KHR_materials_emissive_strength", "emissiveStrength"] => {
                    M::EmissiveStrength
                }
                ["extensions", "KHR_materials_ior", "ior"] => M::Ior,
                _ => return Ok(None),
            };
            Some(Resolved::Property(PointerTarget::Material(
                material, property,
            )))
        }
        ["extensions", "KHR_lights_punctual", "lights", l, rest @ ..] => {
            let light = index(l, counts.lights, "light")?;
            let property = match rest {
                ["color"] => L::Color,
                ["intensity"] => L::Intensity,
                ["range"] => L::Range,
                ["spot", "innerConeAngle"] => L::InnerConeAngle,
                ["spot", "outerConeAngle"] => L::OuterConeAngle,
                _ => return Ok(None),
            };
            Some(Resolved::Property(PointerTarget::Light(light, property)))
        }
        ["cameras", c, kind, field] => {
            let camera = index(c, counts.cameras, "camera")?;
            let property = match (*kind, *field) {
                ("perspective", "yfov") => C::Yfov,
                ("perspective", "aspectRatio") => C::AspectRatio,
                ("perspective" | "orthographic", "znear") => C::Znear,
                ("perspective" | "orthographic", "zfar") => C::Zfar,
                ("orthographic", "xmag") => C::Xmag,
                ("orthographic", "ymag") => C::Ymag,
                _ => return Ok(None),
            };
            Some(Resolved::Property(PointerTarget::Camera(camera, property)))
        }
        _ => None,
    })
}

/// Adds the pointer channels `raw` to their `animations`: node properties as channels, the
/// rest as pointer channels. A channel without a pointer, with a sampler the animation lacks
/// or an index out of range is an error; one ashlight does not animate, a warning.
pub(crate) fn add_to(
    (raw, doc): (&[RawPointer], &gltf::Document),
    animations: &mut [Animation],
    counts: &Counts,
    ctx: &mut Ctx,
) -> Result<(), SceneError> {
    for r in raw {
        let bad = |reason: String| SceneError::BadAnimation {
            file: ctx.file.clone(),
            animation: r.animation,
            reason: format!("channel {}: {reason}", r.channel),
        };
        let Some(anim) = animations.get_mut(r.animation) else {
            continue;
        };
        let Some(pointer) = &r.pointer else {
            return Err(bad(
                "its path is \"pointer\" but it has no KHR_animation_pointer pointer".into(),
            ));
        };
        if r.sampler >= anim.samplers.len() {
            return Err(bad(format!(
                "names sampler {} of {}",
                r.sampler,
                anim.samplers.len()
            )));
        }
        match resolve(pointer, counts).map_err(bad)? {
            Some(Resolved::Node(node, property)) => anim.channels.push(Channel {
                node,
                property,
                sampler: r.sampler,
            }),
            Some(Resolved::Property(target)) if !applies(target, doc) => ctx.warn(format!(
                "animation {} channel {}: {pointer:?} does not apply to what it names (ignored)",
                r.animation, r.channel
            )),
            Some(Resolved::Property(target)) => {
                let components = anim.samplers[r.sampler].components;
                if components != target.components() {
                    return Err(bad(format!(
                        "{pointer:?} takes {} values per key, its sampler has {components}",
                        target.components()
                    )));
                }
                anim.pointers.push(PointerChannel {
                    sampler: r.sampler,
                    target,
                });
            }
            None => ctx.warn(format!(
                "animation {} channel {}: {pointer:?} is not a property ashlight animates (ignored)",
                r.animation, r.channel
            )),
        }
    }
    Ok(())
}

/// Whether `target` is a property the thing it names has: a perspective camera's field of
/// view, an orthographic one's magnification, a spot light's cones, a masked material's
/// cutoff.
fn applies(target: PointerTarget, doc: &gltf::Document) -> bool {
    use gltf::camera::Projection as P;
    match target {
        PointerTarget::Camera(c, property) => {
            let Some(camera) = doc.cameras().nth(c) else {
                return false;
            };
            let perspective = matches!(camera.projection(), P::Perspective(_));
            match property {
                CameraProperty::Yfov | CameraProperty::AspectRatio => perspective,
                CameraProperty::Xmag | CameraProperty::Ymag => !perspective,
                CameraProperty::Znear | CameraProperty::Zfar => true,
            }
        }
        PointerTarget::Light(l, LightProperty::InnerConeAngle | LightProperty::OuterConeAngle) => {
            doc.lights()
                .and_then(|mut ls| ls.nth(l))
                .is_some_and(|light| {
                    matches!(light.kind(), gltf::khr_lights_punctual::Kind::Spot { .. })
                })
        }
        PointerTarget::Material(m, MaterialProperty::AlphaCutoff) => doc
            .materials()
            .nth(m)
            .is_some_and(|mat| mat.alpha_mode() == gltf::material::AlphaMode::Mask),
        _ => true,
    }
}
