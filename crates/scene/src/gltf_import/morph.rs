//! Morph targets at rest (glTF 2.0 §3.7.2.2): a primitive's vertices displaced by the
//! weighted sum of its targets, `p = p₀ + Σ wᵢ·Δpᵢ` (normals and tangents alike, then
//! normalised), with the mesh's default `weights` — or a node's own `weights`, which give
//! that node a copy of the mesh (`variants`). Animated weights come with animation.

use std::sync::Arc;

use glam::Vec3;

use super::accessors::Reader;
use crate::error::SceneError;
use crate::model::{MorphTarget, MorphTargets, NormalSource, Primitive};

/// Reads the morph targets of `prim`, each displacement checked to have one element per
/// vertex (`vertex_count`).
pub(crate) fn read_targets(
    prim: &gltf::Primitive,
    reader: &Reader,
    vertex_count: usize,
) -> Result<Vec<MorphTarget>, SceneError> {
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
            Ok(MorphTarget {
                positions: read(t.positions(), "POSITION")?,
                normals: read(t.normals(), "NORMAL")?,
                tangents: read(t.tangents(), "TANGENT")?,
            })
        })
        .collect()
}

/// Keeps `targets` with `prim` (its attributes as they are now as the base) and displaces
/// it by them at `weights` (missing weights are 0), before normals are generated or vertices
/// split; [`set_normal_source`] records afterwards how its normals came about.
pub(crate) fn apply(prim: &mut Primitive, targets: Vec<MorphTarget>, weights: &[f32]) {
    if targets.is_empty() {
        return;
    }
    let morph = MorphTargets {
        base_positions: prim.positions.clone(),
        base_normals: prim.normals.clone(),
        base_tangents: prim.tangents.clone(),
        targets,
        normals: NormalSource::File,
    };
    crate::animate::displace(prim, &morph, weights);
    prim.morph = Some(Arc::new(morph));
}

/// Records in `prim`'s morph targets how its normals came about (`generated`: by import,
/// with `flat` or smooth normals weighted by `weighting`).
pub(crate) fn set_normal_source(
    prim: &mut Primitive,
    generated: bool,
    flat: bool,
    weighting: crate::NormalWeighting,
) {
    if let Some(morph) = &mut prim.morph {
        Arc::make_mut(morph).normals = match (generated, flat) {
            (false, _) => NormalSource::File,
            (true, true) => NormalSource::Flat,
            (true, false) => NormalSource::Smooth(weighting),
        };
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
