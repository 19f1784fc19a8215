//! Planar projected shadows (S2.1): `S = (π·L)·I₄ − L·π` for point and directional lights, point
//! projection with the anti-shadow rejection rule, and exact analytic occlusion tests.

use glam::{DMat4, DVec3, DVec4};

use crate::error::ReferenceError;
use crate::geometry::{Plane, Ray, Sphere};
use crate::lights::{Light, LightKind};

/// `|π·L|` below which the shadow matrix is treated as degenerate (edge case 1).
pub const DEGENERATE_EPS: f64 = 1e-12;

/// `S = (π·L)·I₄ − L·π` for the receiver plane `π = (a,b,c,d)` (`a·x+b·y+c·z+d = 0`) and the
/// homogeneous light `L` (`⟨pos,1⟩` or `⟨toward_light,0⟩`). The sign of `π` is chosen so that
/// `π·L > 0` (edge case 2), so valid points get `w' > 0`. Errors when `|π·L| < 1e-12`.
pub fn shadow_matrix(plane: DVec4, light: DVec4) -> Result<DMat4, ReferenceError> {
    let mut pi = plane;
    let mut pl = pi.dot(light);
    if pl.abs() < DEGENERATE_EPS || !pl.is_finite() {
        return Err(ReferenceError::DegenerateShadow);
    }
    if pl < 0.0 {
        pi = -pi;
        pl = -pl;
    }
    // Outer product L·π: column j is L·π_j.
    let outer = DMat4::from_cols(light * pi.x, light * pi.y, light * pi.z, light * pi.w);
    Ok(DMat4::from_diagonal(DVec4::splat(pl)) - outer)
}

/// Shadow matrix for a point light at `position` onto `plane`.
pub fn point_light_shadow_matrix(plane: &Plane, position: DVec3) -> Result<DMat4, ReferenceError> {
    shadow_matrix(plane.coefficients(), position.extend(1.0))
}

/// Shadow matrix for a directional light; `toward_light` points **toward** the light
/// (`ℓ = −travel direction`).
pub fn directional_shadow_matrix(
    plane: &Plane,
    toward_light: DVec3,
) -> Result<DMat4, ReferenceError> {
    shadow_matrix(plane.coefficients(), toward_light.extend(0.0))
}

/// Shadow matrix for a [`Light`] (directional lights use `ℓ = −direction`).
pub fn light_shadow_matrix(plane: &Plane, light: &Light) -> Result<DMat4, ReferenceError> {
    match light.kind {
        LightKind::Directional { direction } => directional_shadow_matrix(plane, -direction),
        LightKind::Positional { position } => point_light_shadow_matrix(plane, position),
    }
}

/// `S·⟨p,1⟩` (homogeneous image; `w'` is its last component).
pub fn project_homogeneous(s: &DMat4, p: DVec3) -> DVec4 {
    *s * p.extend(1.0)
}

/// The shadow of `p` on the plane, or `None` when `w' ≤ 1e-12` (the point is not strictly
/// between the light and the receiver's light side: it would give a false "anti-shadow",
/// rule 2 of S2.1). Requires `S` from [`shadow_matrix`] (sign-normalised).
pub fn project_point(s: &DMat4, p: DVec3) -> Option<DVec3> {
    let h = project_homogeneous(s, p);
    (h.w > 1e-12).then(|| h.truncate() / h.w)
}

/// Whether the open segment from `from` to `to` passes through `sphere` (ignoring hits within
/// `eps` of either end).
pub fn segment_blocked_by_sphere(from: DVec3, to: DVec3, sphere: &Sphere, eps: f64) -> bool {
    let d = to - from;
    let len = d.length();
    let Ok(ray) = Ray::new(from, d) else {
        return false;
    };
    sphere
        .intersect(&ray, eps)
        .is_some_and(|hit| hit.distance < len - eps)
}

/// Whether `sphere` blocks the light from reaching surface point `p` (segment to a positional
/// light, half-line toward a directional light).
pub fn light_blocked_by_sphere(p: DVec3, light: &Light, sphere: &Sphere, eps: f64) -> bool {
    match light.kind {
        LightKind::Positional { position } => segment_blocked_by_sphere(p, position, sphere, eps),
        LightKind::Directional { direction } => Ray::new(p, -direction)
            .ok()
            .and_then(|ray| sphere.intersect(&ray, eps))
            .is_some(),
    }
}
