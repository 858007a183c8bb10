#![doc = include_str!("../README.md")]

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Tolerances, each with the reason for its size. Never reuse an algorithm's
/// threshold as a test tolerance.
pub mod tol {
    /// Round-off of a few compositions of unit quaternions and 3-vectors of
    /// size ≤ 10: each operation adds about ε·|x|, a chain of up to ~50 of them
    /// stays below 1e-12.
    pub const COMPOSE: f64 = 1e-12;

    /// `exp`/`log` round trips below π with translations ≤ 2√3 m: no
    /// coefficient cancels by more than a few ε at any angle (series through
    /// θ⁸ below 0.25 rad), so a round trip stays within a few ε of its
    /// inputs; measured worst 1.9e-15 over 2·10⁵ angles from 1e-6 to 2.8 rad.
    pub const EXP_LOG: f64 = 1e-14;

    /// `log` near π: the rotation vector's direction is determined by the
    /// quaternion's imaginary part of size ≈ 1, but the angle by
    /// `atan2(|v|, w)` with `w ≈ 0`; the round trip keeps ≈ 1e-10 of relative
    /// accuracy at a distance of 1e-6 rad from π.
    pub const LOG_NEAR_PI: f64 = 1e-9;

    /// Subproblem identities `R p = q` for vectors of size ≤ 10: a handful of
    /// dot and cross products and two rotations, each ε·|p|² in size.
    pub const SUBPROBLEM: f64 = 1e-10;

    /// Central finite difference of forward kinematics with step
    /// [`FD_STEP`]: truncation error h²/6·|f'''| ≈ 1e-12 for unit-size arms,
    /// rounding ε/h ≈ 2e-11; 1e-8 leaves a wide margin for arm sizes ≤ 10 m.
    pub const FINITE_DIFFERENCE: f64 = 1e-8;

    /// Step of central finite differences: ε^(1/3) ≈ 6e-6 balances truncation
    /// against rounding.
    pub const FD_STEP: f64 = 6e-6;

    /// Reconstruction or replay of a path of ≤ 10⁴ samples that is exact in
    /// exact arithmetic: the error accumulates ε per step, ≈ 1e-12 after 10⁴
    /// steps.
    pub const REPLAY: f64 = 1e-12;

    /// Fitted log–log slope of an error that is first order in the step,
    /// measured over steps where the next-order term is at most a few percent
    /// of the leading one (dt·κ ≤ 0.02 for unit-size curves): the slope may
    /// differ from 1 by that relative size, comfortably below 0.1.
    pub const CONVERGENCE_ORDER: f64 = 0.1;

    /// Normal of a least-squares plane fitted to exactly planar points of size
    /// ≤ 3: the eigenvector's error is about ε·λ_max/(λ_mid − λ_min) of the
    /// scatter; for arcs of ≥ 1 rad with axis ratio ≤ 4, λ_max/λ_mid ≤ 10⁴,
    /// i.e. ≈ 1e-12, well below 1e-10.
    pub const PLANE_FIT: f64 = 1e-10;

    /// Least-squares slope and intercept of `ln y` on `ln x` for exact power
    /// laws, |ln| ≤ 20 and x spread ≥ a factor of 2: round-off ε·|ln y| /
    /// spread of ln x ≈ 1e-14 per point, summed over ≤ 10 points.
    pub const LOG_LOG_FIT: f64 = 1e-12;

    /// Identities of an SVD-based result (orthonormal null-space basis,
    /// `J N = 0`, a consistent minimum-norm solve `J δ = Δ` relative to
    /// `|Δ|`) for matrices up to 30 × 30 with entries ≤ 2 and condition
    /// number ≤ 1e3: backward error ≈ c·max(m, n)·ε·|A| ≈ 1e-14, times the
    /// condition number for solves; 1e-11 leaves a margin.
    pub const SVD_IDENTITY: f64 = 1e-11;

    /// Two factorisations of the same linearised step (faer's SVD against a
    /// Cholesky of the normal equations `J Jᵀ + λ²I`) at condition number
    /// ≤ 100, relative to the step: the normal equations lose cond²·ε
    /// ≈ 2e-12; 1e-10 leaves a margin.
    pub const STEP_AGREEMENT: f64 = 1e-10;

    /// Joint values after sample 1 of the SPEC §6 min-norm Newton reference
    /// against the peer's: two Newton steps from the same start, computed in a
    /// different floating-point order, agree to ≈ 1e-15; 1e-9 per joint is
    /// the acceptance bound.
    pub const PEER_JOINTS_FIRST_SAMPLE: f64 = 1e-9;

    /// Joint values at sample 1047 of the same reference: each of the 1047
    /// warm-started solves stops anywhere below its 1e-9 m tolerance, so the
    /// iterates may drift apart by up to ≈ 1e-9 m·|J⁺| per sample; 1e-6 per
    /// joint is the acceptance bound.
    pub const PEER_JOINTS_LAST_SAMPLE: f64 = 1e-6;

    /// Relative agreement of a mean tracking error with the peer benchmarks'
    /// value quoted to three digits (SPEC §6): the issue accepts 10 %.
    pub const PEER_MEAN_ERROR_RELATIVE: f64 = 0.1;

    /// Quantities equal in exact arithmetic but computed with the same terms
    /// summed or factorised in another order (identical configurations of a
    /// pool, whose joints reach the translation split in another order):
    /// each of ≤ 100 steps differs by a few ε relative, and a replay
    /// accumulates that per step, ≈ 1e-13 relative; compare with
    /// `|a − b| ≤ REORDERED · (1 + max(|a|, |b|))`, a wide margin.
    pub const REORDERED: f64 = 1e-10;

