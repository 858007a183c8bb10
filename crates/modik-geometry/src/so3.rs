//! SO(3): elementary rotations, `hat`/`vee`, `exp`/`log`.

use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};

/// Below this rotation angle (rad) the closed forms lose digits to
/// cancellation, and the Taylor series are used instead.
///
/// The closed forms of `(1 − cos θ)/θ²` and `(θ − sin θ)/θ³` carry an absolute
/// rounding error of about `ε/θ²`; their Taylor series truncated after the
/// `θ⁴` term carry a truncation error of about `θ⁶/40320`. The two are equal
/// near `θ = ε^(1/8) ≈ 0.011`, where both are below `1e-16`.
pub fn small_angle_threshold() -> f64 {
    f64::EPSILON.powf(0.125)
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
/// (Rodrigues' formula, MLS94 §2.2).
pub fn exp_so3(omega: &Vector3<f64>) -> UnitQuaternion<f64> {
    let theta = omega.norm();
    let half = 0.5 * theta;
    // sin(θ/2)/θ, with its series below the threshold.
    let k = if theta < small_angle_threshold() {
        let t2 = theta * theta;
        0.5 - t2 / 48.0 + t2 * t2 / 3840.0
    } else {
        half.sin() / theta
    };
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::from_parts(half.cos(), omega * k))
}

/// `log: SO(3) → so(3)`, the rotation vector `θ·u` with `θ ∈ [0, π]`.
///
/// Computed from the unit quaternion (sign fixed to `w ≥ 0`), so it stays
/// accurate near the identity and near `π`.
pub fn log_so3(rotation: &UnitQuaternion<f64>) -> Vector3<f64> {
    let q = rotation.quaternion();
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let s = v.norm();
    let theta = 2.0 * s.atan2(w);
    // θ / sin(θ/2) with sin(θ/2) = s.
    let k = if theta < small_angle_threshold() {
        // 2 atan(s/w)/s = (2/w)(1 − s²/(3w²) + s⁴/(5w⁴))
        let r2 = (s / w).powi(2);
        (2.0 / w) * (1.0 - r2 / 3.0 + r2 * r2 / 5.0)
    } else {
        theta / s
    };
    v * k
}
