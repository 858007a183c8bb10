//! The reach bound: a sphere holding every tool position a chain, or the
//! part of it after a joint, can reach.

use nalgebra::Point3;

use crate::chain::{Chain, Joint};
use crate::se3::Pose;

/// A sphere containing every tool position a chain (or the part of it
/// after a joint) can reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachBound {
    /// Centre: the origin of the part's first joint frame, in the frame the
    /// part hangs from (the base, or the frame of the joint before it), m.
    pub centre_m: Point3<f64>,
    /// Radius, m.
    pub radius_m: f64,
}

impl ReachBound {
    /// Whether `point` may be reachable (inside the sphere, with a few ulps
    /// of slack for the rounding of the radius); outside it is certainly
    /// unreachable.
    pub fn may_reach(&self, point: &Point3<f64>) -> bool {
        self.distance_m(point) <= self.radius_m * (1.0 + 16.0 * f64::EPSILON)
    }

    /// Distance of `point` from the centre, m.
    pub fn distance_m(&self, point: &Point3<f64>) -> f64 {
        (point - self.centre_m).norm()
    }
}

/// The reach sphere of a chain in its base frame, or `None` when a
/// translating joint has no limits (the reach is then unbounded).
///
/// Every tool position lies within `Σ |t_i| + Σ_j r_j` of the first
/// joint's origin: the lengths of the fixed translations after the first
/// joint plus each joint's own reach `r_j` ([`Joint::reach_m`]: the largest
/// extension `max(|lower_j|, |upper_j|)` of a translating joint, 0 for a
/// rotating one), by the triangle inequality (rotations preserve lengths).
/// The bound is necessary, not sufficient: a target inside it may still be
/// unreachable (SPEC §6). The search prunes by it (SPEC §8).
pub fn reach_bound_m(chain: &Chain) -> Option<ReachBound> {
    reach_of(chain.joints(), chain.last_from_tool())
}

/// The reach sphere of the part of `chain` after joint `joint`, in that
/// joint's frame (after its motion), as [`reach_bound_m`] bounds a whole
/// chain: every tool position, seen from that frame, lies within it, at
/// every value of the joints after it. `None` when a translating joint
/// after it has no limits.
///
/// # Panics
/// If `joint ≥ chain.dof()`.
#[track_caller]
pub fn reach_bound_after_m(chain: &Chain, joint: usize) -> Option<ReachBound> {
    reach_of(&chain.joints()[joint + 1..], chain.last_from_tool())
}

/// The reach sphere of the joints `joints` followed by `last_from_tool`.
fn reach_of(joints: &[Joint], last_from_tool: &Pose) -> Option<ReachBound> {
    let Some(first) = joints.first() else {
        return Some(ReachBound {
            centre_m: Point3::from(last_from_tool.translation.vector),
            radius_m: 0.0,
        });
    };
    let mut radius_m = last_from_tool.translation.vector.norm();
    for (i, joint) in joints.iter().enumerate() {
        if i > 0 {
            radius_m += joint.parent_from_joint.translation.vector.norm();
        }
        radius_m += joint.reach_m()?;
    }
    Some(ReachBound {
        centre_m: Point3::from(first.parent_from_joint.translation.vector),
        radius_m,
    })
}
