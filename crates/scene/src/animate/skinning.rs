//! Linear blend skinning (glTF 2.0 §3.7.3; docs/animation.md §7) on the CPU: the reference
//! the GPU skinning pass is checked against.
//!
//! Joint matrix `J_j = G(mesh node)⁻¹ · G(joints[j]) · IBM_j`, so that the skinned vertex
//! `M · p` with `M = Σ w_k J_{j_k}` is in the mesh node's space and the node's world
//! transform takes it to world space — the same place `G(joint) · IBM · p` puts it, the
//! mesh node's own transform cancelling. Normals go by the inverse-transpose of `M`'s 3×3
//! and are renormalised; tangents by `M`, their handedness flipped where `M` mirrors.

use crate::model::{Primitive, Skin};
use glam::{Mat3, Mat4, Vec4};

/// `G(mesh)⁻¹ · G(joint) · IBM` for each joint of `skin`, given every node's world transform;
/// a mesh node whose transform cannot be inverted is taken as the identity.
pub fn joint_matrices(skin: &Skin, worlds: &[Mat4], mesh_world: Mat4) -> Vec<Mat4> {
    let to_mesh = if mesh_world.determinant().abs() > 1e-12 {
        mesh_world.inverse()
    } else {
        Mat4::IDENTITY
    };
    skin.joints
        .iter()
        .zip(&skin.inverse_bind_matrices)
        .map(|(&j, ibm)| to_mesh * worlds.get(j).copied().unwrap_or(Mat4::IDENTITY) * *ibm)
        .collect()
}

/// Vertex `v`'s influences with weight: `(joint, weight)` over `JOINTS_0`/`WEIGHTS_0` and
/// `JOINTS_1`/`WEIGHTS_1`.
pub fn influences(prim: &Primitive, v: usize) -> impl Iterator<Item = (usize, f32)> + '_ {
    let sets = [
        (&prim.joints, &prim.weights),
        (&prim.joints_1, &prim.weights_1),
    ];
    sets.into_iter()
        .filter_map(move |(js, ws)| Some((js.get(v)?, ws.get(v)?)))
        .flat_map(|(j, w)| (0..4).map(move |k| (usize::from(j[k]), w[k])))
        .filter(|&(_, w)| w != 0.0)
}

/// `Σ w_k J_{j_k}` over both sets of influences of vertex `v` (joints outside `joints` and
/// vertices without weight keep the identity).
pub fn blend_matrix(prim: &Primitive, v: usize, joints: &[Mat4]) -> Mat4 {
    let mut m = Mat4::ZERO;
    let mut total = 0.0;
    for (j, w) in influences(prim, v) {
        if let Some(jm) = joints.get(j) {
            m += *jm * w;
            total += w;
        }
    }
    if total > 0.0 {
        m
    } else {
        Mat4::IDENTITY
    }
}

/// `prim` deformed by `joints` (from [`joint_matrices`]); a primitive without `JOINTS_0`
/// comes back unchanged.
pub fn skin_primitive(prim: &Primitive, joints: &[Mat4]) -> Primitive {
    let mut out = prim.clone();
    if prim.joints.is_empty() {
        return out;
    }
    for v in 0..prim.positions.len() {
        let m = blend_matrix(prim, v, joints);
        out.positions[v] = m.transform_point3(prim.positions[v]);
        let linear = Mat3::from_mat4(m);
        if let Some(n) = prim.normals.get(v) {
            out.normals[v] = (linear.inverse().transpose() * *n).normalize_or_zero();
        }
        if let Some(t) = prim.tangents.get(v) {
            let xyz = (linear * t.truncate()).normalize_or_zero();
            // A mirroring blend flips the bitangent n × t: the sign follows.
            let w = if linear.determinant() < 0.0 {
                -t.w
            } else {
                t.w
            };
            out.tangents[v] = Vec4::from((xyz, w));
        }
    }
    out.update_bounds();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn a_mirroring_joint_flips_the_bitangent_sign_and_a_vertex_without_weight_stays() {
        let prim = Primitive {
            positions: vec![Vec3::X, Vec3::Y],
            normals: vec![Vec3::Z; 2],
            tangents: vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 2],
            joints: vec![[0, 0, 0, 0]; 2],
            weights: vec![Vec4::X, Vec4::ZERO],
            ..Primitive::default()
        };
        let mirror = [Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0))];
        let out = skin_primitive(&prim, &mirror);
        assert_eq!(out.positions[0], Vec3::new(-1.0, 0.0, 0.0));
        assert_eq!(out.tangents[0], Vec4::new(-1.0, 0.0, 0.0, -1.0));
        assert_eq!(out.positions[1], Vec3::Y, "no weight: the identity");
        assert_eq!(out.tangents[1].w, 1.0);
    }
}
