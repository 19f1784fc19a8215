//! Morph targets at rest (glTF 2.0 §3.7.2.2): a primitive's vertices displaced by the
//! weighted sum of its targets, `p = p₀ + Σ wᵢ·Δpᵢ` (normals and tangents alike, then
//! normalised), with the mesh's default `weights` — or a node's own `weights`, which give
//! that node a copy of the mesh (`variants`). Animated weights come with animation.

use glam::{Vec3, Vec4};

use super::accessors::Reader;
use crate::error::SceneError;
use crate::model::Primitive;

/// One morph target's displacements (empty where the target does not move an attribute).
pub(crate) struct Target {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    tangents: Vec<Vec3>,
}

/// Reads the morph targets of `prim`, each displacement checked to have one element per
/// vertex (`vertex_count`).
pub(crate) fn read_targets(
    prim: &gltf::Primitive,
    reader: &Reader,
    vertex_count: usize,
) -> Result<Vec<Target>, SceneError> {
    let read = |acc: Option<gltf::Accessor>, what: &str| -> Result<Vec<Vec3>, SceneError> {
        let Some(acc) = acc else {
            return Ok(Vec::new());
        };
        let floats = reader.floats(&acc, &[gltf::accessor::Dimensions::Vec3], what)?;
        let v: Vec<Vec3> = floats.chunks_exact(3).map(Vec3::from_slice).collect();
        if v.len() != vertex_count || !v.iter().all(|d| d.is_finite()) {
            return Err(SceneError::BadAccessor {
                file: reader.file.clone(),
                accessor: acc.index(),
                reason: format!(
                    "morph target {what}: {} finite displacements for {vertex_count} vertices",
                    v.len()
                ),
            });
        }
        Ok(v)
    };
    prim.morph_targets()
        .map(|t| {
            Ok(Target {
                positions: read(t.positions(), "POSITION")?,
                normals: read(t.normals(), "NORMAL")?,
                tangents: read(t.tangents(), "TANGENT")?,
            })
        })
        .collect()
}

/// Displaces `prim` (before normals are generated or vertices split) by `targets` at
/// `weights` (missing weights are 0).
pub(crate) fn apply(prim: &mut Primitive, targets: &[Target], weights: &[f32]) {
    for (target, &w) in targets.iter().zip(weights) {
        if w == 0.0 || !w.is_finite() {
            continue;
        }
        for (p, d) in prim.positions.iter_mut().zip(&target.positions) {
            *p += w * *d;
        }
        for (n, d) in prim.normals.iter_mut().zip(&target.normals) {
            *n += w * *d;
        }
        for (t, d) in prim.tangents.iter_mut().zip(&target.tangents) {
            *t += Vec4::from((w * *d, 0.0));
        }
    }
    for n in &mut prim.normals {
        *n = n.normalize_or_zero();
    }
    for t in &mut prim.tangents {
        let xyz = t.truncate().normalize_or_zero();
        *t = Vec4::from((xyz, t.w));
    }
}

/// The weights mesh `mesh` is drawn with by default: its `weights`, else zeros.
pub(crate) fn default_weights(mesh: &gltf::Mesh) -> Vec<f32> {
    mesh.weights().map(<[f32]>::to_vec).unwrap_or_default()
}

/// The nodes that draw their mesh with weights of their own (differing from the mesh's
/// defaults): `(node, mesh, weights)`, in node order.
pub(crate) fn variants(doc: &gltf::Document) -> Vec<(usize, usize, Vec<f32>)> {
    doc.nodes()
        .filter_map(|node| {
            let mesh = node.mesh()?;
            let weights = node.weights()?;
            let has_targets = mesh.primitives().any(|p| p.morph_targets().len() > 0);
            (has_targets && weights != default_weights(&mesh).as_slice())
                .then(|| (node.index(), mesh.index(), weights.to_vec()))
        })
        .collect()
}
