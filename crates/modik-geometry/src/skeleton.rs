//! A chain with its prismatic joints held at zero: what is left moves only
//! by its revolute joints, so the fixed transforms between them are composed
//! once and each evaluation turns one rotation matrix per revolute joint.

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::angle::FullAngle;
use crate::chain::{AxisShape, Chain, JointKind};
use crate::se3::Pose;

/// The revolute skeleton of a [`Chain`]: its forward kinematics with every
/// prismatic joint at 0, as a function of the revolute joints alone, and the
/// world direction of every prismatic joint there.
///
/// A prismatic joint at 0 is the identity, so between two revolute joints
/// the chain is one fixed transform, composed here once. Evaluating the
/// skeleton then costs one matrix turn per revolute joint (12
/// multiplications about a coordinate axis) and one fixed product per
/// segment that is not the identity, where [`Chain::for_each_frame`] visits
/// every joint. A caller that fills in the prismatic values afterwards (a
/// prismatic joint rotates nothing, so `T(q) = Trans(Σ q_j w_j) · T(q')` with
/// `q'` the revolute part) gets the chain's forward kinematics from one
/// skeleton evaluation: the simple robot's replay does (SPEC §4).
///
/// Its frames are the chain's to rounding (property-tested against
/// [`Chain::for_each_frame`] to `tol::COMPOSE`).
#[derive(Debug, Clone, PartialEq)]
pub struct RevoluteSkeleton {
    /// The segments that end at each revolute joint, in chain order.
    segments: Vec<Segment>,
    /// The segment from the last revolute joint to the tool.
    tail: Segment,
    /// The chain's dof.
    dof: usize,
}

/// The part of a chain between two revolute joints' motions.
#[derive(Debug, Clone, PartialEq)]
struct Segment {
    /// Prismatic joints in the segment: chain index and direction in the
    /// segment's start frame.
    prismatic: Vec<(usize, AxisShape)>,
    /// The segment's fixed transform, up to the revolute joint's frame
    /// before its motion (or to the tool).
    fixed: Fixed,
    /// The revolute joint the segment ends at: chain index and axis (none
    /// for the tail).
    revolute: Option<(usize, AxisShape)>,
}

/// A fixed transform in matrix form, by shape.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fixed {
    Identity,
    Translation(Vector3<f64>),
    General(IsometryMatrix3<f64>),
}

impl Fixed {
    fn of(pose: &Pose) -> Self {
        if pose.rotation == UnitQuaternion::identity() {
            if pose.translation.vector == Vector3::zeros() {
                Self::Identity
            } else {
                Self::Translation(pose.translation.vector)
            }
        } else {
            Self::General(IsometryMatrix3::from_parts(
                pose.translation,
                pose.rotation.to_rotation_matrix(),
            ))
        }
    }

    #[inline(always)]
    fn apply(&self, frame: &mut IsometryMatrix3<f64>) {
        match self {
            Fixed::Identity => {}
            Fixed::Translation(t) => frame.translation.vector += frame.rotation * t,
            Fixed::General(pose) => *frame *= pose,
        }
    }
}

impl RevoluteSkeleton {
    /// The skeleton of `chain`.
    pub fn of(chain: &Chain) -> Self {
        let mut segments = Vec::new();
        // The open segment: its prismatic joints and the pose from its start.
        let mut prismatic = Vec::new();
        let mut from_start = Pose::identity();
        for (i, joint) in chain.joints().iter().enumerate() {
            from_start *= joint.parent_from_joint;
            match joint.kind {
                JointKind::Prismatic => {
                    let direction = from_start.rotation * joint.axis;
                    prismatic.push((i, AxisShape::of(&direction)));
                }
                JointKind::Revolute => {
                    segments.push(Segment {
                        prismatic: std::mem::take(&mut prismatic),
                        fixed: Fixed::of(&from_start),
                        revolute: Some((i, AxisShape::of(&joint.axis))),
                    });
                    from_start = Pose::identity();
                }
            }
        }
        from_start *= chain.last_from_tool();
        Self {
            segments,
            tail: Segment {
                prismatic,
                fixed: Fixed::of(&from_start),
                revolute: None,
            },
            dof: chain.dof(),
        }
    }

