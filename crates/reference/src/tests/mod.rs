//! Unit tests against the worked examples of the course and of docs/equations.md, plus property
//! tests. The worked numbers are quoted to 6 decimals, so value checks use an absolute tolerance of
//! `SPEC_TOL = 1.5e-6` unless stated.

// The worked numbers (e.g. 0.707107) are quoted verbatim on purpose.
#![allow(clippy::approx_constant)]

mod colour_tonemap;
mod cook_torrance;
mod phong;
mod properties;
mod scene;
mod shadow;
mod transform;

use glam::DVec3;

/// Tolerance for worked numbers quoted to 6 decimals (rounding ±5e-7 plus slack).
pub(crate) const SPEC_TOL: f64 = 1.5e-6;

#[track_caller]
pub(crate) fn close(actual: f64, expected: f64, tol: f64) {
    assert!(
        (actual - expected).abs() <= tol,
        "expected {expected}, got {actual} (|diff| = {:e} > {tol:e})",
        (actual - expected).abs()
    );
}

#[track_caller]
pub(crate) fn close3(actual: DVec3, expected: [f64; 3], tol: f64) {
    for k in 0..3 {
        assert!(
            (actual[k] - expected[k]).abs() <= tol,
            "channel {k}: expected {expected:?}, got {actual} (tol {tol:e})"
        );
    }
}

pub(crate) fn deg(d: f64) -> f64 {
    d.to_radians()
}
