//! Which draws of an animated glTF scene the GPU deforms, worked out once per animation
//! (docs/animation.md §6–§7): skinned draws, and draws whose morph weights a channel drives
//! (on the CPU instead where their normals were generated on import: the GPU would have to
//! regenerate them). Each gets bounds holding every pose the animation takes it through, so
//! that frames of one animation share one upload and its shadow maps fit every frame.

use ashlight_scene::animate::{joint_matrices, DeformExtent, Pose};
use ashlight_scene::{Aabb, NormalSource, Primitive, Scene};

/// How one draw deforms.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct DrawPlan {
    /// Its skin's joint count (0: not skinned).
    pub joint_count: u32,
    /// Its morph weights are animated and morphed on the GPU.
    pub gpu_morph: bool,
    /// Its morph weights are animated and morphed on the CPU (generated normals).
    pub cpu_morph: bool,
    /// Object-space bounds of every pose.
    pub extent: Aabb,
}

impl DrawPlan {
    /// Whether the GPU moves its vertices.
    pub fn deforms(&self) -> bool {
        self.joint_count > 0 || self.gpu_morph
    }
}

/// Interior samples per key interval when bounding poses: slerp between keys can swing a
/// little past both.
const SAMPLES_BETWEEN_KEYS: usize = 3;

/// Per draw of `scene` (in [`Scene::draws`] order), how `animation` (`None`: the rest pose)
/// deforms it (`None`: it does not).
pub(super) fn plan(scene: &Scene, animation: Option<usize>) -> Vec<Option<DrawPlan>> {
    let anim = animation.and_then(|a| scene.animations.get(a));
    let times = anim.map_or_else(|| vec![0.0], |a| a.sample_times(SAMPLES_BETWEEN_KEYS));
    let poses: Vec<Pose> = times
        .iter()
        .map(|&t| match animation {
            Some(a) => scene.pose(a, t),
            None => scene.rest_pose(),
        })
        .collect();
    scene
        .draws()
        .map(|d| {
            let node = &scene.nodes[d.node];
            let skin = node
                .skin
                .and_then(|s| scene.skins.get(s))
                .filter(|_| !d.primitive.joints.is_empty());
            let morphed = anim.is_some_and(|a| a.morphs(d.node)) && d.primitive.morph.is_some();
            let file_normals = d
                .primitive
                .morph
                .as_ref()
                .is_some_and(|m| m.normals == NormalSource::File);
            let joint_count = skin.map_or(0, |s| s.joints.len()) as u32;
            let gpu_morph = morphed && file_normals;
            if joint_count == 0 && !morphed {
                return None;
            }
            // Without animated weights the vertices stay displaced as the file weights them.
            let unmorphed;
            let prim = if morphed {
                d.primitive
            } else {
                unmorphed = Primitive {
                    morph: None,
                    ..d.primitive.clone()
                };
                &unmorphed
            };
            let extent = DeformExtent::of(prim, joint_count as usize);
            let targets = d.primitive.morph.as_ref().map_or(0, |m| m.targets.len());
            let weight_range = |t: usize| {
                poses
                    .iter()
                    .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| {
                        let w = p.morph_weights[d.node]
                            .as_ref()
                            .and_then(|w| w.get(t))
                            .copied()
                            .unwrap_or(0.0);
                        (lo.min(w), hi.max(w))
                    })
            };
            let ranges: Vec<(f32, f32)> = if morphed {
                (0..targets).map(weight_range).collect()
            } else {
                Vec::new()
            };
            let bounds = poses.iter().fold(Aabb::EMPTY, |b, p| {
                let joints =
                    skin.map_or_else(Vec::new, |s| joint_matrices(s, &p.worlds, p.worlds[d.node]));
                b.union(extent.bounds(&joints, &ranges))
            });
            // A margin for what sampling missed.
            let bounds = if bounds.is_empty() {
                d.primitive.bounds
            } else {
                bounds
            };
            let pad = if bounds.is_empty() {
                0.0
            } else {
                bounds.size().length() * 0.01
            };
            Some(DrawPlan {
                joint_count,
                gpu_morph,
                cpu_morph: morphed && !file_normals,
                extent: Aabb {
                    min: bounds.min - pad,
                    max: bounds.max + pad,
                },
            })
        })
        .collect()
}
