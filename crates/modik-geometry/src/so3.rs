//! SO(3): elementary rotations, `hat`/`vee`, `exp`/`log`.

use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};

/// `sin x / x`, 1 at 0: accurate to a few ulps everywhere (no cancellation).
pub(crate) fn sinc(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.sin() / x }
}

/// The largest rotation-vector angle a file may give, rad (about 159
/// turns). An `f64` angle of 1e3 rad is exact to 1.1e-13 rad; one of 1e200
/// rad (which overflows `|ω|²`) is not a rotation anyone means, so readers
/// refuse angles beyond this rather than return an arbitrary rotation.
pub const MAX_ROTATION_ANGLE_RAD: f64 = 1e3;

/// The length `|v|` without overflow or underflow for any finite `v`
/// (scaled by its largest component first): the angle of a rotation
/// vector, the length of a path segment. Not finite for a non-finite `v`.
pub fn stable_norm(v: &Vector3<f64>) -> f64 {
    let largest = v.amax();
    if largest == 0.0 || !largest.is_finite() {
        return if v.iter().any(|c| c.is_nan()) {
            f64::NAN
        } else {
            largest
        };
    }
    largest * (v / largest).norm()
}

/// Rotation by `angle` (rad) about the x axis, `R_x`.
pub fn rot_x(angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle)
}

/// Rotation by `angle` (rad) about the y axis, `R_y`.
pub fn rot_y(angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle)
}

/// Rotation by `angle` (rad) about the z axis, `R_z`.
pub fn rot_z(angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle)
}

/// Rotation by `angle` (rad) about a unit `axis`, `R_u(θ)`.
pub fn rot_about(axis: &Unit<Vector3<f64>>, angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(axis, angle)
}

/// The skew-symmetric matrix `[ω]×` with `[ω]× v = ω × v`.
pub fn hat(omega: &Vector3<f64>) -> Matrix3<f64> {
    omega.cross_matrix()
}

/// Inverse of [`hat`]: the vector of a skew-symmetric matrix (the
/// antisymmetric part is used, so a nearly skew matrix gives the nearest
/// vector).
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5
}

/// `exp: so(3) → SO(3)`, the rotation by `|ω|` about `ω/|ω|`
/// (Rodrigues' formula, MLS94 §2.2): the unit quaternion
/// `(cos θ/2, ½ sinc(θ/2) ω)`.
pub fn exp_so3(omega: &Vector3<f64>) -> UnitQuaternion<f64> {
    let half = 0.5 * omega.norm();
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::from_parts(
        half.cos(),
        omega * (0.5 * sinc(half)),
    ))
}

/// `log: SO(3) → so(3)`, the rotation vector `θ·u` with `θ ∈ [0, π]`.
///
/// Computed from the unit quaternion `(w, v)` (sign fixed to `w ≥ 0`):
/// `θ = 2 atan2(|v|, w)` and `θ u = v · 2 / sinc(θ/2)` (as `|v| = sin θ/2`),
/// accurate near the identity and near `π`.
pub fn log_so3(rotation: &UnitQuaternion<f64>) -> Vector3<f64> {
    let q = rotation.quaternion();
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let half = v.norm().atan2(w);
    v * (2.0 / sinc(half))
}
