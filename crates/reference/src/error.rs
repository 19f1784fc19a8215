//! The crate's error type: every constructor that takes user-supplied parameters validates them.

use thiserror::Error;

/// Invalid input to a reference computation (degenerate camera, bad light parameters, ...).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReferenceError {
    /// A projection box or frustum has zero extent or an invalid near/far pair.
    #[error("invalid projection volume: {0}")]
    InvalidProjection(&'static str),
    /// `LookAt` was given `eye == target` (or non-finite vectors).
    #[error("invalid look-at: {0}")]
    InvalidLookAt(&'static str),
    /// A vector that must be normalised has (near) zero length or is not finite.
    #[error("{0} must be a finite non-zero vector")]
    ZeroVector(&'static str),
    /// A matrix that must be inverted is singular.
    #[error("{0} is singular")]
    SingularMatrix(&'static str),
    /// Light attenuation coefficients are negative or all zero (docs/equations.md S3.5).
    #[error("attenuation coefficients must be >= 0 and not all zero (got {0}, {1}, {2})")]
    InvalidAttenuation(f64, f64, f64),
    /// A spot exponent is negative or a cut-off angle is outside [0, pi].
    #[error("invalid spotlight: {0}")]
    InvalidSpot(&'static str),
    /// A material parameter is outside its documented range.
    #[error("invalid material parameter: {0}")]
    InvalidMaterial(&'static str),
    /// A primitive has invalid dimensions.
    #[error("invalid geometry: {0}")]
    InvalidGeometry(&'static str),
    /// Image dimensions of zero.
    #[error("image size must be non-zero (got {0}x{1})")]
    EmptyImage(u32, u32),
    /// The planar shadow matrix is degenerate (`pi.L = 0`, docs/equations.md S2.1 edge case 1).
    #[error(
        "planar shadow is degenerate: the light lies in (or is parallel to) the receiver plane"
    )]
    DegenerateShadow,
}
