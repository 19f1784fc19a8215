//! Morphing a primitive to weights (glTF 2.0 §3.7.2.2): `p = p₀ + Σ wᵢ·Δpᵢ`, normals and
//! tangents alike and then normalised — or, where import generated the normals, generated
//! again from the morphed positions.

use crate::model::{MorphTargets, NormalSource, Primitive};
use crate::normals;
use glam::Vec4;

/// Sets `prim`'s positions, file normals and file tangents to `morph`'s base displaced by
/// its targets at `weights` (missing weights are 0, non-finite ones ignored).
pub(crate) fn displace(prim: &mut Primitive, morph: &MorphTargets, weights: &[f32]) {
    prim.positions.clone_from(&morph.base_positions);
    if !morph.base_normals.is_empty() {
        prim.normals.clone_from(&morph.base_normals);
    }
    if !morph.base_tangents.is_empty() {
        prim.tangents.clone_from(&morph.base_tangents);
    }
    for (target, &w) in morph.targets.iter().zip(weights) {
        if w == 0.0 || !w.is_finite() {
            continue;
        }
        for (p, d) in prim.positions.iter_mut().zip(&target.positions) {
            *p += w * *d;
        }
        if !morph.base_normals.is_empty() {
            for (n, d) in prim.normals.iter_mut().zip(&target.normals) {
                *n += w * *d;
            }
        }
        if !morph.base_tangents.is_empty() {
            for (t, d) in prim.tangents.iter_mut().zip(&target.tangents) {
                *t += Vec4::from((w * *d, 0.0));
            }
        }
    }
    if !morph.base_normals.is_empty() {
        normals::renormalize(&mut prim.normals);
    }
    for t in &mut prim.tangents {
        *t = Vec4::from((t.truncate().normalize_or_zero(), t.w));
    }
}

impl Primitive {
    /// This primitive with its morph targets at `weights` (itself when it has none):
    /// positions, normals (regenerated where import generated them) and bounds follow.
    /// Tangents that MikkTSpace generated on import stay as they are.
    pub fn morphed(&self, weights: &[f32]) -> Primitive {
        let mut out = self.clone();
        let Some(morph) = &self.morph else {
            return out;
        };
        displace(&mut out, morph, weights);
        match morph.normals {
            NormalSource::File => {}
            NormalSource::Flat => normals::compute_flat_normals(&mut out),
            NormalSource::Smooth(weighting) => normals::compute_smooth_normals(&mut out, weighting),
        }
        out.update_bounds();
        out
    }
}
