//! Secondary objectives, followed in the null space of the constraints.

use modik_geometry::Chain;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::step::non_negative;

/// A joint velocity `z` per step that the null-space term `N Nᵀ z` follows
/// without disturbing the constraints (SPEC §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SecondaryObjective {
    /// No null-space motion: the plain minimum-norm step.
    None,
    /// Drift towards a posture: `z = w (q_ref − q)`.
    Posture {
        /// The posture `q_ref` (rad or m per joint).
        reference: Vec<f64>,
        /// The gain `w`: the fraction of the posture error corrected per step
        /// (dimensionless, in `[0, 1]` for a stable drift).
        gain: f64,
    },
    /// Joint-limit avoidance (Liégeois 1977): `z = −w ∇H` with
    /// `H(q) = ½ Σ_i ((q_i − c_i) / h_i)²` over the joints with limits, `c_i`
    /// the mid-range and `h_i` the half-range; joints without limits get 0.
    JointLimitAvoidance {
        /// The gain `w`, in the square of the joint unit (rad² or m²) per step.
        gain: f64,
    },
}

impl SecondaryObjective {
    /// Checks the objective against a chain.
    ///
    /// # Errors
    /// [`Error::DofMismatch`] (posture of the wrong length),
    /// [`Error::NonFiniteJoint`] (posture value) and
    /// [`Error::InvalidSetting`] (gain).
    pub fn validate(&self, chain: &Chain) -> Result<()> {
        match self {
            SecondaryObjective::None => Ok(()),
            SecondaryObjective::Posture { reference, gain } => {
                if reference.len() != chain.dof() {
                    return Err(Error::DofMismatch {
                        expected: chain.dof(),
                        found: reference.len(),
                    });
                }
                crate::task::check_joints(reference)?;
                non_negative("secondary.gain", *gain)
            }
            SecondaryObjective::JointLimitAvoidance { gain } => {
                non_negative("secondary.gain", *gain)
            }
        }
    }

    /// Whether the objective asks for null-space motion.
    pub fn is_active(&self) -> bool {
        !matches!(self, SecondaryObjective::None)
    }

    /// The joint velocity `z` at `q`, or `None` for [`SecondaryObjective::None`].
    ///
    /// # Panics
    /// If `q.len() != chain.dof()`, or a posture has the wrong length (see
    /// [`SecondaryObjective::validate`]).
    #[track_caller]
    pub fn velocity(&self, chain: &Chain, q: &[f64]) -> Option<DVector<f64>> {
        assert_eq!(
            q.len(),
            chain.dof(),
            "joint vector length must equal the chain's dof"
        );
        match self {
            SecondaryObjective::None => None,
            SecondaryObjective::Posture { reference, gain } => {
                assert_eq!(
                    reference.len(),
                    q.len(),
                    "posture length must equal the chain's dof"
                );
                Some(DVector::from_iterator(
                    q.len(),
                    reference.iter().zip(q).map(|(r, v)| gain * (r - v)),
                ))
            }
            SecondaryObjective::JointLimitAvoidance { gain } => Some(DVector::from_iterator(
                q.len(),
                chain.joints().iter().zip(q).map(|(joint, &v)| {
                    joint.limits.map_or(0.0, |l| {
                        let half = 0.5 * l.span();
                        let centre = l.lower + half;
                        if half > 0.0 {
                            -gain * (v - centre) / (half * half)
                        } else {
                            0.0
                        }
                    })
                }),
            )),
        }
    }
}
