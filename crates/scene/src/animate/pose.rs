//! A scene at one time of one animation: the animated translation, rotation, scale and
//! morph weights written into the nodes, world transforms recomputed from the roots down
//! (`G(node) = G(parent) · T · R · S`, docs/animation.md §6), and a [`Scene`] posed from them
//! with its morphed and skinned meshes — the CPU reference the GPU passes are checked
//! against.

use super::skinning::{joint_matrices, skin_primitive};
use crate::model::{AnimatedProperty, Node, PointerTarget, Scene, Trs};
use glam::{Mat4, Quat, Vec3};

/// Every node's transforms and morph weights at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// Per node, the transform relative to its parent.
    pub locals: Vec<Mat4>,
    /// Per node, the transform to world space.
    pub worlds: Vec<Mat4>,
    /// Per node, the morph weights an animation gives it (`None`: not animated).
    pub morph_weights: Vec<Option<Vec<f32>>>,
    /// The material, light and camera properties its `KHR_animation_pointer` channels set.
    pub properties: Vec<(PointerTarget, Vec<f32>)>,
}

impl Scene {
    /// The animation a command line names: its index, or its name (an exact match).
    pub fn find_animation(&self, name_or_index: &str) -> Option<usize> {
        if let Ok(i) = name_or_index.parse::<usize>() {
            return (i < self.animations.len()).then_some(i);
        }
        self.animations
            .iter()
            .position(|a| a.name.as_deref() == Some(name_or_index))
    }

    /// The nodes as the file placed them (no animation applied).
    pub fn rest_pose(&self) -> Pose {
        Pose {
            locals: self.nodes.iter().map(|n| n.local).collect(),
            worlds: self.nodes.iter().map(|n| n.world).collect(),
            morph_weights: vec![None; self.nodes.len()],
            properties: Vec::new(),
        }
    }

    /// The nodes at `time` seconds of animation `animation` (clamped to its keys; an index
    /// out of range gives the rest pose). Channels on nodes given by `matrix` are ignored
    /// (import refuses them).
    pub fn pose(&self, animation: usize, time: f32) -> Pose {
        let Some(anim) = self.animations.get(animation) else {
            return self.rest_pose();
        };
        let mut trs: Vec<Option<Trs>> = self.nodes.iter().map(|n| n.trs).collect();
        let mut morph_weights = vec![None; self.nodes.len()];
        for channel in &anim.channels {
            let Some(sampler) = anim.samplers.get(channel.sampler) else {
                continue;
            };
            let rotation = channel.property == AnimatedProperty::Rotation;
            let v = sampler.sample(time, rotation);
            let node = channel.node;
            if channel.property == AnimatedProperty::MorphWeights {
                if let Some(w) = morph_weights.get_mut(node) {
                    *w = Some(v);
                }
                continue;
            }
            let Some(Some(t)) = trs.get_mut(node) else {
                continue;
            };
            match channel.property {
                AnimatedProperty::Translation => t.translation = Vec3::from_slice(&v),
                AnimatedProperty::Rotation => t.rotation = unit_or_identity(Quat::from_slice(&v)),
                AnimatedProperty::Scale => t.scale = Vec3::from_slice(&v),
                AnimatedProperty::MorphWeights => {}
            }
        }
        let locals: Vec<Mat4> = self
            .nodes
            .iter()
            .zip(&trs)
            .map(|(n, t)| t.map_or(n.local, |t| t.matrix()))
            .collect();
        let properties = anim
            .pointers
            .iter()
            .filter_map(|p| {
                let s = anim.samplers.get(p.sampler)?;
                Some((p.target, s.sample(time, false)))
            })
            .collect();
        Pose {
            worlds: world_transforms(&self.nodes, &locals),
            locals,
            morph_weights,
            properties,
        }
    }

    /// This scene at `time` seconds of `animation` (`None`: the rest pose), as plain data:
    /// nodes moved, and every mesh that a node morphs to other weights or that a skin
    /// deforms replaced, for that node, by a copy with its vertices morphed and skinned on
    /// the CPU (skinned vertices stay in the mesh node's space). Bounds follow.
    pub fn posed(&self, animation: Option<usize>, time: f32) -> Scene {
        let pose = match animation {
            Some(a) => self.pose(a, time),
            None => self.rest_pose(),
        };
        let mut out = self.clone();
        super::apply_properties(
            &pose.properties,
            &mut super::Animated {
                materials: &mut out.materials,
                lights: &mut out.lights,
                cameras: &mut out.cameras,
            },
        );
        for (node, (local, world)) in out
            .nodes
            .iter_mut()
            .zip(pose.locals.iter().zip(&pose.worlds))
        {
            node.local = *local;
            node.world = *world;
        }
        for n in 0..self.nodes.len() {
            let Some(mesh_index) = self.nodes[n].mesh else {
                continue;
            };
            let mesh = &self.meshes[mesh_index];
            let weights = pose.morph_weights[n]
                .as_ref()
                .filter(|w| **w != mesh.morph_weights);
            let skin = self.nodes[n]
                .skin
                .and_then(|s| self.skins.get(s))
                .filter(|_| mesh.primitives.iter().any(|p| !p.joints.is_empty()));
            if weights.is_none() && skin.is_none() {
                continue;
            }
            let mut posed = mesh.clone();
            if let Some(w) = weights {
                posed.primitives = posed.primitives.iter().map(|p| p.morphed(w)).collect();
                posed.morph_weights.clone_from(w);
            }
            if let Some(skin) = skin {
                let joints = joint_matrices(skin, &pose.worlds, pose.worlds[n]);
                posed.primitives = posed
                    .primitives
                    .iter()
                    .map(|p| skin_primitive(p, &joints))
                    .collect();
            }
            out.meshes.push(posed);
            out.nodes[n].mesh = Some(out.meshes.len() - 1);
        }
        out.update_bounds();
        out
    }
}

/// The world transform of every node from its parent's and its own `locals`.
fn world_transforms(nodes: &[Node], locals: &[Mat4]) -> Vec<Mat4> {
    let mut worlds = locals.to_vec();
    let mut stack: Vec<usize> = (0..nodes.len())
        .filter(|&i| nodes[i].parent.is_none())
        .collect();
    while let Some(i) = stack.pop() {
        for &c in &nodes[i].children {
            if let Some(l) = locals.get(c) {
                worlds[c] = worlds[i] * *l;
                stack.push(c);
            }
        }
    }
    worlds
}

/// `q` normalised; the identity for a zero or non-finite quaternion (a file's zero key).
fn unit_or_identity(q: Quat) -> Quat {
    let len = q.length();
    if len > 0.0 && len.is_finite() {
        q / len
    } else {
        Quat::IDENTITY
    }
}