    /// A chain written to a file and read back (URDF's decimal text and
    /// roll–pitch–yaw angles, each a few ulp off) against the original: FK
    /// of a dozen unit-scale transforms, so a few hundred ulp at most.
    pub const FK_ROUND_TRIP: f64 = 1e-12;
}

/// Where an angle is drawn from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleRegime {
    /// Exactly zero.
    Identity,
    /// Below 1e-6 rad: the series branches.
    NearIdentity,
    /// 1e-3 to 0.5 rad: where closed forms that cancel meet their series.
    Small,
    /// Within 1e-6 rad of π.
    NearPi,
    /// Anywhere in `[0, π)`.
    Generic,
}

/// Every regime, for suites that want to run each.
pub const ALL_REGIMES: [AngleRegime; 5] = [
    AngleRegime::Identity,
    AngleRegime::NearIdentity,
    AngleRegime::Small,
    AngleRegime::NearPi,
    AngleRegime::Generic,
];

/// A unit vector drawn uniformly enough from the sphere.
pub fn unit_vector() -> impl Strategy<Value = Unit<Vector3<f64>>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z))
        .prop_filter("away from zero", |v| v.norm() > 1e-3)
        .prop_map(Unit::new_normalize)
}

/// An angle (rad) from the given regime.
pub fn angle(regime: AngleRegime) -> BoxedStrategy<f64> {
    match regime {
        AngleRegime::Identity => Just(0.0).boxed(),
        AngleRegime::NearIdentity => (1e-12..1e-6f64).boxed(),
        AngleRegime::Small => (1e-3..0.5f64).boxed(),
        AngleRegime::NearPi => (1e-9..1e-6f64)
            .prop_map(|d| std::f64::consts::PI - d)
            .boxed(),
        AngleRegime::Generic => (0.0..std::f64::consts::PI).boxed(),
    }
}

/// A rotation vector (axis × angle) from the given regime.
pub fn rotation_vector(regime: AngleRegime) -> impl Strategy<Value = Vector3<f64>> {
    (unit_vector(), angle(regime)).prop_map(|(axis, a)| axis.into_inner() * a)
}

/// A rotation from the given regime.
pub fn rotation(regime: AngleRegime) -> impl Strategy<Value = UnitQuaternion<f64>> {
    (unit_vector(), angle(regime)).prop_map(|(axis, a)| UnitQuaternion::from_axis_angle(&axis, a))
}

/// A vector with coordinates in `[-scale, scale]`.
pub fn vector(scale: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-scale..scale, -scale..scale, -scale..scale).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// A pose with a rotation from the regime and a translation in `[-2, 2]³` m.
pub fn pose(regime: AngleRegime) -> impl Strategy<Value = Isometry3<f64>> {
    (rotation(regime), vector(2.0))
        .prop_map(|(r, t)| Isometry3::from_parts(Translation3::from(t), r))
}

/// A twist `(ω, v)` with `|ω|` from the regime and `v` in `[-2, 2]³` m.
pub fn twist(regime: AngleRegime) -> impl Strategy<Value = (Vector3<f64>, Vector3<f64>)> {
    (rotation_vector(regime), vector(2.0))
}

/// Geodesic distance between two poses: the rotation angle of `a⁻¹ b` (rad,
/// so `q` and `−q` compare equal) and the distance between translations (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseDistance {
    /// Angle of the relative rotation, rad.
    pub angle_rad: f64,
    /// Distance between the origins, m.
    pub translation_m: f64,
}

impl PoseDistance {
    /// Whether both parts are within `tol`.
    pub fn within(&self, tol: f64) -> bool {
        self.angle_rad <= tol && self.translation_m <= tol
    }
}

/// Angle of `a⁻¹ b` by `2·atan2(|v|, |w|)`, accurate at tiny angles (where
/// `2·acos(w)` rounds to 0 below ≈ 2e-8 rad).
fn relative_angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let r = a.inverse() * b;
    2.0 * r.imag().norm().atan2(r.scalar().abs())
}

/// The geodesic distance between `a` and `b`.
pub fn pose_distance(a: &Isometry3<f64>, b: &Isometry3<f64>) -> PoseDistance {
    PoseDistance {
        angle_rad: relative_angle(&a.rotation, &b.rotation),
        translation_m: (a.translation.vector - b.translation.vector).norm(),
    }
}

/// Asserts that two poses agree geodesically within `tol`.
///
/// # Panics
/// When they do not, with both poses and the distance in the message.
#[track_caller]
pub fn assert_pose_eq(a: &Isometry3<f64>, b: &Isometry3<f64>, tol: f64) {
    let d = pose_distance(a, b);
    assert!(
        d.within(tol),
        "poses differ by {d:?} (tolerance {tol:e}):\n  {a}\n  {b}"
    );
}

/// A small deterministic generator (xorshift64*) for seeded bench and test
/// inputs, so they are the same on every run without pulling in `rand`.
#[derive(Debug, Clone)]
pub struct SeededRng(u64);

impl SeededRng {
    /// A generator from a non-zero seed (zero is replaced by a fixed constant).
    pub fn new(seed: u64) -> Self {
        Self(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    /// A number uniform in `[-1, 1)`.
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        bits as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    /// A vector with coordinates uniform in `[-scale, scale)`.
    pub fn vector(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(self.uniform(), self.uniform(), self.uniform()) * scale
    }

    /// A pose with rotation vector in `[-3, 3)³` rad and translation in
    /// `[-1, 1)³` m.
    pub fn pose(&mut self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.vector(1.0)),
            UnitQuaternion::from_scaled_axis(self.vector(3.0)),
        )
    }
}
