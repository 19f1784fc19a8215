//! The rules animations and skins must keep (glTF 2.0 §3.11, §3.7.3), checked once every
//! node and mesh is read: typed errors for what the specification forbids, normalisation
//! with a warning for what it only asks (rotation keys of unit length, skin weights that sum
//! to one).

use super::accessors::Reader;
use super::Ctx;
use crate::error::SceneError;
use crate::model::{AnimatedProperty, Animation, Interpolation, Mesh, Node, Skin};

/// Reads the skins and animations and checks them against the `nodes` and `meshes` they
/// drive (normalising what the rules below say).
pub(crate) fn load(
    doc: &gltf::Document,
    reader: &Reader,
    nodes: &[Node],
    meshes: &mut [Mesh],
    ctx: &mut Ctx,
) -> Result<(Vec<Skin>, Vec<Animation>), SceneError> {
    let skins = super::animation::load_skins(doc, reader)?;
    let mut animations = super::animation::load_animations(doc, reader)?;
    let counts = super::pointer::Counts {
        nodes: nodes.len(),
        materials: doc.materials().len(),
        lights: doc.lights().map_or(0, Iterator::count),
        cameras: doc.cameras().len(),
    };
    let pointers = std::mem::take(&mut ctx.pointer_channels);
    super::pointer::add_to((&pointers, doc), &mut animations, &counts, ctx)?;
    check_animations(&mut animations, nodes, meshes, ctx)?;
    check_skins(&skins, nodes, meshes, ctx)?;
    Ok((skins, animations))
}

/// How far a vertex's skin weights may sum from 1 before they are normalised (about the
/// precision of 8-bit normalised weights).
const WEIGHT_SUM_TOLERANCE: f32 = 2e-3;

/// Checks every animation against the nodes and meshes it drives, and normalises the
/// rotation keyframes (docs/animation.md §6: otherwise a key's value and a slerp through it
/// disagree).
fn check_animations(
    animations: &mut [Animation],
    nodes: &[Node],
    meshes: &[Mesh],
    ctx: &Ctx,
) -> Result<(), SceneError> {
    for (ai, anim) in animations.iter_mut().enumerate() {
        let bad = |reason: String| SceneError::BadAnimation {
            file: ctx.file.clone(),
            animation: ai,
            reason,
        };
        for (si, s) in anim.samplers.iter().enumerate() {
            if s.times.is_empty() {
                return Err(bad(format!("sampler {si} has no keyframes")));
            }
            if let Some(k) = s.times.windows(2).position(|w| w[0] >= w[1]) {
                return Err(bad(format!(
                    "sampler {si}: key times must increase, but key {} is at {} s after {} s",
                    k + 1,
                    s.times[k + 1],
                    s.times[k]
                )));
            }
        }
        for (ci, c) in anim.channels.iter().enumerate() {
            let sampler = anim.samplers.get(c.sampler).ok_or_else(|| {
                bad(format!(
                    "channel {ci} names sampler {} of {}",
                    c.sampler,
                    anim.samplers.len()
                ))
            })?;
            let node = nodes.get(c.node).ok_or_else(|| {
                bad(format!(
                    "channel {ci} targets node {} of {}",
                    c.node,
                    nodes.len()
                ))
            })?;
            let expected = match c.property {
                AnimatedProperty::Translation | AnimatedProperty::Scale => 3,
                AnimatedProperty::Rotation => 4,
                AnimatedProperty::MorphWeights => morph_target_count(node, meshes),
            };
            if c.property == AnimatedProperty::MorphWeights && expected == 0 {
                return Err(bad(format!(
                    "channel {ci} animates the morph weights of node {}, whose mesh has no morph targets",
                    c.node
                )));
            }
            if sampler.components != expected {
                return Err(bad(format!(
                    "channel {ci} ({:?}) needs {expected} values per key, sampler {} has {}",
                    c.property, c.sampler, sampler.components
                )));
            }
            if node.trs.is_none() && c.property != AnimatedProperty::MorphWeights {
                return Err(bad(format!(
                    "channel {ci} targets node {}, which is given by a matrix (glTF allows only TRS on animated nodes)",
                    c.node
                )));
            }
        }
        let rotation_samplers: Vec<usize> = anim
            .channels
            .iter()
            .filter(|c| c.property == AnimatedProperty::Rotation)
            .map(|c| c.sampler)
            .collect();
        for si in rotation_samplers {
            normalize_rotation_keys(&mut anim.samplers[si]);
        }
    }
    Ok(())
}

