//! Bounds that hold every pose of a deforming primitive, cheaply: each vertex's skinned
//! position `Σ w_k J_k p` is a convex combination of the points `J_k p`, each inside `J_k`
//! applied to the box of the vertices joint `k` moves — so the union of those transformed
//! boxes holds the vertex. Morph targets widen each box first by what their weights can add
//! (interval arithmetic on the displacements). The renderer fits shadow maps and culls with
//! these bounds while the GPU moves the vertices.

use super::skinning::influences;
use crate::model::{Aabb, Primitive};
use glam::{Mat4, Vec3};

/// What a primitive's pose bounds are computed from.
#[derive(Clone, Debug, PartialEq)]
pub struct DeformExtent {
    /// Per joint, the box of the unmorphed positions of the vertices it moves (empty for
    /// joints that move none), then the box of the vertices no joint moves (all of them for
    /// an unskinned primitive).
    boxes: Vec<Aabb>,
    /// Per morph target, the smallest and largest displacement per axis.
    targets: Vec<(Vec3, Vec3)>,
    /// Whether the boxes are per joint.
    skinned: bool,
}

impl DeformExtent {
    /// The extent of `prim` skinned by `joint_count` joints (0: not skinned) and morphed by
    /// its morph targets.
    pub fn of(prim: &Primitive, joint_count: usize) -> Self {
        let positions = prim
            .morph
            .as_ref()
            .map_or(&prim.positions, |m| &m.base_positions);
        let targets = prim
            .morph
            .as_ref()
            .map(|m| {
                m.targets
                    .iter()
                    .map(|t| {
                        t.positions
                            .iter()
                            .fold((Vec3::ZERO, Vec3::ZERO), |(lo, hi), d| {
                                (lo.min(*d), hi.max(*d))
                            })
                    })
                    .collect()
            })
            .unwrap_or_default();
        let skinned = joint_count > 0 && !prim.joints.is_empty();
        // Per joint, then one box of the vertices that stay put: unskinned ones, and skinned
        // ones without weight (the identity moves them, on the CPU and the GPU alike).
        let mut boxes = vec![Aabb::EMPTY; if skinned { joint_count + 1 } else { 1 }];
        let still = boxes.len() - 1;
        for (v, p) in positions.iter().enumerate() {
            let mut moved = false;
            if skinned {
                for (j, _) in influences(prim, v).filter(|&(j, _)| j < still) {
                    boxes[j] = boxes[j].include(*p);
                    moved = true;
                }
            }
            if !moved {
                boxes[still] = boxes[still].include(*p);
            }
        }
        Self {
            boxes,
            targets,
            skinned,
        }
    }

    /// Bounds of the pose with joint matrices `joints` and morph weights within
    /// `weights` (per target, the smallest and largest it takes).
    pub fn bounds(&self, joints: &[Mat4], weights: &[(f32, f32)]) -> Aabb {
        // What the morph targets can add, per axis.
        let (mut lo, mut hi) = (Vec3::ZERO, Vec3::ZERO);
        for ((dmin, dmax), &(wmin, wmax)) in self.targets.iter().zip(weights) {
            let products = [*dmin * wmin, *dmin * wmax, *dmax * wmin, *dmax * wmax];
            lo += products.iter().fold(Vec3::INFINITY, |a, p| a.min(*p));
            hi += products.iter().fold(Vec3::NEG_INFINITY, |a, p| a.max(*p));
        }
        self.boxes
            .iter()
            .enumerate()
            .filter(|(_, b)| !b.is_empty())
            .fold(Aabb::EMPTY, |out, (j, b)| {
                let widened = Aabb {
                    min: b.min + lo,
                    max: b.max + hi,
                };
                // The last box is of the vertices that stay put.
                let m = if self.skinned && j + 1 < self.boxes.len() {
                    joints.get(j).copied().unwrap_or(Mat4::IDENTITY)
                } else {
                    Mat4::IDENTITY
                };
                out.union(widened.transformed(&m))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::animate::skin_primitive;
    use glam::{Quat, Vec4};

    #[test]
    fn the_bounds_hold_every_skinned_vertex() {
        let mut prim = crate::procedural::cylinder(0.5, 2.0, 12);
        // Two joints blended by height.
        prim.joints = vec![[0, 1, 0, 0]; prim.positions.len()];
        prim.weights = prim
            .positions
            .iter()
            .map(|p| {
                let t = ((p.y + 1.0) / 2.0).clamp(0.0, 1.0);
                Vec4::new(1.0 - t, t, 0.0, 0.0)
            })
            .collect();
        let extent = DeformExtent::of(&prim, 2);
        for angle in [0.0f32, 0.4, 1.2, 2.5] {
            let joints = [
                Mat4::IDENTITY,
                Mat4::from_rotation_translation(
                    Quat::from_rotation_z(angle),
                    Vec3::new(0.3, 0.0, 0.0),
                ),
            ];
            let bounds = extent.bounds(&joints, &[]);
            let skinned = skin_primitive(&prim, &joints);
            for p in &skinned.positions {
                let inside = p.cmpge(bounds.min - 1e-5).all() && p.cmple(bounds.max + 1e-5).all();
                assert!(inside, "{p} outside {bounds:?} at {angle}");
            }
        }
    }
}
