//! Angles between vectors, always by `atan2` (never `arccos` of a ratio).

use nalgebra::{Unit, Vector3};

/// Unsigned angle in `[0, π]` between `a` and `b`: `atan2(|a×b|, ⟨a,b⟩)`.
///
/// Returns 0 when either vector is zero.
///
/// Paper: Eq. (8) (the magnitude of the rotation increment).
pub fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// Signed angle in `(−π, π]` that turns `a` towards `b` about `axis`
/// (counter-clockwise positive): `atan2(⟨u, a×b⟩, ⟨a,b⟩)`.
///
/// Exact when `a` and `b` are both orthogonal to `axis`; otherwise it is the
/// angle between their projections onto the plane normal to `axis`, scaled by
/// nothing (the `atan2` arguments share the factor).
///
/// Paper: Eq. (8), with the sign kept (SPEC §2).
pub fn signed_angle(a: &Vector3<f64>, b: &Vector3<f64>, axis: &Unit<Vector3<f64>>) -> f64 {
    axis.dot(&a.cross(b)).atan2(a.dot(b))
}