/// The number of morph targets of `node`'s mesh (0 without one).
fn morph_target_count(node: &Node, meshes: &[Mesh]) -> usize {
    node.mesh
        .and_then(|m| meshes.get(m))
        .and_then(|m| {
            m.primitives
                .iter()
                .filter_map(|p| p.morph.as_ref())
                .map(|t| t.targets.len())
                .max()
        })
        .unwrap_or(0)
}

/// Makes every keyframe value of a rotation sampler a unit quaternion (cubic-spline
/// tangents are left as they are).
fn normalize_rotation_keys(s: &mut crate::model::AnimationSampler) {
    let stride = if s.interpolation == Interpolation::CubicSpline {
        3
    } else {
        1
    };
    let offset = usize::from(s.interpolation == Interpolation::CubicSpline);
    for k in 0..s.times.len() {
        let start = (stride * k + offset) * 4;
        let Some(q) = s.values.get_mut(start..start + 4) else {
            continue;
        };
        let n = q.iter().map(|v| v * v).sum::<f32>().sqrt();
        if n > 0.0 && n.is_finite() {
            q.iter_mut().for_each(|v| *v /= n);
        }
    }
}

/// Checks that the skinned meshes name only joints their skin has, and normalises skin
/// weights that do not sum to one (with a warning per primitive).
fn check_skins(
    skins: &[Skin],
    nodes: &[Node],
    meshes: &mut [Mesh],
    ctx: &mut Ctx,
) -> Result<(), SceneError> {
    for node in nodes {
        let (Some(si), Some(mi)) = (node.skin, node.mesh) else {
            continue;
        };
        let Some(skin) = skins.get(si) else {
            continue;
        };
        let Some(mesh) = meshes.get_mut(mi) else {
            continue;
        };
        for (pi, prim) in mesh.primitives.iter_mut().enumerate() {
            let joints = prim.joints.iter().chain(&prim.joints_1);
            if let Some(j) = joints
                .flatten()
                .find(|&&j| usize::from(j) >= skin.joints.len())
            {
                return Err(SceneError::BadSkin {
                    file: ctx.file.clone(),
                    skin: si,
                    reason: format!(
                        "mesh {mi} primitive {pi} names joint {j}, but the skin has {} joints",
                        skin.joints.len()
                    ),
                });
            }
            let fixed = normalize_weights(prim);
            if fixed > 0 {
                ctx.warn(format!(
                    "mesh {mi} primitive {pi}: {fixed} vertices' skin weights did not sum to 1 (normalised)"
                ));
            }
        }
    }
    Ok(())
}

/// Normalises each vertex's weights over both influence sets (negative ones become 0);
/// returns how many vertices needed it.
fn normalize_weights(prim: &mut crate::model::Primitive) -> usize {
    let mut fixed = 0;
    for v in 0..prim.weights.len() {
        let w0 = prim.weights[v];
        let w1 = prim.weights_1.get(v).copied().unwrap_or_default();
        let sum = w0.element_sum() + w1.element_sum();
        let negative = w0.min_element() < 0.0 || w1.min_element() < 0.0;
        if (sum - 1.0).abs() <= WEIGHT_SUM_TOLERANCE && !negative {
            continue;
        }
        fixed += 1;
        let (w0, w1) = (w0.max(glam::Vec4::ZERO), w1.max(glam::Vec4::ZERO));
        let total = w0.element_sum() + w1.element_sum();
        if total > 0.0 && total.is_finite() {
            prim.weights[v] = w0 / total;
            if let Some(w) = prim.weights_1.get_mut(v) {
                *w = w1 / total;
            }
        }
    }
    fixed
}
