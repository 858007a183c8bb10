//! SE(3): twists, `exp`/`log`, `hat`/`vee`, the adjoint and the group verbs.

use nalgebra::{Isometry3, Matrix3, Matrix4, Matrix6, Point3, Translation3, Vector3, Vector6};

use crate::so3::{exp_so3, hat, log_so3, sinc, vee};

/// A rigid body pose, `a_from_b` maps coordinates in frame b to frame a.
pub type Pose = Isometry3<f64>;

/// An element of se(3): angular part `ω` (rad) and linear part `v` (m).
///
/// Ordered `(ω, v)` wherever a 6-vector or a 6×6 matrix appears (see the
/// crate's `# Conventions`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Twist {
    /// Angular part ω (rad).
    pub angular: Vector3<f64>,
    /// Linear part v (m).
    pub linear: Vector3<f64>,
}

impl Twist {
    /// A twist from its angular and linear parts.
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Self { angular, linear }
    }

    /// The zero twist.
    pub fn zero() -> Self {
        Self::new(Vector3::zeros(), Vector3::zeros())
    }

    /// The twist as a 6-vector in `(ω, v)` order.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.angular.x,
            self.angular.y,
            self.angular.z,
            self.linear.x,
            self.linear.y,
            self.linear.z,
        )
    }

    /// The twist of a 6-vector in `(ω, v)` order.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self::new(
            v.fixed_rows::<3>(0).into_owned(),
            v.fixed_rows::<3>(3).into_owned(),
        )
    }
}

/// Translation by `v` (m).
pub fn translation(v: Vector3<f64>) -> Pose {
    Isometry3::from_parts(Translation3::from(v), nalgebra::UnitQuaternion::identity())
}

/// Translation by `l` (m) along x, `T_x(l)`.
pub fn trans_x(l: f64) -> Pose {
    translation(Vector3::new(l, 0.0, 0.0))
}

/// Translation by `l` (m) along y, `T_y(l)`.
pub fn trans_y(l: f64) -> Pose {
    translation(Vector3::new(0.0, l, 0.0))
}

/// Translation by `l` (m) along z, `T_z(l)`.
pub fn trans_z(l: f64) -> Pose {
    translation(Vector3::new(0.0, 0.0, l))
}

/// Group product `a_from_b · b_from_c = a_from_c`.
pub fn compose(a_from_b: &Pose, b_from_c: &Pose) -> Pose {
    a_from_b * b_from_c
}

/// Group inverse: `a_from_b ↦ b_from_a`.
pub fn inverse(a_from_b: &Pose) -> Pose {
    a_from_b.inverse()
}

/// Group action on a point: `a_from_b · p_b = p_a`.
pub fn act(a_from_b: &Pose, point_in_b: &Point3<f64>) -> Point3<f64> {
    a_from_b * point_in_b
}

/// The 4×4 matrix of a twist, `[ξ]^ = [[ω]×, v; 0, 0]`.
pub fn hat_se3(xi: &Twist) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&hat(&xi.angular));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&xi.linear);
    m
}

/// Inverse of [`hat_se3`] (the antisymmetric part of the rotation block is
/// used; the last row is ignored).
pub fn vee_se3(m: &Matrix4<f64>) -> Twist {
    let w: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    Twist::new(vee(&w), m.fixed_view::<3, 1>(0, 3).into_owned())
}

/// Below this rotation angle (rad) the coefficients `C` and `D`, whose
/// closed forms cancel, are taken from their Taylor series through `θ⁸`.
///
/// The closed forms `C = (θ − sin θ)/θ³` and `D = (1 − A/(2B))/θ²` lose a few
/// ε to the cancellation before dividing by θ² (θ³ for a numerator of size
/// θ), an absolute error of about `ε/θ²`: ≈ 3.6e-15 at the switch. The series
/// truncated after `θ⁸` leave about `θ¹⁰/13!` (C) and `θ¹⁰/1.9e9` (D):
/// ≈ 5e-16 at the switch. `A = sinc θ` and `B = ½ sinc²(θ/2)` do not cancel.
const SERIES_BELOW_RAD: f64 = 0.25;

/// Coefficients `A = sin θ/θ`, `B = (1 − cos θ)/θ²`, `C = (θ − sin θ)/θ³` of
/// the SE(3) exponential.
fn exp_coefficients(theta: f64) -> (f64, f64, f64) {
    let a = sinc(theta);
    let b = 0.5 * sinc(0.5 * theta).powi(2);
    let c = if theta < SERIES_BELOW_RAD {
        let t2 = theta * theta;
        1.0 / 6.0 - t2 / 120.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0 * (1.0 - t2 / 110.0)))
    } else {
        (theta - theta.sin()) / (theta * theta * theta)
    };
    (a, b, c)
}

/// `exp: se(3) → SE(3)`: rotation `exp(ω)`, translation `V v` with
/// `V = I + B[ω]× + C[ω]×²` (MLS94, Prop. 2.9).
pub fn exp(xi: &Twist) -> Pose {
    let theta = xi.angular.norm();
    let (_, b, c) = exp_coefficients(theta);
    let w = hat(&xi.angular);
    let v = Matrix3::identity() + w * b + w * w * c;
    Isometry3::from_parts(Translation3::from(v * xi.linear), exp_so3(&xi.angular))
}

/// `log: SE(3) → se(3)`, the inverse of [`exp`] for rotations of angle below
/// π: `ω = log(R)`, `v = V⁻¹ t`,
/// `V⁻¹ = I − ½[ω]× + D[ω]×²`, `D = (1 − A/(2B))/θ²`
/// (series `1/12 + θ²/720 + θ⁴/30240 + θ⁶/1209600 + θ⁸/47900160` below
/// the switch).
pub fn log(pose: &Pose) -> Twist {
    let omega = log_so3(&pose.rotation);
    let theta = omega.norm();
    let d = if theta < SERIES_BELOW_RAD {
        let t2 = theta * theta;
        1.0 / 12.0
            + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 * (1.0 / 1209600.0 + t2 / 47900160.0)))
    } else {
        let (a, b, _) = exp_coefficients(theta);
        (1.0 - a / (2.0 * b)) / (theta * theta)
    };
    let w = hat(&omega);
    let v_inv = Matrix3::identity() - w * 0.5 + w * w * d;
    Twist::new(omega, v_inv * pose.translation.vector)
}

/// The adjoint `Ad_T = [[R, 0], [[t]× R, R]]` in `(ω, v)` order, so that
/// `T exp(ξ) T⁻¹ = exp(Ad_T ξ)`.
pub fn adjoint(a_from_b: &Pose) -> Matrix6<f64> {
    let r = a_from_b.rotation.to_rotation_matrix().into_inner();
    let tr = hat(&a_from_b.translation.vector) * r;
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&tr);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    m
}