    /// `base_from_tool` at `q` with its prismatic entries read as 0, calling
    /// `visit(j, w_j)` with the world direction of every prismatic joint j in
    /// chain order. Revolute joint i turns by `angle(i, q_i)`, which must be
    /// [`FullAngle::of`]`(q_i)` to rounding (a caller that has the sines and
    /// cosines passes them); a joint at 0 does not turn.
    ///
    /// # Panics
    /// If `q.len()` is not the chain's dof.
    #[track_caller]
    #[inline]
    pub fn evaluate(
        &self,
        q: &[f64],
        angle: impl Fn(usize, f64) -> FullAngle,
        mut visit: impl FnMut(usize, Vector3<f64>),
    ) -> IsometryMatrix3<f64> {
        assert_eq!(
            q.len(),
            self.dof,
            "joint vector length must equal the chain's dof"
        );
        let mut frame = IsometryMatrix3::identity();
        for segment in &self.segments {
            segment.walk(&mut frame, &mut visit);
            if let Some((i, axis)) = segment.revolute
                && q[i] != 0.0
            {
                turn(&mut frame.rotation, axis, angle(i, q[i]));
            }
        }
        self.tail.walk(&mut frame, &mut visit);
        frame
    }
}

impl Segment {
    /// Visits the segment's prismatic joints from its start `frame`, then
    /// moves the frame across the fixed transform.
    #[inline(always)]
    fn walk(&self, frame: &mut IsometryMatrix3<f64>, visit: &mut impl FnMut(usize, Vector3<f64>)) {
        for &(j, direction) in &self.prismatic {
            visit(j, column(&frame.rotation, direction));
        }
        self.fixed.apply(frame);
    }
}

/// `rotation · axis`: a signed column for a coordinate axis.
#[inline(always)]
fn column(rotation: &Rotation3<f64>, axis: AxisShape) -> Vector3<f64> {
    match axis {
        AxisShape::Coordinate { index, sign } => rotation.matrix().column(index) * sign,
        AxisShape::General(axis) => rotation * axis,
    }
}

/// `rotation ← rotation · R(axis, θ)` from `cos θ` and `sin θ`.
#[inline(always)]
fn turn(rotation: &mut Rotation3<f64>, axis: AxisShape, angle: FullAngle) {
    let (s, c) = (angle.sin, angle.cos);
    match axis {
        AxisShape::Coordinate { index, sign } => {
            let m = rotation.matrix_mut_unchecked();
            let s = s * sign;
            match index {
                0 => mix_columns::<1, 2>(m, c, s),
                1 => mix_columns::<2, 0>(m, c, s),
                _ => mix_columns::<0, 1>(m, c, s),
            }
        }
        // Rodrigues: R(a, θ) = c I + s [a]× + (1 − c) a aᵀ.
        AxisShape::General(a) => {
            let turn =
                Matrix3::identity() * c + a.cross_matrix() * s + a * a.transpose() * (1.0 - c);
            *rotation = Rotation3::from_matrix_unchecked(rotation.matrix() * turn);
        }
    }
}

/// A matrix turned about the coordinate axis k that precedes `I` and `J`
/// cyclically (`R_k(θ)` mixes exactly those two columns):
/// `col_I ← c col_I + s col_J`, `col_J ← c col_J − s col_I`.
#[inline(always)]
fn mix_columns<const I: usize, const J: usize>(m: &mut Matrix3<f64>, c: f64, s: f64) {
    let (a, b) = (m.column(I).into_owned(), m.column(J).into_owned());
    m.set_column(I, &(a * c + b * s));
    m.set_column(J, &(b * c - a * s));
}
