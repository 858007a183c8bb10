//! The simple robot's poses along a run: the `T_s(t)` that the error
//! transport takes.

use modik_geometry::{Chain, Pose};

use crate::run::JointTrajectory;

/// The pose `T_s(t_k)` of a configuration at every sample of its run,
/// `k = 0..N`: the forward kinematics of `chain` at `trajectory.sample(k)`.
///
/// `chain` is the placed chain ([`Placed::chain`](crate::Placed::chain)),
/// whose tool frame is the point that follows the path, so the translation
/// of pose k is the run's generated point `p̂_k`
/// ([`ConfigurationRun::generated`](crate::ConfigurationRun::generated), to
/// round-off) and the tool point in that frame is the origin. For the simple
/// robot these are the `base_from_last` transforms `T_s(t)` of the error and
/// its transport, `ε_s = q − ρ_s − T_s(t) p̄` and
/// `ε_6 = q − ρ_6 − T_6(t) T_s(t)⁻¹ (q − ρ_s − ε_s)`.
///
/// Paper: Eqs. (37)–(40) (`T_s(t)`; the simple robot's pose of Eqs. (20)–(22)).
///
/// # Panics
/// If the trajectory's joint count differs from the chain's degrees of
/// freedom.
#[track_caller]
pub fn simple_robot_poses(chain: &Chain, trajectory: &JointTrajectory) -> Vec<Pose> {
    (0..trajectory.sample_count())
        .map(|k| chain.forward_kinematics(trajectory.sample(k)))
        .collect()
}
