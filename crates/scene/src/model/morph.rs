//! Morph targets (glTF 2.0 §3.7.2.2) kept with a primitive so that a pose can displace its
//! vertices by other weights than those it was imported with.

use glam::{Vec3, Vec4};

/// How a primitive's normals came about, so that morphing can redo what import did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalSource {
    /// Read from the file (morphed by the targets' `NORMAL` displacements).
    File,
    /// Flat per-face normals generated on import (regenerated after morphing).
    Flat,
    /// Smooth normals generated on import with this weighting (regenerated after morphing).
    Smooth(crate::NormalWeighting),
}

/// One morph target's displacements, one per vertex (empty where the target does not move
/// that attribute).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphTarget {
    /// `POSITION` displacements.
    pub positions: Vec<Vec3>,
    /// `NORMAL` displacements.
    pub normals: Vec<Vec3>,
    /// `TANGENT` displacements (`xyz`; the bitangent sign does not morph).
    pub tangents: Vec<Vec3>,
}

/// A primitive's morph targets and the attributes before any displacement, in the
/// primitive's vertex order.
#[derive(Clone, Debug, PartialEq)]
pub struct MorphTargets {
    /// Positions at weight zero.
    pub base_positions: Vec<Vec3>,
    /// Normals from the file at weight zero (empty when they were generated).
    pub base_normals: Vec<Vec3>,
    /// Tangents from the file at weight zero (empty when the file has none).
    pub base_tangents: Vec<Vec4>,
    /// The targets.
    pub targets: Vec<MorphTarget>,
    /// How the normals came about.
    pub normals: NormalSource,
}

impl MorphTargets {
    /// The same targets with vertices picked in `order` (as when triangles are unindexed).
    pub fn reordered(&self, order: &[usize]) -> Self {
        fn pick<T: Copy + Default>(v: &[T], order: &[usize]) -> Vec<T> {
            if v.is_empty() {
                return Vec::new();
            }
            order
                .iter()
                .map(|&i| v.get(i).copied().unwrap_or_default())
                .collect()
        }
        Self {
            base_positions: pick(&self.base_positions, order),
            base_normals: pick(&self.base_normals, order),
            base_tangents: pick(&self.base_tangents, order),
            targets: self
                .targets
                .iter()
                .map(|t| MorphTarget {
                    positions: pick(&t.positions, order),
                    normals: pick(&t.normals, order),
                    tangents: pick(&t.tangents, order),
                })
                .collect(),
            normals: self.normals,
        }
    }
}
